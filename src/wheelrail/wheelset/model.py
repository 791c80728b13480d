"""The public wheelset: rigid, a table of modes, measured, or the rotating flexible FE model.

Whatever its kind, a :class:`Wheelset` answers the same three questions the interaction model
asks (paper Section 2.2): its receptances ``Q^W`` (load at the contact point) and ``Q^O`` (load at
the axle box) at the contact point, and the Green's functions ``G^W``, ``G^O`` of Eqs. (4) and (6),
built from a table of modes ``(f_s, zeta_s, A_s)`` of Eq. (2).  For the flexible wheelset the
table comes either directly from its reduced model or, as in the paper, from an EMA fit of the
computed receptance with the participation factors of Eq. (5).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import asdict, dataclass, field

import numpy as np

from .._toml import TomlForm
from .._validate import non_negative, positive
from .ema import PoleEstimate, identify_modes, paper_frequency_grid
from .measured import read_frf
from .modal import ModeTable, WheelsetGreensFunctions, residual_compliance, rigid_receptance

_LOADS = ("contact", "axle")
_NO_MODES = ModeTable.from_rows([])


@dataclass(frozen=True, eq=False)
class Wheelset(TomlForm):
    """A wheelset as the interaction model sees it (immutable).

    Build one with :meth:`paper`, :meth:`flexible`, :meth:`rigid`, :meth:`from_modes` or
    :meth:`from_measured` rather than with the constructor.

    Attributes
    ----------
    kind : {"rigid", "modes", "flexible"}
        ``"rigid"``: mass only (Ref. [20] of the paper); ``"modes"``: rigid body plus fixed tables
        of elastic modes (speed-independent; also what :meth:`from_measured` gives);
        ``"flexible"``: the rotating 2.5-D FE model.
    contact_modes, axle_modes : ModeTable
        The tables of a ``"modes"`` wheelset (empty otherwise).
    fixed_mass, fixed_radius : float or None
        Total mass (kg) and rolling radius (m) of a rigid or modes wheelset; ``None`` for the
        flexible one, whose values come from its geometry.
    model : FlexibleWheelset or None
        The FE model of a flexible wheelset.  Constructing it is cheap; its mesh, matrices and
        reduction are built (or loaded from the disk cache) on first use.
    """

    kind: str
    contact_modes: ModeTable = _NO_MODES
    axle_modes: ModeTable = _NO_MODES
    fixed_mass: float | None = None
    fixed_radius: float | None = None
    model: object | None = field(default=None, repr=False)

    def __post_init__(self):
        if self.kind not in ("rigid", "modes", "flexible"):
            raise ValueError(f"Wheelset.kind must be rigid, modes or flexible, got {self.kind!r}")
        if self.kind == "flexible":
            if self.model is None:
                raise ValueError("Wheelset.model is required for a flexible wheelset")
        else:
            object.__setattr__(self, "fixed_mass", positive("mass", self.fixed_mass, "kg"))
            object.__setattr__(self, "fixed_radius", positive("radius", self.fixed_radius, "m"))

    # ---- construction -------------------------------------------------------------------------
    @classmethod
    def paper(cls) -> Wheelset:
        """The default CRH-type flexible wheelset of the paper (1105.2 kg, R = 0.43 m)."""
        from .flexible import FlexibleWheelset

        return cls(kind="flexible", model=FlexibleWheelset.paper())

    @classmethod
    def flexible(cls, model=None, **options) -> Wheelset:
        """A flexible wheelset: an existing ``FlexibleWheelset``, or one made from ``options``.

        ``options`` are ``FlexibleWheelset``'s fields (``geometry=WheelsetGeometry(...)``,
        ``mesh_size``, ``orders``, ``loss_factor``, ...), validated here.
        """
        from .flexible import FlexibleWheelset

        if model is None:
            model = FlexibleWheelset(**options)
        elif options:
            raise ValueError("give either a FlexibleWheelset or its options, not both")
        return cls(kind="flexible", model=model)

    @classmethod
    def rigid(cls, mass: float = 1105.2, radius: float = 0.43) -> Wheelset:
        """A rigid wheelset of total ``mass`` (kg) and rolling ``radius`` (m)."""
        return cls(kind="rigid", fixed_mass=mass, fixed_radius=radius)

    @classmethod
    def from_modes(
        cls,
        mass: float,
        radius: float,
        contact_modes: Iterable[tuple[float, float, float]] = (),
        axle_modes: Iterable[tuple[float, float, float]] = (),
    ) -> Wheelset:
        """A rigid body of total ``mass`` (kg) plus tables of elastic modes.

        Parameters
        ----------
        mass, radius : float
            Total wheelset mass, kg, and rolling radius, m.
        contact_modes : iterable of (f_hz, zeta, A)
            Modes of ``Q^W`` (Eq. 2): frequency in Hz, damping ratio in (0, 1), participation
            factor ``A_s`` in m/(N s^2).
        axle_modes : iterable of (f_hz, zeta, B)
            Modes of ``Q^O`` (Eq. 6), same units.
        """
        return cls(
            kind="modes",
            contact_modes=_table("contact_modes", contact_modes),
            axle_modes=_table("axle_modes", axle_modes),
            fixed_mass=mass,
            fixed_radius=radius,
        )

    @classmethod
    def from_measured(
        cls,
        path,
        mass: float,
        radius: float,
        *,
        axle_path=None,
        f_min_hz: float | None = None,
        f_max_hz: float | None = None,
        participation: str = "eq5",
        **ema_options,
    ) -> Wheelset:
        """A wheelset from a measured driving-point receptance at the contact point.

        The file (CSV ``f_hz, re, im`` or UFF dataset 58, see :mod:`.measured`) holds the total
        receptance of the half wheelset, ``Q^W`` in m/N.  The rigid part ``-1/(m_w Omega^2)``
        with ``m_w = mass/2`` is removed and the modes are identified by EMA
        (:func:`~wheelrail.wheelset.ema.identify_modes`).  ``axle_path`` does the same for
        ``Q^O``; without it the axle-box function is the rigid body only.

        Parameters
        ----------
        path, axle_path : path-like
            FRF files.
        mass, radius : float
            Total wheelset mass (kg) and rolling radius (m).
        f_min_hz, f_max_hz : float, optional
            Band to use; the data must cover it (default: all data).
        participation : {"eq5", "lstsq"}
            How the participation factors are found (see ``identify_modes``).
        **ema_options
            Passed to :func:`~wheelrail.wheelset.ema.identify_poles`.
        """
        half = 0.5 * positive("mass", mass, "kg")

        def modes_of(p):
            frf = read_frf(p)
            lo = frf.freq_hz[0] if f_min_hz is None else f_min_hz
            hi = frf.freq_hz[-1] if f_max_hz is None else f_max_hz
            frf = frf.band(lo, hi)
            q2 = frf.values - rigid_receptance(half, frf.freq_hz)
            table, _ = identify_modes(frf.freq_hz, q2, participation=participation, **ema_options)
            return table

        contact = modes_of(path)
        axle = _NO_MODES if axle_path is None else modes_of(axle_path)
        return cls(
            kind="modes",
            contact_modes=contact,
            axle_modes=axle,
            fixed_mass=mass,
            fixed_radius=radius,
        )

    @classmethod
    def from_dict(cls, data: dict) -> Wheelset:
        """Inverse of :meth:`to_dict`."""
        data = dict(data)
        kind = data.pop("kind", None)
        if kind == "paper":
            return cls.paper()
        if kind == "flexible":
            from .geometry import WheelsetGeometry

            geometry = dict(data.pop("geometry", {}))
            if "brake_disc_y" in geometry:
                geometry["brake_disc_y"] = tuple(geometry["brake_disc_y"])
            return cls.flexible(geometry=WheelsetGeometry(**geometry), **data)
        if kind == "rigid":
            return cls.rigid(mass=data["mass"], radius=data["radius"])
        if kind == "modes":
            return cls.from_modes(
                data["mass"],
                data["radius"],
                [tuple(r) for r in data.get("contact_modes", [])],
                [tuple(r) for r in data.get("axle_modes", [])],
            )
        raise ValueError(
            f"wheelset kind must be 'paper', 'flexible', 'rigid' or 'modes', got {kind!r}"
        )

    def to_dict(self) -> dict:
        """Plain data (TOML-able) that :meth:`from_dict` turns back into this wheelset.

        The paper's wheelset is written as ``{"kind": "paper"}``, any other flexible one with
        all the fields of its ``FlexibleWheelset``; a measured wheelset as its mode table.
        """
        if self.kind == "flexible":
            from .flexible import FlexibleWheelset

            if not isinstance(self.model, FlexibleWheelset):
                raise ValueError("only a FlexibleWheelset model can be written with to_dict()")
            if self.model == FlexibleWheelset.paper():
                return {"kind": "paper"}
            out = {"kind": "flexible", **asdict(self.model)}
            out["geometry"]["brake_disc_y"] = list(out["geometry"]["brake_disc_y"])
            return out
        out = {"kind": self.kind, "mass": self.fixed_mass, "radius": self.fixed_radius}
        if self.kind == "modes":
            out["contact_modes"] = [list(r) for r in self.contact_modes.rows()]
            out["axle_modes"] = [list(r) for r in self.axle_modes.rows()]
        return out

    # ---- properties ---------------------------------------------------------------------------
    @property
    def mass(self) -> float:
        """Total wheelset mass, kg."""
        return float(self.model.mass) if self.kind == "flexible" else self.fixed_mass

    @property
    def radius(self) -> float:
        """Rolling radius, m."""
        return float(self.model.radius) if self.kind == "flexible" else self.fixed_radius

    @property
    def half_mass(self) -> float:
        """``m_w``: half the wheelset mass, the rigid-body mass per wheel in Eqs. (2)-(6), kg.

        For the FE wheelset this is the model's own value (the mass of its mesh), so that
        removing ``-1/(m_w omega^2)`` from its receptance leaves no rigid-body remainder.
        """
        return float(self.model.half_mass) if self.kind == "flexible" else 0.5 * self.mass

    def natural_frequencies(self, speed: float = 0.0, f_max_hz: float = 4000.0) -> list:
        """Resonances below ``f_max_hz`` as ``(order m, f_hz)`` pairs.

        For the flexible wheelset: its natural frequencies (non-rotating at ``speed = 0``, m/s).
        For a table of modes: the contact-table frequencies with order ``None`` (a table does not
        know its mode shapes).  A rigid wheelset has none.
        """
        non_negative("speed", speed, "m/s")
        positive("f_max_hz", f_max_hz, "Hz")
        if self.kind == "flexible":
            return list(self.model.natural_frequencies(speed=speed, f_max_hz=f_max_hz))
        return [(None, float(f)) for f in self.contact_modes.f_hz if f <= f_max_hz]

    def _table(self, load: str) -> ModeTable:
        return self.contact_modes if load == "contact" else self.axle_modes


def wheelset_receptance(ws: Wheelset, freq_hz, speed: float = 0.0, *, load: str = "contact"):
    """Receptance at the contact point, ``Q^W`` (load ``"contact"``) or ``Q^O`` (``"axle"``).

    Parameters
    ----------
    ws : Wheelset
    freq_hz : array_like
        Frequencies, Hz (non-zero; negative values give the complex conjugate).
    speed : float
        Train speed, m/s; the wheelset rotates at ``speed/R``.  Only the flexible wheelset
        depends on it.
    load : {"contact", "axle"}
        Where the unit harmonic force acts: at the contact points or at the axle boxes.

    Returns
    -------
    ndarray of complex
        Displacement at the contact point per force, m/N, positive downwards,
        ``exp(+i omega t)``; rigid part ``-1/(m_w omega^2)`` included.
    """
    speed = non_negative("speed", speed, "m/s")
    load = _check_load(load)
    freq = np.asarray(freq_hz, dtype=float)
    if ws.kind == "flexible":
        return np.asarray(ws.model.receptance(freq, speed, load=load), dtype=complex)
    return rigid_receptance(ws.half_mass, freq) + ws._table(load).receptance(freq)


def wheelset_greens_functions(
    ws: Wheelset, speed: float = 0.0, *, source: str = "model", f_max_hz: float = 4000.0
) -> WheelsetGreensFunctions:
    """The Green's functions ``G^W``, ``G^O`` of Eqs. (4), (6) at train ``speed`` (m/s).

    Parameters
    ----------
    ws : Wheelset
    speed : float
        Train speed, m/s (0: not rotating).
    source : {"model", "ema"}
        ``"model"``: the modes of the wheelset itself (for the flexible wheelset,
        ``FlexibleWheelset.modal_parameters`` of its reduced model).  ``"ema"``: the paper's
        route, identifying the modes from the receptance computed on the paper's grid (0.5 Hz to
        2 kHz, 1 Hz to ``f_max_hz``, from 10 Hz) and the participation factors from Eq. (5).
    f_max_hz : float
        Upper end of the modal band, Hz.

    Returns
    -------
    WheelsetGreensFunctions
        ``.contact(t)``, ``.axle(t)`` in m/(N s), including the rigid part ``+t/m_w``.  For the
        flexible wheelset ``.contact_residual`` / ``.axle_residual`` also hold the
        quasi-static compliance of its modes above ``f_max_hz``
        (:func:`~wheelrail.wheelset.modal.residual_compliance`).
    """
    speed = non_negative("speed", speed, "m/s")
    positive("f_max_hz", f_max_hz, "Hz")
    if source == "model":
        parts = [_model_modes(ws, speed, load, f_max_hz) for load in _LOADS]
    elif source == "ema":
        parts = [_ema_modes(ws, speed, load, f_max_hz) for load in _LOADS]
    else:
        raise ValueError(f"source must be 'model' or 'ema', got {source!r}")
    (contact, u_contact), (axle, u_axle) = parts
    return WheelsetGreensFunctions(ws.half_mass, contact, axle, speed, u_contact, u_axle)


def _elastic(ws: Wheelset, freq_hz, speed: float, load: str) -> np.ndarray:
    """The receptance with its rigid part ``-1/(m_w omega^2)`` removed, m/N."""
    return wheelset_receptance(ws, freq_hz, speed, load=load) - rigid_receptance(
        ws.half_mass, freq_hz
    )


def _model_modes(ws: Wheelset, speed: float, load: str, f_max_hz: float):
    """``(table, residual)`` from the wheelset's own model; a table of modes has no residual."""
    if ws.kind == "flexible":
        table = ModeTable(*ws.model.modal_parameters(speed, load=load, f_max_hz=f_max_hz))
        f = np.linspace(10.0, 0.5 * f_max_hz, 801)
        return table, residual_compliance(table, f, _elastic(ws, f, speed, load), f[-1])
    table = ws._table(load)
    keep = table.f_hz <= f_max_hz
    return ModeTable(table.f_hz[keep], table.zeta[keep], table.A[keep]), 0.0


@dataclass(frozen=True, eq=False)
class EmaFit:
    """The paper's identification route for one receptance (what Fig. 8 shows).

    Attributes
    ----------
    modes : ModeTable
        Identified ``(f_s, zeta_s, A_s)``; ``A_s`` from Eq. (5).
    poles : PoleEstimate
        Band-by-band details of the identification.
    freq_hz : ndarray
        The paper's grid the receptance was computed on, Hz.
    q2 : ndarray
        Elastic receptance on that grid (rigid part ``-1/(m_w omega^2)`` removed), m/N.
    residual : float
        Quasi-static compliance of the modes above the band, m/N
        (:func:`~wheelrail.wheelset.modal.residual_compliance`).
    """

    modes: ModeTable
    poles: PoleEstimate
    freq_hz: np.ndarray
    q2: np.ndarray
    residual: float


def ema_fit(
    ws: Wheelset, speed: float = 0.0, *, load: str = "contact", f_max_hz: float = 4000.0
) -> EmaFit:
    """Identify the modes of ``Q^W`` (or ``Q^O``) by EMA, as the paper does (Section 3.4).

    The receptance is computed on the paper's grid (0.5 Hz to 2 kHz, 1 Hz to ``f_max_hz``,
    from 10 Hz), its rigid part removed, resonances and damping identified band by band
    (:func:`~wheelrail.wheelset.ema.identify_poles`) and the participation factors found from
    Eq. (5) with ``Im Q_2`` evaluated by the model exactly at each resonance.
    """
    speed = non_negative("speed", speed, "m/s")
    load = _check_load(load)
    freq = paper_frequency_grid(10.0, positive("f_max_hz", f_max_hz, "Hz"))

    def elastic(f):
        return _elastic(ws, f, speed, load)

    q2 = elastic(freq)
    table, poles = identify_modes(freq, q2, participation="eq5", exact=elastic)
    residual = residual_compliance(table, freq, q2, 0.5 * f_max_hz)
    return EmaFit(table, poles, freq, q2, residual)


def _ema_modes(ws: Wheelset, speed: float, load: str, f_max_hz: float):
    """``(table, residual)`` identified by EMA; a table of modes has no residual."""
    if ws.kind == "rigid" or (ws.kind == "modes" and len(ws._table(load)) == 0):
        return _NO_MODES, 0.0
    fit = ema_fit(ws, speed, load=load, f_max_hz=f_max_hz)
    return fit.modes, (fit.residual if ws.kind == "flexible" else 0.0)


def _check_load(load: str) -> str:
    if load not in _LOADS:
        raise ValueError(f"load must be 'contact' or 'axle', got {load!r}")
    return load


def _table(name: str, rows) -> ModeTable:
    try:
        return ModeTable.from_rows(rows)
    except ValueError as exc:
        raise ValueError(f"{name}: {exc}") from exc
