"""Rotating flexible wheelset: Table 2, split resonances, receptances (Sections 2.2, 3.2, 3.4).

Run with ``-s`` to see the tables that the report quotes.
"""

from __future__ import annotations

import numpy as np
import pytest
from reference.rotor_beam import first_bending_pair
from reference.wheelset_direct import direct_receptance

from wheelrail.paper import TABLE_2, kmh_to_ms
from wheelrail.wheelset.flexible import FlexibleWheelset
from wheelrail.wheelset.rotating import PoleSet, order_poles, receptance_from_poles

#: Table 2 of the paper: (m, natural frequency at rest in Hz)
TABLE2 = [(row.m, row.f0_hz) for row in TABLE_2]


@pytest.fixture(scope="module")
def ws():
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("WHEELRAIL_CACHE_DIR", "off")
        model = FlexibleWheelset.paper()
        model.mesh  # noqa: B018 - build now, without touching the shared cache
    return model


def _match(ws, m, f):
    rows = [r for r in ws.resonance_pairs(kmh_to_ms(400)) if r.m == m]
    return min(rows, key=lambda r: abs(r.f0_hz - f))


def test_non_rotating_frequencies_against_table2(ws):
    print("\n m   paper (Hz)   ours (Hz)   difference")
    for m, f in TABLE2:
        ours = _match(ws, m, f).f0_hz
        print(f"{m:2d} {f:10.1f} {ours:11.1f} {100 * (ours / f - 1):+9.1f} %")
        assert abs(ours / f - 1) < (0.05 if f == 119.0 else 0.10)
    nat = ws.natural_frequencies()
    assert all(f <= 4000.0 for _, f in nat) and nat == sorted(nat, key=lambda x: x[1])


@pytest.mark.parametrize("kmh", [200.0, 400.0])
def test_split_resonances_follow_table2_pattern(ws, kmh):
    """Each m != 0 mode splits into a more damped lower and a less damped upper resonance, the
    split is smaller than 2*m*Omega_y; the m = 0 mode neither splits nor changes its damping."""
    omega_hz = kmh_to_ms(kmh) / ws.radius / (2 * np.pi)
    print(f"\n{kmh:.0f} km/h (Omega_y = {omega_hz:.2f} Hz)")
    print(" m  f0 (Hz) zeta0(%)  lower (Hz) zeta(%)    upper (Hz) (split) zeta(%)")
    for m, f in TABLE2:
        r = _match(ws, m, f)
        r = [x for x in ws.resonance_pairs(kmh_to_ms(kmh)) if x.f0_hz == r.f0_hz][0]
        split = r.f_upper_hz - r.f_lower_hz
        z0, zl, zu = 100 * r.zeta0, 100 * r.zeta_lower, 100 * r.zeta_upper
        print(
            f"{m:2d} {r.f0_hz:8.1f} {z0:7.3f}   {r.f_lower_hz:8.1f} {zl:.3f} "
            f"({100 * (zl / z0 - 1):+.0f}%)  {r.f_upper_hz:8.1f} ({split:.1f}) {zu:.3f} "
            f"({100 * (zu / z0 - 1):+.0f}%)"
        )
        assert r.zeta0 == pytest.approx(0.001, rel=1e-3)
        if m == 0:
            assert abs(r.f_lower_hz / r.f0_hz - 1) < 1e-3
            assert r.zeta_lower == pytest.approx(0.001, rel=2e-2)
            continue
        assert r.f_lower_hz < r.f0_hz < r.f_upper_hz
        assert 0.0 < split < 2 * m * omega_hz
        assert r.zeta_lower > 0.001 > r.zeta_upper
    # in rotation no resonance of the orders +-m is left at an m != 0 natural frequency, while the
    # m = 0 resonance stays where it was
    spin = ws.natural_frequencies(kmh_to_ms(kmh))
    for m, f in TABLE2:
        f0 = _match(ws, m, f).f0_hz
        near = [k for k, x in spin if abs(k) == m and abs(x / f0 - 1) < 1e-3]
        assert (len(near) > 0) == (m == 0), (m, f0, near)


@pytest.mark.parametrize("kmh", [0.0, 400.0])
@pytest.mark.parametrize("load", ["contact", "axle"])
def test_rigid_body_limit(ws, kmh, load):
    f = np.array([10.0, 15.0, 20.0, 30.0, 50.0, 70.0])
    rigid = -1.0 / (ws.half_mass * (2 * np.pi * f) ** 2)
    ratio = ws.receptance(f, speed=kmh_to_ms(kmh), load=load) / rigid
    print(f"\n{load} {kmh:.0f} km/h  Q/(-1/(m_w w^2)) at {f} Hz: {np.round(ratio.real, 4)}")
    # within 1 % up to 20 Hz; above, the first bending pair (93 Hz at 400 km/h) adds its
    # quasi-static flexibility (a few per cent at 50 Hz, largest for the axle-box load)
    assert np.all(np.abs(ratio[:3] - 1) < 0.01)
    assert np.all(np.abs(ratio[:5] - 1) < 0.08)


def test_negative_frequencies_give_the_conjugate(ws):
    f = np.linspace(10.0, 4000.0, 997)
    for load in ("contact", "axle"):
        speed = kmh_to_ms(400)
        q = ws.receptance(f, speed=speed, load=load)
        qn = ws.receptance(-f, speed=speed, load=load)
        assert np.max(np.abs(qn - np.conj(q))) < 1e-10 * np.max(np.abs(q))


@pytest.mark.parametrize("load", ["contact", "axle"])
def test_reduction_matches_direct_sparse_solves(ws, load):
    f = np.array([25.0, 150.0, 480.0, 1230.0, 2650.0, 3710.0])
    red = ws.receptance(f, speed=kmh_to_ms(400), load=load)
    direct = direct_receptance(ws, f, kmh_to_ms(400), load)
    err = np.abs(red / direct - 1)
    print(f"\n{load}: |reduced/direct - 1| at {f} Hz: {err}")
    assert np.all(err < 5e-3)


def test_modal_parameters_reproduce_the_peaks(ws):
    """Eq. (2) with the reduced model's (f_s, zeta_s, A_s) reproduces the imaginary part of the
    elastic receptance at every prominent resonance (Eq. (5) is written on the imaginary parts);
    the real part also carries the quasi-static flexibility of the modes above 4 kHz."""
    for kmh in (0.0, 400.0):
        modes = ws.modal_parameters(speed=kmh_to_ms(kmh))
        fs, zeta, A = modes.f_hz, modes.zeta, modes.A
        big = A > 0.05 * A.max()
        w = 2 * np.pi * fs[big]
        q2 = ws.receptance(fs[big], speed=kmh_to_ms(kmh)) + 1 / (ws.half_mass * w**2)
        ws_ = 2 * np.pi * fs
        eq2 = np.array([np.sum(A / (ws_**2 + 2j * zeta * ws_ * x - x**2)) for x in w])
        err = np.abs(eq2.imag / q2.imag - 1)
        print(f"\n{kmh:.0f} km/h: Im Eq.(2) vs FE at {np.round(fs[big])} Hz: {np.round(err, 4)}")
        assert np.all(err < 0.02)
        assert np.all((zeta > 0.0007) & (zeta < 0.0014))


def test_stress_stiffening_is_small_and_stiffening(ws):
    omega = kmh_to_ms(400) / ws.radius
    base = [(m, ws.reduced_order(m)) for m in range(ws.orders + 1)]
    rig = ws.reduced_order(1).rigid_factor("contact")
    f = np.array([3291.0 * 0.999, 1000.0, 2000.0])
    q = {}
    for flag in (True, False):
        sets = [s for m, red in base for s in order_poles(red, m, omega, 0.002, flag)]
        q[flag] = receptance_from_poles(sets, rig, omega, f, "contact")
    change = np.abs(q[True] / q[False] - 1)
    print(f"\nK_sigma changes Q^W at 400 km/h by {change} at {f} Hz")
    assert np.all(change < 0.05)


def test_rotor_beam_reference_agrees_on_the_first_bending_pair(ws):
    print("\n km/h  FE lower/upper (split)   beam backward/forward (split)")
    f0 = _match(ws, 1, 119.0)
    b0, _ = first_bending_pair(ws.geometry, 0.0)
    assert b0 == pytest.approx(f0.f0_hz, rel=0.10)
    for kmh in (200.0, 400.0):
        r = [x for x in ws.resonance_pairs(kmh_to_ms(kmh)) if x.f0_hz == f0.f0_hz][0]
        bb, bf = first_bending_pair(ws.geometry, kmh_to_ms(kmh) / ws.radius)
        fe_split, beam_split = r.f_upper_hz - r.f_lower_hz, bf - bb
        print(
            f"{kmh:5.0f}  {r.f_lower_hz:.1f}/{r.f_upper_hz:.1f} ({fe_split:.1f})      "
            f"{bb:.1f}/{bf:.1f} ({beam_split:.1f})   at rest FE {f0.f0_hz:.1f}, beam {b0:.1f}"
        )
        assert beam_split == pytest.approx(fe_split, rel=0.10)


@pytest.mark.slow
def test_order_convergence_10_vs_14():
    """Orders 11..14 add to Q^W only a frequency-independent real flexibility: the quasi-static
    compliance of higher orders under a point load (which grows without bound with M, like the
    local deformation under a point force; the Hertzian contact spring stands for it in the
    interaction model). The dynamic part converges at M = 10; Q^O (m = +-1 only) does not
    depend on M at all."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("WHEELRAIL_CACHE_DIR", "off")
        ws14 = FlexibleWheelset(orders=14)
        ws14.mesh  # noqa: B018 - build now
    omega = kmh_to_ms(400) / ws14.radius
    rig = {k: ws14.reduced_order(1).rigid_factor(k) for k in ("contact", "axle")}
    f = np.arange(10.0, 4000.0, 2.0)
    q = {}
    for M in (10, 14):
        sets = [s for m in range(M + 1)
                for s in order_poles(ws14.reduced_order(m), m, omega, 0.002, True)]
        q[M] = {k: receptance_from_poles(sets, rig[k], omega, f, k) for k in ("contact", "axle")}
    d = q[14]["contact"] - q[10]["contact"]
    scale = np.median(np.abs(q[14]["contact"]))
    dyn = np.max(np.abs(d - d.mean()))
    print(f"\nM = 10 -> 14 at 400 km/h: Q^W changes by a constant {d.mean():.3e} m/N "
          f"({100 * d.mean().real / scale:.1f} % of the median |Q^W| {scale:.2e}); the rest "
          f"varies by at most {dyn:.2e} m/N ({100 * dyn / scale:.2f} %); Q^O change "
          f"{np.max(np.abs(q[14]['axle'] - q[10]['axle'])):.1e}")
    assert d.mean().real > 0 and abs(d.mean().imag) < 1e-2 * d.mean().real
    assert dyn < 5e-3 * scale
    assert np.max(np.abs(q[14]["axle"] - q[10]["axle"])) == 0.0


@pytest.mark.parametrize(
    ("kwargs", "call", "match"),
    [
        ({"mesh_size": 0.1}, lambda w: w.receptance([100.0, 4000.0]), "mesh_size"),
        ({"mesh_size": 0.04, "orders": 2}, lambda w: w.receptance([100.0, 1000.0]), "orders"),
        ({}, lambda w: w.receptance([100.0], speed=-1.0), "speed"),
        ({}, lambda w: w.receptance([100.0], load="rail"), "load"),
        ({}, lambda w: w.receptance([0.0, 100.0]), "freq_hz"),
        ({"f_cut_hz": 5000.0}, lambda w: w.natural_frequencies(), "f_cut_hz"),
    ],
)
def test_bad_requests_raise_with_a_hint(kwargs, call, match, monkeypatch):
    monkeypatch.setenv("WHEELRAIL_CACHE_DIR", "off")
    with pytest.raises(ValueError, match=match):
        call(FlexibleWheelset(**kwargs))


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"orders": 0}, "orders"),
        ({"poisson": 0.6}, "poisson"),
        ({"mesh_size": -1.0}, "mesh_size"),
        ({"loss_factor": -0.1}, "loss_factor"),
    ],
)
def test_bad_parameters_are_rejected(kwargs, match):
    with pytest.raises(ValueError, match=match):
        FlexibleWheelset(**kwargs)


def test_built_model_is_cached_on_disk(tmp_path, monkeypatch):
    monkeypatch.setenv("WHEELRAIL_CACHE_DIR", str(tmp_path))
    small = {"mesh_size": 0.04, "orders": 3}
    first = FlexibleWheelset(**small)
    q1 = first.receptance([50.0, 500.0, 900.0], speed=kmh_to_ms(400))

    def no_rebuild(*args, **kwargs):
        raise AssertionError("the cached model should have been used")

    monkeypatch.setattr("wheelrail.wheelset.flexible.reduce_order", no_rebuild)
    again = FlexibleWheelset(**small)
    q2 = again.receptance([50.0, 500.0, 900.0], speed=kmh_to_ms(400))
    assert np.allclose(q1, q2)


def test_table2_data_is_transcribed_consistently():
    """The paper's Table 2 as data: zeta in (0, 1) (per cent converted), each pair brackets its
    non-rotating frequency and splits by less than 2*m*Omega_y (Section 3.4), m = 0 not at all.

    The one exception is in the paper itself: the last row, labelled m = 1 at 3797 Hz, splits by
    47 and 92 Hz, more than 2*Omega_y (41 and 82 Hz); as printed, its label or its split is off.
    """
    assert len(TABLE_2) == 10
    for row in TABLE_2:
        assert 0.0009 < row.zeta0 < 0.0011
        for kmh, pair, zetas in ((200.0, row.f200_hz, row.zeta200), (400.0, row.f400_hz,
                                                                     row.zeta400)):
            omega_hz = kmh_to_ms(kmh) / 0.43 / (2 * np.pi)
            assert all(0.0008 < z < 0.0012 for z in zetas)
            if row.m == 0:
                assert pair[0] == pair[1] and abs(pair[0] / row.f0_hz - 1) < 1e-3
            else:
                assert pair[0] < row.f0_hz < pair[1]
                within = pair[1] - pair[0] < 2 * row.m * omega_hz
                assert within == (row.f0_hz != 3797.0), row


def test_pole_set_gives_the_residues_of_the_load_asked_for():
    ps = PoleSet(order=2, branch=1, poles=np.array([1.0 + 0.1j, 2.0 + 0.2j]),
                 contact_residues=np.array([3.0j, 4.0j]), axle_residues=np.zeros(2, complex))
    assert ps.residues("contact") is ps.contact_residues
    assert ps.residues("axle") is ps.axle_residues
    with pytest.raises(ValueError, match="load"):
        ps.residues("wheel")
