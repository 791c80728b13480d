"""Unit conversions used at the public boundary (the Python API itself is SI throughout).

Speeds are m/s everywhere inside wheelrail; km/h appears only where a person types or reads a
speed (scenario files, the command line, labels), and is converted here and nowhere else.
"""

from __future__ import annotations

__all__ = ["KMH_PER_M_S", "kmh_to_ms", "ms_to_kmh"]

#: km/h in one m/s.
KMH_PER_M_S = 3.6


def kmh_to_ms(speed_kmh: float) -> float:
    """Return a speed given in km/h in m/s."""
    return float(speed_kmh) / KMH_PER_M_S


def ms_to_kmh(speed_ms: float) -> float:
    """Return a speed given in m/s in km/h."""
    return float(speed_ms) * KMH_PER_M_S
