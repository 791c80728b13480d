"""Flexible rotating wheelset built from the 2.5-D FE model (paper Sections 2.2, 3.1, 3.2, 3.4).

:class:`FlexibleWheelset` chains the geometry (:mod:`.geometry`), the gmsh mesh (:mod:`.mesh`), the
axisymmetric Fourier elements (:mod:`.fe`) and the per-order modal reduction with rotation
(:mod:`.rotating`). The built model -- mesh and reduced matrices of every order -- is cached on
disk (:func:`wheelrail.cache.cached_arrays`) keyed by every input it depends on; rotation speed
and loss factor are applied afterwards, so one cached model serves all speeds.  Parameters that
would make the build run for hours (a mesh far too fine, too many orders, a basis cut-off far too
high) are refused on construction, from an estimate of the work.

It provides the receptances ``Q^W`` (load at the contact point) and ``Q^O`` (load at the axle box)
of Fig. 5, the non-rotating natural frequencies and rotating resonances of Table 2, and the modal
parameters ``(f_s, zeta_s, A_s)`` of the elastic part of a receptance in the form of Eq. (2),
``Q_2(Omega) = sum_s A_s/(Omega_s^2 + 2i*zeta_s*Omega_s*Omega - Omega^2)``, taken directly from the
poles and residues of the reduced model: a pole ``p`` (fixed frame, ``Re p > 0``) with residue
``c`` gives ``Omega_s = |p|``, ``zeta_s = Im(p)/|p|`` and ``A_s = -2*Re(p)*Re(c)`` (the Eq. (2)
term has residue ``-A_s/(2*Omega_d)`` at ``p``; the small imaginary part of ``c`` that a rotating,
hysteretically damped wheelset has cannot be represented by a real ``A_s`` and is dropped, which
is the approximation the paper also makes).
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import asdict, dataclass, field, fields
from functools import cached_property
from typing import ClassVar

import numpy as np
from threadpoolctl import threadpool_limits

from .. import _validate as v
from .._toml import table_fields
from ..cache import cached_arrays
from ..paper import WHEELSET_LOSS_FACTOR, WHEELSET_ORDERS
from .base import Wheelset
from .fe import AxisymmetricFE
from .geometry import WheelsetGeometry, polygon_moment
from .mesh import Mesh, mesh_wheelset
from .modal import ModeTable, residual_compliance, rigid_receptance
from .rotating import PoleSet, ReducedOrder, order_poles, receptance_from_poles, reduce_order

#: BLAS threads for the FE build.  Its sparse factorisations and ARPACK iterations work on
#: matrices too small for a second thread to pay: one built the paper wheelset 2.3x faster than
#: two on 2 cores (``python benchmarks/bench_wheelset.py`` measures both).
BUILD_BLAS_THREADS = 1

#: bump when the cached model changes meaning
_SCHEMA = 2
#: speeds whose pole sets a wheelset keeps in memory (the least recently used is dropped first):
#: a parameter study revisits a few speeds, and each set holds every order's poles and residues
POLE_SPEEDS_KEPT = 8
#: required elements per shortest wavelength (shear waves in the axle, bending waves in the web) at
#: the highest requested frequency. Calibrated by the mesh convergence study (tests): with 24 the
#: natural frequencies below 4 kHz are within 0.5 % of a mesh twice as fine (the re-entrant corners
#: of the wheel, not the wavelength, limit the convergence, hence the large number)
ELEMENTS_PER_WAVELENGTH = 24.0
#: mesh nodes per (part area / element size^2) of gmsh's 6-node triangles (752, 2244 and 7821
#: nodes at mesh_size 0.04, 0.02, 0.01 m for the default geometry: 7.0, 5.6, 4.9)
_NODES_PER_CELL = 6.0
#: largest estimated mesh, nodes (the paper's has 2244 and builds in seconds)
MAX_NODES = 100_000
#: largest estimated nodes x (orders + 1), the size of the reduction work (paper: 24 700)
MAX_NODE_ORDERS = 1_000_000
#: non-rotating modes per order below 10 kHz for the default geometry (24-25 per order); by
#: Weyl's law the count grows as the cross-section area times f_cut^2
_MODES_AT_10KHZ = 25.0
#: largest estimated Ritz basis per order (the companion eigenproblem is dense in twice that)
MAX_MODES_PER_ORDER = 1000


@dataclass(frozen=True, eq=False)
class BuiltModel:
    """The expensive, speed-independent part of a flexible wheelset: mesh and reduced orders.

    Attributes
    ----------
    mesh : Mesh
        The FE mesh of the half cross-section.
    orders : tuple of ReducedOrder
        Reduced matrices of orders ``0..M``.
    """

    mesh: Mesh
    orders: tuple[ReducedOrder, ...]

    def to_arrays(self) -> dict[str, np.ndarray]:
        """Flat name -> array form for the disk cache."""
        mesh = self.mesh
        out = {
            "nodes": mesh.nodes,
            "elements": mesh.elements,
            "special_nodes": np.array([mesh.contact_node, mesh.journal_node]),
            "rigid": np.array([self.orders[1].rigid_contact, self.orders[1].rigid_axle]),
        }
        for m, red in enumerate(self.orders):
            for name in ReducedOrder.array_names():
                out[f"m{m}_{name}"] = getattr(red, name)
        return out

    @classmethod
    def from_arrays(cls, arrays, n_orders: int) -> BuiltModel:
        """Inverse of :meth:`to_arrays` for orders ``0..n_orders``."""
        c, j = (int(x) for x in arrays["special_nodes"])
        mesh = Mesh(nodes=arrays["nodes"], elements=arrays["elements"], contact_node=c,
                    journal_node=j)
        rigid_c, rigid_o = (float(x) for x in arrays["rigid"])
        orders = []
        for m in range(n_orders + 1):
            parts = {name: arrays[f"m{m}_{name}"] for name in ReducedOrder.array_names()}
            if m == 1:
                parts.update(rigid_contact=rigid_c, rigid_axle=rigid_o)
            orders.append(ReducedOrder(**parts))
        return cls(mesh=mesh, orders=tuple(orders))


@dataclass(frozen=True)
class ResonancePair:
    """One row of Table 2: a non-rotating mode and the two fixed-frame resonances it splits into.

    Attributes
    ----------
    m : int
        Circumferential order ``|m|`` of the mode.
    f0_hz, zeta0 : float
        Natural frequency (Hz) and damping ratio of the mode at rest.
    A0 : float
        Its participation factor in the contact receptance at rest, Eq. (2) (1/kg).
    f_lower_hz, zeta_lower : float
        The lower of the two resonances in rotation (Hz) and its damping ratio.
    f_upper_hz, zeta_upper : float
        The upper one; for ``m = 0`` both resonances are one and the same.
    """

    m: int
    f0_hz: float
    zeta0: float
    A0: float
    f_lower_hz: float
    zeta_lower: float
    f_upper_hz: float
    zeta_upper: float


@dataclass(frozen=True)
class FlexibleWheelset(Wheelset):
    """A flexible rotating wheelset of revolution (immutable).

    Constructing one is cheap; its mesh, matrices and reduction are built (or loaded from the
    disk cache) on first use.

    Parameters
    ----------
    geometry : WheelsetGeometry
        Shape of the wheelset (default: the CRH-type wheelset tuned to the paper).
    mesh_size : float
        Element edge length in the axle (m); the wheel uses ``min(mesh_size, thinnest)/2``.
    orders : int
        Circumferential orders ``-orders..orders`` (paper: 10).
    young : float
        Young's modulus (Pa).
    poisson : float
        Poisson's ratio.
    density : float
        Mass density (kg/m^3).
    loss_factor : float
        Material loss factor ``eta``, applied in the body frame with the sign of ``omega_b``.
    f_cut_hz : float
        Non-rotating modes up to this frequency (Hz) form each order's basis; keep it at least
        twice the highest frequency of interest.
    stress_stiffening : bool
        Include the centrifugal stress stiffening ``K_sigma``.
    """

    kind: ClassVar[str] = "flexible"
    geometry: WheelsetGeometry = field(default_factory=WheelsetGeometry)
    mesh_size: float = 0.02
    orders: int = WHEELSET_ORDERS
    young: float = 2.1e11
    poisson: float = 0.3
    density: float = 7850.0
    loss_factor: float = WHEELSET_LOSS_FACTOR
    f_cut_hz: float = 10000.0
    stress_stiffening: bool = True

    def __post_init__(self) -> None:
        """Check the fields and refuse a model too large to build (``ValueError`` names why)."""
        if not isinstance(self.geometry, WheelsetGeometry):
            raise ValueError(
                f"geometry must be a WheelsetGeometry, got {type(self.geometry).__name__}"
            )
        v.positive("mesh_size", self.mesh_size, "m")
        v.integer("orders", self.orders, 1)
        v.positive("young", self.young, "Pa")
        v.number("poisson", self.poisson)
        if not 0.0 < float(self.poisson) < 0.5:
            raise ValueError(f"poisson must lie in (0, 0.5), got {self.poisson!r}")
        v.positive("density", self.density, "kg/m^3")
        v.non_negative("loss_factor", self.loss_factor)
        v.positive("f_cut_hz", self.f_cut_hz, "Hz")
        v.boolean("stress_stiffening", self.stress_stiffening)
        self._check_work()

    def _check_work(self) -> None:
        """Refuse, before any work, a model whose build could not finish in reasonable time."""
        g = self.geometry
        wheel_size = 0.5 * min(self.mesh_size, g.thinnest_section())
        cells = 0.0
        for name, poly in g.outline().items():
            h = self.mesh_size if name == "axle" else wheel_size
            cells += polygon_moment(poly, 0, 0) / h**2
        nodes = _NODES_PER_CELL * cells
        if nodes > MAX_NODES:
            raise ValueError(
                f"mesh_size={self.mesh_size} m would need about {nodes:.3g} mesh nodes (at most "
                f"{MAX_NODES} are accepted); the paper's 0.02 m gives 2244; increase mesh_size"
            )
        if nodes * (self.orders + 1) > MAX_NODE_ORDERS:
            raise ValueError(
                f"orders={self.orders} with about {nodes:.0f} mesh nodes is too much work "
                f"(nodes x orders at most {MAX_NODE_ORDERS}); the paper uses orders=10, use at "
                f"most {int(MAX_NODE_ORDERS / nodes) - 1}"
            )
        area = sum(polygon_moment(poly, 0, 0) for poly in g.outline().values())
        default_area = sum(
            polygon_moment(poly, 0, 0) for poly in WheelsetGeometry().outline().values()
        )
        modes = _MODES_AT_10KHZ * (area / default_area) * (self.f_cut_hz / 1e4) ** 2
        if min(modes, 3 * nodes) > MAX_MODES_PER_ORDER:
            f_ok = 1e4 * math.sqrt(MAX_MODES_PER_ORDER / _MODES_AT_10KHZ / (area / default_area))
            raise ValueError(
                f"f_cut_hz={self.f_cut_hz:g} would keep about {modes:.3g} modes per order (at "
                f"most {MAX_MODES_PER_ORDER}); twice the highest frequency of interest is "
                f"enough, at most {f_ok:.0f} Hz"
            )

    @classmethod
    def paper(cls) -> FlexibleWheelset:
        """Build the paper's wheelset (Section 3.1): default CRH-type geometry, M = 10, eta = 0.002.

        The paper states 1105.2 kg; this model of it weighs 1104.8 kg (:attr:`mass`).
        """
        return cls()

    # ------------------------------------------------------------ TOML form
    def to_dict(self) -> dict:
        """Every field, the geometry as a table of its own (``kind = "flexible"``)."""
        out = {"kind": self.kind, **asdict(self)}
        out["geometry"] = self.geometry.to_dict()
        return out

    @classmethod
    def _from_fields(cls, data: dict) -> FlexibleWheelset:
        names = tuple(f.name for f in fields(cls))
        data = table_fields("flexible wheelset", data, names)
        data["geometry"] = WheelsetGeometry.from_dict(data["geometry"])
        return cls(**data)

    # ------------------------------------------------------------ the built model
    def _inputs(self) -> dict:
        return {
            "schema": _SCHEMA,
            "geometry": asdict(self.geometry),
            "mesh_size": float(self.mesh_size),
            "orders": int(self.orders),
            "young": float(self.young),
            "poisson": float(self.poisson),
            "density": float(self.density),
            "f_cut_hz": float(self.f_cut_hz),
        }

    @cached_property
    def _model(self) -> BuiltModel:
        arrays = cached_arrays("wheelset-fe", self._inputs(), lambda: self._build().to_arrays())
        return BuiltModel.from_arrays(arrays, self.orders)

    def prepare(self) -> None:
        """Build the FE model now (mesh, matrices, reduction), or load it from the disk cache."""
        self._model  # noqa: B018 -- the cached property builds it

    def _build(self) -> BuiltModel:
        mesh = mesh_wheelset(self.geometry, self.mesh_size)
        with threadpool_limits(limits=BUILD_BLAS_THREADS, user_api="blas"):
            fe = AxisymmetricFE(mesh, self.young, self.poisson, self.density)
            orders = tuple(reduce_order(fe, m, self.f_cut_hz) for m in range(self.orders + 1))
        return BuiltModel(mesh=mesh, orders=orders)

    @property
    def mesh(self) -> Mesh:
        """The FE mesh of the half cross-section."""
        return self._model.mesh

    def reduced_order(self, m: int) -> ReducedOrder:
        """Return the reduced matrices of order ``|m|`` (``0 <= m <= orders``)."""
        return self._model.orders[v.integer("m", m, 0, self.orders)]

    # ------------------------------------------------------------ simple properties
    @cached_property
    def mass(self) -> float:
        """Total mass of the wheelset (kg), exact from the geometry."""
        return self.geometry.mass_properties(self.density)["mass"]

    @property
    def radius(self) -> float:
        """Rolling radius R (m)."""
        return self.geometry.rolling_radius

    def rotation_speed(self, speed: float) -> float:
        """Spin ``Omega_y = c/R`` (rad/s) at train speed ``speed`` (m/s, >= 0)."""
        return self._spin(v.non_negative("speed", speed, "m/s"))

    def _spin(self, speed: float) -> float:
        """:meth:`rotation_speed` for a speed already checked."""
        return float(speed) / self.radius

    # ------------------------------------------------------------ checks
    def _check_range(self, f_max_hz: float) -> None:
        f_max = v.positive("f_max_hz", f_max_hz, "Hz")
        if self.f_cut_hz < 2 * f_max:
            raise ValueError(
                f"f_cut_hz={self.f_cut_hz} is below twice the highest frequency {f_max} Hz; "
                f"raise f_cut_hz to at least {2 * f_max:.0f}"
            )
        E, nu, rho = self.young, self.poisson, self.density
        c_shear = math.sqrt(E / (2 * (1 + nu)) / rho)
        h_axle = self.mesh_size
        h_wheel = 0.5 * min(h_axle, self.geometry.thinnest_section())
        t = self.geometry.web_thickness
        D = E * t**3 / (12 * (1 - nu**2))
        lam_bend = 2 * math.pi / (rho * t * (2 * math.pi * f_max) ** 2 / D) ** 0.25
        lam_shear = c_shear / f_max
        for name, lam, h in (("shear", lam_shear, h_axle), ("web bending", lam_bend, h_wheel)):
            if lam < ELEMENTS_PER_WAVELENGTH * h:
                raise ValueError(
                    f"mesh_size={self.mesh_size} m is too coarse for {f_max:.0f} Hz: the {name} "
                    f"wavelength {lam:.3f} m needs elements of at most "
                    f"{lam / ELEMENTS_PER_WAVELENGTH:.4f} m; reduce mesh_size or f_max"
                )
        lowest = math.sqrt(self.reduced_order(self.orders).lam[0]) / (2 * math.pi)
        if lowest < f_max:
            raise ValueError(
                f"orders={self.orders} does not converge up to {f_max:.0f} Hz: order "
                f"{self.orders} still has a mode at {lowest:.0f} Hz; increase orders until the "
                "highest order has no mode below the highest frequency"
            )

    # ------------------------------------------------------------ poles
    @cached_property
    def _poles(self) -> OrderedDict[float, list[PoleSet]]:
        """The pole sets of the last :data:`POLE_SPEEDS_KEPT` spins ``Omega_y`` (rad/s) used."""
        return OrderedDict()

    def pole_sets(self, speed: float) -> list[PoleSet]:
        """Poles and residues of every order and damping branch at train speed ``speed`` (m/s).

        The sets of the last :data:`POLE_SPEEDS_KEPT` speeds asked for are kept in memory.
        """
        return self._pole_sets(self.rotation_speed(speed))

    def _pole_sets(self, omega: float) -> list[PoleSet]:
        """:meth:`pole_sets` at the spin ``omega`` (rad/s)."""
        key = float(omega)
        kept = self._poles
        if key in kept:
            kept.move_to_end(key)
            return kept[key]
        sets = []
        for m in range(self.orders + 1):
            sets += order_poles(
                self.reduced_order(m), m, omega, self.loss_factor, self.stress_stiffening
            )
        kept[key] = sets
        while len(kept) > POLE_SPEEDS_KEPT:
            kept.popitem(last=False)  # the least recently used speed
        return sets

    def _resonances(self, speed: float, load: str | None, f_max_hz: float) -> list[tuple]:
        """Physical fixed-frame poles with ``0 < Re p <= 2*pi*f_max``: ``(order, p, residue)``."""
        omega = self._spin(speed)
        out = []
        for ps in self._pole_sets(omega):
            if omega == 0.0 and ps.order < 0:
                continue  # at rest +-m are degenerate: count the pair once, residues doubled
            twice = 2.0 if omega == 0.0 and ps.order > 0 else 1.0
            p = ps.poles - ps.order * omega
            keep = ps.physical() & (p.real > 0) & (p.real <= 2 * np.pi * f_max_hz)
            for j in np.flatnonzero(keep):
                c = twice * ps.residues(load)[j] if load else 0.0
                if load and c == 0.0:
                    continue  # an order this load does not excite (the axle box: only m = +-1)
                out.append((ps.order, p[j], c))
        out.sort(key=lambda x: x[1].real)
        return out

    # ------------------------------------------------------------ the wheelset protocol
    def _natural_frequencies(self, speed: float, f_max_hz: float) -> list:
        """Natural frequencies (speed 0) or fixed-frame rotating resonances (speed > 0).

        ``(m, f_hz)`` sorted by frequency, rigid modes excluded. At rest ``m >= 0`` (the orders
        ``+-m`` are degenerate); in rotation ``m`` is the signed order whose body-frame resonance
        appears at ``f_hz`` in the fixed frame.
        """
        self._check_range(f_max_hz)
        return [(int(m), float(abs(p)) / (2 * np.pi)) for m, p, _ in
                self._resonances(speed, None, f_max_hz)]

    def _receptance(self, freq_hz: np.ndarray, speed: float, load: str) -> np.ndarray:
        """Vertical receptance at the space-fixed contact point from the poles of every order."""
        omega = self._spin(speed)
        self._check_range(float(np.max(np.abs(freq_hz))))
        rigid = self.reduced_order(1).rigid_factor(load)
        Q = receptance_from_poles(self._pole_sets(omega), rigid, omega, freq_hz.ravel(), load)
        return Q.reshape(freq_hz.shape)

    def _modal_parameters(self, speed: float, load: str, f_max_hz: float) -> ModeTable:
        """Eq. (2) parameters of the elastic part of ``Q^W`` or ``Q^O`` from the reduced model.

        Resonance frequencies ``|p|/2pi`` (Hz), damping ratios ``Im p/|p|`` and participation
        factors ``-2 Re p Re c`` (1/kg, i.e. m/N rad^2/s^2), sorted by frequency. Resonances
        whose ``|A|`` is below ``1e-9`` of the largest (not excited by this load) are left out;
        for the axle-box load (a transfer receptance) ``A`` may be negative.
        """
        self._check_range(f_max_hz)
        res = self._resonances(speed, load, f_max_hz)
        p = np.array([x[1] for x in res])
        c = np.array([x[2] for x in res])
        A = -2 * p.real * c.real
        # modes the load cannot excite (e.g. m = 0 torsion at rest) come out at rounding level
        keep = np.abs(A) > 1e-9 * np.max(np.abs(A))
        return ModeTable(np.abs(p[keep]) / (2 * np.pi), p[keep].imag / np.abs(p[keep]), A[keep])

    def _residual(self, speed: float, load: str, f_max_hz: float) -> float:
        """Return the compliance of the modes above ``f_max_hz`` (see ``residual_compliance``)."""
        table = self._modal_parameters(speed, load, f_max_hz)
        f = np.linspace(10.0, 0.5 * f_max_hz, 801)
        elastic = self._receptance(f, speed, load) - rigid_receptance(self.half_mass, f)
        return residual_compliance(table, f, elastic, f[-1])

    def resonance_pairs(self, speed: float, f_max_hz: float = 4000.0) -> list[ResonancePair]:
        """Table 2: each non-rotating mode and the two fixed-frame resonances it splits into.

        The n-th non-rotating mode of order ``|m|`` is paired with the n-th body-frame resonance
        of the orders ``+m`` and ``-m`` (resonances of one order do not cross at these speeds).

        Parameters
        ----------
        speed : float
            Train speed, m/s.
        f_max_hz : float
            Highest natural frequency at rest listed, Hz.

        Returns
        -------
        list of ResonancePair
            Sorted by ``f0_hz``.
        """
        self._check_range(f_max_hz)
        omega = self.rotation_speed(speed)
        rest = {ps.order: ps for ps in self._pole_sets(0.0) if ps.branch == 1}
        spin = {ps.order: ps for ps in self._pole_sets(omega) if ps.branch == 1}

        def ordered(ps: PoleSet, shift: float) -> tuple[np.ndarray, np.ndarray]:
            keep = ps.physical()
            lam, c = ps.poles[keep], ps.contact_residues[keep]
            i = np.argsort(lam.real)
            return lam[i] - shift, c[i]

        out = []
        for m in range(self.orders + 1):
            p0, c0 = ordered(rest[m], 0.0)
            a0 = -2 * p0.real * c0.real * (2.0 if m > 0 else 1.0)
            lo, _ = ordered(spin[m], m * omega)
            hi, _ = ordered(spin[-m], -m * omega) if m > 0 else (lo, None)
            for n in np.flatnonzero(p0.real <= 2 * np.pi * f_max_hz):
                pair = sorted((lo[n], hi[n]), key=lambda z: z.real)
                out.append(ResonancePair(
                    m=m, f0_hz=float(abs(p0[n]) / (2 * np.pi)),
                    zeta0=float(p0[n].imag / abs(p0[n])), A0=float(a0[n]),
                    f_lower_hz=float(abs(pair[0]) / (2 * np.pi)),
                    zeta_lower=float(pair[0].imag / abs(pair[0])),
                    f_upper_hz=float(abs(pair[1]) / (2 * np.pi)),
                    zeta_upper=float(pair[1].imag / abs(pair[1])),
                ))
        out.sort(key=lambda pair: pair.f0_hz)
        return out
