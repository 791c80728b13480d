"""Work a scenario cannot finish is refused on construction, in milliseconds, naming the limit
and what to change; a limit can be raised deliberately.  A single-wavelength irregularity the run
cannot resolve is refused rather than aliased."""

import time

import pytest

import wheelrail as wr
from wheelrail import limits

TRACK = wr.Track.paper()
RIGID = wr.Wheelset.rigid(1105.2, 0.43)


def _scenario(roughness=(), **changes):
    fields = dict(track=TRACK, speed=111.1, distance=97.5,
                  wheelsets=[wr.Axle(wheelset=RIGID, roughness=list(roughness))])
    return wr.Scenario(**{**fields, **changes})


MANY = [wr.Axle(wheelset=RIGID, position=-2.5 * i) for i in range(1000)]
HOSTILE = {
    "1000 wheelsets": (lambda: _scenario(wheelsets=MANY), "wheelsets", "fewer wheelsets"),
    "200 harmonics to 20 kHz": (lambda: _scenario(harmonics=200, f_max_hz=20000.0, dt=2.5e-5),
                                "rail_table_points", "fewer harmonics"),
    "distance 1e9 m": (lambda: _scenario(distance=1e9), "time_steps", "shorten distance"),
    "dt 1e-12 s": (lambda: _scenario(dt=1e-12), "time_steps", "dt"),
    "speed 1e-6 m/s": (lambda: _scenario(speed=1e-6), "time_steps", "larger speed"),
    "contact filter 1 nm": (lambda: wr.ProfileRoughness((0.0, 0.1, 5.0), (0.0, 1e-6, 0.0),
                                                        contact_length=1e-9),
                            "irregularity_samples", "contact_length"),
    "random period 1e9 m": (lambda: wr.RandomRoughness.iso3095(period=1e9),
                            "irregularity_samples", "shorter period"),
    "df 1e-3 Hz": (lambda: _scenario(df_hz=1e-3), "rail_table_points", "larger df_hz"),
    "32 wheelsets": (lambda: _scenario(wheelsets=MANY[:32]), "rail_channels", "fewer wheelsets"),
    "16 wheelsets, 2 s of memory": (lambda: _scenario(wheelsets=MANY[:16], distance=200.0,
                                                      df_hz=0.25),
                                    "rail_history", "rail_memory"),
}


@pytest.mark.parametrize("case", HOSTILE, ids=str)
def test_work_that_cannot_finish_is_refused_at_once(case):
    make, bound, advice = HOSTILE[case]
    start = time.perf_counter()
    with pytest.raises(ValueError) as info:
        make()
    elapsed = time.perf_counter() - start
    message = str(info.value)
    assert f"({bound})" in message and advice in message, message
    assert f"wheelrail.limits.set_limits({bound}=...)" in message
    assert elapsed < 0.5, elapsed  # milliseconds in practice; no allocation, no table


def test_a_limit_can_be_raised_deliberately_and_comes_back():
    with pytest.raises(ValueError, match="time_steps"):
        _scenario(distance=50_000.0)
    with limits.override(time_steps=20_000_000) as raised:
        assert raised.time_steps == 20_000_000
        assert _scenario(distance=50_000.0).n_steps == 14_401_440
    assert limits.current() == limits.Limits()
    previous = limits.set_limits(wheelsets=2000)
    try:
        with pytest.raises(ValueError, match="rail_channels"):  # the next bound still holds
            _scenario(wheelsets=MANY)
    finally:
        limits.set_limits(**vars(previous))
    assert limits.current() == limits.Limits()
    with pytest.raises(ValueError, match="Limits.time_steps"):
        limits.set_limits(time_steps=0)


def test_the_shipped_examples_are_well_inside_the_limits():
    from pathlib import Path

    for example in sorted((Path(__file__).parents[1] / "examples").glob("*.toml")):
        with limits.override(rail_table_points=7_000_000, rail_channels=1024,
                             rail_history=40_000_000, time_steps=40_000):
            wr.load_scenario(example)


def test_a_harmonic_irregularity_beyond_the_resolved_band_is_refused_naming_both_fixes():
    # The case: 5 um at 10.1 mm, 100 m/s (9.9 kHz), dt 2.5e-4 s (Nyquist 2 kHz) came out
    # as an 8 kN line at 1.9 kHz.
    corrugation = wr.HarmonicRoughness(amplitude=5e-6, wavelength=10.1e-3)
    with pytest.raises(ValueError) as info:
        _scenario([corrugation], speed=100.0, dt=2.5e-4, f_max_hz=2000.0)
    message = str(info.value)
    for part in ("roughness[0]", "HarmonicRoughness", "9901 Hz", "f_max_hz = 2000 Hz",
                 "1/(2 dt) = 2000 Hz", "f_max_hz >= 9901 Hz", "dt <= 5.05e-05 s",
                 "wavelength of at least 0.05 m"):
        assert part in message, message
    resolved = _scenario([corrugation], speed=100.0, dt=2.5e-5, f_max_hz=10000.0)
    assert resolved.wheelsets[0].roughness == (corrugation,)
    with pytest.raises(ValueError, match="Polygonisation"):
        _scenario([wr.Polygonisation(order=1e30)])
    with pytest.raises(ValueError, match="wavelength 0.02251 m passes at 4935 Hz"):
        _scenario([wr.Polygonisation(order=120)])
    assert _scenario([wr.Polygonisation(order=20)]).wheelsets[0].roughness[0].order == 20
