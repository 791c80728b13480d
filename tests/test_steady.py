"""The Fourier-series steady state (interaction.steady) against independent evaluations."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest

import wheelrail as wr
from wheelrail.excitation import Excitation
from wheelrail.interaction.contact import hertz_constant
from wheelrail.interaction.steady import solve_harmonics, steady_state
from wheelrail.track.greens import band_limit
from wheelrail.track.moving import moving_harmonics

TRACK = wr.Track.paper()
L = TRACK.sleeper_spacing
SPEED = 400 / 3.6
RIGID = wr.Wheelset.rigid(1105.2, 0.43)


@dataclass(frozen=True)
class Cosine(Excitation):
    """Test irregularity ``amplitude*cos(2 pi x/wavelength + phase)`` on the rail or the wheel;
    on the wheel, ``order`` whole waves per revolution (a polygon), whatever ``wavelength``."""

    amplitude: float
    wavelength: float = 0.0
    order: int = 0
    phase: float = 0.0
    on: str = "rail"

    def height(self, x, radius=None):
        lam = 2 * math.pi * radius / self.order if self.order else self.wavelength
        return self.amplitude * np.cos(2 * math.pi * np.asarray(x) / lam + self.phase)


def scenario(axles, **kw):
    opts = {"track": TRACK, "speed": SPEED, "distance": 27 * L, "contact": "linear"}
    opts.update(kw)
    return wr.Scenario(wheelsets=axles, **opts)


def polygon(amplitude=0.06e-3, phase=0.0):
    return Cosine(amplitude, order=20, phase=phase, on="wheel")


def dynamic_amplitude(ds, k=0):
    f = ds.contact_force.values[k]
    return 0.5 * (f.max() - f.min())


def test_contact_constant_matches_the_paper():
    # Section 3.2: R = 0.43 m, P0 = 80 kN give a contact receptance of 6.58e-10 m/N.
    k_h = 1.5 * 80e3 ** (1 / 3) / hertz_constant(0.43)
    assert 1 / k_h == pytest.approx(6.58e-10, rel=2e-3)


def test_parametric_lines_at_multiples_of_the_sleeper_passing_frequency():
    harm = solve_harmonics(scenario([wr.Axle(RIGID)]))
    omega, force = harm.lines()
    f_s = SPEED / L
    big = np.abs(force[0]) > 1e-6 * np.abs(force[0]).max()
    ratio = omega[big] / (2 * math.pi * f_s)
    assert np.allclose(ratio, np.round(ratio), atol=1e-9)
    assert f_s == pytest.approx(170.94, abs=0.01)


def test_rail_displacement_equals_direct_synthesis_with_the_moving_receptance():
    """Second route: w^R_k(t) = sum_j sum_lines F_j e^{i W t} Q(a_k - a_j, a_j + c t, W), the
    receptance summed over its harmonics at the actual load position and computed at the signed
    line frequencies (no orbit bookkeeping, no use of the reality condition)."""
    axles = [wr.Axle(RIGID, 0.0, roughness=[polygon()]), wr.Axle(RIGID, -2.5, 70e3)]
    sc = scenario(axles, f_max_hz=1500.0, dt=2e-4)
    harm = solve_harmonics(sc)
    omega, force = harm.lines()
    inside = np.abs(omega) < 2 * math.pi * sc.f_max_hz
    om = omega[inside]
    # The same quadrature as the solver sees (its accuracy depends on the set of offsets).
    q = moving_harmonics(TRACK, SPEED, om, sc.offsets, sc.harmonics)
    rho = band_limit(np.abs(om) / (2 * math.pi), sc.f_max_hz, 0.05)
    js = np.arange(-sc.harmonics, sc.harmonics + 1)
    t = np.array([0.0013, 0.0177, 0.0402])
    got = harm.evaluate(t)
    for k in range(2):
        direct = np.zeros(len(t), dtype=complex)
        for j in range(2):
            x = sc.offsets.index(round(sc.positions[k] - sc.positions[j], 9))
            for i, ti in enumerate(t):
                phases = np.exp(-2j * np.pi * js * (sc.positions[j] + SPEED * ti) / L)
                receptance = q[:, :, x] @ phases
                direct[i] += np.sum(rho * receptance * force[j, inside] * np.exp(1j * om * ti))
        assert np.abs(direct.imag).max() < 1e-9 * np.abs(direct.real).max()
        np.testing.assert_allclose(got["rail"][k], direct.real, rtol=1e-9)


def test_contact_equation_holds_in_time():
    sc = scenario([wr.Axle(RIGID, roughness=[polygon()])])
    ds = steady_state(sc)
    k_h = 1.5 * 80e3 ** (1 / 3) / hertz_constant(0.43)
    lhs = ds.wheel_displacement - ds.rail_displacement + ds.irregularity
    rhs = hertz_constant(0.43) * 80e3 ** (2 / 3) + (ds.contact_force - 80e3) / k_h
    np.testing.assert_allclose(lhs.values, rhs.values, atol=1e-12 * float(abs(lhs).max()) + 1e-15)


def test_low_speed_force_is_the_wheel_mass_following_the_static_deflection():
    """Closed form as c -> 0: the rigid wheel rides the moving static deflection
    P0 Q(0, p, 0), so f = -m_w d^2/dt^2 [P0 Q(0, a + c t, 0)] + O(c^4); the error falls as c^2."""
    errors = []
    for c in (0.5, 1.0):
        # The band only needs to hold the harmonics J*c/L (11.5 Hz at 0.5 m/s) of the profile.
        f_max = 30 * c + 10
        sc = scenario([wr.Axle(RIGID)], speed=c, distance=L, f_max_hz=f_max, dt=0.5 / f_max)
        ds = steady_state(sc)
        p = ds.position.values[0]
        js = np.arange(-sc.harmonics, sc.harmonics + 1)
        ql = moving_harmonics(TRACK, c, [0.0], (0.0,), sc.harmonics)[0, :, 0]
        curvature = np.real(np.exp(-2j * np.pi * np.outer(p, js) / L) @ (
            -(2 * np.pi * js / L) ** 2 * ql))
        predicted = -RIGID.half_mass * c**2 * 80e3 * curvature
        f = ds.contact_force.values[0] - 80e3
        errors.append(np.abs(f - predicted).max() / np.abs(predicted).max())
    # The expansion parameter is m_w (J w_s)^2 over the track stiffness: 1 % at 0.5 m/s.
    assert errors[0] < 0.015
    assert errors[1] / errors[0] == pytest.approx(4.0, rel=0.1)


def test_linear_in_the_irregularity_amplitude():
    base = steady_state(scenario([wr.Axle(RIGID)])).contact_force.values
    one = steady_state(scenario([wr.Axle(RIGID, roughness=[polygon(0.02e-3)])]))
    two = steady_state(scenario([wr.Axle(RIGID, roughness=[polygon(0.04e-3)])]))
    d1 = one.contact_force.values - base
    d2 = two.contact_force.values - base
    assert np.abs(d1).max() > 100.0
    np.testing.assert_allclose(d2, 2 * d1, atol=1e-9 * np.abs(d2).max())


def test_shifting_the_train_by_one_bay_changes_nothing():
    wheel = [polygon()]
    ref = steady_state(scenario([wr.Axle(RIGID, 0.0, roughness=wheel),
                                 wr.Axle(RIGID, -2.5, roughness=wheel)]))
    moved = steady_state(scenario([wr.Axle(RIGID, L, roughness=wheel),
                                   wr.Axle(RIGID, L - 2.5, roughness=wheel)]))
    scale = dynamic_amplitude(ref)
    np.testing.assert_allclose(moved.contact_force.values, ref.contact_force.values,
                               atol=1e-6 * scale)


def test_rail_irregularity_period_is_found_and_shift_by_it_is_invariant():
    corr = Cosine(0.01e-3, wavelength=27 * L / 130)  # the paper's 27 bays = 130 waves
    harm = solve_harmonics(scenario([wr.Axle(RIGID, roughness=[corr])]))
    assert list(harm.bays.values()) == [27]
    ref = steady_state(scenario([wr.Axle(RIGID, roughness=[corr])]))
    moved = steady_state(scenario([wr.Axle(RIGID, 27 * L, roughness=[corr])]))
    np.testing.assert_allclose(moved.contact_force.values, ref.contact_force.values,
                               atol=1e-6 * dynamic_amplitude(ref))
    # ... while a shift by one bay moves the rail irregularity relative to the sleepers.
    other = steady_state(scenario([wr.Axle(RIGID, L, roughness=[corr])]))
    assert np.abs(other.contact_force.values - ref.contact_force.values).max() > 0.1 * (
        dynamic_amplitude(ref))


def test_two_wheelsets_interact_through_the_rail_and_superpose():
    def force(front_roughness, rear_roughness):
        axles = [wr.Axle(RIGID, 0.0, roughness=front_roughness),
                 wr.Axle(RIGID, -2.5, roughness=rear_roughness)]
        return steady_state(scenario(axles)).contact_force

    shifted = [polygon(phase=1.0)]
    smooth, front = force([], []), force([polygon()], [])
    rear, both = force([], shifted), force([polygon()], shifted)
    scale = float(np.abs(front - smooth).max())
    # 2.5 m apart, the smooth wheel feels the other's polygon through the rail (at 823 Hz the
    # rail's transfer receptance over 2.5 m is 80 % of the point receptance) ...
    assert float(np.abs(front - smooth)[1].max()) > 0.05 * scale
    # ... and the responses to the two polygons superpose.
    np.testing.assert_allclose((both - smooth).values, (front - smooth + rear - smooth).values,
                               atol=1e-9 * scale)


def test_wheelsets_far_apart_do_not_feel_each_other_at_low_frequency():
    """26 m apart the rail's transfer receptance at 100-200 Hz is 1e-9 of the point value: the
    response to a low-order polygon (order 2, 82 Hz) is that of the wheelset alone."""
    slow = [Cosine(0.05e-3, order=2, on="wheel")]

    def polygon_part(axles_with, axles_without):
        return (steady_state(scenario(axles_with)).contact_force.values[0]
                - steady_state(scenario(axles_without)).contact_force.values[0])

    alone = polygon_part([wr.Axle(RIGID, roughness=slow)], [wr.Axle(RIGID)])
    paired = polygon_part([wr.Axle(RIGID, 0.0, roughness=slow), wr.Axle(RIGID, -40 * L)],
                          [wr.Axle(RIGID, 0.0), wr.Axle(RIGID, -40 * L)])
    assert np.abs(alone).max() > 1e3
    np.testing.assert_allclose(paired, alone, atol=1e-3 * np.abs(alone).max())


def test_parametric_state_repeats_every_bay():
    harm = solve_harmonics(scenario([wr.Axle(RIGID)]))
    t = np.linspace(0.0, 0.02, 97)
    now = harm.evaluate(t)
    later = harm.evaluate(t + L / SPEED)
    for name in ("force", "rail", "wheel"):
        np.testing.assert_allclose(later[name], now[name], rtol=1e-10)


def test_indentation_is_refused_by_name():
    dent = wr.Indentation(depth=0.05e-3, length=0.06, start=10 * L)
    with pytest.raises(ValueError, match="Indentation"):
        steady_state(scenario([wr.Axle(RIGID, roughness=[dent])]))


def test_wheel_irregularity_not_repeating_every_revolution_is_refused():
    odd = Cosine(0.01e-3, wavelength=0.1, on="wheel")  # 27.0 waves per revolution is not whole
    with pytest.raises(ValueError, match="revolution"):
        steady_state(scenario([wr.Axle(RIGID, roughness=[odd])]))


def test_irregularity_deeper_than_the_static_compression_is_refused():
    with pytest.raises(ValueError, match="hertz"):
        steady_state(scenario([wr.Axle(RIGID, roughness=[polygon(0.1e-3)])]))


def test_bays_argument_is_checked():
    corr = Cosine(0.01e-3, wavelength=27 * L / 130)
    harm = solve_harmonics(scenario([wr.Axle(RIGID, roughness=[corr])]), bays=54)
    assert list(harm.bays.values()) == [54]
    with pytest.raises(ValueError, match="bays"):
        steady_state(scenario([wr.Axle(RIGID, roughness=[corr])]), bays=26)


def line_amplitudes(sc):
    """Single-sided amplitudes (N) of the force lines at f > 0, by frequency in Hz."""
    omega, force = solve_harmonics(sc).lines()
    up = omega > 0
    return omega[up] / (2 * math.pi), 2 * np.abs(force[0, up])


@pytest.mark.slow
def test_paper_parametric_case(paper_wheelset):
    """Paper Section 4.1 (Fig. 10): lines only at multiples of c/L = 171 Hz, the force largest
    near the sleepers and smallest near mid-span; rotation changes mainly the line at 2c/L
    (342 Hz), beside the rotating wheelset's resonance near 336 Hz."""
    forces = {}
    for rotating in (True, False):
        sc = scenario([wr.Axle(paper_wheelset)], distance=20 * L, rotating=rotating)
        ds = steady_state(sc)
        f, amp = line_amplitudes(sc)
        big = amp > 1e-6 * amp.max()
        assert np.allclose(f[big] / (SPEED / L), np.round(f[big] / (SPEED / L)), atol=1e-9)
        force = ds.contact_force.values[0]
        x = ds.position.values[0]
        at_max = (x[force.argmax()] + L / 2) % L - L / 2  # from the nearest sleeper
        at_min = x[force.argmin()] % L
        assert abs(at_max) < 0.15 * L
        assert abs(at_min - L / 2) < 0.1 * L
        forces[rotating] = dict(zip(np.round(f / (SPEED / L)).astype(int), amp, strict=True))
    change = {n: abs(forces[True][n] / forces[False][n] - 1) for n in range(1, 8)}
    assert max(change, key=change.get) == 2


@pytest.mark.slow
def test_paper_polygonisation_case(paper_wheelset):
    """Paper Section 4.2.1 (Fig. 11): order 20, 0.06 mm: the largest line at c/(2 pi R/20)
    (822.5 Hz for R = 0.43 m; the paper rounds to 823 Hz) with sidebands 823 +- n*171 Hz from
    the parametric excitation; small rotation effect (the rail dominates at 823 Hz)."""
    amps = {}
    for rotating in (True, False):
        sc = scenario([wr.Axle(paper_wheelset, roughness=[polygon()])], rotating=rotating)
        f, amp = line_amplitudes(sc)
        f_p = SPEED / (2 * math.pi * paper_wheelset.radius / 20)
        assert f[amp.argmax()] == pytest.approx(f_p, abs=1e-6)
        assert f_p == pytest.approx(823.0, abs=1.0)
        # Every other line is parametric (n*171 Hz, no larger than 0.9 kN) or a sideband
        # +-f_p + n*171 Hz; the largest sidebands are those of the paper (994, 651, 1166 Hz).
        def whole(x):
            return np.abs(x - np.round(x)) < 1e-9

        shift = (f - f_p) / (SPEED / L)
        sideband = whole(shift)
        parametric = whole(f / (SPEED / L))
        assert np.all(sideband | parametric | whole((f + f_p) / (SPEED / L)))
        assert amp[parametric].max() < 0.02 * amp.max()
        order = np.argsort(-np.where(sideband, amp, 0.0))[1:4]
        assert sorted(np.round(shift[order]).astype(int)) == [-1, 1, 2]
        amps[rotating] = amp.max()
    assert amps[True] == pytest.approx(amps[False], rel=0.01)


def test_dataset_has_the_results_layout():
    axles = [wr.Axle(RIGID, 0.0, roughness=[polygon()]), wr.Axle(RIGID, -2.5, 70e3)]
    sc = scenario(axles, contact="hertz", distance=5 * L)
    ds = steady_state(sc)
    assert ds.sizes["wheelset"] == 2 and ds.sizes["time"] == sc.n_steps + 1
    np.testing.assert_allclose(ds.time.values, np.arange(sc.n_steps + 1) * sc.dt)
    np.testing.assert_allclose(ds.position.values[1], -2.5 + SPEED * ds.time.values)
    np.testing.assert_allclose(ds.sleeper_position.values, np.arange(-3, 6) * L)
    np.testing.assert_allclose(ds.static_load.values, [80e3, 70e3])
    assert ds.attrs["solver"] == "fourier-series"
    assert ds.attrs["contact"] == "linear" and ds.attrs["scenario_contact"] == "hertz"
    assert ds.in_contact.dtype == bool and bool(ds.in_contact.all())
    for name in ("contact_force", "rail_displacement", "wheel_displacement", "irregularity"):
        assert ds[name].attrs["units"] in ("N", "m")
        assert np.isfinite(ds[name].values).all()


@pytest.mark.parametrize("bays", [10**9, None])
def test_a_period_too_long_to_sample_is_refused_before_any_allocation(bays):
    """bays=10**9 would sample 3.8e11 points (3 TB) at 188 per bay, even without a rail
    irregularity; the default search is bounded the same way."""
    import time

    from wheelrail import limits

    axles = [wr.Axle(RIGID, roughness=[Cosine(0.01e-3, wavelength=27 * L / 130)])]
    start = time.perf_counter()
    with limits.override(irregularity_samples=10_000 if bays is None else 20_000_000), \
            pytest.raises(ValueError, match=r"two rail periods of .* bays.*irregularity_samples"):
        steady_state(scenario(axles if bays is None else [wr.Axle(RIGID)]), bays=bays)
    assert time.perf_counter() - start < 1.0
