"""Draw the paper's track figures: Fig. 4 and Figs. 6 and 7.

Fig. 4 shows the rail and wheel receptances; Figs. 6 and 7 the rail's moving Green's function at
x' = 0 and 5 m, 400 km/h, and its spectra at 2 Hz.

Run: ``python examples/track_figures.py [OUT_DIR]`` (default ``./track-figures``); prints the key
numbers the figures show.  The same figures come from ``wheelrail run``.
"""

import json
import sys
from pathlib import Path

import wheelrail as wr
from wheelrail.post.figures import track_figures

if __name__ == "__main__":
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "track-figures")
    numbers = track_figures(out, wr.paper.SPEED, wheelset=wr.Wheelset.paper())
    print(json.dumps(numbers, indent=2))
