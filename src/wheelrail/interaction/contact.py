"""Wheel-rail contact: the Hertz law (paper Eqs. 9, 10), its linearisation, and the per-step solve.

The Hertz law relates the contact compression ``delta`` (m, the approach of wheel and rail) to the
contact force ``F`` (N, positive in compression): ``delta = C F^(2/3)`` while ``F > 0``, with the
empirical constant of Eq. (10), ``C = 3.86e-8 R^-0.115`` m/N^(2/3) for a wheel of rolling radius
``R`` (m).  Under the static load ``P0`` the compression is ``C P0^(2/3)``; linearised there the
law is a spring of stiffness ``k_H = d F / d delta = 1.5 P0^(1/3) / C``; for ``R = 0.43 m`` and
``P0 = 80 kN`` its receptance ``1/k_H`` is 6.58e-10 m/N (the paper's Section 3.2).

:class:`ContactLaw` holds these constants for every wheelset of a run, as both solvers use them;
:func:`contact_force` solves the contact equation of one time step (Eq. A.18) inside the
time-stepping kernel.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING, NamedTuple

import numba
import numpy as np

from .._validate import finite_array, positive
from ..paper import HERTZ_COMPLIANCE_COEFFICIENT, HERTZ_RADIUS_EXPONENT

if TYPE_CHECKING:
    from ..scenario import Axle

__all__ = ["ContactLaw", "contact_force", "hertz_compression", "hertz_constant",
           "hertz_stiffness"]


def hertz_constant(radius: float) -> float:
    """``C = 3.86e-8 R^-0.115`` (Eq. 10), m/N^(2/3), for a rolling ``radius`` R in m."""
    r = positive("radius", radius, "m")
    return HERTZ_COMPLIANCE_COEFFICIENT * r**HERTZ_RADIUS_EXPONENT


def hertz_compression(force, radius: float) -> np.ndarray:
    """Contact compression ``C F^(2/3)`` (Eq. 9), m, for a compressive ``force`` in N (>= 0).

    A tensile (negative) force is refused: a Hertz contact cannot pull, it opens instead.
    """
    f = finite_array("force", force, "N")
    if np.any(f < 0.0):
        raise ValueError("force must be >= 0 N (compression): a Hertz contact cannot pull")
    return hertz_constant(radius) * f ** (2.0 / 3.0)


def hertz_stiffness(static_load: float, radius: float) -> float:
    """``k_H = 1.5 P0^(1/3) / C``, N/m: the Hertz spring linearised at the static load P0 (N)."""
    p0 = positive("static_load", static_load, "N")
    return 1.5 * p0 ** (1.0 / 3.0) / hertz_constant(radius)


class ContactLaw(NamedTuple):
    """The contact law of every wheelset of a run (arrays over the wheelsets).

    A named tuple of arrays, so that the time-stepping kernel (Numba) reads it by name.

    Attributes
    ----------
    constant : ndarray (M,)
        ``C`` of Eq. (10), m/N^(2/3).
    static_load : ndarray (M,)
        ``P0``, N.
    compression : ndarray (M,)
        The static compression ``C P0^(2/3)``, m.
    compliance : ndarray (M,)
        ``1/k_H``, m/N: the receptance of the spring linearised at ``P0``.
    linear : bool
        Whether the run uses the linearised spring instead of the Hertz law.
    """

    constant: np.ndarray
    static_load: np.ndarray
    compression: np.ndarray
    compliance: np.ndarray
    linear: bool

    @classmethod
    def of(cls, axles: Iterable[Axle], *, linear: bool) -> ContactLaw:
        """Build the law of each axle from its wheelset's radius and its static load."""
        axles = tuple(axles)
        load = np.array([ax.static_load for ax in axles], dtype=float)
        radius = [ax.wheelset.radius for ax in axles]
        return cls(
            constant=np.array([hertz_constant(r) for r in radius]),
            static_load=load,
            compression=np.array([float(hertz_compression(p, r)) for p, r in zip(load, radius,
                                                                                  strict=True)]),
            compliance=np.array([1.0 / hertz_stiffness(p, r) for p, r in zip(load, radius,
                                                                              strict=True)]),
            linear=bool(linear),
        )


@numba.njit(cache=True)
def contact_force(law, k, b, d, guess):
    """Solve ``b + d f = C (p0 + f)^(2/3)`` (Eq. A.18) for wheelset ``k``; ``(f, in_contact)``.

    ``f`` is the dynamic force, N; ``b`` (m) and ``d`` (m/N, < 0) are what the step knows of the
    wheel and rail displacements; ``guess`` is a total force near the answer (the last step's).
    With ``F = p0 + f`` and ``e = b - d p0`` the equation reads ``e + d F = C F^(2/3)``; ``d < 0``,
    so there is one positive root if ``e > 0`` and none otherwise (contact lost, ``F = 0``).  In
    ``s = F^(1/3)``, ``phi(s) = -d s^3 + C s^2 - e`` is increasing and convex for ``s > 0``:
    Newton's method started at or above the root decreases monotonically onto it, which is the
    safeguard (the start is the warm guess if it lies above the root, else an upper bound).
    With ``law.linear`` the spring ``C p0^(2/3) + f/k_H`` replaces the law: a linear equation.
    """
    p0 = law.static_load[k]
    if law.linear:
        return (b - law.compression[k]) / (law.compliance[k] - d), True
    c_hertz = law.constant[k]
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
