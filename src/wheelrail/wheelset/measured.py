"""Measured driving-point receptances: reading and checking CSV and UFF type 58 files.

A measured wheelset FRF enters the model through the same EMA path as a computed one
(:mod:`wheelrail.wheelset.ema`, paper Section 2.2.1, Eqs. 2 and 5).  This module only turns a
file into a clean, checked ``(freq_hz, receptance)`` pair and says clearly what is wrong when it
cannot:

- CSV: columns ``f_hz, re, im`` (receptance in m/N, ``exp(+i omega t)``), an optional header row
  naming them, comma or whitespace separated;
- UFF (universal file) dataset 58, function type 4 (frequency response function), read with
  ``pyuff``.  Mobility (ordinate type 11) and accelerance (12) are converted to receptance by
  dividing by ``i omega`` and ``-omega^2``.

:func:`measured_modes` turns such a file into the mode table of a wheelset, after checking that
its low-frequency part, less the identified modes, is the rigid body of the declared mass.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

import numpy as np

from .ema import identify_modes
from .modal import ModeTable, rigid_receptance

#: Fewest points accepted: below this no band of a lightly damped wheelset can be fitted.
MIN_POINTS = 16
#: Largest accepted relative difference between the mass implied by the low-frequency receptance
#: (less the identified modes) and the declared one: a wrong mass or unit is a factor off, the
#: misfit of the identified modes a few per cent at most.
MASS_TOLERANCE = 0.2

# UFF58 record 9 field 1: the physical quantity of the ordinate (response) over force.
_UFF_RESPONSE = {8: "displacement", 11: "velocity", 12: "acceleration"}


@dataclass(frozen=True, eq=False)
class MeasuredReceptance:
    """A checked driving-point receptance on an increasing frequency grid.

    Attributes
    ----------
    freq_hz : ndarray
        Strictly increasing, positive frequencies, Hz.
    values : ndarray
        Complex receptance, m/N (displacement per force, positive in the force's direction).
    source : str
        Where it came from (file name), for messages.
    """

    freq_hz: np.ndarray
    values: np.ndarray
    source: str = ""

    def __post_init__(self):
        """Check the FRF and store it as read-only arrays (``ValueError`` names a bad value)."""
        f, q = check_frf(self.freq_hz, self.values, where=self.source)
        f.flags.writeable = False
        q.flags.writeable = False
        object.__setattr__(self, "freq_hz", f)
        object.__setattr__(self, "values", q)

    def band(self, f_min_hz: float, f_max_hz: float) -> MeasuredReceptance:
        """Return the part within ``[f_min_hz, f_max_hz]``; raises if the data do not cover it."""
        f = self.freq_hz
        # Half a step of tolerance: a grid ending at 3999.9 Hz "covers" 4000 Hz.
        tol = 0.5 * float(np.min(np.diff(f)))
        if f_min_hz < f[0] - tol or f_max_hz > f[-1] + tol:
            raise ValueError(
                f"{self.source or 'FRF'}: data cover {f[0]:g}-{f[-1]:g} Hz, which does not "
                f"include the requested band {f_min_hz:g}-{f_max_hz:g} Hz"
            )
        sel = (f >= f_min_hz - tol) & (f <= f_max_hz + tol)
        return MeasuredReceptance(f[sel], self.values[sel], self.source)


def check_frf(freq_hz, values, *, where: str = "") -> tuple[np.ndarray, np.ndarray]:
    """Validate an FRF: finite, >= MIN_POINTS points, strictly increasing positive frequencies.

    Returns copies as ``(float array, complex array)``; raises ``ValueError`` naming the problem
    (and the first offending row, counted from 0) otherwise.
    """
    label = f"{where}: " if where else ""
    f = np.array(freq_hz, dtype=float).reshape(-1)
    q = np.array(values, dtype=complex).reshape(-1)
    if f.size != q.size:
        raise ValueError(f"{label}{f.size} frequencies but {q.size} receptance values")
    if f.size < MIN_POINTS:
        raise ValueError(f"{label}only {f.size} points; need at least {MIN_POINTS}")
    bad = np.flatnonzero(~np.isfinite(f))
    if bad.size:
        raise ValueError(f"{label}frequency is NaN or infinite at row {bad[0]}")
    bad = np.flatnonzero(~np.isfinite(q))
    if bad.size:
        raise ValueError(f"{label}receptance is NaN or infinite at row {bad[0]}")
    if f[0] <= 0:
        raise ValueError(f"{label}frequencies must be > 0 Hz (the rigid part is singular at 0)")
    step = np.diff(f)
    bad = np.flatnonzero(step == 0)
    if bad.size:
        raise ValueError(f"{label}duplicate frequency {f[bad[0]]:g} Hz at row {bad[0] + 1}")
    bad = np.flatnonzero(step < 0)
    if bad.size:
        raise ValueError(
            f"{label}frequencies are not increasing: {f[bad[0] + 1]:g} Hz at row {bad[0] + 1} "
            f"follows {f[bad[0]]:g} Hz; sort the data"
        )
    return f, q


def read_csv(path) -> MeasuredReceptance:
    """Read a receptance from CSV with columns ``f_hz, re, im`` (header row optional)."""
    path = Path(path)
    try:
        text = path.read_text()
    except UnicodeDecodeError:
        raise ValueError(
            f"{path.name}: not a text file; a .csv/.txt FRF holds rows 'f_hz, re, im'"
        ) from None
    lines = [ln.strip() for ln in text.splitlines()]
    lines = [ln for ln in lines if ln and not ln.startswith("#")]
    if not lines:
        raise ValueError(f"{path.name}: file is empty")
    rows = [ln.replace(",", " ").split() for ln in lines]
    if not _is_numeric(rows[0]):
        header = [h.lower() for h in rows[0]]
        if header != ["f_hz", "re", "im"]:
            raise ValueError(
                f"{path.name}: header must be 'f_hz, re, im', got {', '.join(rows[0])!r}"
            )
        rows = rows[1:]
    for i, row in enumerate(rows):
        if len(row) != 3:
            raise ValueError(
                f"{path.name}: data row {i} has {len(row)} columns; expected 3 (f_hz, re, im)"
            )
        if not _is_numeric(row):
            raise ValueError(f"{path.name}: data row {i} is not numeric: {' '.join(row)!r}")
    data = np.array(rows, dtype=float).reshape(-1, 3)
    return MeasuredReceptance(data[:, 0], data[:, 1] + 1j * data[:, 2], path.name)


def write_csv(path, freq_hz, values) -> None:
    """Write a receptance as CSV ``f_hz, re, im`` with a header (inverse of :func:`read_csv`)."""
    q = np.asarray(values, dtype=complex)
    data = np.column_stack([np.asarray(freq_hz, dtype=float), q.real, q.imag])
    np.savetxt(path, data, delimiter=",", header="f_hz,re,im", comments="", fmt="%.12e")


def read_uff(path, *, dataset: int | None = None) -> MeasuredReceptance:
    """Read a receptance from a UFF file, dataset type 58 (function type 4, FRF).

    Parameters
    ----------
    path : path-like
        The ``.uff``/``.unv`` file.
    dataset : int, optional
        Index among the file's FRF datasets; required when the file holds more than one.
    """
    pyuff = _pyuff()

    path = Path(path)
    try:
        uff = pyuff.UFF(str(path))
        sets = uff.read_sets()
    except Exception as exc:  # pyuff raises bare Exceptions for unreadable files
        raise ValueError(f"{path.name}: not a readable UFF file ({exc})") from exc
    sets = [sets] if isinstance(sets, dict) else list(sets)
    frfs = [s for s in sets if s.get("type") == 58 and s.get("func_type") == 4]
    if not frfs:
        raise ValueError(f"{path.name}: no dataset 58 with function type 4 (FRF) in the file")
    if dataset is None:
        if len(frfs) > 1:
            raise ValueError(f"{path.name}: {len(frfs)} FRF datasets; choose one with dataset=")
        dataset = 0
    if not 0 <= dataset < len(frfs):
        raise ValueError(f"{path.name}: dataset={dataset} but the file has {len(frfs)} FRFs")
    s = frfs[dataset]
    f = np.asarray(s["x"], dtype=float)
    h = np.asarray(s["data"], dtype=complex)
    kind = _UFF_RESPONSE.get(int(s.get("ordinate_spec_data_type", 8)))
    if kind is None:
        raise ValueError(
            f"{path.name}: ordinate type {s.get('ordinate_spec_data_type')} is not displacement "
            "(8), velocity (11) or acceleration (12) per force"
        )
    f, h = check_frf(f, h, where=path.name)
    omega = 2 * np.pi * f
    if kind == "velocity":
        h = h / (1j * omega)
    elif kind == "acceleration":
        h = h / (-(omega**2))
    return MeasuredReceptance(f, h, path.name)


def _pyuff() -> ModuleType:
    """Import pyuff on first use, saying which extra provides it if it is missing."""
    try:
        import pyuff
    except ImportError as err:
        raise ImportError("UFF files need pyuff: pip install 'wheelrail[ema]'") from err
    return pyuff


def write_uff(path, freq_hz, values) -> None:
    """Write a receptance as one UFF dataset 58 (ASCII, displacement per force)."""
    pyuff = _pyuff()

    ds = pyuff.prepare_58(
        binary=0,
        id1="wheelrail driving-point receptance",
        func_type=4,
        rsp_node=1,
        rsp_dir=3,
        ref_node=1,
        ref_dir=3,
        x=np.asarray(freq_hz, dtype=float),
        data=np.asarray(values, dtype=complex),
        abscissa_spec_data_type=18,
        ordinate_spec_data_type=8,
        orddenom_spec_data_type=13,
    )
    pyuff.UFF(str(path)).write_sets(ds, mode="overwrite")


def read_frf(path, **options) -> MeasuredReceptance:
    """Read a CSV (``.csv``, ``.txt``) or UFF (``.uff``, ``.unv``) receptance by file extension."""
    suffix = Path(path).suffix.lower()
    if suffix in (".csv", ".txt"):
        return read_csv(path)
    if suffix in (".uff", ".unv"):
        return read_uff(path, **options)
    raise ValueError(f"{Path(path).name}: unknown FRF file type {suffix!r}; use .csv or .uff")


def measured_modes(
    path,
    half_mass: float,
    f_min_hz: float | None = None,
    f_max_hz: float | None = None,
    participation: str = "eq5",
    **ema_options,
) -> ModeTable:
    """Identify the Eq. (2) modes of a measured receptance of a half wheelset of ``half_mass``.

    Parameters
    ----------
    path : path-like
        The FRF file (:func:`read_frf`), total receptance in m/N.
    half_mass : float
        ``m_w``, kg: the rigid part ``-1/(m_w Omega^2)`` is removed before identification.
    f_min_hz, f_max_hz : float, optional
        Band to use, Hz (default: all data); the data must cover it.
    participation : {"eq5", "lstsq"}
        How the participation factors are found (:func:`~wheelrail.wheelset.ema.identify_modes`).
    **ema_options
        Passed to :func:`~wheelrail.wheelset.ema.identify_poles`.

    Raises
    ------
    ValueError
        If the file cannot be read, does not cover the band, or its low-frequency receptance
        does not match the rigid body of ``half_mass`` (:func:`check_rigid_mass`).
    """
    frf = read_frf(path)
    lo = frf.freq_hz[0] if f_min_hz is None else f_min_hz
    hi = frf.freq_hz[-1] if f_max_hz is None else f_max_hz
    frf = frf.band(lo, hi)
    q2 = frf.values - rigid_receptance(half_mass, frf.freq_hz)
    table, _ = identify_modes(frf.freq_hz, q2, participation=participation, **ema_options)
    check_rigid_mass(frf, half_mass, table)
    return table


def check_rigid_mass(frf: MeasuredReceptance, half_mass: float, modes: ModeTable) -> None:
    """Check that the receptance less its identified modes is the rigid body of ``half_mass``.

    Below half the lowest identified resonance (all the data if none) a free wheelset's total
    receptance is the rigid line ``-1/(m_w Omega^2)`` plus the low-frequency tails of its modes.
    Strong modes make those tails large (a quarter of the rigid line and more), so the tails of
    the identified modes (Eq. 2) are taken off first and the mass the remainder implies,
    ``-1/(Re(Q - Q_2) Omega^2)``, must match ``half_mass`` within :data:`MASS_TOLERANCE`.  The
    modes are identified from ``Q`` less the declared rigid line, which a wrong mass shifts by a
    real ``1/Omega^2`` term; their poles and their Eq. (5) participation factors (from
    ``Im Q_2``) do not take it up, so a wrong mass still shows, by the mass the data imply.

    Raises
    ------
    ValueError
        Naming the declared and the implied mass, or saying that the data has no point below
        the first resonance to check it on.
    """
    f_low = 0.5 * float(modes.f_hz.min()) if len(modes) else np.inf
    sel = frf.freq_hz < f_low
    if not sel.any():
        raise ValueError(
            f"{frf.source}: no data below {f_low:.4g} Hz (half the first resonance) to check the "
            "declared mass against the rigid-body line; include lower frequencies"
        )
    implied = implied_half_mass(frf.freq_hz[sel], frf.values[sel], modes)
    if not (implied > 0 and abs(implied / half_mass - 1.0) <= MASS_TOLERANCE):
        raise ValueError(
            f"{frf.source}: the receptance below {frf.freq_hz[sel][-1]:.4g} Hz, less its"
            f" {len(modes)} identified mode(s), implies a wheelset mass of {2 * implied:.6g} kg,"
            f" not the declared {2 * half_mass:.6g} kg; check the mass and the units of the FRF"
            " (m/N)"
        )


def implied_half_mass(freq_hz, values, modes: ModeTable) -> float:
    """Return the half-wheelset mass ``m_w`` (kg) that a receptance less ``modes`` implies.

    The median over ``freq_hz`` (Hz) of ``-1/(Re(Q - Q_2) Omega^2)``, ``Q`` the receptance
    ``values`` (m/N) and ``Q_2`` the modes' Eq. (2) receptance: a rigid body plus exactly those
    modes gives its mass at every frequency.
    """
    freq = np.asarray(freq_hz, dtype=float)
    rigid_part = np.asarray(values, dtype=complex) - modes.receptance(freq)
    return float(np.median(-1.0 / (rigid_part.real * (2 * np.pi * freq) ** 2)))


def _is_numeric(row) -> bool:
    try:
        [float(x) for x in row]
    except ValueError:
        return False
    return True
