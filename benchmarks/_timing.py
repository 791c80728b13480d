"""Shared by the benchmark scripts: time one stage and print it on one line."""

from __future__ import annotations

import time


def clock(label: str, fn, width: int = 62):
    """Run ``fn()``, print ``label`` and the wall time, return what ``fn`` returned."""
    t0 = time.perf_counter()
    out = fn()
    print(f"{label:<{width}s} {time.perf_counter() - t0:8.2f} s")
    return out
