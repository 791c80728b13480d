"""``wr.track_receptance`` for arrays of load positions and offsets.

The array call must give, entry by entry, what a loop of scalar calls gives (the reference
here), with the shape ``freq.shape + broadcast(load_position, offset).shape``; and the
stationary receptance must be reciprocal, ``R(x, xi) = R(xi, x)``, which checks the pairing of
positions and offsets independently of the loop.
"""

import numpy as np
import pytest

import wheelrail as wr
from wheelrail.track.moving import Quadrature

TRACK = wr.Track.paper()
L = TRACK.sleeper_spacing
FREQ = np.array([30.0, 120.0, 450.0, 1000.0, 2500.0])
POSITIONS = np.array([0.0, 0.2, 0.45])
OFFSETS = np.array([-0.7, 0.0, 0.4, 2.5])
C400 = wr.paper.kmh_to_ms(400.0)


def _scalar_loop(speed):
    """``out[f, i, k]`` for ``offset = OFFSETS[i]``, ``load_position = POSITIONS[k]``."""
    return np.stack([np.stack([wr.track_receptance(TRACK, FREQ, speed=speed, load_position=p,
                                                   offset=x) for p in POSITIONS], axis=-1)
                     for x in OFFSETS], axis=-2)


def test_stationary_arrays_equal_the_scalar_loop():
    got = wr.track_receptance(TRACK, FREQ, load_position=POSITIONS, offset=OFFSETS[:, None])
    assert got.shape == (FREQ.size, OFFSETS.size, POSITIONS.size)
    np.testing.assert_array_equal(got, _scalar_loop(0.0))


def test_moving_load_positions_at_one_offset_equal_the_scalar_loop():
    got = wr.track_receptance(TRACK, FREQ, speed=C400, load_position=POSITIONS, offset=0.4)
    expected = [wr.track_receptance(TRACK, FREQ, speed=C400, load_position=p, offset=0.4)
                for p in POSITIONS]
    np.testing.assert_array_equal(got, np.stack(expected, axis=-1))


def test_moving_offsets_agree_with_the_scalar_loop_to_the_quadrature_tolerance():
    got = wr.track_receptance(TRACK, FREQ, speed=C400, load_position=POSITIONS,
                              offset=OFFSETS[:, None])
    loop = _scalar_loop(C400)
    assert got.shape == loop.shape
    # Each call stops refining when its error estimates add up to rtol of its largest |Q_0|
    # (the driving point), so two calls can differ by twice that.
    driving = np.abs(wr.track_receptance(TRACK, FREQ, speed=C400, load_position=POSITIONS))
    bound = 2 * Quadrature().rtol * driving.max(axis=-1)
    assert np.all(np.abs(got - loop) <= bound[:, None, None])
    # the bound tells neighbouring offsets apart, so a mixed-up pairing would fail above
    assert np.abs(got[:, 1] - loop[:, 2]).max() > 10 * bound.max()


@pytest.mark.parametrize("speed", [0.0, C400])
def test_output_shape_is_frequencies_then_positions(speed):
    freq = FREQ[:4].reshape(2, 2)
    assert wr.track_receptance(TRACK, freq, speed=speed, load_position=POSITIONS).shape == (2, 2, 3)
    assert wr.track_receptance(TRACK, freq, speed=speed, offset=OFFSETS).shape == (2, 2, 4)
    assert wr.track_receptance(TRACK, 100.0, speed=speed, load_position=[[0.1], [0.2]],
                               offset=[0.0, 1.0, 2.0]).shape == (2, 3)
    assert wr.track_receptance(TRACK, freq, speed=speed, load_position=0.3).shape == (2, 2)
    assert wr.track_receptance(TRACK, freq, speed=speed, load_position=[]).shape == (2, 2, 0)


def test_stationary_receptance_is_reciprocal():
    # R(x = p + x', xi = p) = R(x = p, xi = p + x'): swap the load and the response point
    p = POSITIONS[None, :]
    x = OFFSETS[:, None]
    forward = wr.track_receptance(TRACK, FREQ, load_position=p, offset=x)
    backward = wr.track_receptance(TRACK, FREQ, load_position=p + x, offset=-x)
    scale = np.abs(forward).max()
    np.testing.assert_allclose(forward, backward, rtol=0, atol=1e-9 * scale)


def test_load_position_is_periodic_in_the_sleeper_spacing():
    here = wr.track_receptance(TRACK, FREQ, load_position=POSITIONS, offset=0.3)
    bays_on = wr.track_receptance(TRACK, FREQ, load_position=POSITIONS + 3 * L, offset=0.3)
    np.testing.assert_allclose(here, bays_on, rtol=1e-9)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"load_position": [0.1, np.nan]}, "load_position"),
        ({"offset": [0.0, np.inf]}, "offset"),
        ({"load_position": ["a"]}, "load_position"),
        ({"load_position": [0.1, 0.2], "offset": [0.0, 1.0, 2.0]}, "do not broadcast"),
    ],
)
def test_bad_positions_name_the_argument(kwargs, name):
    with pytest.raises(ValueError, match=name):
        wr.track_receptance(TRACK, FREQ, **kwargs)
