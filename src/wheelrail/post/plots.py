"""Figures of a run in the paper's style: the contact force against position, and its spectrum.

:func:`plot_force` draws each wheelset's contact force (kN) against its position along the track
(m) with the sleepers marked by squares on the curve, as the paper's Figs. 10-16 and 18 do;
:func:`plot_spectrum` draws force spectra in dB re 1 N against frequency (Hz), as Figs. 10, 11,
14-16 and 19, with the strongest lines labelled.  Both save a PNG and close their figure; the
caller chooses the matplotlib backend (the command line uses Agg).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from ..units import ms_to_kmh
from .figures import pyplot
from .spectrum import spectrum_db
from .summary import dominant_lines

_PANEL_HEIGHT_IN = 2.3
_WIDTH_IN = 7.5
_DPI = 150
# Bays in the close-up of the force: as many as the paper's Figs. 11, 14 and 16 show.
_CLOSE_UP_BAYS = 5


def plot_force(res: xr.Dataset, path, impact: bool = False) -> Path:
    """Contact force against position, one row per wheelset; saved as PNG.

    Each row shows the whole run on the left, as the range of the force within each sleeper bay
    (a curve over a hundred bays would be a solid band), and on the right the force itself over a
    few bays, with the sleepers marked by squares on the curve as in the paper: around the largest
    force for an ``impact`` (the bay before it and five after), else the last five bays of the
    run (the steady state a periodic excitation has reached).

    Parameters
    ----------
    res : xarray.Dataset
        A results dataset of :func:`wheelrail.simulate` (or :func:`wheelrail.steady_state`).
    path : str or Path
        The PNG to write.
    impact : bool
        Whether the close-up follows the largest force (an indentation, a wheel flat) or the end
        of the run.

    Returns
    -------
    Path
        ``path``.
    """
    plt = pyplot()
    count = res.sizes["wheelset"]
    fig, axes = plt.subplots(count, 2, figsize=(_WIDTH_IN * 1.4, 1.0 + _PANEL_HEIGHT_IN * count),
                             squeeze=False, gridspec_kw={"width_ratios": (3, 2)})
    sleepers = np.asarray(res["sleeper_position"], dtype=float)
    spacing = float(res.attrs["sleeper_spacing"])
    for k, (whole, close) in enumerate(axes):
        one = res.isel(wheelset=k)
        x = np.asarray(one["position"], dtype=float)
        force_kn = np.asarray(one["contact_force"], dtype=float) / 1e3
        lost = ~np.asarray(one["in_contact"], dtype=bool)
        static_kn = float(one["static_load"]) / 1e3
        if impact:
            first = np.floor(x[np.argmax(force_kn)] / spacing) - 1.0
        else:
            first = np.floor(x[-1] / spacing) - _CLOSE_UP_BAYS
        span = (max(x[0], first * spacing), min(x[-1], (first + _CLOSE_UP_BAYS + 1) * spacing))
        starts = np.r_[0, np.flatnonzero(np.diff(np.floor(x / spacing))) + 1]
        edges = np.r_[x[starts], x[-1]]
        whole.fill_between(edges, np.r_[np.minimum.reduceat(force_kn, starts), np.nan],
                           np.r_[np.maximum.reduceat(force_kn, starts), np.nan], step="post",
                           color="0.35", lw=0, label="range of the force in each bay")
        close.plot(x, force_kn, color="k", lw=0.8, label="contact force")
        for ax, (lo, hi) in ((whole, (x[0], x[-1])), (close, span)):
            ax.axhline(static_kn, color="tab:orange", lw=0.8, ls="--", label="static load")
            if lost.any():
                ax.plot(x[lost], np.zeros(lost.sum()), ls="none", marker="|", ms=6,
                        color="tab:red", label="loss of contact")
            ax.set_xlim(lo, hi)
            ax.grid(True, lw=0.3, alpha=0.5)
        inside = sleepers[(sleepers >= span[0]) & (sleepers <= span[1])]
        close.plot(inside, np.interp(inside, x, force_kn), ls="none", marker="s", ms=5,
                   mfc="none", mec="tab:blue", mew=1.0, label="sleeper position")
        whole.axvspan(*span, color="tab:blue", alpha=0.08, lw=0)
        whole.set_ylabel("force (kN)")
        whole.set_title(f"wheelset {k} (starts at {x[0]:g} m): whole run", fontsize=9,
                        loc="left")
        close.set_title("close-up (shaded on the left)", fontsize=9, loc="left")
    for ax in axes[-1]:
        ax.set_xlabel("position along the track, x (m)")
    legend: dict[str, object] = {}
    for ax in axes[0]:
        legend.update(zip(*reversed(ax.get_legend_handles_labels()), strict=True))
    fig.legend(list(legend.values()), list(legend), fontsize=7, loc="lower center", ncols=5,
               frameon=False)
    fig.suptitle(_title("Wheel-rail contact force", res), fontsize=10)
    return _save(fig, path, bottom=0.35 / (1.0 + _PANEL_HEIGHT_IN * count))


def plot_spectrum(spectra: list[xr.DataArray], res: xr.Dataset, path,
                  f_max_hz: float = 2500.0, labelled_lines: int = 5) -> Path:
    """Amplitude spectra of the dynamic force, dB re 1 N against frequency; saved as PNG.

    Parameters
    ----------
    spectra : list of xarray.DataArray
        One :func:`wheelrail.force_spectrum` per wheelset.
    res : xarray.Dataset
        The run the spectra come from (for the title).
    path : str or Path
        The PNG to write.
    f_max_hz : float
        Highest frequency drawn, Hz (the paper draws up to 2500 Hz).
    labelled_lines : int
        How many of the strongest lines of the first spectrum carry their frequency.

    Returns
    -------
    Path
        ``path``.
    """
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(_WIDTH_IN, 4.2))
    for k, spectrum in enumerate(spectra):
        level = spectrum_db(spectrum)
        band = level["freq_hz"] <= f_max_hz
        first, last = spectrum.attrs["sleepers"]
        ax.plot(level["freq_hz"][band], level[band], lw=0.7,
                label=f"wheelset {k}, sleepers {first}-{last}")
    for line in _spaced(dominant_lines(spectra[0].sel(freq_hz=slice(0.0, f_max_hz)),
                                       2 * labelled_lines), labelled_lines, 0.02 * f_max_hz):
        ax.annotate(f"{line['freq_hz']:.0f}", (line["freq_hz"], line["level_db"]),
                    textcoords="offset points", xytext=(0, 4), ha="center", fontsize=7)
    attrs = spectra[0].attrs
    window = {"none": "no window", "hann": "Hann window",
              "exponential": f"exponential window ({attrs.get('decay_db', 20):g} dB over"
                             f" {attrs.get('decay_time', 0.5):g} s)"}[attrs["window"]]
    ax.set_xlim(0.0, f_max_hz)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("force amplitude (dB re 1 N)")
    ax.grid(True, lw=0.3, alpha=0.5)
    ax.legend(fontsize=7, loc="upper right")
    ax.set_title(f"{window}, resolution {attrs['resolution_hz']:.3g} Hz", fontsize=9, loc="left")
    fig.suptitle(_title("Spectrum of the dynamic wheel-rail force", res), fontsize=10)
    return _save(fig, path)


def _spaced(lines: list[dict], count: int, gap_hz: float) -> list[dict]:
    """Keep the first ``count`` of ``lines`` at least ``gap_hz`` from every one kept before them."""
    kept: list[dict] = []
    for line in lines:
        if all(abs(line["freq_hz"] - other["freq_hz"]) >= gap_hz for other in kept):
            kept.append(line)
    return kept[:count]


def _title(what: str, res: xr.Dataset) -> str:
    speed_kmh = ms_to_kmh(res.attrs["speed"])
    rotating = "rotating" if int(res.attrs.get("rotating", 1)) else "not rotating"
    return f"{what}: c = {speed_kmh:.4g} km/h, wheelset {rotating}"


def _save(fig, path, bottom: float = 0.0) -> Path:
    """Lay out (leaving the fraction ``bottom`` of the height free), write the PNG, close."""
    path = Path(path)
    fig.tight_layout(rect=(0.0, bottom, 1.0, 1.0))
    fig.savefig(path, dpi=_DPI, format="png")
    fig.clear()
    pyplot().close(fig)
    return path
