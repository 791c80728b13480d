"""Track parameter objects: Table 1 defaults and validation."""

import math

import numpy as np
import pytest

import wheelrail as wr


def test_paper_track_is_table_1():
    t = wr.Track.paper()
    assert t.rail.density == 7850 and t.rail.young == 2.1e11 and t.rail.shear == 0.81e11
    assert t.rail.area == 7.69e-3 and t.rail.inertia == 30.55e-6
    assert t.rail.shear_coefficient == 0.4
    assert t.pad.stiffness == 5.5e7 and t.pad.damping == 7535 and t.pad.length == 0.25
    assert t.sleeper_spacing == 0.65


def test_spring_pair_has_the_rotational_stiffness_of_a_uniform_pad():
    pad = wr.Pad()
    # two springs k/2 at +-a give k*a^2; a uniform pad of length b gives k*b^2/12 (MODEL.md 1)
    a = pad.offsets[1]
    assert math.isclose(pad.stiffness * a**2, pad.stiffness * pad.length**2 / 12, rel_tol=1e-12)
    assert np.allclose(pad.offsets, [-a, a])
    assert wr.Pad(springs=1).offsets.tolist() == [0.0]


@pytest.mark.parametrize(
    "make, field",
    [
        (lambda: wr.Rail(density=0), "Rail.density"),
        (lambda: wr.Rail(young=-1), "Rail.young"),
        (lambda: wr.Rail(inertia=float("nan")), "Rail.inertia"),
        (lambda: wr.Pad(stiffness=0), "Pad.stiffness"),
        (lambda: wr.Pad(damping=0), "Pad.damping"),
        (lambda: wr.Pad(springs=3), "Pad.springs"),
        (lambda: wr.Pad(separation=0.3), "Pad.separation"),
        (lambda: wr.Track(sleeper_spacing=-0.6), "Track.sleeper_spacing"),
        (lambda: wr.Track(pad=wr.Pad(length=0.7)), "Pad.length"),
    ],
)
def test_bad_parameters_name_the_field(make, field):
    with pytest.raises(ValueError, match=field.replace(".", r"\.")):
        make()


def test_track_round_trips_through_a_dict():
    t = wr.Track(pad=wr.Pad(springs=1), sleeper_spacing=0.6)
    assert wr.Track.from_dict(t.to_dict()) == t


@pytest.mark.parametrize(
    "track", [wr.Track.paper(), wr.Track(pad=wr.Pad(springs=1), sleeper_spacing=0.6),
              wr.Track(pad=wr.Pad(separation=0.2))]
)
def test_track_round_trips_through_toml(track):
    text = track.to_toml()
    assert "sleeper_spacing" in text
    assert wr.Track.from_toml(text) == track


def test_bad_toml_values_name_the_field():
    text = wr.Track.paper().to_toml().replace("stiffness = 55000000.0", "stiffness = -1.0")
    with pytest.raises(ValueError, match=r"Pad\.stiffness"):
        wr.Track.from_toml(text)
