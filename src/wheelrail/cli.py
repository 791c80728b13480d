"""Command line (Typer + Rich): ``wheelrail run``.

Until the interaction solver exists, ``run`` computes the default case's receptances and Green's
functions (paper Sections 3.2-3.4: Figs. 4, 6, 7 and the wheelset figures' key numbers), writes
the figures and ``summary.json`` into ``--out`` and prints the key numbers.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

app = typer.Typer(add_completion=False, no_args_is_help=False,
                  help="Wheel-rail forces at high speed with moving Green's functions.")
console = Console()


@app.callback()
def _main() -> None:
    """wheelrail command line."""


@app.command()
def run(
    out: Annotated[Path, typer.Option("--out", help="output folder")] = Path("wheelrail-out"),
    speed_kmh: Annotated[float, typer.Option("--speed", help="train speed, km/h")] = 400.0,
    df_hz: Annotated[
        float, typer.Option("--df", help="frequency step of the rail Green's function, Hz")
    ] = 0.5,
    rigid: Annotated[
        bool, typer.Option("--rigid", help="rigid wheelset instead of the FE model")
    ] = False,
) -> None:
    """Compute the default case's receptances and Green's functions; write figures + summary."""
    import wheelrail as wr
    from wheelrail.post.figures import track_figures

    speed = speed_kmh / 3.6
    with console.status("building the wheelset model (cached after the first run)"):
        ws = wr.Wheelset.rigid() if rigid else wr.Wheelset.paper()
        ws.natural_frequencies(0.0)
    with console.status("rail Green's function and receptances (cached after the first run)"):
        numbers = track_figures(out, speed, df_hz=df_hz, wheelset=ws)
    with console.status("wheelset Green's functions"):
        wg = wr.wheelset_greens_functions(ws, speed)
        numbers["wheelset"] = {
            "mass_kg": ws.mass,
            "radius_m": ws.radius,
            "contact_modes_below_4kHz": len(wg.modes.f_hz),
            "first_resonances_hz": [round(float(f), 1) for f in sorted(wg.modes.f_hz)[:4]],
        }
    (out / "summary.json").write_text(json.dumps(numbers, indent=2))
    _print(numbers, out)


def _print(numbers: dict, out: Path) -> None:
    table = Table(title="wheelrail: receptances and Green's functions")
    table.add_column("quantity")
    table.add_column("value")
    f4 = numbers["fig4"]
    table.add_row("rail-on-pad peak, stationary (Hz)", str(f4["rail_on_pad_peak_hz"]))
    table.add_row("pinned-pinned peak, stationary (Hz)", str(f4["pinned_pinned_peak_hz"]))
    table.add_row("rail-on-pad peak, moving (Hz)", str(f4["rail_on_pad_peak_moving_hz"]))
    table.add_row("pinned-pinned split, moving (Hz)", str(f4["pinned_pinned_split_moving_hz"]))
    table.add_row("P2 crossing, wheel vs rail (Hz)", str(f4.get("p2_crossing_hz")))
    for key, label in (("fig6", "x' = 0"), ("fig7", "x' = 5 m")):
        g = numbers[key]
        table.add_row(f"G^R peak, {label} (m/(N s))", f"{g['peak']:.3e} at {g['peak_tau_s']:.4f} s")
        for name, value in g["spectrum_features_hz"].items():
            table.add_row(f"G^R spectrum, {label}: {name.replace('_', ' ')} (Hz)", str(value))
    w = numbers["wheelset"]
    table.add_row("wheelset mass (kg)", f"{w['mass_kg']:.1f}")
    table.add_row("first wheelset resonances (Hz)", str(w["first_resonances_hz"]))
    console.print(table)
    console.print(f"figures and summary.json written to {out}/")
