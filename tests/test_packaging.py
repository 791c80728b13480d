"""Packaging: what the wheel carries, what the package declares, and the wheel installed on its own.

The slow test builds the wheel, installs it (not editable) into a fresh virtual environment and,
from a folder outside the repository, runs the command line and a few fast test modules against
the installed copy, so a file missing from the wheel or an import that only works from ``src/``
shows up here and not on a user's machine.
"""

import ast
import importlib.metadata
import json
import os
import re
import site
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import numpy as np
import pytest

import wheelrail

REPO = Path(__file__).resolve().parents[1]
PYPROJECT = tomllib.loads((REPO / "pyproject.toml").read_text())

#: Declared now for code being written: the solver's results are xarray datasets written with
#: h5netcdf, and the front end writes TOML with tomlkit.
#: Declared but not imported by name: h5netcdf and h5py are the netCDF backend xarray loads.
DECLARED_AHEAD_OF_USE = {"xarray", "h5netcdf", "h5py", "tomlkit"}

#: Fast test modules that run against the installed wheel.
INSTALLED_TESTS = ("conftest.py", "test_cache.py", "test_cli.py")


def _normalise(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _requirement_name(requirement: str) -> str:
    return _normalise(re.match(r"[A-Za-z0-9_.-]+", requirement).group())


def _third_party_imports() -> set[str]:
    """Distribution names of every third-party module that ``src/wheelrail`` imports."""
    modules = set()
    for path in (REPO / "src" / "wheelrail").rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                modules.update(alias.name.split(".")[0] for alias in node.names)
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                modules.add(node.module.split(".")[0])
    modules -= set(sys.stdlib_module_names) | {"wheelrail"}
    distributions = importlib.metadata.packages_distributions()
    return {_normalise(distributions.get(m, [m])[0]) for m in modules}


def test_every_import_is_declared_and_every_dependency_imported():
    project = PYPROJECT["project"]
    required = {_requirement_name(r) for r in project["dependencies"]}
    extras = project["optional-dependencies"]
    optional = {_requirement_name(r) for name in ("plot", "sweep", "ema") for r in extras[name]}
    imported = _third_party_imports()
    assert imported <= required | optional, "imported but not declared"
    assert required - imported <= DECLARED_AHEAD_OF_USE, "declared but never imported"
    assert optional <= imported


def test_version_has_one_source():
    assert PYPROJECT["project"]["dynamic"] == ["version"]
    assert "version" not in PYPROJECT["project"]
    # the leaf module every other module reads the version from (no import back up the package)
    assert PYPROJECT["tool"]["hatch"]["version"]["path"] == "src/wheelrail/_version.py"
    assert "__version__ =" not in (REPO / "src" / "wheelrail" / "__init__.py").read_text()
    assert re.fullmatch(r"\d+\.\d+\.\d+(\S*)", wheelrail.__version__)
    assert not re.search(r"^version:", (REPO / "CITATION.cff").read_text(), re.MULTILINE)


def test_ci_runs_exactly_the_readme_test_command():
    readme = (REPO / "README.md").read_text()
    (command,) = [line.split("  #")[0].strip() for line in readme.splitlines()
                  if line.startswith('pip install -e ".[test]"')]
    ci_lines = [line for line in (REPO / ".ci" / "run").read_text().splitlines()
                if line and not line.startswith(("#", "set ", "cd "))]
    assert ci_lines == [command]
    assert "mypy src" in command and "python -m pytest" in command


def test_citation_names_the_paper():
    text = (REPO / "CITATION.cff").read_text()
    assert "cff-version: 1.2.0" in text
    assert ("Dynamic wheel-rail interaction at high speed based on time-domain moving Green's "
            "functions") in text
    for family in ("Zhang", "Cheng", "Sheng", "Thompson"):
        assert f"family-names: {family}" in text


#: Loaded only by the functions that need them: plotting, distributed sweeps, peak finding and
#: the EMA fit, result datasets (xarray and the pandas it brings), spline interpolation.
LAZY_MODULES = ("matplotlib", "dask", "distributed", "scipy.signal", "scipy.optimize",
                "scipy.interpolate", "scipy.stats", "xarray", "pandas", "gmsh", "sdypy", "pyuff",
                "typer", "rich")


def test_import_leaves_heavy_optional_modules_unloaded():
    code = ("import sys, wheelrail; "
            f"print(' '.join(m for m in {LAZY_MODULES!r} if m in sys.modules))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True, timeout=120)
    assert result.stdout.split() == []



def test_missing_ema_extra_says_what_to_install(monkeypatch, tmp_path):
    from wheelrail.paper import frequency_grid
    from wheelrail.wheelset import ModeTable, identify_modes, read_frf

    for module in ("pyuff", "sdypy"):
        monkeypatch.setitem(sys.modules, module, None)  # as if not installed
    with pytest.raises(ImportError, match=re.escape("pip install 'wheelrail[ema]'")):
        read_frf(tmp_path / "measured.uff")
    grid = frequency_grid()
    table = ModeTable([340.0], [1e-3], [1e-9 * (2 * np.pi * 340.0) ** 2])
    with pytest.raises(ImportError, match=re.escape("pip install 'wheelrail[ema]'")):
        identify_modes(grid, table.receptance(grid))

def _see_the_running_environment(python: Path) -> None:
    """Let the venv of ``python`` import the packages of the environment running the tests.

    ``venv --system-site-packages`` would show the base interpreter's packages, which are not
    this environment's when the tests run in a virtual environment.  The paths are appended as
    plain ``.pth`` lines, so the ``.pth`` files inside them (the editable install of this source
    tree among them) are not run: the venv sees the dependencies, not the source tree.
    """
    inner = _run([str(python), "-c", "import site; print(site.getsitepackages()[0])"],
                 cwd=python.parent, env=None).stdout.strip()
    outer = [*site.getsitepackages(), site.getusersitepackages()]
    (Path(inner) / "_running_environment.pth").write_text("\n".join(outer) + "\n")


def _run(args, *, cwd, env, check=True, timeout=600):
    result = subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True,
                            timeout=timeout)
    if check:
        assert result.returncode == 0, f"{args}\n{result.stdout}\n{result.stderr}"
    return result


@pytest.mark.slow
def test_wheel_installs_and_runs_on_its_own(tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    env["WHEELRAIL_CACHE_DIR"] = str(tmp_path / "cache")
    dist, venv, elsewhere = tmp_path / "dist", tmp_path / "venv", tmp_path / "elsewhere"
    elsewhere.mkdir()

    # build from the source tree with the installed hatchling: no download needed
    _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation",
          "--wheel-dir", str(dist), str(REPO)], cwd=tmp_path, env=env)
    (wheel,) = dist.glob("wheelrail-*.whl")
    with zipfile.ZipFile(wheel) as archive:
        names = archive.namelist()
        metadata = archive.read(next(n for n in names if n.endswith(".dist-info/METADATA")))
    assert "wheelrail/py.typed" in names and "wheelrail/__main__.py" in names
    assert any(re.fullmatch(r"wheelrail-[^/]+\.dist-info/licenses/LICENSE", n) for n in names)
    assert not any(n.startswith("tests/") or "__pycache__" in n for n in names)
    assert f"Version: {wheelrail.__version__}\n" in metadata.decode()

    # a fresh environment that sees the installed dependencies but not this source tree
    _run([sys.executable, "-m", "venv", "--without-pip", str(venv)], cwd=tmp_path, env=env)
    python = venv / "bin" / "python"
    _see_the_running_environment(python)
    _run([sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps",
          "--no-index", str(wheel)], cwd=elsewhere, env=env)
    where = _run([str(python), "-c", "import wheelrail; print(wheelrail.__file__)"],
                 cwd=elsewhere, env=env).stdout.strip()
    assert Path(where).is_relative_to(venv), where

    help_text = _run([str(python), "-m", "wheelrail", "--help"], cwd=elsewhere, env=env).stdout
    assert "run" in help_text and "cache" in help_text
    command = str(venv / "bin" / "wheelrail")
    a_file = elsewhere / "a-file"
    a_file.write_text("")
    for args in (["--out", str(a_file)], ["--format", "xls", "--out", str(elsewhere / "x")]):
        failed = _run([command, "run", *args], cwd=elsewhere, env=env, check=False, timeout=120)
        assert failed.returncode == 2, failed.stderr
        (line,) = failed.stderr.strip().splitlines()
        assert line.startswith("error: ") and "Traceback" not in failed.stdout
    scenario = elsewhere / "short.toml"
    scenario.write_text('speed_kmh = 400.0\ndistance = 7.8\ndf_hz = 4.0\n'
                        '[[wheelsets]]\nwheelset = "rigid"\n')
    _run([command, "run", str(scenario), "--out", str(elsewhere / "out")], cwd=elsewhere, env=env)
    summary = json.loads((elsewhere / "out" / "summary.json").read_text())
    assert len(summary["wheelsets"]) == 1
    assert (elsewhere / "out" / "results.nc").exists()
    info = _run([command, "cache", "info"], cwd=elsewhere, env=env).stdout
    assert "rail-greens" in info

    # fast tests against the installed copy, from outside the repository
    tests = elsewhere / "tests"
    tests.mkdir()
    for name in INSTALLED_TESTS:
        (tests / name).write_text((REPO / "tests" / name).read_text())
    check_origin = (
        "import sys, pytest, wheelrail; from pathlib import Path; "
        f"assert Path(wheelrail.__file__).is_relative_to({str(venv)!r}), wheelrail.__file__; "
        "sys.exit(pytest.main(['-q', '-p', 'no:cacheprovider', 'tests']))"
    )
    _run([str(python), "-c", check_origin], cwd=elsewhere, env=env)
