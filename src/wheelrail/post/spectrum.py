"""Amplitude spectra of the dynamic wheel-rail force (paper Section 4, Figs. 10, 11, 14, 16).

The paper shows the force over a span of sleeper bays as a single-sided amplitude spectrum: with
no window for the periodic parametric response (Fig. 10), a Hann window at 1 Hz for polygonal
wheels and corrugation (Figs. 11, 14), and an exponential window of 20 dB total decay over 0.5 s
at 2 Hz for the impact at an indentation (Fig. 16). :func:`force_spectrum` computes any of them
from a results dataset of :func:`wheelrail.simulate` or :func:`wheelrail.steady_state`.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from .._validate import instance, positive

if TYPE_CHECKING:
    import xarray as xr

WINDOWS = ("none", "hann", "exponential")
# Sample positions are a_k + c*t_n in floating point: a sample meant to sit on a sleeper may miss
# it by rounding; this much of a bay (far below one time step at any speed) counts as on it.
_ON_SLEEPER = 1e-9
#: Longest zero-padded FFT :func:`force_spectrum` computes (2**25 points: 0.27 GB of signal and
#: as much of spectrum), so that a very fine ``resolution_hz`` is refused rather than exhausting
#: memory; 1 Hz at the finest time step a run may have needs far fewer.
MAX_FFT_POINTS = 2**25


def force_spectrum(
    res: xr.Dataset,
    wheelset: int = 0,
    *,
    window: str = "none",
    resolution_hz: float = 1.0,
    sleepers: tuple[int, int] = (120, 150),
    decay_db: float = 20.0,
    decay_time: float = 0.5,
) -> xr.DataArray:
    """Single-sided amplitude spectrum of the dynamic force of one wheelset over a sleeper span.

    The signal is the dynamic force ``f_k(t) = F_k(t) - P_k0`` (N) at the samples where the
    wheelset is at or past sleeper ``sleepers[0]`` and before sleeper ``sleepers[1]`` (sleeper
    ``n`` at ``x = n*L``). It is multiplied by the window, zero padded to
    ``nfft = round(fs/resolution_hz)`` samples (``fs = 1/dt``) and transformed; the amplitude at
    ``f > 0`` is ``2*|X(f)|/sum(w)`` (``|X(0)|/sum(w)`` at 0 Hz and at the Nyquist frequency).
    Dividing by the window's sum corrects its coherent gain, so a sinusoid ``A cos(2 pi f0 t)``
    that lasts through the span shows a peak of height ``A`` at ``f0`` with every window (exactly
    so when ``f0`` is on the frequency grid).

    Windows, with ``t`` the time from the start of the span:

    * ``"none"``: rectangular, for periodic signals over whole periods (the parametric case over
      whole bays);
    * ``"hann"``: ``w = (1 - cos(2 pi n/N))/2`` (the periodic Hann window over the ``N`` samples),
      for steady signals with lines between the grid frequencies;
    * ``"exponential"``: ``w = 10^(-(decay_db/20) * t/decay_time)``, which falls by
      ``decay_db`` in ``decay_time`` (the paper: 20 dB over 0.5 s), for transients that do not die
      out within the span. Its amplitudes are normalised like the others (by ``sum(w)``), which
      makes a steady sinusoid read true; a decaying response reads lower than that, by an amount
      that depends on where in the span it happens.

    Parameters
    ----------
    res : xarray.Dataset
        Results of a simulation (variables ``contact_force`` and ``static_load``, coordinates
        ``time`` and ``position``, attribute ``sleeper_spacing``).
    wheelset : int
        Which wheelset (the index along ``res.wheelset``).
    window : {"none", "hann", "exponential"}
        See above.
    resolution_hz : float
        Frequency spacing of the spectrum, Hz, reached by zero padding. It must be no coarser than
        ``1/T`` of the span (a coarser grid would need the signal shortened, not padded: choose a
        shorter span instead). The spacing actually used, ``fs/nfft``, is in the attributes.
    sleepers : (int, int)
        The span, from sleeper ``sleepers[0]`` to sleeper ``sleepers[1]``, within the run.
    decay_db, decay_time : float
        Total decay (dB, > 0) over ``decay_time`` (s, > 0) of the exponential window.

    Returns
    -------
    xarray.DataArray
        Amplitude, N, along dimension ``freq_hz`` (Hz); attributes ``units``, ``long_name``,
        ``window``, ``resolution_hz`` (used), ``requested_resolution_hz``, ``sleepers``,
        ``span_start_s``, ``span_end_s`` (time of the first and last sample used),
        ``span_samples``, ``wheelset`` and, for the exponential window, ``decay_db`` and
        ``decay_time``. :func:`spectrum_db` gives the levels in dB re 1 N.

    Raises
    ------
    TypeError
        ``res`` is not an xarray Dataset.
    ValueError
        An unknown window, wheelset or sleeper span, a span outside the run ("the run covers
        sleepers a..b"), a resolution coarser than the span gives or finer than
        :data:`MAX_FFT_POINTS` allow, or a dataset without the variables above.
    """
    import xarray as xr

    instance("res", res, xr.Dataset, "the result of wr.simulate(...)")
    if window not in WINDOWS:
        raise ValueError(f"window must be one of {list(WINDOWS)}, got {window!r}")
    resolution = positive("resolution_hz", resolution_hz, "Hz")
    first, last = _span(sleepers)
    force, position, time, spacing = _wheelset_signals(res, wheelset)
    dt = _time_step(time)

    covered = (
        math.ceil(position.min() / spacing - _ON_SLEEPER),
        math.floor(position.max() / spacing + _ON_SLEEPER),
    )
    if first < covered[0] or last > covered[1]:
        raise ValueError(
            f"sleepers={tuple(sleepers)} is outside the run: the run covers sleepers"
            f" {covered[0]}..{covered[1]} for wheelset {wheelset}; choose a span within them (or"
            " simulate a longer distance)"
        )
    bays = position / spacing
    inside = (bays >= first - _ON_SLEEPER) & (bays < last - _ON_SLEEPER)
    samples = int(inside.sum())
    if samples < 2:
        raise ValueError(
            f"sleepers={tuple(sleepers)} holds {samples} time samples of wheelset {wheelset}:"
            " choose a longer span or a smaller time step"
        )
    nfft = max(1, round(1.0 / (dt * resolution)))
    if nfft > MAX_FFT_POINTS:
        raise ValueError(
            f"resolution_hz={resolution_hz} needs an FFT of {nfft:.4g} points at dt = {dt:.4g} s,"
            f" more than the limit of {MAX_FFT_POINTS} (wheelrail.post.spectrum.MAX_FFT_POINTS);"
            f" ask for a resolution of at least {1.0 / (dt * MAX_FFT_POINTS):.4g} Hz"
        )
    if nfft < samples:
        raise ValueError(
            f"resolution_hz={resolution_hz} is coarser than the span gives: sleepers"
            f" {first}..{last} last {samples * dt:.4g} s, so the spacing can be at most"
            f" 1/T = {1.0 / (samples * dt):.4g} Hz (zero padding refines a spectrum, it cannot"
            " coarsen it); ask for a finer resolution or a shorter span"
        )

    signal = force[inside]
    weights = _window(window, samples, dt, decay_db, decay_time)
    amplitude = np.abs(np.fft.rfft(signal * weights, nfft)) * (2.0 / weights.sum())
    amplitude[0] *= 0.5
    if nfft % 2 == 0:
        amplitude[-1] *= 0.5
    span_time = time[inside]
    attrs = {
        "units": "N",
        "long_name": "single-sided amplitude spectrum of the dynamic wheel-rail force",
        "window": window,
        "resolution_hz": 1.0 / (nfft * dt),
        "requested_resolution_hz": resolution,
        "sleepers": [first, last],
        "span_start_s": float(span_time[0]),
        "span_end_s": float(span_time[-1]),
        "span_samples": samples,
        "wheelset": int(wheelset),
    }
    if window == "exponential":
        attrs.update(decay_db=float(decay_db), decay_time=float(decay_time))
    freq = xr.Variable("freq_hz", np.fft.rfftfreq(nfft, dt), {"units": "Hz"})
    return xr.DataArray(
        amplitude, dims="freq_hz", coords={"freq_hz": freq}, name="force_amplitude", attrs=attrs
    )


def spectrum_db(spectrum: xr.DataArray, reference: float = 1.0) -> xr.DataArray:
    """Levels ``20*log10(amplitude/reference)`` of an amplitude spectrum, dB re ``reference``.

    ``reference`` is in the spectrum's units (1 N for :func:`force_spectrum`). A zero amplitude
    gives ``-inf`` dB.
    """
    ref = positive("reference", reference, spectrum.attrs.get("units", ""))
    with np.errstate(divide="ignore"):
        levels = spectrum.copy(data=20.0 * np.log10(spectrum.values / ref))
    units = spectrum.attrs.get("units", "")
    levels.attrs = {
        **spectrum.attrs,
        "units": f"dB re {ref:g} {units}".rstrip(),
        "long_name": f"level of the {spectrum.attrs.get('long_name', 'spectrum')}",
    }
    return levels.rename(f"{spectrum.name}_db" if spectrum.name else None)


def _span(sleepers) -> tuple[int, int]:
    try:
        first, last = sleepers
    except (TypeError, ValueError):
        raise ValueError(
            f"sleepers must be two sleeper numbers (first, last), got {sleepers!r}"
        ) from None
    numbers = []
    for value in (first, last):
        if isinstance(value, bool) or not float(value).is_integer():
            raise ValueError(f"sleepers must be whole sleeper numbers, got {sleepers!r}")
        numbers.append(int(value))
    if numbers[1] <= numbers[0]:
        raise ValueError(
            f"sleepers must be (first, last) with last > first, got {tuple(sleepers)!r}"
        )
    return numbers[0], numbers[1]


def _wheelset_signals(res: xr.Dataset, wheelset: int):
    """Dynamic force (N), position (m), time (s) of one wheelset, and the sleeper spacing (m)."""
    missing = [
        name
        for name in ("contact_force", "static_load", "position", "time")
        if name not in res.variables
    ]
    if missing or "sleeper_spacing" not in res.attrs:
        raise ValueError(
            "res must be a results dataset of wheelrail.simulate or wheelrail.steady_state;"
            f" missing {missing + ([] if 'sleeper_spacing' in res.attrs else ['sleeper_spacing'])}"
        )
    count = res.sizes["wheelset"]
    if (
        isinstance(wheelset, bool)
        or not float(wheelset).is_integer()
        or not (0 <= wheelset < count)
    ):
        raise ValueError(f"wheelset must be an index 0..{count - 1}, got {wheelset!r}")
    one = res.isel(wheelset=int(wheelset))
    force = np.asarray(one["contact_force"] - one["static_load"], dtype=float)
    position = np.asarray(one["position"], dtype=float)
    time = np.asarray(res["time"], dtype=float)
    if not (np.all(np.isfinite(force)) and np.all(np.isfinite(position))):
        raise ValueError(
            f"res holds non-finite contact forces or positions for wheelset {wheelset}"
        )
    spacing = positive("res.attrs['sleeper_spacing']", res.attrs["sleeper_spacing"], "m")
    return force, position, time, spacing


def _time_step(time: np.ndarray) -> float:
    if time.size < 2:
        raise ValueError("res must hold at least two time samples")
    steps = np.diff(time)
    dt = float(steps.mean())
    if not np.allclose(steps, dt, rtol=1e-6, atol=0.0) or dt <= 0.0:
        raise ValueError("res.time must be uniformly spaced and increasing (one time step dt)")
    return dt


def _window(window: str, samples: int, dt: float, decay_db: float, decay_time: float):
    if window == "none":
        return np.ones(samples)
    if window == "hann":
        return 0.5 * (1.0 - np.cos(2.0 * np.pi * np.arange(samples) / samples))
    decay = positive("decay_db", decay_db, "dB")
    duration = positive("decay_time", decay_time, "s")
    return 10.0 ** (-(decay / 20.0) * (dt * np.arange(samples)) / duration)
