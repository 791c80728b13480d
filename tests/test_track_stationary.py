"""Stationary receptance of the periodic track: symmetries and Fig. 4 peaks."""

import hypothesis.strategies as st
import numpy as np
import pytest
from hypothesis import given, settings

import wheelrail as wr

TRACK = wr.Track.paper()
F = np.array([0.0, 1.0, 50, 190, 500, 940, 1000, 2000, 4000, 6000])


@pytest.mark.parametrize("track", [TRACK, wr.Track(pad=wr.Pad(springs=1))])
def test_reciprocity_and_periodicity_to_round_off(track):
    for x, xi in [(0.1, 1.5), (-3.1, 0.2), (0.325, 0.0)]:
        a = wr.track_receptance(track, F, load_position=xi, offset=x - xi)
        b = wr.track_receptance(track, F, load_position=x, offset=xi - x)
        c = wr.track_receptance(track, F, load_position=xi + 0.65, offset=x - xi)
        d = wr.track_receptance(track, F, load_position=xi - 3 * 0.65, offset=x - xi)
        assert np.allclose(a, b, rtol=1e-10, atol=0)
        assert np.allclose(a, c, rtol=1e-10, atol=0)
        assert np.allclose(a, d, rtol=1e-10, atol=0)


def test_negative_frequency_is_the_conjugate():
    r = wr.track_receptance(TRACK, F[1:])
    assert np.allclose(wr.track_receptance(TRACK, -F[1:]), np.conj(r), rtol=1e-12)


def test_static_deflection_is_real_and_continuous_in_frequency():
    r = wr.track_receptance(TRACK, [0.0, 1e-3, 0.1])
    assert abs(r[0].imag) < 1e-12 * abs(r[0])
    assert np.allclose(r, r[0], rtol=1e-6)


def test_single_spring_pad_is_stiffer_in_rotation_only():
    # At low frequency the pad pair and a point spring carry the same vertical load.
    pair = wr.track_receptance(TRACK, [0.0], load_position=0.0)
    point = wr.track_receptance(wr.Track(pad=wr.Pad(springs=1)), [0.0], load_position=0.0)
    assert np.isclose(pair, point, rtol=0.05)


def test_fig4_peaks_rail_on_pad_and_pinned_pinned():
    f = np.arange(100.0, 1200.0, 1.0)
    mag = np.abs(wr.track_receptance(TRACK, f))
    low = f < 400
    f_pad = f[low][np.argmax(mag[low])]
    high = f > 700
    f_pp = f[high][np.argmax(mag[high])]
    # paper Fig. 4: about 190 Hz and 940 Hz
    assert 170 <= f_pad <= 210
    assert 900 <= f_pp <= 980


@settings(max_examples=40, deadline=None)
@given(
    x=st.floats(-3.0, 3.0),
    xi=st.floats(-3.0, 3.0),
    f=st.floats(1.0, 5000.0),
    shift=st.integers(-5, 5),
)
def test_reciprocity_and_periodicity_hold_anywhere(x, xi, f, shift):
    a = wr.track_receptance(TRACK, [f], load_position=xi, offset=x - xi)
    b = wr.track_receptance(TRACK, [f], load_position=x, offset=xi - x)
    c = wr.track_receptance(TRACK, [f], load_position=xi + shift * 0.65, offset=x - xi)
    # Round-off is relative to the terms superposed, of the size of the driving-point
    # receptance, not to a transfer receptance near one of its zeros: at x = 0, xi = 1.742 m,
    # 1 Hz the real part crosses zero and |a - b| = 8e-22 m/N is 1.6e-9 of |a| (5e-13 m/N) but
    # 1e-13 of the driving point (8.4e-9 m/N).  A reciprocity or periodicity error of any size
    # that matters is far above both.
    scale = abs(wr.track_receptance(TRACK, [f], load_position=x, offset=0.0)[0])
    assert np.allclose(a, b, rtol=1e-9, atol=1e-9 * scale)
    assert np.allclose(a, c, rtol=1e-9, atol=1e-9 * scale)
    assert np.all(np.isfinite(a))
