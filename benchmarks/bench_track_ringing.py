"""What rings in the rail's Green's function of a lightly damped track: poles or branch points?

On the ballasted track on point pads (``bench_track.POINT_PAD``) at 400 km/h the harmonics
``Q_j(0, f)`` peak sharply at the pinned-pinned frequency Doppler-shifted by ``-+c/(2L)`` (the
standing wave at the edge of the Brillouin zone, ``kappa = -+pi/L``), and ``G^R`` rings there for
seconds.  This fits each peak of ``Q_j`` over +-1 Hz with a smooth background plus either a
simple pole ``a/(s - s0)`` (whose time function is a damped exponential, convolved recursively
like the wheel's modes) or a square-root branch point ``a/sqrt(s - s0)`` (whose time function is
``a exp(s0 tau)/sqrt(pi tau)``), ``s = 2 pi i f``, and prints the residual of each fit relative
to the peak, with the fitted frequency and decay rate.

Run: ``python benchmarks/bench_track_ringing.py``.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy.optimize import least_squares

import wheelrail as wr
from wheelrail.track.moving import harmonics_and_evaluations

SPEED = 400 / 3.6
TRACK = dataclasses.replace(wr.Track.ballasted(), pad=wr.Pad(stiffness=3.5e8, damping=3e4,
                                                             length=0.15, springs=1))


def fit(freq: np.ndarray, q: np.ndarray, kind: str) -> tuple[float, float, float]:
    """Best ``(f0 Hz, decay 1/s, residual of the peak)`` of the model ``kind`` to ``q(freq)``."""
    s = 2j * np.pi * freq

    def model(p):
        s0 = 2j * np.pi * p[0] - p[1]
        singular = 1.0 / (s - s0) if kind == "pole" else 1.0 / np.sqrt(s - s0)
        basis = np.stack([singular, np.ones_like(s), s - s.mean()], axis=1)
        coef = np.linalg.lstsq(basis, q, rcond=None)[0]
        return basis @ coef

    def residual(p):
        r = (model(p) - q) / np.abs(q).max()
        return np.concatenate([r.real, r.imag])

    start = [freq[np.argmax(np.abs(q))], 2.0]
    best = least_squares(residual, start, bounds=([freq[0], 1e-3], [freq[-1], 100.0])).x
    return best[0], best[1], float(np.abs(residual(best)).max())


def main() -> None:
    spacing = TRACK.sleeper_spacing
    coarse = np.arange(800.0, 1300.0, 0.5)
    q = harmonics_and_evaluations(TRACK, SPEED, 2 * np.pi * coarse, (0.0,), 2)[0][:, :, 0]
    print(f"point-pad ballasted track at {SPEED * 3.6:.0f} km/h; c/(2L) = "
          f"{SPEED / (2 * spacing):.1f} Hz")
    # the peaks of j = -1 and +1; j = 0 has both
    below, above = (coarse[np.argmax(np.abs(q[:, 2 + j]))] for j in (-1, 1))
    print(f"peaks of Q_-1 and Q_1 at {below:.1f} and {above:.1f} Hz: a pinned-pinned frequency of "
          f"{0.5 * (below + above):.1f} Hz shifted by -+{0.5 * (above - below):.1f} Hz")
    print("   j   peak Hz   pole: f0, decay, residual    square root: f0, decay, residual")
    for j, peak in ((-1, below), (0, below), (0, above), (1, above)):
        fine = np.arange(peak - 1.0, peak + 1.0, 0.005)
        qf = harmonics_and_evaluations(TRACK, SPEED, 2 * np.pi * fine, (0.0,), 2)[0][:, 2 + j, 0]
        pole = fit(fine, qf, "pole")
        root = fit(fine, qf, "sqrt")
        print(f"  {j:2d} {peak:9.2f}   {pole[0]:8.3f} {pole[1]:6.3f} {pole[2]:9.2e}    "
              f"{root[0]:8.3f} {root[1]:6.3f} {root[2]:9.2e}")

if __name__ == "__main__":
    main()
