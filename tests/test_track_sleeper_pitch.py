"""A sleeper pitching with a rotational inertia of its own (``Sleeper.rotational_inertia``).

The pair's support matrix against a direct solve of the sleeper's two degrees of freedom, the
pitch channel's antiresonance, the default inertia as today's diagonal support, the transfer
matrices against the independent finite-element track (whose sleepers are degrees of freedom of
their own), the moving-load harmonics at rest against the transfer matrices, TOML and bad input.
"""

import dataclasses
import math
import sys
from pathlib import Path

import numpy as np
import pytest

import wheelrail as wr
from wheelrail.track.moving import moving_receptance
from wheelrail.track.stationary import FloquetTrack

try:
    from reference.finite_track import fe_receptance
except ImportError:  # pragma: no cover - depends on how pytest sets sys.path
    sys.path.insert(0, str(Path(__file__).parent))
    from reference.finite_track import fe_receptance

BALLASTED = wr.Track.ballasted()
SEPARATION = BALLASTED.pad.separation
DEFAULT_J = BALLASTED.sleeper.mass * SEPARATION**2 / 4  # m_s d^2/4 = 0.2625 kg m^2


def _pitching(factor: float, track: wr.Track = BALLASTED) -> wr.Track:
    """``track`` with the sleeper's rotational inertia ``factor`` times the default."""
    sleeper = wr.Sleeper(mass=track.sleeper.mass, rotational_inertia=factor * DEFAULT_J)
    return dataclasses.replace(track, sleeper=sleeper)


_ROWS_HZ = np.geomspace(2.0, 5000.0, 25)
MEASURED = dataclasses.replace(BALLASTED, pad=wr.Pad.measured(
    _ROWS_HZ, 2.5e8 * (_ROWS_HZ / 2.0) ** 0.1, loss_factor=0.2 + 0.1 * np.sqrt(_ROWS_HZ / 5e3),
    length=0.15))


def _direct_support_matrix(track: wr.Track, omega: float) -> np.ndarray:
    """The pair's support matrix from the sleeper's heave and pitch solved directly.

    Springs ``s_p/2`` at ``e = -+d/2`` tie the rail deflections ``u`` to the sleeper's
    ``(z, theta)``; the ballast holds ``z`` with ``k_b~ - m_s w^2`` and ``theta`` with
    ``k_b~ d^2/4 - J w^2``; the force on the rail is ``-(s_p/2)(u - T q)``.
    """
    spring = complex(track.pad.dynamic_stiffness(omega)) / 2
    ballast, sleeper = track.ballast, track.sleeper
    bed = ballast.stiffness * (1 + 1j * ballast.loss_factor * np.sign(omega)) \
        + 1j * omega * ballast.damping
    d = track.pad.separation
    inertia = sleeper.rotational_inertia or sleeper.mass * d**2 / 4
    ties = np.array([[1.0, -d / 2], [1.0, d / 2]])
    body = np.diag([bed - sleeper.mass * omega**2, bed * d**2 / 4 - inertia * omega**2])
    own = body + spring * ties.T @ ties
    return spring * np.eye(2) - spring**2 * ties @ np.linalg.solve(own, ties.T)


OMEGAS = 2 * np.pi * np.array([-700.0, 0.0, 3.0, 45.0, 130.0, 600.0, 2500.0])


@pytest.mark.parametrize("track", [_pitching(0.3), _pitching(3.0), BALLASTED,
                                   _pitching(0.5, MEASURED)],
                         ids=["0.3J", "3J", "default", "measured-0.5J"])
def test_support_matrix_is_the_direct_solve_of_the_sleeper(track):
    got = track.support_matrix(OMEGAS)
    assert got.shape == (OMEGAS.size, 2, 2)
    for omega, matrix in zip(OMEGAS, got, strict=True):
        want = _direct_support_matrix(track, omega)
        assert np.abs(matrix - want).max() <= 1e-13 * np.abs(want).max(), omega


def test_default_inertia_is_todays_diagonal_support():
    # The heave channel is the scalar support, and no coupling at all is left at m_s d^2/4.
    for track in (BALLASTED, MEASURED):
        matrix = track.support_matrix(OMEGAS)
        assert np.all(matrix[:, 0, 1] == 0.0) and np.all(matrix[:, 1, 0] == 0.0)
        assert np.array_equal(matrix[:, 0, 0], track.support_stiffness(OMEGAS))
        assert np.array_equal(matrix[:, 1, 1], track.support_stiffness(OMEGAS))
    # The heave channel does not depend on the inertia.
    assert np.array_equal(_pitching(3.0).support_stiffness(OMEGAS),
                          BALLASTED.support_stiffness(OMEGAS))
    assert "rotational_inertia" not in BALLASTED.to_dict()["sleeper"]


def test_pitch_channel_vanishes_where_the_ballast_holds_the_inertia():
    # Undamped ballast: D_t = k_b d^2/4 - J w^2 is real and zero at w = sqrt(k_b d^2/4 / J), where
    # the pitch channel s_r = a - b has its zero; the heave channel has its own elsewhere.
    ballast = wr.Ballast(stiffness=5e7, damping=0.0)
    for factor in (0.3, 3.0):
        track = _pitching(factor, dataclasses.replace(BALLASTED, ballast=ballast))
        inertia = factor * DEFAULT_J
        zero = math.sqrt(ballast.stiffness * SEPARATION**2 / 4 / inertia)
        omega = zero * np.array([1.0, 0.98, 1.02])
        matrix = track.support_matrix(omega)
        pitch = matrix[:, 0, 0] - matrix[:, 0, 1]
        heave = matrix[:, 0, 0] + matrix[:, 0, 1]
        assert abs(pitch[0]) < 1e-9 * abs(heave[0])
        assert np.all(np.abs(pitch[1:]) > 1e-3 * np.abs(heave[1:]))
        # Near the zero the pitch is the pad's half times D_t/(s_p d^2/4), linear in w - w0.
        spring = track.pad.dynamic_stiffness(omega[1:]) / 2
        d_t = ballast.stiffness * SEPARATION**2 / 4 - inertia * omega[1:] ** 2
        np.testing.assert_allclose(pitch[1:], spring * d_t / (d_t + 2 * spring * SEPARATION**2
                                                              / 4), rtol=1e-12)


def test_point_pad_ignores_the_inertia():
    point = wr.Track(rail=BALLASTED.rail, pad=wr.Pad(stiffness=3.5e8, damping=3e4, length=0.15,
                     springs=1), sleeper=BALLASTED.sleeper, ballast=BALLASTED.ballast,
                     sleeper_spacing=0.6)
    assert np.array_equal(point.support_constants(), _pitching(3.0, point).support_constants())
    assert point.support_matrix(OMEGAS).shape == (OMEGAS.size, 1, 1)


def test_joint_crossing_of_an_uncoupled_pair_is_the_one_by_one_crossing():
    # The coupled route of the transfer matrices, forced on the default (diagonal) support,
    # against the springs crossed one at a time: a load and a response between the springs too.
    omega = 2 * np.pi * np.geomspace(20.0, 4000.0, 40)
    one_by_one = FloquetTrack(BALLASTED, omega)
    joint = FloquetTrack(BALLASTED, omega)
    joint.pitching = True
    identity = np.broadcast_to(np.eye(4), omega.shape + (4, 4))
    cell = joint.pitching_field(identity, BALLASTED.sleeper_spacing)
    assert np.abs(cell - one_by_one.cell).max() < 1e-13 * np.abs(cell).max()
    half = SEPARATION / 2
    for x, xi in [(0.0, 0.0), (0.3, 0.0), (0.5 * half, -0.4 * half), (-0.7 * half, 0.2 * half),
                  (1.3, 0.1), (-1.0, 0.9 * half), (half, half)]:
        want = one_by_one.receptance(x, xi)
        got = joint.receptance(x, xi)
        assert np.abs(got - want).max() < 1e-12 * np.abs(want).max(), (x, xi)


FE_F = np.geomspace(20.0, 4000.0, 60)
FE_CASES = {  # name: (load position, response position), m
    "above-sleeper": (0.0, 0.0),
    "mid-span": (0.3, 0.3),
    "transfer-1.3m": (0.3, 1.6),
    "between-springs": (0.02, -0.03),
}


@pytest.mark.parametrize("factor", [0.3, 3.0])
@pytest.mark.parametrize("case", list(FE_CASES))
def test_stationary_receptance_matches_fe(factor, case):
    # The finite-element track with the sleeper's pitch as a degree of freedom of its own, at
    # the accuracy of the default sleeper's comparison (test_track_fe_reference.py).
    track = _pitching(factor)
    xi, x = FE_CASES[case]
    ref = fe_receptance(track, FE_F, x, xi, hmax=0.01, bays=2, absorbing_bays=0, end="periodic")
    got = wr.track_receptance(track, FE_F, load_position=xi, offset=x - xi)
    a = np.abs(ref)
    median = np.array([np.median(a[max(0, i - 4): i + 5]) for i in range(a.size)])
    keep = a >= 0.3 * median  # outside narrow antiresonance dips, as there
    assert keep.sum() >= 0.8 * FE_F.size
    err = np.abs(got - ref) / np.abs(ref)
    assert err[keep].max() < 5e-5, (FE_F[keep][np.argmax(err[keep])], err[keep].max())


def test_pitch_changes_the_receptance():
    # The inertia matters where the pitch does: it is not lost on its way to the receptance.
    f = np.array([300.0, 1000.0, 2500.0])
    a = wr.track_receptance(_pitching(0.3), f, load_position=0.02)
    b = wr.track_receptance(_pitching(3.0), f, load_position=0.02)
    assert np.max(np.abs(a / b - 1)) > 1e-2


F = np.array([10.0, 60.0, 85.0, 150.0, 400.0, 560.0, 1000.0, 2500.0])


@pytest.mark.parametrize("factor", [0.3, 3.0])
@pytest.mark.parametrize("p, x", [(0.3, 0.0), (0.2, 0.9), (0.3, -2.5), (0.02, 0.0)])
def test_moving_formulation_at_rest_is_the_stationary_receptance(factor, p, x):
    # Off the sleepers and between the springs, where the pitch changes the receptance by 1 to
    # 16 % at these frequencies (0.3 and 3 times the default inertia).
    track = _pitching(factor)
    stationary = wr.track_receptance(track, F, load_position=p, offset=x)
    moving = moving_receptance(track, 0.0, 2 * np.pi * F, x, p, harmonics=25)
    assert np.max(np.abs(moving / stationary - 1)) < 1e-3


def test_toml_round_trip_with_and_without_the_inertia():
    given = _pitching(3.0)
    text = given.to_toml()
    assert "rotational_inertia" in text
    assert wr.Track.from_toml(text) == given
    plain = BALLASTED.to_toml()
    assert "rotational_inertia" not in plain
    assert wr.Track.from_toml(plain) == BALLASTED
    assert wr.Track.from_toml(plain).sleeper.rotational_inertia is None
    with pytest.raises(ValueError, match="rotational_inertai"):
        wr.Track.from_toml(text.replace("rotational_inertia", "rotational_inertai"))


@pytest.mark.parametrize("value", [0.0, -0.2, float("nan"), float("inf"), "0.3", True])
def test_bad_inertia_names_the_field(value):
    with pytest.raises(ValueError, match=r"Sleeper\.rotational_inertia"):
        wr.Sleeper(mass=140.0, rotational_inertia=value)
