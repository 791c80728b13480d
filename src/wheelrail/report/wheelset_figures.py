"""The wheelset figures of the paper: Figs. 3, 5, 8, 9 and the wheel curves of Fig. 4.

They are the FE mesh (Fig. 3), the contact-point receptances for loads at the contacts and at
the axle boxes (Fig. 5), the EMA reconstruction (Fig. 8) and the wheel's Green's functions
(Fig. 9), with the wheel curves of Fig. 4 on their own.

Each function draws one PNG; the ones that compute something return the numbers they show.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..paper import SPEED, SPEEDS_KMH, frequency_grid
from ..post.figures import pyplot
from ..units import kmh_to_ms, ms_to_kmh
from ..wheelset import (
    FlexibleWheelset,
    Wheelset,
    ema_fit,
    reconstruction_error,
    wheelset_receptance,
)

#: line style per speed (km/h) in Fig. 9, as the paper's legend: solid, dashed, dash-dotted
GREENS_STYLES = {0: "-", 200: "--", 400: "-."}


def mesh_figure(ws: FlexibleWheelset, path: Path) -> None:
    """Fig. 3: the 2-D FE mesh of the half cross-section with the contact and axle-box points."""
    import matplotlib.tri as mtri

    plt = pyplot()
    mesh = ws.mesh
    e = mesh.elements
    # the 6-node triangles drawn as 4 straight sub-triangles each, so the midside nodes show
    sub = np.concatenate([e[:, [0, 3, 5]], e[:, [3, 1, 4]], e[:, [5, 4, 2]], e[:, [3, 4, 5]]])
    r, y = mesh.nodes[:, 0], mesh.nodes[:, 1]
    fig, ax = plt.subplots(figsize=(11, 3.6))
    for sign, colour in ((1.0, "tab:blue"), (-1.0, "0.7")):
        ax.triplot(mtri.Triangulation(sign * y, r, sub), color=colour, lw=0.3)
    cr, cy = mesh.nodes[mesh.contact_node]
    jr, jy = mesh.nodes[mesh.journal_node]
    ax.plot([cy], [cr], "rv", ms=7, label="contact point (r = R)")
    ax.plot([jy], [jr], "k^", ms=7, label="axle-box load point")
    ax.set_aspect("equal")
    ax.set_xlabel("y along the axle (m); grey: mirror image (symmetry plane y = 0)")
    ax.set_ylabel("r (m)")
    ax.set_title(f"Fig. 3: 2-D FE mesh of the wheelset half cross-section, {mesh.n_nodes} nodes, "
                 f"{len(e)} quadratic triangles")
    ax.legend(loc="upper center", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def receptance_figure(ws: Wheelset, path: Path, speed: float = SPEED) -> None:
    """Draw Fig. 5: amplitude and phase of ``Q^W`` and ``Q^O`` at ``speed`` (m/s).

    ``Q^W`` is for unit forces at the contacts, ``Q^O`` for unit forces on the axle boxes, both
    at the contact point.
    """
    plt = pyplot()
    grid = frequency_grid()
    qw = wheelset_receptance(ws, grid, speed=speed, load="contact")
    qo = wheelset_receptance(ws, grid, speed=speed, load="axle")
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    a.semilogy(grid, np.abs(qw), "k-", lw=0.8, label="unit forces at the contact points, $Q^W$")
    a.semilogy(grid, np.abs(qo), "k--", lw=0.8, label="unit forces on the axle boxes, $Q^O$")
    a.semilogy(grid, 1 / (ws.half_mass * (2 * np.pi * grid) ** 2), ":", color="0.5", lw=0.8,
               label="rigid body $1/(m_w\\omega^2)$")
    a.set_ylabel("|receptance| (m/N)")
    a.set_title(f"Fig. 5: receptance at the wheel-rail contact point, {ms_to_kmh(speed):.0f} km/h")
    a.legend(fontsize=8)
    a.set_ylim(1e-12, 1e-5)
    b.plot(grid, np.degrees(np.angle(qw)), "k-", lw=0.8)
    b.plot(grid, np.degrees(np.angle(qo)), "k--", lw=0.8)
    b.set_ylabel("phase (deg)")
    b.set_xlabel("frequency (Hz)")
    b.set_xlim(0, grid[-1])
    b.set_yticks([-180, -90, 0, 90, 180])
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def wheel_curves_figure(ws: Wheelset, path: Path, speed: float = SPEED) -> None:
    """Compute the wheel curves of Fig. 4: ``|Q^W|`` at rest and rotating at ``speed`` (m/s)."""
    plt = pyplot()
    grid = frequency_grid()
    f = grid[grid >= 20.0]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.loglog(f, np.abs(wheelset_receptance(ws, f, speed=0.0)), "b-", lw=0.8,
              label="wheel, not rotating")
    ax.loglog(f, np.abs(wheelset_receptance(ws, f, speed=speed)), "r--", lw=0.8,
              label=f"wheel, rotating at {ms_to_kmh(speed):.0f} km/h")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("|$Q^W$| (m/N)")
    ax.set_title("Wheel receptance at the contact point (the wheel curves of Fig. 4)")
    ax.set_xlim(20, f[-1])
    ax.legend(fontsize=8)
    ax.grid(True, which="both", lw=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def ema_fits(ws: Wheelset) -> dict:
    """Run the EMA identification of ``Q^W`` at rest and at the paper's speeds, keyed by km/h."""
    speeds = (0, *(int(v) for v in SPEEDS_KMH))
    return {kmh: ema_fit(ws, speed=kmh_to_ms(kmh)) for kmh in speeds}


def figure_8(fit, path: Path) -> dict:
    """Draw Fig. 8: the elastic contact receptance of the FE model and of the EMA modes.

    Real and imaginary part (shown positive) of the FE model's and of the one reconstructed with
    Eq. (2) from the EMA modes of ``fit``; also Eq. (2) plus
    the quasi-static residual of the modes above the band, which explains the offset of the real
    part between resonances.  Returns the reconstruction errors without and with the residual.
    """
    plt = pyplot()
    rec = fit.modes.receptance(fit.freq_hz)
    err = reconstruction_error(fit.modes, fit.freq_hz, fit.q2)
    fig, (ax_re, ax_im) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    ax_re.plot(fit.freq_hz, fit.q2.real, "k-", lw=0.8, label="FE")
    ax_re.plot(fit.freq_hz, rec.real, "r--", lw=0.8, label="from Eq. (2), EMA modes")
    ax_re.plot(fit.freq_hz, rec.real + fit.residual, "b:", lw=0.8,
               label=f"Eq. (2) + residual {fit.residual:.2e} m/N")
    ax_re.set_ylabel("Re $Q_2^W$ (m/N)")
    ax_re.set_yscale("symlog", linthresh=1e-9)
    ax_re.set_title(f"(a) real part; rms misfit {err.real_rms:.1%}, "
                    f"max/peak {err.max_over_peak:.1%}")
    ax_re.legend(loc="lower left", fontsize=8)
    ax_im.semilogy(fit.freq_hz, -fit.q2.imag, "k-", lw=0.8)
    ax_im.semilogy(fit.freq_hz, np.abs(rec.imag), "r--", lw=0.8)
    ax_im.set_ylabel("-Im $Q_2^W$ (m/N)")
    ax_im.set_xlabel("frequency (Hz)")
    ax_im.set_title(f"(b) imaginary part (shown positive); rms misfit {err.imag_rms:.1%}")
    ax_im.set_xlim(0, fit.freq_hz[-1])
    fig.suptitle("Fig. 8: elastic contact receptance, wheelset rotating at 400 km/h")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return {"eq2": err,
            "eq2_residual": reconstruction_error(fit.modes, fit.freq_hz, fit.q2 - fit.residual)}


def figure_9(tables: dict, path: Path) -> None:
    """Draw Fig. 9: the elastic Green's function ``G_2^W(t)`` (Eq. 3) of each mode table.

    The tables are keyed by km/h; the panels span (a) 0-2 s, (b) 0-10 ms and (c) 1.8-2 s.
    """
    plt = pyplot()
    fig, axes = plt.subplots(3, 1, figsize=(8, 9))
    spans = [((0.0, 2.0), 2e-4, "(a) 0-2 s"), ((0.0, 0.01), 1e-6, "(b) 0-10 ms"),
             ((1.8, 2.0), 2e-5, "(c) 1.8-2 s")]
    for ax, ((t0, t1), dt, title) in zip(axes, spans, strict=True):
        t = np.arange(t0, t1, dt)
        in_ms = t1 <= 0.01
        for kmh, modes in tables.items():
            ax.plot(t * 1e3 if in_ms else t, modes.greens_function(t), GREENS_STYLES[kmh], lw=0.7,
                    label="not rotating" if kmh == 0 else f"rotating, {kmh} km/h")
        ax.set_title(title)
        ax.set_xlabel("time (ms)" if in_ms else "time (s)")
        ax.set_ylabel("$G_2^W$ (m/(N s))")
    axes[0].legend(loc="upper right", fontsize=8)
    fig.suptitle("Fig. 9: Green's function of the wheel (rigid part excluded)")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
