"""Stationary receptance of the periodic track by Floquet transfer matrices.

Between springs the rail obeys the homogeneous Timoshenko equations, written for the state
``y = (w, w', psi, psi')`` as ``y' = C(omega) y``; a segment of length ``l`` transfers the state
by ``expm(C*l)``.  A spring of complex stiffness ``s`` at ``x_s`` makes the shear force jump,
``w'`` by ``+s*w/kGA``; a unit downward force makes ``w'`` jump by ``-1/kGA``.  Under a sleeper
that pitches with an inertia of its own the pair's support is a matrix (the force at one spring
depends on the deflection at both) and the pair is crossed jointly
(:meth:`FloquetTrack.pitching_field`).  The product over
one bay is the cell transfer matrix; its eigenvalues ``mu`` (pairs ``mu, 1/mu``) are the Floquet
multipliers, and with pad damping exactly two have ``|mu| < 1``.  The response to a point force
in a cell is the unique combination of waves decaying away from that cell on either side.

This is exact (no truncation, no quadrature) and is the reference against which the moving-load
harmonics of :mod:`wheelrail.track.moving` are checked at ``c -> 0``.  Cells here run from one
mid-span to the next, ``[(n - 1/2)*L, (n + 1/2)*L)``, so a sleeper sits at each cell centre.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import expm

from .._validate import finite, finite_array
from .beam import beam_constants, wave_amplitudes
from .params import Track


def _state_matrix(track: Track, omega: np.ndarray) -> np.ndarray:
    """``C(omega)`` of the module docstring, shape ``(n_omega, 4, 4)``.

    With a rail loss factor both moduli carry ``1 + i eta_r sgn omega``
    (:meth:`Rail.modulus_factor`) and ``C`` is complex.
    """
    EI, kGA, rhoA, rhoI = beam_constants(track.rail)
    w2 = omega**2
    if track.rail.loss_factor != 0.0:
        factor = track.rail.modulus_factor(omega)
        EI, kGA = EI * factor, kGA * factor
        C = np.zeros(omega.shape + (4, 4), dtype=complex)
    else:
        C = np.zeros(omega.shape + (4, 4))
    C[..., 0, 1] = 1.0
    C[..., 1, 0] = -rhoA * w2 / kGA
    C[..., 1, 3] = 1.0
    C[..., 2, 3] = 1.0
    C[..., 3, 1] = -kGA / EI
    C[..., 3, 2] = (kGA - rhoI * w2) / EI
    return C


class FloquetTrack:
    """Floquet decomposition of the periodic track at a set of frequencies.

    Built once per frequency grid; :meth:`receptance` then gives ``R(x, xi, omega)`` on that grid
    for any pair of positions at the cost of a few 4x4 products per frequency.

    Parameters
    ----------
    track : the track
    omega : angular frequencies, rad/s, ``>= 0`` (1-D array)
    """

    def __init__(self, track: Track, omega: np.ndarray):
        check_track_scales(track)
        _check_bay_growth(track, omega)
        self.track = track
        self.omega = omega
        # (per frequency: a rail loss factor makes it complex)
        self.kGA = track.rail.shear_stiffness * track.rail.modulus_factor(omega)
        L = track.sleeper_spacing
        self.C = _state_matrix(track, omega)
        # expm(C*l) = V exp(lambda*l) V^-1 from one eigendecomposition per frequency; where that
        # basis is ill-conditioned (omega = 0 is defective, or the Timoshenko cut-off) expm is used.
        lam, vec = np.linalg.eig(self.C)
        with np.errstate(all="ignore"):
            good = np.linalg.cond(vec) < 1e8
        self._lam, self._vec, self._good = lam, vec, good
        self._vec_inv = np.where(good[:, None, None], np.linalg.inv(np.where(
            good[:, None, None], vec, np.eye(4))), 0.0)
        # Spring positions within the cell [-L/2, L/2), measured from its left edge.
        self.springs = np.sort(track.pad.offsets) + 0.5 * L
        support = track.support_matrix(omega)
        # Each spring's own support; a sleeper pitching with an inertia of its own also couples
        # the pair (S not diagonal).
        self.s, self.pair_coupling = support[..., 0, 0], support[..., -1, 0]
        self.pitching = len(self.springs) == 2 and bool(np.any(self.pair_coupling != 0.0))
        identity = np.broadcast_to(np.eye(4), omega.shape + (4, 4))
        if self.pitching:
            self.cell = self.pitching_field(identity, L)
        else:
            self.cell = self.propagate(identity, 0.0, L)
        mu, vec = np.linalg.eig(self.cell)
        order = np.argsort(np.abs(mu), axis=-1)
        mu = np.take_along_axis(mu, order, axis=-1)
        vec = np.take_along_axis(vec, order[..., None, :], axis=-1)
        stuck = np.abs(np.abs(mu[..., 1]) - 1.0) < 1e-12
        if np.any(stuck):
            raise ValueError(
                f"the track's Floquet waves could not be separated at "
                f"{omega[stuck][0] / (2 * np.pi):.6g} Hz: they neither grow nor decay over a "
                f"bay. {_unusual_inputs(track) or _more_damping(track)}"
            )
        self.mu_right, self.vec_right = mu[..., :2], vec[..., :2]  # decay towards +x
        self.mu_left, self.vec_left = mu[..., 2:], vec[..., 2:]  # decay towards -x

    def segment(self, length) -> np.ndarray:
        """``expm(C*length)`` for every frequency; ``length`` scalar or per-frequency array."""
        length = np.broadcast_to(np.asarray(length, dtype=float), self.omega.shape)
        out = (self._vec * np.exp(self._lam * length[:, None])[:, None, :]) @ self._vec_inv
        bad = ~self._good
        if np.any(bad):
            out[bad] = expm(self.C[bad] * length[bad, None, None])
        return out

    def propagate(self, y: np.ndarray, start, stop) -> np.ndarray:
        """Carry states ``y (..., 4, k)`` from ``start`` to ``stop`` (m from the cell's left edge).

        ``start``/``stop`` are scalars or per-frequency arrays with ``start <= stop``; springs at
        positions in ``[start, stop)`` act (a spring exactly at ``start`` is crossed).
        """
        start = np.broadcast_to(np.asarray(start, dtype=float), self.omega.shape)
        stop = np.broadcast_to(np.asarray(stop, dtype=float), self.omega.shape)
        here = start
        y = np.asarray(y, dtype=complex)
        for xs in self.springs:
            crossed = (xs >= start) & (xs < stop)
            to = np.where(crossed, xs, here)
            y = self.segment(to - here) @ y
            jump = np.where(crossed, self.s / self.kGA, 0.0)
            y[..., 1, :] += jump[..., None] * y[..., 0, :]
            here = to
        return self.segment(stop - here) @ y

    def pitching_field(self, y0, x: float, load: tuple[float, np.ndarray] | None = None):
        """Return the state at ``x`` (m from the cell's left edge) in a cell with a coupled pair.

        With the support matrix ``S = [[a, b], [b, a]]`` the force at one spring depends on the
        rail's deflection at both, so the pair is crossed jointly: by superposition, the state
        is the transfer of ``y0`` (``(..., 4, k)`` at the left edge), of the ``load`` (its
        position and its jump of the state, ``(..., 4, 1)``) and of the two springs' jumps of
        ``w'``, ``J = S u/kGA``; the deflections ``u`` at the springs include the first
        spring's own jump at the second, which leaves a 2x2 lower-triangular solve per
        frequency.  Springs before ``x`` act (a spring exactly at ``x`` does not) and a load at
        or before it, wherever both are in the cell (a load between the springs included).
        """
        first, second = self.springs
        same, coupling = self.s, self.pair_coupling

        def transfer(at: float):
            """Return the state at ``at`` carried from ``y0`` and the load."""
            y = self.segment(at) @ y0
            if load is not None and at >= load[0]:
                y = y + self.segment(at - load[0]) @ load[1]
            return y

        u0 = transfer(first)[..., 0, :]
        u1 = transfer(second)[..., 0, :]
        reach = self.segment(second - first)[..., 0, 1, None]  # u1 per unit jump at the first
        kGA = self.kGA[:, None]
        jump0 = (same[:, None] * u0 + coupling[:, None] * u1) / (kGA - coupling[:, None] * reach)
        jump1 = (coupling[:, None] * u0 + same[:, None] * (u1 + reach * jump0)) / kGA
        y = transfer(x)
        for xs, jump in ((first, jump0), (second, jump1)):
            if xs < x:
                y = y + self.segment(x - xs)[..., :, 1, None] * jump[..., None, :]
        return y

    def receptance(self, x, xi) -> np.ndarray:
        """Displacement at ``x`` per unit force at ``xi`` (m/N) per frequency; scalar positions."""
        L = self.track.sleeper_spacing
        # Shift both so that the load is in cell 0 (periodicity of the track).
        n_load = np.floor((xi + 0.5 * L) / L)
        xi_c = xi - n_load * L + 0.5 * L  # from the left edge of cell 0
        x_rel = x - n_load * L + 0.5 * L
        n_resp = int(np.floor(x_rel / L))
        x_c = x_rel - n_resp * L
        jump = np.zeros(self.omega.shape + (4, 1), dtype=complex)
        jump[..., 1, 0] = -1.0 / self.kGA
        if self.pitching:
            rhs = self.pitching_field(np.zeros_like(jump), L, (xi_c, jump))[..., 0]
        else:
            rhs = self.propagate(jump, xi_c, L)[..., 0]
        lhs = np.concatenate(
            [self.vec_right, -self.vec_left @ _diag(self.mu_left)], axis=-1
        )  # cell @ vec_left = vec_left @ diag(mu_left)
        coef = np.linalg.solve(lhs, rhs[..., None])[..., 0]
        beta, alpha = coef[..., :2], coef[..., 2:]
        if n_resp >= 1:
            y0 = self.vec_right @ (beta * self.mu_right ** (n_resp - 1))[..., None]
        else:
            y0 = self.vec_left @ (alpha * self.mu_left**n_resp)[..., None]
        if self.pitching:
            y = self.pitching_field(y0, x_c, (xi_c, jump) if n_resp == 0 else None)
        elif n_resp == 0 and x_c >= xi_c:
            # Inside the loaded cell, beyond the load: start from the load with its jump.
            y_at_load = self.propagate(self.vec_left @ alpha[..., None], 0.0, xi_c) + jump
            y = self.propagate(y_at_load, xi_c, x_c)
        else:
            y = self.propagate(y0, 0.0, x_c)
        return y[..., 0, 0]


# Largest growth of a wave over one bay that the transfer matrices carry: the receptance loses
# about eps*growth of relative accuracy (measured against the finite-element reference in
# tests/test_track_reliability.py: 2e-5 at a growth of 3e7, 4e-4 at 3e11).
_MOST_GROWTH = 1e9


def _decay_rate(track: Track, omega: np.ndarray) -> np.ndarray:
    """Return the decay rate (1/m) of the fastest-decaying wave along the track, per frequency.

    That is the free rail's evanescent wave, or the rail on its pads smeared over the bay (at low
    frequency).
    """
    EI = track.rail.bending_stiffness
    w = np.maximum(np.abs(omega), 1e-2)
    k, _ = wave_amplitudes(track.rail, w)
    # The larger of heave and pitch per spring is at most a row sum of |S|.
    per_spring = np.abs(track.support_matrix(w)).sum(axis=-1).max(axis=-1)
    pads = per_spring * len(track.pad.offsets) / track.sleeper_spacing
    return np.maximum(np.abs(k.imag).max(axis=-1), (pads / (4.0 * EI)) ** 0.25)


def _check_bay_growth(track: Track, omega: np.ndarray) -> None:
    """Refuse frequencies at which a wave grows beyond ``_MOST_GROWTH`` over one bay."""
    rate = _decay_rate(track, omega)
    L = track.sleeper_spacing
    worst = int(np.argmax(rate))
    if rate[worst] * L > math.log(_MOST_GROWTH):
        raise ValueError(
            f"{_unusual_inputs(track)}Track.sleeper_spacing = {L} m is too long for the "
            f"transfer-matrix receptance at {omega[worst] / (2 * np.pi):.6g} Hz: a rail wave "
            f"changes by e^{rate[worst] * L:.3g} over one bay, beyond the {_MOST_GROWTH:.0e} that "
            f"double precision carries; use sleeper_spacing <= "
            f"{math.log(_MOST_GROWTH) / rate[worst]:.3g} m at this frequency (or lower ones)"
        )


def check_track_scales(track: Track) -> None:
    """Refuse a track whose scales are a thousand times outside those of real tracks.

    Such a track (a unit slip, say) is named in the error: no receptance of it can be trusted.
    """
    absurd = _unusual_inputs(track, margin=1e3)
    if absurd:
        raise ValueError(absurd + "Check the units of the Rail and Pad parameters.")


def _unusual_inputs(track: Track, margin: float = 1.0) -> str:
    """Name the track's scales that are outside those of real tracks widened by ``margin``.

    The sentence (empty if there are none) lets an error caused by such an input say which it
    is.  A measured pad is checked at the smallest and the largest of its storage stiffnesses.
    """
    rail, pad, L = track.rail, track.pad, track.sleeper_spacing
    scales = [
        ("the rail's bar-wave speed sqrt(Rail.young/Rail.density)", "m/s",
         math.sqrt(rail.young / rail.density), 1e3, 1e4),
        ("the rail's shear-wave speed sqrt(shear_coefficient*shear/density)", "m/s",
         rail.shear_wave_speed, 3e2, 1e4),
    ]
    if pad.table is None:
        stiffnesses = {"Pad.stiffness": pad.stiffness}
    else:
        storage = pad.table.storage_stiffness
        stiffnesses = {"the smallest storage stiffness of Pad.table": min(storage),
                       "the largest storage stiffness of Pad.table": max(storage)}
    for name, k in stiffnesses.items():
        scales += [
            (f"the rail's bending stiffness against the pad's, "
             f"EI/({name}*Track.sleeper_spacing^3)", "", rail.bending_stiffness / (k * L**3),
             1e-3, 1e5),
            (f"the rail-on-pad frequency sqrt({name}/(rho*A*Track.sleeper_spacing))", "rad/s",
             math.sqrt(k / (rail.mass_per_length * L)), 1e1, 1e5),
        ]
    # Damping as the loss it gives at the rail-on-pad (sleeper-on-ballast) frequency: an absurd
    # one makes the support so stiff that a wave cannot cross a bay in double precision.
    rail_on_pad = math.sqrt(pad.stiffness / (rail.mass_per_length * L))
    losses = [("Pad.loss_factor", pad.loss_factor),
              ("the pad's viscous loss at the rail-on-pad frequency, Pad.damping*sqrt("
               "Pad.stiffness/(rho*A*Track.sleeper_spacing))/Pad.stiffness",
               pad.damping * rail_on_pad / pad.stiffness)]
    if pad.table is not None:
        losses.append(("the largest loss factor of Pad.table", max(pad.table.loss_factor)))
    if track.ballast is not None and track.sleeper is not None:
        ballast = track.ballast
        losses += [("Ballast.loss_factor", ballast.loss_factor),
                   ("the ballast's viscous loss at the sleeper-on-ballast frequency, "
                    "Ballast.damping*sqrt(Ballast.stiffness/Sleeper.mass)/Ballast.stiffness",
                    ballast.damping * math.sqrt(ballast.stiffness / track.sleeper.mass)
                    / ballast.stiffness)]
    scales += [(name, "", value, 0.0, 10.0) for name, value in losses]
    odd = [f"{name} is {value:.3g}{' ' + unit if unit else ''} (real tracks: {lo:g} to {hi:g})"
           for name, unit, value, lo, hi in scales if not lo / margin <= value <= hi * margin]
    return "The track is outside the range of real tracks: " + "; ".join(odd) + ". " if odd else ""


def _more_damping(track: Track) -> str:
    """Say what to raise when the track's waves are too little damped to be told apart."""
    if track.pad.table is None:
        return "Increase Pad.damping."
    return "Increase the loss factors of Pad.table."


def _diag(v: np.ndarray) -> np.ndarray:
    out = np.zeros(v.shape + (v.shape[-1],), dtype=v.dtype)
    idx = np.arange(v.shape[-1])
    out[..., idx, idx] = v
    return out


def stationary_receptance(track: Track, omega, x: float, xi: float) -> np.ndarray:
    """Receptance ``R(x, xi, omega)`` of the periodic track (m/N), exact.

    Parameters
    ----------
    track : the track
    omega : angular frequency(ies), rad/s; any sign (``R(-omega) = conj(R(omega))``), 0 allowed;
        the result has the shape of ``omega`` (a scalar for a scalar)
    x : response position along the track, m (sleepers at multiples of the spacing)
    xi : force position, m
    """
    omega = finite_array("omega", omega, "rad/s")
    shape = omega.shape
    omega = omega.ravel()
    negative = omega < 0
    if omega.size == 0:
        return np.empty(shape, dtype=complex)
    out = FloquetTrack(track, np.abs(omega)).receptance(finite("x", x, "m"), finite("xi", xi, "m"))
    return np.where(negative, np.conj(out), out).reshape(shape)
