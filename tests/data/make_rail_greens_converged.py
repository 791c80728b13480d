"""Write ``rail_greens_converged.npz``: the paper-resolution ``G^R`` with a converged quadrature.

The reference against which ``tests/test_track_greens.py`` measures the error of the default
build: every 0.5 Hz frequency computed directly (no coarse grids, no zero padding) with the
wavenumber quadrature converged far beyond its default (``rtol = 1e-7`` on 0.5 rad/m initial
panels, the plain Gauss-Kronrod rule without Filon weights, so that the reference does not share
them with the build it checks: its own error is about 4e-9 of the driving-point peak against
``rtol = 1e-9`` on 0.25 rad/m), then transformed to time exactly as the build does.  Same
layout as ``rail_greens_before_issue10.npz``.  Run from this folder:
``python make_rail_greens_converged.py`` (about 80 s on 2 cores).
"""

from pathlib import Path

import numpy as np

import wheelrail as wr
from wheelrail.track.greens import RailGreensFunction, _shear_step, _time_table
from wheelrail.track.moving import Quadrature, harmonics_and_evaluations

TRACK = wr.Track.paper()
SPEED = 400 / 3.6
OFFSETS = (0.0, 2.5, -2.5)
LOAD_POSITIONS = (0.0, 0.1, 0.2, 0.325, 0.5)
F_MAX, DF, HARMONICS, OVERSAMPLE, TAPER = 4000.0, 0.5, 15, 4, 0.05
QUADRATURE = Quadrature(rtol=1e-7, panel_width=0.5, max_bisections=50000, filon_from=np.inf)


def main() -> None:
    freq = np.arange(int(F_MAX / DF) + 1) * DF
    q, evaluations = harmonics_and_evaluations(TRACK, SPEED, 2 * np.pi * freq, OFFSETS,
                                               HARMONICS, QUADRATURE)
    step = _shear_step(TRACK)
    g, noncausal = _time_table(q, F_MAX, DF, TAPER, OVERSAMPLE, TRACK.sleeper_spacing, step,
                               [0], HARMONICS)
    gf = RailGreensFunction(track=TRACK, speed=SPEED, offsets=OFFSETS, f_max_hz=F_MAX,
                            df_hz=DF, harmonics=HARMONICS,
                            tau_step=1.0 / (2.0 * F_MAX * OVERSAMPLE), g=g, q=q,
                            noncausal=noncausal, evaluations=int(evaluations.sum()),
                            band_df_hz=(DF,))
    reference = np.load(Path(__file__).parent / "rail_greens_before_issue10.npz")
    tau_index = reference["tau_index"]  # the same delays and frequencies as the older table
    freq_index = reference["freq_index"]
    tau = tau_index * gf.tau_step
    greens = np.array([[gf(x, p, tau) for p in LOAD_POSITIONS] for x in OFFSETS])
    np.savez_compressed(
        Path(__file__).parent / "rail_greens_converged.npz",
        offsets=np.array(OFFSETS), load_positions=np.array(LOAD_POSITIONS), tau_index=tau_index,
        greens=greens, greens_peak=np.abs(greens).max(axis=(1, 2)), freq_index=freq_index,
        q=q[freq_index], driving_point_peak=np.abs(q[:, HARMONICS, 0]).max(),
        noncausal=noncausal, evaluations=evaluations.sum(),
    )
    print(f"{evaluations.sum():.3g} evaluations; written rail_greens_converged.npz")


if __name__ == "__main__":
    main()
