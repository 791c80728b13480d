"""Command line (Typer + Rich): ``wheelrail run``, ``paper``, ``sweep`` and ``cache info|clear``.

``run`` simulates a scenario file (or, without one, the paper's rail indentation at 400 km/h
with the rotating flexible wheelset) and writes ``results.nc``, ``force.png``, ``spectrum.png``
and ``summary.json`` into ``--out``, then prints the summary as a table.  Every stage that can
take a while shows a spinner saying what it does, and says when a cached table was reused.
Anything that cannot work ends the command with one line on standard error, in the units it was
typed in, and exit status 2 (Ctrl-C: status 130); results files are written under temporary
names and renamed into place together at the end, so an interrupted run leaves no file that
looks complete.  Warnings are printed as one line each.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import tempfile
import time
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Annotated, NoReturn

import typer
from rich.console import Console
from rich.table import Table

from . import __version__, cache

app = typer.Typer(add_completion=False, no_args_is_help=False,
                  help="Wheel-rail forces at high speed with moving Green's functions.")
cache_app = typer.Typer(no_args_is_help=True,
                        help="Inspect or empty the on-disk cache of computed tables.")
app.add_typer(cache_app, name="cache")
console = Console()


def _show_version(value: bool) -> None:
    if value:
        typer.echo(f"wheelrail {__version__}")
        raise typer.Exit()


@app.callback()
def _main(
    version: Annotated[
        bool, typer.Option("--version", callback=_show_version, is_eager=True,
                           help="print the version and exit")
    ] = False,
) -> None:
    """Wheel-rail forces at high speed with moving Green's functions."""


@app.command()
def run(
    scenario_file: Annotated[
        Path | None,
        typer.Argument(help="scenario TOML file; none: the paper's rail indentation at 400 km/h",
                       show_default=False),
    ] = None,
    out: Annotated[Path, typer.Option("--out", help="output folder")] = Path("wheelrail-out"),
    fmt: Annotated[
        str, typer.Option("--format", help="export beside results.nc: nc (none), mat or csv")
    ] = "nc",
    speed_kmh: Annotated[
        float | None,
        typer.Option("--speed", help="train speed, km/h (replaces the scenario's)",
                     show_default=False),
    ] = None,
    quiet: Annotated[
        bool, typer.Option("--quiet", help="no progress and no summary table (errors only)")
    ] = False,
) -> None:
    """Simulate a scenario; write results.nc, force.png, spectrum.png and summary.json."""
    try:
        _run(scenario_file, out, fmt, speed_kmh, quiet)
    except KeyboardInterrupt:
        typer.echo(f"error: interrupted; nothing was written to {out} (the cache is intact)",
                   err=True)
        raise typer.Exit(code=130) from None


def _run(scenario_file: Path | None, out: Path, fmt: str, speed_kmh: float | None,
         quiet: bool) -> None:
    from . import results
    from .post import figures, plots

    if fmt not in results.FORMATS:
        _fail(f"--format {fmt}: unknown format; use one of {', '.join(results.FORMATS)}")
    if speed_kmh is not None and not (math.isfinite(speed_kmh) and speed_kmh > 0.0):
        _fail(f"--speed {speed_kmh:g} km/h: the train speed must be a finite number > 0 km/h")
    sc = _scenario(scenario_file, speed_kmh)
    _check_writable(out)
    try:
        plt = figures.pyplot()
    except ImportError as err:
        _fail(str(err))
    plt.switch_backend("Agg")  # files only: no window, whatever the user's default backend
    progress = Console(stderr=True, quiet=quiet)
    names = results.result_files(fmt) + ["force.png", "spectrum.png", "summary.json"]
    try:
        with _one_line_warnings():
            res = _simulate(sc, progress)
            with progress.status("force spectra, summary and figures"), \
                    results.staged([out / name for name in names]) as temporaries:
                staged = dict(zip(names, temporaries, strict=True))
                spectra = results.spectra(sc, res)
                numbers = results.summary(res, spectra)
                for name in results.result_files(fmt):
                    results.WRITERS[name](res, staged[name])
                impact = results.spectrum_settings(sc)["window"] == "exponential"
                plots.plot_force(res, staged["force.png"], impact=impact)
                plots.plot_spectrum(spectra, res, staged["spectrum.png"],
                                    f_max_hz=min(2500.0, sc.f_max_hz))
                results.write_json(numbers, staged["summary.json"])
    except ValueError as err:
        _fail(str(err))
    except OSError as err:
        _fail(f"--out {out}: cannot write the results ({err.strerror or err})")
    if not quiet:
        _print_summary(numbers, out, names)


def _scenario(scenario_file: Path | None, speed_kmh: float | None):
    """Build the scenario to run (the file's, or the paper's indentation case) at ``--speed``."""
    from .scenario_file import load_scenario

    try:
        sc = _paper_indentation() if scenario_file is None else load_scenario(scenario_file)
    except ValueError as err:
        _fail(str(err))
    if speed_kmh is None:
        return sc
    try:
        return dataclasses.replace(sc, speed=speed_kmh / 3.6)
    except ValueError as err:
        _fail(f"{err} (from --speed {speed_kmh:g} km/h = {speed_kmh / 3.6:.6g} m/s)")


def _paper_indentation():
    """Return the paper's Section 4.3 case: a 0.35 mm x 60 mm indentation mid-span in bay 75."""
    import wheelrail as wr

    track = wr.Track.paper()
    spacing = track.sleeper_spacing
    dent = wr.Indentation(depth=0.35e-3, length=0.06, start=75.5 * spacing - 0.03)
    return wr.Scenario(track=track, speed=400 / 3.6, distance=150 * spacing,
                       wheelsets=[wr.Axle(wheelset=wr.Wheelset.paper(), roughness=[dent])])


def _simulate(sc, progress: Console):
    """Build the tables a run needs, each under its own spinner, then step through time."""
    import wheelrail as wr

    caching = cache.cache_dir() is not None
    if caching:
        # Built here under their own spinners and stored in the cache, from which the solver
        # loads them again; with caching off the solver builds them itself, once.
        n_freq = round(sc.f_max_hz / sc.df_hz)
        _stage(progress, "rail-greens",
               f"rail Green's function: {n_freq} frequency steps of {sc.df_hz:g} Hz up to"
               f" {sc.f_max_hz:g} Hz, {2 * sc.harmonics + 1} harmonics, {len(sc.offsets)}"
               " offset(s)",
               lambda: wr.rail_greens_function(sc.track, speed=sc.speed, offsets=sc.offsets,
                                               f_max_hz=sc.f_max_hz, df_hz=sc.df_hz,
                                               harmonics=sc.harmonics))
        models = {axle.wheelset.to_toml(): axle.wheelset for axle in sc.wheelsets
                  if axle.wheelset.kind == "flexible"}
        for number, model in enumerate(models.values(), start=1):
            _stage(progress, "wheelset-fe",
                   f"flexible wheelset model {number} of {len(models)}: finite elements and"
                   f" modes up to {sc.f_max_hz:g} Hz",
                   lambda model=model: model.natural_frequencies(0.0, f_max_hz=sc.f_max_hz))
    what = (f"time stepping: {sc.n_steps} steps of {sc.dt * 1e6:g} us, {len(sc.wheelsets)}"
            f" wheelset(s) over {sc.distance:g} m")
    if not caching:
        what += " (caching is off: the Green's functions are built first)"
    started = time.perf_counter()
    with progress.status(what):
        res = wr.simulate(sc)
    progress.print(f"[green]done[/green] {what} in {time.perf_counter() - started:.1f} s",
                   soft_wrap=True)
    return res


def _stage(progress: Console, kind: str, what: str, work) -> None:
    """Run ``work`` under a spinner and say whether it computed the ``kind`` table or reused it."""
    before = cache.cache_info().kinds.get(kind)
    started = time.perf_counter()
    with progress.status(what):
        work()
    elapsed = time.perf_counter() - started
    after = cache.cache_info().kinds.get(kind)
    built = (after.entries if after else 0) > (before.entries if before else 0)
    how = f"computed in {elapsed:.1f} s and cached" if built else (
        f"reused from the cache ({elapsed:.1f} s)")
    progress.print(f"[green]done[/green] {what}: {how}", soft_wrap=True)


@app.command()
def paper(
    out: Annotated[Path, typer.Option("--out", help="output folder")] = Path("wheelrail-paper"),
    quick: Annotated[
        bool, typer.Option("--quick", help="a preview: rigid wheelset, no FE figures")
    ] = False,
) -> None:
    """Every case and figure of the paper, with index.html and a table against its numbers."""
    from .report import build_paper_report

    _check_writable(out)
    start = time.perf_counter()
    try:
        with _one_line_warnings(), Console(stderr=True).status("paper report") as status:
            index = build_paper_report(out, progress=lambda message: status.update(message),
                                       quick=quick)
    except ValueError as err:
        _fail(str(err))
    except KeyboardInterrupt:
        typer.echo("error: interrupted; the report is incomplete", err=True)
        raise typer.Exit(code=130) from None
    console.print(f"wrote {index} in {time.perf_counter() - start:.0f} s")


@app.command()
def sweep(
    sweep_file: Annotated[Path, typer.Argument(help="sweep TOML file", show_default=False)],
    scheduler: Annotated[
        str | None,
        typer.Option("--scheduler", help="address of a running Dask scheduler "
                     "(default: a local cluster)", show_default=False),
    ] = None,
    out: Annotated[Path, typer.Option("--out", help="output folder")] = Path("wheelrail-sweep"),
) -> None:
    """Run a parameter study on Dask: sweep.nc and peak_force.png, one row per combination."""
    from rich.progress import Progress

    from .sweep import RESULTS_NAME, run_sweep

    _check_writable(out)
    try:
        with _one_line_warnings(), Progress(console=Console(stderr=True), transient=True) as bar:
            task = bar.add_task("simulations", total=None)
            run_sweep(sweep_file, scheduler=scheduler, out=out,
                      progress=lambda done, total: bar.update(task, completed=done, total=total))
    except ValueError as err:
        _fail(str(err))
    except KeyboardInterrupt:
        typer.echo(f"error: interrupted; nothing was written to {out}", err=True)
        raise typer.Exit(code=130) from None
    console.print(f"wrote {out / RESULTS_NAME}")


@cache_app.command("info")
def cache_info() -> None:
    """Show the cache folder and its entries by kind, with their sizes."""
    try:
        info = cache.cache_info()
    except OSError as err:
        _fail(f"cannot read the cache folder: {err}")
    if info.folder is None:
        console.print(f"caching is off ({cache.ENV_VAR}=off)")
        return
    console.print(f"cache folder: {info.folder}", soft_wrap=True)
    table = Table()
    table.add_column("kind")
    table.add_column("entries", justify="right")
    table.add_column("size", justify="right")
    for kind, usage in info.kinds.items():
        table.add_row(kind, str(usage.entries), _size(usage.size_bytes))
    table.add_row("total", str(info.entries), _size(info.size_bytes), style="bold")
    console.print(table)
    if info.temporary_files:
        console.print(f"{info.temporary_files} temporary file(s) of running or killed writers")


@cache_app.command("clear")
def cache_clear() -> None:
    """Remove every cached table (other files in the folder are kept)."""
    folder = cache.cache_dir()
    if folder is None:
        console.print(f"caching is off ({cache.ENV_VAR}=off): nothing to clear")
        return
    try:
        removed, freed = cache.clear_cache()
    except OSError as err:
        _fail(f"cannot clear the cache folder {folder}: {err}")
    console.print(f"removed {removed} file(s), {_size(freed)}, from {folder}", soft_wrap=True)


def _fail(message: str) -> NoReturn:
    """End the command with ``message`` as one line on standard error and exit status 2."""
    typer.echo("error: " + " ".join(message.split()), err=True)
    raise typer.Exit(code=2)


def _check_writable(out: Path) -> None:
    try:
        out.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=out):
            pass
    except OSError as err:
        _fail(f"--out {out}: cannot write there ({type(err).__name__}: {err.strerror or err})")


@contextlib.contextmanager
def _one_line_warnings() -> Iterator[None]:
    def show(message, category, filename, lineno, file=None, line=None):
        typer.echo(f"warning: {' '.join(str(message).split())}", err=True)

    with warnings.catch_warnings():
        warnings.showwarning = show
        yield


def _size(n_bytes: int) -> str:
    return f"{n_bytes / 1e6:.1f} MB"


def _print_summary(numbers: dict, out: Path, names: list[str]) -> None:
    table = Table(title=f"wheelrail run at {numbers['speed_kmh']:.4g} km/h: contact force")
    for column in ("wheelset", "peak kN @ x m", "min kN @ x m", "no contact", "top lines Hz"):
        table.add_column(column, justify="right", no_wrap=True)
    for ws in numbers["wheelsets"]:
        lines = ", ".join(f"{line['freq_hz']:.0f}" for line in ws["spectral_lines"][:3])
        table.add_row(str(ws["wheelset"]),
                      f"{ws['peak_force_n'] / 1e3:.1f} @ {ws['peak_force_position_m']:.2f}",
                      f"{ws['min_force_n'] / 1e3:.1f} @ {ws['min_force_position_m']:.2f}",
                      f"{ws['contact_loss_m'] * 1e3:.1f} mm", lines or "-")
    console.print(table)
    console.print(f"written to {out}/: {', '.join(names)}", soft_wrap=True)
