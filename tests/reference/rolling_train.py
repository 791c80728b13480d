"""Brute-force reference for several rigid wheels rolling together over one finite FE track.

The track, its mesh, the absorbing ends, the Newmark operator and the Hertz spring are those of
:mod:`tests.reference.moving_wheel` (nothing of wheelrail's numerics is used).  What this module
adds is the *exact* coupling between wheels through the rail: every wheel's unit-force response
is solved at every step, so the rail displacement under wheel ``k`` is

    w_R,k = w_free,k + sum_l G_kl F_l,

with ``G_kl`` the instantaneous (within-step) rail flexibility between the two contact points,
and the contact forces of all wheels are solved together each step (a Gauss-Seidel sweep of the
scalar Hertz solve, which converges because ``|G_kl|`` for ``k != l`` is orders of magnitude below
``G_kk`` at any wheel spacing of a train).  The history coupling (waves that left one wheel in
earlier steps and reach another) is carried by the shared rail state, whatever the distance.

Wheels are given by their start positions ``a_k`` (m, the leading wheel at 0 above a sleeper,
trailing wheels at negative positions), each with its own mass (a half wheelset), static load and
radius.  The run starts from the static equilibrium of all wheels on the statically deflected
track (the superposition of each load's static deflection).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wheelrail._validate import positive

from .moving_wheel import RollingTrack, _band, _march, _newmark_factors, _positions, hertz_constant

__all__ = ["TrainRun", "simulate_rigid_wheels"]

@dataclass(frozen=True)
class TrainRun:
    """Result of :func:`simulate_rigid_wheels`, one row per wheel, one column per time step.

    ``time`` (s), ``position`` (m along the track, each wheel's contact point),
    ``contact_force`` (N, compression), ``rail_displacement`` and ``wheel_displacement`` (m,
    downwards, under the contact point), ``compression`` ``w_W - w_R + z`` (m).
    """

    time: np.ndarray
    position: np.ndarray
    contact_force: np.ndarray
    rail_displacement: np.ndarray
    wheel_displacement: np.ndarray
    compression: np.ndarray


def simulate_rigid_wheels(
    track,
    *,
    speed,
    starts,
    mass,
    radius,
    static_load,
    distance,
    dt,
    irregularity=None,
    element_length=0.65 / 32,
    buffer=20.0,
    absorber=20.0,
):
    """Rigid wheels at ``starts`` rolling together at ``speed`` over the finite FE track.

    Parameters
    ----------
    track : wheelrail.Track
        Only its rail, pad and sleeper spacing are read.
    speed : float
        Train speed (m/s).
    starts : sequence of float
        Each wheel's position at ``t = 0`` (m; 0 is above a sleeper, trailing wheels negative).
    mass, radius, static_load : float or sequence of float
        Per wheel (or one for all): mass (kg, a half wheelset), rolling radius (m) and static
        load (N).
    distance : float
        Distance rolled (m).
    dt : float
        Time step (s).
    irregularity : callable or None
        Rail height ``z(x)`` (m, positive = rail head higher), vectorised over ``x`` (m).
    element_length, buffer, absorber : float
        Mesh and end zones, as in :class:`tests.reference.moving_wheel.RollingTrack` (m); the
        buffers are measured from the last wheel's start and the first wheel's end.

    Returns
    -------
    TrainRun
    """
    speed = positive("speed", speed, "m/s")
    dt = positive("dt", dt, "s")
    starts = np.asarray(starts, dtype=float)
    n_w = starts.size
    mass, radius, load = (np.broadcast_to(np.asarray(v, dtype=float), (n_w,)).copy()
                          for v in (mass, radius, static_load))
    if np.any(mass <= 0) or np.any(load <= 0) or np.any(radius <= 0):
        raise ValueError("mass, radius and static_load must be positive")
    hertz = np.array([hertz_constant(r) for r in radius])
    # shift the mesh by whole bays so that the sleepers stay at multiples of L
    L = float(track.sleeper_spacing)
    shift = math.ceil(max(0.0, -starts.min()) / L - 1e-9) * L
    fe = RollingTrack(track, distance + shift + max(0.0, starts.max()),
                      element_length=element_length, buffer=buffer, absorber=absorber)
    t, travelled = _positions(speed, distance, dt)
    x = starts[:, None] + travelled[None, :]
    z = np.zeros_like(x) if irregularity is None else np.asarray(irregularity(x), dtype=float)
    if z.shape != x.shape or not np.all(np.isfinite(z)):
        raise ValueError("irregularity must return one finite height (m) per position")
    nsteps = t.size
    dofs = np.empty((n_w, nsteps, 4), dtype=np.int64)
    N = np.empty((n_w, nsteps, 4))
    flex = np.empty((n_w, nsteps))
    u0 = np.zeros(fe.ndof)
    for k in range(n_w):
        dofs[k], N[k], flex[k] = fe.load_points(x[k] + shift)
        u0 += fe.static(x[k, 0] + shift, load[k])[0]
    w_rail0 = np.array([N[k, 0] @ u0[dofs[k, 0]] + flex[k, 0] * load[k] for k in range(n_w)])
    w_wheel0 = w_rail0 - z[:, 0] + hertz * load ** (2.0 / 3.0)
    Lb, Ub = _newmark_factors(fe, dt)
    force, rail, whl = _march(Lb, Ub, _band(fe.M), _band(fe.C), dofs, N, flex, z, u0, w_wheel0,
                              dt, mass, load, hertz, True)
    force[:, 0], rail[:, 0], whl[:, 0] = load, w_rail0, w_wheel0
    return TrainRun(t, x, force, rail, whl, whl - rail + z)
