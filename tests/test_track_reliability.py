"""Track inputs a careless or hostile user might give (issue 11): each is refused with a message
naming the parameter, or gives the verified answer; none returns NaN, hangs or fails obscurely."""

import time

import numpy as np
import pytest

import wheelrail as wr
from wheelrail.track.moving import Quadrature, moving_harmonics, moving_receptance
from wheelrail.track.stationary import stationary_receptance

TRACK = wr.Track.paper()
C400 = 400 / 3.6


@pytest.fixture(scope="module")
def gf():
    return wr.rail_greens_function(TRACK, speed=C400, offsets=(0.0, 2.5), df_hz=8.0, harmonics=4)


# --- non-finite inputs never pass through -------------------------------------------------------

@pytest.mark.parametrize(
    "call, name",
    [
        (lambda g: g(0.0, np.nan, [0.001]), "load_position"),
        (lambda g: g(2.5, [0.1, np.nan], 0.001), "load_position"),
        (lambda g: g(0.0, np.inf, [0.001]), "load_position"),
        (lambda g: g(0.0, 0.1, [0.001, np.nan]), "tau"),
        (lambda g: g(0.0, 0.1, np.inf), "tau"),
        (lambda g: g(np.nan, 0.1, 0.001), "offset"),
        (lambda g: g.static(0.0, np.nan), "load_position"),
        (lambda g: g.receptance(0.0, np.nan), "load_position"),
        (lambda g: g.harmonic(0.0, [-np.inf]), "tau"),
        (lambda g: g.phases(np.inf), "load_position"),
    ],
)
def test_non_finite_evaluations_are_refused(gf, call, name):
    with pytest.raises(ValueError, match=name):
        call(gf)


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda: stationary_receptance(TRACK, [np.nan], 0.0, 0.0), "omega"),
        (lambda: stationary_receptance(TRACK, [1.0], np.inf, 0.0), "x"),
        (lambda: stationary_receptance(TRACK, [1.0], 0.0, np.nan), "xi"),
        (lambda: moving_harmonics(TRACK, C400, [np.inf]), "omega"),
        (lambda: moving_harmonics(TRACK, C400, [1.0], (np.nan,)), "offsets"),
    ],
)
def test_non_finite_receptance_inputs_are_refused(call, name):
    with pytest.raises(ValueError, match=name):
        call()


# --- outside the valid range: refused, or verified -----------------------------------------------

@pytest.mark.parametrize("spacing, freq", [(4.0, 3000.0), (7.0, 200.0)])
def test_long_spans_agree_with_the_finite_element_track_where_accepted(spacing, freq):
    # at the largest wave growth per bay accepted (3e7 at 4 m, 3 kHz) and at a 7 m span at
    # low frequency the transfer matrices still agree with the independent FE track
    from reference.finite_track import fe_receptance

    track = wr.Track(sleeper_spacing=spacing)
    x = 0.3 * spacing
    exact = stationary_receptance(track, 2 * np.pi * freq, x, x)
    fe = fe_receptance(track, [freq], x, x)[0]
    assert abs(exact / fe - 1) < 1e-4


@pytest.mark.parametrize("spacing, freq", [(7.0, 1000.0), (8.0, 1000.0), (10.0, 500.0),
                                           (200.0, 10.0)])
def test_spans_the_transfer_matrices_cannot_carry_are_refused(spacing, freq):
    # (measured before: 2 % wrong at 7 m, 88-150x at 8-10 m, LinAlgError at 200 m)
    track = wr.Track(sleeper_spacing=spacing)
    with pytest.raises(ValueError, match="Track.sleeper_spacing"):
        wr.track_receptance(track, [50.0, freq], load_position=0.3)


def test_absurd_rail_properties_are_named_not_blamed_on_the_pad_damping():
    huge = wr.Rail(**{name: 1e30 for name in ("density", "young", "shear", "area", "inertia",
                                              "shear_coefficient")})
    track = wr.Track(rail=huge)
    for speed in (0.0, 10.0):
        with pytest.raises(ValueError, match="outside the range of real tracks") as info:
            wr.track_receptance(track, [100.0], speed=speed)
        message = str(info.value)
        assert "Pad.damping" not in message
        assert "shear-wave speed" in message and "EI/(Pad.stiffness" in message


def test_moving_receptance_is_verified_to_20_khz_and_refused_beyond():
    f = np.array([8000.0, 20000.0])
    still = wr.track_receptance(TRACK, f, load_position=0.3)
    moving = moving_receptance(TRACK, 0.0, 2 * np.pi * f, 0.0, 0.3)
    assert np.max(np.abs(moving / still - 1)) < 5e-4
    for freq in (5e4, 1e5):  # (measured before: 30 % and 170 % off)
        with pytest.raises(ValueError, match=r"freq_hz.*\|freq_hz\| <= 20000 Hz"):
            wr.track_receptance(TRACK, [100.0, freq], speed=C400)
    with pytest.raises(ValueError, match="f_max_hz"):
        wr.rail_greens_function(TRACK, speed=C400, f_max_hz=50000.0, df_hz=500.0)


@pytest.mark.parametrize("df_hz", [250.0, 50.0])
def test_a_step_too_coarse_for_the_decay_is_refused_with_one_that_works(df_hz):
    # (measured before: 116 % and 15 % of the peak wrapped around to tau < 0)
    with pytest.raises(ValueError, match="df_hz.*has not decayed") as info:
        wr.rail_greens_function(TRACK, speed=C400, df_hz=df_hz, harmonics=2)
    suggested = float(str(info.value).rsplit("df_hz <= ", 1)[1])
    assert suggested < 16.0
    ok = wr.rail_greens_function(TRACK, speed=C400, df_hz=4000.0 / np.ceil(4000.0 / suggested),
                                 harmonics=2)
    assert np.all(ok.noncausal < 0.02)


def test_scalar_frequency_gives_a_scalar_on_both_routes():
    for speed in (0.0, C400):
        assert wr.track_receptance(TRACK, 100.0, speed=speed).shape == ()
        assert wr.track_receptance(TRACK, [100.0], speed=speed).shape == (1,)
    assert stationary_receptance(TRACK, 2 * np.pi * 100.0, 0.0, 0.0).shape == ()
    assert stationary_receptance(TRACK, np.ones((2, 3)), 0.0, 0.0).shape == (2, 3)


# --- work that can never finish is refused up front ----------------------------------------------

@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(offsets=(0.0, 1e6)), "offsets must be within"),
        (dict(df_hz=1e-9, f_max_hz=4000.0), "df_hz = 1e-09 Hz.*GiB"),
        (dict(oversample=10**6), "oversample"),
        (dict(oversample=2.5), "oversample"),
        (dict(harmonics=10**9), "harmonics"),
        (dict(harmonics=True), "harmonics"),
        (dict(quadrature=Quadrature(panel_width=1e6)), "panel_width"),
        (dict(quadrature=Quadrature(panel_width=1e-6)), "panel_width"),
    ],
)
def test_hopeless_work_is_refused_before_it_starts(kwargs, name):
    start = time.perf_counter()
    with pytest.raises(ValueError, match=name):
        wr.rail_greens_function(TRACK, speed=C400, **kwargs)
    assert time.perf_counter() - start < 1.0


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(growth=np.nan), "growth"),
        (dict(growth=0.5), "growth"),
        (dict(rtol=np.nan), "rtol"),
        (dict(rtol=2.0), "rtol"),
        (dict(core_margin=-1.0), "core_margin"),
        (dict(max_bisections=-1), "max_bisections"),
        (dict(max_bisections=10**9), "max_bisections"),
        (dict(filon_from=0.5), "filon_from"),
        (dict(filon_from=np.nan), "filon_from"),
    ],
)
def test_bad_quadrature_settings_are_refused(kwargs, name):
    with pytest.raises(ValueError, match=f"Quadrature.{name}"):
        Quadrature(**kwargs)


def test_quadrature_that_runs_out_of_bisections_says_so():
    with pytest.warns(RuntimeWarning, match="max_bisections"):
        moving_harmonics(TRACK, C400, [2 * np.pi * 1000.0], harmonics=4,
                         quadrature=Quadrature(rtol=1e-9, max_bisections=10))
