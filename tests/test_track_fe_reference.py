"""The stationary track receptance against an independent finite-element reference.

``tests/reference/finite_track.py`` builds a long finite Timoshenko-beam track (exact-static
2-node elements, consistent mass with rotary inertia, discrete pad springs on nodes) and solves it
directly in the frequency domain.  Two end treatments:

* ``end="periodic"``: the exact dynamic stiffness of the semi-infinite periodic FE track (Bloch
  waves of one FE bay); the model is then exact for any length, and only the mesh matters;
* a graded absorbing layer (``absorbing_bays`` bays of rising rail loss factor) beyond ``bays``
  plain bays, closed by a damped semi-infinite beam on a smeared foundation: a "long finite track"
  with nothing periodic-analytic in it.  Near the pinned-pinned frequency the free waves of this
  track are so weakly damped by the pads that ~150+ plain bays are needed for 0.1 % (20 bays give
  errors of 20 % there, and ~1 % near the second one at ~2640 Hz); elsewhere 20 bays suffice.

The FE-only checks run always; the comparison with ``wheelrail.track_receptance`` is skipped
while that function does not exist.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

import wheelrail as wr

try:
    from reference.finite_track import (
        FiniteTrack,
        end_stiffness,
        fe_receptance,
        fe_static_deflection,
        timoshenko_element,
    )
except ImportError:  # pragma: no cover - depends on how pytest sets sys.path
    sys.path.insert(0, str(Path(__file__).parent))
    from reference.finite_track import (
        FiniteTrack,
        end_stiffness,
        fe_receptance,
        fe_static_deflection,
        timoshenko_element,
    )

PAPER = wr.Track.paper()
SINGLE = wr.Track(pad=wr.Pad(springs=1))
BALLASTED = wr.Track.ballasted()  # a spring pair on a heaving and pitching sleeper on ballast
BALLASTED_POINT = wr.Track(rail=BALLASTED.rail, pad=wr.Pad(stiffness=3.5e8, damping=3e4,
                           length=0.15, springs=1), sleeper=BALLASTED.sleeper,
                           ballast=BALLASTED.ballast, sleeper_spacing=0.6)
# A measured pad (a stiffening table with a loss factor rising with frequency) on the sleepers.
_ROWS_HZ = np.geomspace(2.0, 5000.0, 25)
_MEASURED_PAD = wr.Pad.measured(_ROWS_HZ, 2.5e8 * (_ROWS_HZ / 2.0) ** 0.1,
                                loss_factor=0.2 + 0.1 * np.sqrt(_ROWS_HZ / 5e3), length=0.15)
BALLASTED_MEASURED = wr.Track(rail=BALLASTED.rail, pad=_MEASURED_PAD, sleeper=BALLASTED.sleeper,
                              ballast=BALLASTED.ballast, sleeper_spacing=0.6)
TRACKS = {"pair": PAPER, "single": SINGLE, "ballasted-pair": BALLASTED,
          "ballasted-point": BALLASTED_POINT, "ballasted-measured": BALLASTED_MEASURED}
PERIODIC = dict(hmax=0.01, bays=2, absorbing_bays=0, end="periodic")  # Richardson by default
LAYER = dict(hmax=0.01, bays=200, absorbing_bays=40, eta_max=1.0, end="semi-infinite")
CHECK_F = np.array([20.0, 100, 186, 300, 500, 700, 930, 945, 960, 1000, 1500, 2000, 2640, 4000])
COMPARE_F = np.geomspace(20.0, 4000.0, 60)
CASES = {  # name: (load_position p, offset d)
    "mid-span": (0.325, 0.0),
    "above-sleeper": (0.0, 0.0),
    "transfer-1.3m": (0.325, 1.3),
}


def _rail(track):
    r = track.rail
    return r.bending_stiffness, r.shear_stiffness, r.mass_per_length, r.rotary_inertia


# ---------------------------------------------------------------------------------------------
# FE building blocks
def test_element_is_the_exact_static_timoshenko_element():
    EI, kGA, rhoA, rhoI = _rail(PAPER)
    lengths = np.array([0.005, 0.05, 0.325])
    K, M = timoshenko_element(lengths, EI, kGA, rhoA, rhoI)
    for l, Ke, Me in zip(lengths, K, M, strict=True):
        phi = 12 * EI / (kGA * l**2)
        c = EI / ((1 + phi) * l**3)
        ref = c * np.array(
            [
                [12, 6 * l, -12, 6 * l],
                [6 * l, (4 + phi) * l**2, -6 * l, (2 - phi) * l**2],
                [-12, -6 * l, 12, -6 * l],
                [6 * l, (2 - phi) * l**2, -6 * l, (4 + phi) * l**2],
            ]
        )
        np.testing.assert_allclose(Ke, ref, rtol=1e-9, atol=1e-9 * np.abs(ref).max())
        np.testing.assert_allclose(Me, Me.T, atol=1e-15)
        rigid = np.array([1.0, 0.0, 1.0, 0.0])  # unit translation: kinetic energy of rhoA*l
        assert rigid @ Me @ rigid == pytest.approx(rhoA * l, rel=1e-12)
        assert np.abs(Ke @ rigid).max() < 1e-6 * np.abs(Ke).max()  # rigid motion, no strain


@pytest.mark.parametrize("freq", [50.0, 300.0, 1500.0, 3500.0])
def test_semi_infinite_beam_end_against_wavenumber_integral(freq):
    """Two semi-infinite ends back to back = infinite beam on a foundation: compare its point
    receptance with (1/2pi) int H(beta) dbeta done by brute-force quadrature."""
    EI, kGA, rhoA, rhoI = _rail(PAPER)
    w = 2 * np.pi * freq
    a = 1 + 0.05j
    kf = (5.5e7 + 1j * w * 7535.0) / 0.65
    Ke = end_stiffness(w, EI * a, kGA * a, rhoA, rhoI, kf)
    T = np.diag([1.0, -1.0])
    R = np.linalg.inv(Ke + T @ Ke @ T)[0, 0]
    B = 1000.0
    b = np.linspace(-B, B, 1_000_001)
    D11 = kGA * a * b**2 - rhoA * w**2 + kf
    D22 = EI * a * b**2 + kGA * a - rhoI * w**2
    H = D22 / (D11 * D22 - (b * kGA * a) ** 2)
    integral = (np.trapezoid(H, b) + 2 / (kGA * a * B)) / (2 * np.pi)  # + analytic 1/beta^2 tail
    assert abs(R / integral - 1) < 1e-5


def test_periodic_end_is_symmetric():
    fe = FiniteTrack(PAPER, [0.325], hmax=0.01, bays=2, absorbing_bays=0, end="periodic")
    for f in (20.0, 500.0, 945.0, 3000.0):
        for side in (0, 1):
            fe._periodic_end(2 * np.pi * f, side)
            assert fe.last_end_asymmetry < 1e-10


# ---------------------------------------------------------------------------------------------
# FE properties
@pytest.mark.parametrize("track", [PAPER, SINGLE], ids=["pair", "single"])
def test_fe_reciprocity_and_periodicity(track):
    f = np.array([60.0, 186.0, 700.0, 945.0, 2500.0])
    pairs = [(0.325, 1.625), (0.1, -0.9), (0.0, 0.325)]
    for x, xi in pairs:
        fe = FiniteTrack(track, [x, xi], **{**PERIODIC, "hmax": 0.02})
        r1 = fe.receptance(f, x, xi)
        r2 = fe.receptance(f, xi, x)
        assert np.max(np.abs(r1 - r2) / np.abs(r1)) < 1e-10
        # periodicity: a separately meshed model, shifted by one bay
        L = track.sleeper_spacing
        fe2 = FiniteTrack(track, [x + L, xi + L], **{**PERIODIC, "hmax": 0.02})
        r3 = fe2.receptance(f, x + L, xi + L)
        assert np.max(np.abs(r3 - r1) / np.abs(r1)) < 1e-8


def test_fe_convergence_in_element_size():
    """Raw FE error falls like h^2; after Richardson extrapolation like h^4 (measured at the
    reference setting hmax = 1 cm with extrapolation: 2e-6 worst, at 945 Hz)."""
    f = CHECK_F
    opts = dict(bays=2, absorbing_bays=0, end="periodic")
    fine = fe_receptance(PAPER, f, 0.325, 0.325, hmax=0.01, **opts)  # the reference setting
    raw = {
        h: fe_receptance(PAPER, f, 0.325, 0.325, hmax=h, richardson=False, **opts)
        for h in (0.04, 0.02)
    }
    e40 = np.abs(raw[0.04] / fine - 1)
    e20 = np.abs(raw[0.02] / fine - 1)
    sel = e40 > 1e-6
    assert np.all(e40[sel] / e20[sel] > 3.0)  # ~4: second order
    assert np.max(e20) < 2e-2
    coarse = fe_receptance(PAPER, f, 0.325, 0.325, hmax=0.02, **opts)
    assert np.max(np.abs(coarse / fine - 1)) < 3e-4  # extrapolated 2 cm: 1e-4 at 945 Hz


@pytest.mark.slow
def test_fe_reference_setting_is_converged():
    f = CHECK_F
    opts = dict(bays=2, absorbing_bays=0, end="periodic")
    ref = fe_receptance(PAPER, f, 0.325, 0.325, hmax=0.01, **opts)
    fine = fe_receptance(PAPER, f, 0.325, 0.325, hmax=0.0025, **opts)
    assert np.max(np.abs(ref / fine - 1)) < 1e-5


def test_fe_single_spring_pinned_pinned_resonance_is_the_simply_supported_span():
    """With point springs at the sleepers, sin(pi x/L) never moves a spring: the track has an
    undamped mode at the first simply-supported Timoshenko frequency of one bay (940.517 Hz for
    Table 1), and the FE mid-span receptance peaks there (FE: 940.53 Hz)."""
    EI, kGA, rhoA, rhoI = _rail(SINGLE)
    b = np.pi / SINGLE.sleeper_spacing
    # det D(beta, omega) = 0 is a quadratic in omega^2
    a2 = rhoA * rhoI
    a1 = -(rhoA * (EI * b**2 + kGA) + rhoI * kGA * b**2)
    a0 = kGA * b**2 * (EI * b**2 + kGA) - (b * kGA) ** 2
    f_pp = np.sqrt(np.min(np.roots([a2, a1, a0]).real)) / (2 * np.pi)
    assert f_pp == pytest.approx(940.517, abs=1e-3)
    f = f_pp + np.array([-1.0, -0.1, -0.04, -0.02, 0.0, 0.01, 0.02, 0.04, 0.1, 1.0])
    a = np.abs(fe_receptance(SINGLE, f, 0.325, 0.325, **PERIODIC))
    assert abs(f[np.argmax(a)] - f_pp) < 0.03
    assert a.max() > 20 * max(a[0], a[-1])


@pytest.mark.parametrize("track", [PAPER, SINGLE], ids=["pair", "single"])
@pytest.mark.parametrize("x", [0.325, 0.0])
def test_fe_low_frequency_limit_is_the_static_deflection(track, x):
    static = fe_static_deflection(track, x, x, hmax=0.01, bays=60)  # long clamped elastic track
    low = complex(fe_receptance(track, 0.01, x, x, **PERIODIC))
    assert abs(low.real / static - 1) < 1e-5
    assert abs(low.imag) < 1e-4 * static
    lay = complex(fe_receptance(track, 0.01, x, x, **{**LAYER, "bays": 20}))
    assert abs(lay / static - 1) < 1e-5


def test_absorbing_layer_track_agrees_with_periodic_ends():
    """The long finite track with graded absorbing layers reproduces the exactly terminated
    model within 0.05 % (measured: 2.2e-4 worst, at 941 Hz, on a 0.5 Hz scan of 900-1000 Hz)."""
    f = CHECK_F
    ref = fe_receptance(PAPER, f, 0.325, 0.325, richardson=False, **PERIODIC)
    lay = fe_receptance(PAPER, f, 0.325, 0.325, richardson=False, **LAYER)
    assert np.max(np.abs(lay / ref - 1)) < 5e-4
    short = fe_receptance(PAPER, f, 0.325, 0.325, richardson=False, **{**LAYER, "bays": 20})
    # away from the pinned-pinned bands (~945 Hz, ~2640 Hz) a short track is enough
    far = (np.abs(f - 945) > 60) & (np.abs(f - 2640) > 200)
    assert np.max(np.abs(short / ref - 1)[far]) < 2e-3


@pytest.mark.slow
def test_absorbing_layer_length_independence():
    """Doubling the plain track length or the layer changes the mid-track result < 0.05 %."""
    f = np.array([100.0, 186, 500, 930, 940, 945, 950, 1000, 2000, 4000])
    base = fe_receptance(PAPER, f, 0.325, 0.325, richardson=False, **LAYER)
    for opts in ({"bays": 400}, {"absorbing_bays": 80}, {"eta_max": 0.5}):
        other = fe_receptance(PAPER, f, 0.325, 0.325, richardson=False, **{**LAYER, **opts})
        assert np.max(np.abs(other / base - 1)) < 5e-4, opts


# ---------------------------------------------------------------------------------------------
# wheelrail against the FE reference
def _production():
    fn = getattr(wr, "track_receptance", None)
    if fn is None:
        pytest.skip("wheelrail.track_receptance does not exist yet")
    return fn


def _outside_dips(ref, half_window=4, factor=0.3):
    """Mask of points not in a narrow anti-resonance dip: |R| >= factor * local median of |R|
    over the 2*half_window+1 neighbouring frequencies."""
    a = np.abs(ref)
    n = a.size
    med = np.array([np.median(a[max(0, i - half_window) : i + half_window + 1]) for i in range(n)])
    return a >= factor * med


def _compare(track, case, fe_options, freqs, tolerance=0.01):
    fn = _production()
    p, d = CASES[case]
    ref = fe_receptance(track, freqs, p + d, p, **fe_options)
    got = np.asarray(fn(track, freqs, speed=0.0, load_position=p, offset=d))
    keep = _outside_dips(ref)
    err = np.abs(got - ref) / np.abs(ref)
    mag = np.abs(np.abs(got) / np.abs(ref) - 1)
    bad = keep & ((err > tolerance) | (mag > tolerance))
    msg = "; ".join(
        f"{f:.1f} Hz: |wr|={abs(g):.4e} |fe|={abs(r):.4e} complex err {e:.2%}"
        for f, g, r, e in zip(freqs[bad], got[bad], ref[bad], err[bad], strict=True)
    )
    assert keep.sum() >= 0.8 * freqs.size, "too many points excluded as dips"
    assert not bad.any(), f"{case}: {msg}"


@pytest.mark.parametrize("track", list(TRACKS))
@pytest.mark.parametrize("case", list(CASES))
def test_stationary_receptance_matches_fe(track, case):
    """Measured (commit 222d9a3): max complex error 4.8e-6 (pair, point), 1.0e-5 (pair, 1.3 m
    transfer), 2.4e-5 (single spring), all at 2553 Hz / 4000 Hz, where the FE mesh dominates;
    excluded as a dip: 950.7 Hz for the single spring above a sleeper, nothing else.  The
    ballasted tracks (sleepers as FE degrees of freedom, heave and pitch under a pair): max
    complex error 3.7e-6 (pair, point receptances), 9.6e-6 (pair, transfer), 1.1e-5 (point
    pad), at 2793 Hz / 4000 Hz; excluded as a dip: 1137.8 Hz for the point pad above a sleeper.
    The measured (table) pad on the sleepers: 4.4e-6, 5.2e-6, 9.7e-6 at 3055 Hz / 4000 Hz;
    excluded as a dip: 1137.8 Hz above a sleeper.  Held to 5e-5, twice the worst of these."""
    _compare(TRACKS[track], case, PERIODIC, COMPARE_F, tolerance=5e-5)


@pytest.mark.slow
@pytest.mark.parametrize("track", ["pair", "single", "ballasted-pair"])
@pytest.mark.parametrize("case", list(CASES))
def test_stationary_receptance_matches_long_fe_track(track, case):
    """The same against the long finite track with absorbing layers (no Bloch analysis); the
    ballasted point pad (passes too, 80 s more) is left to the periodic-end comparison."""
    _compare(TRACKS[track], case, LAYER, COMPARE_F)
