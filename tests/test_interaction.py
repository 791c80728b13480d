"""Time stepping of the wheel-rail equations (wr.simulate) at a coarse, fast resolution.

The rail's Green's function here has 4 Hz frequency steps (memory 0.125 s) and 8 harmonics, so
each one takes about a second; the paper-resolution checks are in test_interaction_convergence.
"""

import numpy as np
import pytest

import wheelrail as wr
from wheelrail.interaction.kernels import _interval_moments, rail_weights, wheel_recursion

TRACK = wr.Track.paper()
L = TRACK.sleeper_spacing
C400 = 400 / 3.6
RIGID = wr.Wheelset.rigid(1105.2, 0.43)
COARSE = dict(f_max_hz=4000.0, df_hz=4.0, harmonics=8)


def dip(centre_bay=8.5, depth=0.35e-3):
    """The paper's indentation (Eq. 14), centred at mid-span of bay ``centre_bay``."""
    return wr.Indentation(depth=depth, length=0.06, start=centre_bay * L - 0.03)


def scenario(axles, bays=12.0, **kw):
    return wr.Scenario(track=TRACK, distance=bays * L, wheelsets=axles,
                       **{"speed": C400, **COARSE, **kw})


@pytest.fixture(scope="module")
def impact():
    return wr.simulate(scenario([wr.Axle(wheelset=RIGID, roughness=[dip()])]))


def test_fft_online_convolution_equals_direct_sum():
    # The divide-and-conquer FFT route must reproduce the O(N^2) direct sums to round-off,
    # through loss of contact, for one and for two wheelsets.
    for axles in ([wr.Axle(wheelset=RIGID, roughness=[dip(3.5)])],
                  [wr.Axle(wheelset=RIGID, roughness=[dip(3.5)]),
                   wr.Axle(wheelset=RIGID, position=-2.5, roughness=[dip(3.5)])]):
        sc = scenario(axles, bays=5.0)
        fast = wr.simulate(sc, leaf_steps=8)
        direct = wr.simulate(sc, leaf_steps=1 << 12)
        assert sc.n_steps < 1 << 12
        assert not fast.in_contact.values.all()  # the check runs through loss of contact
        for name in ("contact_force", "rail_displacement", "wheel_displacement"):
            a, b = fast[name].values, direct[name].values
            assert np.abs(a - b).max() <= 1e-12 * np.abs(b).max(), name


def test_wheel_recursion_equals_direct_sum_of_exact_weights():
    # Second route: K_m = [G2((m+1)dt) - 2 G2(m dt) + G2((m-1)dt)]/dt, K_0 = G2(dt)/dt, from the
    # closed-form double integral of G^W, summed directly. Modes from 40 Hz (memory of seconds at
    # 0.1 % damping) to 3.9 kHz (lambda dt ~ 1.5).
    ws = wr.Wheelset.from_modes(1105.2, 0.43, [(40.0, 0.001, 2e-3), (905.0, 0.001, 1e-2),
                                               (3900.0, 0.01, -5e-2)], [])
    wg = wr.wheelset_greens_functions(ws)
    dt, n = 6.25e-5, 600
    t = np.arange(n) * dt
    force = 1e3 * np.sin(2 * np.pi * 700 * t) * np.exp(-t / 0.01) + 50.0 * t / t[-1]
    g2 = wg.contact(np.arange(n + 1) * dt, order=2)
    weights = np.empty(n)
    weights[0] = g2[1] / dt
    weights[1:] = (g2[2:] - 2 * g2[1:-1] + g2[:-2]) / dt
    direct = np.array([weights[: m + 1][::-1] @ force[: m + 1] for m in range(n)])
    recursive = wheel_recursion(wg, dt).convolve(force)
    assert np.abs(recursive - direct).max() <= 1e-9 * np.abs(direct).max()


def test_rail_weights_integrate_the_greens_function():
    gf = wr.rail_greens_function(TRACK, speed=C400, offsets=(0.0,), **COARSE)
    dt = 6.25e-5
    n = int(gf.tau_max / dt)
    weights = rail_weights(gf, 0.0, dt, n)
    # The stencil over the table samples equals evaluating the interpolant at every Gauss node
    # (for h >= 0; the weights of -h are their conjugates).
    falling, rising = _interval_moments(gf, 0.0, dt, np.arange(n))
    by_nodes = falling
    by_nodes[:, 1:] += rising[:, :-1]
    assert np.abs(weights[gf.harmonics:] - by_nodes).max() <= 1e-13 * np.abs(weights).max()
    assert np.array_equal(weights[: gf.harmonics], np.conj(weights[: gf.harmonics:-1]))
    # The hats add up to one, so the weights sum to the integral of g_h over the memory: the
    # steady response Q_h(0, f = 0) (up to the table's end and its small non-causal leak).
    q0 = gf.q[0, :, 0]
    assert np.abs(weights.sum(axis=1) - q0).max() < 5e-4 * np.abs(q0).max()


def test_contact_law_holds_and_contact_is_lost_and_regained(impact):
    res = impact.isel(wheelset=0)
    force = res.contact_force.values
    compression = (res.wheel_displacement - res.rail_displacement + res.irregularity).values
    touching = res.in_contact.values
    c = wr.hertz_constant(0.43)
    assert np.allclose(compression[touching], c * force[touching] ** (2 / 3), rtol=1e-9,
                       atol=1e-15)
    assert np.all(force[~touching] == 0.0)
    assert np.all(compression[~touching] < 0.0)  # wheel and rail apart: no force is right
    lost = np.flatnonzero(~touching)
    assert lost.size > 0 and touching[lost[-1] + 1:].all()  # contact regained after the dip
    assert force.max() > 2.5 * 80e3


def test_smooth_run_starts_in_the_static_state():
    res = wr.simulate(scenario([wr.Axle(wheelset=RIGID)])).isel(wheelset=0)
    f = res.contact_force.values - 80e3
    assert f[0] == 0.0
    later = f[f.size // 2:]
    amplitude = 0.5 * (later.max() - later.min())
    assert amplitude > 500.0  # the parametric excitation of the supports
    assert np.abs(f[1:3]).max() < 0.05 * amplitude


def test_linear_contact_matches_hertz_for_small_forces():
    # Parametric excitation only: the dynamic force is ~2 % of the static load, so the Hertz
    # law and its tangent at P0 give nearly the same force.
    runs = [wr.simulate(scenario([wr.Axle(wheelset=RIGID)], contact=c)) for c in
            ("hertz", "linear")]
    fh, fl = (r.contact_force.values[0] - 80e3 for r in runs)
    assert np.abs(fh - fl).max() < 0.03 * np.abs(fh).max()
    assert np.abs(fh - fl).max() > 0.0  # and they are not the same law


def test_two_wheelsets_see_the_same_primary_impact():
    # Front at 0 and rear at -2.5 m over one indentation: the rear passes it 2.5 m later at the
    # same place relative to the sleepers, so its primary impact equals the front's up to the
    # other wheelset's influence.  The dip sits far enough in for the start-up transients of
    # the two (which start at different places in a bay) to have died (alone, the two impacts
    # agree to 1e-4).  A memory of 0.25 s (df = 2 Hz) holds the whole run.
    one = dip(14.5)
    res = wr.simulate(scenario([wr.Axle(wheelset=RIGID, roughness=[one]),
                                wr.Axle(wheelset=RIGID, position=-2.5, roughness=[one])],
                               bays=22.0, df_hz=2.0))
    peaks = res.contact_force.max("time").values
    assert abs(peaks[1] - peaks[0]) < 0.015 * peaks[0]
    t_peak = res.time.values[res.contact_force.argmax("time").values]
    assert t_peak[1] - t_peak[0] == pytest.approx(2.5 / C400, abs=2 * 6.25e-5)
    # v_kj (k != j), the instantaneous weight 2.5 m away, is dropped as in the paper: no wave
    # crosses 2.5 m in one step, and what the band-limited table holds there is its ripple,
    # at the level of its non-causal leak (about 1 %) of the driving point's weight.
    assert res.attrs["rail_cross_coupling"] < 0.02


def test_dropped_transfer_terms_stay_within_their_bound():
    axles = [wr.Axle(wheelset=RIGID, roughness=[dip(6.5)]),
             wr.Axle(wheelset=RIGID, position=-2.5, roughness=[dip(6.5)])]
    sc = scenario(axles, bays=10.0)
    full = wr.simulate(sc, transfer_tolerance=0.0)
    lean = wr.simulate(sc, transfer_tolerance=1e-3)
    assert full.attrs["rail_channels_kept"] == full.attrs["rail_channels_total"] == 4 * 9
    assert lean.attrs["rail_channels_kept"] < full.attrs["rail_channels_kept"]
    assert lean.attrs["rail_dropped_bound"] <= 1e-3
    diff = np.abs(lean.contact_force - full.contact_force).max()
    assert diff < 1e-3 * float(full.contact_force.max())


def test_rail_memory_cut_is_smooth_and_small():
    # A run (0.14 s) longer than the Green's function's memory (0.125 s): the rail memory is
    # cut at 0.125 s or at 0.0625 s with a cos^2 fade; the impact peak moves by < 0.1 %.
    axles = [wr.Axle(wheelset=RIGID, roughness=[dip(22.5)])]
    long = wr.simulate(scenario(axles, bays=24.0))
    short = wr.simulate(scenario(axles, bays=24.0, rail_memory=0.0625))
    assert long.attrs["rail_memory_cut"] == 1 and short.attrs["rail_memory"] == pytest.approx(
        0.0625)
    peak = float(long.contact_force.max())
    assert abs(float(short.contact_force.max()) - peak) < 1e-3 * peak


def test_results_layout(impact):
    res = impact
    assert res.contact_force.dims == ("wheelset", "time")
    n = res.sizes["time"]
    assert np.allclose(res.time.values, np.arange(n) * res.attrs["dt"])
    assert res.attrs["dt"] == wr.Scenario.dt  # the default step
    assert np.allclose(res.position.values[0], C400 * res.time.values)
    assert res.sleeper_position.values[0] == 0.0
    assert np.allclose(np.diff(res.sleeper_position.values), L)
    assert res.sleeper_position.values[-1] <= res.position.values.max() + 1e-9
    for name in ("contact_force", "rail_displacement", "wheel_displacement", "irregularity"):
        assert res[name].attrs["units"] in ("N", "m")
    assert res.in_contact.dtype == bool
    assert res.static_load.values.tolist() == [80e3]
    attrs = res.attrs
    assert attrs["solver"] == "time-stepping" and attrs["contact"] == "hertz"
    assert attrs["rotating"] == 1 and attrs["speed"] == C400
    assert attrs["wheelrail_version"]
    again = wr.Scenario.from_toml(attrs["scenario"])
    assert again.to_dict() == wr.Scenario.from_toml(again.to_toml()).to_dict()
    assert again.wheelsets[0].roughness[0] == dip()


def test_scenario_round_trips_through_toml():
    sc = scenario([wr.Axle(wheelset=RIGID, position=0.0, static_load=75e3,
                           roughness=[dip(), wr.Smooth()]),
                   wr.Axle(wheelset=wr.Wheelset.from_modes(1000.0, 0.46, [(90.0, 0.01, 1e-3)],
                                                          [(90.0, 0.01, 5e-4)]),
                           position=-2.5)], contact="linear", rotating=False, rail_memory=0.1)
    back = wr.Scenario.from_toml(sc.to_toml())
    assert back.to_dict() == sc.to_dict()
    assert back.rail_memory == 0.1 and back.contact == "linear" and not back.rotating
    with pytest.raises(ValueError, match="unknown"):
        wr.Scenario.from_dict({**sc.to_dict(), "sped": 3.0})


class _Broken(wr.Excitation):
    """A rail irregularity with a gap (NaN) in its samples."""

    on = "rail"

    def height(self, x, radius=None):
        return np.where(np.asarray(x) > 1.0, np.nan, 0.0)


@pytest.mark.parametrize(
    "make, match",
    [
        (lambda: scenario([wr.Axle(wheelset=RIGID)], dt=2e-4), "dt"),
        (lambda: scenario([wr.Axle(wheelset=RIGID), wr.Axle(wheelset=RIGID)]), "same position"),
        (lambda: wr.Axle(wheelset=RIGID, static_load=0.0), "static_load"),
        (lambda: wr.Axle(wheelset=RIGID, static_load=-80e3), "static_load"),
        (lambda: scenario([wr.Axle(wheelset=RIGID)], speed=0.95 * TRACK.rail.shear_wave_speed),
         "speed"),
        (lambda: scenario([wr.Axle(wheelset=RIGID)], rail_memory=1.0), "rail_memory"),
    ],
)
def test_bad_scenarios_are_refused(make, match):
    with pytest.raises(ValueError, match=match):
        make()


def test_roughness_deeper_than_the_static_compression_needs_hertz():
    sc = scenario([wr.Axle(wheelset=RIGID, roughness=[dip()])], contact="linear")
    with pytest.raises(ValueError, match="hertz"):
        wr.simulate(sc)
    shallow = scenario([wr.Axle(wheelset=RIGID, roughness=[dip(depth=10e-6)])], contact="linear")
    assert wr.simulate(shallow).in_contact.values.all()


def test_non_finite_roughness_is_refused():
    with pytest.raises(ValueError, match="roughness"):
        wr.simulate(scenario([wr.Axle(wheelset=RIGID, roughness=[_Broken()])]))
