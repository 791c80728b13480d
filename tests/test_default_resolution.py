"""A scenario at default settings chooses the rail's frequency step and says which it used."""

import dataclasses

import numpy as np
import pytest

import wheelrail as wr

RIGID = wr.Wheelset.rigid(mass=1105.2, radius=0.43)
# the lightly damped point-pad track of tests/test_track_resolution.py
LIGHT = dataclasses.replace(wr.Track.ballasted(), pad=wr.Pad(stiffness=3.5e8, damping=3e3,
                                                             length=0.15, springs=1))


def _scenario(track, **kwargs):
    return wr.Scenario(track=track, speed=400 / 3.6, distance=6 * track.sleeper_spacing,
                       wheelsets=[wr.Axle(wheelset=RIGID, position=0.0, static_load=80e3)],
                       f_max_hz=2000.0, harmonics=2, dt=1.25e-4, **kwargs)


def test_the_default_step_is_chosen_and_is_the_half_hertz_run_where_that_works():
    sc = _scenario(wr.Track.paper())
    assert sc.df_hz is None and "df_hz" not in sc.to_dict()
    assert wr.Scenario.from_toml(sc.to_toml()).to_dict() == sc.to_dict()
    chosen = wr.simulate(sc)
    given = wr.simulate(_scenario(wr.Track.paper(), df_hz=0.5))
    assert chosen.attrs["rail_df_hz"] == 0.5
    assert "decays within 1 s" in chosen.attrs["rail_df_choice"]
    assert given.attrs["rail_df_choice"] == "requested"
    assert np.array_equal(chosen.contact_force.values, given.contact_force.values)


@pytest.mark.slow
def test_a_lightly_damped_track_runs_at_default_settings_on_the_step_it_needs():
    with pytest.raises(ValueError, match="has not decayed"):
        wr.simulate(_scenario(LIGHT, df_hz=0.5))  # an explicit step that cannot work
    res = wr.simulate(_scenario(LIGHT))
    assert res.attrs["rail_df_hz"] == 0.125
    assert "at 0.5 Hz it wraps around" in res.attrs["rail_df_choice"]
    assert np.all(np.isfinite(res.contact_force.values))
