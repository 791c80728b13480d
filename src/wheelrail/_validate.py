"""Parameter checks shared by every parameter object and public entry point.

Each check names the offending field and says what would work, so a bad input never reaches the
numerics (where it would come back as NaN or a silently wrong curve): a value of the wrong type
raises :class:`ArgumentTypeError` (a ``TypeError``), a wrong value ``ValueError``.  A number must
be a real number: ``True``, strings, ``None`` and lists are refused with the field's name rather
than converted (``float("1e3")`` or ``float(True)`` would hide a typing mistake).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from numbers import Integral, Real

import numpy as np


class ArgumentTypeError(TypeError, ValueError):
    """A field or argument of the wrong type.

    A ``TypeError``, as Python users expect; it is also a ``ValueError`` because wheelrail
    raised ``ValueError`` for every bad input before it told the two apart, and code that
    catches that must keep working.
    """


def instance(name: str, value, kind: type | tuple[type, ...], example: str = ""):
    """Return ``value`` if it is an instance of ``kind``, else raise naming ``name``.

    ``example`` shows how to make a right one (e.g. ``"wr.Track.paper()"``).
    """
    if not isinstance(value, kind):
        kinds = kind if isinstance(kind, tuple) else (kind,)
        wanted = " or ".join(k.__name__ for k in kinds)
        hint = f" (e.g. {example})" if example else ""
        raise ArgumentTypeError(f"{name} must be a {wanted}{hint}, got {type(value).__name__}")
    return value


def number(name: str, value, unit: str = "") -> float:
    """Return ``value`` as a float if it is a real number (not a bool), else raise naming ``name``.

    Parameters
    ----------
    name : str
        The field or argument, as the user knows it (e.g. ``"Pad.stiffness"``).
    value : object
        The value to check.
    unit : str
        Its unit, quoted in the message.
    """
    if isinstance(value, bool | np.bool_) or not isinstance(value, Real):
        raise ArgumentTypeError(
            f"{name} must be a number{_unit(unit)}, got {type(value).__name__} {value!r}"
        )
    return float(value)


def positive(name: str, value, unit: str = "") -> float:
    """Return ``value`` as float if finite and > 0, else raise naming ``name``."""
    v = number(name, value, unit)
    if not math.isfinite(v) or v <= 0.0:
        raise ValueError(f"{name} must be a finite positive number{_unit(unit)}, got {value!r}")
    return v


def non_negative(name: str, value, unit: str = "") -> float:
    """Return ``value`` as float if finite and >= 0, else raise naming ``name``."""
    v = number(name, value, unit)
    if not math.isfinite(v) or v < 0.0:
        raise ValueError(f"{name} must be a finite number >= 0{_unit(unit)}, got {value!r}")
    return v


def finite(name: str, value, unit: str = "") -> float:
    """Return ``value`` as float if finite, else raise naming ``name``."""
    v = number(name, value, unit)
    if not math.isfinite(v):
        raise ValueError(f"{name} must be a finite number{_unit(unit)}, got {value!r}")
    return v


def in_range(name: str, value, low: float, high: float, unit: str = "") -> float:
    """Return ``value`` as float if ``low <= value <= high``, else raise naming ``name``."""
    v = number(name, value, unit)
    if not low <= v <= high:
        raise ValueError(f"{name} must lie in [{low:g}, {high:g}]{_unit(unit)}, got {value!r}")
    return v


def integer(name: str, value, minimum: int, maximum: int | None = None) -> int:
    """Return ``value`` as int if it is an integer (not a bool) in ``[minimum, maximum]``."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, Integral):
        raise ArgumentTypeError(f"{name} must be an integer, got {type(value).__name__} {value!r}")
    v = int(value)
    if v < minimum or (maximum is not None and v > maximum):
        upper = "" if maximum is None else f" and <= {maximum}"
        raise ValueError(f"{name} must be an integer >= {minimum}{upper}, got {value!r}")
    return v


def boolean(name: str, value) -> bool:
    """Return ``value`` if it is ``True`` or ``False``, else raise naming ``name``."""
    if not isinstance(value, bool | np.bool_):
        raise ArgumentTypeError(
            f"{name} must be true or false, got {type(value).__name__} {value!r}"
        )
    return bool(value)


def choice(name: str, value, options: Iterable[str]) -> str:
    """Return ``value`` if it is one of ``options``, else raise naming ``name`` and the options."""
    options = tuple(options)
    if not isinstance(value, str) or value not in options:
        listed = ", ".join(repr(o) for o in options)
        raise ValueError(f"{name} must be one of {listed}, got {value!r}")
    return value


def finite_array(name: str, values, unit: str = "") -> np.ndarray:
    """Return ``values`` as a float array if every entry is a finite number, else raise."""
    arr = np.asarray(values)
    if arr.dtype == bool or not (
        np.issubdtype(arr.dtype, np.integer) or np.issubdtype(arr.dtype, np.floating)
    ):
        raise ArgumentTypeError(
            f"{name} must be numbers{_unit(unit)}, got {arr.dtype} values {values!r}"
        )
    arr = arr.astype(float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must contain only finite numbers{_unit(unit)}")
    return arr


def prefixed(where: str, exc: ValueError) -> ValueError:
    """Return ``exc`` with ``where`` before its message, of the same kind (type or value)."""
    kind = ArgumentTypeError if isinstance(exc, ArgumentTypeError) else ValueError
    return kind(f"{where}: {exc}")


def _unit(unit: str) -> str:
    return f" (in {unit})" if unit else ""
