"""The documentation builds without a warning (broken links, bad docstrings, missing pages)."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.skipif(shutil.which("mkdocs") is None,
                    reason="mkdocs is not installed (pip install -e '.[test]')")
def test_docs_build_strictly(tmp_path):
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}
    run = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "-q", "-d", str(tmp_path / "site")],
        cwd=ROOT, capture_output=True, text=True, env=env, timeout=600,
    )
    assert run.returncode == 0, run.stderr[-3000:]
    for page in ("index", "concepts", "model", "validation", "api", "cli", "scenarios",
                 "architecture"):
        assert (tmp_path / "site" / ("index.html" if page == "index" else f"{page}/index.html")
                ).exists()


def test_docs_never_send_a_reader_to_files_they_do_not_have():
    for path in [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]:
        text = path.read_text()
        for word in ("MODEL.md", "API.md", "ARCHITECTURE.md", "../shared"):
            assert word not in text, f"{path.name} mentions {word}"
