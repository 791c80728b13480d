"""Axisymmetric Fourier (2.5-D) finite elements of a solid of revolution (paper Section 2.2).

The displacement of circumferential order ``m`` is ``U(r, y) exp(i*m*theta)`` with the components
``(U_r, U_theta, U_y)``. Substituting ``U_theta = i*V_theta`` makes every per-order operator
real: the complex strains (``eps_tt = (U_r + i*m*U_theta)/r`` etc.) become

``eps_rr = dU_r/dr``, ``eps_tt = (U_r - m*V_t)/r``, ``eps_yy = dU_y/dy``,
``gam_ry = dU_r/dy + dU_y/dr``, ``gam_rt = i*(m*U_r/r + dV_t/dr - V_t/r)``,
``gam_ty = i*(dV_t/dy + m*U_y/r)``,

and because the shear strains enter ``B^H D B`` only through their moduli the common factor ``i``
drops out. The Hermitian ``K_m = 2*pi*∫ B_m^H D B_m r dr dy`` is therefore the real symmetric
matrix assembled here in the variables ``(U_r, V_theta, U_y)``. Order ``-m`` is order ``m`` with
``V_theta -> -V_theta``; under that change the mass and spin-softening matrices are unchanged and
the Coriolis matrix flips sign (see :mod:`.rotating`).

Matrices (``2*pi*∫ ... r dr dy`` over the half cross-section, quadratic triangles, a 12-point
degree-6 Dunavant rule whose points are all interior, so none sits on the axis ``r = 0``):

* stiffness ``K_m = K0 + m*K1 + m^2*K2`` (the strain operator is affine in ``m``);
* mass ``M = ∫ rho N^T N`` (block-diagonal, the same for every order);
* Coriolis (from ``2*Omega x u'``): ``G = ∫ rho N^T J N`` with
  ``J = [[0,-1,0],[1,0,0],[0,0,0]]`` becomes ``-i*S`` with ``S = ∫ rho (N_r^T N_t + N_t^T N_r)``
  real symmetric;
* spin softening ``M_perp = ∫ rho (N_r^T N_r + N_t^T N_t)``;
* stress stiffening ``K_sigma,m = ∫ H_m^T Sigma0 H_m`` with ``H_m`` the 9 physical components of
  the displacement gradient in cylindrical coordinates (including the ``u_r/r``, ``u_theta/r``
  terms, so that rigid translations give zero) and ``Sigma0`` the centrifugal prestress of a static
  axisymmetric (m = 0) solve under the body force ``rho*Omega_y^2*r`` at ``Omega_y = 1 rad/s``; it
  scales with ``Omega_y^2``.

Boundary conditions (:meth:`AxisymmetricFE.constraint`): the regularity conditions on the axis
(``m = 0``: ``U_r = U_theta = 0``; ``|m| = 1``: ``U_y = 0`` and ``U_theta = i*sign(m)*U_r``, i.e.
``V_theta = U_r`` in the folded variables of both signs; ``|m| >= 2``: all zero), and the symmetry
condition of symmetric loading at the centre plane ``y = 0``: the mirror ``y -> -y`` maps
``(u_r, u_theta, u_y)(y)`` to ``(u_r, u_theta, -u_y)(-y)`` for every order, so a symmetric
response has ``u_y = 0`` on ``y = 0`` (``u_r`` and ``u_theta`` are free there; their conjugate shear
tractions vanish naturally). The antisymmetric modes are not excited by symmetric loading.
"""

from __future__ import annotations

from functools import cached_property

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .mesh import Mesh

# Dunavant degree-6 rule on the reference triangle (weights sum to 1; multiplied by area 1/2).
_A1, _B1, _W1 = 0.501426509658179, 0.249286745170910, 0.116786275726379
_A2, _B2, _W2 = 0.873821971016996, 0.063089014491502, 0.050844906370207
_C3 = (0.053145049844817, 0.310352451033784, 0.636502499121399)
_W3 = 0.082851075618374


def _dunavant6() -> tuple[np.ndarray, np.ndarray]:
    points: list[tuple[float, float, float]] = []
    w: list[float] = []
    for a, b, wt in ((_A1, _B1, _W1), (_A2, _B2, _W2)):
        for p in ((a, b, b), (b, a, b), (b, b, a)):
            points.append(p)
            w.append(wt)
    a, b, c = _C3
    for p in ((a, b, c), (a, c, b), (b, a, c), (b, c, a), (c, a, b), (c, b, a)):
        points.append(p)
        w.append(_W3)
    bary = np.array(points)
    return bary[:, 1:], 0.5 * np.array(w)


def _shape(xi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """6-node triangle shape functions ``N (q, 6)`` and derivatives ``dN (q, 6, 2)``."""
    s, t = xi[:, 0], xi[:, 1]
    L = np.stack([1 - s - t, s, t], axis=1)
    dL = np.array([[-1.0, -1.0], [1.0, 0.0], [0.0, 1.0]])
    N = np.empty((len(s), 6))
    dN = np.empty((len(s), 6, 2))
    for a in range(3):
        N[:, a] = L[:, a] * (2 * L[:, a] - 1)
        dN[:, a] = (4 * L[:, a] - 1)[:, None] * dL[a]
    for k, (a, b) in enumerate(((0, 1), (1, 2), (2, 0))):
        N[:, 3 + k] = 4 * L[:, a] * L[:, b]
        dN[:, 3 + k] = 4 * (L[:, a, None] * dL[b] + L[:, b, None] * dL[a])
    return N, dN


class AxisymmetricFE:
    """Per-order FE matrices of an isotropic solid of revolution (dofs ``3*node + (r, t, y)``).

    Parameters
    ----------
    mesh : Mesh
        Quadratic triangle mesh of the half cross-section.
    young, poisson, density : float
        The isotropic material, as the fields of the same names of
        :class:`~wheelrail.wheelset.FlexibleWheelset` (Pa, dimensionless, kg/m^3).
    """

    def __init__(self, mesh: Mesh, young: float, poisson: float, density: float) -> None:
        self.mesh = mesh
        self.young, self.poisson, self.density = float(young), float(poisson), float(density)
        self.n_dofs = 3 * mesh.n_nodes
        xi, w = _dunavant6()
        N, dN = _shape(xi)
        X = mesh.nodes[mesh.elements]  # (e, 6, 2)
        J = np.einsum("eai,qaj->eqij", X, dN)  # d(r, y)/d(s, t)
        det = J[..., 0, 0] * J[..., 1, 1] - J[..., 0, 1] * J[..., 1, 0]
        if np.any(det <= 0):
            raise ValueError("mesh has inverted or degenerate triangles")
        row0 = np.stack([J[..., 1, 1], -J[..., 0, 1]], -1)
        row1 = np.stack([-J[..., 1, 0], J[..., 0, 0]], -1)
        Jinv = np.stack([row0, row1], -2) / det[..., None, None]
        grad = np.einsum("qaj,eqji->eqai", dN, Jinv)  # (e, q, 6, [d/dr, d/dy])
        self._N = N
        self._dr, self._dy = grad[..., 0], grad[..., 1]
        self._r = np.einsum("qa,ea->eq", N, X[..., 0])
        self._y = np.einsum("qa,ea->eq", N, X[..., 1])
        self._dV = 2 * np.pi * self._r * det * w  # volume weight of each quadrature point
        dofs = 3 * mesh.elements[:, :, None] + np.arange(3)
        self._dofs = dofs.reshape(len(mesh.elements), 18)

    def mass_properties(self) -> dict[str, float]:
        """Integrate the mass properties over the mesh.

        Same keys and meaning as
        :meth:`WheelsetGeometry.mass_properties`: ``mass``, ``half_mass``, ``half_centre_y``,
        ``inertia_axle``, ``inertia_diameter``.
        """
        dm = self.density * self._dV
        half = float(dm.sum())
        return {
            "mass": 2 * half,
            "half_mass": half,
            "half_centre_y": float((dm * self._y).sum() / half),
            "inertia_axle": 2 * float((dm * self._r**2).sum()),
            "inertia_diameter": 2 * float((dm * (self._y**2 + 0.5 * self._r**2)).sum()),
        }

    # ------------------------------------------------------------ assembly helpers
    def _assemble(self, ke: np.ndarray) -> sp.csr_matrix:
        rows = np.repeat(self._dofs, 18, axis=1).ravel()
        cols = np.tile(self._dofs, (1, 18)).ravel()
        K = sp.coo_matrix((ke.ravel(), (rows, cols)), shape=(self.n_dofs, self.n_dofs)).tocsr()
        K.sum_duplicates()
        return K

    def _vector_form(self, n_rows: int, rows: list[tuple[int, int, str]]) -> np.ndarray:
        """Build the operator ``(e, q, n_rows, 18)`` from ``(row, component, kind)`` entries.

        The kind is ``N/r``, ``-N/r``, ``dr``, ``dy`` or ``dr-N/r``.
        """
        e, q = self._r.shape
        B = np.zeros((e, q, n_rows, 6, 3))
        Nr = self._N[None] / self._r[..., None]
        table = {"N/r": Nr, "-N/r": -Nr, "dr": self._dr, "dy": self._dy, "dr-N/r": self._dr - Nr}
        for row, comp, kind in rows:
            B[:, :, row, :, comp] += table[kind]
        return B.reshape(e, q, n_rows, 18)

    def _bilinear(self, A: np.ndarray, D: np.ndarray, C: np.ndarray) -> np.ndarray:
        """Element matrices ``∫ A^T D C dV``; ``D`` is ``(k, k)`` or ``(e, q, k, k)``."""
        if D.ndim == 2:
            DC = np.einsum("st,eqtj->eqsj", D, C)
        else:
            DC = np.einsum("eqst,eqtj->eqsj", D, C)
        return np.einsum("eqsi,eqsj,eq->eij", A, DC, self._dV)

    # ------------------------------------------------------------ operators
    @cached_property
    def _strain_ops(self) -> tuple[np.ndarray, np.ndarray]:
        # rows: rr, tt, yy, ry, rt, ty; components 0 = r, 1 = V_theta, 2 = y
        Ba = self._vector_form(
            6,
            [(0, 0, "dr"), (1, 0, "N/r"), (2, 2, "dy"), (3, 0, "dy"), (3, 2, "dr"),
             (4, 1, "dr-N/r"), (5, 1, "dy")]
        )
        Bb = self._vector_form(6, [(1, 1, "-N/r"), (4, 0, "N/r"), (5, 2, "N/r")])
        return Ba, Bb

    @cached_property
    def _gradient_ops(self) -> tuple[np.ndarray, np.ndarray]:
        # rows 3*i + j: component i of u, direction j (r, theta, y), physical components
        Ga = self._vector_form(
            9,
            [(0, 0, "dr"), (1, 1, "-N/r"), (2, 0, "dy"),
             (3, 1, "dr"), (4, 0, "N/r"), (5, 1, "dy"),
             (6, 2, "dr"), (8, 2, "dy")]
        )
        Gb = self._vector_form(9, [(1, 0, "N/r"), (4, 1, "-N/r"), (7, 2, "N/r")])
        return Ga, Gb

    @cached_property
    def elasticity(self) -> np.ndarray:
        """Isotropic elasticity matrix (Pa) in the order rr, tt, yy, ry, rt, ty."""
        E, nu = self.young, self.poisson
        lam = E * nu / ((1 + nu) * (1 - 2 * nu))
        mu = E / (2 * (1 + nu))
        D = np.zeros((6, 6))
        D[:3, :3] = lam
        D[np.arange(3), np.arange(3)] += 2 * mu
        D[np.arange(3, 6), np.arange(3, 6)] = mu
        return D

    @cached_property
    def _stiffness_parts(self) -> tuple[sp.csr_matrix, sp.csr_matrix, sp.csr_matrix]:
        Ba, Bb = self._strain_ops
        return self._parts_in_m(Ba, self.elasticity, Bb)

    def _parts_in_m(self, A, D, B) -> tuple[sp.csr_matrix, sp.csr_matrix, sp.csr_matrix]:
        """Assemble ``(A'DA, A'DB + B'DA, B'DB)``, the form of an operator ``A + m*B``.

        The form is ``P0 + m*P1 + m^2*P2`` (see :func:`_in_m`).
        """
        kab = self._bilinear(A, D, B)
        return (
            self._assemble(self._bilinear(A, D, A)),
            self._assemble(kab + kab.transpose(0, 2, 1)),
            self._assemble(self._bilinear(B, D, B)),
        )

    def stiffness(self, m: int) -> sp.csr_matrix:
        """Stiffness ``K_m`` (N/m) of order ``m`` (real symmetric, unconstrained)."""
        return _in_m(self._stiffness_parts, m)

    @cached_property
    def _scalar_mass(self) -> np.ndarray:
        return np.einsum("qa,qb,eq->eab", self._N, self._N, self._dV) * self.density

    def _component_matrix(self, pairs: list[tuple[int, int]]) -> sp.csr_matrix:
        me = self._scalar_mass
        ke = np.zeros((len(me), 6, 3, 6, 3))
        for i, j in pairs:
            ke[:, :, i, :, j] = me
        return self._assemble(ke.reshape(len(me), 18, 18))

    @cached_property
    def mass(self) -> sp.csr_matrix:
        """Consistent mass matrix ``M`` (kg), the same for every order."""
        return self._component_matrix([(0, 0), (1, 1), (2, 2)])

    @cached_property
    def coriolis(self) -> sp.csr_matrix:
        """Real symmetric ``S`` (kg); the Coriolis matrix is ``G = -i*S`` for order ``+m``."""
        return self._component_matrix([(0, 1), (1, 0)])

    @cached_property
    def spin_softening(self) -> sp.csr_matrix:
        """``M_perp`` (kg): the mass of the in-plane components ``u_r, u_theta``."""
        return self._component_matrix([(0, 0), (1, 1)])

    @cached_property
    def prestress(self) -> np.ndarray:
        """Compute the centrifugal prestress at ``Omega_y = 1 rad/s`` at every quadrature point.

        In Pa per (rad/s)^2: ``(e, q, 4)`` with ``sigma_rr, sigma_tt, sigma_yy, sigma_ry``.
        """
        K0 = self._stiffness_parts[0]
        f = np.zeros(self.n_dofs)
        body = self.density * self._r  # rho * Omega^2 * r with Omega = 1
        fe = np.einsum("qa,eq,eq->ea", self._N, body, self._dV)
        np.add.at(f, 3 * self.mesh.elements, fe)
        # the m = 0 radial/axial problem decouples from torsion; solve it on its free dofs
        fixed, _ = self._fixed(0)
        fixed[:, 1] = True
        sel = np.flatnonzero(~fixed.ravel())
        u = np.zeros(self.n_dofs)
        u[sel] = spla.spsolve(K0[sel][:, sel].tocsc(), f[sel])
        Ba, _ = self._strain_ops
        strain = np.einsum("eqsj,ej->eqs", Ba, u[self._dofs])
        stress = strain @ self.elasticity.T
        return stress[..., [0, 1, 2, 3]]

    @cached_property
    def _stress_parts(self) -> tuple[sp.csr_matrix, sp.csr_matrix, sp.csr_matrix]:
        s = self.prestress
        e, q, _ = s.shape
        sig = np.zeros((e, q, 3, 3))
        sig[..., 0, 0], sig[..., 1, 1], sig[..., 2, 2] = s[..., 0], s[..., 1], s[..., 2]
        sig[..., 0, 2] = sig[..., 2, 0] = s[..., 3]
        Sig = np.zeros((e, q, 9, 9))
        for i in range(3):
            Sig[..., 3 * i : 3 * i + 3, 3 * i : 3 * i + 3] = sig
        Ga, Gb = self._gradient_ops
        return self._parts_in_m(Ga, Sig, Gb)

    def stress_stiffening(self, m: int) -> sp.csr_matrix:
        """``K_sigma,m`` at ``Omega_y = 1 rad/s`` (N/m per (rad/s)^2); multiply by ``Omega_y^2``."""
        return _in_m(self._stress_parts, m)

    # ------------------------------------------------------------ constraints and loads
    def constraint(self, m: int) -> sp.csc_matrix:
        """Map ``P`` (n_dofs x n_free) from free to all dofs for order ``m`` (either sign).

        Applies ``u_y = 0`` on ``y = 0`` (symmetric loading) and the axis regularity conditions of
        the module docstring; for ``|m| = 1`` the axis dof ``V_theta`` is slaved to ``U_r``.
        """
        fixed, slave = self._fixed(m)
        free_mask = ~fixed
        free_mask[slave, 1] = False
        free = np.flatnonzero(free_mask.ravel())
        col = np.full(self.n_dofs, -1)
        col[free] = np.arange(len(free))
        rows, cols = list(free), list(range(len(free)))
        s_nodes = np.flatnonzero(slave)
        rows += list(3 * s_nodes + 1)
        cols += list(col[3 * s_nodes])
        return sp.csc_matrix(
            (np.ones(len(rows)), (rows, cols)), shape=(self.n_dofs, len(free))
        )

    def _fixed(self, m: int) -> tuple[np.ndarray, np.ndarray]:
        """Return the fixed dofs ``(n_nodes, 3)`` and nodes whose ``V_theta`` follows ``U_r``."""
        nodes = self.mesh.nodes
        on_axis = nodes[:, 0] == 0.0
        fixed = np.zeros((self.mesh.n_nodes, 3), dtype=bool)
        fixed[nodes[:, 1] == 0.0, 2] = True
        slave = np.zeros(self.mesh.n_nodes, dtype=bool)
        am = abs(int(m))
        if am == 0:
            fixed[on_axis, 0:2] = True
        elif am == 1:
            fixed[on_axis, 2] = True
            slave[on_axis] = True
        else:
            fixed[on_axis, :] = True
        return fixed, slave

    def contact_load(self) -> np.ndarray:
        """Return the unit radial force at the contact node, any order.

        It is ``2*pi*f_m`` of a ``delta(theta)``.
        """
        f = np.zeros(self.n_dofs)
        f[3 * self.mesh.contact_node] = 1.0
        return f

    def axle_load(self) -> np.ndarray:
        """Return the unit vertical force on the journal ring, ``m = +-1``, in folded variables.

        A vertical force spread uniformly round the journal is ``cos(theta) e_r - sin(theta)
        e_theta`` per ``2*pi``; its ``m = +-1`` parts are ``(1/2, +-i/2, 0)``, i.e.
        ``(1/2, 1/2, 0)`` in ``(U_r, V_theta, U_y)`` for both signs.
        """
        f = np.zeros(self.n_dofs)
        f[3 * self.mesh.journal_node : 3 * self.mesh.journal_node + 2] = 0.5
        return f

    def response_row(self) -> np.ndarray:
        """Row reading ``U_r`` at the contact node (downwards at the bottom of the tread)."""
        return self.contact_load()


def _in_m(parts, m: int) -> sp.csr_matrix:
    """``P0 + m*P1 + m^2*P2`` for the parts of :meth:`AxisymmetricFE._parts_in_m`."""
    p0, p1, p2 = parts
    return (p0 + m * p1 + (m * m) * p2).tocsr()
