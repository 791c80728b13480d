"""Draw the figures of the flexible wheelset: the paper's Figs. 3, 5 and the wheel curves of 4.

They are the FE mesh (Fig. 3), the receptances at the contact point for loads at the contact
points and at the axle boxes at 400 km/h (Fig. 5), and the wheel curves of Fig. 4 (contact
receptance at rest and at 400 km/h).  ``wheelrail paper`` draws them too, with every other figure
of the paper.

Run: ``python examples/wheelset_figures.py [OUT_DIR]`` (default ``./wheelset-figures``); writes
``fig3_mesh.png``, ``fig5_receptances_400kmh.png`` and ``fig4_wheel_receptance.png``.
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import wheelrail as wr  # noqa: E402
from wheelrail.report import wheelset_figures as wf  # noqa: E402

if __name__ == "__main__":
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "wheelset-figures")
    out.mkdir(parents=True, exist_ok=True)
    ws = wr.Wheelset.paper()
    wf.mesh_figure(ws, out / "fig3_mesh.png")
    wf.receptance_figure(ws, out / "fig5_receptances_400kmh.png")
    wf.wheel_curves_figure(ws, out / "fig4_wheel_receptance.png")
    print(f"figures written to {out}")
