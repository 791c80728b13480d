"""``index.html``: the figures and the comparison table, one self-contained page."""

from __future__ import annotations

import html
from pathlib import Path
from typing import TYPE_CHECKING

from .table import NOT_COMPARABLE, NOT_REPRODUCED, REPRODUCED, Row

if TYPE_CHECKING:
    from .build import Shown

_STYLE = """
body { font-family: sans-serif; max-width: 1100px; margin: 2em auto; color: #222; }
table { border-collapse: collapse; font-size: 0.9em; }
td, th { border: 1px solid #bbb; padding: 3px 8px; }
th { background: #eee; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
figure { margin: 1.5em 0; }
img { max-width: 100%; border: 1px solid #ddd; }
tr.reproduced td.verdict { background: #dfd; }
tr.not-reproduced td.verdict { background: #fdd; }
tr.not-comparable td.verdict { color: #777; }
tr.ours td { color: #05a; }
span.ok { color: #080; } span.bad { color: #c00; }
figure.absent { color: #777; font-style: italic; }
"""

# Written into the page after load so that a headless browser's DOM dump shows whether each
# image decoded (naturalWidth > 0) and how many table rows there are.
_IMAGE_CHECK = """
window.addEventListener('load', function () {
  var imgs = document.querySelectorAll('img');
  var out = [];
  imgs.forEach(function (im) { out.push(im.getAttribute('src') + '=' + im.naturalWidth); });
  var report = document.getElementById('load-report');
  report.setAttribute('data-images', out.join(' '));
  report.setAttribute('data-rows',
    document.querySelectorAll('#comparison tbody tr').length);
  report.setAttribute('data-loaded', 'yes');
});
"""


def _cell(value) -> str:
    if value is None:
        return "-"
    if isinstance(value, str):
        return html.escape(value)
    return f"{value:.5g}"


def _summary(counts: dict[str, dict[str, int]]) -> str:
    items = []
    for group, c in counts.items():
        items.append(f"<li><b>{html.escape(group)}</b>: {c[REPRODUCED]} reproduced, "
                     f"{c[NOT_REPRODUCED]} not reproduced, {c[NOT_COMPARABLE]} not comparable "
                     f"({c['restate inputs']} of them restate inputs)</li>")
    return "<ul id='summary'>" + "".join(items) + "</ul>"


def write_index(out: Path, figures: list[Shown], rows: list[Row],
                counts: dict[str, dict[str, int]], *, elapsed_s: float, quick: bool,
                notes: list[str], table2: str = "") -> Path:
    """Write ``out/index.html``; return its path.

    The page holds the summary of the verdicts (``counts``, from :func:`.table.summary`), the
    comparison ``rows`` (Table 2's rows only through ``table2``, their layout as the paper's),
    and the figures in the paper's order (absent ones with the reason).
    """
    body = ["<h1>wheelrail: the cases and figures of Zhang, Cheng, Sheng &amp; Thompson</h1>",
            "<p><i>Dynamic wheel-rail interaction at high speed based on time-domain moving "
            "Green's functions</i>, computed with wheelrail"
            + (" (quick build: rigid wheelset)" if quick else "") + ".</p>",
            "<h2>Summary: the paper's findings, reproduced or not</h2>", _summary(counts),
            "<ul>" + "".join(f"<li>{html.escape(n)}</li>" for n in notes) + "</ul>",
            "<h2>Every finding the paper states, and ours</h2>",
            '<table id="comparison"><thead><tr><th>quantity</th><th>paper</th>'
            "<th>wheelrail</th><th>unit</th><th>difference</th><th>verdict</th>"
            "<th>criterion</th><th>note</th></tr></thead><tbody>"]
    for row in rows:
        if table2 and row.group == "Table 2":
            continue
        body.append(f"<tr class='{row.verdict.replace(' ', '-')}'>"
                    f"<td>{html.escape(row.quantity)}</td><td class='num'>"
                    f"{_cell(row.paper)}</td><td class='num'>{_cell(row.ours)}</td>"
                    f"<td>{html.escape(row.unit)}</td><td class='num'>{row.difference}</td>"
                    f"<td class='verdict'>{row.verdict}</td>"
                    f"<td>{html.escape(row.criterion)}</td>"
                    f"<td>{html.escape(row.note)}</td></tr>")
    body.append("</tbody></table>")
    if table2:
        body += ["<h2>Table 2: the wheelset's modes and their damping ratios</h2>",
                 "<p>The paper's lines in black, ours in blue under each. In brackets: the split "
                 "of each pair (on its upper line) and the change of each damping ratio from "
                 "the value at rest. A tick or cross marks each counted cell: the natural "
                 "frequency (within 2 %), the splits (within 10 %) and the damping changes at "
                 "400 km/h (within 2 points). Ours is the mode of the same order nearest the "
                 "paper's at rest.</p>", table2]
    body.append("<h2>Figures, in the paper's order</h2>")
    for shown in figures:
        if shown.file is None:
            body.append(f"<figure class='absent'><figcaption>{html.escape(shown.caption)}"
                        "</figcaption></figure>")
            continue
        body.append(f'<figure><img src="{html.escape(shown.file)}" '
                    f'alt="{html.escape(shown.caption)}">'
                    f"<figcaption>{html.escape(shown.caption)}</figcaption></figure>")
    body.append(f'<p id="load-report">Built in {elapsed_s:.0f} s.</p>')
    page = ("<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
            "<title>wheelrail paper report</title>"
            f"<style>{_STYLE}</style><script>{_IMAGE_CHECK}</script></head><body>"
            + "\n".join(body) + "</body></html>\n")
    index = out / "index.html"
    index.write_text(page, encoding="utf-8")
    return index
