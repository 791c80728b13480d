"""Experimental modal analysis of a driving-point receptance (paper Section 2.2.1, Eq. 5; Fig. 8).

The paper identifies the resonance frequencies and damping ratios of the elastic receptance with
a commercial tool (PolyMAX) and then the participation factors from Eq. (5).  This module does the
same with open tools, band by band:

1. peaks of ``|dQ_2/df|`` (or of ``|Q_2|`` for noisy data) are grouped into frequency bands
   (close peaks share a band);
2. in each band (shifted down in frequency so that LSCF's unit-circle mapping stays well
   conditioned) sdypy-EMA's LSCF estimator gives poles for increasing model order, and
   ``select_closest_poles`` picks the stable pole nearest to each peak;
3. LSCF gets lightly damped modes (``zeta ~ 0.001``, peaks narrower than the 0.5 Hz grid) only
   to about 1-10 % in damping, so the poles are then refined by a nonlinear least-squares fit
   of a pole-residue model (complex residues, lower and upper residual terms) to the band data,
   in a second pass with the neighbouring bands' poles included: the residues enter linearly
   and are projected out, only ``(f_s, zeta_s)`` are iterated;
4. the participation factors follow from Eq. (5), with ``Im Q_2(Omega_r)`` taken from the
   refined band fit (an accurate interpolant between grid points) or from an exact evaluator
   of the model, or from a least-squares fit of Eq. (2) to the whole receptance.

:func:`reconstruction_error` measures how well Eq. (2) with the identified table reproduces the
receptance, which is what Fig. 8 of the paper shows graphically.  :func:`ema_fit` is the paper's
whole route for a wheelset model: its receptance on the paper's grid, identified as above.
"""

from __future__ import annotations

import contextlib
import io
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .. import paper
from .._validate import non_negative, positive
from .modal import (
    ModeTable,
    fit_participation_factors,
    participation_factors,
    residual_compliance,
    rigid_receptance,
)

if TYPE_CHECKING:
    from .base import Wheelset


@dataclass(frozen=True, eq=False)
class PoleEstimate:
    """Resonances identified by :func:`identify_poles`.

    Attributes
    ----------
    f_hz : ndarray
        Resonance frequencies, Hz (undamped natural frequency of each pole, Eq. 2's ``Omega_s``).
    zeta : ndarray
        Damping ratios.
    im_q2 : ndarray
        ``Im Q_2`` at each ``f_hz`` from the refined band fit, m/N (the right side of Eq. 5).
    bands : tuple of (float, float)
        Frequency bands (Hz) that were fitted.
    band_error : ndarray
        Relative RMS misfit of the pole-residue model in each band.
    """

    f_hz: np.ndarray
    zeta: np.ndarray
    im_q2: np.ndarray
    bands: tuple
    band_error: np.ndarray


@dataclass(frozen=True)
class ReconstructionError:
    """Misfit of a mode table against a receptance (Fig. 8 of the paper, as numbers).

    Attributes
    ----------
    rms : float
        ``||Q_rec - Q|| / ||Q||`` over the grid (complex, 2-norm).
    max_over_peak : float
        ``max |Q_rec - Q| / max |Q|``.
    real_rms, imag_rms : float
        The same as ``rms`` for the real and the imaginary part separately.
    """

    rms: float
    max_over_peak: float
    real_rms: float
    imag_rms: float


def identify_poles(
    freq_hz,
    q2,
    *,
    indicator: str = "slope",
    prominence: float = 0.5,
    band_margin: float = 0.03,
    min_margin_hz: float = 8.0,
    max_peaks: int = 3,
    lscf_order: int = 24,
) -> PoleEstimate:
    """Identify resonance frequencies and damping ratios from an elastic receptance.

    Parameters
    ----------
    freq_hz : array_like
        Increasing frequencies, Hz.  Each band must be sampled uniformly or on a lattice whose
        coarsest spacing divides the finer ones (the paper's 0.5 Hz / 1 Hz grid qualifies): LSCF
        works on uniform grids, so a band spanning both spacings is fitted on the coarser one.
    q2 : array_like
        Complex elastic receptance (rigid part removed), m/N, ``exp(+i omega t)`` convention.
    indicator : {"slope", "magnitude"}
        What locates the resonances.  ``"slope"``: peaks of ``|dQ_2/df|``, which rise by about
        ``1/zeta^2`` above the background at every resonance, so even a mode riding on the
        quasi-static compliance of much larger modes stands out; right for computed
        (noise-free) receptances.  ``"magnitude"``: peaks of ``|Q_2|``, which differencing does
        not make noisier; use it for measured data.
    prominence : float
        Minimum prominence of a peak of the log of the indicator to count as a resonance
        (0.5: a factor 1.65).
    band_margin : float
        Half-width of the band around a peak, as a fraction of its frequency.
    min_margin_hz : float
        Lower bound of that half-width, Hz.
    max_peaks : int
        Most peaks fitted together in one band.
    lscf_order : int
        Highest LSCF polynomial order (sdypy ``pol_order_high``) per band.

    Returns
    -------
    PoleEstimate
    """
    freq, q2 = _check_frf(freq_hz, q2)
    if indicator == "slope":
        f_ind = 0.5 * (freq[1:] + freq[:-1])
        ind = np.abs(np.diff(q2) / np.diff(freq))
    elif indicator == "magnitude":
        f_ind, ind = freq, np.abs(q2)
    else:
        raise ValueError(f"indicator must be 'slope' or 'magnitude', got {indicator!r}")
    from scipy.signal import find_peaks  # on first use: scipy.signal is slow to import

    peaks, _ = find_peaks(np.log(ind), prominence=prominence)
    if peaks.size == 0:
        raise ValueError("no resonance peak found in the receptance; lower `prominence`?")
    fp = f_ind[peaks]
    margin = np.maximum(band_margin * fp, min_margin_hz)
    # Peaks closer than their margin are fitted together (a split pair is one band), at most
    # `max_peaks` to a band so that each nonlinear fit stays small and well started.
    clusters = [[0]]
    for i in range(1, fp.size):
        j = clusters[-1][-1]
        if fp[i] - fp[j] < max(margin[i], margin[j]) and len(clusters[-1]) < max_peaks:
            clusters[-1].append(i)
        else:
            clusters.append([i])
    bands, data, fits = [], [], []
    for k, cl in enumerate(clusters):
        # A band reaches at most half-way to the next cluster's peak: it holds its own peaks.
        lo = fp[cl[0]] - margin[cl[0]]
        hi = fp[cl[-1]] + margin[cl[-1]]
        if k > 0:
            lo = max(lo, 0.5 * (fp[cl[0]] + fp[clusters[k - 1][-1]]))
        if k + 1 < len(clusters):
            hi = min(hi, 0.5 * (fp[cl[-1]] + fp[clusters[k + 1][0]]))
        f_b, q_b = _uniform_band(freq, q2, max(lo, freq[0]), min(hi, freq[-1]))
        guesses = _lscf_guess(f_b, q_b, fp[cl], lscf_order)
        bands.append((float(f_b[0]), float(f_b[-1])))
        data.append((f_b, q_b))
        fits.append(_keep_in_band(_refine(f_b, q_b, *guesses, _NONE, _NONE), bands[-1]))
    # Second pass: the residual terms stand in for out-of-band modes only roughly when one sits
    # just outside the band, so refit each band with the neighbours' poles (from the first pass)
    # included, their residues free and their poles fixed.
    f_first = np.concatenate([fit[0] for fit in fits])
    z_first = np.concatenate([fit[1] for fit in fits])
    owner = np.concatenate([np.full(fit[0].size, k) for k, fit in enumerate(fits)])
    for k, ((lo, hi), (f_b, q_b)) in enumerate(zip(bands, data, strict=True)):
        width = hi - lo
        near = (owner != k) & (f_first > lo - width) & (f_first < hi + width)
        if near.any() and fits[k][0].size:
            refit = _refine(f_b, q_b, fits[k][0], fits[k][1], f_first[near], z_first[near])
            fits[k] = _keep_in_band(refit, bands[k])
    f_all, z_all, im_all = (np.concatenate([fit[i] for fit in fits]) for i in range(3))
    errs = [fit[3] for fit in fits]
    order = np.argsort(f_all)
    return PoleEstimate(
        f_all[order], z_all[order], im_all[order], tuple(bands), np.asarray(errs, dtype=float)
    )


def identify_modes(
    freq_hz,
    q2,
    *,
    participation: str = "eq5",
    exact: Callable[[np.ndarray], np.ndarray] | None = None,
    **pole_options,
) -> tuple[ModeTable, PoleEstimate]:
    """Identify a full Eq. (2) mode table ``(f_s, zeta_s, A_s)`` from an elastic receptance.

    Parameters
    ----------
    freq_hz, q2 : array_like
        As for :func:`identify_poles`.
    participation : {"eq5", "lstsq"}
        ``"eq5"``: solve Eq. (5) with ``Im Q_2`` at the resonances (the paper's route);
        ``"lstsq"``: fit real ``A_s`` to the complex receptance on the whole grid
        (:func:`~wheelrail.wheelset.modal.fit_participation_factors`).
    exact : callable, optional
        ``exact(freq_hz) -> Q_2`` evaluating the receptance at any frequency (a computed model).
        Used for Eq. (5) instead of the band fits when given.
    **pole_options
        Passed to :func:`identify_poles`.

    Returns
    -------
    (ModeTable, PoleEstimate)
    """
    freq, q2 = _check_frf(freq_hz, q2)
    poles = identify_poles(freq, q2, **pole_options)
    if participation == "eq5":
        im = poles.im_q2 if exact is None else np.imag(exact(poles.f_hz))
        a = participation_factors(poles.f_hz, poles.zeta, im)
    elif participation == "lstsq":
        a = fit_participation_factors(poles.f_hz, poles.zeta, freq, q2)
    else:
        raise ValueError(f"participation must be 'eq5' or 'lstsq', got {participation!r}")
    return ModeTable(poles.f_hz, poles.zeta, a), poles


def reconstruction_error(modes: ModeTable, freq_hz, q2) -> ReconstructionError:
    """How well Eq. (2) with ``modes`` reproduces the elastic receptance ``q2`` on ``freq_hz``."""
    q2 = np.asarray(q2, dtype=complex)
    diff = modes.receptance(freq_hz) - q2
    return ReconstructionError(
        rms=float(np.linalg.norm(diff) / np.linalg.norm(q2)),
        max_over_peak=float(np.max(np.abs(diff)) / np.max(np.abs(q2))),
        real_rms=float(np.linalg.norm(diff.real) / np.linalg.norm(q2.real)),
        imag_rms=float(np.linalg.norm(diff.imag) / np.linalg.norm(q2.imag)),
    )


_NONE = np.empty(0)
#: Damping ratio above which an identified pole is not taken for a wheelset resonance.
_ZETA_MAX = 0.05


def _check_frf(freq_hz, q2):
    freq = np.asarray(freq_hz, dtype=float).reshape(-1)
    q2 = np.asarray(q2, dtype=complex).reshape(-1)
    if freq.size != q2.size:
        raise ValueError(f"freq_hz and q2 differ in length ({freq.size} vs {q2.size})")
    if not (np.all(np.isfinite(freq)) and np.all(np.isfinite(q2))):
        raise ValueError("freq_hz and q2 must be finite")
    if np.any(np.diff(freq) <= 0):
        raise ValueError("freq_hz must be strictly increasing")
    return freq, q2


def _uniform_band(freq, q2, lo, hi):
    """Points of ``[lo, hi]`` on a uniform grid of the band's coarsest spacing."""
    sel = (freq >= lo) & (freq <= hi)
    f, q = freq[sel], q2[sel]
    df = np.diff(f)
    step = df.max()
    k = (f - f[0]) / step
    on_lattice = np.abs(k - np.round(k)) < 1e-6
    f, q = f[on_lattice], q[on_lattice]
    if f.size < 12 or np.ptp(np.diff(f)) > 1e-6 * step:
        raise ValueError(
            f"band {lo:.1f}-{hi:.1f} Hz: need at least 12 uniformly spaced points for LSCF "
            f"(got {f.size}); use a uniform or nested frequency grid"
        )
    return f, q


def _lscf_guess(f_band, q_band, peaks_hz, order) -> tuple[np.ndarray, np.ndarray]:
    """Estimate ``(f, zeta)`` per peak with sdypy-EMA's LSCF and its stable-pole selection."""
    try:
        from sdypy import EMA
    except ImportError as err:
        raise ImportError(
            "the EMA identification needs sdypy-EMA: pip install 'wheelrail[ema]'"
        ) from err

    # LSCF maps [0, f_top] onto the unit circle; a narrow band high up would cover a tiny arc
    # and make its normal equations singular.  Shifting the frequency axis down (exact for a
    # pole-residue model: iw - lambda = iw' - (lambda - i w_shift)) makes the band fill two
    # thirds of the circle; the poles are shifted back below.
    width = f_band[-1] - f_band[0]
    shift = max(0.0, f_band[0] - 0.5 * width)
    f_fit = f_band - shift
    # Enough data per unknown: LSCF with 2*order poles needs several points per coefficient.
    order = int(max(4, min(order, f_band.size // 6)))
    model = EMA.Model(
        frf=q_band,
        freq=f_fit,
        lower=float(f_fit[0]),
        upper=float(f_fit[-1]),
        pol_order_high=order,
        frf_form="receptance",
    )
    # sdypy prints tqdm progress bars and warns about rejected poles; neither is useful here.
    with warnings.catch_warnings(), contextlib.redirect_stderr(io.StringIO()):
        warnings.simplefilter("ignore")
        model.get_poles(method="lscf", show_progress=False)
        model.select_closest_poles(list(peaks_hz - shift), f_window=max(4, int(width / 4)))
    w_s = 2 * np.pi * np.asarray(model.nat_freq, dtype=float)
    z_s = np.asarray(model.nat_xi, dtype=float)
    # Undo the shift: the decay rate is unchanged, the damped frequency moves by the shift.
    decay = z_s * w_s
    w_d = w_s * np.sqrt(np.clip(1 - z_s**2, 0.0, 1.0)) + 2 * np.pi * shift
    w0 = np.hypot(decay, w_d)
    f0, z0 = w0 / (2 * np.pi), decay / w0
    # A peak without a stable pole nearby comes back as 0 Hz; fall back to the peak itself with a
    # half-power damping of one grid step, which the refinement then corrects.
    df = f_band[1] - f_band[0]
    bad = ~((np.abs(f0 - peaks_hz) < 0.05 * peaks_hz) & (z0 > 0) & (z0 < _ZETA_MAX))
    f0 = np.where(bad, peaks_hz, f0)
    z0 = np.where(bad, np.maximum(df / (2 * peaks_hz), 1e-4), z0)
    return f0, z0


def _keep_in_band(fit, band):
    """Drop refined poles that left their band or became implausibly damped.

    Such a pole is fitting something other than the resonance it was started on (a neighbour
    already fitted elsewhere, or the background); keeping it would duplicate a mode.
    """
    f, z, im, err = fit
    ok = (f >= band[0]) & (f <= band[1]) & (z > 0) & (z < _ZETA_MAX)
    return f[ok], z[ok], im[ok], err


def _basis(omega, f_hz, zeta):
    """Real design matrix of the pole-residue model on ``omega`` (rows: Re then Im)."""
    ws = 2 * np.pi * f_hz
    lam = -zeta * ws + 1j * ws * np.sqrt(1 - zeta**2)
    iw = 1j * omega[:, None]
    pos, neg = 1 / (iw - lam), 1 / (iw - np.conj(lam))
    one = np.ones_like(omega)
    # Residue r = a + i b of the pair r/(iw - lam) + conj(r)/(iw - conj(lam)); residual terms
    # -L/omega^2 (modes below the band) and U (modes above), both complex.
    cols = np.hstack(
        [
            pos + neg,
            1j * (pos - neg),
            np.column_stack([-1 / omega**2, -1j / omega**2, one, 1j * one]),
        ]
    )
    return np.vstack([cols.real, cols.imag])


def _refine(f_band, q_band, f0, z0, f_fixed, z_fixed):
    """Least-squares refinement of the poles (variable projection); returns f, zeta, Im Q2, err.

    ``f_fixed, z_fixed`` are poles of neighbouring bands kept fixed (their residues are fitted).
    """
    omega = 2 * np.pi * f_band
    rhs = np.concatenate([q_band.real, q_band.imag])
    scale = np.linalg.norm(rhs)

    def unpack(x):
        n = f0.size
        # Frequencies move in units of the initial half-power bandwidth, damping in log steps.
        # Clipped so that a fit wandering off (to be rejected afterwards) stays finite.
        f = f0 * np.maximum(1 + x[:n] * z0, 0.5)
        return f, np.clip(z0 * np.exp(x[n:]), 1e-7, 0.5)

    def solve(x):
        f, z = unpack(x)
        design = _basis(omega, np.concatenate([f, f_fixed]), np.concatenate([z, z_fixed]))
        norms = np.linalg.norm(design, axis=0)
        coef = np.linalg.lstsq(design / norms, rhs, rcond=None)[0] / norms
        return design, coef

    def residual(x):
        design, coef = solve(x)
        return (design @ coef - rhs) / scale

    x0 = np.zeros(2 * f0.size)
    from scipy.optimize import least_squares  # on first use, as scipy.signal above

    sol = least_squares(residual, x0, method="lm", xtol=1e-12, ftol=1e-14)
    f, z = unpack(sol.x)
    design, coef = solve(sol.x)
    band_fit = (
        _basis(2 * np.pi * f, np.concatenate([f, f_fixed]), np.concatenate([z, z_fixed])) @ coef
    )
    im_at_resonance = band_fit[f.size :]
    err = float(np.linalg.norm(design @ coef - rhs) / scale)
    return f, z, im_at_resonance, err


@dataclass(frozen=True, eq=False)
class EmaFit:
    """The paper's identification route for one receptance (what Fig. 8 shows).

    Attributes
    ----------
    modes : ModeTable
        Identified ``(f_s, zeta_s, A_s)``; ``A_s`` from Eq. (5).
    poles : PoleEstimate
        Band-by-band details of the identification.
    freq_hz : ndarray
        The paper's grid the receptance was computed on, Hz, shape ``(n,)``.
    q2 : ndarray
        Elastic receptance on that grid (rigid part ``-1/(m_w omega^2)`` removed), m/N,
        complex, shape ``(n,)``.
    residual : float
        Quasi-static compliance of the modes above the band, m/N
        (:func:`~wheelrail.wheelset.modal.residual_compliance`).
    """

    modes: ModeTable
    poles: PoleEstimate
    freq_hz: np.ndarray
    q2: np.ndarray
    residual: float


def ema_fit(
    ws: Wheelset, *, speed: float = 0.0, load: str = "contact", f_max_hz: float = 4000.0
) -> EmaFit:
    """Identify the modes of ``Q^W`` (or ``Q^O``) of a wheelset by EMA, as the paper does.

    The receptance is computed on the paper's grid (Section 3.1: 0.5 Hz steps from 10 Hz to
    2 kHz, 1 Hz steps to ``f_max_hz``), its rigid part removed, resonances and damping identified
    band by band (:func:`identify_poles`) and the participation factors found from Eq. (5) with
    ``Im Q_2`` evaluated by the model exactly at each resonance (Section 3.4).

    Parameters
    ----------
    ws : Wheelset
        Any wheelset; only its ``receptance`` and ``half_mass`` are used.
    speed : float
        Train speed, m/s.
    load : {"contact", "axle"}
        Which receptance.
    f_max_hz : float
        Upper end of the grid, Hz.
    """
    speed = non_negative("speed", speed, "m/s")
    freq = paper.frequency_grid(paper.GRID_F_MIN_HZ, positive("f_max_hz", f_max_hz, "Hz"))

    def elastic(f):
        q = ws.receptance(f, speed=speed, load=load)
        return q - rigid_receptance(ws.half_mass, f)

    q2 = elastic(freq)
    table, poles = identify_modes(freq, q2, participation="eq5", exact=elastic)
    residual = residual_compliance(table, freq, q2, 0.5 * f_max_hz)
    return EmaFit(table, poles, freq, q2, residual)
