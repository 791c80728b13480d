"""The ballasted track: a point pad on a sleeper (mass) on ballast (spring-dashpot).

Closed-form limits of the series support, the track-on-ballast resonance, the moving-load
harmonics at rest, named rails, TOML and bad input.  The comparison with the independent
finite-element track (sleepers as degrees of freedom of their own) is in
test_track_fe_reference.py.
"""

import math

import numpy as np
import pytest

import wheelrail as wr
from wheelrail.track.greens import moving_point_impulse_response
from wheelrail.track.moving import moving_receptance

F = np.array([10.0, 60.0, 85.0, 150.0, 400.0, 560.0, 1000.0, 2500.0])
C400 = 400 / 3.6


def _on_ballast(pad, mass, ballast, spacing=0.6):
    return wr.Track(rail=wr.Rail.named("60E1"), pad=pad, sleeper=wr.Sleeper(mass=mass),
                    ballast=ballast, sleeper_spacing=spacing)


BALLASTED = wr.Track.ballasted()  # a spring pair on a pitching sleeper
POINT_BALLASTED = _on_ballast(wr.Pad(stiffness=3.5e8, damping=3e4, length=0.15, springs=1),
                              140.0, wr.Ballast(stiffness=5e7, damping=6e4))


def test_support_stiffness_is_the_pad_in_series_with_the_sleeper_on_ballast():
    # Written out by hand from the mechanics: the pad force s_p (w_r - w_s) equals the force
    # the sleeper passes to the ballast plus its inertia, (k_b + i w c_b - m_s w^2) w_s.
    # Under a spring pair each spring carries half of everything (the sleeper's pitch inertia
    # and the ballast's pitch stiffness are those of the mass and bed lumped under the springs).
    for springs in (1, 2):
        pad = wr.Pad(stiffness=2e8, damping=2e4, length=0.15, springs=springs, loss_factor=0.1)
        track = _on_ballast(pad, 150.0, wr.Ballast(stiffness=6e7, damping=5e4, loss_factor=0.3))
        for w in (-2000.0, 0.0, 3.0, 800.0, 1.2e4):
            s_p = 2e8 * (1 + 0.1j * np.sign(w)) + 2e4j * w
            below = 6e7 * (1 + 0.3j * np.sign(w)) + 5e4j * w - 150.0 * w**2
            w_sleeper = s_p / (s_p + below)  # sleeper heave per unit rail heave
            expected = s_p * (1 - w_sleeper) / springs
            assert np.isclose(track.support_stiffness(w), expected, rtol=1e-13)


@pytest.mark.parametrize("springs", [1, 2])
def test_rigid_massless_sleeper_is_the_slab_track_with_the_same_pad(springs):
    pad = wr.Pad(stiffness=1.5e8, damping=2e4, length=0.15, springs=springs)
    slab = wr.Track(rail=wr.Rail.named("60E1"), pad=pad, sleeper_spacing=0.6)
    stiff = _on_ballast(pad, 1e-9, wr.Ballast(stiffness=1e16, damping=0.0))
    for p, x in [(0.3, 0.0), (0.0, 0.0), (0.1, 1.5)]:
        a = wr.track_receptance(slab, F, load_position=p, offset=x)
        b = wr.track_receptance(stiff, F, load_position=p, offset=x)
        np.testing.assert_allclose(b, a, rtol=1e-6)
    # and the track really differs once the ballast is real
    real = _on_ballast(pad, 1e-9, wr.Ballast(stiffness=1.5e8, damping=0.0))
    assert np.max(np.abs(wr.track_receptance(real, F) / wr.track_receptance(slab, F) - 1)) > 0.1


@pytest.mark.parametrize("speed", [0.0, C400])
def test_massless_sleeper_is_the_series_spring_of_pad_and_ballast(speed):
    # Pad and ballast with the same loss factor in series: k_p k_b/(k_p + k_b) with that loss
    # factor, a plain slab-track pad, at every frequency and at speed.
    eta = 0.3
    kp, kb = 2e8, 8e7
    pad = wr.Pad(stiffness=kp, damping=0.0, loss_factor=eta, length=0.15, springs=1)
    ballasted = _on_ballast(pad, 1e-9, wr.Ballast(stiffness=kb, damping=0.0, loss_factor=eta))
    series = wr.Pad(stiffness=kp * kb / (kp + kb), damping=0.0, loss_factor=eta, length=0.15,
                    springs=1)
    slab = wr.Track(rail=ballasted.rail, pad=series, sleeper_spacing=0.6)
    for p, x in [(0.3, 0.0), (0.0, 1.2)]:
        a = wr.track_receptance(slab, F, speed=speed, load_position=p, offset=x, harmonics=6)
        b = wr.track_receptance(ballasted, F, speed=speed, load_position=p, offset=x,
                                harmonics=6)
        np.testing.assert_allclose(b, a, rtol=1e-7)


@pytest.mark.parametrize("mass", [140.0, 280.0])
def test_track_on_ballast_resonance_is_the_single_degree_of_freedom_estimate(mass):
    # Lightly damped, stiff pad: the rail and sleeper of one bay bounce together on the ballast,
    # f0 = sqrt(k_b/(m_s + rho*A*L))/(2 pi).  The rail's bending and the flexibility of the pad
    # move the peak by a few per mille.
    kb, L = 5e7, 0.6
    pad = wr.Pad(stiffness=3.5e8, damping=2e3, length=0.15, springs=1)
    track = _on_ballast(pad, mass, wr.Ballast(stiffness=kb, damping=2e3), spacing=L)
    f0 = math.sqrt(kb / (mass + track.rail.mass_per_length * L)) / (2 * math.pi)
    f = np.arange(0.8 * f0, 1.2 * f0, 0.02)
    for p in (0.0, 0.3):
        peak = f[np.argmax(np.abs(wr.track_receptance(track, f, load_position=p)))]
        assert abs(peak / f0 - 1) < 5e-3, (p, peak, f0)


@pytest.mark.parametrize("track", [BALLASTED, POINT_BALLASTED], ids=["pair", "point"])
@pytest.mark.parametrize("p, x", [(0.3, 0.0), (0.2, 0.9), (0.3, -2.5)])  # off the sleepers
def test_moving_formulation_at_rest_is_the_stationary_receptance(track, p, x):
    stationary = wr.track_receptance(track, F, load_position=p, offset=x)
    moving = moving_receptance(track, 0.0, 2 * np.pi * F, x, p, harmonics=25)
    assert np.max(np.abs(moving / stationary - 1)) < 1e-3


def test_moving_formulation_at_rest_above_a_point_pad_converges_like_one_over_j():
    # With the load (or the response point) over a point pad the receptance has a kink in the
    # load position, so its Fourier series in p converges like 1/J there (0.6 % at J = 25 for
    # this stiff pad): doubling J halves the error, and the Richardson extrapolation
    # 2 Q_50 - Q_25 is the stationary receptance.
    stationary = wr.track_receptance(POINT_BALLASTED, F, load_position=0.0)
    q25, q50 = (moving_receptance(POINT_BALLASTED, 0.0, 2 * np.pi * F, 0.0, 0.0, harmonics=j)
                for j in (25, 50))
    ratio = np.abs(q50 / stationary - 1) / np.abs(q25 / stationary - 1)
    np.testing.assert_allclose(ratio, 0.5, atol=0.02)
    assert np.max(np.abs((2 * q50 - q25) / stationary - 1)) < 2e-4


def test_loss_factor_damping_is_odd_in_frequency():
    # Hysteretic damping takes the sign of the fixed-frame frequency, so R(-f) = conj R(f) holds
    # for a loss-factor track as for a viscous one (at rest and at speed).
    pad = wr.Pad(stiffness=3.5e8, damping=0.0, loss_factor=0.25, length=0.15, springs=1)
    track = _on_ballast(pad, 140.0, wr.Ballast(stiffness=5e7, damping=0.0, loss_factor=1.0))
    f = np.array([30.0, 90.0, 700.0])
    for speed in (0.0, C400):
        plus = wr.track_receptance(track, f, speed=speed, harmonics=6)
        minus = wr.track_receptance(track, -f, speed=speed, harmonics=6)
        np.testing.assert_allclose(minus, np.conj(plus), rtol=1e-6)
    assert np.all(wr.track_receptance(track, f).imag < 0)  # the support dissipates


@pytest.mark.parametrize("name, area_cm2, inertia_cm4, kg_per_m", [
    ("60E1", 76.70, 3038.3, 60.21),  # EN 13674-1
    ("UIC54", 69.77, 2337.9, 54.77),  # EN 13674-1, as 54E1
    ("CHN60", 76.9, 3055.0, None),  # the paper's Table 1
])
def test_named_rails_have_the_sections_of_the_standards(name, area_cm2, inertia_cm4, kg_per_m):
    r = wr.Rail.named(name)
    assert math.isclose(r.area, area_cm2 * 1e-4, rel_tol=1e-12)
    assert math.isclose(r.inertia, inertia_cm4 * 1e-8, rel_tol=1e-12)
    assert r.density == 7850.0 and r.young == 2.1e11 and r.shear_coefficient == 0.4
    if kg_per_m is not None:
        # The standard's mass per metre is its area at 7850 kg/m^3, to the 0.01 kg/m it quotes.
        assert abs(r.mass_per_length - kg_per_m) <= 0.005
    else:
        assert r == wr.Track.paper().rail


def test_an_unknown_rail_name_lists_the_known_ones():
    with pytest.raises(ValueError, match=r"Rail\.named name.*'60E1', 'UIC54', 'CHN60'"):
        wr.Rail.named("UIC61")


def test_ballasted_track_is_the_documented_one():
    t = wr.Track.ballasted()
    assert t.rail == wr.Rail.named("60E1") and t.sleeper_spacing == 0.6
    assert t.pad.springs == 2 and t.sleeper.mass == 140.0 and t.ballast.stiffness == 5e7


@pytest.mark.parametrize("track", [
    BALLASTED,
    _on_ballast(wr.Pad(stiffness=2e8, damping=0.0, loss_factor=0.2, length=0.15, springs=1),
                150.0, wr.Ballast(stiffness=6e7, damping=1e4, loss_factor=0.5)),
])
def test_ballasted_track_round_trips_through_toml(track):
    text = track.to_toml()
    assert "[sleeper]" in text and "[ballast]" in text
    assert wr.Track.from_toml(text) == track


def test_slab_track_dict_is_unchanged_by_the_new_fields():
    # Cache keys and saved files of slab tracks stay what they were.
    d = wr.Track.paper().to_dict()
    assert set(d) == {"rail", "pad", "sleeper_spacing"}
    assert set(d["pad"]) == {"stiffness", "damping", "length", "springs"}


def test_a_ballast_loss_factor_left_out_of_a_file_is_zero():
    data = BALLASTED.to_dict()
    assert data["ballast"].pop("loss_factor") == 0.0
    assert wr.Track.from_dict(data) == BALLASTED


def test_toml_keys_are_strict():
    data = BALLASTED.to_dict()
    data["ballast"]["stifness"] = data["ballast"].pop("stiffness")
    with pytest.raises(ValueError, match="Track.ballast.*'stifness'.*did you mean 'stiffness'"):
        wr.Track.from_dict(data)
    data = BALLASTED.to_dict()
    del data["sleeper"]["mass"]
    with pytest.raises(ValueError, match=r"Track\.sleeper: missing key\(s\) mass"):
        wr.Track.from_dict(data)


POINT = wr.Pad(springs=1, length=0.15)


@pytest.mark.parametrize("make, field", [
    (lambda: wr.Sleeper(mass=0.0), "Sleeper.mass"),
    (lambda: wr.Sleeper(mass=-140.0), "Sleeper.mass"),
    (lambda: wr.Ballast(stiffness=0.0), "Ballast.stiffness"),
    (lambda: wr.Ballast(stiffness=-5e7), "Ballast.stiffness"),
    (lambda: wr.Ballast(damping=-1.0), "Ballast.damping"),
    (lambda: wr.Ballast(loss_factor=float("nan")), "Ballast.loss_factor"),
    (lambda: wr.Pad(loss_factor=-0.1), "Pad.loss_factor"),
    (lambda: wr.Pad(damping=0.0), "Pad.damping"),
    (lambda: wr.Rail.named("S49"), "Rail.named"),
    (lambda: wr.Track(pad=POINT, sleeper=wr.Sleeper()), "Track.ballast"),
    (lambda: wr.Track(pad=POINT, ballast=wr.Ballast()), "Track.sleeper"),
    (lambda: wr.Track(pad=POINT, sleeper=140.0, ballast=wr.Ballast()), "Track.sleeper"),
])
def test_bad_input_names_the_field(make, field):
    with pytest.raises(ValueError, match=field.replace(".", r"\.")):
        make()


def test_greens_function_is_the_stationary_impulse_response_along_the_moving_point():
    # The second route (an impulse has no duration, so G^R samples the stationary impulse
    # response along the moving point) on the ballasted track at 400 km/h; the two routes
    # band-limit differently along the path (as for the slab track): measured 1.5-3.3 %.
    gf = wr.rail_greens_function(BALLASTED, speed=C400, offsets=(0.0, 2.5), f_max_hz=4000.0,
                                 df_hz=4.0, harmonics=8)
    tau = np.linspace(0.0005, 0.02, 40)
    for x in (0.0, 2.5):
        for p in (0.3, 0.1):
            g1 = gf(x, p, tau)
            g2 = moving_point_impulse_response(BALLASTED, C400, x, p, tau, f_max_hz=4000.0,
                                               df_hz=4.0)
            assert np.abs(g1 - g2).max() < 0.05 * np.abs(g1).max()


def test_rail_greens_function_and_simulation_run_on_the_ballasted_track():
    L = BALLASTED.sleeper_spacing
    gf = wr.rail_greens_function(BALLASTED, speed=C400, f_max_hz=4000.0, df_hz=4.0, harmonics=8)
    assert np.all(np.isfinite(gf.g))
    sc = wr.Scenario(track=BALLASTED, speed=C400, distance=8 * L, f_max_hz=4000.0, df_hz=4.0,
                     harmonics=8, wheelsets=[wr.Axle(wheelset=wr.Wheelset.rigid(1105.2, 0.43))])
    res = wr.simulate(sc).isel(wheelset=0)
    force = res.contact_force.values
    assert np.all(np.isfinite(force)) and force[0] == 80e3
    # The sleepers' parametric excitation, small against the static load.
    dynamic = force[force.size // 2:] - 80e3
    assert 10.0 < np.abs(dynamic).max() < 0.2 * 80e3


@pytest.mark.slow
def test_a_response_that_outlasts_the_memory_is_refused_with_working_advice():
    # Point pads leave the rail's pinned-pinned vibration nearly undamped: at the paper's
    # 0.5 Hz the response has not died out within 1 s, and no finer grid within the probing
    # budget is offered as enough (the message used to suggest the df that had just failed).
    with pytest.raises(ValueError, match=r"df_hz = 0.5 Hz.*well below 0.5 Hz"):
        wr.rail_greens_function(POINT_BALLASTED, speed=C400, f_max_hz=4000.0, df_hz=0.5,
                                harmonics=8)
