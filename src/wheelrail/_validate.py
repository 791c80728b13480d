"""Parameter checks shared by every parameter object.

Each check raises ``ValueError`` that names the offending field and says what would work, so a
bad input never reaches the numerics (where it would come back as NaN or a silently wrong curve).
"""

from __future__ import annotations

import math

import numpy as np


def positive(name: str, value: float, unit: str = "") -> float:
    """Return ``value`` as float if finite and > 0, else raise naming ``name``."""
    v = float(value)
    if not math.isfinite(v) or v <= 0.0:
        raise ValueError(f"{name} must be a finite positive number{_unit(unit)}, got {value!r}")
    return v


def non_negative(name: str, value: float, unit: str = "") -> float:
    """Return ``value`` as float if finite and >= 0, else raise naming ``name``."""
    v = float(value)
    if not math.isfinite(v) or v < 0.0:
        raise ValueError(f"{name} must be a finite number >= 0{_unit(unit)}, got {value!r}")
    return v


def finite(name: str, value: float, unit: str = "") -> float:
    """Return ``value`` as float if finite, else raise naming ``name``."""
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name} must be a finite number{_unit(unit)}, got {value!r}")
    return v


def finite_array(name: str, values, unit: str = "") -> np.ndarray:
    """Return ``values`` as a float array if every entry is finite, else raise naming ``name``."""
    arr = np.asarray(values, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must contain only finite numbers{_unit(unit)}")
    return arr


def _unit(unit: str) -> str:
    return f" (in {unit})" if unit else ""
