"""Content-hashed on-disk cache for expensive tables (Green's functions, wheelset models).

A table is stored as one ``.npz`` file named by the SHA-256 of a canonical JSON description of
everything it depends on (parameters, resolution, the kind of table and a schema version that is
bumped whenever the code that computes it changes meaning).  The cache folder is
``$WHEELRAIL_CACHE_DIR`` if set, else ``~/.cache/wheelrail``.  Set ``WHEELRAIL_CACHE_DIR=off`` to
disable caching (every call recomputes).
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np


def cache_dir() -> Path | None:
    """The cache folder, or ``None`` when caching is switched off."""
    env = os.environ.get("WHEELRAIL_CACHE_DIR")
    if env is not None and env.strip().lower() == "off":
        return None
    return Path(env) if env else Path.home() / ".cache" / "wheelrail"


def key_of(kind: str, inputs: Mapping) -> str:
    """SHA-256 hex digest of ``kind`` and ``inputs`` (JSON-serialisable, floats as repr)."""
    text = json.dumps({"kind": kind, "inputs": inputs}, sort_keys=True, default=_default)
    return hashlib.sha256(text.encode()).hexdigest()


def cached_arrays(
    kind: str, inputs: Mapping, compute: Callable[[], Mapping[str, np.ndarray]]
) -> dict[str, np.ndarray]:
    """Load the table ``kind`` for ``inputs`` from disk, or compute and store it.

    ``compute`` returns a mapping of names to arrays.  Writing is atomic (temporary file and
    rename), so concurrent processes never read a half-written table.
    """
    folder = cache_dir()
    if folder is None:
        return {k: np.asarray(v) for k, v in compute().items()}
    path = folder / f"{kind}-{key_of(kind, inputs)[:32]}.npz"
    if path.exists():
        try:
            with np.load(path, allow_pickle=False) as data:
                return {k: data[k] for k in data.files}
        except (OSError, ValueError, EOFError):
            pass  # unreadable (e.g. a disk filled up while writing): compute it again
    arrays = {k: np.asarray(v) for k, v in compute().items()}
    folder.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=folder, suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:  # a file object, so numpy adds no ".npz" to the name
            np.savez(fh, **arrays)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return arrays


def _default(obj):
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    if hasattr(obj, "to_dict"):
        return obj.to_dict()
    raise TypeError(f"cannot hash {type(obj).__name__} for the cache key")
