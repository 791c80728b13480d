"""What one simulation runs: the track, the wheelsets on it, their loads and irregularities.

A :class:`Scenario` is immutable and validated on construction, so a simulation never starts on
input it cannot resolve.  Positions are in m along the track (0 above a sleeper); every wheelset
moves at the same ``speed`` and wheelset ``k`` is at ``x = position_k + speed*t``.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from ._toml import TomlForm
from ._validate import finite, positive
from .excitation import Excitation, excitation_from_dict
from .track.moving import check_speed
from .track.params import Track
from .wheelset import Wheelset

_CONTACTS = ("hertz", "linear")


@dataclass(frozen=True, eq=False)
class Axle:
    """One wheelset on the track (by symmetry: one wheel on one rail).

    Parameters
    ----------
    wheelset : Wheelset
        Its model (rigid, table of modes, measured or flexible).
    position : float
        ``a_k``, its position along the track at ``t = 0``, m.
    static_load : float
        ``P_k0``, half the axle load (the force per wheel), N; the paper: 80 kN.
    roughness : iterable of Excitation
        Its irregularities (rail and wheel); they superpose. Empty: smooth.
    """

    wheelset: Wheelset
    position: float = 0.0
    static_load: float = 80e3
    roughness: tuple[Excitation, ...] = ()

    def to_dict(self) -> dict:
        """Plain data (TOML-able) that :meth:`from_dict` turns back into this axle."""
        return {
            "wheelset": self.wheelset.to_dict(),
            "position": self.position,
            "static_load": self.static_load,
            "roughness": [item.to_dict() for item in self.roughness],
        }

    @classmethod
    def from_dict(cls, data: dict) -> Axle:
        """Inverse of :meth:`to_dict`; bad values raise ``ValueError`` naming the field."""
        data = dict(data)
        unknown = set(data) - {"wheelset", "position", "static_load", "roughness"}
        if unknown:
            raise ValueError(f"Axle: unknown field(s) {sorted(unknown)}")
        if "wheelset" not in data:
            raise ValueError("Axle.wheelset is required (e.g. {kind = 'rigid', mass = 1105.2})")
        return cls(
            wheelset=Wheelset.from_dict(data["wheelset"]),
            position=data.get("position", 0.0),
            static_load=data.get("static_load", 80e3),
            roughness=tuple(excitation_from_dict(r) for r in data.get("roughness", [])),
        )

    def __post_init__(self):
        """Check and normalise the fields; a bad one raises ``ValueError`` naming it."""
        if not isinstance(self.wheelset, Wheelset):
            raise ValueError(
                f"Axle.wheelset must be a wheelrail.Wheelset, got {type(self.wheelset).__name__}"
            )
        object.__setattr__(self, "position", finite("Axle.position", self.position, "m"))
        object.__setattr__(
            self, "static_load", positive("Axle.static_load", self.static_load, "N")
        )
        items = tuple(self.roughness) if isinstance(self.roughness, Iterable) else None
        if items is None or not all(isinstance(r, Excitation) for r in items):
            raise ValueError(
                "Axle.roughness must be a list of irregularities (wr.Smooth(), wr.Indentation(...),"
                f" ...), got {self.roughness!r}"
            )
        object.__setattr__(self, "roughness", items)


@dataclass(frozen=True, eq=False)
class Scenario(TomlForm):
    """A simulation of one or more wheelsets rolling at constant speed over the track.

    Parameters
    ----------
    track : Track
        The periodic track.
    speed : float
        Train speed ``c``, m/s (> 0, below the track's limit).
    distance : float
        Distance the wheelsets travel, m; the run lasts ``distance/speed``.
    wheelsets : iterable of Axle
        The wheelsets, at distinct positions.
    dt : float
        Time step, s. The default, 3.125e-5 s, is half the paper's 6.25e-5 s: at the paper's
        step the peak of an impact with loss of contact comes out 3 % low with a rigid wheelset
        and 8.5 % low with the flexible one (the force peaks about 0.2 ms after contact
        returns); at half of it the peak is within 0.5 % of finer steps.
    contact : {"hertz", "linear"}
        Hertz contact with loss of contact (Eqs. 9, 10), or the Hertz spring linearised at the
        static load (the force may then become negative; no loss of contact).
    rotating : bool
        True: the wheelset Green's functions at the running speed (rotating). False: the same
        wheelset translating without rotation (the paper's comparison).
    f_max_hz, df_hz, harmonics : float, float, int
        Resolution of the rail's moving Green's function: highest frequency (Hz), frequency step
        (Hz; the rail's memory is held for ``1/(2*df_hz)`` s) and the load-position harmonics
        ``j = -harmonics..harmonics``.
    rail_memory : float or None
        How long the rail remembers a force, s: the rail's Green's function is cut there with a
        short ``cos^2`` fade (over its last fifth).  ``None``: the longest the Green's function
        holds, ``1/(2*df_hz)``.  A run no longer than the memory is never cut.
    """

    track: Track
    speed: float
    distance: float
    wheelsets: tuple[Axle, ...]
    dt: float = 3.125e-5
    contact: str = "hertz"
    rotating: bool = True
    f_max_hz: float = 4000.0
    df_hz: float = 0.5
    harmonics: int = 15
    rail_memory: float | None = None

    def __post_init__(self):
        """Check and normalise the fields; a bad one raises ``ValueError`` naming it."""
        if not isinstance(self.track, Track):
            raise ValueError(f"Scenario.track must be a wheelrail.Track, got {self.track!r}")
        speed = positive("Scenario.speed", self.speed, "m/s")
        check_speed(self.track, speed)
        object.__setattr__(self, "speed", speed)
        object.__setattr__(self, "distance", positive("Scenario.distance", self.distance, "m"))
        object.__setattr__(self, "dt", positive("Scenario.dt", self.dt, "s"))
        object.__setattr__(self, "f_max_hz", positive("Scenario.f_max_hz", self.f_max_hz, "Hz"))
        object.__setattr__(self, "df_hz", positive("Scenario.df_hz", self.df_hz, "Hz"))
        if isinstance(self.harmonics, bool) or int(self.harmonics) != self.harmonics or (
            self.harmonics < 0
        ):
            raise ValueError(f"Scenario.harmonics must be a whole number >= 0, got "
                             f"{self.harmonics!r}")
        object.__setattr__(self, "harmonics", int(self.harmonics))
        if self.contact not in _CONTACTS:
            raise ValueError(f"Scenario.contact must be 'hertz' or 'linear', got {self.contact!r}")
        if not isinstance(self.rotating, bool):
            raise ValueError(f"Scenario.rotating must be true or false, got {self.rotating!r}")
        axles = tuple(self.wheelsets)
        if not axles or not all(isinstance(a, Axle) for a in axles):
            raise ValueError("Scenario.wheelsets must be a non-empty list of wr.Axle(...)")
        positions = np.array([a.position for a in axles])
        gaps = np.abs(positions[:, None] - positions[None, :]) + np.eye(len(axles))
        if np.any(gaps < 1e-6):
            raise ValueError(
                f"Scenario.wheelsets: two wheelsets at the same position ({positions.tolist()} m);"
                " give each its own position"
            )
        object.__setattr__(self, "wheelsets", axles)
        if self.rail_memory is not None:
            memory = positive("Scenario.rail_memory", self.rail_memory, "s")
            if memory > 0.5 / self.df_hz * (1 + 1e-12):
                raise ValueError(
                    f"Scenario.rail_memory = {memory} s is longer than the {0.5 / self.df_hz:.4g} s"
                    f" that df_hz = {self.df_hz} Hz resolves; use rail_memory <= "
                    f"{0.5 / self.df_hz:.4g} s or df_hz <= {0.5 / memory:.4g} Hz"
                )
            if memory < 2.0 * self.dt:
                raise ValueError(
                    f"Scenario.rail_memory = {memory} s is shorter than two time steps; use"
                    f" rail_memory >= {2.0 * self.dt:.4g} s"
                )
            object.__setattr__(self, "rail_memory", memory)
        if self.dt * 2.0 * self.f_max_hz > 1.0 + 1e-12:
            raise ValueError(
                f"Scenario.dt = {self.dt} s cannot resolve the Green's functions up to f_max_hz ="
                f" {self.f_max_hz} Hz; use dt <= {0.5 / self.f_max_hz:.4g} s"
            )

    def to_dict(self) -> dict:
        """Plain data (TOML-able) that :meth:`from_dict` turns back into this scenario."""
        out = {
            "speed": self.speed,
            "distance": self.distance,
            "dt": self.dt,
            "contact": self.contact,
            "rotating": self.rotating,
            "f_max_hz": self.f_max_hz,
            "df_hz": self.df_hz,
            "harmonics": self.harmonics,
            "track": self.track.to_dict(),
            "wheelsets": [axle.to_dict() for axle in self.wheelsets],
        }
        if self.rail_memory is not None:
            out["rail_memory"] = self.rail_memory
        return out

    @classmethod
    def from_dict(cls, data: dict) -> Scenario:
        """Inverse of :meth:`to_dict`; bad values raise ``ValueError`` naming the field."""
        data = dict(data)
        fields = set(cls.__dataclass_fields__)
        unknown = set(data) - fields
        if unknown:
            raise ValueError(
                f"Scenario: unknown field(s) {sorted(unknown)}; known: {sorted(fields)}"
            )
        for name in ("track", "speed", "distance", "wheelsets"):
            if name not in data:
                raise ValueError(f"Scenario.{name} is required")
        data["track"] = Track.from_dict(data["track"])
        data["wheelsets"] = [Axle.from_dict(a) for a in data["wheelsets"]]
        return cls(**data)

    @property
    def duration(self) -> float:
        """Length of the run, s."""
        return self.distance / self.speed

    @property
    def n_steps(self) -> int:
        """Number of time steps after ``t = 0``."""
        return int(np.floor(self.duration / self.dt + 1e-9))

    @property
    def positions(self) -> np.ndarray:
        """``a_k``, the wheelsets' positions at ``t = 0``, m."""
        return np.array([a.position for a in self.wheelsets])

    @property
    def offsets(self) -> tuple[float, ...]:
        """Every distinct ``a_k - a_j`` (m): the offsets the rail Green's function needs."""
        a = self.positions
        return tuple(sorted({round(float(d), 9) for d in (a[:, None] - a[None, :]).ravel()}))
