"""``index.html``: the figures and the comparison table, one self-contained page."""

from __future__ import annotations

import html
from pathlib import Path

from .table import Row

_STYLE = """
body { font-family: sans-serif; max-width: 1100px; margin: 2em auto; color: #222; }
table { border-collapse: collapse; font-size: 0.9em; }
td, th { border: 1px solid #bbb; padding: 3px 8px; }
th { background: #eee; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
figure { margin: 1.5em 0; }
img { max-width: 100%; border: 1px solid #ddd; }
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


def write_index(out: Path, figures: list[tuple[str, str]], rows: list[Row], *,
                elapsed_s: float, quick: bool, notes: list[str]) -> Path:
    """Write ``out/index.html`` with the figures and the comparison ``rows``; return its path.

    The figures are ``(file, caption)`` pairs.
    """
    body = ["<h1>wheelrail: the cases and figures of Zhang, Cheng, Sheng &amp; Thompson</h1>",
            "<p><i>Dynamic wheel-rail interaction at high speed based on time-domain moving "
            "Green's functions</i>, computed with wheelrail"
            + (" (quick build: rigid wheelset)" if quick else "") + ".</p>",
            "<ul>" + "".join(f"<li>{html.escape(n)}</li>" for n in notes) + "</ul>",
            "<h2>Every number the paper states, and ours</h2>",
            '<table id="comparison"><thead><tr><th>quantity</th><th>paper</th>'
            "<th>wheelrail</th><th>unit</th><th>difference</th><th>note</th></tr></thead><tbody>"]
    for row in rows:
        body.append(f"<tr><td>{html.escape(row.quantity)}</td><td class='num'>"
                    f"{_cell(row.paper)}</td><td class='num'>{_cell(row.ours)}</td>"
                    f"<td>{html.escape(row.unit)}</td><td class='num'>{row.difference}</td>"
                    f"<td>{html.escape(row.note)}</td></tr>")
    body.append("</tbody></table><h2>Figures</h2>")
    for file, caption in figures:
        body.append(f'<figure><img src="{html.escape(file)}" alt="{html.escape(caption)}">'
                    f"<figcaption>{html.escape(caption)}</figcaption></figure>")
    body.append(f'<p id="load-report">Built in {elapsed_s:.0f} s.</p>')
    page = ("<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
            "<title>wheelrail paper report</title>"
            f"<style>{_STYLE}</style><script>{_IMAGE_CHECK}</script></head><body>"
            + "\n".join(body) + "</body></html>\n")
    index = out / "index.html"
    index.write_text(page, encoding="utf-8")
    return index
