"""Steady-state (Fourier-series) benchmarks: cold and warm cost per paper case, with work sizes.

Run: ``python benchmarks/bench_steady.py [--fe]``.  Cold: a fresh cache folder (the rail's Q_j at
the lines are computed); warm: the same case again (Q_j from the disk cache).  ``--fe`` uses the
paper's FE wheelset (its model is built first, outside the timings) instead of a rigid one.  On a
crowded machine OpenBLAS's threads can make each small dense solve hundreds of times slower;
``OPENBLAS_NUM_THREADS=1`` avoids that.
"""

from __future__ import annotations

import argparse
import os
import resource
import tempfile

from _timing import clock

import wheelrail as wr
from wheelrail.interaction.steady import solve_harmonics


def main(fe: bool) -> None:
    track = wr.Track.paper()
    L = track.sleeper_spacing
    speed = 400 / 3.6
    ws = wr.Wheelset.paper() if fe else wr.Wheelset.rigid(1105.2, 0.43)
    if fe:
        clock("FE wheelset model (built once, not part of the cases)", ws.natural_frequencies)
    polygon = wr.Polygonisation(order=20, amplitude=0.06e-3)
    # along the whole track: started far behind the run, no ramp, so it repeats over 101 bays
    corrugation = wr.HarmonicRoughness(amplitude=0.01e-3, wavelength=0.0505, start=-1e3, ramp=0.0)
    cases = {
        "parametric, 1 wheelset": [wr.Axle(ws)],
        "order-20 polygon 0.06 mm, 1 wheelset": [wr.Axle(ws, roughness=[polygon])],
        "order-20 polygon, 2 wheelsets 2.5 m apart": [wr.Axle(ws, 0.0, roughness=[polygon]),
                                                      wr.Axle(ws, -2.5, roughness=[polygon])],
        "corrugation 50.5 mm 0.01 mm (101 bays), 1 wheelset":
            [wr.Axle(ws, roughness=[corrugation])],
        "8 wheelsets (two coaches' bogies), order-20 polygons":
            [wr.Axle(ws, a, roughness=[polygon])
             for a in (0.0, -2.5, -17.5, -20.0, -25.0, -27.5, -42.5, -45.0)],
    }
    with tempfile.TemporaryDirectory() as folder:
        os.environ["WHEELRAIL_CACHE_DIR"] = folder
        wr.wheelset_greens_functions(ws, speed=speed)  # the wheel's modes, outside the timings
        for name, axles in cases.items():
            sc = wr.Scenario(track=track, speed=speed, distance=150 * L, wheelsets=axles,
                             contact="linear")
            print(name)
            clock("  steady_state cold", lambda sc=sc: wr.steady_state(sc))
            clock("  steady_state warm", lambda sc=sc: wr.steady_state(sc))
            harm = solve_harmonics(sc)
            n_lines = sum(len(o.omega) for o in harm.orbits)
            print(f"  {len(harm.orbits)} orbits, {n_lines} lines per wheelset, {len(sc.offsets)}"
                  f" offsets, {sc.n_steps + 1} output samples")
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"peak resident memory {peak:.0f} MB")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--fe", action="store_true", help="the paper's FE wheelset")
    main(parser.parse_args().fe)
