"""Scenario files: a :class:`~wheelrail.Scenario` written as TOML that people read, edit and diff.

A scenario file holds the same keys as :meth:`Scenario.to_toml` writes, and any of them may be
left out where a default exists, so the shortest file names only what differs from the paper:

.. code-block:: toml

    speed_kmh = 400            # or speed = 111.11 (m/s); exactly one of the two
    distance = 97.5            # m; default: 150 sleeper bays

    [[wheelsets]]              # one table per wheelset
    position = 0.0             # m at t = 0 (0 is above a sleeper)
    static_load = 80e3         # N per wheel
    wheelset = "paper"         # "paper" (flexible FE), "rigid", or a table with a 'kind' key
    roughness = [{ type = "Indentation", depth = 0.35e-3, length = 0.06, start = 49.055 }]

Defaults: ``track`` is the paper's slab track (a ``[track]`` table overrides single keys of it,
e.g. ``[track.pad] stiffness = 1e8``); a wheelset table with ``kind = "flexible"`` or
``kind = "rigid"`` starts from the paper's wheelset of that kind; ``dt``, ``contact``,
``rotating``, ``f_max_hz``, ``df_hz``, ``harmonics`` and ``rail_memory`` are those of
:class:`Scenario`.  Speeds: ``speed`` is in m/s (what :meth:`Scenario.to_toml` writes) and
``speed_kmh`` in km/h; errors about the speed quote the unit the file used.

Irregularities are tables with a ``type`` (``Smooth``, ``Indentation``, ``HarmonicRoughness``,
``Polygonisation``, ``WheelFlat``, ``ProfileRoughness``, ``RandomRoughness``) and that class's
fields; two shorthands read data instead of listing it:

* ``{ type = "ProfileRoughness", file = "profile.csv" }``: a measured profile from a CSV file of
  ``position_m,height_m`` (m), the path relative to the scenario file (see
  :meth:`ProfileRoughness.from_csv`);
* ``{ type = "RandomRoughness", spectrum = "iso3095", seed = 1 }``: the ISO 3095 limit spectrum.

Every error names the file, the key and the value, and says what is allowed; a misspelt key
names the closest known key and lists them all.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import tomllib
from collections.abc import Callable
from pathlib import Path

from ._toml import table_fields
from .excitation import Excitation, ProfileRoughness, RandomRoughness, excitation_from_dict
from .scenario import Axle, Scenario
from .track.params import Track
from .wheelset import Wheelset

_KMH = 3.6
_PAPER_BAYS = 150
_SCENARIO_KEYS = ("speed", "speed_kmh", "distance", "track", "wheelsets") + tuple(
    name for name in Scenario.__dataclass_fields__
    if name not in ("track", "speed", "distance", "wheelsets")
)
_AXLE_KEYS = ("wheelset", "position", "static_load", "roughness")
_NAMED_WHEELSETS: dict[str, Callable[[], Wheelset]] = {"paper": Wheelset.paper,
                                                    "rigid": Wheelset.rigid}
# A wheelset table of these kinds starts from the named wheelset and overrides single keys.
_DEFAULT_OF_KIND = {"flexible": "paper", "rigid": "rigid"}
_NAMED_SPECTRA = {"iso3095": RandomRoughness.iso3095}


def load_scenario(path) -> Scenario:
    """Read a scenario file (TOML); see the module docstring for its keys and defaults.

    Parameters
    ----------
    path : str or Path
        The scenario file. Paths inside it (measured profiles) are relative to its folder.

    Returns
    -------
    Scenario
        The validated scenario; ``load_scenario`` of a file holding its ``to_toml()`` gives a
        scenario with the same ``to_toml()``.

    Raises
    ------
    ValueError
        A missing or unreadable file, invalid TOML, an unknown key, a missing required key or a
        value out of range; the message starts with the file name.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ValueError(f"{path}: cannot read this scenario file ({exc.strerror or exc})") from exc
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path}: cannot read this scenario file (not UTF-8 text: {exc})") from exc
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{path}: not valid TOML ({exc})") from exc
    try:
        return _scenario_from_data(data, path.parent)
    except ValueError as exc:
        raise ValueError(f"{path}: {exc}") from exc


def _scenario_from_data(data: dict, folder: Path) -> Scenario:
    """Build the scenario a parsed scenario file describes (file paths relative to ``folder``).

    Raises ``ValueError`` naming the key for anything :func:`load_scenario` would refuse.
    """
    optional = tuple(key for key in _SCENARIO_KEYS if key != "wheelsets")
    data = table_fields("scenario", data, ("wheelsets",), optional)
    speed_kmh = data.pop("speed_kmh", None)
    data["speed"] = _speed_m_per_s(data.get("speed"), speed_kmh)
    track_table = data.get("track", {})
    defaults = Track.paper().to_dict()
    if isinstance(track_table, dict) and isinstance(track_table.get("pad"), dict) and (
            "table" in track_table["pad"]):
        # A measured pad replaces the paper's whole: its stiffness and damping are the table's.
        del defaults["pad"]
    data["track"] = Track.from_dict(_merged(defaults, track_table, "track"))
    if "distance" not in data:
        data["distance"] = _PAPER_BAYS * data["track"].sleeper_spacing
    wheelsets = data["wheelsets"]
    if not isinstance(wheelsets, list) or not wheelsets:
        raise ValueError(
            "wheelsets must be one or more [[wheelsets]] tables, got"
            f" {type(wheelsets).__name__} {wheelsets!r}"
        )
    data["wheelsets"] = [
        _axle(f"wheelsets[{i}]", table, folder) for i, table in enumerate(wheelsets)
    ]
    try:
        return Scenario(**data)
    except ValueError as exc:
        if speed_kmh is not None and "speed" in str(exc):
            raise ValueError(f"{exc} (from speed_kmh = {speed_kmh!r} km/h)") from exc
        raise


def _speed_m_per_s(speed, speed_kmh):
    """Return the speed, m/s, from ``speed`` (m/s) or ``speed_kmh`` (km/h), whichever is given."""
    if (speed is None) == (speed_kmh is None):
        raise ValueError(
            "give the train speed once: speed_kmh (km/h, e.g. speed_kmh = 400) or speed (m/s)"
        )
    if speed_kmh is None:
        return speed
    if isinstance(speed_kmh, bool) or not isinstance(speed_kmh, int | float) or not (
        math.isfinite(speed_kmh) and speed_kmh > 0
    ):
        raise ValueError(f"speed_kmh = {speed_kmh!r}: the train speed must be a number > 0 km/h")
    return speed_kmh / _KMH


def _axle(where: str, table, folder: Path) -> Axle:
    table = table_fields(where, table, (), _AXLE_KEYS)
    wheelset = table.get("wheelset", "paper")
    if isinstance(wheelset, str):
        if wheelset not in _NAMED_WHEELSETS:
            raise ValueError(
                f"{where}.wheelset = {wheelset!r}: use one of {', '.join(_NAMED_WHEELSETS)} or a"
                " table with a 'kind' key"
            )
        model = _NAMED_WHEELSETS[wheelset]()
    else:
        kind = wheelset.get("kind") if isinstance(wheelset, dict) else None
        if kind in _DEFAULT_OF_KIND:
            defaults = _NAMED_WHEELSETS[_DEFAULT_OF_KIND[kind]]().to_dict()
            wheelset = _merged(defaults, wheelset, f"{where}.wheelset")
        try:
            model = Wheelset.from_dict(wheelset)
        except ValueError as exc:
            raise ValueError(f"{where}.wheelset: {exc}") from exc
    roughness = table.get("roughness", [])
    if not isinstance(roughness, list):
        raise ValueError(
            f"{where}.roughness must be a list of irregularity tables, got {roughness!r}"
        )
    items = tuple(
        _irregularity(f"{where}.roughness[{i}]", item, folder) for i, item in enumerate(roughness)
    )
    try:
        return Axle(wheelset=model, position=table.get("position", 0.0),
                    static_load=table.get("static_load", 80e3), roughness=items)
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from exc


def _irregularity(where: str, item, folder: Path) -> Excitation:
    if not isinstance(item, dict) or "type" not in item:
        known = ", ".join(sorted(Excitation._kinds))
        raise ValueError(
            f"{where} must be a table with a 'type' key (one of {known}), got {item!r}"
        )
    item = dict(item)
    kind = Excitation._kinds.get(item["type"])
    if kind is ProfileRoughness and "file" in item:
        options = table_fields(where, item, ("type", "file"), ("on", "contact_length"))
        csv_path = folder / str(options.pop("file"))
        del options["type"]
        return ProfileRoughness.from_csv(csv_path, **options)
    if kind is RandomRoughness and "spectrum" in item:
        options = table_fields(where, item, ("type", "spectrum"),
                               ("on", "seed", "period", "lines_per_band"))
        del options["type"]
        spectrum = options.pop("spectrum")
        if spectrum not in _NAMED_SPECTRA:
            raise ValueError(
                f"{where}.spectrum = {spectrum!r}: the known spectra are"
                f" {', '.join(_NAMED_SPECTRA)} (or give levels_db and wavelengths_m)"
            )
        return _NAMED_SPECTRA[spectrum](**options)
    if kind is not None:
        fields = tuple(f.name for f in dataclasses.fields(kind))  # type: ignore[arg-type]
        table_fields(where, item, ("type",), fields)
    try:
        return excitation_from_dict(item)
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from exc


def _merged(defaults: dict, given, where: str) -> dict:
    """``defaults`` with the keys of the table ``given`` replacing theirs, table by table."""
    if not isinstance(given, dict):
        raise ValueError(f"{where} must be a table of keys, got {type(given).__name__} {given!r}")
    out = copy.deepcopy(defaults)
    for key, value in given.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merged(out[key], value, f"{where}.{key}")
        else:
            out[key] = value
    return out
