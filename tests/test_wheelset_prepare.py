"""Wheelset.prepare() builds what a wheelset would build on first use; the flexible wheelset
keeps the poles of a bounded number of speeds."""

import numpy as np

import wheelrail as wr
from wheelrail import cache
from wheelrail.wheelset.flexible import POLE_SPEEDS_KEPT


def coarse():
    """A small flexible wheelset: a coarse mesh and few orders build in about a second."""
    return wr.Wheelset.flexible(mesh_size=0.04, orders=2, f_cut_hz=4000.0)


def test_prepare_builds_the_flexible_model_once_and_nothing_for_tables_of_modes():
    for ws in (wr.Wheelset.rigid(), wr.Wheelset.from_modes(1000.0, 0.46, [(90.0, 0.01, 1e-3)])):
        with cache.recording() as use:
            assert ws.prepare() is None
        assert use.source == ""
    ws = coarse()
    assert "_model" not in ws.__dict__  # constructing is cheap
    with cache.recording() as use:
        ws.prepare()
    assert "_model" in ws.__dict__ and use.source in ("computed", "cache")
    with cache.recording() as again:
        ws.prepare()
    assert again.source == ""  # in memory now
    with cache.recording() as other:
        coarse().prepare()  # another instance of the same model: from the disk cache
    assert other.source == "cache"


def test_pole_sets_of_the_last_speeds_are_kept_and_older_ones_recomputed_alike():
    ws = coarse()
    speeds = [10.0 * (i + 1) for i in range(POLE_SPEEDS_KEPT + 3)]
    first = ws.pole_sets(speeds[0])
    assert ws.pole_sets(speeds[0]) is first  # kept
    for c in speeds[1:]:
        ws.pole_sets(c)
    kept = ws._poles
    assert len(kept) == POLE_SPEEDS_KEPT
    assert list(kept) == [ws.rotation_speed(c) for c in speeds[-POLE_SPEEDS_KEPT:]]
    again = ws.pole_sets(speeds[0])  # dropped, so computed again: the same poles
    assert again is not first
    for a, b in zip(first, again, strict=True):
        np.testing.assert_array_equal(a.poles, b.poles)
    ws.pole_sets(speeds[-2])  # used again: now the most recent
    assert list(ws._poles)[-1] == ws.rotation_speed(speeds[-2])
    assert len(ws._poles) == POLE_SPEEDS_KEPT
