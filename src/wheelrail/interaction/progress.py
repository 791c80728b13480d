"""Progress of a run: each stage of building a system and of solving it, as it starts and ends.

A ``progress`` argument (of :meth:`System.build <wheelrail.interaction.System.build>`,
:func:`~wheelrail.simulate` and :func:`~wheelrail.steady_state`) is a callable that receives one
:class:`Stage` when a stage starts and one when it is done; ``None`` or ``False`` shows nothing.
Whether a stage computed its table or loaded it from the on-disk cache is recorded by the cache
itself (:func:`wheelrail.cache.recording`), not guessed.
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Literal

from .. import cache
from .._validate import ArgumentTypeError

__all__ = ["Reporter", "Stage", "reporter", "stage"]


@dataclass(frozen=True)
class Stage:
    """One stage of a run, as it starts or ends.

    Attributes
    ----------
    what : str
        What the stage does, e.g. ``"rail Green's function"`` or ``"time stepping"``.
    state : {"start", "done"}
        Whether it is starting or has ended.
    source : {"computed", "cache", ""}
        On ``"done"``: ``"computed"`` if it computed a table (cached or not), ``"cache"`` if it
        loaded every table it needed from the on-disk cache, ``""`` if it needed no stored table
        (or had them in memory already).  Always ``""`` on ``"start"``.
    seconds : float
        On ``"done"``: how long the stage took, s (0 on ``"start"``).
    detail : str
        The size of the work, e.g. ``"28080 steps of 31.25 us, 1 wheelset(s) over 97.5 m"``.
    """

    what: str
    state: Literal["start", "done"]
    source: Literal["computed", "cache", ""] = ""
    seconds: float = 0.0
    detail: str = ""


#: What receives the stages: a callable taking a :class:`Stage`.
Reporter = Callable[[Stage], object]


def _silent(stage: Stage) -> None:
    """Show nothing."""


def reporter(progress) -> Reporter:
    """Turn a ``progress`` argument into the callable that receives the stages.

    ``None`` and ``False`` show nothing; a callable receives every :class:`Stage`.  Anything
    else raises ``TypeError``.
    """
    if progress is None or progress is False:
        return _silent
    if callable(progress):
        return progress
    raise ArgumentTypeError(
        "progress must be None, False or a callable that takes a wheelrail.interaction.Stage, "
        f"got {type(progress).__name__} {progress!r}"
    )


@contextlib.contextmanager
def stage(report: Reporter, what: str, detail: str = "") -> Iterator[None]:
    """Report ``what`` as started, run the block, then report it done with its source and time.

    An exception inside the block propagates without a ``"done"`` report.
    """
    report(Stage(what, "start", detail=detail))
    started = time.perf_counter()
    with cache.recording() as use:
        yield
    report(Stage(what, "done", source=use.source, seconds=time.perf_counter() - started,
                 detail=detail))
