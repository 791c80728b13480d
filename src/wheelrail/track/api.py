"""Public entry points for the track (API.md): receptances and the moving Green's function."""

from __future__ import annotations

import numpy as np

from .._validate import finite, finite_array, non_negative
from .greens import RailGreensFunction, rail_greens_function
from .moving import moving_receptance
from .params import Track
from .stationary import stationary_receptance

__all__ = ["RailGreensFunction", "rail_greens_function", "track_receptance"]


def track_receptance(
    track: Track,
    freq_hz,
    *,
    speed: float = 0.0,
    load_position: float = 0.325,
    offset: float = 0.0,
    harmonics: int = 15,
) -> np.ndarray:
    """Rail receptance (m/N, positive downwards, ``exp(+i*omega*t)``).

    ``speed == 0``: the stationary receptance at ``x = load_position + offset`` for a unit
    harmonic force at ``x = load_position`` (both from a sleeper), exact (transfer matrices).
    ``speed > 0``: the moving-frame receptance ``Q(x' = offset, p = load_position, Omega)`` of the
    paper, from its harmonics ``j = -harmonics..harmonics``.

    Parameters
    ----------
    track : the track
    freq_hz : frequency(ies), Hz; may be negative
    speed : load speed, m/s
    load_position : p, m from a sleeper
    offset : x', m ahead of the load
    harmonics : J (moving load only)
    """
    if not isinstance(track, Track):
        raise ValueError(f"track must be a wheelrail.Track, got {type(track).__name__}")
    freq = finite_array("freq_hz", freq_hz, "Hz")
    speed = non_negative("speed", speed, "m/s")
    p = finite("load_position", load_position, "m")
    x = finite("offset", offset, "m")
    omega = 2 * np.pi * freq
    if speed == 0.0:
        return stationary_receptance(track, omega, p + x, p)
    return moving_receptance(track, speed, omega.ravel(), x, p, harmonics).reshape(freq.shape)
