"""Track benchmarks: stationary receptance, moving-load harmonics Q_j, rail Green's function.

Run: ``python benchmarks/bench_track.py [--quick]``.  Prints the work size and wall time of each
stage; the Green's function is timed cold (no cache) and warm (from the cache), with the peak
resident memory of the process.
"""

from __future__ import annotations

import argparse
import os
import resource
import tempfile

import numpy as np
from _timing import clock

import wheelrail as wr
from wheelrail.track.moving import moving_harmonics


def main(quick: bool) -> None:
    track = wr.Track.paper()
    speed = 400 / 3.6
    f_max, df = (4000.0, 4.0) if quick else (4000.0, 0.5)
    freq = np.linspace(10.0, 4000.0, 8000)
    moving_harmonics(track, speed, [1.0, 2.0], (0.0,), 2)  # compile the kernel first
    clock("stationary receptance, 8000 frequencies (transfer matrices)",
           lambda: wr.track_receptance(track, freq))
    n = int(f_max / df) + 1
    clock(f"Q_j: {n} frequencies x 31 harmonics x 3 offsets (0, +-2.5 m)",
           lambda: moving_harmonics(track, speed, 2 * np.pi * np.arange(n) * df,
                                    (0.0, 2.5, -2.5), 15))
    with tempfile.TemporaryDirectory() as folder:
        os.environ["WHEELRAIL_CACHE_DIR"] = folder
        gf = clock(f"G^R cold: |f| <= {f_max:.0f} Hz, df = {df} Hz, j = -15..15, 3 offsets",
                    lambda: wr.rail_greens_function(track, speed, (0.0, 2.5, -2.5),
                                                    f_max_hz=f_max, df_hz=df))
        clock("G^R warm (from the cache)",
               lambda: wr.rail_greens_function(track, speed, (0.0, 2.5, -2.5),
                                               f_max_hz=f_max, df_hz=df))
    tau = np.arange(0.0, gf.tau_max, 6.25e-5)
    clock(f"G^R evaluation, {tau.size} delays x 3 offsets",
           lambda: [gf(x, 0.325, tau) for x in (0.0, 2.5, -2.5)])
    print(f"table: {gf.g.nbytes / 1e6:.0f} MB of harmonics in time, {gf.q.nbytes / 1e6:.0f} MB "
          f"of Q_j; non-causal leakage {np.round(gf.noncausal, 4)}")
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"peak resident memory {peak:.0f} MB")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="df = 4 Hz instead of 0.5 Hz")
    main(parser.parse_args().quick)
