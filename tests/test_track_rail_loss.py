"""A rail with a hysteretic loss factor (``Rail.loss_factor``, issue 23).

Both moduli become ``E (1 + i eta sgn omega)``, ``G (1 + i eta sgn omega)``.  Checked against
independent routes: the free rail's dispersion relation and the Euler-Bernoulli decay rate in
closed form, the finite-element reference track with the same complex moduli, the moving-load
harmonics at rest against the transfer matrices for every kind of support, and the moving
Green's function against the stationary impulse response along the moving point (Mazilu's
route).  The undamped rail is the paper's and is computed exactly as before (the other test
files).
"""

import dataclasses
import math
import sys
from pathlib import Path

import numpy as np
import pytest

import wheelrail as wr
from wheelrail.track.beam import free_beam_receptance, lossy_waves, waves
from wheelrail.track.greens import moving_point_impulse_response
from wheelrail.track.moving import moving_receptance

try:
    from reference.finite_track import fe_receptance
except ImportError:  # pragma: no cover - depends on how pytest sets sys.path
    sys.path.insert(0, str(Path(__file__).parent))
    from reference.finite_track import fe_receptance

ETA = 0.05
C400 = 400 / 3.6


def _lossy(track: wr.Track, eta: float = ETA) -> wr.Track:
    return dataclasses.replace(track, rail=dataclasses.replace(track.rail, loss_factor=eta))


def _constants(rail):
    return rail.bending_stiffness, rail.shear_stiffness, rail.mass_per_length, rail.rotary_inertia


@pytest.mark.parametrize("bad", [-0.01, 1.0, 3.0, math.nan, math.inf])
def test_a_loss_factor_outside_0_to_1_is_refused_by_name(bad):
    with pytest.raises(ValueError, match="Rail.loss_factor"):
        wr.Rail(loss_factor=bad)


def test_the_loss_factor_round_trips_through_toml_and_may_be_left_out_of_a_file():
    lossy = _lossy(wr.Track.ballasted(), 0.02)
    data = lossy.to_dict()
    assert data["rail"]["loss_factor"] == 0.02
    assert wr.Track.from_dict(data) == lossy
    assert wr.Track.from_toml(lossy.to_toml()) == lossy
    # (a file written before the field existed reads as the undamped rail)
    old = wr.Track.paper().to_dict()
    del old["rail"]["loss_factor"]
    assert wr.Track.from_dict(old) == wr.Track.paper()


@pytest.mark.parametrize("freq", [5.0, 300.0, 3000.0, -700.0])
def test_the_free_rails_waves_solve_the_complex_dispersion_relation(freq):
    rail = wr.Rail(loss_factor=ETA)
    EI, kGA, rhoA, rhoI = _constants(rail)
    w = 2 * math.pi * freq
    k1, c1, k2, c2 = lossy_waves(w, EI, kGA, rhoA, rhoI, ETA)
    factor = 1 + 1j * ETA * np.sign(w)
    for k in (k1, k2):
        assert k.imag < 0  # decays away from the load
        # det D(k, w) = 0 with both moduli complex (relative to its largest term)
        kg, ei = kGA * factor, EI * factor
        det = (kg * k**2 - rhoA * w**2) * (ei * k**2 + kg - rhoI * w**2) - kg**2 * k**2
        scale = abs(kg * k**2 * ei * k**2) + abs(kg**2 * k**2) + abs(rhoA * w**2 * kg)
        assert abs(det) < 1e-10 * scale
    # the spatial Green's function: the partial fractions of H at one wavenumber
    beta = 1.7
    h = complex(free_beam_receptance(rail, beta, w))
    from_waves = sum(2j * k * c / (beta**2 - k**2) for k, c in ((k1, c1), (k2, c2)))
    assert abs(from_waves / h - 1) < 1e-10


def test_a_bending_wave_decays_at_the_euler_bernoulli_rate():
    # k = (rhoA w^2/(EI (1 + i eta)))^(1/4): Im k/Re k = -tan(atan(eta)/4), about pi*eta/2
    # nepers per wavelength.  Shear and rotary inertia shift the rate by about
    # w (rhoI/EI + rhoA/kGA) sqrt(EI/rhoA)/2 relative (6e-4 at 2 Hz), 1.4e-5 at 0.05 Hz
    rail = wr.Rail(loss_factor=ETA)
    k1 = lossy_waves(2 * math.pi * 0.05, *_constants(rail), ETA)[0]
    assert k1.real > 0
    assert k1.imag / k1.real == pytest.approx(-math.tan(math.atan(ETA) / 4), rel=1e-4)


def test_a_vanishing_loss_factor_tends_to_the_undamped_waves():
    EI, kGA, rhoA, rhoI = _constants(wr.Rail())
    for w in (2 * math.pi * 50.0, -2 * math.pi * 2000.0):
        exact = np.array(waves(w, EI, kGA, rhoA, rhoI))
        near = np.array(lossy_waves(w, EI, kGA, rhoA, rhoI, 1e-9))
        np.testing.assert_allclose(near, exact, rtol=1e-7)


@pytest.mark.slow
def test_the_transfer_matrices_agree_with_the_finite_element_track():
    # near the pinned-pinned frequency, where the loss changes the receptance by 8 %
    track = _lossy(wr.Track.paper())
    f = np.array([300.0, 1000.0, 1050.0])
    exact = wr.track_receptance(track, f, load_position=0.2, offset=0.3)
    fe = fe_receptance(track, f, 0.5, 0.2, bays=40, absorbing_bays=40)
    assert np.max(np.abs(exact / fe - 1)) < 2e-4
    undamped = wr.track_receptance(wr.Track.paper(), f, load_position=0.2, offset=0.3)
    assert np.max(np.abs(exact / undamped - 1)) > 0.05


def _supports():
    ballasted = wr.Track.ballasted()
    return {
        "pair": wr.Track.paper(),
        "point": dataclasses.replace(ballasted, pad=wr.Pad(stiffness=3.5e8, damping=3e4,
                                                           length=0.15, springs=1)),
        "pitching": dataclasses.replace(ballasted, sleeper=wr.Sleeper(mass=140.0,
                                                                      rotational_inertia=0.8)),
    }


@pytest.mark.parametrize("name", ["pair", "point", "pitching"])
def test_the_moving_load_harmonics_at_rest_are_the_transfer_matrices(name):
    track = _lossy(_supports()[name])
    f = np.array([80.0, 600.0, 1100.0, 2500.0])
    # (under stiff pads on sleepers the response has a sharp kink at the springs, and its
    # harmonics in the load position decay slowly: 40 of them, not the paper's 15, to be within
    # 1e-4, also for the undamped rail)
    harmonics = 15 if name == "pair" else 40
    for offset, position in ((0.0, 0.3), (0.4, 0.1)):
        still = wr.track_receptance(track, f, load_position=position, offset=offset)
        moving = moving_receptance(track, 0.0, 2 * np.pi * f, offset, position, harmonics)
        assert np.max(np.abs(moving / still - 1)) < 1e-4
    # and the loss is seen at all
    plain = wr.track_receptance(_supports()[name], f, load_position=0.3)
    assert np.max(np.abs(wr.track_receptance(track, f, load_position=0.3) / plain - 1)) > 1e-3


def test_the_moving_greens_function_follows_the_stationary_impulse_response():
    # Mazilu's route: G^R(x', p, tau) = g_stat(p + x', p - c tau, tau), both with the lossy rail
    track = _lossy(wr.Track.paper())
    gf = wr.rail_greens_function(track, speed=C400, offsets=(0.0, 2.5), f_max_hz=4000.0,
                                 df_hz=8.0, harmonics=8)
    undamped = wr.rail_greens_function(wr.Track.paper(), speed=C400, offsets=(0.0, 2.5),
                                       f_max_hz=4000.0, df_hz=8.0, harmonics=8)
    tau = np.linspace(0.002, 0.03, 40)  # (after the first ms, where the band limits differ)
    for x in (0.0, 2.5):
        g1 = gf(x, 0.325, tau)
        g2 = moving_point_impulse_response(track, C400, x, 0.325, tau, f_max_hz=4000.0,
                                           df_hz=8.0)
        g3 = moving_point_impulse_response(wr.Track.paper(), C400, x, 0.325, tau,
                                           f_max_hz=4000.0, df_hz=8.0)
        plain = undamped(x, 0.325, tau)
        # the routes band-limit differently along the moving path (test_track_greens.py): with
        # the loss they differ no more than without it, and far less than the loss changes G^R
        # (measured: 2.0e-8 and 1.1e-8 against 2.2e-8 and 2.5e-8 undamped; the loss 9.7e-8 and
        # 2.2e-7, of a peak of 4.3e-6 and 2.0e-6)
        err = np.abs(g1 - g2).max()
        assert err < 1.5 * np.abs(plain - g3).max()
        assert err < 0.3 * np.abs(g1 - plain).max()
