"""Command line: ``wheelrail run`` writes its figures and summary and prints the key numbers."""

import json

from typer.testing import CliRunner

from wheelrail.cli import app


def test_run_writes_figures_and_summary(tmp_path):
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["run", "--out", str(out), "--df", "8", "--rigid"])
    assert result.exit_code == 0, result.output
    for name in ("fig4_receptances.png", "fig6_rail_greens_x0.png", "fig7_rail_greens_x5.png"):
        assert (out / name).stat().st_size > 10_000
    summary = json.loads((out / "summary.json").read_text())
    # paper Fig. 4 / Section 3.3: rail-on-pad ~190 Hz, pinned-pinned ~940 Hz, split ~858/1028 Hz
    assert 170 < summary["fig4"]["rail_on_pad_peak_hz"][0] < 210
    assert 900 < summary["fig4"]["pinned_pinned_peak_hz"][0] < 980
    low, high = summary["fig4"]["pinned_pinned_split_moving_hz"]
    assert abs(low - 858) < 25 and abs(high - 1028) < 25
    assert "pinned-pinned" in result.output
