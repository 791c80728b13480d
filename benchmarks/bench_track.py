"""Track benchmarks: Numba compile time, stationary receptance, moving-load harmonics Q_j, and the
cold rail Green's function G^R at the paper's resolution, with a scaling table and the cost of the
ballasted track's G^R (sleepers on ballast) and of the ballasted track on point pads (its step
chosen: the pinned-pinned vibration rings for seconds) against the slab track's.

Run: ``python benchmarks/bench_track.py [--quick]``.  Every cold figure is measured in a fresh
process with an empty cache (and, for the compile time, an empty Numba cache); wall and CPU time
are both printed, since a busy machine stretches the first but not the second.  The peak memory
is the resident high-water mark (Linux ``VmHWM``) of the process that built G^R, printed with what
``import wheelrail`` and the compiled kernels take before the build starts.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import textwrap

import numpy as np
from _timing import clock

import wheelrail as wr
from wheelrail.track.greens import (
    _bands,
    _decay,
    _edge_window,
    _shear_step,
    _step_spectrum,
    _transform_to_time,
)
from wheelrail.track.moving import harmonics_and_evaluations

SPEED = 400 / 3.6
# Axle positions (m) of two cars: bogie wheelbase 2.5 m, bogie centres 17.5 m, car length 25 m.
AXLES = np.array([0.0, 2.5, 17.5, 20.0, 25.0, 27.5, 42.5, 45.0])

COMPILE = """
import json, math, time
import numpy as np
t_all = time.perf_counter(); c_all = time.process_time()
import wheelrail as wr
from wheelrail.track import beam, lattice, moving, support
track = wr.Track.paper()
EI, kGA, rhoA, rhoI = beam.beam_constants(track.rail)
out = {}
def timed(name, fn):
    t, c = time.perf_counter(), time.process_time()
    fn()
    out[name] = (time.perf_counter() - t, time.process_time() - c)
timed("beam.waves", lambda: beam.waves(100.0, EI, kGA, rhoA, rhoI))
timed("lattice.reduced_lattice_triple",
      lambda: lattice.reduced_lattice_triple(0.1, 1.0, 100.0, 0.65, EI, kGA, rhoA, rhoI))
js = np.arange(-2, 3).astype(float) * 2 * math.pi / 0.65
params = support.kernel_parameters((EI, kGA, rhoA, rhoI), 0.65, 10.0, 1e-9, 9.0, 0.0,
                                   wr.Track.ballasted().support_constants())
re, im = np.zeros((15, 5)), np.zeros((15, 5))
e = track.pad.offsets.astype(float)
cs, sn = np.cos(js * e[0]), np.sin(js * e[0])
timed("moving._integrand",
      lambda: moving._integrand(100.0, 1.0, js, e, params, cs, sn, 2, re[0], im[0]))
timed("moving._panel", lambda: moving._panel(100.0, 0.0, 1.0, js, np.zeros(1), np.ones(1, np.int64),
                                             e, params, cs, sn, 2, 4.0, np.zeros((30, 5)),
                                             np.zeros((8, 5)), np.zeros((5, 15)),
                                             np.zeros((5, 1), complex)))
timed("moving._kernel (and the first call)",
      lambda: moving.moving_harmonics(track, 10.0, [1.0, 2.0], (0.0,), 2))
out["total"] = (time.perf_counter() - t_all, time.process_time() - c_all)
print(json.dumps(out))
"""

# The ballasted track of issue 23 with one point pad per sleeper (the reference implementations'
# default): a point pad sits on the node of the pinned-pinned vibration between sleepers, which
# then rings for seconds, so that 0.5 Hz is too coarse and the step is chosen finer.
POINT_PAD = ("dataclasses.replace(wr.Track.ballasted(), pad=wr.Pad(stiffness=3.5e8, damping=3e4, "
             "length=0.15, springs=1))")

BUILD = """
import dataclasses, json, time
def peak_mb():
    # VmHWM, not getrusage's ru_maxrss: Linux carries the latter over from the parent at fork
    with open("/proc/self/status") as status:
        return next(int(line.split()[1]) for line in status if line.startswith("VmHWM")) / 1024
import wheelrail as wr
imported_mb = peak_mb()
from wheelrail.track.moving import moving_harmonics
track = {track}
moving_harmonics(track, 10.0, [1.0, 2.0], (0.0,), 2)  # compiled code from the cache
loaded_mb = peak_mb()
t, c = time.perf_counter(), time.process_time()
gf = wr.rail_greens_function(track, speed={speed}, offsets={offsets}, df_hz={df},
                             harmonics={harmonics})
wall, cpu = time.perf_counter() - t, time.process_time() - c
print(json.dumps(dict(wall=wall, cpu=cpu, evaluations=gf.evaluations, df=gf.df_hz,
                      resolution=gf.resolution,
                      band_df=gf.band_df_hz, g_mb=gf.g.nbytes / 1e6, rss_mb=peak_mb(),
                      imported_mb=imported_mb, loaded_mb=loaded_mb)))
"""


def fresh_process(code: str, numba_cache: str | None = None) -> dict:
    """Run ``code`` in a new interpreter with an empty wheelrail cache; its JSON output."""
    with tempfile.TemporaryDirectory() as folder:
        env = dict(os.environ, WHEELRAIL_CACHE_DIR=folder)
        if numba_cache is not None:
            env["NUMBA_CACHE_DIR"] = numba_cache
        done = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], env=env, check=True,
                              capture_output=True, text=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def cold_build(df: float | None, harmonics: int, offsets: tuple,
               track: str = "wr.Track.paper()") -> dict:
    """The cold G^R of the track ``track`` (an expression) in a fresh process.

    ``df`` None: the step chosen by :func:`wheelrail.rail_greens_function`.  See
    :func:`fresh_process`.
    """
    return fresh_process(BUILD.format(speed=SPEED, offsets=offsets, df=df, harmonics=harmonics,
                                      track=track))


def offsets_of(n_wheelsets: int) -> tuple:
    a = AXLES[:n_wheelsets]
    return tuple(float(x) for x in np.unique(np.round(a[:, None] - a[None, :], 9)))


def main(quick: bool) -> None:
    with tempfile.TemporaryDirectory() as numba_cache:
        times = fresh_process(COMPILE, numba_cache)
    print("Numba compile time on an empty cache (wall, CPU):")
    for name, (wall, cpu) in times.items():
        print(f"  {name:<50s} {wall:6.2f} s {cpu:6.2f} s")

    track = wr.Track.paper()
    harmonics_and_evaluations(track, SPEED, [1.0, 2.0], (0.0,), 2)  # compiled code, this process
    freq = np.linspace(10.0, 4000.0, 8000)
    clock("stationary receptance, 8000 frequencies (transfer matrices)",
          lambda: wr.track_receptance(track, freq))
    df = 4.0 if quick else 0.5
    n = int(4000.0 / df) + 1
    q, ev = clock(f"Q_j at all {n} frequencies (df = {df} Hz: no coarse grids), 31 j, 3 offsets",
                  lambda: harmonics_and_evaluations(track, SPEED, 2 * np.pi * np.arange(n) * df,
                                                    (0.0, 2.5, -2.5), 15))
    print(f"  {ev.sum():.3g} integrand evaluations, {ev.mean():.0f} per frequency")

    # The decay criterion: wrap-around of each frequency window's time functions (with the
    # shear-wave step split off the coincident-point response, as the build does), relative to
    # the peak of the whole response, on each candidate grid.
    freq = np.arange(n) * df
    q[:, 15, 0] -= _step_spectrum(_shear_step(track), freq)
    edge = _edge_window(freq, 4000.0)
    peak = np.abs(_transform_to_time(q * edge[:, None, None])).max()
    steps = [k for k in (1, 2, 4, 8, 16, 32) if k * df <= 16.0]
    print("wrap-around of each window's share of Q_j (of the peak of G^R) on the grid df*2^k "
          "(build's tolerance 2e-6):")
    print("  window centre Hz " + "".join(f"{k * df:7.1f} Hz" for k in steps))
    windows = _bands(freq, 4000.0) * edge
    for centre, w in zip(np.linspace(0.0, 4000.0, len(windows)), windows, strict=True):
        levels = [_decay(_transform_to_time((q * w[:, None, None])[::k]))[0] / peak
                  for k in steps]
        print(f"  {centre:16.0f} " + "".join(f"{v:10.1e}" for v in levels))

    base = cold_build(df, 15, (0.0, 2.5, -2.5))
    print(f"G^R cold, 4 kHz, df = {df} Hz, j = -15..15, offsets 0 and +-2.5 m: wall "
          f"{base['wall']:.2f} s, CPU {base['cpu']:.2f} s (target < 3 s wall); "
          f"{base['evaluations']:.3g} evaluations, "
          f"{1e6 * base['cpu'] / base['evaluations']:.2f} CPU-us per evaluation; quadrature "
          f"steps per window (Hz): {' '.join(f'{x:g}' for x in base['band_df'])}")
    print(f"  peak memory {base['rss_mb']:.0f} MB: {base['imported_mb']:.0f} MB after `import "
          f"wheelrail`, {base['loaded_mb']:.0f} MB with the compiled kernels loaded, the build "
          f"{base['rss_mb'] - base['loaded_mb']:.0f} MB above that (table "
          f"{base['g_mb']:.0f} MB)")

    ballasted = cold_build(df, 15, (0.0, 2.5, -2.5), track="wr.Track.ballasted()")
    print(f"G^R cold, the same for Track.ballasted(): wall {ballasted['wall']:.2f} s, CPU "
          f"{ballasted['cpu']:.2f} s; {ballasted['evaluations']:.3g} evaluations; CPU "
          f"{ballasted['cpu'] / base['cpu']:.2f} x the "
          f"slab track's (target <= 1.5), evaluations "
          f"{ballasted['evaluations'] / base['evaluations']:.2f} x")

    point = cold_build(None, 15, (0.0, 2.5, -2.5), track=POINT_PAD)
    print(f"G^R cold, the same for the ballasted track on point pads, step chosen: wall "
          f"{point['wall']:.2f} s, CPU {point['cpu']:.2f} s; {point['evaluations']:.3g} "
          f"evaluations; CPU {point['cpu'] / base['cpu']:.2f} x the slab track's (target <= 1.5 "
          f"once the ringing is represented exactly); df_hz = {point['df']:g} Hz: "
          f"{point['resolution']}")

    print("scaling of the cold G^R (wall s, CPU s, evaluations, finest and coarsest "
          "quadrature step Hz):")
    rows = [(d, 15, (0.0, 2.5, -2.5)) for d in ((4.0, 8.0) if quick else (0.5, 1.0, 2.0, 4.0))]
    rows += [(df, j, (0.0, 2.5, -2.5)) for j in (5, 10)]
    rows += [(df, 15, offsets_of(k)) for k in ((1, 3) if quick else (1, 3, 8))]
    for d, j, offs in rows:
        r = cold_build(d, j, offs)
        print(f"  df {d:4.1f} Hz, J {j:2d}, {len(offs):2d} offsets (max {max(offs):4.1f} m): "
              f"{r['wall']:7.2f} {r['cpu']:7.2f} {r['evaluations']:10.3g} {min(r['band_df']):5.1f} "
              f"{max(r['band_df']):5.1f}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="df = 4 Hz instead of 0.5 Hz")
    main(parser.parse_args().quick)
