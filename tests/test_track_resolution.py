"""The frequency step of the rail's Green's function, chosen when not given (issue 23).

``rail_greens_function(..., df_hz=None)`` (the default) takes 0.5 Hz wherever the response has
decayed within 1 s, and then gives exactly the table ``df_hz=0.5`` gives; on a lightly damped
track (a point pad with little damping: the pinned-pinned vibration rings for seconds) it takes
the coarsest of 0.25, 0.125, ... Hz on which the response has decayed, says why, and gives
exactly the table that step gives when it is requested.  A step requested that cannot work is
refused, with the advice to leave it out.
"""

import dataclasses

import numpy as np
import pytest

import wheelrail as wr
from wheelrail import cache
from wheelrail.track import rail_table_key

C400 = 400 / 3.6
# A point pad with a tenth of the ballasted track's pad damping: at 2 kHz the response has not
# decayed within 1 s (it wraps around at 0.23 % of its peak) nor within 2 s (0.10 %).
LIGHT = dataclasses.replace(wr.Track.ballasted(), pad=wr.Pad(stiffness=3.5e8, damping=3e3,
                                                             length=0.15, springs=1))
SMALL = dict(speed=C400, offsets=(0.0,), f_max_hz=2000.0, harmonics=2)


def _uncached(monkeypatch, **kwargs):
    """The table built afresh, without the cache."""
    with monkeypatch.context() as patch:
        patch.setattr(cache, "cache_dir", lambda: None)
        return wr.rail_greens_function(**kwargs)


def test_a_track_that_decays_within_a_second_gets_the_half_hertz_table_exactly(monkeypatch):
    track = wr.Track.paper()
    chosen = wr.rail_greens_function(track, **SMALL)
    assert chosen.df_hz == 0.5
    assert "0.5 Hz" in chosen.resolution and "decays within 1 s" in chosen.resolution
    given = _uncached(monkeypatch, track=track, df_hz=0.5, **SMALL)
    assert given.resolution == "requested"
    for name in ("g", "q", "noncausal"):
        assert np.array_equal(getattr(chosen, name), getattr(given, name)), name


def test_the_keys_of_a_choice_and_of_a_step_differ_and_a_duration_bounds_the_choice():
    key = rail_table_key(wr.Track.paper(), **SMALL)
    assert key == rail_table_key(wr.Track.paper(), df_hz=None, **SMALL)
    assert key != rail_table_key(wr.Track.paper(), df_hz=0.5, **SMALL)
    assert '"coarsest_df_hz": 0.5' in key
    longer = rail_table_key(wr.Track.paper(), duration=1.5, **SMALL)
    assert '"coarsest_df_hz": 0.25' in longer
    # (a band limit that 0.5 Hz does not divide: the nearest step below it that does)
    odd = rail_table_key(wr.Track.paper(), **{**SMALL, "f_max_hz": 1000.3})
    assert f'"coarsest_df_hz": {1000.3 / 2001}' in odd


@pytest.mark.slow
def test_a_lightly_damped_track_gets_the_coarsest_step_that_decays_and_says_why(monkeypatch):
    with pytest.raises(ValueError, match=r"has not decayed.*leave df_hz out"):
        wr.rail_greens_function(LIGHT, df_hz=0.5, **SMALL)
    chosen = wr.rail_greens_function(LIGHT, **SMALL)
    assert chosen.df_hz == 0.125
    for words in ("chosen", "at 0.5 Hz it wraps around", "at 0.25 Hz", "Rail.loss_factor"):
        assert words in chosen.resolution
    assert np.all(chosen.noncausal < 0.05)
    # exactly the table of the step requested (the frequencies the coarser tries computed are
    # reused: each frequency's quadrature is independent of the others)
    given = _uncached(monkeypatch, track=LIGHT, df_hz=0.125, **SMALL)
    for name in ("g", "q", "noncausal"):
        assert np.array_equal(getattr(chosen, name), getattr(given, name)), name
    # stored as the table of that step, and the choice stored apart: both come from the cache
    def no_recompute(*args, **kwargs):
        raise AssertionError("the cached table should have been used")

    monkeypatch.setattr("wheelrail.track.greens.harmonics_and_evaluations", no_recompute)
    again = wr.rail_greens_function(LIGHT, **SMALL)
    assert again.df_hz == 0.125 and again.resolution == chosen.resolution
    assert np.array_equal(wr.rail_greens_function(LIGHT, df_hz=0.125, **SMALL).g, chosen.g)
