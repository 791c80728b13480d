"""Moving harmonic load: the harmonics ``Q_j(x', Omega)`` of the receptance (MODEL.md 1.4-1.5).

For a unit load ``exp(i*Omega*t)`` moving at speed ``c`` the rail displacement at the moving
point ``s + x'`` (``s = x0 + c*t``) is ``Q(x', s, Omega) exp(i*Omega*t)`` with

    Q(x', s, Omega) = sum_j exp(-2*pi*i*j*s/L) Q_j(x', Omega),
    Q_j = delta_j0 (1/2pi) int H(beta, w_0) e^{i beta x'} dbeta
          - (1/2pi) int T_j(beta) e^{i beta x'} dbeta,
    T_j = s(w_j) H(beta, w_j) H(beta_j, w_j) (1/L)
          * sum_pq e^{-i beta e_p} [(I + s A(beta_j, w_j))^-1]_pq e^{i beta_j e_q},

``beta_j = beta + 2*pi*j/L``, ``w_j = Omega - beta_j*c`` (the fixed-frame frequency the pads see).

Numerics (MODEL.md 1.5).  The integrals are taken over the load-side wavenumber
``kappa = beta_j``: then the fixed-frame frequency and the 2x2 inverse depend on ``kappa`` only,
so one evaluation of the closed-form lattice sums serves every harmonic ``j`` and offset ``x'``.
Free-beam poles cancel between the free term and ``T_0`` (and inside ``T_j``), so the integrand is
finite on the real axis.  Its ``1/kappa^2`` tail ``1/((kGA - rhoA*c^2)*kappa^2)`` is replaced by
``a/(kappa^2 + b^2)`` whose transform ``a*exp(-b|x'|)/(2b)`` is added exactly; the remainder
decays like ``kappa^-3`` and is integrated by composite Gauss-Legendre panels: fine panels over
the wavenumbers every harmonic needs, geometrically growing ones beyond.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from .._validate import non_negative, positive
from .beam import beam_constants, receptance_scalar
from .lattice import reduced_lattice_triple, regular_omega
from .params import Track


@dataclass(frozen=True)
class Quadrature:
    """Adaptive Gauss-Kronrod quadrature over the load-side wavenumber ``kappa``.

    Parameters
    ----------
    rtol : accepted Kronrod-Gauss difference, relative to the largest ``|Q_0|``; the difference
        overstates the error of the Kronrod sum, the default gives about 1e-4 of the driving-point
        receptance (tests/test_track_moving.py)
    panel_width : width of the initial panels, rad/m (must be fine enough to see a feature)
    core_margin : initial panels of that width cover ``|kappa| <= (J + core_margin)*2*pi/L``
    growth : ratio of successive initial panel widths beyond that region
    cutoff : largest ``|kappa|``, rad/m (the dropped remainder is of order ``cutoff^-2``)
    """

    rtol: float = 3e-3
    panel_width: float = 4.0
    core_margin: float = 1.0
    growth: float = 1.3
    cutoff: float = 5000.0

    def __post_init__(self):
        for name in ("rtol", "panel_width", "cutoff"):
            positive(f"Quadrature.{name}", getattr(self, name))
        if self.growth < 1.0:
            raise ValueError(f"Quadrature.growth must be >= 1, got {self.growth}")

    def initial_panels(self, spacing: float, harmonics: int) -> tuple[np.ndarray, float]:
        """Initial panel edges on ``kappa >= 0`` (mirrored for ``kappa < 0``), and the core."""
        core = (harmonics + self.core_margin) * 2.0 * math.pi / spacing
        n_core = max(1, math.ceil(core / self.panel_width))
        edges = list(np.linspace(0.0, n_core * self.panel_width, n_core + 1))
        width = self.panel_width
        while edges[-1] < self.cutoff:
            width *= self.growth
            edges.append(edges[-1] + width)
        return np.array(edges), n_core * self.panel_width


def moving_harmonics(
    track: Track,
    speed: float,
    omega,
    offsets=(0.0,),
    harmonics: int = 15,
    quadrature: Quadrature | None = None,
) -> np.ndarray:
    """``Q_j(x', Omega)``, ``j = -harmonics..harmonics``, shape ``(n_omega, n_j, n_offsets)``.

    Parameters
    ----------
    track : the track
    speed : load speed c, m/s (0 gives the stationary receptance as a Fourier series in s)
    omega : load angular frequencies Omega, rad/s (any sign; exactly 0 is taken as the limit)
    offsets : response offsets x' ahead of the load, m
    harmonics : J, the largest |j|
    quadrature : wavenumber quadrature (default :class:`Quadrature`)
    """
    speed = non_negative("speed", speed, "m/s")
    check_speed(track, speed)
    quad = quadrature or Quadrature()
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    offsets = np.atleast_1d(np.asarray(offsets, dtype=float))
    js = np.arange(-harmonics, harmonics + 1)
    # Exactly zero frequency (the static deflection) as the mean of the limits from either side:
    # Q(-eps) = conj Q(eps) for the pair (j, -j), and the error is O(eps^2).
    eps = 1e-3
    zero = omega == 0.0
    w_eval = np.where(zero, eps, omega)
    q = _harmonics_kernel(track, speed, w_eval, offsets, js, quad, harmonics)
    if np.any(zero):
        q[zero] = 0.5 * (q[zero] + np.conj(q[zero][:, ::-1, :]))
    return q


def check_speed(track: Track, speed: float) -> None:
    """Refuse speeds at which the moving-load formulation has no meaning (shear-wave speed)."""
    limit = track.rail.shear_wave_speed
    if speed >= 0.9 * limit:
        raise ValueError(
            f"speed {speed} m/s is too close to the rail's shear-wave speed {limit:.0f} m/s; "
            f"use speed < {0.9 * limit:.0f} m/s"
        )


def _harmonics_kernel(track, speed, omega, offsets, js, quad, harmonics):
    EI, kGA, rhoA, rhoI = beam_constants(track.rail)
    L = track.sleeper_spacing
    e = track.pad.offsets.astype(float)
    P = len(e)
    kp = track.pad.stiffness / P
    cp = track.pad.damping / P
    tail = 1.0 / (kGA - rhoA * speed**2)
    b_reg = 2.0 * math.pi / L
    edges, core = quad.initial_panels(L, harmonics)
    edges = np.concatenate([-edges[:0:-1], edges])
    q = np.empty((len(omega), len(js), len(offsets)), dtype=np.complex128)
    params = np.array([EI, kGA, rhoA, rhoI, L, kp, cp, speed, tail, b_reg])
    _kernel(omega, edges, quad.panel_width, core, quad.rtol, js.astype(np.int64), offsets, e,
            params, q)
    # Exact transform of the subtracted tail a/(kappa^2 + b^2), j = 0 only.
    j0 = int(np.flatnonzero(js == 0)[0])
    q[:, j0, :] += tail * np.exp(-b_reg * np.abs(offsets))[None, :] / (2.0 * b_reg)
    return q


# Panels narrower than this (rad/m) are accepted as they are (a guard against endless
# refinement; the integrand has no feature this narrow).
MIN_WIDTH = 1e-6

# Gauss-Kronrod 7/15 nodes on [-1, 1] (QUADPACK qk15): Kronrod nodes, Kronrod weights, and the
# Gauss weights of the nodes with odd index (node 7 is the centre).
_XGK = np.array([0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                 0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                 0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                 0.207784955007898467600689403773245, 0.0])
_WGK = np.array([0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                 0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                 0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                 0.204432940075298892414161999234649, 0.209482141084727828012999174891714])
_WG = np.array([0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                0.381830050505118944950369775488975, 0.417959183673469387755102040816327])
_NODES = np.concatenate([-_XGK[:-1], _XGK[::-1]])
_KRONROD = np.concatenate([_WGK[:-1], _WGK[::-1]])
_GAUSS = np.zeros(15)
_GAUSS[[1, 3, 5, 7, 9, 11, 13]] = np.concatenate([_WG[:-1], _WG[::-1]])


# Reassociation and fused multiply-add let the harmonic loop vectorise (about 25 % faster); the
# flags that assume no inf/NaN are left out so that such values still propagate and are seen.
@numba.njit(cache=True, fastmath={"nsz", "arcp", "contract", "afn", "reassoc"})
def _integrand(Om, kap, w_k, w_g, js, offsets, e, params, phase_e, j0, kron, gauss):
    """Add ``w_k`` (``w_g``) times the integrand of every Q_j(x') at (Omega, kappa) to ``kron``
    (``gauss``), without the factor ``exp(-2*pi*i*j*x'/L)`` of ``exp(i*beta*x')``, which does
    not depend on ``kappa`` and is applied to the sums once.

    Written so that no two large numbers are subtracted at the free-beam poles: with
    ``A = A' + H(kappa) v v^H / L`` (``A'`` the lattice sum without its ``m = 0`` term, in closed
    form), Sherman-Morrison gives ``y = (I + s A)^-1 v = y'/(1 + s H x/L)`` with
    ``y' = (I + s A')^-1 v`` and ``x = v^H y'``, so that, with ``D = 1/H(kappa) + s x/L``,
    the free term minus ``T_0`` is ``1/D`` and ``T_j = s H(beta) (u_j . y')/(L D)``.
    """
    EI, kGA, rhoA, rhoI, L, kp, cp, c, tail, b_reg = params
    P = len(e)
    # Every factor at the same (regularised) frequency.
    w = regular_omega(Om - kap * c)
    w2 = w * w
    s = complex(kp, w * cp)
    # A'_qp = S'(e_q - e_p): for the pair at -+d/2, S'(0) on the diagonal, S'(-d), S'(d) off it.
    d = e[1] - e[0] if P == 2 else 0.0
    s0, sd, sm = reduced_lattice_triple(d, kap, w, L, EI, kGA, rhoA, rhoI)
    a00 = 1.0 + s * s0
    v0 = np.exp(1j * kap * e[0])
    if P == 1:
        y0 = v0 / a00
        y1 = 0j
        x = np.conj(v0) * y0
    else:
        a01 = s * sm
        a10 = s * sd
        v1 = np.exp(1j * kap * e[1])
        det = a00 * a00 - a01 * a10
        y0 = (a00 * v0 - a01 * v1) / det
        y1 = (a00 * v1 - a10 * v0) / det
        x = np.conj(v0) * y0 + np.conj(v1) * y1
    shear_part = EI * kap * kap + kGA - rhoI * w2
    inv_hk = ((kGA * kap * kap - rhoA * w2) * shear_part - kGA * kGA * kap * kap) / shear_part
    inv_d = 1.0 / (inv_hk + s * x / L)
    uy0 = np.conj(v0) * y0
    uy1 = np.conj(v1) * y1 if P == 2 else 0j
    n_x = len(offsets)
    ux = np.empty(n_x, dtype=np.complex128)
    for ix in range(n_x):
        ux[ix] = np.exp(1j * kap * offsets[ix])
    two_pi = 2.0 * math.pi
    for jj in range(len(js)):
        if jj == j0:
            val = inv_d - tail / (kap * kap + b_reg * b_reg)
        else:
            beta = kap - two_pi * js[jj] / L
            hb = receptance_scalar(beta * beta, w2, EI, kGA, rhoA, rhoI)
            uy = uy0 * phase_e[jj, 0]
            if P == 2:
                uy += uy1 * phase_e[jj, 1]
            val = -s * hb * uy * inv_d / L
        vk = w_k * val
        for ix in range(n_x):
            kron[jj, ix] += vk * ux[ix]
        if w_g != 0.0:
            vg = w_g * val
            for ix in range(n_x):
                gauss[jj, ix] += vg * ux[ix]


@numba.njit(cache=True)
def _panel(Om, a, b, js, offsets, e, params, phase_e, j0, kron, gauss):
    """Kronrod and Gauss estimates over [a, b] into ``kron``/``gauss``; returns max |K - G|."""
    mid = 0.5 * (a + b)
    half = 0.5 * (b - a)
    kron[:, :] = 0.0
    gauss[:, :] = 0.0
    for i in range(15):
        _integrand(Om, mid + half * _NODES[i], half * _KRONROD[i], half * _GAUSS[i], js, offsets,
                   e, params, phase_e, j0, kron, gauss)
    err = 0.0
    for jj in range(kron.shape[0]):
        for ix in range(kron.shape[1]):
            err = max(err, abs(kron[jj, ix] - gauss[jj, ix]))
    return err


@numba.njit(cache=True, parallel=True)
def _kernel(omega, edges, width0, core, rtol, js, offsets, e, params, q):
    n_j, n_x = len(js), len(offsets)
    two_pi = 2.0 * math.pi
    L = params[4]
    P = len(e)
    phase_e = np.ones((n_j, 2), dtype=np.complex128)
    phase_x = np.empty((n_j, n_x), dtype=np.complex128)
    j0 = -1
    for jj in range(n_j):
        if js[jj] == 0:
            j0 = jj
        for p in range(P):
            phase_e[jj, p] = np.exp(1j * two_pi * js[jj] * e[p] / L)
        for ix in range(n_x):
            phase_x[jj, ix] = np.exp(-1j * two_pi * js[jj] * offsets[ix] / L)
    n_pan = len(edges) - 1
    for io in numba.prange(len(omega)):
        Om = omega[io]
        kron = np.empty((n_j, n_x), dtype=np.complex128)
        gauss = np.empty((n_j, n_x), dtype=np.complex128)
        first = np.empty((n_pan, n_j, n_x), dtype=np.complex128)
        err0 = np.empty(n_pan)
        scale = 0.0
        total = np.zeros((n_j, n_x), dtype=np.complex128)
        for ip in range(n_pan):
            err0[ip] = _panel(Om, edges[ip], edges[ip + 1], js, offsets, e, params, phase_e,
                              j0, kron, gauss)
            first[ip] = kron
            total += kron
        for ix in range(n_x):
            scale = max(scale, abs(total[j0, ix]))
        # Local acceptance: error per unit wavenumber rtol*scale/(2*core), capped at the width of
        # an initial panel so that the long tail panels cannot use up the error budget.
        density = rtol * scale / (2.0 * core)
        total[:, :] = 0.0
        stack_a = np.empty(4096)
        stack_b = np.empty(4096)
        for ip in range(n_pan):
            a, b = edges[ip], edges[ip + 1]
            if err0[ip] <= density * min(b - a, width0):
                total += first[ip]
                continue
            stack_a[0], stack_b[0] = a, 0.5 * (a + b)
            stack_a[1], stack_b[1] = 0.5 * (a + b), b
            top = 2
            while top > 0:
                top -= 1
                a, b = stack_a[top], stack_b[top]
                err = _panel(Om, a, b, js, offsets, e, params, phase_e, j0, kron, gauss)
                if err <= density * min(b - a, width0) or b - a < MIN_WIDTH or top + 2 > 4096:
                    total += kron
                else:
                    stack_a[top], stack_b[top] = a, 0.5 * (a + b)
                    stack_a[top + 1], stack_b[top + 1] = 0.5 * (a + b), b
                    top += 2
        for jj in range(n_j):
            for ix in range(n_x):
                q[io, jj, ix] = total[jj, ix] * phase_x[jj, ix] / two_pi


def moving_receptance(track: Track, speed: float, omega, offset: float, load_position: float,
                      harmonics: int = 15, quadrature: Quadrature | None = None) -> np.ndarray:
    """``Q(x', p, Omega) = sum_j exp(-2*pi*i*j*p/L) Q_j(x', Omega)`` (m/N), one ``x'`` and ``p``."""
    q = moving_harmonics(track, speed, omega, (offset,), harmonics, quadrature)[..., 0]
    js = np.arange(-harmonics, harmonics + 1)
    return q @ np.exp(-2j * np.pi * js * load_position / track.sleeper_spacing)
