"""One reader of scenario data: ``Scenario.from_dict`` (so ``from_toml``, ``load_scenario`` and a
sweep's base) takes what the example files hold; a Scenario is valid by construction, with the
train speed given in m/s or in km/h."""

import shutil
from pathlib import Path

import pytest
import tomli_w

import wheelrail as wr
from wheelrail._validate import ArgumentTypeError
from wheelrail.report import cases
from wheelrail.sweep import run_sweep

EXAMPLES_DIR = Path(__file__).parents[1] / "examples"
EXAMPLES = sorted(EXAMPLES_DIR.glob("*.toml"))
# A data file is read from beside its scenario file, which only load_scenario knows.
NEEDS_A_FOLDER = {"measured_rail_roughness"}
RIGID = wr.Wheelset.rigid(1105.2, 0.43)


def _scenario(**changes):
    fields = dict(track=wr.Track.paper(), speed=100.0, distance=6.5,
                  wheelsets=[wr.Axle(wheelset=RIGID)])
    return wr.Scenario(**{**fields, **changes})


@pytest.mark.parametrize("example", [p for p in EXAMPLES if p.stem not in NEEDS_A_FOLDER],
                         ids=lambda p: p.stem)
def test_the_strict_reader_takes_every_example(example):
    assert wr.Scenario.from_toml(example.read_text()).to_toml() == (
        wr.load_scenario(example).to_toml())


def test_a_data_file_without_its_folder_names_the_reader_that_has_it():
    example = EXAMPLES_DIR / "measured_rail_roughness.toml"
    with pytest.raises(ValueError, match=r"roughness\[0\]\.file.*wr\.load_scenario\(path\)"):
        wr.Scenario.from_toml(example.read_text())


def test_the_wheelset_hint_is_what_the_reader_accepts():
    with pytest.raises(ValueError, match="unknown key"):
        wr.Axle.from_dict({"wheelst": {}})
    axle = wr.Axle.from_dict({"wheelset": {"kind": "rigid", "mass": 1105.2}})
    assert axle.wheelset.mass == 1105.2 and axle.wheelset.radius == wr.Wheelset.rigid().radius
    assert wr.Axle.from_dict({}).wheelset.to_dict() == wr.Wheelset.paper().to_dict()


def test_the_paper_indentation_example_is_the_default_run():
    example = wr.load_scenario(EXAMPLES_DIR / "paper_indentation.toml")
    assert example.to_dict() == cases.indentation().to_dict()


def test_speed_in_km_per_hour_is_stored_in_m_per_s_and_round_trips():
    kmh = _scenario(speed=None, speed_kmh=360)
    assert kmh.speed == 100.0 and kmh.to_toml() == _scenario().to_toml()
    assert wr.Scenario.from_toml(kmh.to_toml()).speed == 100.0
    for both_or_neither in ({"speed_kmh": 360}, {"speed": None}):
        with pytest.raises(TypeError, match="give the train speed once"):
            _scenario(**both_or_neither)
    with pytest.raises(ValueError, match=r"speed_kmh = -1: .*km/h"):
        _scenario(speed=None, speed_kmh=-1)
    with pytest.raises(ValueError, match=r"shear-wave speed.*from speed_kmh = 9000 km/h"):
        _scenario(speed=None, speed_kmh=9000)


def test_the_km_per_hour_factor_lives_in_units_only():
    src = Path(wr.__file__).parent
    for name in ("scenario.py", "scenario_file.py", "limits.py", "data_files.py"):
        assert "3.6" not in (src / name).read_text(), name


@pytest.mark.parametrize(("changes", "field"), [
    ({"track": "paper"}, "Scenario.track"),
    ({"speed": "fast"}, "Scenario.speed"),
    ({"distance": [1.0]}, "Scenario.distance"),
    ({"dt": None}, "Scenario.dt"),
    ({"harmonics": "15"}, "Scenario.harmonics"),
    ({"contact": 1}, "Scenario.contact"),
    ({"rotating": 1}, "Scenario.rotating"),
    ({"wheelsets": [RIGID]}, r"Scenario.wheelsets\[0\]"),
    ({"wheelsets": 3}, "Scenario.wheelsets"),
])
def test_a_wrong_type_is_a_type_error_naming_the_field(changes, field):
    with pytest.raises(ArgumentTypeError, match=field):
        _scenario(**changes)


def test_one_axle_or_one_irregularity_is_told_to_be_a_list():
    axle = wr.Axle(wheelset=RIGID)
    with pytest.raises(TypeError, match=r"wheelsets=\[axle\]"):
        _scenario(wheelsets=axle)
    with pytest.raises(TypeError, match=r"roughness=\[item\]"):
        wr.Axle(wheelset=RIGID, roughness=wr.Smooth())
    with pytest.raises(TypeError, match="Axle.wheelset"):
        wr.Axle(wheelset="paper")


@pytest.mark.parametrize(("changes", "field"), [
    ({"speed": -1.0}, "Scenario.speed"),
    ({"distance": 0.0}, "Scenario.distance"),
    ({"harmonics": 2.5}, "Scenario.harmonics"),
    ({"contact": "herz"}, "Scenario.contact"),
    ({"wheelsets": []}, "Scenario.wheelsets"),
])
def test_a_wrong_value_is_a_value_error_naming_the_field(changes, field):
    with pytest.raises(ValueError, match=field) as info:
        _scenario(**changes)
    assert not isinstance(info.value, TypeError)


def test_a_sweep_takes_the_paper_indentation_example_as_its_base(tmp_path):
    pytest.importorskip("dask.distributed")
    shutil.copy(EXAMPLES_DIR / "paper_indentation.toml", tmp_path)
    sweep = tmp_path / "sweep.toml"
    coarse = {"distance": [2.6], "dt": [2.5e-4], "f_max_hz": [1000.0], "df_hz": [4.0],
              "harmonics": [3], "wheelsets.0.wheelset": ["rigid"]}
    sweep.write_text(tomli_w.dumps({"base": "paper_indentation.toml",
                                    "vary": {"speed_kmh": [300, 400], **coarse}}))
    ds = run_sweep(sweep, n_workers=1)
    assert ds.sizes["speed_kmh"] == 2
    assert (ds["peak_force"] > 70e3).all() and (ds["peak_force"] < 90e3).all()
