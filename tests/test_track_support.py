"""The support constants the compiled kernels read (wheelrail.track.support), by name.

Each named slot holds the field it names, for every kind of support; the kernel parameters of the
moving-load quadrature put the support constants where the name says; and the bad inputs of
issue 22 (an absurd pad damping, no frequencies at rest) get a message that names the cause, or
the empty answer.
"""

import dataclasses

import numpy as np
import pytest

import wheelrail as wr
from wheelrail.track import support

BALLASTED = wr.Track.ballasted()


def test_each_named_slot_holds_the_field_it_names():
    track = dataclasses.replace(
        BALLASTED, pad=wr.Pad(stiffness=3.0e8, damping=2.0e4, length=0.15, loss_factor=0.1),
        sleeper=wr.Sleeper(mass=150.0, rotational_inertia=0.9),
        ballast=wr.Ballast(stiffness=6.0e7, damping=5.0e4, loss_factor=0.3))
    c = track.support_constants()
    d = track.pad.separation
    expected = {support.PAD_STIFFNESS: 1.5e8, support.PAD_DAMPING: 1.0e4, support.PAD_LOSS: 0.1,
                support.BALLAST_STIFFNESS: 3.0e7, support.BALLAST_DAMPING: 2.5e4,
                support.BALLAST_LOSS: 0.3, support.HEAVE_MASS: 75.0,
                support.PITCH_MASS: 2 * 0.9 / d**2, support.ON_SLEEPER: 1.0,
                support.TABLE_ROWS: 0.0}
    for index, value in expected.items():
        assert c[index] == pytest.approx(value, rel=1e-15)
    assert len(c) == support.TABLE  # no table rows
    assert support.has_own_pitch(c)
    assert not support.has_own_pitch(BALLASTED.support_constants())
    slab = wr.Track.paper().support_constants()
    assert slab[support.ON_SLEEPER] == 0.0 and slab[support.BALLAST_STIFFNESS] == 0.0


def test_a_measured_pad_table_sits_after_the_fixed_slots():
    rows = np.array([2.0, 50.0, 3000.0])
    pad = wr.Pad.measured(rows, [2e8, 2.5e8, 3e8], loss_factor=[0.2, 0.25, 0.3], length=0.15)
    c = dataclasses.replace(BALLASTED, pad=pad).support_constants()
    n = int(c[support.TABLE_ROWS])
    assert n == 3 and len(c) == support.TABLE + 3 * n
    np.testing.assert_allclose(c[support.TABLE:support.TABLE + n], np.log(2 * np.pi * rows))
    np.testing.assert_allclose(c[support.TABLE + n:support.TABLE + 2 * n], [1e8, 1.25e8, 1.5e8])
    np.testing.assert_allclose(c[support.TABLE + 2 * n:], [0.2, 0.25, 0.3])
    # the table's own rows are what the kernel returns there
    got = support.support_stiffness_of(2 * np.pi * rows, dataclasses.replace(
        BALLASTED, pad=pad, sleeper=None, ballast=None).support_constants())
    np.testing.assert_allclose(got, [1e8 * (1 + 0.2j), 1.25e8 * (1 + 0.25j), 1.5e8 * (1 + 0.3j)],
                               rtol=1e-14)


def test_the_kernel_parameters_carry_the_support_at_its_named_start():
    beam = (1.0, 2.0, 3.0, 4.0)
    c = BALLASTED.support_constants()
    p = support.kernel_parameters(beam, 0.6, 50.0, 7.0, 8.0, 0.02, c)
    assert tuple(p[[support.KERNEL_EI, support.KERNEL_KGA, support.KERNEL_RHOA,
                    support.KERNEL_RHOI]]) == beam
    assert (p[support.KERNEL_SPACING], p[support.KERNEL_SPEED], p[support.KERNEL_TAIL],
            p[support.KERNEL_TAIL_WIDTH], p[support.KERNEL_RAIL_LOSS]) == (0.6, 50.0, 7.0, 8.0,
                                                                           0.02)
    assert np.array_equal(p[support.KERNEL_SUPPORT:], c)


def test_an_absurd_pad_damping_is_named_not_blamed_on_the_spacing():
    # (before: "use sleeper_spacing <= 4.7e-06 m")
    for pad in (wr.Pad(damping=1e30), wr.Pad(loss_factor=1e30)):
        track = dataclasses.replace(wr.Track.paper(), pad=pad)
        for speed in (0.0, 10.0):
            with pytest.raises(ValueError, match="Pad.") as info:
                wr.track_receptance(track, [100.0], speed=speed)
            message = str(info.value)
            assert "outside the range of real tracks" in message
            assert "sleeper_spacing <=" not in message
            assert ("Pad.damping" in message) == (pad.damping == 1e30)


def test_an_absurd_ballast_damping_is_named():
    track = dataclasses.replace(BALLASTED, ballast=wr.Ballast(damping=1e30))
    with pytest.raises(ValueError, match="Ballast.damping"):
        wr.track_receptance(track, [100.0])


def test_the_ordinary_tracks_are_within_the_range_of_real_tracks():
    for track in (wr.Track.paper(), BALLASTED):
        assert np.isfinite(wr.track_receptance(track, [100.0])).all()


@pytest.mark.parametrize("speed", [0.0, 10.0])
def test_no_frequencies_give_an_empty_receptance_on_both_routes(speed):
    # (before: "attempt to get argmax of an empty sequence" at rest)
    track = wr.Track.paper()
    assert wr.track_receptance(track, [], speed=speed).shape == (0,)
    assert wr.track_receptance(track, [], speed=speed, load_position=[0.1, 0.2]).shape == (0, 2)
