"""Measurements on simulation results that the paper's findings are stated in.

They are spectra over the paper's spans, spectral lines, where in the bay the force peaks,
fluctuation ratios, contact loss and the secondary impacts of a bogie.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from ..post.spectrum import force_spectrum

#: the spans (sleepers, of each wheelset's own travel) of the paper's spectra
SPANS = {"parametric": (130, 150), "polygon": (75, 150), "corrugation": (120, 150),
         "impact": (75, 150)}


def case_spectrum(res: xr.Dataset, kind: str, wheelset: int = 0) -> xr.DataArray:
    """Compute the force spectrum (N) the paper draws for a case ``kind`` (a key of :data:`SPANS`).

    * ``"parametric"``: no window, no zero padding over whole bays (the bins fall on the lines
      ``k c/L``; the paper's Fig. 10b, ~9 Hz);
    * ``"polygon"``, ``"corrugation"``: Hann window, 1 Hz (Figs. 11b, 14b, 15b);
    * ``"impact"``: exponential window, 20 dB over 0.5 s, 2 Hz (Figs. 16b, 19).
    """
    if kind not in SPANS:
        raise ValueError(f"kind must be one of {list(SPANS)}, got {kind!r}")
    span = SPANS[kind]
    spacing = float(res.attrs["sleeper_spacing"])
    start = round(float(res.position.isel(wheelset=wheelset, time=0)) / spacing)
    span = (span[0] + start, span[1] + start)
    if kind == "parametric":
        probe = force_spectrum(res, wheelset, window="none", resolution_hz=1.0, sleepers=span)
        whole = 1.0 / (probe.attrs["span_samples"] * float(res.attrs["dt"]))
        return force_spectrum(res, wheelset, window="none", resolution_hz=whole, sleepers=span)
    if kind == "impact":
        return force_spectrum(res, wheelset, window="exponential", resolution_hz=2.0,
                              sleepers=span)
    return force_spectrum(res, wheelset, window="hann", resolution_hz=1.0, sleepers=span)


def peak_near(spec: xr.DataArray, f_hz: float, half_width: float = 8.0) -> tuple[float, float]:
    """Frequency (Hz) and amplitude (N) of the highest bin within ``f_hz +- half_width`` Hz."""
    band = spec.where((spec.freq_hz > f_hz - half_width) & (spec.freq_hz < f_hz + half_width),
                      drop=True)
    if band.size == 0:
        raise ValueError(f"no spectral bin within {half_width} Hz of {f_hz} Hz")
    i = int(np.argmax(band.values))
    return float(band.freq_hz[i]), float(band[i])


def line_contrast_db(spec: xr.DataArray, f_hz: float, half_width: float = 2.0,
                     side_hz: float = 8.0) -> float:
    """Measure how sharply the spectrum stands out at a line ``f_hz``, dB.

    The contrast is the largest deviation, within ``half_width`` Hz of the line, of the level
    from the mean level at ``f_hz +- side_hz``.  Positive
    for a peak; negative where the line is in antiphase with a broadband response and shows as a
    notch (as the sleeper lines often do in an impact's spectrum).
    """
    level = spec.copy(data=20.0 * np.log10(np.maximum(spec.values, 1e-12)))
    near = level.where(abs(level.freq_hz - f_hz) <= half_width, drop=True).values
    if near.size == 0:
        raise ValueError(f"no spectral bin within {half_width} Hz of {f_hz} Hz")
    sides = float(level.interp(freq_hz=[f_hz - side_hz, f_hz + side_hz]).mean())
    deviation = near - sides
    return float(deviation[np.argmax(np.abs(deviation))])


#: least prominence (dB above or below the local floor) of a spectral line that is "seen"
CLEAR_DB = 3.0


@dataclass(frozen=True)
class LineFeature:
    """What the spectrum does at a frequency the paper names.

    Attributes
    ----------
    freq_hz : float
        Where the feature is (the most prominent local maximum or minimum near the frequency
        asked for), Hz.
    prominence_db : float
        Its topographic prominence within the local window, dB: positive for a peak (how far it
        stands above the higher of the lowest levels either side), negative for a notch.
    kind : str
        ``"peak"`` or ``"notch"`` when ``|prominence_db| >= CLEAR_DB``, else ``"no clear line"``.
    """

    freq_hz: float
    prominence_db: float
    kind: str

    def describe(self) -> str:
        """Say it in words: ``"peak +5.2 dB at 170 Hz"``."""
        return f"{self.kind} {self.prominence_db:+.1f} dB at {self.freq_hz:.0f} Hz"


def line_feature(spec: xr.DataArray, f_hz: float, half_width: float = 4.0,
                 side_hz: float = 8.0, *, peaks_only: bool = False) -> LineFeature:
    """Find the spectrum's feature at ``f_hz``: a peak, a notch or neither.

    The candidates are the local maxima and minima of the level (dB) within ``half_width`` Hz of
    ``f_hz``; each one's prominence is measured against the spectrum within ``side_hz`` Hz of it
    (the local floor).  The most prominent candidate is returned; a flat spectrum gives a
    prominence of 0.
    """
    from scipy.signal import peak_prominences  # on first use: scipy.signal is slow to import

    freq = spec.freq_hz.values
    level = 20.0 * np.log10(np.maximum(spec.values, 1e-12))
    near = np.flatnonzero(np.abs(freq - f_hz) <= half_width)
    if near.size == 0:
        raise ValueError(f"no spectral bin within {half_width} Hz of {f_hz} Hz")
    step = float(np.median(np.diff(freq)))
    wlen = 2 * round(side_hz / step) + 1
    best = (float(freq[near[0]]), 0.0)
    for sign in (1.0,) if peaks_only else (1.0, -1.0):
        inner = near[(near > 0) & (near < len(level) - 1)]
        extrema = inner[(sign * level[inner] > sign * level[inner - 1])
                        & (sign * level[inner] > sign * level[inner + 1])]
        if extrema.size:
            prom = peak_prominences(sign * level, extrema, wlen=wlen)[0]
            i = int(np.argmax(prom))
            if prom[i] > abs(best[1]):
                best = (float(freq[extrema[i]]), float(sign * prom[i]))
    f, prom = best
    kind = "no clear line" if abs(prom) < CLEAR_DB else ("peak" if prom > 0 else "notch")
    return LineFeature(f, prom, kind)


def level_db(amplitude: float) -> float:
    """``20 log10(amplitude/1 N)``, floored at -240 dB."""
    return float(20.0 * np.log10(max(amplitude, 1e-12)))


def bay_phase(res: xr.Dataset, wheelset: int = 0) -> np.ndarray:
    """Position of the wheelset in its bay at each sample, 0..1 (0: above a sleeper)."""
    bays = (res.position.isel(wheelset=wheelset) / res.attrs["sleeper_spacing"]).values
    return np.mod(bays, 1.0)


def extremes_in_bay(res: xr.Dataset, sleepers: tuple[int, int],
                    wheelset: int = 0) -> tuple[float, float]:
    """Find where in the bay the force is largest and smallest over ``sleepers``.

    Returns the signed offset of the maximum from the nearest sleeper and the bay phase of the
    minimum, in bays.
    """
    bays = (res.position.isel(wheelset=wheelset) / res.attrs["sleeper_spacing"]).values
    keep = (bays >= sleepers[0]) & (bays < sleepers[1])
    phase = np.mod(bays[keep], 1.0)
    force = res.contact_force.isel(wheelset=wheelset).values[keep]
    top = float(phase[np.argmax(force)])
    return (top if top <= 0.5 else top - 1.0), float(phase[np.argmin(force)])


def fluctuation(res: xr.Dataset, sleepers: tuple[int, int], wheelset: int = 0) -> float:
    """Return the standard deviation of the contact force over ``sleepers``, N."""
    bays = (res.position.isel(wheelset=wheelset) / res.attrs["sleeper_spacing"]).values
    force = res.contact_force.isel(wheelset=wheelset).values
    return float(np.std(force[(bays >= sleepers[0]) & (bays < sleepers[1])]))


def contact_lost(res: xr.Dataset, wheelset: int = 0) -> bool:
    """Whether the wheelset ever loses contact."""
    return not bool(res.in_contact.isel(wheelset=wheelset).all())


def loss_length(res: xr.Dataset, wheelset: int = 0) -> float:
    """Distance travelled out of contact, m."""
    lost = ~res.in_contact.isel(wheelset=wheelset).values
    return float(lost.sum() * res.attrs["dt"] * res.attrs["speed"])


def secondary_impacts(res: xr.Dataset) -> tuple[float, float]:
    """Measure the secondary impacts of a two-wheelset run: (front, rear), N.

    Each is the largest rise of one wheelset's force, above its force one bay earlier (which
    removes the parametric variation), from 1 ms before to 5 ms after the other wheelset first
    loses contact.
    """
    if res.sizes["wheelset"] != 2:
        raise ValueError(f"secondary_impacts needs two wheelsets, got {res.sizes['wheelset']}")
    t = res.time.values
    hits = []
    for k in range(2):
        lost = ~res.in_contact.isel(wheelset=k).values
        if not lost.any():
            raise ValueError(f"wheelset {k} never loses contact: no impact to respond to")
        hits.append(t[np.argmax(lost)])
    period = round(float(res.attrs["sleeper_spacing"]) / float(res.attrs["speed"]) /
                   float(res.attrs["dt"]))
    rises = []
    for k, other in ((0, 1), (1, 0)):
        force = res.contact_force.isel(wheelset=k).values
        idx = np.flatnonzero((t > hits[other] - 1e-3) & (t < hits[other] + 5e-3))
        rises.append(float(np.max(force[idx] - force[idx - period])))
    return rises[0], rises[1]
