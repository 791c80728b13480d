"""``build_paper_report``: every case of the paper run and every figure drawn.

The comparison table of every number the paper states goes with them into ``index.html``.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import asdict
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .. import paper
from ..contact import hertz_stiffness
from ..interaction import simulate
from ..post.characteristic import characteristic_frequencies
from ..post.figures import FIGURE_OFFSETS, figures_from_greens
from ..scenario import Scenario
from ..track.api import rail_greens_function, track_receptance
from ..track.params import Track
from ..wheelset import FlexibleWheelset, Wheelset, wheelset_greens_functions
from ..wheelset.modal import rigid_receptance
from . import cases, figures, html
from .findings import (
    case_spectrum,
    contact_lost,
    extremes_in_bay,
    fluctuation,
    level_db,
    loss_length,
    peak_near,
    secondary_impacts,
)
from .table import Row, rows_from_pairs

if TYPE_CHECKING:
    import xarray as xr

Progress = Callable[[str], None]


def build_paper_report(out: Path, *, progress: Progress | None = None,
                       quick: bool = False) -> Path:
    """Run every case of the paper's Section 4, draw its figures and write ``index.html``.

    Parameters
    ----------
    out : Path
        Folder for the PNGs and ``index.html`` (created if missing).
    progress : callable, optional
        Called with a short message before each stage (for a progress display).
    quick : bool
        A rigid wheelset instead of the FE one (no wheelset figures, Figs. 3, 5, 8, 9, and no
        Table 2 rows), for tests: the same page, faster.

    Returns
    -------
    Path
        The ``index.html`` written.  Beside it: the PNGs and ``comparison.json`` (the table's
        rows and ``elapsed_s``, the build time in s, which the page's footer also shows).
    """
    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise ValueError(f"out: cannot create the report folder {out} ({err.strerror}); "
                         "choose a writable folder") from err
    say = progress or (lambda message: None)
    started = time.perf_counter()
    track = Track.paper()
    ws = Wheelset.rigid() if quick else Wheelset.paper()
    rows: list[Row] = []
    shown: list[tuple[str, str]] = []

    say("rail Green's function for Figs. 4, 6, 7")
    gf = rail_greens_function(track, speed=paper.SPEED, offsets=FIGURE_OFFSETS)
    track_numbers = figures_from_greens(gf, out, ws)
    shown += [("fig4_receptances.png", "Fig. 4: receptances of the rail and the wheel"),
              ("fig6_rail_greens_x0.png", "Fig. 6: the rail's moving Green's function, x' = 0"),
              ("fig7_rail_greens_x5.png", "Fig. 7: the rail's moving Green's function, x' = 5 m")]
    rows += _track_rows(track_numbers, ws)
    if isinstance(ws, FlexibleWheelset):  # the full report's wheelset, not the quick rigid one
        say("wheelset figures (Figs. 3, 5, 8, 9) and Table 2")
        shown += _wheelset_figures(ws, out)
        rows += _table2_rows(ws)

    runs: dict[tuple[str, bool], xr.Dataset] = {}
    for name, builder in _case_builders(ws, quick).items():
        for rotating in (True, False):
            if quick and not rotating:  # a rigid wheel is the same rotating or not
                runs[name, False] = runs[name, True]
                continue
            say(f"simulating {name}, {'rotating' if rotating else 'not rotating'}")
            runs[name, rotating] = simulate(builder(rotating))

    say("figures of Section 4")
    shown += _interaction_figures(runs, out)
    rows += _interaction_rows(runs, ws, quick)
    say("characteristic frequencies (Figs. 17, 20)")
    more_shown, more_rows = _characteristic(track, ws, out)
    shown += more_shown
    rows += more_rows

    elapsed = time.perf_counter() - started
    index = html.write_index(out, shown, rows, elapsed_s=elapsed, quick=quick,
                             notes=_notes())
    table = [{**asdict(row), "difference": row.difference} for row in rows]
    (out / "comparison.json").write_text(json.dumps({"elapsed_s": elapsed, "rows": table},
                                                    indent=1), encoding="utf-8")
    say(f"report written to {index} in {elapsed:.0f} s")
    return index


def _case_builders(ws: Wheelset, quick: bool) -> dict[str, Callable[..., Scenario]]:
    res = None if quick else cases.resonant_wavelengths(ws)
    builders: dict[str, Callable[..., Scenario]] = {
        "parametric": lambda r: cases.parametric(wheelset=ws, rotating=r),
        "polygon": lambda r: cases.polygon(wheelset=ws, rotating=r),
        "polygon, linear contact": lambda r: cases.polygon(wheelset=ws, rotating=r,
                                                            contact="linear"),
        "indentation": lambda r: cases.indentation(wheelset=ws, rotating=r),
        "two wheelsets": lambda r: cases.two_wheelsets(wheelset=ws, rotating=r),
    }
    wavelengths = {f"corrugation {1e3 * w:.1f} mm (paper)": w
                   for w in paper.CORRUGATION_WAVELENGTHS}
    if res is not None:
        wavelengths[f"corrugation {1e3 * res.rotating_m:.2f} mm (our rotating resonance)"] = (
            res.rotating_m)
        wavelengths[f"corrugation {1e3 * res.still_m:.2f} mm (our resonance at rest)"] = (
            res.still_m)
    for label, w in wavelengths.items():
        builders[label] = lambda r, w=w: cases.corrugation(w, wheelset=ws, rotating=r)
    return builders


def _wheelset_figures(ws: FlexibleWheelset, out: Path) -> list[tuple[str, str]]:
    from . import wheelset_figures as wf

    wf.mesh_figure(ws, out / "fig3_mesh.png")
    wf.receptance_figure(ws, out / "fig5_receptances_400kmh.png")
    fits = wf.ema_fits(ws)
    wf.figure_8(fits[400], out / "fig8_receptance_reconstruction.png")
    wf.figure_9({k: f.modes for k, f in fits.items()}, out / "fig9_greens_functions.png")
    return [("fig3_mesh.png", "Fig. 3: the 2-D FE mesh of the wheelset"),
            ("fig5_receptances_400kmh.png", "Fig. 5: contact-point receptances, 400 km/h"),
            ("fig8_receptance_reconstruction.png", "Fig. 8: EMA reconstruction, 400 km/h"),
            ("fig9_greens_functions.png", "Fig. 9: the wheel's Green's functions")]


def _pair(runs, name):
    return [(runs[name, True], figures.ROTATING), (runs[name, False], figures.NOT_ROTATING)]


def _interaction_figures(runs, out: Path) -> list[tuple[str, str]]:
    shown = []

    def both(file, title, name, kind, sleepers, f_max=2000.0):
        pair = _pair(runs, name)
        figures.force_and_spectrum(out / file, title, pair,
                                   [case_spectrum(r, kind) for r, _ in pair], sleepers,
                                   f_max_hz=f_max)
        shown.append((file, title))

    both("fig10_parametric.png", "Fig. 10: parametric excitation only, 400 km/h", "parametric",
         "parametric", (130, 150))
    both("fig11_polygon.png", "Fig. 11: order-20 wheel polygonisation, 0.06 mm", "polygon",
         "polygon", (75, 80), f_max=3000.0)
    corrugations = [name for name, rot in runs if rot and name.startswith("corrugation")]
    for i, name in enumerate(corrugations):
        label = name.removeprefix("corrugation ")
        file13 = f"fig13_corrugation_{i}.png"
        panels = [("(a) rotating wheel", runs[name, True], 0, figures.ROTATING),
                  ("(b) non-rotating wheel", runs[name, False], 0, figures.NOT_ROTATING)]
        title13 = f"Fig. 13: rail corrugation 0.01 mm, {label}"
        figures.force_panels(out / file13, title13, panels, (40, 150))
        shown.append((file13, title13))
        paper_fig = "Fig. 14" if i % 2 == 0 else "Fig. 15"
        both(f"fig14_15_corrugation_{i}.png", f"{paper_fig}: rail corrugation 0.01 mm, {label}",
             name, "corrugation", (140, 142), f_max=3000.0)
    both("fig16_indentation.png", "Fig. 16: rail indentation 0.35 mm x 60 mm", "indentation",
         "impact", (70, 90), f_max=2500.0)
    two = runs["two wheelsets", True]
    style_front = {**figures.ROTATING, "label": "front wheelset"}
    style_rear = {**figures.ROTATING, "label": "rear wheelset", "color": "tab:blue"}
    figures.force_panels(out / "fig18_two_wheelsets.png",
                         "Fig. 18: two wheelsets (0 and -2.5 m) over the indentation",
                         [("(a) front wheelset", two, 0, style_front),
                          ("(b) rear wheelset", two, 1, style_rear)], (70, 85))
    figures.spectrum_panels(out / "fig19_two_wheelsets_spectra.png",
                            "Fig. 19: spectra of the two wheelsets' forces",
                            [("(a) front wheelset", case_spectrum(two, "impact", 0),
                              style_front),
                             ("(b) rear wheelset", case_spectrum(two, "impact", 1),
                              style_rear)],
                            f_max_hz=2500.0)
    shown += [("fig18_two_wheelsets.png", "Fig. 18: two wheelsets over the indentation"),
              ("fig19_two_wheelsets_spectra.png", "Fig. 19: spectra of the two wheelsets")]
    return shown


def _characteristic(track, ws, out: Path) -> tuple[list[tuple[str, str]], list[Row]]:
    """Figs. 17 and 20 and the table rows of their dips."""
    shown, rows = [], []
    wg = wheelset_greens_functions(ws, speed=paper.SPEED)
    freq = np.arange(20.0, 1000.0, 0.5)
    rail = track_receptance(track, freq, load_position=0.5 * track.sleeper_spacing)
    wheel = rigid_receptance(wg.half_mass, freq) + wg.modes.receptance(freq)
    for file, title, label, positions, paper_dips in (
        ("fig17_characteristic_one.png", "Fig. 17: characteristic frequencies, one wheelset",
         "one wheelset", [0.0], paper.CHARACTERISTIC_ONE_HZ),
        ("fig20_characteristic_two.png",
         "Fig. 20: characteristic frequencies, wheelsets at 0 and -2.5 m", "two wheelsets",
         [0.0, -2.5], paper.CHARACTERISTIC_TWO_HZ),
    ):
        sv, dips = characteristic_frequencies(track, [ws] * len(positions), freq,
                                              speed=paper.SPEED, positions=positions,
                                              prominence_db=0.3)
        figures.characteristic_figure(out / file, title, freq, sv, dips, rail, wheel,
                                      list(paper_dips))
        shown.append((file, title))
        rows += [Row(f"characteristic frequency, {label} (nearest dip)", d, _nearest(dips, d),
                     "Hz", "Figs. 17, 20") for d in paper_dips]
    return shown, rows


def _nearest(values, target):
    values = np.asarray(values, dtype=float)
    return float(values[np.argmin(np.abs(values - target))]) if values.size else None


def _track_rows(numbers: dict, ws: Wheelset) -> list[Row]:
    fig4, fig6, fig7 = numbers["fig4"], numbers["fig6"], numbers["fig7"]
    split = fig4["pinned_pinned_split_moving_hz"]
    spec6 = fig6["spectrum_features_hz"]
    second = fig7["spectrum_features_hz"]["second_pinned_pinned"]
    fs = cases.sleeper_passing_hz()
    rows = [
        Row("rail-on-pad resonance, stationary load", paper.RAIL_ON_PAD_HZ,
            fig4["rail_on_pad_peak_hz"][0], "Hz", "Section 3.2, Fig. 4"),
        Row("pinned-pinned peak, stationary load", paper.PINNED_PINNED_HZ,
            fig4["pinned_pinned_peak_hz"][0], "Hz", "Section 3.2"),
        Row("pinned-pinned split at 400 km/h, lower", paper.PINNED_PINNED_SPLIT_HZ[0], split[0],
            "Hz", "Section 3.3"),
        Row("pinned-pinned split at 400 km/h, upper", paper.PINNED_PINNED_SPLIT_HZ[1], split[-1],
            "Hz", "Section 3.3"),
        Row("second pinned-pinned split, lower (Fig. 7b)", paper.SECOND_PINNED_PINNED_SPLIT_HZ[0],
            second[0], "Hz", "Section 3.3"),
        Row("second pinned-pinned split, upper (Fig. 7b)", paper.SECOND_PINNED_PINNED_SPLIT_HZ[1],
            second[-1], "Hz", "Section 3.3"),
        Row("rail-on-pad peak of the moving Green's function (Fig. 6b)",
            paper.RAIL_ON_PAD_MOVING_HZ,
            spec6["rail_on_pad_peak"][0], "Hz", "Section 3.3"),
        Row("linearised contact spring receptance", paper.CONTACT_SPRING_RECEPTANCE,
            1.0 / hertz_stiffness(paper.HALF_AXLE_LOAD, ws.radius), "m/N", "Section 3.2"),
        Row("sleeper-passing frequency c/L", paper.SLEEPER_PASSING_HZ, fs, "Hz", "Section 3.2"),
        Row("sleeper-passing time L/c", paper.SLEEPER_PASSING_TIME, 1.0 / fs, "s",
            "Section 3.1"),
        Row("wheel rotation frequency at 400 km/h", paper.ROTATION_HZ,
            paper.SPEED / (2 * np.pi * ws.radius), "Hz", "Section 3.2"),
        Row("wheelset mass", paper.WHEELSET_MASS, ws.mass, "kg", "Section 3.1"),
    ]
    if fig4.get("p2_crossing_hz") is not None:
        rows.insert(0, Row("P2 frequency: wheel and rail receptances cross", paper.P2_HZ,
                           fig4["p2_crossing_hz"], "Hz", "Section 3.2, Fig. 4"))
    return rows


def _table2_rows(ws: FlexibleWheelset) -> list[Row]:
    pairs = {kmh: ws.resonance_pairs(paper.kmh_to_ms(kmh)) for kmh in paper.SPEEDS_KMH}
    return rows_from_pairs(paper.TABLE_2, pairs)


def _interaction_rows(runs, ws: Wheelset, quick: bool) -> list[Row]:
    fs = cases.sleeper_passing_hz()
    rows = []
    # parametric (Section 4.1)
    rot, still = runs["parametric", True], runs["parametric", False]
    spec_rot = case_spectrum(rot, "parametric")
    spec_still = case_spectrum(still, "parametric")
    rows.append(Row("parametric: first spectral line (c/L)", paper.SLEEPER_PASSING_HZ,
                    peak_near(spec_rot, fs, 3.0)[0], "Hz", "Section 4.1"))
    if not quick:
        change = [abs(level_db(peak_near(spec_rot, n * fs, 3.0)[1]) -
                      level_db(peak_near(spec_still, n * fs, 3.0)[1])) for n in range(1, 9)]
        rows.append(Row("parametric: line where rotation matters most (2c/L)",
                        paper.PARAMETRIC_ROTATION_LINE_HZ,
                        (1 + int(np.argmax(change))) * fs, "Hz",
                        f"level change there {max(change):.1f} dB"))
    if isinstance(ws, FlexibleWheelset):
        rows.append(Row("parametric: rotating resonance near 2c/L (Table 2: 340 Hz)",
                        paper.PARAMETRIC_ROTATING_RESONANCE_HZ,
                        _nearest([p.f_lower_hz for p in ws.resonance_pairs(paper.SPEED)],
                                 paper.PARAMETRIC_ROTATING_RESONANCE_HZ), "Hz", "Section 4.1"))
    top, bottom = extremes_in_bay(rot, (130, 150))
    rows.append(Row("parametric: position of the force maximum in the bay (0: above a sleeper)",
                    paper.PARAMETRIC_MAX_BAY, top, "bay", "Section 4.1"))
    rows.append(Row("parametric: position of the force minimum in the bay (0.5: mid-span)",
                    paper.PARAMETRIC_MIN_BAY, bottom, "bay", "Section 4.1"))
    # polygon (Section 4.2.1)
    poly = case_spectrum(runs["polygon", True], "polygon")
    linear = case_spectrum(runs["polygon, linear contact", True], "polygon")
    fp = cases.polygon_frequency_hz()
    rows.append(Row("polygon: wavelength 2 pi R/20", paper.POLYGON_WAVELENGTH,
                    2 * np.pi * ws.radius / paper.POLYGON_ORDER, "m", "Section 4.2.1"))
    rows.append(Row("polygon: rms amplitude", paper.POLYGON_RMS_DB,
                    20 * np.log10(paper.POLYGON_AMPLITUDE / np.sqrt(2) / 1e-6), "dB re 1 um",
                    "Section 4.2.1"))
    rows.append(Row("polygon: excitation peak", paper.POLYGON_HZ, peak_near(poly, fp)[0], "Hz",
                    "Section 4.2.1"))
    for n, paper_f in paper.POLYGON_SIDEBANDS_HZ.items():
        rows.append(Row(f"polygon: sideband f_P {'+' if n > 0 else '-'} {abs(n)} c/L",
                        paper_f, peak_near(poly, fp + n * fs)[0], "Hz", "Section 4.2.1"))
    for k, paper_f in paper.POLYGON_HARMONICS_HZ.items():
        f_h, a_h = peak_near(poly, k * fp)
        a_lin = peak_near(linear, k * fp)[1]
        note = (f"Hertz {level_db(a_h):.0f} dB, linear contact {level_db(a_lin):.0f} dB re 1 N"
                + ("; the paper's 2496 Hz is a misprint of 3 x 823 = 2469 Hz" if k == 3 else ""))
        rows.append(Row(f"polygon: contact harmonic {k} f_P", paper_f, f_h, "Hz", note))
    rows.append(Row("polygon: steady period (27 bays = 130 wavelengths)", paper.POLYGON_PERIOD,
                    27 * Track.paper().sleeper_spacing, "m", "Section 4.2.1"))
    if not quick:
        rows.append(Row("polygon: force fluctuation rotating / non-rotating", 1.0,
                        _fluctuation_ratio(runs, "polygon", (75, 80)), "",
                        "'almost identical'"))
    # corrugation (Section 4.2.2)
    for name, rotating in runs:
        if rotating and name.startswith("corrugation") and not quick:
            ratio = _fluctuation_ratio(runs, name, (120, 150))
            label = name.removeprefix("corrugation ")
            # the paper: at 50.5 mm (its rotating resonance) the rotating wheel's force varies
            # less, at 51.6 mm (its resonance at rest) more; ours alike at our resonances
            on_rotating = label.startswith("50.")
            expected = "smaller" if on_rotating else "larger"
            rows.append(Row(f"corrugation {label}: force fluctuation of the rotating wheel "
                            f"{expected} than of the non-rotating", "yes",
                            _yes(ratio < 1.0 if on_rotating else ratio > 1.0), "",
                            f"std ratio rotating/non-rotating {ratio:.3g}, sleepers 120-150"))
    rows.append(Row("corrugation 50.5 mm: excitation frequency c/lambda", paper.CORRUGATION_HZ[0],
                    paper.SPEED / paper.CORRUGATION_WAVELENGTHS[0], "Hz", "Section 4.2.2"))
    rows.append(Row("corrugation 51.6 mm: excitation frequency c/lambda", paper.CORRUGATION_HZ[1],
                    paper.SPEED / paper.CORRUGATION_WAVELENGTHS[1], "Hz", "Section 4.2.2"))
    rows.append(Row("corrugation 50.5 mm: steady period (101 bays)", paper.CORRUGATION_PERIOD,
                    101 * Track.paper().sleeper_spacing, "m", "Section 4.2.2"))
    # indentation (Section 4.3)
    ind_rot, ind_still = runs["indentation", True], runs["indentation", False]
    spec_ind = case_spectrum(ind_rot, "impact")
    peak_rot = float(ind_rot.contact_force.max())
    peak_still = float(ind_still.contact_force.max())
    rows.append(Row("indentation: contact lost", "yes", _yes(contact_lost(ind_rot)), "",
                    "Section 4.3"))
    rows.append(Row("indentation: length of contact loss", None, loss_length(ind_rot), "m",
                    "not stated in the paper"))
    rows.append(Row("indentation: impact peak, rotating", None, peak_rot / 1e3, "kN",
                    "Fig. 16 (not in the text); dt = 3.125e-5 s"))
    if not quick:
        rows.append(Row("indentation: impact peak rotating / non-rotating", 1.0,
                        peak_rot / peak_still, "", "'negligible effect'"))
    rows.append(Row("indentation: P2 peak in the force spectrum", paper.P2_HZ,
                    peak_near(spec_ind, paper.P2_HZ, 15.0)[0], "Hz", "Section 4.3"))
    for f in paper.IMPACT_LINES_HZ:
        rows.append(Row("indentation: sleeper-passing line", f,
                        peak_near(spec_ind, round(f / fs) * fs, 4.0)[0], "Hz", "Section 4.3"))
    # two wheelsets (Section 4.4)
    two = runs["two wheelsets", True]
    front, rear = secondary_impacts(two)
    rows.append(Row("two wheelsets: both lose contact at the indentation", "yes",
                    _yes(contact_lost(two, 0) and contact_lost(two, 1)), "",
                    "Section 4.4"))
    rows.append(Row("two wheelsets: secondary impact, rear larger than front", "yes",
                    _yes(rear > front), "",
                    f"rear {rear / 1e3:.2f} kN, front {front / 1e3:.2f} kN above steady"))
    spec_front = case_spectrum(two, "impact", 0)
    rows.append(Row("two wheelsets: P2 peak, front wheelset", paper.P2_HZ,
                    peak_near(spec_front, paper.P2_HZ, 15.0)[0], "Hz", "Section 4.4"))
    return rows


def _fluctuation_ratio(runs, name: str, sleepers: tuple[int, int]) -> float:
    return fluctuation(runs[name, True], sleepers) / fluctuation(runs[name, False], sleepers)


def _yes(fact: bool) -> str:
    return "yes" if fact else "no"


def _notes() -> list[str]:
    return [
        "All cases: the paper's slab track, 150 bays at 400 km/h, 80 kN per wheel; position 0 is "
        "above a sleeper. Hertz contact unless stated.",
        "Time step: the paper's 6.25e-5 s, except the impact cases (indentation, two "
        f"wheelsets), which use {cases.IMPACT_TIME_STEP:g} s: with the paper's step the impact "
        "peak comes out about 4 % low, because the force peaks only about 0.2 ms after "
        "contact is regained; the finer step is within 0.2 % of finer still.",
        "Corrugation: switched on at sleeper "
        f"{cases.CORRUGATION_START_BAYS} with a three-wavelength ramp, after the parametric "
        "steady state. Our FE wheelset's m = 2 resonance is not exactly the paper's, and with "
        "0.1 % damping a resonance is only a few hertz wide: besides the paper's literal 50.5 and "
        "51.6 mm, the cases are also run at the wavelengths that put the excitation on our "
        "rotating and non-rotating resonances.",
        "Characteristic frequencies: the dips of the smallest singular value of Eq. (12) with "
        "the rail's stationary receptance (the paper compares with it) and the wheel's modal "
        "receptance at 400 km/h; 'nearest dip' is the dip of ours closest to each of the paper's.",
        "Difference: (wheelrail - paper)/paper for numbers; for yes/no facts, whether they agree.",
    ]
