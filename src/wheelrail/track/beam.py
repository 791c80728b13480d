"""The free (unsupported) Timoshenko rail in the wavenumber-frequency domain.

Transforming the Timoshenko equations with ``exp(+i*omega*t)`` and ``exp(-i*beta*x)`` gives the
2x2 dynamic stiffness ``D(beta, omega)``; its force-to-deflection entry is

    H(beta, omega) = (EI*beta^2 + kGA - rhoI*omega^2) / det D(beta, omega),
    det D = EI*kGA*(beta^2 - lambda_1)*(beta^2 - lambda_2).

At fixed ``omega`` the inverse transform in ``beta`` is a sum of two waves,
``g(x, omega) = sum_r C_r exp(-i*k_r*|x|)``, with the roots ``k_r = sqrt(lambda_r)`` chosen to
radiate (``sign(omega)*sqrt(lambda)`` for ``lambda > 0``) or decay (``-i*sqrt(-lambda)``) away
from the load; that is the causal limit of an infinitesimally damped beam.

A rail with a hysteretic loss factor ``eta_r`` (:attr:`Rail.loss_factor`) has the moduli
``E (1 + i eta_r sgn omega)`` and ``G (1 + i eta_r sgn omega)``: ``EI`` and ``kGA`` take the same
complex factor, the roots ``lambda_r`` are complex, and each ``k_r`` is the square root with
``Im k_r < 0`` (the wave that decays away from the load; :func:`lossy_waves`), which tends to the
choice above as ``eta_r -> 0``.
"""

from __future__ import annotations

import cmath
import math

import numba
import numpy as np

from .params import Rail


def beam_constants(rail: Rail) -> tuple[float, float, float, float]:
    """``(EI, kGA, rhoA, rhoI)`` in SI units."""
    return rail.bending_stiffness, rail.shear_stiffness, rail.mass_per_length, rail.rotary_inertia


def free_beam_receptance(rail: Rail, beta, omega) -> np.ndarray:
    """``H(beta, omega)``: deflection per unit force in the wavenumber-frequency domain.

    Parameters
    ----------
    rail : the rail
    beta : wavenumber(s), rad/m (broadcast against ``omega``)
    omega : angular frequency(ies), rad/s

    Returns
    -------
    complex ndarray, m/N per (rad/m)
    """
    EI, kGA, rhoA, rhoI = beam_constants(rail)
    b2 = np.asarray(beta) ** 2
    w2 = np.asarray(omega) ** 2
    if rail.loss_factor != 0.0:
        factor = rail.modulus_factor(omega)
        EI, kGA = EI * factor, kGA * factor
    shear_part = EI * b2 + kGA - rhoI * w2
    det = (kGA * b2 - rhoA * w2) * shear_part - kGA**2 * b2
    return shear_part / det


@numba.njit(cache=True, inline="always")
def receptance_scalar(b2, w2, EI, kGA, rhoA, rhoI):
    """``H`` at one point from ``beta^2`` and ``omega^2`` (for compiled kernels)."""
    shear_part = EI * b2 + kGA - rhoI * w2
    return shear_part / ((kGA * b2 - rhoA * w2) * shear_part - kGA * kGA * b2)


@numba.njit(cache=True)
def waves(w, EI, kGA, rhoA, rhoI):
    """``(k_1, C_1, k_2, C_2)`` at one ``w != 0`` (rad/s): ``g = sum_r C_r exp(-i k_r |x|)``.

    From partial fractions ``H = sum_r R_r/(beta^2 - lambda_r)`` and
    ``(1/2pi) int exp(i*beta*x)/(beta^2 - k^2) dbeta = exp(-i*k*|x|)/(2*i*k)`` for ``Im k <= 0``.
    """
    w2 = w * w
    b = w2 * (rhoI / EI + rhoA / kGA)
    # The discriminant written as a sum of squares, and the second root from the product of the
    # roots, so that neither loses digits at low frequency.
    disc = math.sqrt(w2 * w2 * (rhoI / EI - rhoA / kGA) ** 2 + 4.0 * rhoA * w2 / EI)
    lam1 = 0.5 * (b + disc)
    lam2 = (b * b - disc * disc) / (4.0 * lam1)
    sgn = 1.0 if w > 0 else -1.0
    k1 = complex(sgn * math.sqrt(lam1), 0.0)
    if lam2 > 0:
        k2 = complex(sgn * math.sqrt(lam2), 0.0)
    else:
        k2 = complex(0.0, -math.sqrt(-lam2))
    c1 = (EI * lam1 + kGA - rhoI * w2) / (EI * kGA * (lam1 - lam2)) / (2j * k1)
    c2 = (EI * lam2 + kGA - rhoI * w2) / (EI * kGA * (lam2 - lam1)) / (2j * k2)
    return k1, c1, k2, c2


@numba.njit(cache=True)
def lossy_waves(w, EI, kGA, rhoA, rhoI, eta):
    """:func:`waves` of a rail with the loss factor ``eta > 0`` on both moduli, at ``w != 0``.

    The same partial fractions with ``EI``, ``kGA`` times ``1 + i eta sgn w``; each root
    ``k_r = +-sqrt(lambda_r)`` is the one with ``Im k_r < 0`` (a wave decaying away from the
    load), which keeps the sign :func:`waves` gives a travelling wave as ``eta -> 0``.
    """
    factor = complex(1.0, eta if w > 0 else -eta)
    EIc = EI * factor
    kGAc = kGA * factor
    w2 = w * w
    b = w2 * (rhoI / EIc + rhoA / kGAc)
    disc = cmath.sqrt(w2 * w2 * (rhoI / EIc - rhoA / kGAc) ** 2 + 4.0 * rhoA * w2 / EIc)
    lam1 = 0.5 * (b + disc)
    lam2 = (b * b - disc * disc) / (4.0 * lam1)
    k1 = cmath.sqrt(lam1)
    k2 = cmath.sqrt(lam2)
    if k1.imag > 0.0:
        k1 = -k1
    if k2.imag > 0.0:
        k2 = -k2
    c1 = (EIc * lam1 + kGAc - rhoI * w2) / (EIc * kGAc * (lam1 - lam2)) / (2j * k1)
    c2 = (EIc * lam2 + kGAc - rhoI * w2) / (EIc * kGAc * (lam2 - lam1)) / (2j * k2)
    return k1, c1, k2, c2


@numba.njit(cache=True)
def _waves_array(omega, EI, kGA, rhoA, rhoI, eta):
    k = np.empty(omega.shape + (2,), dtype=np.complex128)
    amp = np.empty(omega.shape + (2,), dtype=np.complex128)
    for i in range(omega.size):
        if eta == 0.0:
            k[i, 0], amp[i, 0], k[i, 1], amp[i, 1] = waves(omega[i], EI, kGA, rhoA, rhoI)
        else:
            k[i, 0], amp[i, 0], k[i, 1], amp[i, 1] = lossy_waves(omega[i], EI, kGA, rhoA, rhoI,
                                                                 eta)
    return k, amp


def wave_amplitudes(rail: Rail, omega) -> tuple[np.ndarray, np.ndarray]:
    """``(k_r, C_r)``, each of shape ``omega.shape + (2,)``; see :func:`waves`. ``omega != 0``."""
    omega = np.asarray(omega, dtype=float)
    if np.any(omega == 0.0):
        raise ValueError("the free beam has no decaying static solution: omega must be non-zero")
    k, amp = _waves_array(omega.ravel(), *beam_constants(rail), rail.loss_factor)
    return k.reshape(omega.shape + (2,)), amp.reshape(omega.shape + (2,))


def free_beam_greens_function(rail: Rail, x, omega) -> np.ndarray:
    """Spatial Green's function ``g(x, omega)`` of the free beam (m/N), closed form.

    ``x`` and ``omega`` broadcast; ``omega`` must be non-zero.
    """
    k, amp = wave_amplitudes(rail, omega)
    ax = np.abs(np.asarray(x, dtype=float))[..., None]
    return np.sum(amp * np.exp(-1j * k * ax), axis=-1)
