"""What a scenario file may read: data files in its own folder and below, regular files only,
of a capped size, and no error that quotes a file's contents."""

import os
import time
from pathlib import Path

import pytest

import wheelrail as wr
from wheelrail import limits

PROFILE = "position_m,height_m\n0.0,0.0\n0.1,1e-6\n0.2,0.0\n"
SECRET = "root:x:0:0:root:/root:/bin/bash\ndaemon:x:1:1::/usr/sbin:/usr/sbin/nologin\n"


def _scenario_file(folder: Path, name: str, **options) -> Path:
    extra = "".join(f", {key} = {value!r}" for key, value in options.items())
    path = folder / "scenario.toml"
    path.write_text("speed_kmh = 300\n[[wheelsets]]\nwheelset = 'rigid'\nroughness = ["
                    f"{{ type = 'ProfileRoughness', file = {name!r}{extra} }}]\n")
    return path


@pytest.fixture
def case(tmp_path):
    """A scenario folder inside tmp_path, with a secret file beside it (outside the folder)."""
    folder = tmp_path / "case"
    (folder / "data").mkdir(parents=True)
    (folder / "data" / "rail.csv").write_text(PROFILE)
    (tmp_path / "secret.csv").write_text(SECRET)
    return folder


def test_a_data_file_in_the_folder_or_below_is_read(case):
    (profile,) = wr.load_scenario(_scenario_file(case, "data/rail.csv")).wheelsets[0].roughness
    assert profile.height_m == (0.0, 1e-6, 0.0)


@pytest.mark.parametrize("name", ["../secret.csv", "data/../../secret.csv", "ABSOLUTE",
                                  "/etc/passwd", "link.csv"])
def test_a_data_file_outside_the_folder_is_refused_naming_the_key_and_the_folder(case, name):
    if name == "ABSOLUTE":
        name = str(case.parent / "secret.csv")
    if name == "link.csv":  # a link inside the folder to a file outside it
        os.symlink(case.parent / "secret.csv", case / "link.csv")
    with pytest.raises(ValueError) as info:
        wr.load_scenario(_scenario_file(case, name))
    message = str(info.value)
    assert "wheelsets[0].roughness[0].file" in message and str(case.resolve()) in message
    assert "outside" in message and "root:x" not in message


def test_data_dir_allows_another_folder_deliberately(case):
    path = _scenario_file(case, "../secret.csv")
    with pytest.raises(ValueError, match="outside"):
        wr.load_scenario(path)
    with pytest.raises(ValueError) as info:  # allowed now, and its contents are not a profile
        wr.load_scenario(path, data_dir=case.parent)
    assert "line 1" in str(info.value) and "root:x" not in str(info.value)


@pytest.mark.parametrize("kind", ["fifo", "folder", "device"])
def test_only_regular_files_are_read(case, kind):
    name = {"fifo": "pipe.csv", "folder": "data", "device": "zero.csv"}[kind]
    if kind == "fifo":
        os.mkfifo(case / name)
    elif kind == "device":
        if not Path("/dev/zero").exists():
            pytest.skip("no /dev/zero")
        os.symlink("/dev/zero", case / name)
    start = time.perf_counter()
    with pytest.raises(ValueError) as info:
        wr.load_scenario(_scenario_file(case, name), data_dir="/" if kind == "device" else None)
    assert time.perf_counter() - start < 5.0  # a FIFO without a writer does not block
    assert "not a regular file" in str(info.value)
    if kind == "device":
        with pytest.raises(ValueError, match="not a regular file"):
            wr.ProfileRoughness.from_csv("/dev/zero")


def test_data_files_are_capped_in_size_and_the_cap_can_be_raised(case):
    big = case / "big.csv"
    big.write_text(PROFILE + "".join(f"{0.3 + i * 1e-3:.4f},0.0\n" for i in range(2000)))
    path = _scenario_file(case, "big.csv")
    with pytest.raises(ValueError, match=r"more than the limit of 1000 bytes.*max_file_bytes"):
        wr.load_scenario(path, max_file_bytes=1000)
    assert len(wr.load_scenario(path).wheelsets[0].roughness[0].position_m) == 2003
    with pytest.raises(ValueError, match="more than the limit of 1000 bytes"):
        wr.ProfileRoughness.from_csv(big, max_bytes=1000)
    with limits.override(data_file_bytes=1000), pytest.raises(ValueError, match="1000 bytes"):
        wr.ProfileRoughness.from_csv(big)
    assert limits.current().data_file_bytes == 64 * 2**20
    assert wr.ProfileRoughness.from_csv(big).position_m[-1] == pytest.approx(2.299)


@pytest.mark.parametrize("text", [SECRET, "position_m,height_m\n0.0,0.0\nroot:x:0,0\n",
                                  "position_m,height_m\n0.0,0.0\n0.1,root\n",
                                  "position_m,height_m\n0.0,0.0\n0.1,inf\n",
                                  "x,secret_column\n0.0,0.0\n"])
def test_an_error_about_the_contents_never_quotes_them(tmp_path, text):
    path = tmp_path / "profile.csv"
    path.write_text(text)
    with pytest.raises(ValueError) as info:
        wr.ProfileRoughness.from_csv(path)
    message = str(info.value)
    assert "line " in message and "profile.csv" in message
    for secret in ("root:x", "secret_column", "'inf'", "/bin/bash", "0.1,root", "'root'"):
        assert secret not in message, message


def test_python_may_read_a_profile_anywhere(case):
    outside = case.parent / "outside.csv"
    outside.write_text(PROFILE)
    assert wr.ProfileRoughness.from_csv(outside).height_m == (0.0, 1e-6, 0.0)
