"""Time-domain moving Green's function of the rail ``G^R(x', p, tau)`` (paper Eq. 1, MODEL.md 1.6).

Eq. (1) transforms over the load frequency with the load position ``p`` held fixed, so

    G^R(x', p, tau) = sum_j exp(-2*pi*i*j*p/L) g_j(x', tau),
    g_j(x', tau)    = int Q_j(x', f) exp(2*pi*i*f*tau) df   over |f| <= f_max.

Meaning: the displacement at ``p + x'`` at time ``tau`` due to a unit impulse (1 N s) applied at
``p - c*tau`` at time 0; ``p`` is where the moving frame is when the response is *observed*.
With this definition the paper's Eq. (7) holds as printed.

Storage and evaluation.  Only the harmonics ``g_j`` are stored (for ``0 <= tau < 1/(2*df)``, on
a grid ``oversample`` times finer than ``1/(2*f_max)`` by zero padding the spectrum), together
with the ``Q_j(x', f >= 0)`` they came from.  At ``x' = 0`` the response jumps at ``tau = 0+``
by the shear-wave step ``1/(2*sqrt(rhoA*kGA))``; that step is split off analytically before the
transform and added back exactly, so it leaves no ripple.  Between samples ``g_j`` is
interpolated by Keys' cubic convolution (third-order accurate; at the default oversampling of 4
its error is checked in the tests against the direct Fourier sum).  The frequency range is
truncated with a rectangular window as in the paper except for a short ``cos^2`` roll-off over
the top 5 % (``taper``); what leaks to ``tau < 0`` is recorded in
:attr:`RailGreensFunction.noncausal`, and :meth:`RailGreensFunction.__call__` returns the causal
model's zero there.

Second route (:func:`moving_point_impulse_response`): an impulse has no duration, so
``G^R(x', p, tau) = g_stat(x = p + x', xi = p - c*tau, tau)``, the stationary impulse response
(inverse transform of the exact transfer-matrix receptance) sampled along the moving point.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .. import cache
from .._validate import finite_array, non_negative, positive
from .moving import Quadrature, check_speed, moving_harmonics
from .params import Track
from .stationary import FloquetTrack

_SCHEMA = 3  # bump when the meaning or layout of the cached table changes
_STEP_DECAY = 2e-3  # s, decay time of the analytic step split off the coincident-point response


def _shear_step(track: Track) -> float:
    """Jump of the point impulse response at 0+, m/(N s): the shear wave of a Timoshenko rail."""
    return 0.5 / math.sqrt(track.rail.mass_per_length * track.rail.shear_stiffness)


@dataclass(frozen=True, eq=False)
class RailGreensFunction:
    """``G^R(x', p, tau)`` of the module docstring, for a fixed set of offsets ``x'``.

    Build it with :func:`rail_greens_function`.  Units: m/(N s); positions in m, times in s.
    """

    track: Track
    speed: float
    offsets: tuple[float, ...]
    f_max_hz: float
    df_hz: float
    harmonics: int
    tau_step: float
    g: np.ndarray = field(repr=False)  # (n_harmonics, n_offsets, n_tau) complex, tau = k*tau_step
    q: np.ndarray = field(repr=False)  # (n_freq, n_harmonics, n_offsets) complex, f = k*df >= 0
    noncausal: np.ndarray = field(repr=False)  # per offset: max|G(tau < 0)| / max|G(tau >= 0)|

    @property
    def tau_max(self) -> float:
        """Longest delay held, s (half the period ``1/df`` of the discrete transform)."""
        return 0.5 / self.df_hz

    @property
    def js(self) -> np.ndarray:
        """The harmonic indices ``j``."""
        return np.arange(-self.harmonics, self.harmonics + 1)

    @property
    def freq_hz(self) -> np.ndarray:
        """Frequencies of :attr:`q`, Hz."""
        return np.arange(self.q.shape[0]) * self.df_hz

    def offset_index(self, offset: float) -> int:
        """Index of ``offset`` among :attr:`offsets` (ValueError if it was not computed)."""
        hits = np.flatnonzero(np.abs(np.asarray(self.offsets) - offset) < 1e-9)
        if len(hits) == 0:
            raise ValueError(
                f"offset {offset} m was not computed; this Green's function has offsets "
                f"{self.offsets}: pass it in `offsets` when building it"
            )
        return int(hits[0])

    def phases(self, load_position) -> np.ndarray:
        """``exp(-2*pi*i*j*p/L)`` for every harmonic, shape ``p.shape + (n_harmonics,)``."""
        p = np.asarray(load_position, dtype=float)[..., None]
        return np.exp(-2j * np.pi * self.js * p / self.track.sleeper_spacing)

    def harmonic(self, offset: float, tau) -> np.ndarray:
        """``g_j(x', tau)``, shape ``tau.shape + (n_harmonics,)``; 0 for tau < 0."""
        tau = finite_array("tau", tau, "s")
        if np.any(tau > self.tau_max):
            raise ValueError(
                f"tau up to {tau.max():.4g} s requested but the frequency step df_hz = "
                f"{self.df_hz} resolves only {self.tau_max:.4g} s; use df_hz <= "
                f"{0.5 / tau.max():.4g}"
            )
        table = self.g[:, self.offset_index(offset), :]
        out = _keys_cubic(table, tau / self.tau_step)
        return np.where((tau < 0)[..., None], 0.0, out)

    def __call__(self, offset: float, load_position, tau) -> np.ndarray:
        """``G^R(x', p, tau)``, m/(N s); ``load_position`` and ``tau`` broadcast."""
        tau = np.asarray(tau, dtype=float)
        p = np.asarray(load_position, dtype=float)
        tau, p = np.broadcast_arrays(tau, p)
        return np.real(np.sum(self.harmonic(offset, tau) * self.phases(p), axis=-1))

    def static(self, offset: float, load_position) -> np.ndarray:
        """``Q(x', p, 0)``: deflection per newton of a constant load moving at ``speed``, m/N."""
        q0 = self.q[0, :, self.offset_index(offset)]
        return np.real(self.phases(load_position) @ q0)

    def receptance(self, offset: float, load_position) -> np.ndarray:
        """``Q(x', p, f)`` on :attr:`freq_hz` (f >= 0), m/N."""
        return self.q[:, :, self.offset_index(offset)] @ self.phases(load_position)

    def check_time_step(self, dt: float) -> float:
        """Refuse a solver time step that cannot represent the content up to ``f_max_hz``."""
        dt = positive("dt", dt, "s")
        if dt > 0.5 / self.f_max_hz:
            raise ValueError(
                f"dt = {dt} s cannot resolve the rail Green's function up to f_max_hz = "
                f"{self.f_max_hz} Hz; use dt <= {0.5 / self.f_max_hz:.4g} s"
            )
        return dt


def rail_greens_function(
    track: Track,
    speed: float,
    offsets=(0.0,),
    *,
    f_max_hz: float = 4000.0,
    df_hz: float = 0.5,
    harmonics: int = 15,
    duration: float | None = None,
    oversample: int = 4,
    taper: float = 0.05,
    quadrature: Quadrature | None = None,
) -> RailGreensFunction:
    """Compute (or load from the cache) the rail's time-domain moving Green's function.

    Parameters
    ----------
    track : the track
    speed : train speed c, m/s (0 allowed: the stationary impulse response at a fixed point)
    offsets : the offsets ``x'`` (m) needed, e.g. ``a_k - a_j`` for every pair of wheelsets
    f_max_hz : highest load frequency, Hz (the paper: 4000)
    df_hz : frequency step, Hz (the paper: 0.5); the Green's function is held for
        ``tau < 1/(2*df_hz)``
    harmonics : J, harmonics ``j = -J..J`` of the load position (the paper: 15)
    duration : longest delay the caller needs, s; refused if ``df_hz`` cannot resolve it
    oversample : time samples per ``1/(2*f_max_hz)``
    taper : fraction of ``f_max_hz`` below it over which the spectrum rolls off as ``cos^2``
        before the transform; 0 gives the paper's rectangular window.  The roll-off keeps the
        Gibbs ripple of the wave fronts from leaking to ``tau < 0`` (at ``x' = 5 m`` about 1.1 %
        of the peak with the rectangular window, 0.9 % with the default)
    quadrature : wavenumber quadrature for the ``Q_j``
    """
    speed = non_negative("speed", speed, "m/s")
    check_speed(track, speed)
    f_max_hz = positive("f_max_hz", f_max_hz, "Hz")
    df_hz = positive("df_hz", df_hz, "Hz")
    n_pos = f_max_hz / df_hz
    if abs(n_pos - round(n_pos)) > 1e-6 or n_pos < 16:
        raise ValueError(
            f"f_max_hz/df_hz = {n_pos:.6g} must be a whole number >= 16; choose df_hz to divide "
            f"f_max_hz = {f_max_hz}"
        )
    if duration is not None and positive("duration", duration, "s") > 0.5 / df_hz:
        raise ValueError(
            f"df_hz = {df_hz} Hz resolves delays up to {0.5 / df_hz:.4g} s only, but duration = "
            f"{duration} s was requested; use df_hz <= {0.5 / duration:.4g}"
        )
    if int(harmonics) != harmonics or harmonics < 0:
        raise ValueError(f"harmonics must be a whole number >= 0, got {harmonics!r}")
    if not 0.0 <= taper < 1.0:
        raise ValueError(f"taper must be in [0, 1), got {taper!r}")
    if int(oversample) != oversample or oversample < 1:
        raise ValueError(f"oversample must be a whole number >= 1, got {oversample!r}")
    offsets = tuple(float(x) for x in finite_array("offsets", np.atleast_1d(offsets), "m"))
    quad = quadrature or Quadrature()
    inputs = {
        "schema": _SCHEMA,
        "track": track.to_dict(),
        "speed": speed,
        "offsets": offsets,
        "f_max_hz": f_max_hz,
        "df_hz": df_hz,
        "harmonics": int(harmonics),
        "oversample": int(oversample),
        "taper": float(taper),
        "quadrature": quad.__dict__,
    }

    def compute():
        freq = np.arange(int(round(n_pos)) + 1) * df_hz
        q = moving_harmonics(track, speed, 2 * np.pi * freq, offsets, int(harmonics), quad)
        # The coincident-point response jumps at tau = 0+ by the shear-wave step
        # 1/(2*sqrt(rhoA*kGA)) (a 1/(i*Omega) tail of Q_0, whatever the speed): transform
        # Q_0 minus the spectrum of a decaying step and add that step back exactly, so the
        # truncated spectrum leaves no Gibbs ripple of the jump before tau = 0.
        step = _shear_step(track)
        q_smooth = q.copy()
        at_load = [i for i, x in enumerate(offsets) if x == 0.0]
        j0 = int(harmonics)
        q_smooth[:, j0, at_load] -= (step / (2j * np.pi * freq + 1.0 / _STEP_DECAY))[:, None]
        full = _harmonics_in_time(q_smooth * _roll_off(freq, f_max_hz, taper)[:, None, None],
                                  df_hz, int(oversample))
        keep = full.shape[-1] // 2
        tau = np.arange(keep) / (2.0 * f_max_hz * int(oversample))
        full[j0, at_load, :keep] += step * np.exp(-tau / _STEP_DECAY)
        # The truncated spectrum leaks a little response to tau < 0 (Gibbs at the jump at 0):
        # measure it over load positions across the bay, relative to the causal peak.
        js = np.arange(-int(harmonics), int(harmonics) + 1)
        p = np.linspace(0.0, track.sleeper_spacing, 8, endpoint=False)
        ph = np.exp(-2j * np.pi * np.outer(p, js) / track.sleeper_spacing)
        resp = np.real(np.einsum("pj,jxt->pxt", ph, full))
        noncausal = np.abs(resp[..., keep:]).max(axis=(0, 2)) / np.abs(resp[..., :keep]).max(
            axis=(0, 2))
        return {"q": q, "g": full[..., :keep].copy(), "noncausal": noncausal}

    table = cache.cached_arrays("rail-greens", inputs, compute)
    return RailGreensFunction(
        track=track,
        speed=speed,
        offsets=offsets,
        f_max_hz=f_max_hz,
        df_hz=df_hz,
        harmonics=int(harmonics),
        tau_step=1.0 / (2.0 * f_max_hz * oversample),
        g=table["g"],
        q=table["q"],
        noncausal=table["noncausal"],
    )


def _roll_off(freq: np.ndarray, f_max: float, taper: float) -> np.ndarray:
    """1 below ``(1 - taper)*f_max``, ``cos^2`` down to 0 at ``f_max``."""
    w = np.ones_like(freq)
    if taper > 0:
        start = (1.0 - taper) * f_max
        band = freq > start
        w[band] = np.cos(0.5 * np.pi * (freq[band] - start) / (f_max - start)) ** 2
    return w


def _harmonics_in_time(q: np.ndarray, df_hz: float, oversample: int) -> np.ndarray:
    """``g_j(x', tau_k)``, shape ``(n_harmonics, n_offsets, n_tau)``, over one period ``1/df``
    (the second half is ``tau < 0``), from ``Q_j(x', f >= 0)`` with a rectangular window.

    Negative frequencies from the reality condition ``Q_j(-f) = conj(Q_{-j}(f))``.
    """
    n_pos = q.shape[0] - 1
    n_fft = 2 * n_pos * oversample
    spec = np.zeros((n_fft,) + q.shape[1:], dtype=complex)
    spec[: n_pos + 1] = q
    spec[n_fft - n_pos :] = np.conj(q[1:, ::-1, :])[::-1]
    g = np.fft.ifft(spec, axis=0) * (n_fft * df_hz)
    return np.ascontiguousarray(np.moveaxis(g, 0, -1))


def _keys_cubic(table: np.ndarray, position: np.ndarray) -> np.ndarray:
    """Keys' cubic convolution of rows of ``table (n_h, n)`` at fractional sample ``position``.

    Returns shape ``position.shape + (n_h,)``; positions below 0 or beyond the table use the end
    samples (the caller masks them).
    """
    n = table.shape[-1]
    pos = np.clip(position, 0.0, n - 1.0)
    i = np.clip(np.floor(pos).astype(int), 0, n - 2)
    t = (pos - i)[..., None]
    idx = np.clip(i[..., None] + np.arange(-1, 3), 0, n - 1)
    pts = np.moveaxis(table[:, idx], 0, -1)  # (..., 4, n_h)
    w = np.stack(
        [
            ((-0.5 * t + 1.0) * t - 0.5) * t,
            (1.5 * t - 2.5) * t * t + 1.0,
            ((-1.5 * t + 2.0) * t + 0.5) * t,
            (0.5 * t - 0.5) * t * t,
        ],
        axis=-2,
    )  # (..., 4, 1)
    return np.sum(w * pts, axis=-2)


def moving_point_impulse_response(
    track: Track, speed: float, offset: float, load_position: float, tau,
    *, f_max_hz: float = 4000.0, df_hz: float = 0.5,
) -> np.ndarray:
    """Second route to ``G^R``: ``g_stat(p + x', p - c*tau, tau)`` (m/(N s)).

    The stationary receptance (exact, transfer matrices) between the observation point and the
    point where the impulse acted, transformed to time over ``|f| <= f_max_hz`` with step
    ``df_hz`` (the same rectangular window as :func:`rail_greens_function`).
    """
    tau = np.atleast_1d(finite_array("tau", tau, "s"))
    freq = np.arange(int(round(f_max_hz / df_hz)) + 1) * df_hz
    omega = 2 * np.pi * freq
    floquet = FloquetTrack(track, omega)
    weight = np.full(freq.shape, 2.0 * df_hz)
    weight[0] = df_hz  # f = 0 counted once; +-f_max both inside the window
    out = np.empty(tau.shape)
    x = load_position + offset
    for i, t in enumerate(tau):
        r = floquet.receptance(x, load_position - speed * t)
        # R(-f) = conj(R(f)): the two halves of the spectrum add to twice the real part.
        out[i] = np.sum(weight * np.real(r * np.exp(2j * math.pi * freq * t)))
    return out
