"""Checks of the several-wheel FE rolling reference (tests/reference/rolling_train.py)."""

import numpy as np
import pytest

import wheelrail as wr
from tests.reference.moving_wheel import indentation, simulate_rigid_wheel
from tests.reference.rolling_train import simulate_rigid_wheels

TRACK = wr.Track.paper()
L = TRACK.sleeper_spacing
BASE = {"speed": 400 / 3.6, "mass": 552.6, "radius": 0.43, "static_load": 80e3, "dt": 2.5e-5}


def test_one_wheel_is_the_single_wheel_reference_exactly():
    dip = indentation(0.35e-3, 0.06, 3.5 * L)
    one = simulate_rigid_wheel(TRACK, **BASE, distance=6 * L, irregularity=dip)
    many = simulate_rigid_wheels(TRACK, starts=[0.0], **BASE, distance=6 * L, irregularity=dip)
    assert not one.in_contact.all()  # the dip is deep enough to lift the wheel
    for name in ("contact_force", "rail_displacement", "wheel_displacement", "compression"):
        assert np.array_equal(getattr(many, name)[0], getattr(one, name)), name


def test_the_start_is_the_superposed_static_state():
    # two wheels a hair apart: the rail under them is deflected as under one load of 2 P0 (the
    # superposition of the two static solves against one solve)
    twin = simulate_rigid_wheels(TRACK, starts=[0.0, -1e-4], **BASE, distance=0.01)
    double = simulate_rigid_wheel(TRACK, **{**BASE, "static_load": 160e3}, distance=0.01)
    assert twin.rail_displacement[:, 0] == pytest.approx(double.rail_displacement[0], rel=1e-4)
