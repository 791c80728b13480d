"""Time stepping of the wheel-rail integral equations (paper Eq. 11 and its Appendix).

For each wheelset ``k`` at step ``t_n = n*dt`` (dynamic force ``f_k = F_k - P_k0``):

* rail (Eq. 7): ``w^R_k = sum_j Q(a_k - a_j, a_j + c t_n, 0) P_j0 + sum_j int G^R f_j``; the static
  part is the exact steady deflection under the moving static loads (instead of the paper's
  truncated integrals A.9, A.10), the dynamic part a short sum over harmonics ``h`` of
  stationary convolutions, ``Re sum_h exp(-2 pi i h (a_j + c t_n)/L) (g_h(a_k - a_j, .) * f_j)``;
* wheel (Eq. 8): ``w^W_k = W_k + V_k t - int G^W_k f_k``, where the constant ``W_k`` holds the
  static parts and is fixed so that the run starts in equilibrium (A.20): compression
  ``C P_k0^(2/3)`` at ``t = 0``.  Unlike the paper (which starts the wheel at rest), the wheel
  starts with the velocity ``V_k`` of the point it rests on, the rate of change of the static
  rail deflection minus the irregularity: a wheel at rest on a moving static deflection would
  receive a kick that the paper's run has to wait out;
* contact (Eqs. 9, A.18): ``w^W_k - w^R_k + z_k = C (P_k0 + f_k)^(2/3)``, or its linearisation.

The instantaneous rail coupling between different wheelsets (``v_kj``, ``k != j``, in A.12) is left
out as in the paper: a wave cannot cross the distance between two axles within one step; its size
is recorded in the result's attributes (``rail_cross_coupling``).
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version
from typing import TYPE_CHECKING

import numpy as np

from ..contact import hertz_constant, hertz_stiffness
from ..excitation import irregularity
from ..scenario import Scenario
from ..track.api import rail_greens_function
from ..wheelset import wheelset_greens_functions
from .convolution import OnlineSchedule, solve_block
from .kernels import memory_fade, rail_weights, wheel_recursion

if TYPE_CHECKING:
    import xarray as xr


def simulate(sc: Scenario, *, leaf_steps: int = 64, transfer_tolerance: float = 1e-4) -> xr.Dataset:
    """Run a scenario: the wheel-rail forces and displacements at every time step.

    Parameters
    ----------
    sc : Scenario
        What to run (track, wheelsets with loads and irregularities, speed, resolution).
    leaf_steps : int
        Steps solved directly between two FFT updates of the rail history (a power of two); a
        value at least the number of steps sums every convolution directly, ``O(N^2)``.
    transfer_tolerance : float
        Rail transfer terms ``(k, j, h)`` are dropped when all of them together cannot move any
        contact point by more than this fraction of what the driving-point term does (the bound
        is the sum of the absolute weights, measured for this run); 0 keeps all.

    Returns
    -------
    xarray.Dataset
        Dimensions ``wheelset``, ``time``, ``sleeper``.  Variables ``contact_force`` (N,
        compression positive), ``rail_displacement`` and ``wheel_displacement`` (m, downwards,
        at the contact point), ``in_contact``, ``irregularity`` (m), ``static_load`` (N);
        coordinates ``time`` (s), ``position`` (m along the track), ``sleeper_position`` (m).
        Attributes: the scenario as TOML, the package version, ``speed``, ``sleeper_spacing``,
        ``dt``, ``contact``, ``rotating``, ``solver`` and the rail truncation diagnostics.

    Notes
    -----
    The wheel's contact Green's function is used without the quasi-static residual of its modes
    above the modal band: that residual is the unconverged local compliance of a point load on
    the FE mesh, which belongs to the Hertz spring.

    Resolution, as measured on the paper's rail indentation (0.35 mm, 60 mm, 400 km/h): the
    paper's ``dt = 6.25e-5 s`` gives an impact peak 4 % low, because the force peaks only about
    0.2 ms after contact is regained; ``dt = 3.125e-5 s`` is within 0.2 % of finer steps.  A run
    starts on the static deflection, not on the periodic steady state, and the difference rings
    out through the lightly damped P2 resonance (e-folding about 0.1 s on the paper's slab track):
    allow about 40 bays before the event of interest (the paper allows 75).
    """
    if not isinstance(sc, Scenario):
        raise ValueError(f"simulate needs a wr.Scenario, got {type(sc).__name__}")
    if int(leaf_steps) != leaf_steps or leaf_steps < 1 or (int(leaf_steps) & (int(leaf_steps) - 1)):
        raise ValueError(f"leaf_steps must be a power of two >= 1, got {leaf_steps!r}")
    if not 0.0 <= transfer_tolerance < 1.0:
        raise ValueError(f"transfer_tolerance must be in [0, 1), got {transfer_tolerance!r}")
    c, dt, n_ws = sc.speed, sc.dt, len(sc.wheelsets)
    n_samples = sc.n_steps + 1
    if n_samples < 2:
        raise ValueError(
            f"Scenario.distance = {sc.distance} m is shorter than one time step at this speed; "
            f"use distance >= {c * dt:.4g} m"
        )
    t = np.arange(n_samples) * dt
    a = sc.positions
    pos = a[:, None] + c * t[None, :]
    p0 = np.array([ax.static_load for ax in sc.wheelsets])
    radius = np.array([ax.wheelset.radius for ax in sc.wheelsets])
    c_hertz = np.array([hertz_constant(r) for r in radius])
    rough = _irregularities(sc, pos)
    if sc.contact == "linear":
        _check_linear_contact(sc, rough, c_hertz * p0 ** (2.0 / 3.0))

    gf = rail_greens_function(sc.track, speed=c, offsets=sc.offsets, f_max_hz=sc.f_max_hz,
                              df_hz=sc.df_hz, harmonics=sc.harmonics)
    gf.check_time_step(dt)
    rail = _RailTerms(sc, gf, n_samples, pos, transfer_tolerance)
    wheel = _WheelTerms(sc, dt)
    static, static_rate, inst_rail = _moving_point_terms(sc, gf, p0, pos, rail.instantaneous)
    if np.any(wheel.instantaneous[:, None] + inst_rail <= 0.0):
        raise ValueError(
            "the instantaneous wheel and rail compliances are not positive at this resolution;"
            " refine Scenario.dt or raise Scenario.f_max_hz"
        )

    level = c_hertz * p0 ** (2.0 / 3.0) + static[:, 0] - rough[:, 0]  # A.20
    # The contact point's velocity at t = 0 if the wheel followed it statically (the
    # irregularity's rate by a central difference over one step).
    shift = np.array([-0.5, 0.5]) * c * dt
    rough_rate = np.diff(_irregularities(sc, a[:, None] + shift), axis=1)[:, 0] / dt
    drift = static_rate - rough_rate
    force = np.zeros((n_ws, n_samples))
    history = np.zeros((n_ws, n_samples))
    w_rail = np.zeros((n_ws, n_samples))
    w_wheel = np.zeros((n_ws, n_samples))
    touching = np.ones((n_ws, n_samples), dtype=bool)
    w_rail[:, 0] = static[:, 0]
    w_wheel[:, 0] = level
    phase = np.exp(-2j * np.pi * np.outer(rail.js, c * t) / sc.track.sleeper_spacing)
    inv_k_lin = np.array([1.0 / hertz_stiffness(P, r) for P, r in zip(p0, radius, strict=True)])
    modal = np.zeros_like(wheel.E)
    rigid = np.zeros((n_ws, 2))
    linear = sc.contact == "linear"

    def solve(lo, hi):
        solve_block(lo, hi, force, history, rail.kernels, rail.source, rail.target,
                    rail.harmonic, phase, inst_rail, static, rough, level, drift, c_hertz, p0,
                    linear,
                    inv_k_lin, wheel.E, wheel.a, wheel.b, wheel.amp, wheel.inv_mass,
                    wheel.instantaneous, dt, modal, rigid, w_rail, w_wheel, touching)

    schedule = OnlineSchedule(rail.kernels, rail.source, rail.target, rail.harmonic, phase,
                              force, history, int(leaf_steps))
    schedule.run(solve)
    return _dataset(sc, t, pos, p0[:, None] + force, w_rail, w_wheel, touching, rough, p0, rail)


def _offset(x: float) -> float:
    """Round an offset ``a_k - a_j`` as :attr:`Scenario.offsets` rounds it."""
    return round(float(x), 9)


def _moving_point_terms(sc: Scenario, gf, p0, pos, weight0):
    """Return what depends on where each load is, per wheelset and step.

    These are the static rail deflection
    ``sum_j Q(a_k - a_j, a_j + c t_n, 0) P_j0`` (m), its rate at ``t = 0`` (m/s, exact from the
    harmonics), and the instantaneous rail weight ``Re sum_h phase_h(a_k + c t_n) K_h0`` (m/N).
    """
    a = sc.positions
    static = np.zeros(pos.shape)
    rate = np.zeros(len(a))
    inst = np.empty(pos.shape)
    ddp = -2j * np.pi * gf.js / sc.track.sleeper_spacing
    for j in range(len(a)):
        ph = gf.phases(pos[j])
        q0 = np.stack([gf.q[0, :, gf.offset_index(_offset(ak - a[j]))] for ak in a], axis=1)
        static += (ph @ q0).real.T * p0[j]
        rate += ((ph[0] * ddp) @ q0).real * sc.speed * p0[j]
        inst[j] = (ph @ weight0).real
    return static, rate, inst


def _irregularities(sc: Scenario, pos: np.ndarray) -> np.ndarray:
    rough = np.empty_like(pos)
    for k, ax in enumerate(sc.wheelsets):
        z = np.asarray(irregularity(ax.roughness, pos[k], start=ax.position,
                                    radius=ax.wheelset.radius), dtype=float)
        if not np.all(np.isfinite(z)):
            raise ValueError(
                f"Axle.roughness of wheelset {k} gives non-finite heights along the run; check its"
                " samples (finite, positions sorted) and that it covers the positions travelled"
            )
        rough[k] = z
    return rough


def _check_linear_contact(sc: Scenario, rough: np.ndarray, compression: np.ndarray) -> None:
    depth = -rough.min(axis=1)
    for k in np.flatnonzero(depth > compression):
        raise ValueError(
            f"Axle.roughness of wheelset {k} is {depth[k] * 1e6:.1f} um deep, deeper than the"
            f" static contact compression C P0^(2/3) = {compression[k] * 1e6:.1f} um: the wheel"
            " would lose contact, which a linearised spring cannot represent; use"
            " Scenario.contact = 'hertz'"
        )


class _RailTerms:
    """The rail's transfer channels ``(k, j, h)`` kept for this run and their weights.

    ``G^R`` is real, so ``g_{-h} = conj(g_h)`` and ``Re sum_h`` over ``h = -J..J`` equals
    ``Re [g_0 + 2 sum_{h>0}]``: only ``h >= 0`` is kept, the factor 2 folded into the weights
    (and the phase ``exp(-2 pi i h a_j/L)`` of the source's start too).
    A channel's effect on the displacement is bounded by the sum of its absolute weights times the
    largest force; channels whose bound is below ``tolerance/(M*(J+1))`` of the driving point's
    ``h = 0`` bound are dropped, so all dropped channels together stay below ``tolerance`` of it.
    """

    def __init__(self, sc: Scenario, gf, n_samples: int, pos: np.ndarray, tolerance: float):
        memory = sc.rail_memory if sc.rail_memory is not None else gf.tau_max
        n_steps = n_samples - 1
        # The largest lag ever used is n_steps - 1 (the input at step 0 is always zero).
        cut = n_steps * sc.dt > memory * (1.0 + 1e-12)
        n_lags = int(np.floor(memory / sc.dt + 1e-9)) if cut else max(n_steps, 1)
        fade = memory_fade(n_lags, cut)
        a = sc.positions
        offsets = sorted({_offset(ak - aj) for ak in a for aj in a})
        weights = {x: rail_weights(gf, x, sc.dt, n_lags) * fade for x in offsets}
        self.memory = n_lags * sc.dt
        self.cut = cut
        keep = gf.js >= 0
        self.js = gf.js[keep]
        double = np.where(self.js > 0, 2.0, 1.0)
        n_h = self.js.size
        bound = {x: np.abs(w[keep, 1:]).sum(axis=1) * double for x, w in weights.items()}
        reference = bound[0.0][0]
        threshold = tolerance * reference / (len(a) * n_h)
        kernels, source, target, harm = [], [], [], []
        dropped = np.zeros(len(a))
        cross = 0.0
        for k, ak in enumerate(a):
            for j, aj in enumerate(a):
                x = _offset(ak - aj)
                shift = double * np.exp(-2j * np.pi * self.js * aj / sc.track.sleeper_spacing)
                w = weights[x][keep]
                if j != k:
                    cross = max(cross, float(np.abs(weights[x][:, 0]).max()))
                for h in range(n_h):
                    if bound[x][h] < threshold:
                        dropped[k] += bound[x][h]
                        continue
                    kernels.append(w[h] * shift[h])
                    source.append(j)
                    target.append(k)
                    harm.append(h)
        self.kernels = np.array(kernels)
        self.source = np.array(source, dtype=np.int64)
        self.target = np.array(target, dtype=np.int64)
        self.harmonic = np.array(harm, dtype=np.int64)
        self.n_total = len(a) ** 2 * n_h
        self.dropped_bound = float(dropped.max() / reference)
        self.instantaneous = weights[0.0][:, 0]  # K_h0 of the driving point, every harmonic
        self.cross_coupling = cross / float(np.abs(self.instantaneous).sum())


class _WheelTerms:
    """Recursion coefficients of every wheelset, padded to a common number of modes."""

    def __init__(self, sc: Scenario, dt: float):
        speed = sc.speed if sc.rotating else 0.0
        cache = {}
        recs = []
        for ax in sc.wheelsets:
            key = id(ax.wheelset)
            if key not in cache:
                cache[key] = wheel_recursion(wheelset_greens_functions(ax.wheelset, speed=speed),
                                             dt)
            recs.append(cache[key])
        n_modes = max(1, max(r.E.size for r in recs))
        shape = (len(recs), n_modes)
        self.E = np.zeros(shape, complex)
        self.a = np.zeros(shape, complex)
        self.b = np.zeros(shape, complex)
        self.amp = np.zeros(shape)
        for k, r in enumerate(recs):
            n = r.E.size
            self.E[k, :n], self.a[k, :n], self.b[k, :n], self.amp[k, :n] = r.E, r.a, r.b, r.amp
        self.inv_mass = np.array([r.inv_mass for r in recs])
        self.instantaneous = np.array([r.instantaneous for r in recs])


def _dataset(sc, t, pos, contact_force, w_rail, w_wheel, touching, rough, p0, rail) -> xr.Dataset:
    import xarray as xr

    L = sc.track.sleeper_spacing
    first = int(np.ceil(pos[:, 0].min() / L - 1e-9))
    last = int(np.floor(pos[:, -1].max() / L + 1e-9))
    sleepers = np.arange(first, last + 1) * L
    dims = ("wheelset", "time")

    def var(data, units, long_name):
        return xr.Variable(dims, data, {"units": units, "long_name": long_name})

    ds = xr.Dataset(
        {
            "contact_force": var(contact_force, "N", "wheel-rail contact force (compression)"),
            "rail_displacement": var(w_rail, "m", "rail displacement at the contact (down)"),
            "wheel_displacement": var(w_wheel, "m", "wheel displacement at the contact (down)"),
            "in_contact": xr.Variable(dims, touching, {"long_name": "wheel and rail in contact"}),
            "irregularity": var(rough, "m", "combined irregularity at the contact"),
            "static_load": xr.Variable(("wheelset",), p0, {"units": "N",
                                                          "long_name": "static wheel load"}),
        },
        coords={
            "wheelset": ("wheelset", np.arange(len(p0))),
            "time": ("time", t, {"units": "s", "long_name": "time"}),
            "position": (dims, pos, {"units": "m", "long_name": "contact position along track"}),
            "sleeper_position": ("sleeper", sleepers, {"units": "m",
                                                        "long_name": "sleeper position"}),
        },
        attrs={
            "scenario": sc.to_toml(),
            "wheelrail_version": _version(),
            "speed": sc.speed,
            "sleeper_spacing": L,
            "dt": sc.dt,
            "contact": sc.contact,
            "rotating": int(sc.rotating),
            "solver": "time-stepping",
            "rail_memory": rail.memory,
            "rail_memory_cut": int(rail.cut),
            "rail_channels_kept": int(len(rail.source)),
            "rail_channels_total": int(rail.n_total),
            "rail_dropped_bound": rail.dropped_bound,
            "rail_cross_coupling": rail.cross_coupling,
        },
    )
    return ds


def _version() -> str:
    try:
        return version("wheelrail")
    except PackageNotFoundError:
        from .. import __version__

        return __version__
