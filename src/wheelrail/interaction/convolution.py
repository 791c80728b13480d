"""Online evaluation of the rail's history convolutions while the contact equations are solved.

The rail displacement under wheelset ``k`` is a sum over *channels* ``c = (k, j, h)``: wheelset
``j``'s force convolved with the weights ``K_c`` of harmonic ``h`` and modulated by that
harmonic's phase at the observation time, ``Re[phase_h(t_n) sum_m K_c[m] f_j(n - m)]``.  The
force at step ``n`` is only known once step ``n`` is solved, so the convolution must be evaluated
*online*.  :class:`OnlineSchedule` does it by divide and conquer (a relaxed multiplication): solve
the first half of a block, add the first half's effect on the second half by one FFT
convolution over all channels at once, recurse into the second half.  Blocks of ``leaf`` steps are
solved directly by :func:`solve_block` (Numba), which also does the wheel recursion and the
contact equation.  Cost ``O(N log^2 N)`` for ``N`` steps; with a rail memory of ``L`` lags the
large blocks only need the last ``L`` inputs, so long runs cost ``O(N log L log N)``.
"""

from __future__ import annotations

import numba
import numpy as np
import scipy.fft


class OnlineSchedule:
    """The divide-and-conquer schedule over ``n_samples`` steps.

    Parameters
    ----------
    kernels : ndarray (n_channels, n_lags), complex
        Weights ``K_c[m]`` of every channel; lag 0 is never used here (the step solves it).
    source, target, harmonic : ndarray (n_channels,), int
        The wheelset whose force feeds a channel (``j``), the one it displaces (``k``) and the
        row of ``phase`` it is modulated by (``h``).
    phase : ndarray (n_harmonics, n_samples), complex
        Each harmonic's phase at each observation time.
    force, history : ndarray (n_wheelsets, n_samples)
        The forces the solver fills in, and the rail displacement from the history outside the
        block being solved, which the schedule adds to.
    leaf : int
        Steps solved directly per block (a power of two); ``leaf >= n_samples`` evaluates every
        convolution directly (``O(N^2)``, the reference the FFT route is tested against).
    """

    def __init__(self, kernels, source, target, harmonic, phase, force, history, leaf):
        self.kernels = kernels
        self.source = source
        self.harmonic = harmonic
        self.phase = phase
        self.force = force
        self.history = history
        self.n_samples = phase.shape[1]
        self.leaf = leaf
        n_lags = kernels.shape[1]
        self.cap = 1 << int(np.ceil(np.log2(max(n_lags - 1, 1))))  # >= the longest lag
        # Channels with the same (target, harmonic) share one output row: the kernels are laid
        # out densely as (row, source, lag), so a row's spectrum is one sum over the sources
        # before one inverse FFT per row.
        pairs, row = np.unique(np.stack([target, harmonic]), axis=1, return_inverse=True)
        self.row_harmonic = pairs[1]
        self.dense = np.zeros((pairs.shape[1], force.shape[0], n_lags), dtype=complex)
        self.dense[row.ravel(), source] = kernels
        self.select = np.zeros((force.shape[0], pairs.shape[1]))
        self.select[pairs[0], np.arange(pairs.shape[1])] = 1.0
        self._spectra: dict[int, np.ndarray] = {}

    def run(self, solve) -> None:
        """Call ``solve(lo, hi)`` on consecutive blocks, with the FFT contributions in between.

        The contributions are added to ``history``; ``solve`` fills ``force`` as it goes.
        """
        if self.leaf >= self.n_samples:
            solve(0, self.n_samples)
            return
        self._block(0, 1 << int(np.ceil(np.log2(self.n_samples))), solve)

    def _block(self, lo, hi, solve):
        if lo >= self.n_samples:
            return
        if hi - lo <= self.leaf:
            solve(lo, min(hi, self.n_samples))
            return
        mid = (lo + hi) // 2
        self._block(lo, mid, solve)
        if mid < self.n_samples:
            self._spread(mid, mid - lo)
        self._block(mid, hi, solve)

    def _spread(self, mid, half):
        """Add the effect of the forces on ``[mid - w, mid)`` on the outputs ``[mid, mid + w)``.

        ``w = min(half, cap)``: beyond the memory the older inputs no longer reach. The circular
        FFT of length ``2w`` gives exactly the lags ``1..2w-1`` needed, without wrap-around.
        """
        w = min(half, self.cap)
        spectra = self._spectra.get(w)
        if spectra is None:
            spectra = scipy.fft.fft(self.dense[..., : 2 * w], n=2 * w, axis=-1)
            self._spectra[w] = spectra
        x = scipy.fft.fft(self.force[:, mid - w : mid], n=2 * w, axis=1)
        rows = np.einsum("rjf,jf->rf", spectra, x)
        stop = min(mid + w, self.n_samples)
        y = scipy.fft.ifft(rows, axis=1)[:, w : w + stop - mid]
        phase = self.phase[self.row_harmonic, mid:stop]
        self.history[:, mid:stop] += self.select @ (phase * y).real


@numba.njit(cache=True)
def _contact_force(b, d, p0, c_hertz, linear, inv_k_lin, guess):
    """Solve ``b + d f = C (p0 + f)^(2/3)`` (Eq. A.18) for ``f``; return ``(f, in_contact)``.

    With ``F = p0 + f`` and ``e = b - d p0`` it reads ``e + d F = C F^(2/3)``; ``d < 0``, so there
    is one positive root if ``e > 0`` and none otherwise (contact lost, ``F = 0``).  In
    ``s = F^(1/3)``, ``phi(s) = -d s^3 + C s^2 - e`` is increasing and convex for ``s > 0``:
    Newton's method started at or above the root decreases monotonically onto it, which is the
    safeguard (the start is the warm guess if it lies above the root, else an upper bound).
    ``linear``: the spring ``C p0^(2/3) + f/k`` instead, a linear equation.
    """
    if linear:
        return (b - c_hertz * p0 ** (2.0 / 3.0)) / (inv_k_lin - d), True
    e = b - d * p0
    if e <= 0.0:
        return -p0, False
    s = guess ** (1.0 / 3.0) if guess > 0.0 else 0.0
    if s <= 0.0 or (-d * s + c_hertz) * s * s - e < 0.0:
        s = min(np.sqrt(e / c_hertz), (e / -d) ** (1.0 / 3.0))
    for _ in range(100):
        phi = (-d * s + c_hertz) * s * s - e
        slope = (-3.0 * d * s + 2.0 * c_hertz) * s
        step = phi / slope
        s -= step
        if step <= 1e-15 * s:
            break
    return s * s * s - p0, True


@numba.njit(cache=True)
def wheel_predict(modal, rigid, E, coef_a, amp, inv_mass, dt, f_prev):
    """Advance one wheel's recursion by a step with ``f_n = 0``; return the part known, m.

    The part known is the displacement before ``f_n``.  ``modal`` (n_modes,) and ``rigid`` (2,)
    are updated in place;
    :func:`wheel_commit` then adds ``f_n``'s share.
    """
    known = 0.0
    for s in range(modal.shape[0]):
        modal[s] = E[s] * modal[s] + coef_a[s] * f_prev
        known += amp[s] * modal[s].imag
    return known + inv_mass * (rigid[1] + dt * rigid[0] + dt * dt * f_prev / 3.0)


@numba.njit(cache=True)
def wheel_commit(modal, rigid, coef_b, dt, f_prev, f):
    """Add the new force ``f_n``'s share to the states advanced by :func:`wheel_predict`.

    Rigid states: ``v = int f`` and ``p = int (t - tau) f``, exact for a piecewise-linear force.
    """
    for s in range(modal.shape[0]):
        modal[s] += coef_b[s] * f
    v = rigid[0]
    rigid[0] = v + 0.5 * dt * (f_prev + f)
    rigid[1] = rigid[1] + dt * v + dt * dt * (f_prev / 3.0 + f / 6.0)


@numba.njit(cache=True)
def wheel_convolution(force, E, coef_a, coef_b, amp, inv_mass, inst, dt):
    """Compute ``int_0^{t_n} G^W(t_n - tau) f(tau) dtau`` (m) by the solver's recursion.

    ``f_n`` is the force history (N, ``f_0 = 0``, piecewise linear).
    """
    out = np.zeros(force.shape[0])
    modal = np.zeros(E.shape[0], dtype=np.complex128)
    rigid = np.zeros(2)
    for n in range(1, force.shape[0]):
        known = wheel_predict(modal, rigid, E, coef_a, amp, inv_mass, dt, force[n - 1])
        wheel_commit(modal, rigid, coef_b, dt, force[n - 1], force[n])
        out[n] = known + inst * force[n]
    return out


@numba.njit(cache=True)
def solve_block(lo, hi, force, history, kernels, source, target, harmonic, phase, inst_rail,
                static, rough, level, drift, c_hertz, p0, linear, inv_k_lin, E, coef_a, coef_b,
                amp, inv_mass, inst_wheel, dt, modal, rigid, w_rail, w_wheel, touching):
    """Solve the contact equations for steps ``lo..hi-1`` (A.15-A.18).

    The rail history from outside the block is in ``history``; inside the block it is summed
    directly.  The wheel states ``modal`` (n_wheelsets, n_modes) and ``rigid`` (n_wheelsets, 2)
    carry the exact recursion from step to step.  Step 0 is the static state (f = 0); the wheel
    displacement starts at ``level`` with velocity ``drift``.
    """
    n_ws = force.shape[0]
    n_ch, n_lags = kernels.shape
    rail = np.empty(n_ws)
    for n in range(max(lo, 1), hi):
        for k in range(n_ws):
            rail[k] = static[k, n] + history[k, n]
        first = max(lo, n - n_lags + 1)
        for c in range(n_ch):
            j = source[c]
            acc = 0.0j
            for i in range(first, n):
                acc += kernels[c, n - i] * force[j, i]
            rail[target[c]] += (phase[harmonic[c], n] * acc).real
        for k in range(n_ws):
            f_prev = force[k, n - 1]
            known = wheel_predict(modal[k], rigid[k], E[k], coef_a[k], amp[k], inv_mass[k], dt,
                                  f_prev)
            start = level[k] + drift[k] * n * dt
            b = start - known - rail[k] + rough[k, n]
            d = -(inst_wheel[k] + inst_rail[k, n])
            f, touch = _contact_force(b, d, p0[k], c_hertz[k], linear, inv_k_lin[k],
                                      p0[k] + f_prev)
            wheel_commit(modal[k], rigid[k], coef_b[k], dt, f_prev, f)
            force[k, n] = f
            w_rail[k, n] = rail[k] + inst_rail[k, n] * f
            w_wheel[k, n] = start - known - inst_wheel[k] * f
            touching[k, n] = touch
