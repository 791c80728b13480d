"""The paper's receptance and Green's-function figures (Figs. 4, 6, 7), computed and drawn.

Each ``figure_*`` function computes what it draws from the models (cached where the models
cache), saves a PNG and returns the key numbers it shows, so the command line and the examples
print and record the same values the figures carry.  The load position is mid-span of the
track drawn.

matplotlib (the ``plot`` extra) is imported on the first drawing, and this module leaves the
backend alone: a notebook keeps its own, a script or the command line chooses one.
"""

from __future__ import annotations

from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING

import numpy as np

from ..track.api import rail_greens_function, track_receptance
from ..track.greens import RailGreensFunction
from ..track.params import Track
from ..units import kmh_to_ms, ms_to_kmh

if TYPE_CHECKING:
    from ..wheelset import Wheelset

#: The offsets x' (m) that Figs. 6 and 7 draw: a rail Green's function for
#: :func:`figures_from_greens` must hold them.
FIGURE_OFFSETS = (0.0, 5.0)


def pyplot() -> ModuleType:
    """``matplotlib.pyplot``, imported on first use.

    Raises
    ------
    ImportError
        If matplotlib is not installed, saying which extra provides it.
    """
    try:
        import matplotlib.pyplot as plt
    except ImportError as err:
        raise ImportError(
            "drawing wheelrail's figures needs matplotlib: pip install 'wheelrail[plot]'"
        ) from err
    return plt


def local_peaks(freq: np.ndarray, mag: np.ndarray, lo: float, hi: float,
                count: int = 2) -> list[float]:
    """Return the ``count`` highest local maxima of ``mag`` with ``lo < freq < hi``.

    They are given by frequency (Hz, to 0.1 Hz).
    """
    band = (freq > lo) & (freq < hi)
    f, m = freq[band], mag[band]
    idx = np.flatnonzero((m[1:-1] > m[:-2]) & (m[1:-1] >= m[2:])) + 1
    best = idx[np.argsort(m[idx])[::-1][:count]]
    return sorted(round(float(f[i]), 1) for i in best)


def sharp_features(freq: np.ndarray, mag: np.ndarray, lo: float, hi: float, count: int = 2,
                   separation: float = 40.0) -> list[float]:
    """Return the frequencies of the ``count`` sharpest peaks or dips of ``mag`` in ``(lo, hi)``.

    They are the largest curvatures of ``log(mag)``, at least ``separation`` Hz apart.
    """
    curv = np.zeros_like(mag)
    curv[1:-1] = np.abs(np.diff(np.log(mag), 2))
    band = np.flatnonzero((freq > lo) & (freq < hi))
    picked: list[float] = []
    for i in band[np.argsort(curv[band])[::-1]]:
        if all(abs(freq[i] - f) >= separation for f in picked):
            picked.append(round(float(freq[i]), 1))
        if len(picked) == count:
            break
    return sorted(picked)


def figure_4(gf: RailGreensFunction, path: Path, wheelset: Wheelset | None = None) -> dict:
    """Draw Fig. 4: the rail receptance at mid-span, stationary and moving, and the wheel's.

    The moving one is the receptance the Green's function ``gf`` was built from; the wheel's is
    drawn if given.
    """
    from ..wheelset import wheelset_receptance

    plt = pyplot()
    track, speed = gf.track, gf.speed
    mid_span = 0.5 * track.sleeper_spacing
    keep = gf.freq_hz >= 10.0
    freq = gf.freq_hz[keep]
    rail_still = np.abs(track_receptance(track, freq, load_position=mid_span))
    rail_moving = np.abs(gf.receptance(0.0, mid_span))[keep]
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.loglog(freq, rail_still, "k-", label="rail, stationary load")
    ax.loglog(freq, rail_moving, "k--", label=f"rail, load at {ms_to_kmh(speed):.0f} km/h")
    out: dict[str, list[float] | float | None] = {
        "rail_on_pad_peak_hz": local_peaks(freq, rail_still, 100, 400, 1),
        "pinned_pinned_peak_hz": local_peaks(freq, rail_still, 700, 1200, 1),
        "rail_on_pad_peak_moving_hz": local_peaks(freq, rail_moving, 100, 400, 1),
        "pinned_pinned_split_moving_hz": local_peaks(freq, rail_moving, 750, 1150, 2),
    }
    if wheelset is not None:
        still = np.abs(wheelset_receptance(wheelset, freq, speed=0.0))
        moving = np.abs(wheelset_receptance(wheelset, freq, speed=speed))
        ax.loglog(freq, still, "b-", lw=0.8, label="wheel, not rotating")
        ax.loglog(freq, moving, "r-", lw=0.8,
                  label=f"wheel, rotating at {ms_to_kmh(speed):.0f} km/h")
        crossing = np.flatnonzero(np.diff(np.sign(moving - rail_still)))
        out["p2_crossing_hz"] = round(float(freq[crossing[0]]), 1) if len(crossing) else None
    contact_compliance = 6.58e-10  # m/N, the linearised Hertz spring's receptance in Fig. 4
    ax.axhline(contact_compliance, color="0.5", ls=":", label="linearised contact spring")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("receptance magnitude (m/N)")
    ax.set_title("Fig. 4: vertical receptance of the rail at mid-span and of the wheel")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return out


def figure_greens(gf: RailGreensFunction, offset: float, path: Path, title: str) -> dict:
    """Figs. 6/7: ``G^R(x', p = mid-span, tau)`` over 0-20 ms and its spectrum at 2 Hz."""
    plt = pyplot()
    mid_span = 0.5 * gf.track.sleeper_spacing
    tau = np.arange(0.0, 0.02, 1 / 32000)
    g = gf(offset, mid_span, tau)
    # 0.5 s of the response: its discrete transform falls on a 2 Hz grid (Figs. 6b, 7b)
    n_long = int(round(min(0.5, gf.tau_max) / gf.tau_step))
    g_long = gf(offset, mid_span, np.arange(n_long) * gf.tau_step)
    spectrum = np.abs(np.fft.rfft(g_long)) * gf.tau_step
    all_freq = np.fft.rfftfreq(n_long, gf.tau_step)
    band = (all_freq > 0) & (all_freq < gf.f_max_hz)
    freq, spec = all_freq[band], spectrum[band]
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 7))
    a.plot(tau * 1e3, g * 1e6, "k-")
    a.set_xlabel("tau (ms)")
    a.set_ylabel("G^R (um/(N s))")
    a.set_title(title)
    a.grid(alpha=0.3)
    b.semilogy(freq, spec, "k-")
    b.set_xlabel("frequency (Hz)")
    b.set_ylabel("|spectrum| (m/N)")
    b.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return {
        "peak": float(np.abs(g).max()),
        "peak_tau_s": round(float(tau[np.argmax(np.abs(g))]), 6),
        "noncausal_fraction": float(gf.noncausal[gf.offset_index(offset)]),
        "spectrum_features_hz": {
            "rail_on_pad_peak": local_peaks(freq, spec, 100, 400, 1),
            "first_pinned_pinned": sharp_features(freq, spec, 750, 1150, 2),
            "second_pinned_pinned": sharp_features(freq, spec, 2200, 3000, 2),
        },
    }


def track_figures(out: Path, speed: float = kmh_to_ms(400.0), *, df_hz: float = 0.5,
                  wheelset: Wheelset | None = None,
                  track: Track | None = None) -> dict:
    """Draw Figs. 4, 6 and 7 into ``out``; return their key numbers.

    They are for ``track`` (default: the paper's) at ``speed`` (m/s), with the rail Green's
    function at frequency step ``df_hz`` (Hz).
    """
    track = track or Track.paper()
    gf = rail_greens_function(track, speed=speed, offsets=FIGURE_OFFSETS, df_hz=df_hz)
    return figures_from_greens(gf, out, wheelset)


def figures_from_greens(gf: RailGreensFunction, out: Path,
                        wheelset: Wheelset | None = None) -> dict:
    """Draw Figs. 4, 6 and 7 into ``out`` from a computed rail Green's function ``gf``.

    ``gf`` holds :data:`FIGURE_OFFSETS`; a wheelset is optional.  Returns the figures' key
    numbers.
    """
    out.mkdir(parents=True, exist_ok=True)
    p = 0.5 * gf.track.sleeper_spacing
    return {
        "fig4": figure_4(gf, out / "fig4_receptances.png", wheelset),
        "fig6": figure_greens(gf, 0.0, out / "fig6_rail_greens_x0.png",
                              f"Fig. 6: G^R, x' = 0, p = {p:g} m"),
        "fig7": figure_greens(gf, 5.0, out / "fig7_rail_greens_x5.png",
                              f"Fig. 7: G^R, x' = 5 m, p = {p:g} m"),
    }
