"""Independent beam-and-rigid-disc rotor model of a wheelset (check of the gyroscopic terms).

The axle is a chain of Timoshenko beam elements (annular sections from ``WheelsetGeometry``:
body, wheel seat, collar, journal, with the bore). Each wheel is two rigid discs with their exact
mass, polar and diametral inertia from the geometry: hub plus web, fixed to the axle at the hub
centre, and rim (with flange), which moves with the hub in translation but tilts against it on a
rotational spring: the web as a Kirchhoff annular plate clamped to the hub and to the rim, whose
``cos(theta)`` bending solution ``f(r) = C1 r + C2/r + C3 r^3 + C4 r ln r`` gives the tilt
stiffness in closed form (with ``web_plate=False`` the wheel is one rigid disc). Brake discs are
rigid discs.
Lateral bending of a spinning axisymmetric rotor in the fixed frame, written with complex
coordinates ``w = u_x + i*u_z``, ``psi = psi_x + i*psi_z``, is ``M q'' - i*Omega*G q' + K q = 0``;
for whirl ``q exp(i*omega*t)`` this gives ``(K - omega^2 M + omega*Omega*G) q = 0``: positive
roots are forward whirl (raised by the gyroscopic moments), negative roots backward whirl. Only
the half ``y >= 0`` is modelled with the symmetric condition ``psi = 0`` at ``y = 0``.

This shares nothing with the 2.5-D FE code but the geometry's mass properties.
"""

from __future__ import annotations

import numpy as np

from wheelrail.wheelset.geometry import WheelsetGeometry, polygon_moment


def _props(poly, density):
    """Mass, axial centre, polar and diametral (about its own centre) inertia of a ring."""
    m = 2 * np.pi * density * polygon_moment(poly, 1, 0)
    yc = polygon_moment(poly, 1, 1) / polygon_moment(poly, 1, 0)
    jp = 2 * np.pi * density * polygon_moment(poly, 3, 0)
    jd = 2 * np.pi * density * polygon_moment(poly, 1, 2) - m * yc**2 + jp / 2
    return {"mass": m, "centre_y": yc, "polar": jp, "diametral": jd}


def _ccw(pts):
    a = np.array(pts, dtype=float)
    return a if polygon_moment(a, 0, 0) > 0 else a[::-1]


def web_tilt_stiffness(g: WheelsetGeometry, young: float, poisson: float) -> float:
    """Moment per unit relative tilt (N m/rad) of the web between a rigid hub and a rigid rim."""
    a, b = g.hub_outer_radius, g.rolling_radius - g.rim_thickness
    D = young * g.web_thickness**3 / (12 * (1 - poisson**2))

    def basis(r):  # f, f', f'' of r, 1/r, r^3, r ln r
        return (np.array([r, 1 / r, r**3, r * np.log(r)]),
                np.array([1.0, -1 / r**2, 3 * r**2, np.log(r) + 1]),
                np.array([0.0, 2 / r**3, 6 * r, 1 / r]))

    fa, da, _ = basis(a)
    fb, db, _ = basis(b)
    C = np.linalg.solve(np.array([fa, da, fb, db]), np.array([0.0, 0.0, b, 1.0]))
    x, w = np.polynomial.legendre.leggauss(40)
    r = 0.5 * (b - a) * x + 0.5 * (b + a)
    f, d1, d2 = _eval(basis, C, r)
    krr, ktt, g_rt = d2, d1 / r - f / r**2, d1 / r - f / r**2  # (f/r)' = f'/r - f/r^2
    dens = (krr + ktt) ** 2 - 2 * (1 - poisson) * (krr * ktt - g_rt**2)
    U = 0.5 * D * np.pi * np.sum(0.5 * (b - a) * w * dens * r)
    return 2 * U


def _eval(basis, C, r):
    vals = [basis(ri) for ri in r]
    return tuple(np.array([v[k] @ C for v in vals]) for k in range(3))


def _element(E, G, rho, r_out, r_in, L, kappa):
    A = np.pi * (r_out**2 - r_in**2)
    Id = np.pi * (r_out**4 - r_in**4) / 4
    phi = 12 * E * Id / (kappa * G * A * L**2)
    k = E * Id / (L**3 * (1 + phi))
    K = k * np.array(
        [[12, 6 * L, -12, 6 * L],
         [6 * L, (4 + phi) * L**2, -6 * L, (2 - phi) * L**2],
         [-12, -6 * L, 12, -6 * L],
         [6 * L, (2 - phi) * L**2, -6 * L, (4 + phi) * L**2]]
    )
    Mt = rho * A * L / 420 * np.array(
        [[156, 22 * L, 54, -13 * L],
         [22 * L, 4 * L**2, 13 * L, -3 * L**2],
         [54, 13 * L, 156, -22 * L],
         [-13 * L, -3 * L**2, -22 * L, 4 * L**2]]
    )
    Mr = rho * Id / (30 * L) * np.array(
        [[36, 3 * L, -36, 3 * L],
         [3 * L, 4 * L**2, -3 * L, -(L**2)],
         [-36, -3 * L, 36, -3 * L],
         [3 * L, -(L**2), -3 * L, 4 * L**2]]
    )
    return K, Mt + Mr, 2 * Mr  # polar inertia of a circular section is twice the diametral


def first_bending_pair(
    geometry: WheelsetGeometry,
    spin: float,
    *,
    young: float = 2.1e11,
    poisson: float = 0.3,
    density: float = 7850.0,
    n_per_segment: int = 8,
    web_plate: bool = True,
) -> tuple[float, float]:
    """Backward and forward whirl frequencies (Hz) of the first bending pair at spin ``spin``
    (rad/s); equal at ``spin = 0``."""
    g = geometry
    hub0, hub1 = g.hub_y - g.hub_width / 2, g.hub_y + g.hub_width / 2
    segments = [(0.0, hub0, g.body_radius), (hub0, hub1, g.seat_radius),
                (hub1, g.journal_start_y, g.collar_radius),
                (g.journal_start_y, g.axle_end_y, g.journal_radius)]
    ri, R = g.rolling_radius - g.rim_thickness, g.rolling_radius
    yb, yf = g.rim_back_y, g.rim_back_y + g.rim_width
    w0, w1 = g.web_y - g.web_thickness / 2, g.web_y + g.web_thickness / 2
    rim = _props(_ccw([(ri, yb), (R + g.flange_height, yb), (R + g.flange_height,
                       yb + g.flange_width / 2), (R, yb + g.flange_width), (R, yf), (ri, yf)]),
                 density)
    hub = _props(_ccw([(g.seat_radius, hub0), (g.hub_outer_radius, hub0), (g.hub_outer_radius, w0),
                       (ri, w0), (ri, w1), (g.hub_outer_radius, w1), (g.hub_outer_radius, hub1),
                       (g.seat_radius, hub1)]), density)
    discs = [g.part_mass_properties(f"disc{k}", density) for k in range(len(g.brake_disc_y))]
    rigid = [hub, *discs]
    if not web_plate:
        rigid = [g.part_mass_properties("wheel", density)] + rigid[1:]
    ys = set()
    for a, b, _ in segments:
        ys.update(np.linspace(a, b, n_per_segment + 1).tolist())
    ys.update(d["centre_y"] for d in rigid)
    y = np.array(sorted(ys))
    y = y[np.concatenate([[True], np.diff(y) > 1e-9])]
    n = 2 * len(y) + (1 if web_plate else 0)  # the last dof: rim tilt
    K, M, Gm = (np.zeros((n, n)) for _ in range(3))
    G = young / (2 * (1 + poisson))
    kappa = 6 * (1 + poisson) / (7 + 6 * poisson)  # solid circular section
    for e in range(len(y) - 1):
        ym = 0.5 * (y[e] + y[e + 1])
        r = next(r for a, b, r in segments if a <= ym <= b)
        ke, me, ge = _element(young, G, density, r, g.bore_radius, y[e + 1] - y[e], kappa)
        idx = np.arange(2 * e, 2 * e + 4)
        K[np.ix_(idx, idx)] += ke
        M[np.ix_(idx, idx)] += me
        Gm[np.ix_(idx, idx)] += ge
    for d in rigid:
        i = int(np.argmin(np.abs(y - d["centre_y"])))
        M[2 * i, 2 * i] += d["mass"]
        M[2 * i + 1, 2 * i + 1] += d["diametral"]
        Gm[2 * i + 1, 2 * i + 1] += d["polar"]
    if web_plate:
        i = int(np.argmin(np.abs(y - hub["centre_y"])))
        kt = web_tilt_stiffness(g, young, poisson)
        M[2 * i, 2 * i] += rim["mass"]
        M[-1, -1] += rim["diametral"]
        Gm[-1, -1] += rim["polar"]
        t = [2 * i + 1, n - 1]
        K[np.ix_(t, t)] += kt * np.array([[1.0, -1.0], [-1.0, 1.0]])
    keep = np.ones(n, dtype=bool)
    keep[1] = False  # symmetric bending: zero slope on the centre plane
    K, M, Gm = (X[np.ix_(keep, keep)] for X in (K, M, Gm))
    k = K.shape[0]
    # (K + omega*spin*G - omega^2 M) q = 0 as a first-order eigenproblem in omega
    A = np.block([[np.zeros((k, k)), np.eye(k)],
                  [np.linalg.solve(M, K), spin * np.linalg.solve(M, Gm)]])
    w = np.linalg.eigvals(A).real
    forward = np.min(w[w > 2 * np.pi])
    backward = -np.max(w[w < -2 * np.pi])
    return backward / (2 * np.pi), forward / (2 * np.pi)
