"""The measured rail pad: a table of complex dynamic stiffness against frequency.

Checked against what does not use the table's code: a constant table is the plain loss-factor
pad; a table sampled from a viscous pad converges to it at the rate of linear interpolation; the
interpolation rule at, between and beyond the rows; conjugate symmetry; the moving-load
harmonics at rest; TOML; bad input.  The comparison with the independent finite-element track is
in test_track_fe_reference.py.
"""

import math

import numpy as np
import pytest

import wheelrail as wr
from wheelrail.track.moving import moving_receptance
from wheelrail.track.params import PadTable
from wheelrail.track.support import support_stiffness_of

C400 = 400 / 3.6
F = np.array([10.0, 60.0, 85.0, 150.0, 400.0, 560.0, 1000.0, 2500.0])
ROWS_HZ = np.geomspace(2.0, 5000.0, 25)
# A stiffening pad with a loss factor rising with frequency (neither is straight in log f).
STORAGE = 2.5e8 * (ROWS_HZ / 2.0) ** 0.1
LOSS = 0.2 + 0.1 * np.sqrt(ROWS_HZ / 5000.0)
MEASURED = wr.Pad.measured(ROWS_HZ, STORAGE * (1 + 1j * LOSS), length=0.15)


def _slab(pad):
    return wr.Track(rail=wr.Rail.named("60E1"), pad=pad, sleeper_spacing=0.6)


def _ballasted(pad):
    return wr.Track(rail=wr.Rail.named("60E1"), pad=pad, sleeper=wr.Sleeper(mass=140.0),
                    ballast=wr.Ballast(stiffness=5e7, damping=6e4), sleeper_spacing=0.6)


@pytest.mark.parametrize("on", [_slab, _ballasted], ids=["slab", "ballasted"])
@pytest.mark.parametrize("springs", [1, 2])
def test_constant_table_is_the_plain_loss_factor_pad(on, springs):
    k, eta = 3e8, 0.25
    plain = on(wr.Pad(stiffness=k, damping=0.0, loss_factor=eta, length=0.15, springs=springs))
    table = on(wr.Pad.measured([5.0, 50.0, 3000.0], [k] * 3, loss_factor=[eta] * 3,
                               length=0.15, springs=springs))
    for p, x in [(0.3, 0.0), (0.1, 1.2)]:
        for speed in (0.0, C400):
            a = wr.track_receptance(plain, F, speed=speed, load_position=p, offset=x,
                                    harmonics=6)
            b = wr.track_receptance(table, F, speed=speed, load_position=p, offset=x,
                                    harmonics=6)
            # The two pads differ by the table's round-off only (its interpolation of constant
            # rows returns k to an ulp or so); the moving receptance's adaptive quadrature carries
            # that to 1.4e-13 on some compilations (issue 22), far below any real difference
            # (the quadrature itself is accurate to about 1e-4).
            np.testing.assert_allclose(b, a, rtol=1e-11)


K_VISCOUS, C_VISCOUS = 3e8, 3e4
VISCOUS = wr.Pad(stiffness=K_VISCOUS, damping=C_VISCOUS, length=0.15)
H = math.log(5000.0) / 99  # 100 rows over 1 Hz - 5 kHz


def _sampled_viscous(h, shift=0.0):
    """A table sampled from ``k + i omega c`` at ``f = exp(shift + n*h)`` Hz up to 5 kHz."""
    f = np.exp(shift + h * np.arange(math.ceil((math.log(5000.0) - shift) / h) + 1))
    return wr.Pad.measured(f, K_VISCOUS + 2j * np.pi * f * C_VISCOUS, length=0.15)


def test_table_sampled_from_a_viscous_pad_converges_to_it_like_the_spacing_squared():
    # The viscous pad's loss factor eta = omega c/k is exp(log f) on the table's axis: linear
    # interpolation in log f overestimates it half-way between rows by h^2/8 of itself (h the
    # row spacing in log f), so the support stiffness is off by at most h^2/8 relative, and so,
    # to first order, is the receptance.  At frequencies half-way between rows of both tables
    # (the finer one is shifted by h/4), halving h quarters the error.  Measured: at most
    # 0.555 h^2/8 (5.1e-4 at 100 rows, at 557 Hz), ratio 4.00 at every frequency.
    f = np.exp(H * (np.round(np.log(F) / H - 0.5) + 0.5))
    exact = wr.track_receptance(_ballasted(VISCOUS), f)
    errors = []
    for h, shift in ((H, 0.0), (H / 2, H / 4)):
        got = wr.track_receptance(_ballasted(_sampled_viscous(h, shift)), f)
        errors.append(np.abs(got / exact - 1))
        assert np.max(errors[-1]) < h**2 / 8
    np.testing.assert_allclose(errors[0] / errors[1], 4.0, rtol=0.01)


def test_table_sampled_from_a_viscous_pad_at_speed():
    exact = wr.track_receptance(_ballasted(VISCOUS), F, speed=C400, harmonics=6)
    got = wr.track_receptance(_ballasted(_sampled_viscous(H)), F, speed=C400, harmonics=6)
    assert np.max(np.abs(got / exact - 1)) < H**2 / 8  # measured 3.0e-4 = 0.33 h^2/8


def test_interpolation_returns_the_rows_at_the_rows_and_is_linear_in_log_frequency_between():
    omega = 2 * np.pi * ROWS_HZ
    s = MEASURED.dynamic_stiffness(omega)
    np.testing.assert_array_equal(s.real, STORAGE)
    np.testing.assert_array_equal(s.imag, STORAGE * LOSS)
    # Half-way in log f (the geometric mean of two rows) is half-way between their values.
    middle = MEASURED.dynamic_stiffness(np.sqrt(omega[1:] * omega[:-1]))
    np.testing.assert_allclose(middle.real, 0.5 * (STORAGE[1:] + STORAGE[:-1]), rtol=1e-13)
    np.testing.assert_allclose(middle.imag / middle.real, 0.5 * (LOSS[1:] + LOSS[:-1]),
                               rtol=1e-13)
    # Each spring of the pair carries half of it.
    np.testing.assert_array_equal(_slab(MEASURED).support_stiffness(omega), 0.5 * s)


def test_table_is_held_beyond_its_ends_and_real_at_rest():
    first = STORAGE[0] * (1 + 1j * LOSS[0])
    last = STORAGE[-1] * (1 + 1j * LOSS[-1])
    np.testing.assert_array_equal(MEASURED.dynamic_stiffness([1e-3, 1.0, 2 * np.pi * 1.9]),
                                  first)
    np.testing.assert_array_equal(MEASURED.dynamic_stiffness([2 * np.pi * 5001.0, 1e6]), last)
    at_rest = MEASURED.dynamic_stiffness(0.0)
    assert at_rest == STORAGE[0] and at_rest.imag == 0.0 and MEASURED.stiffness == STORAGE[0]


def test_scalar_and_array_evaluation_agree():
    # The moving route evaluates one frequency at a time, the stationary one arrays of them.
    # Same arithmetic, but the array loop may be vectorised with other roundings: a few ulps.
    constants = _ballasted(MEASURED).support_constants()
    omega = np.r_[0.0, -2 * np.pi * ROWS_HZ[::4], 2 * np.pi * np.geomspace(0.5, 2e4, 50)]
    one_by_one = np.array([support_stiffness_of(float(w), constants) for w in omega])
    np.testing.assert_allclose(one_by_one, support_stiffness_of(omega, constants), rtol=2e-15,
                               atol=0.0)
    assert np.isnan(support_stiffness_of(np.nan, constants))


def test_conjugate_symmetry():
    omega = np.array([0.5, 30.0, 700.0, 2e4, 1e5])
    np.testing.assert_array_equal(MEASURED.dynamic_stiffness(-omega),
                                  np.conj(MEASURED.dynamic_stiffness(omega)))
    assert np.all(MEASURED.dynamic_stiffness(omega).imag > 0)  # the pad dissipates
    track = _ballasted(MEASURED)
    f = np.array([30.0, 90.0, 700.0])
    for speed in (0.0, C400):
        plus = wr.track_receptance(track, f, speed=speed, harmonics=6)
        minus = wr.track_receptance(track, -f, speed=speed, harmonics=6)
        np.testing.assert_allclose(minus, np.conj(plus), rtol=1e-6)


@pytest.mark.parametrize("p, x", [(0.3, 0.0), (0.2, 0.9), (0.3, -2.5)])  # off the sleepers
def test_moving_formulation_at_rest_is_the_stationary_receptance(p, x):
    track = _ballasted(MEASURED)
    stationary = wr.track_receptance(track, F, load_position=p, offset=x)
    moving = moving_receptance(track, 0.0, 2 * np.pi * F, x, p, harmonics=25)
    assert np.max(np.abs(moving / stationary - 1)) < 1e-3


def test_the_table_changes_the_track():
    # Not the plain pad of the table's static stiffness: the stiffening shows above ~100 Hz.
    static = _ballasted(wr.Pad(stiffness=STORAGE[0], damping=0.0, loss_factor=LOSS[0],
                               length=0.15))
    ratio = np.abs(wr.track_receptance(_ballasted(MEASURED), F) / wr.track_receptance(static, F))
    assert abs(ratio[0] - 1) < 0.02 and np.max(np.abs(ratio - 1)) > 0.1


@pytest.mark.parametrize("pad", [
    MEASURED,
    wr.Pad.measured(ROWS_HZ[:3], STORAGE[:3], loss_factor=LOSS[:3], length=0.2, springs=1),
    wr.Pad.measured([10.0, 20.0], [1e8, 1.1e8], loss_factor=[0.1, 0.2], length=0.2,
                    separation=0.1),
])
@pytest.mark.parametrize("on", [_slab, _ballasted], ids=["slab", "ballasted"])
def test_measured_pad_round_trips_through_toml_exactly(pad, on):
    track = on(pad)
    text = track.to_toml()
    assert "[pad.table]" in text and "frequency_hz" in text
    back = wr.Track.from_toml(text)
    assert back == track and back.to_dict() == track.to_dict()
    assert back.pad.table.storage_stiffness == pad.table.storage_stiffness  # bit for bit
    assert back.pad.separation_given == pad.separation_given
    assert hash(back) == hash(track)


def test_a_measured_pad_in_a_file_needs_only_its_geometry_and_table():
    # The static stiffness and the damping follow from the table; given, they must agree.
    table = "\n".join(["[pad.table]", f"frequency_hz = {ROWS_HZ[:3].tolist()}",
                        f"storage_stiffness = {STORAGE[:3].tolist()}",
                        f"loss_factor = {LOSS[:3].tolist()}"])
    rest = "sleeper_spacing = 0.65\n[rail]\n" + "\n".join(
        f"{k} = {v}" for k, v in wr.Track.paper().to_dict()["rail"].items())
    short = wr.Track.from_toml(f"{rest}\n[pad]\nlength = 0.15\nsprings = 2\n{table}")
    assert short.pad == wr.Pad.measured(ROWS_HZ[:3], STORAGE[:3], loss_factor=LOSS[:3],
                                        length=0.15)
    with pytest.raises(ValueError, match=r"Pad\.stiffness .* first storage stiffness"):
        wr.Track.from_toml(f"{rest}\n[pad]\nlength = 0.15\nsprings = 2\nstiffness = 1e8\n"
                           f"{table}")
    with pytest.raises(ValueError, match=r"Track\.pad.*length"):
        wr.Track.from_toml(f"{rest}\n[pad]\nsprings = 2\n{table}")


def test_a_scenario_file_replaces_the_papers_pad_by_a_measured_one_whole(tmp_path):
    path = tmp_path / "measured.toml"
    path.write_text("\n".join([
        "speed_kmh = 300", "[track.pad]", "length = 0.15", "springs = 2", "[track.pad.table]",
        "frequency_hz = [10.0, 1000.0]", "storage_stiffness = [2e8, 3e8]",
        "loss_factor = [0.2, 0.3]", "[[wheelsets]]"]))
    pad = wr.load_scenario(path).track.pad
    assert pad.stiffness == 2e8 and pad.damping == 0.0 and pad.table.frequency_hz == (10.0, 1000.0)


def test_a_changed_row_changes_the_dict_the_cache_is_keyed_on():
    other = wr.Pad.measured(ROWS_HZ, np.r_[STORAGE[:-1], 1.01 * STORAGE[-1]], loss_factor=LOSS,
                            length=0.15)
    assert _ballasted(other).to_dict() != _ballasted(MEASURED).to_dict()


def test_scenario_runs_on_a_ballasted_track_with_the_measured_pad():
    track = _ballasted(MEASURED)
    L = track.sleeper_spacing
    gf = wr.rail_greens_function(track, speed=C400, f_max_hz=4000.0, df_hz=4.0, harmonics=8)
    assert np.all(np.isfinite(gf.g))
    sc = wr.Scenario(track=track, speed=C400, distance=8 * L, f_max_hz=4000.0, df_hz=4.0,
                     harmonics=8, wheelsets=[wr.Axle(wheelset=wr.Wheelset.rigid(1105.2, 0.43))])
    force = wr.simulate(sc).isel(wheelset=0).contact_force.values
    assert np.all(np.isfinite(force)) and force[0] == 80e3
    dynamic = force[force.size // 2:] - 80e3  # the sleepers' parametric excitation
    assert 10.0 < np.abs(dynamic).max() < 0.2 * 80e3


def _table(**change):
    columns = dict(frequency_hz=[10.0, 100.0, 1000.0], storage_stiffness=[1e8, 1.2e8, 1.5e8],
                   loss_factor=[0.2, 0.25, 0.3])
    return PadTable(**{**columns, **change})


NAN = float("nan")


@pytest.mark.parametrize("make, message", [
    (lambda: _table(loss_factor=[0.2, -0.01, 0.3]), r"PadTable\.loss_factor must be > 0"),
    (lambda: _table(loss_factor=[0.2, 0.0, 0.3]), r"PadTable\.loss_factor must be > 0"),
    (lambda: _table(storage_stiffness=[1e8, 0.0, 1e8]), r"PadTable\.storage_stiffness must be >"),
    (lambda: _table(storage_stiffness=[-1e8, 1e8, 1e8]), r"PadTable\.storage_stiffness"),
    (lambda: _table(frequency_hz=[10.0, 1000.0, 100.0]),
     r"PadTable\.frequency_hz must be strictly increasing.*not increasing"),
    (lambda: _table(frequency_hz=[10.0, 100.0, 100.0]),
     r"PadTable\.frequency_hz must be strictly increasing.*repeated"),
    (lambda: _table(frequency_hz=[-10.0, 100.0, 1000.0]), r"PadTable\.frequency_hz must be > 0"),
    (lambda: _table(frequency_hz=[0.0, 100.0, 1000.0]), r"PadTable\.frequency_hz must be > 0"),
    (lambda: _table(frequency_hz=[10.0, NAN, 1000.0]), r"PadTable\.frequency_hz.*finite"),
    (lambda: _table(storage_stiffness=[1e8, NAN, 1e8]), r"PadTable\.storage_stiffness.*finite"),
    (lambda: _table(loss_factor=[0.2, 0.2, float("inf")]), r"PadTable\.loss_factor.*finite"),
    (lambda: _table(loss_factor=[0.2, 0.2]), r"PadTable\.loss_factor has 2 values"),
    (lambda: _table(loss_factor=["0.2", 0.2, 0.2]), r"PadTable\.loss_factor must be numbers"),
    (lambda: PadTable([10.0], [1e8], [0.2]), r"PadTable\.frequency_hz must hold at least two"),
    (lambda: PadTable([[10.0, 20.0]], [[1e8, 1e8]], [[0.2, 0.2]]), r"PadTable\.frequency_hz.*flat"),
    (lambda: wr.Pad.measured([10.0, 20.0], [1e8 + 1e7j, 1e8 - 1e6j], length=0.15),
     r"PadTable\.loss_factor must be > 0.*at 20 Hz"),
    (lambda: wr.Pad.measured([10.0, 20.0], [1e8 + 1e7j, NAN + 1e7j], length=0.15),
     r"Pad\.measured stiffness \(real part\).*finite"),
    (lambda: wr.Pad.measured([10.0, 20.0], [1e8, 1e8], length=0.15),
     r"Pad\.measured stiffness is real"),
    (lambda: wr.Pad.measured([10.0, 20.0], [1e8 + 1e7j] * 2, loss_factor=[0.1] * 2, length=0.1),
     r"Pad\.measured loss_factor must be None"),
    (lambda: wr.Pad(stiffness=1e8, damping=1e4, length=0.15, table=_table()), r"Pad\.damping"),
    (lambda: wr.Pad(stiffness=1e8, damping=0.0, loss_factor=0.1, length=0.15, table=_table()),
     r"Pad\.loss_factor"),
    (lambda: wr.Pad(stiffness=2e8, damping=0.0, length=0.15, table=_table()),
     r"Pad\.stiffness .* must be its table's first storage stiffness, 100000000\.0 N/m"),
    (lambda: wr.Pad(stiffness=1e8, damping=0.0, length=0.15, table=[[10.0, 1e8, 0.2]]),
     r"Pad\.table must be"),
])
def test_bad_tables_are_refused_naming_the_field(make, message):
    with pytest.raises(ValueError, match=message):
        make()


def test_a_good_table_is_accepted_as_it_was_given():
    table = _table()
    assert table.frequency_hz == (10.0, 100.0, 1000.0) and isinstance(table.loss_factor, tuple)
    pad = wr.Pad(stiffness=1e8, damping=0.0, length=0.15, table=table)
    assert pad == wr.Pad.measured(table.frequency_hz, table.storage_stiffness,
                                  loss_factor=table.loss_factor, length=0.15)
    assert pad.stiffness == 1e8 and pad.damping == 0.0 and pad.loss_factor == 0.0


@pytest.mark.parametrize("edit, message", [
    (lambda d: d["pad"]["table"].update(frequency_hz=[10.0, 5.0] + [20.0] * 23),
     r"PadTable\.frequency_hz must be strictly increasing"),
    (lambda d: d["pad"]["table"].update(loss_factr=d["pad"]["table"].pop("loss_factor")),
     r"Track\.pad\.table: unknown key 'loss_factr' \(did you mean 'loss_factor'\?\)"),
    (lambda d: d["pad"]["table"].pop("storage_stiffness"),
     r"Track\.pad\.table: missing key\(s\) storage_stiffness"),
    (lambda d: d["pad"]["table"]["storage_stiffness"].__setitem__(3, NAN),
     r"PadTable\.storage_stiffness.*finite"),
    (lambda d: d["pad"].update(table=[1.0, 2.0]), r"Track\.pad\.table must be a table"),
    (lambda d: d["pad"].update(damping=7535.0), r"Pad\.damping of a measured pad must be 0"),
    (lambda d: d["pad"].update(stiffness=5.5e7), r"Pad\.stiffness .* measured pad"),
])
def test_bad_toml_tables_are_refused_naming_the_key(edit, message):
    data = _ballasted(MEASURED).to_dict()
    data["pad"]["table"] = {k: list(v) for k, v in data["pad"]["table"].items()}
    edit(data)
    with pytest.raises(ValueError, match=message):
        wr.Track.from_dict(data)
