"""A run in numbers: the spectrum the paper would take of it, and the summary of its forces.

:func:`spectrum_settings` and :func:`spectrum_span` choose the window, resolution and sleeper span
of the force spectrum by the kind of irregularity (as the paper's figures do), :func:`spectra`
takes it for every wheelset, :func:`summary` collects the key numbers of a results dataset as
plain data and :func:`dominant_lines` finds the strongest lines of a spectrum.  Everything here
reads datasets; nothing runs a model.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ..excitation import Indentation, Smooth, WheelFlat
from ..units import ms_to_kmh
from .spectrum import force_spectrum, spectrum_db

if TYPE_CHECKING:
    import xarray as xr

    from ..scenario import Scenario

#: Spectral lines reported in the summary, per wheelset (the strongest first).
SUMMARY_LINES = 5
# A line must stand this far above the valleys either side of it (dB) to count as one, and lie
# above this frequency (Hz): below it the zero-padded main lobe of the mean is no line.
_LINE_PROMINENCE_DB = 3.0
_LINE_MIN_HZ = 5.0


def spectrum_settings(sc: Scenario) -> dict:
    """Return the window and resolution the paper uses for the kind of irregularity in ``sc``.

    Exponential window (20 dB over 0.5 s) at 2 Hz when a wheelset meets an impact (an indentation
    or a wheel flat, as the paper's Fig. 16); no window at 1 Hz for smooth wheels and rails (the
    periodic parametric response over whole bays, Fig. 10); a Hann window at 1 Hz otherwise
    (polygons, corrugation, roughness: Figs. 11, 14).

    Returns
    -------
    dict
        ``window`` and ``resolution_hz``, keyword arguments of :func:`wheelrail.force_spectrum`.
    """
    kinds = {type(item) for axle in sc.wheelsets for item in axle.roughness} - {Smooth}
    if kinds & {Indentation, WheelFlat}:
        return {"window": "exponential", "resolution_hz": 2.0}
    if not kinds:
        return {"window": "none", "resolution_hz": 1.0}
    return {"window": "hann", "resolution_hz": 1.0}


def spectrum_span(sc: Scenario, wheelset: int, resolution_hz: float) -> tuple[int, int]:
    """Sleepers ``(first, last)`` over which to take one wheelset's force spectrum.

    The span starts one bay before the first indentation when the scenario has one (so the
    exponential window begins before the impact), else it is the last fifth of the run (past the
    start-up ring-out and the switching on of a corrugation: sleepers 120 to 150 of the paper's
    150-bay runs, as its Figs. 14 and 15); it holds whole bays, at least two and at most
    ``1/resolution_hz`` long.
    """
    spacing = sc.track.sleeper_spacing
    start = sc.wheelsets[wheelset].position
    first = math.ceil(start / spacing - 1e-9)
    last = math.floor((start + sc.n_steps * sc.dt * sc.speed) / spacing + 1e-9)  # last sample
    if last - first < 2:
        raise ValueError(
            f"the run covers {max(last - first, 0)} whole sleeper bay(s) of wheelset {wheelset};"
            f" a force spectrum needs at least 2: use distance >= {3 * spacing:.4g} m"
        )
    longest = max(1, math.floor(sc.speed / (resolution_hz * spacing) * (1.0 - 1e-9)))
    dents = [item.start for axle in sc.wheelsets for item in axle.roughness
             if isinstance(item, Indentation) and first < item.start / spacing < last]
    if dents:
        begin = max(first, math.floor(min(dents) / spacing) - 1)
        return begin, min(last, begin + longest)
    return max(first, last - max(2, (last - first) // 5), last - longest), last


def spectra(sc: Scenario, res: xr.Dataset) -> list[xr.DataArray]:
    """Compute the force spectrum of every wheelset (:func:`spectrum_settings`, span above)."""
    settings = spectrum_settings(sc)
    return [
        force_spectrum(res, k, sleepers=spectrum_span(sc, k, settings["resolution_hz"]),
                       **settings)
        for k in range(len(sc.wheelsets))
    ]


def summary(res: xr.Dataset, spectra: list[xr.DataArray] | None) -> dict:
    """Collect the key numbers of a run, per wheelset, as plain data (JSON-able).

    Per wheelset: the peak and the minimum contact force (N) and where they occur (m along the
    track), how far the wheel ran without contact (m: samples out of contact times ``speed*dt``)
    and where it first lost contact (m, ``None`` if it never did), and the strongest lines of the
    force spectrum (Hz, N and dB re 1 N; the span and window of the spectrum with them).
    ``spectra=None`` (a run too short for one): ``spectrum`` is ``None``, no ``spectral_lines``.
    """
    step = float(res.attrs["speed"]) * float(res.attrs["dt"])
    wheelsets = []
    for k in range(res.sizes["wheelset"]):
        spectrum = None if spectra is None else spectra[k]
        one = res.isel(wheelset=k)
        force = np.asarray(one["contact_force"], dtype=float)
        position = np.asarray(one["position"], dtype=float)
        lost = ~np.asarray(one["in_contact"], dtype=bool)
        wheelsets.append({
            "wheelset": k,
            "static_load_n": float(one["static_load"]),
            "peak_force_n": float(force.max()),
            "peak_force_position_m": float(position[force.argmax()]),
            "min_force_n": float(force.min()),
            "min_force_position_m": float(position[force.argmin()]),
            "contact_loss_m": float(lost.sum() * step),
            "first_contact_loss_position_m": float(position[lost.argmax()]) if lost.any() else None,
            "spectrum": None if spectrum is None else {
                "window": spectrum.attrs["window"],
                "resolution_hz": float(spectrum.attrs["resolution_hz"]),
                "sleepers": [int(s) for s in spectrum.attrs["sleepers"]],
            },
            "spectral_lines": [] if spectrum is None else dominant_lines(spectrum),
        })
    return {
        "wheelrail_version": res.attrs["wheelrail_version"],
        "speed_m_s": float(res.attrs["speed"]),
        "speed_kmh": ms_to_kmh(res.attrs["speed"]),
        "duration_s": float(res["time"][-1]),
        "wheelsets": wheelsets,
    }


def dominant_lines(spectrum: xr.DataArray, count: int = SUMMARY_LINES) -> list[dict]:
    """Find the ``count`` strongest local maxima of an amplitude spectrum (N), strongest first.

    A maximum counts if it stands at least 3 dB above the lower of the two valleys that separate
    it from higher ground, and lies above 5 Hz.
    """
    from scipy.signal import find_peaks  # on first use: scipy.signal is slow to import

    freq = np.asarray(spectrum["freq_hz"], dtype=float)
    level = np.asarray(spectrum_db(spectrum), dtype=float)
    level = np.where(np.isfinite(level), level, np.min(level[np.isfinite(level)], initial=0.0))
    peaks, _ = find_peaks(level, prominence=_LINE_PROMINENCE_DB)
    peaks = peaks[freq[peaks] > _LINE_MIN_HZ]
    strongest = peaks[np.argsort(level[peaks])[::-1][:count]]
    amplitude = np.asarray(spectrum, dtype=float)
    return [
        {"freq_hz": round(float(freq[i]), 3), "amplitude_n": float(amplitude[i]),
         "level_db": round(float(level[i]), 2)}
        for i in strongest
    ]
