"""Rotating wheelset: modal reduction per order, space-fixed loads, receptances (Section 2.2).

Implements the paper's Section 2.2 / Refs. [26, 28]. In the body frame each
circumferential order obeys ``M u'' + 2*Omega_y*G u' + (K_m + K_sigma - Omega_y^2*M_perp) u = f``.
In the real variables of :mod:`.fe` (``U_theta = i*V_theta``, ``G = -i*S``) a harmonic body-frame
motion ``exp(i*omega_b*t)`` of order ``+m`` gives the real-coefficient operator

``A(omega_b) = K_m*(1 + i*eta*sign(omega_b)) + Omega^2*(K_sigma1,m - M_perp) - omega_b^2*M
+ 2*omega_b*Omega*S``,

and order ``-m`` is the same with ``-S`` (``V_theta -> -V_theta``). A load fixed in space at
``theta_0 = 0`` and frequency ``omega`` excites order ``m`` at ``omega_b = omega + m*Omega``
(``delta(theta) = (1/2pi) sum_m exp(i*m*theta)``, the ``1/2pi`` absorbed by the ``2*pi`` of the
FE integrals), and the response of order ``m`` at the space-fixed contact point is again harmonic at
``omega``, so the receptance is ``Q(omega) = sum_m e^T A_m(omega + m*Omega)^-1 f_m``.

Reduction (per order ``m >= 0``, shared by ``+-m``): the free dofs are projected on the
non-rotating modes up to ``f_cut`` (shift-invert Lanczos) plus the static responses to the loads
(modal truncation augmentation, so the quasi-static flexibility of the truncated modes is kept),
Rayleigh-Ritz diagonalised. The rigid modes are exact fields: the ``m = 1`` translation
(``U_r = V_theta = const``) is decoupled exactly from the elastic Ritz modes (``S`` maps it to
``M_perp`` times itself and ``K``, ``K_sigma`` annihilate it), so it contributes exactly
``-1/(m_w*omega^2)`` in the fixed frame (``-(omega_b - Omega)^2 = -omega^2``). The ``m = 0`` rigid
spin (``V_theta = r``) has no stiffness (``K`` annihilates it and, by axisymmetry, so does
``K_sigma - Omega^2*M_perp``) and no load; it is eliminated exactly, which adds the frequency-
independent ``4*Omega^2*s*s^T`` (``s = Phi^T S phi_spin``) to the elastic stiffness -- the
conservation of angular momentum of a free spinning wheelset.

Each reduced order is solved through its eigenvalues: with ``P(w) = w^2 I - w B - K_s``
(``B = +-2*Omega*S_r``, ``K_s`` the reduced stiffness of the damping branch ``sign(omega_b)``) the
companion linearisation gives ``e^T A^-1 f = sum_j c_j/(omega_b - lambda_j)``, so receptances cost
nothing at any frequency resolution and the poles are the rotating resonances: a pole ``lambda`` of
order ``m`` is a resonance of the space-fixed receptance at ``lambda - m*Omega`` (the paper's
``omega_nm - m*Omega_y``).
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .._validate import choice
from .fe import AxisymmetricFE

#: frequency scale of the companion matrices (rad/s); keeps their blocks O(1)
_SCALE = 2 * np.pi * 1000.0
#: modes below this are rigid (Hz)
_RIGID_HZ = 1.0


@dataclass(frozen=True, eq=False)
class ReducedOrder:
    """The reduced matrices of one circumferential order ``|m|`` on its non-rotating Ritz basis.

    ``k`` is the number of Ritz vectors (non-rotating modes up to ``f_cut`` plus the static load
    responses).

    Attributes
    ----------
    lam : ndarray, shape (k,)
        Ritz eigenvalues, rad^2/s^2.
    S, Mp, Ksig : ndarray, shape (k, k)
        Projected Coriolis, spin-softening and stress-stiffening (per (rad/s)^2) matrices.
    fc, fo : ndarray, shape (k,)
        Projected contact and axle-box loads (``fo`` is zero unless ``m = 1``).
    ec : ndarray, shape (k,)
        Projected contact response row.
    spin : ndarray, shape (k,)
        The ``m = 0`` spin coupling ``Phi^T S phi_spin`` (zeros otherwise).
    rigid_contact, rigid_axle : float
        Response-times-load factor of the ``m = 1`` rigid translation for the contact and the
        axle-box load (zero otherwise).
    """

    lam: np.ndarray
    S: np.ndarray
    Mp: np.ndarray
    Ksig: np.ndarray
    fc: np.ndarray
    fo: np.ndarray
    ec: np.ndarray
    spin: np.ndarray
    rigid_contact: float = 0.0
    rigid_axle: float = 0.0

    @classmethod
    def array_names(cls) -> tuple[str, ...]:
        """Names of the array attributes (what the disk cache stores per order)."""
        return tuple(f.name for f in fields(cls) if not f.name.startswith("rigid"))

    def rigid_factor(self, load: str) -> float:
        """:attr:`rigid_contact` or :attr:`rigid_axle` for ``load`` ``"contact"``/``"axle"``."""
        return self.rigid_contact if load == "contact" else self.rigid_axle


def reduce_order(fe: AxisymmetricFE, m: int, f_cut_hz: float) -> ReducedOrder:
    """Reduced matrices of order ``m >= 0`` on the non-rotating Ritz basis.

    Parameters
    ----------
    fe : AxisymmetricFE
        The FE model.
    m : int
        Circumferential order (>= 0; order ``-m`` shares the basis).
    f_cut_hz : float
        All non-rotating modes up to this frequency (Hz) are kept.

    Returns
    -------
    ReducedOrder
    """
    P = fe.constraint(m)
    K = (P.T @ fe.stiffness(m) @ P).tocsc()
    M = (P.T @ fe.mass @ P).tocsc()
    n = K.shape[0]
    shift = (2 * np.pi * 10.0) ** 2
    lu = spla.splu((K + shift * M).tocsc())
    op = spla.LinearOperator((n, n), matvec=lu.solve, dtype=float)
    k = min(24, n - 2)  # enough for 10 kHz in every order; doubled below if not
    while True:
        w, V = spla.eigsh(K, k=k, M=M, sigma=-shift, OPinv=op, which="LM")
        if w.max() >= (2 * np.pi * f_cut_hz) ** 2 or k >= n - 2:
            break
        k = min(2 * k, n - 2)
    order = np.argsort(w)
    w, V = w[order], V[:, order]
    elastic = V[:, w > (2 * np.pi * _RIGID_HZ) ** 2]
    loads = [P.T @ fe.contact_load()]
    if m == 1:
        loads.append(P.T @ fe.axle_load())
    static = np.column_stack([lu.solve(f) for f in loads])
    rigid = _rigid_field(fe, P, m)
    basis = np.column_stack([elastic, static])
    if rigid is not None:
        rigid = rigid / np.sqrt(rigid @ (M @ rigid))
        basis -= np.outer(rigid, rigid @ (M @ basis))
    # M-orthonormalise (static vectors are nearly in the span of the modes) and diagonalise K
    basis /= np.sqrt(np.einsum("ij,ij->j", basis, M @ basis))
    mb = basis.T @ (M @ basis)
    s, U = np.linalg.eigh(0.5 * (mb + mb.T))
    keep = s > 1e-12 * s.max()
    basis = basis @ (U[:, keep] / np.sqrt(s[keep]))
    kb = basis.T @ (K @ basis)
    lam, Z = np.linalg.eigh(0.5 * (kb + kb.T))
    Phi = basis @ Z
    S = P.T @ fe.coriolis @ P
    Mp = P.T @ fe.spin_softening @ P
    Ks = P.T @ fe.stress_stiffening(m) @ P
    fc = Phi.T @ loads[0]
    return ReducedOrder(
        lam=lam,
        S=Phi.T @ (S @ Phi),
        Mp=Phi.T @ (Mp @ Phi),
        Ksig=Phi.T @ (Ks @ Phi),
        fc=fc,
        fo=Phi.T @ loads[1] if m == 1 else np.zeros_like(fc),
        ec=fc.copy(),
        spin=Phi.T @ (S @ rigid) if m == 0 else np.zeros_like(fc),
        rigid_contact=float((rigid @ loads[0]) ** 2) if m == 1 else 0.0,
        rigid_axle=float((rigid @ loads[0]) * (rigid @ loads[1])) if m == 1 else 0.0,
    )


def _rigid_field(fe: AxisymmetricFE, P: sp.csc_matrix, m: int) -> np.ndarray | None:
    """Exact rigid field of order ``m`` in free dofs: ``m = 0`` spin, ``m = 1`` translation."""
    full = np.zeros(fe.n_dofs)
    if m == 0:
        full[1::3] = fe.mesh.nodes[:, 0]
    elif m == 1:
        full[0::3] = 1.0
        full[1::3] = 1.0
    else:
        return None
    counts = np.asarray(P.sum(axis=0)).ravel()
    return (P.T @ full) / counts


@dataclass(frozen=True)
class PoleSet:
    """Poles and residues of one order and damping branch at one speed.

    Attributes
    ----------
    order : int
        Signed circumferential order ``m``.
    branch : int
        ``+1`` or ``-1``: the sign of ``omega_b`` this set is valid for.
    poles : ndarray
        Body-frame poles ``lambda_j`` (rad/s, complex), shape ``(n,)``.
    contact_residues, axle_residues : ndarray
        Residues ``c_j`` of ``e^T A^-1 f`` (m/N rad/s, complex), shape ``(n,)``: entry ``j``
        belongs to ``poles[j]``, for the load at the contact point and at the axle box.
    """

    order: int
    branch: int
    poles: np.ndarray
    contact_residues: np.ndarray
    axle_residues: np.ndarray

    def residues(self, load: str) -> np.ndarray:
        """Return the residues for ``load``, ``"contact"`` or ``"axle"``, aligned with ``poles``."""
        at_contact = choice("load", load, ("contact", "axle")) == "contact"
        return self.contact_residues if at_contact else self.axle_residues

    def physical(self) -> np.ndarray:
        """Mask of the poles that are resonances of this branch (``sign(Re lambda) = branch``)."""
        return np.sign(self.poles.real) == self.branch


def order_poles(
    red: ReducedOrder, m: int, omega: float, eta: float, stress_stiffening: bool
) -> list[PoleSet]:
    """Pole sets of the orders ``+m`` and ``-m`` (one for ``m = 0``), both damping branches.

    Parameters
    ----------
    red : ReducedOrder
        Output of :func:`reduce_order` for order ``|m|``.
    m : int
        Order ``>= 0``.
    omega : float
        Rotation speed ``Omega_y`` (rad/s).
    eta : float
        Loss factor.
    stress_stiffening : bool
        Include ``K_sigma``.
    """
    lam = red.lam
    k = len(lam)
    base = omega**2 * ((red.Ksig if stress_stiffening else 0.0) - red.Mp)
    if m == 0:
        base = base + 4 * omega**2 * np.outer(red.spin, red.spin)
    Ks = np.diag(lam * (1 + 1j * eta)) + base
    C = np.block([[np.zeros((k, k)), np.eye(k)], [Ks / _SCALE**2, 2 * omega * red.S / _SCALE]])
    mu, Psi = np.linalg.eig(C)
    Psi_inv = np.linalg.solve(Psi, np.eye(2 * k))
    left = red.ec @ Psi[:k]
    lam_p = mu * _SCALE
    res_contact = -left * (Psi_inv[:, k:] @ red.fc) / _SCALE
    res_axle = -left * (Psi_inv[:, k:] @ red.fo) / _SCALE
    # The other three sets follow from this one: the branch omega_b < 0 has K*(1 - i*eta), i.e.
    # P_-(w) = conj(P_+(conj w)) (conjugate poles and residues); order -m has -S, i.e.
    # P_-m(w) = P_m(-w) (negated poles and residues).
    out = []
    for sign in ((1,) if m == 0 else (1, -1)):
        for branch in (1, -1):
            def tr(z, sign=sign, branch=branch):
                z = z if branch == 1 else np.conj(z)
                return z if sign == 1 else -z

            out.append(
                PoleSet(
                    order=sign * m,
                    branch=branch,
                    poles=tr(lam_p),
                    contact_residues=tr(res_contact),
                    axle_residues=tr(res_axle),
                )
            )
    return out


def receptance_from_poles(
    pole_sets: list[PoleSet], rigid: float, omega_rot: float, freq_hz, load: str
) -> np.ndarray:
    """Space-fixed receptance (m/N) at ``freq_hz`` from the pole sets of every order.

    Parameters
    ----------
    pole_sets : list of PoleSet
        From :func:`order_poles` for every order.
    rigid : float
        :meth:`ReducedOrder.rigid_factor` of order 1 for ``load``: the ``m = +-1`` translation
        factor ``a``, whose fixed-frame contribution per order is ``-a/omega^2``.
    omega_rot : float
        Rotation speed (rad/s).
    freq_hz : array_like
        Frequencies (Hz), non-zero, may be negative.
    load : str
        ``"contact"`` or ``"axle"``.
    """
    w = 2 * np.pi * np.asarray(freq_hz, dtype=float)
    Q = -2 * rigid / w**2 + 0j
    for ps in pole_sets:
        wb = w + ps.order * omega_rot
        sel = np.where(wb >= 0, 1, -1) == ps.branch
        if not np.any(sel):
            continue
        terms = ps.residues(load)[None, :] / (wb[sel, None] - ps.poles[None, :])
        Q[sel] += terms.sum(axis=1)
    return Q
