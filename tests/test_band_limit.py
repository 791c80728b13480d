"""Measured and random profiles are sampled without the wavelengths a run cannot resolve."""

import numpy as np

import wheelrail as wr

RIGID = wr.Wheelset.rigid(mass=1105.2, radius=0.43)


def _amplitude(z, x, wavelength):
    """Amplitude of the sine of ``wavelength`` in ``z`` sampled at ``x`` (whole periods)."""
    k = 2 * np.pi / wavelength
    return 2 * np.abs(np.mean(z * np.exp(-1j * k * x)))


def test_a_random_profile_loses_its_lines_beyond_the_band_and_keeps_those_within():
    r = wr.RandomRoughness.iso3095()
    x = np.arange(0.0, r.period, 1e-3)  # one whole period: the lines are exact harmonics
    full, limited = r.height(x), r.band_limited_height(x, None, 0.02)
    spectrum, kept = np.fft.rfft(full), np.fft.rfft(limited)
    cycles = np.fft.rfftfreq(x.size, 1e-3)
    assert np.abs(kept[cycles >= 50.0]).max() < 1e-6 * np.abs(spectrum).max()
    inside = cycles < 0.95 * 50.0
    assert np.allclose(kept[inside], spectrum[inside], rtol=0, atol=1e-4 * np.abs(spectrum).max())
    assert np.abs(spectrum[cycles >= 50.0]).max() > 0.01 * np.abs(spectrum).max()  # it had some
    # a band wider than every line changes nothing, bit for bit
    assert np.array_equal(r.band_limited_height(x, None, 1e-4), full)


def test_a_measured_profile_loses_its_short_wavelengths_on_rail_and_wheel():
    xs = np.arange(0.0, 2.4, 0.001)
    z = 1e-5 * np.sin(2 * np.pi * xs / 0.1) + 1e-6 * np.sin(2 * np.pi * xs / 0.008)
    rail = wr.ProfileRoughness(tuple(xs), tuple(z))
    x = np.arange(0.5, 1.9, 0.0002)[:-1]
    limited = rail.band_limited_height(x, None, 0.02)
    assert _amplitude(rail.height(x), x, 0.008) > 0.9e-6
    assert _amplitude(limited, x, 0.008) < 1e-9
    assert abs(_amplitude(limited, x, 0.1) - 1e-5) < 1e-8
    wheel = wr.ProfileRoughness(tuple(xs), tuple(z), on="wheel")  # 2.4 m < 2 pi 0.43 m
    tread = np.linspace(0.0, 2 * np.pi * 0.43, 4001)
    assert np.abs(wheel.band_limited_height(tread, 0.43, 0.02)).max() < 1.02e-5


def test_a_run_samples_a_profile_within_its_band_and_says_so():
    # the case: 10.1 mm at 100 m/s passes at 9.9 kHz, beyond f_max_hz = 2 kHz; sampled
    # every 2.5e-4 s it aliased to a 1901 Hz line
    xs = np.arange(0.0, 12.0, 0.001)
    profile = wr.ProfileRoughness(tuple(xs), tuple(5e-6 * np.sin(2 * np.pi * xs / 0.0101)))
    sc = wr.Scenario(track=wr.Track.paper(), speed=100.0, distance=10.0, dt=2.5e-4,
                     f_max_hz=2000.0, harmonics=4, df_hz=4.0,
                     wheelsets=[wr.Axle(wheelset=RIGID, position=0.0, static_load=80e3,
                                        roughness=[profile])])
    res = wr.simulate(sc)
    assert res.attrs["irregularity_shortest_wavelength"] == 100.0 / 2000.0
    z = res.irregularity[0].values
    assert np.abs(z[res.position[0].values > 1.0]).max() < 1e-3 * 5e-6
    assert np.all(np.isfinite(res.contact_force.values))
