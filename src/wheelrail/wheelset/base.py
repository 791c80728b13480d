"""What every wheelset is to the interaction model, and the wheelsets defined by a table of modes.

A wheelset answers the questions the interaction model asks (paper Section 2.2): its mass and
rolling radius, its receptances ``Q^W`` (load at the contact point) and ``Q^O`` (load at the axle
box) at the contact point, and the modes ``(f_s, zeta_s, A_s)`` of Eq. (2) from which the
Green's functions of Eqs. (4) and (6) are built.  :class:`Wheelset` is that protocol: each kind
is one subclass that implements ``mass``, ``radius``, ``_receptance``, ``_modal_parameters`` and
its TOML form, while the public methods check the arguments once for every kind.

The kinds: :class:`RigidWheelset` (mass only), :class:`ModalWheelset` (rigid body plus fixed
tables of elastic modes, also what a measured FRF gives) and
:class:`~wheelrail.wheelset.flexible.FlexibleWheelset` (the rotating 2.5-D FE model).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from .._toml import TomlForm, table_fields
from .._validate import choice, finite_array, non_negative, positive
from ..paper import WHEELSET_MASS, WHEELSET_RADIUS
from .modal import ModeTable, rigid_receptance

if TYPE_CHECKING:
    from .flexible import FlexibleWheelset

#: where the unit harmonic force acts: at the contact points or at the axle boxes
LOADS = ("contact", "axle")
NO_MODES = ModeTable.from_rows([])


def check_load(load) -> str:
    """Return ``load`` if it is ``"contact"`` or ``"axle"``, else raise ``ValueError``."""
    return choice("load", load, LOADS)


class Wheelset(TomlForm, ABC):
    """A wheelset as the interaction model sees it (immutable).

    Build one with :meth:`paper`, :meth:`flexible`, :meth:`rigid`, :meth:`from_modes` or
    :meth:`from_measured`; read one with :meth:`from_dict` / :meth:`from_toml`.

    A new kind of wheelset is a subclass that sets ``kind`` (its name in TOML), has the
    attributes ``mass`` and ``radius`` and implements :meth:`_receptance`,
    :meth:`_modal_parameters`, :meth:`_natural_frequencies`, :meth:`to_dict` and
    :meth:`_from_fields`; the arguments reach those methods already checked.

    Attributes
    ----------
    mass : float
        Total wheelset mass, kg.
    radius : float
        Rolling radius, m.
    """

    kind: ClassVar[str]
    _kinds: ClassVar[dict[str, type[Wheelset]]] = {}

    def __init_subclass__(cls, **kwargs):
        """Register a subclass that sets ``kind`` under that name, for :meth:`from_dict`."""
        super().__init_subclass__(**kwargs)
        if "kind" in cls.__dict__:
            Wheelset._kinds[cls.kind] = cls

    # ---- the protocol -------------------------------------------------------------------------
    if TYPE_CHECKING:
        # A kind provides these as dataclass fields or as read-only properties; declared here
        # for the type checker only, since a property here would block a subclass's field.
        @property
        def mass(self) -> float:
            """Total wheelset mass, kg."""

        @property
        def radius(self) -> float:
            """Rolling radius, m."""

    @property
    def half_mass(self) -> float:
        """``m_w``: half the wheelset mass, the rigid-body mass per wheel in Eqs. (2)-(6), kg."""
        return 0.5 * self.mass

    @abstractmethod
    def _receptance(self, freq_hz: np.ndarray, speed: float, load: str) -> np.ndarray:
        """:meth:`receptance` for checked arguments."""

    @abstractmethod
    def _modal_parameters(self, speed: float, load: str, f_max_hz: float) -> ModeTable:
        """:meth:`modal_parameters` for checked arguments."""

    @abstractmethod
    def _natural_frequencies(self, speed: float, f_max_hz: float) -> list:
        """:meth:`natural_frequencies` for checked arguments."""

    def _residual(self, speed: float, load: str, f_max_hz: float) -> float:
        """Quasi-static compliance (m/N) of modes above ``f_max_hz`` that the table leaves out."""
        return 0.0

    def prepare(self) -> None:
        """Build now what the wheelset would otherwise build on first use (its FE model).

        A flexible wheelset builds its finite-element model (or loads it from the disk cache);
        the other kinds have nothing to build.  No answer depends on it, since every method
        builds what it needs: it lets the caller choose when the cost is paid (and report it).
        """

    @abstractmethod
    def to_dict(self) -> dict:
        """Plain data (TOML-able) holding every field, with ``kind`` naming the class."""

    @classmethod
    @abstractmethod
    def _from_fields(cls, data: dict) -> Wheelset:
        """Inverse of :meth:`to_dict` without the ``kind`` key."""

    # ---- public methods, arguments checked once for every kind --------------------------------
    def receptance(self, freq_hz, *, speed: float = 0.0, load: str = "contact") -> np.ndarray:
        """Receptance at the contact point, ``Q^W`` (load ``"contact"``) or ``Q^O`` (``"axle"``).

        Parameters
        ----------
        freq_hz : array_like
            Frequencies, Hz, any shape; non-zero and finite (negative values give the complex
            conjugate of ``|f|``).
        speed : float
            Train speed, m/s; the wheelset rotates at ``speed/R``.  Only the flexible wheelset
            depends on it.
        load : {"contact", "axle"}
            Where the unit harmonic force acts: at the contact points or at the axle boxes.

        Returns
        -------
        ndarray of complex
            Displacement at the contact point per force, m/N, positive downwards,
            ``exp(+i omega t)``, the shape of ``freq_hz``; the rigid part ``-1/(m_w omega^2)``
            included.
        """
        freq = finite_array("freq_hz", freq_hz, "Hz")
        if np.any(freq == 0.0):
            raise ValueError("freq_hz must not contain 0: a free body has no static receptance")
        speed = non_negative("speed", speed, "m/s")
        return np.asarray(self._receptance(freq, speed, check_load(load)), dtype=complex)

    def modal_parameters(
        self, *, speed: float = 0.0, load: str = "contact", f_max_hz: float = 4000.0
    ) -> ModeTable:
        """Return the Eq. (2) modes ``(f_s, zeta_s, A_s)`` of ``Q^W`` or ``Q^O`` up to ``f_max_hz``.

        Parameters
        ----------
        speed : float
            Train speed, m/s.
        load : {"contact", "axle"}
            Which receptance (``A_s`` of Eq. 4 or ``B_s`` of Eq. 6).
        f_max_hz : float
            Highest resonance frequency kept, Hz.
        """
        speed = non_negative("speed", speed, "m/s")
        f_max = positive("f_max_hz", f_max_hz, "Hz")
        return self._modal_parameters(speed, check_load(load), f_max)

    def residual_compliance(
        self, *, speed: float = 0.0, load: str = "contact", f_max_hz: float = 4000.0
    ) -> float:
        """Quasi-static compliance of the modes above ``f_max_hz``, m/N (0 for a finite table).

        Eq. (2) with the table of :meth:`modal_parameters` leaves it out; arguments as there.
        """
        speed = non_negative("speed", speed, "m/s")
        f_max = positive("f_max_hz", f_max_hz, "Hz")
        return float(self._residual(speed, check_load(load), f_max))

    def natural_frequencies(self, speed: float = 0.0, f_max_hz: float = 4000.0) -> list:
        """Resonances below ``f_max_hz`` (Hz) as ``(order m, f_hz)`` pairs, sorted by frequency.

        For the flexible wheelset: its natural frequencies at ``speed = 0`` (m/s), else the
        fixed-frame rotating resonances.  For a table of modes: the contact-table frequencies
        with order ``None`` (a table does not know its mode shapes).  A rigid wheelset has none.
        """
        speed = non_negative("speed", speed, "m/s")
        return self._natural_frequencies(speed, positive("f_max_hz", f_max_hz, "Hz"))

    # ---- construction -------------------------------------------------------------------------
    @staticmethod
    def paper() -> FlexibleWheelset:
        """Build the paper's flexible CRH-type wheelset (Section 3.1), R = 0.43 m.

        The paper states 1105.2 kg; the FE model of the default geometry weighs 1104.8 kg
        (its :attr:`mass`), which is the value its receptances and Green's functions use.
        """
        from .flexible import FlexibleWheelset

        return FlexibleWheelset.paper()

    @staticmethod
    def flexible(**options) -> FlexibleWheelset:
        """Build a flexible FE wheelset from ``FlexibleWheelset``'s fields, validated here.

        ``options``: ``geometry=WheelsetGeometry(...)``, ``mesh_size``, ``orders``,
        ``loss_factor``, ... (see :class:`~wheelrail.wheelset.flexible.FlexibleWheelset`).
        """
        from .flexible import FlexibleWheelset

        return FlexibleWheelset(**options)

    @staticmethod
    def rigid(mass: float = WHEELSET_MASS, radius: float = WHEELSET_RADIUS) -> RigidWheelset:
        """Build a rigid wheelset of total ``mass`` (kg) and rolling ``radius`` (m) (Ref. [20])."""
        return RigidWheelset(mass=mass, radius=radius)

    @staticmethod
    def from_modes(
        mass: float,
        radius: float,
        contact_modes: Iterable[tuple[float, float, float]] = (),
        axle_modes: Iterable[tuple[float, float, float]] = (),
    ) -> ModalWheelset:
        """Build a rigid body of total ``mass`` (kg) plus tables of elastic modes.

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
        return ModalWheelset(
            mass=mass,
            radius=radius,
            contact_modes=mode_table("contact_modes", contact_modes),
            axle_modes=mode_table("axle_modes", axle_modes),
        )

    @staticmethod
    def from_measured(
        path,
        mass: float,
        radius: float,
        *,
        axle_path=None,
        f_min_hz: float | None = None,
        f_max_hz: float | None = None,
        participation: str = "eq5",
        **ema_options,
    ) -> ModalWheelset:
        """Build a wheelset from a measured driving-point receptance at the contact point.

        The file (CSV ``f_hz, re, im`` or UFF dataset 58, see :mod:`.measured`) holds the total
        receptance of the half wheelset, ``Q^W`` in m/N.  Its low-frequency part must agree
        with the rigid body of the declared ``mass``; the rigid part ``-1/(m_w Omega^2)`` with
        ``m_w = mass/2`` is then removed and the modes are identified by EMA
        (:func:`~wheelrail.wheelset.ema.identify_modes`).  ``axle_path`` does the same for
        ``Q^O``; without it the axle-box function is the rigid body only.

        Parameters
        ----------
        path, axle_path : path-like
            FRF files.
        mass, radius : float
            Total wheelset mass (kg) and rolling radius (m).
        f_min_hz, f_max_hz : float, optional
            Band to use, Hz; the data must cover it (default: all data).
        participation : {"eq5", "lstsq"}
            How the participation factors are found (see ``identify_modes``).
        **ema_options
            Passed to :func:`~wheelrail.wheelset.ema.identify_poles`.
        """
        from .measured import measured_modes

        half = 0.5 * positive("mass", mass, "kg")
        positive("radius", radius, "m")

        def modes_of(p):
            return measured_modes(p, half, f_min_hz, f_max_hz, participation, **ema_options)

        axle = NO_MODES if axle_path is None else modes_of(axle_path)
        contact = modes_of(path)
        return ModalWheelset(mass=mass, radius=radius, contact_modes=contact, axle_modes=axle)

    @classmethod
    def from_dict(cls, data: dict) -> Wheelset:
        """Inverse of :meth:`to_dict`: ``kind`` names the class, the other keys its fields.

        Unknown, misspelt and missing keys and values of the wrong type raise ``ValueError``
        naming the key.
        """
        if not isinstance(data, dict) or "kind" not in data:
            raise ValueError(
                f"a wheelset table needs a 'kind' key, one of {', '.join(sorted(cls._kinds))}"
            )
        data = dict(data)
        kind = choice("Wheelset.kind", data.pop("kind"), sorted(cls._kinds))
        return cls._kinds[kind]._from_fields(data)


@dataclass(frozen=True, eq=False)
class RigidWheelset(Wheelset):
    """A rigid wheelset: its receptances are ``-1/(m_w Omega^2)`` at any speed.

    Parameters
    ----------
    mass : float
        Total wheelset mass, kg.
    radius : float
        Rolling radius, m.
    """

    kind: ClassVar[str] = "rigid"
    mass: float
    radius: float

    def __post_init__(self):
        """Check and normalise the fields; a bad one raises ``ValueError`` naming it."""
        object.__setattr__(self, "mass", positive("mass", self.mass, "kg"))
        object.__setattr__(self, "radius", positive("radius", self.radius, "m"))

    def table(self, load: str) -> ModeTable:
        """Return the elastic modes of the receptance for ``load`` (none for a rigid wheelset)."""
        return NO_MODES

    def _receptance(self, freq_hz, speed, load):
        return rigid_receptance(self.half_mass, freq_hz) + self.table(load).receptance(freq_hz)

    def _modal_parameters(self, speed, load, f_max_hz):
        table = self.table(load)
        keep = table.f_hz <= f_max_hz
        return ModeTable(table.f_hz[keep], table.zeta[keep], table.A[keep])

    def _natural_frequencies(self, speed, f_max_hz):
        return [(None, float(f)) for f in self.table("contact").f_hz if f <= f_max_hz]

    def to_dict(self) -> dict:
        """``kind``, ``mass`` (kg) and ``radius`` (m)."""
        return {"kind": self.kind, "mass": self.mass, "radius": self.radius}

    @classmethod
    def _from_fields(cls, data: dict) -> RigidWheelset:
        return cls(**table_fields("rigid wheelset", data, ("mass", "radius")))


@dataclass(frozen=True, eq=False)
class ModalWheelset(RigidWheelset):
    """A rigid body plus fixed tables of elastic modes (speed-independent).

    Parameters
    ----------
    mass, radius : float
        Total wheelset mass, kg, and rolling radius, m.
    contact_modes : ModeTable
        Modes ``(f_s, zeta_s, A_s)`` of ``Q^W`` (Eq. 2).
    axle_modes : ModeTable
        Modes ``(f_so, zeta_so, B_s)`` of ``Q^O`` (Eq. 6).
    """

    kind: ClassVar[str] = "modes"
    contact_modes: ModeTable = NO_MODES
    axle_modes: ModeTable = NO_MODES

    def __post_init__(self):
        """Check the mass, the radius and that both tables are ``ModeTable`` s."""
        super().__post_init__()
        for name in ("contact_modes", "axle_modes"):
            if not isinstance(getattr(self, name), ModeTable):
                raise ValueError(f"{name} must be a ModeTable; use Wheelset.from_modes for rows")

    def table(self, load: str) -> ModeTable:
        """Return the elastic modes of ``Q^W`` (``load="contact"``) or ``Q^O`` (``"axle"``)."""
        return self.contact_modes if load == "contact" else self.axle_modes

    def to_dict(self) -> dict:
        """``kind``, ``mass``, ``radius`` and both tables as lists of ``[f_hz, zeta, A]`` rows."""
        return {
            **super().to_dict(),
            "contact_modes": [list(r) for r in self.contact_modes.rows()],
            "axle_modes": [list(r) for r in self.axle_modes.rows()],
        }

    @classmethod
    def _from_fields(cls, data: dict) -> ModalWheelset:
        keys = ("mass", "radius", "contact_modes", "axle_modes")
        data = table_fields("modes wheelset", data, keys)
        return cls(
            mass=data["mass"],
            radius=data["radius"],
            contact_modes=mode_table("contact_modes", data["contact_modes"]),
            axle_modes=mode_table("axle_modes", data["axle_modes"]),
        )


def mode_table(name: str, rows) -> ModeTable:
    """Build a :class:`ModeTable` from ``(f_hz, zeta, A)`` rows (``ValueError`` names ``name``)."""
    try:
        return ModeTable.from_rows(rows)
    except (ValueError, TypeError) as exc:
        raise ValueError(f"{name}: {exc}") from exc
