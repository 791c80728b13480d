"""Timings of the flexible-wheelset chain, stage by stage, with the work sizes.

Stages: gmsh mesh; FE matrices of every order (stiffness, mass, Coriolis, spin softening,
prestress solve and stress stiffening); modal reduction per order; poles at 400 km/h;
receptances ``Q^W`` and ``Q^O`` on the paper's grid (0.5 Hz from 10 to 2000 Hz, 1 Hz from 2000
to 4000 Hz). Then the whole chain through :class:`FlexibleWheelset` from a cold cache and again
from the on-disk cache, and the cold build in a fresh process with one and with two BLAS threads
(``wheelset.flexible.BUILD_BLAS_THREADS``, applied with ``threadpoolctl``; the sparse
factorisations and ARPACK call BLAS).

Run: ``python benchmarks/bench_wheelset.py``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import textwrap

from _timing import clock

from wheelrail import paper
from wheelrail.wheelset import FlexibleWheelset, WheelsetGeometry, flexible
from wheelrail.wheelset.fe import AxisymmetricFE
from wheelrail.wheelset.mesh import mesh_wheelset
from wheelrail.wheelset.rotating import order_poles, receptance_from_poles, reduce_order

SPEED = paper.kmh_to_ms(400.0)
GRID = paper.frequency_grid()


def staged(ws: FlexibleWheelset) -> None:
    g: WheelsetGeometry = ws.geometry
    mesh = clock("mesh (gmsh, quadratic triangles)", lambda: mesh_wheelset(g, ws.mesh_size))
    fe = AxisymmetricFE(mesh, ws.young, ws.poisson, ws.density)

    def matrices():
        _ = fe.mass, fe.coriolis, fe.spin_softening
        for m in range(ws.orders + 1):
            fe.stiffness(m), fe.stress_stiffening(m)

    clock(f"FE matrices, orders 0..{ws.orders}", matrices)
    reds = clock(
        f"modal reduction (modes to {ws.f_cut_hz:.0f} Hz)",
        lambda: [reduce_order(fe, m, ws.f_cut_hz) for m in range(ws.orders + 1)],
    )
    omega = SPEED / g.rolling_radius
    sets = clock(
        "poles and residues at 400 km/h",
        lambda: [s for m, r in enumerate(reds)
                 for s in order_poles(r, m, omega, ws.loss_factor, ws.stress_stiffening)],
    )
    clock(
        f"Q^W and Q^O on the paper grid ({GRID.size} freqs)",
        lambda: [receptance_from_poles(sets, reds[1].rigid_factor(k), omega, GRID, k)
                 for k in ("contact", "axle")],
    )
    print(f"sizes: {mesh.n_nodes} nodes, {mesh.elements.shape[0]} 6-node triangles, "
          f"{fe.n_dofs} dofs per order, {2 * ws.orders + 1} orders, modes per order "
          f"{[len(r.lam) for r in reds]}, {GRID.size} frequencies")


def chain(ws_kwargs: dict) -> None:
    def run():
        ws = FlexibleWheelset(**ws_kwargs)
        return ws.receptance(GRID, speed=SPEED), ws.receptance(GRID, speed=SPEED, load="axle")

    os.environ["WHEELRAIL_CACHE_DIR"] = "off"
    clock("whole chain, no cache", run)
    with tempfile.TemporaryDirectory() as tmp:
        os.environ["WHEELRAIL_CACHE_DIR"] = tmp
        clock("whole chain, cold cache (builds and stores)", run)
        clock("whole chain, from the cache", run)


COLD_BUILD = """
import json, time
from wheelrail import paper
from wheelrail.wheelset import FlexibleWheelset, flexible
flexible.BUILD_BLAS_THREADS = {threads}
grid = paper.frequency_grid()
speed = paper.kmh_to_ms(400.0)
t, c = time.perf_counter(), time.process_time()
ws = FlexibleWheelset.paper()
ws.receptance(grid, speed=speed), ws.receptance(grid, speed=speed, load="axle")
print(json.dumps(dict(wall=time.perf_counter() - t, cpu=time.process_time() - c)))
"""


def blas_threads() -> None:
    """The cold build (empty cache, fresh process) with one and with two BLAS threads."""
    times = {}
    for threads in (1, 2):
        with tempfile.TemporaryDirectory() as folder:
            done = subprocess.run([sys.executable, "-c", textwrap.dedent(COLD_BUILD).format(
                threads=threads)], env=dict(os.environ, WHEELRAIL_CACHE_DIR=folder), check=True,
                capture_output=True, text=True)
        times[threads] = json.loads(done.stdout.strip().splitlines()[-1])
        print(f"cold build, {threads} BLAS thread{'s' * (threads > 1)}: wall "
              f"{times[threads]['wall']:.2f} s, CPU {times[threads]['cpu']:.2f} s")
    faster = min(times, key=lambda n: times[n]["wall"])
    print(f"faster (wall): {faster} BLAS thread{'s' * (faster > 1)}; the library builds with "
          f"wheelset.flexible.BUILD_BLAS_THREADS = {flexible.BUILD_BLAS_THREADS}")


if __name__ == "__main__":
    print(f"flexible wheelset, {os.cpu_count()} cores")
    staged(FlexibleWheelset.paper())
    chain({})
    blas_threads()
