"""Wheelsets close together: the contacts of a step are solved jointly (wr.simulate).

The instantaneous rail weight between two wheelsets (``v_kj`` of the paper's A.12, which the
paper drops) is kept: each step's contact equations are solved together, by Gauss-Seidel sweeps.
Checked against the several-wheel FE model (``tests/reference/rolling_train.py``, whose rail
couples the wheels exactly at any spacing): two rigid wheelsets (1105.2 kg, R = 0.43 m, 80 kN)
on a smooth rail, the paper's slab track, 200 km/h, 35 bays; the force extremes over the last
10 bays (the FE starts from rest, wheelrail on the static deflection with the drift velocity).

Measured (coarse Green's function: 4 kHz, 4 Hz steps, 8 harmonics; FE elements L/32,
dt = 2.5e-5 s): at 0.01 m the FE gives 71.8-87.3 kN (front) and 72.3-87.0 kN (rear); the joint
solve 73.0-88.4 and 72.8-88.0 kN; the old solve, which dropped the coupling, 75.6-85.2 and
75.7-84.7 kN (its force range 38 % short of the FE's).  The FE itself moves by up to 0.9 kN
from L/32 to L/64 elements at this spacing.  At 0.1 m and 0.3 m the coupling is 0.19 and 0.077
of the driving point's weight, and its effect on the extremes is about 0.1 kN of 4-6 kN.
"""

import numpy as np
import pytest

import wheelrail as wr
from tests.reference.rolling_train import simulate_rigid_wheels

TRACK = wr.Track.paper()
L = TRACK.sleeper_spacing
SPEED = 200 / 3.6
LOAD = 80e3
BAYS = 35.0
COARSE = dict(f_max_hz=4000.0, df_hz=4.0, harmonics=8)
RIGID = wr.Wheelset.rigid(1105.2, 0.43)


def pair(spacing, bays=BAYS, speed=SPEED, **kw):
    return wr.Scenario(track=TRACK, speed=speed, distance=bays * L,
                       wheelsets=[wr.Axle(RIGID), wr.Axle(RIGID, position=-spacing)],
                       **{**COARSE, **kw})


def late_extremes(force, position):
    """Each wheelset's (min, max) force (N) over the last 10 bays."""
    late = position[0] >= (BAYS - 10) * L
    return force[:, late].min(axis=1), force[:, late].max(axis=1)


def fe_extremes(spacing):
    fe = simulate_rigid_wheels(TRACK, speed=SPEED, starts=[0.0, -spacing], mass=552.6,
                               radius=0.43, static_load=LOAD, distance=BAYS * L, dt=2.5e-5)
    return late_extremes(fe.contact_force, fe.position)


@pytest.mark.slow
@pytest.mark.parametrize("spacing, share", [(0.01, 0.2), (0.1, 0.1), (0.3, 0.1)])
def test_close_wheelsets_match_the_several_wheel_fe_model(spacing, share):
    # The extremes within ``share`` of the FE's dynamic part (max - P0, P0 - min); at 0.01 m the
    # range max - min within 10 % of the FE's (the old solve: 38 % short).
    res = wr.simulate(pair(spacing))
    low, high = late_extremes(res.contact_force.values, res.position.values)
    fe_low, fe_high = fe_extremes(spacing)
    assert res.attrs["rail_cross_coupling_solved"] == 1
    np.testing.assert_allclose(high - LOAD, fe_high - LOAD, rtol=share)
    np.testing.assert_allclose(LOAD - low, LOAD - fe_low, rtol=share)
    np.testing.assert_allclose(high - low, fe_high - fe_low, rtol=0.1)


def test_the_joint_step_satisfies_every_contact_equation():
    # 1 cm apart the lag-0 cross weight is half the driving point's: the rail displacement
    # reported includes the other wheelset's force of the same step, and the Hertz law holds
    # at every step for both.
    res = wr.simulate(pair(0.01, bays=6.0))
    assert res.attrs["rail_cross_coupling"] > 0.5
    assert res.attrs["rail_cross_coupling_solved"] == 1
    c = wr.interaction.contact.hertz_constant(RIGID.radius)
    compression = (res.wheel_displacement - res.rail_displacement + res.irregularity).values
    np.testing.assert_allclose(compression, c * res.contact_force.values ** (2 / 3),
                               rtol=1e-9, atol=1e-9 * c * LOAD ** (2 / 3))


def test_joint_steps_match_the_direct_sums():
    # The coupled step inside the FFT schedule equals the O(N^2) direct sums.
    sc = pair(0.05, bays=4.0)
    fast = wr.simulate(sc, leaf_steps=8)
    direct = wr.simulate(sc, leaf_steps=1 << 12)
    assert sc.n_steps < 1 << 12
    a, b = fast.contact_force.values, direct.contact_force.values
    assert np.abs(a - b).max() <= 1e-10 * np.abs(b).max()
