"""How much work and data one scenario may ask for: bounds checked before any work starts.

A scenario is refused on construction when it would need more than these (a scenario file from
an untrusted source must not be able to hang or exhaust the machine), with the bound and what to
change in the message.  Every default holds the paper's cases and the shipped examples with room
to spare (the eight-wheelset train needs 1024 rail channels and 6.7 million rail-table points).

Raise a bound deliberately, for a block of code or for the whole process::

    import wheelrail as wr
    from wheelrail import limits

    with limits.override(time_steps=10_000_000):
        sc = wr.Scenario(...)          # checked against the raised bound

    limits.set_limits(wheelsets=200)   # from here on, in this process

The bounds are those of the process that builds the scenario: the worker processes of a sweep
use their own (the defaults unless set there).
"""

from __future__ import annotations

import contextlib
import dataclasses
from collections.abc import Iterator
from dataclasses import dataclass

__all__ = ["Limits", "current", "override", "set_limits"]

_MIB = 2**20


@dataclass(frozen=True)
class Limits:
    """Upper bounds on what one scenario may ask for.

    Parameters
    ----------
    time_steps : int
        Time steps of one run, ``distance / (speed * dt)`` (1e6: 31 s at the default step).
    wheelsets : int
        Wheelsets in one scenario.
    rail_channels : int
        Rail transfer channels the time stepping convolves, ``wheelsets**2 * (harmonics + 1)``.
    rail_history : int
        Samples those channels hold, rail channels times the steps each remembers
        (``min(time steps, rail memory / dt)``); 16 bytes each.
    rail_table_points : int
        Points of the rail's moving Green's function to compute, distinct wheelset offsets
        times ``2 * harmonics + 1`` times ``f_max_hz / df_hz`` (the table's cost grows with it).
    irregularity_samples : int
        Samples an irregularity tabulates (a random profile over its period, a contact-filtered
        measured profile on its filter grid).
    data_file_bytes : int
        Size of a data file a scenario reads (a measured profile), bytes.
    """

    time_steps: int = 1_000_000
    wheelsets: int = 64
    rail_channels: int = 4096
    rail_history: int = 150_000_000
    rail_table_points: int = 10_000_000
    irregularity_samples: int = 20_000_000
    data_file_bytes: int = 64 * _MIB

    def __post_init__(self):
        """Check that every bound is a whole number >= 1; a bad one raises naming it."""
        for item in dataclasses.fields(self):
            value = getattr(self, item.name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ValueError(f"Limits.{item.name} must be a whole number >= 1, got {value!r}")


_active = Limits()


def current() -> Limits:
    """Return the bounds in force now."""
    return _active


def set_limits(**bounds: int) -> Limits:
    """Change some bounds for the rest of the process; return the previous :class:`Limits`."""
    global _active
    previous = _active
    _active = dataclasses.replace(_active, **bounds)
    return previous


@contextlib.contextmanager
def override(**bounds: int) -> Iterator[Limits]:
    """Change some bounds inside a ``with`` block (this process, not thread-local)."""
    global _active
    previous = set_limits(**bounds)
    try:
        yield _active
    finally:
        _active = previous


def exceeded(what: str, needed: float, bound: str, advice: str) -> ValueError:
    """Return the error for ``needed`` beyond the bound ``bound`` (a :class:`Limits` field name).

    ``what`` says what was counted, ``advice`` what to change; the message ends with how to raise
    the bound.
    """
    value = getattr(_active, bound)
    return ValueError(
        f"{what} is {needed:.4g}, more than the limit of {value:g} ({bound}); {advice}, or raise"
        f" the limit deliberately: wheelrail.limits.set_limits({bound}=...)"
    )
