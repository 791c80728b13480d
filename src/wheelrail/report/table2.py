"""Table 2 of the paper beside ours: the wheelset's modes at rest and their splits in rotation.

:func:`table2_rows` gives the rows the summary counts (per mode: the natural frequency, the
splits at 200 and 400 km/h that the paper brackets, and the changes of the damping ratios at
400 km/h that it brackets); :func:`table2_html` lays the numbers out as the paper's table, ours
under the paper's, each counted cell marked with its verdict.
"""

from __future__ import annotations

from .table import REPRODUCED, Check, Row, within

#: a split is a difference of two resonances: within 10 % of the paper's (5 Hz of its 54 Hz)
SPLIT_CHECK = within(0.10)
#: the change of a damping ratio from the value at rest, per cent of it: within 2 points (the
#: paper quotes the ratios to 0.001 %, so its changes to about 1 point)
DAMPING_CHANGE_CHECK = Check("absolute", 2.0)
GROUP = "Table 2"


def ours_for(table2, pairs: dict) -> list[dict]:
    """Pair each of the paper's modes with ours: the same order, nearest in frequency at rest.

    ``table2`` is :data:`wheelrail.paper.TABLE_2`; ``pairs`` maps km/h (200, 400) to
    ``FlexibleWheelset.resonance_pairs`` at that speed.  Returns, per mode, our pair at each
    speed keyed by km/h.
    """
    return [{kmh: min((p for p in found if p.m == entry.m),
                      key=lambda p: abs(p.f0_hz - entry.f0_hz))
             for kmh, found in pairs.items()} for entry in table2]


def _change_pct(zeta: float, at_rest: float) -> float:
    return 100.0 * (zeta / at_rest - 1.0)


def table2_rows(table2, pairs: dict) -> list[Row]:
    """Build the counted rows of Table 2 (group ``"Table 2"``; see the module docstring)."""
    rows = []
    for entry, ours in zip(table2, ours_for(table2, pairs), strict=True):
        label = f"Table 2, m = {entry.m}, {entry.f0_hz:g} Hz"
        rows.append(Row(f"{label}: natural frequency at rest", entry.f0_hz, ours[400.0].f0_hz,
                        "Hz", "Table 2", group=GROUP))
        if entry.m == 0:
            p = ours[400.0]
            rows.append(Row(f"{label}: resonance at 400 km/h (m = 0 does not split)",
                            entry.f400_hz[0], p.f_lower_hz, "Hz", "Table 2", group=GROUP))
            continue
        for kmh, f_pair in ((200.0, entry.f200_hz), (400.0, entry.f400_hz)):
            p = ours[kmh]
            rows.append(Row(f"{label}: split at {kmh:.0f} km/h", f_pair[1] - f_pair[0],
                            p.f_upper_hz - p.f_lower_hz, "Hz", "Table 2 (bracketed)",
                            check=SPLIT_CHECK, group=GROUP))
        p = ours[400.0]
        # the paper's brackets are changes from the exact value at rest, 0.1 %
        for side, zeta_paper, zeta_ours in (("lower", entry.zeta400[0], p.zeta_lower),
                                            ("upper", entry.zeta400[1], p.zeta_upper)):
            rows.append(Row(f"{label}: damping change of the {side} resonance at 400 km/h",
                            round(_change_pct(zeta_paper, 1e-3)),
                            _change_pct(zeta_ours, p.zeta0), "%", "Table 2 (bracketed)",
                            check=DAMPING_CHANGE_CHECK, group=GROUP))
    return rows


def table2_html(table2, pairs: dict, rows: list[Row]) -> str:
    """Table 2 as the paper lays it out, ours under each of its lines.

    Each mode has a line per resonance (lower, upper; one for ``m = 0``), the paper's above
    ours; the splits and damping changes the paper brackets are in brackets.  ``rows`` are
    :func:`table2_rows` of the same arguments; their verdicts mark the cells they judge (a tick:
    reproduced, a cross: not reproduced).
    """
    verdict = {r.quantity: r.verdict for r in rows}

    def mark(quantity: str) -> str:
        if quantity not in verdict:
            return ""
        return (" <span class='ok'>&#10003;</span>" if verdict[quantity] == REPRODUCED
                else " <span class='bad'>&#10007;</span>")

    def line(cells: list[str]) -> str:
        return "<tr>" + "".join(f"<td class='num'>{c}</td>" for c in cells) + "</tr>"

    body = ["<table id='table2'><thead><tr><th>m</th><th></th>"
            "<th>natural freq. (Hz), 0 km/h</th><th>damping (%), 0 km/h</th>"
            "<th>resonance (Hz), 200 km/h</th><th>damping (%), 200 km/h</th>"
            "<th>resonance (Hz), 400 km/h</th><th>damping (%), 400 km/h</th></tr></thead>"
            "<tbody>"]
    for entry, ours in zip(table2, ours_for(table2, pairs), strict=True):
        label = f"Table 2, m = {entry.m}, {entry.f0_hz:g} Hz"
        sides = ((0, "lower"), (1, "upper")) if entry.m else ((0, "lower"),)
        for i, side in sides:
            paper_cells = [str(entry.m) if i == 0 else "", "paper",
                           f"{entry.f0_hz:g}" if i == 0 else "",
                           f"{100 * entry.zeta0:.3f}" if i == 0 else ""]
            our_cells = ["", "wheelrail",
                         f"{ours[400.0].f0_hz:.1f}{mark(label + ': natural frequency at rest')}"
                         if i == 0 else "",
                         f"{100 * ours[400.0].zeta0:.3f}" if i == 0 else ""]
            for kmh, f_paper, z_paper in ((200.0, entry.f200_hz, entry.zeta200),
                                          (400.0, entry.f400_hz, entry.zeta400)):
                o = ours[kmh]
                f_ours = (o.f_lower_hz, o.f_upper_hz)[i]
                z_ours = (o.zeta_lower, o.zeta_upper)[i]
                if i == 1:  # the paper brackets the split on the upper line
                    paper_cells.append(f"{f_paper[1]:g} ({f_paper[1] - f_paper[0]:g})")
                    our_cells.append(f"{f_ours:.1f} ({o.f_upper_hz - o.f_lower_hz:.1f})"
                                     + mark(f"{label}: split at {kmh:.0f} km/h"))
                else:
                    resonance = " (m = 0 does not split)" if entry.m == 0 and kmh == 400.0 else ""
                    paper_cells.append(f"{f_paper[0]:g}")
                    our_cells.append(f"{f_ours:.1f}" + mark(
                        f"{label}: resonance at 400 km/h{resonance}") if resonance
                        else f"{f_ours:.1f}")
                paper_cells.append(f"{100 * z_paper[i]:.3f} "
                                   f"({_change_pct(z_paper[i], 1e-3):+.0f} %)")
                our_cells.append(
                    f"{100 * z_ours:.3f} ({_change_pct(z_ours, o.zeta0):+.1f} %)"
                    + (mark(f"{label}: damping change of the {side} resonance at 400 km/h")
                       if kmh == 400.0 else ""))
            body += [line(paper_cells).replace("<tr>", "<tr class='paper'>"),
                     line(our_cells).replace("<tr>", "<tr class='ours'>")]
    body.append("</tbody></table>")
    return "\n".join(body)
