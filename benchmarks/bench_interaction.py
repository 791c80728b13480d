"""Interaction benchmarks: wr.simulate on the paper's indentation case and on a train.

Run: ``python benchmarks/bench_interaction.py [--quick] [--skip-train]``.  Every run is timed
warm (Green's functions from the disk cache, Numba compiled by a first call); prints the work
size, the wall time, the rail transfer channels kept and the peak resident memory.

* one and two wheelsets (0, -2.5 m), 150 bays at 400 km/h at the default dt = 3.125e-5 s
  (28 080 steps; half the paper's step, see Scenario.dt): the whole of ``wr.simulate(sc)``, and
  the time stepping alone, ``wr.simulate(system)`` on a system built beforehand;
* cost for N, 2N, 4N, 8N steps (one wheelset, rail memory never cut), with ``t/(N log2(N)^2)``;
* the decay of the rail transfer terms with the distance between wheelsets (the bound used to
  drop them: the sum of the absolute weights, relative to the driving point's);
* eight wheelsets (two coaches' bogies) over 1 km, rail memory 0.25 s.
``--quick`` uses a coarse Green's function (4 Hz steps, 8 harmonics) and shorter runs.
"""

from __future__ import annotations

import argparse
import resource
import time

import numpy as np
from _timing import clock

import wheelrail as wr
from wheelrail.interaction.kernels import rail_weights

TRAIN = (0.0, -2.5, -17.5, -20.0, -25.0, -27.5, -42.5, -45.0)


def scenario(positions, distance, resolution, **kw):
    track = wr.Track.paper()
    ws = wr.Wheelset.rigid(1105.2, 0.43)
    dip = wr.Indentation(depth=0.35e-3, length=0.06, start=75.5 * 0.65 - 0.03)
    axles = [wr.Axle(wheelset=ws, position=a, roughness=[dip]) for a in positions]
    return wr.Scenario(track=track, speed=400 / 3.6, distance=distance, wheelsets=axles,
                       **resolution, **kw)


def best_of(fn, repeats=3):
    """Best wall time and best CPU time (s) of ``repeats`` calls, and the last result.

    The CPU time of this process is printed beside the wall time because on a shared machine
    the wall time also counts the time other processes held the cores."""
    walls, cpus = [], []
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        walls.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
    return min(walls), min(cpus), out


def main(quick: bool, train: bool) -> None:
    resolution = dict(df_hz=4.0, harmonics=8) if quick else {}
    bays = 20 if quick else 150
    for positions in ((0.0,), (0.0, -2.5)):
        sc = scenario(positions, bays * 0.65, resolution)
        clock(f"warm-up (cache, compile): {len(positions)} wheelset(s)",
              lambda sc=sc: wr.simulate(sc))
        t, cpu, res = best_of(lambda sc=sc: wr.simulate(sc))
        print(f"{len(positions)} wheelset(s), {bays} bays, {sc.n_steps} steps, "
              f"{res.attrs['rail_channels_kept']}/{res.attrs['rail_channels_total']} rail channels:"
              f" {t:.3f} s wall, {cpu:.3f} s CPU (best of 3); peak force "
              f"{float(res.contact_force.max()) / 1e3:.1f} kN")
        system = wr.interaction.System.build(sc)
        t, cpu, _ = best_of(lambda system=system: wr.simulate(system))
        print(f"  of which the time stepping (system built): {t:.3f} s wall, {cpu:.3f} s CPU")

    print("\ncost against the number of steps N (one wheelset, memory never cut)")
    base = 1755 // (8 if quick else 1)
    first = None
    for factor in (1, 2, 4, 8):
        sc = scenario((0.0,), base * factor * 6.25e-5 * 400 / 3.6, resolution)
        wr.simulate(sc)
        _, t, _ = best_of(lambda sc=sc: wr.simulate(sc))
        n = sc.n_steps
        scale = t / (n * np.log2(n) ** 2)
        first = first or scale
        print(f"  N = {n:6d}: {t:7.3f} s CPU   t/(N log2^2 N) relative to N's: {scale / first:.2f}")

    transfer_decay(resolution)
    if train:
        distance = 100.0 if quick else 1000.0
        sc = scenario(TRAIN, distance, resolution, rail_memory=0.25 if not quick else None)
        clock("warm-up: 8 wheelsets", lambda: wr.simulate(sc))
        t, cpu, res = best_of(lambda: wr.simulate(sc), repeats=1)
        print(f"8 wheelsets, {distance:.0f} m, {sc.n_steps} steps, rail memory "
              f"{res.attrs['rail_memory']:.3f} s, {res.attrs['rail_channels_kept']}/"
              f"{res.attrs['rail_channels_total']} rail channels kept (dropped bound "
              f"{res.attrs['rail_dropped_bound']:.1e}): {t:.2f} s wall, {cpu:.2f} s CPU")
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(f"\npeak resident memory: {peak:.0f} MB")


def transfer_decay(resolution) -> None:
    """Print the bound used to drop rail transfer terms against the distance between loads."""
    print("\nrail transfer bound sum_m |K_m| (h = 0) against the distance x', relative to x' = 0")
    sc = scenario(TRAIN, 1.0, resolution)
    gf = wr.rail_greens_function(sc.track, speed=sc.speed, offsets=sc.offsets,
                                 f_max_hz=sc.f_max_hz, df_hz=sc.df_hz, harmonics=sc.harmonics)
    n_lags = int(min(0.25, gf.tau_max) / sc.dt)
    j0 = sc.harmonics
    ref = np.abs(rail_weights(gf, 0.0, sc.dt, n_lags)[j0, 1:]).sum()
    for x in (2.5, -2.5, 5.0, -5.0, 7.5, -7.5, 15.0, -15.0, 25.0, -25.0, 45.0, -45.0):
        w = rail_weights(gf, x, sc.dt, n_lags)
        bounds = np.abs(w[:, 1:]).sum(axis=1) / ref
        print(f"  x' = {x:6.1f} m: h = 0: {bounds[j0]:.2e}, largest |h| > 0: "
              f"{bounds[np.arange(bounds.size) != j0].max():.2e}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="coarse resolution, short runs")
    parser.add_argument("--skip-train", action="store_true", help="leave out the 8 wheelsets")
    args = parser.parse_args()
    main(args.quick, not args.skip_train)
