"""On-disk cache: round trip, key sensitivity, recovery from an unreadable file."""

import numpy as np

from wheelrail import cache


def test_round_trip_and_keys(tmp_path, monkeypatch):
    monkeypatch.setenv("WHEELRAIL_CACHE_DIR", str(tmp_path))
    calls = []

    def compute():
        calls.append(1)
        return {"a": np.arange(3.0), "b": np.array([1j])}

    first = cache.cached_arrays("demo", {"x": 1.0}, compute)
    second = cache.cached_arrays("demo", {"x": 1.0}, compute)
    assert len(calls) == 1
    assert np.array_equal(first["a"], second["a"]) and second["b"][0] == 1j
    cache.cached_arrays("demo", {"x": 2.0}, compute)
    assert len(calls) == 2
    assert sorted(p.suffix for p in tmp_path.iterdir()) == [".npz", ".npz"]


def test_unreadable_table_is_recomputed(tmp_path, monkeypatch):
    monkeypatch.setenv("WHEELRAIL_CACHE_DIR", str(tmp_path))
    cache.cached_arrays("demo", {}, lambda: {"a": np.ones(2)})
    (path,) = tmp_path.iterdir()
    path.write_bytes(b"")
    out = cache.cached_arrays("demo", {}, lambda: {"a": np.zeros(2)})
    assert np.array_equal(out["a"], np.zeros(2))


def test_cache_can_be_switched_off(monkeypatch):
    monkeypatch.setenv("WHEELRAIL_CACHE_DIR", "off")
    assert cache.cache_dir() is None
    assert cache.cached_arrays("demo", {}, lambda: {"a": np.ones(1)})["a"][0] == 1.0
