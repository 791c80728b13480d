"""Hostile and careless input to the wheelset: refused with a named error, never NaN or a hang."""

import os
import re
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

import wheelrail as wr
from wheelrail.wheelset import FlexibleWheelset, ModeTable
from wheelrail.wheelset.measured import write_csv

MASS, RADIUS = 1105.2, 0.43
CONTACT = [(119.0, 1e-3, 1.1e-4), (899.5, 1e-3, 2e-4), (2154.0, 1e-3, 5.5e-3)]
SRC = str(Path(wr.__file__).resolve().parents[1])


# ---- NaN and infinity never pass through -----------------------------------------------------
@pytest.mark.parametrize(
    "make",
    [lambda: wr.Wheelset.rigid(), lambda: wr.Wheelset.from_modes(MASS, RADIUS, CONTACT, CONTACT)],
    ids=["rigid", "modes"],
)
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("load", ["contact", "axle"])
def test_receptance_refuses_non_finite_frequencies(make, bad, load):
    with pytest.raises(ValueError, match="freq_hz"):
        wr.wheelset_receptance(make(), [100.0, bad], load=load)


@pytest.mark.parametrize("bad", [np.nan, np.inf, "fast", True, None, [1.0]])
def test_receptance_refuses_a_bad_speed(bad):
    with pytest.raises(ValueError, match="speed"):
        wr.wheelset_receptance(wr.Wheelset.rigid(), [100.0], speed=bad)


@pytest.mark.parametrize("bad", [["100"], [True], None])
def test_receptance_refuses_non_numbers(bad):
    with pytest.raises(ValueError, match="freq_hz"):
        wr.wheelset_receptance(wr.Wheelset.rigid(), bad)


@pytest.mark.parametrize("function", ["contact", "axle"])
@pytest.mark.parametrize("order", [0, 1, 2])
def test_greens_functions_refuse_non_finite_times(function, order):
    gf = wr.wheelset_greens_functions(wr.Wheelset.from_modes(MASS, RADIUS, CONTACT, CONTACT))
    evaluate = getattr(gf, function)
    assert np.all(np.isfinite(evaluate(np.array([0.0, 1e-3, 2.0]), order)))
    for bad in (np.nan, np.inf):
        with pytest.raises(ValueError, match="t must contain only finite"):
            evaluate(np.array([0.0, bad]), order)
    with pytest.raises(ValueError, match="order"):
        evaluate(0.1, True)


def test_mode_table_refuses_non_finite_frequencies():
    with pytest.raises(ValueError, match="freq_hz"):
        ModeTable.from_rows(CONTACT).receptance([np.nan])


# ---- work that could never finish is refused up front ----------------------------------------
@pytest.mark.parametrize(
    "edit, match",
    [
        (("orders = 10", "orders = 1e9"), "orders must be an integer"),
        (("orders = 10", "orders = 1000000000"), "orders=1000000000 .* too much work"),
        (("mesh_size = 0.02", "mesh_size = 1e-4"), "mesh_size=0.0001 .* mesh nodes"),
        (("f_cut_hz = 10000.0", "f_cut_hz = 1e9"), "f_cut_hz=1e\\+09 .* modes per order"),
    ],
)
def test_huge_fe_models_are_refused_before_any_work(edit, match, monkeypatch):
    def no_build(*args, **kwargs):
        raise AssertionError("nothing may be meshed for a refused model")

    monkeypatch.setattr("wheelrail.wheelset.flexible.mesh_wheelset", no_build)
    text = wr.Wheelset.paper().to_toml().replace(*edit)
    start = time.perf_counter()
    with pytest.raises(ValueError, match=match):
        wr.Wheelset.from_toml(text)
    assert time.perf_counter() - start < 1.0


@pytest.mark.parametrize(
    "options", [{"orders": 10**9}, {"mesh_size": 1e-4}, {"f_cut_hz": 1e9}]
)
def test_huge_fe_models_are_refused_by_the_constructor(options):
    with pytest.raises(ValueError, match=next(iter(options))):
        FlexibleWheelset(**options)


def test_the_work_estimate_admits_the_paper_and_a_finer_mesh():
    """The bounds are far from the models a user means: a mesh half the paper's size (7821
    nodes) and twice the paper's orders are accepted."""
    FlexibleWheelset(mesh_size=0.01, orders=20, f_cut_hz=20000.0)


# ---- interrupts ------------------------------------------------------------------------------
def test_ctrl_c_still_interrupts_after_a_cold_build(tmp_path):
    """gmsh installs its own SIGINT handler unless told not to; after a cold build of the paper's
    wheelset, SIGINT must still raise KeyboardInterrupt (so cleanup runs)."""
    script = textwrap.dedent(
        """
        import os, signal, time
        # (a child of a busy test worker can start with SIGINT ignored, inherited from the
        # worker: start from Python's own handler, so that only the build is under test)
        signal.signal(signal.SIGINT, signal.default_int_handler)
        import wheelrail as wr
        ws = wr.Wheelset.paper()
        ws.natural_frequencies()  # builds the FE model: mesh (gmsh), matrices, reduction
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
        try:
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(5)
        except KeyboardInterrupt:
            print("interrupted")
        """
    )
    env = {**os.environ, "PYTHONPATH": SRC, "WHEELRAIL_CACHE_DIR": str(tmp_path)}
    run = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True,
                         timeout=300)  # fmt: skip
    assert run.returncode == 0, run.stderr
    assert "interrupted" in run.stdout


# ---- measured data ---------------------------------------------------------------------------
def _measured(freq, mass=MASS):
    table = ModeTable.from_rows(CONTACT)
    return -1 / (mass / 2 * (2 * np.pi * freq) ** 2) + table.receptance(freq)


@pytest.mark.parametrize("name", ["frf.csv", "frf.txt", "frf.uff"])
def test_binary_file_gives_a_clear_error(tmp_path, name):
    path = tmp_path / name
    path.write_bytes(bytes(range(256)) * 64)
    with pytest.raises(ValueError, match=name):
        wr.Wheelset.from_measured(path, MASS, RADIUS)


@pytest.mark.parametrize("factor", [0.1, 10.0])
def test_a_wrong_declared_mass_is_detected(tmp_path, factor):
    """A receptance measured on a 1105 kg wheelset, declared as 110.5 kg (or 11052 kg): its
    low-frequency part is not the declared mass's rigid-body line."""
    grid = np.arange(20.0, 3000.0, 0.5)
    path = tmp_path / "frf.csv"
    write_csv(path, grid, _measured(grid))
    with pytest.raises(ValueError, match=r"implies a wheelset mass of .* not the declared") as err:
        wr.Wheelset.from_measured(path, MASS * factor, RADIUS)
    implied = float(re.search(r"mass of ([\d.]+) kg", str(err.value)).group(1))
    assert implied == pytest.approx(MASS, rel=0.02)  # the elastic modes add about 1 %
    ws = wr.Wheelset.from_measured(path, MASS, RADIUS)  # the right mass is accepted
    np.testing.assert_allclose(ws.contact_modes.f_hz, [r[0] for r in CONTACT], rtol=1e-5)


def test_mass_check_needs_data_below_the_first_resonance(tmp_path):
    grid = np.arange(80.0, 3000.0, 0.5)
    path = tmp_path / "frf.csv"
    write_csv(path, grid, _measured(grid))
    with pytest.raises(ValueError, match="no data below"):
        wr.Wheelset.from_measured(path, MASS, RADIUS)


# A 552.6 kg rigid half wheelset with three strong modes: below half the first resonance their
# tails add up to 26-28 % of the rigid line, more than the 20 % a mass may be off.
HALF_MASS = 552.6
STRONG = [(100.0, 2e-3, 0.66 / HALF_MASS), (330.0, 2e-3, 1.75 / HALF_MASS),
          (800.0, 2e-3, 5.85 / HALF_MASS)]


def _strong_frf(tmp_path):
    grid = np.arange(40.0, 2000.0, 0.5)
    q = -1 / (HALF_MASS * (2 * np.pi * grid) ** 2) + ModeTable.from_rows(STRONG).receptance(grid)
    low = grid < 50.0
    tails = ModeTable.from_rows(STRONG).receptance(grid[low]).real * HALF_MASS * (
        2 * np.pi * grid[low]) ** 2
    assert tails.max() == pytest.approx(0.28, abs=0.005)  # the case of the report
    path = tmp_path / "frf.csv"
    write_csv(path, grid, q)
    return path, grid[low], q[low]


def test_strong_modes_are_not_mistaken_for_a_wrong_mass(tmp_path):
    from wheelrail.wheelset.measured import implied_half_mass

    path, low, q = _strong_frf(tmp_path)
    ws = wr.Wheelset.from_measured(path, 2 * HALF_MASS, RADIUS)
    np.testing.assert_allclose(ws.contact_modes.f_hz, [r[0] for r in STRONG], rtol=1e-4)
    assert implied_half_mass(low, q, ws.contact_modes) == pytest.approx(HALF_MASS, rel=0.01)


@pytest.mark.parametrize("factor", [0.1, 1.3, 10.0])
def test_with_strong_modes_a_wrong_mass_is_still_refused_by_name(tmp_path, factor):
    path, _, _ = _strong_frf(tmp_path)
    with pytest.raises(ValueError, match=r"implies a wheelset mass of .* not the declared") as err:
        wr.Wheelset.from_measured(path, 2 * HALF_MASS * factor, RADIUS)
    implied = float(re.search(r"mass of ([\d.]+) kg", str(err.value)).group(1))
    assert implied == pytest.approx(2 * HALF_MASS, rel=0.01)
