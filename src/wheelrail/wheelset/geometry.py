"""Parametric CRH-type high-speed wheelset as a solid of revolution (paper Section 3.1, Fig. 3).

The wheelset is described by its half cross-section: the half plane ``r >= 0`` (distance from the
axle axis) and ``y >= 0`` (along the axle, from the track centre plane). The
loading of both wheels is symmetric, so the other half is the mirror image about ``y = 0``.

Parts (each a polygon in the ``(r, y)`` plane, all dimensions in m):

* **axle** -- body (radius ``body_radius``) from the centre plane to the wheel seat, wheel seat
  (``seat_radius``) under the hub, dust-guard collar (``collar_radius``) and journal
  (``journal_radius``) carrying the axle box, whose load acts at ``y = journal_load_y``; an
  optional central bore (``bore_radius``; 0 for a solid axle);
* **wheel** -- hub (bore = wheel seat, outer radius ``hub_outer_radius``), a straight web of
  thickness ``web_thickness`` centred at ``web_y``, rim of width ``rim_width`` from the back face at
  ``rim_back_y`` and radial thickness ``rim_thickness`` below the cylindrical tread at the rolling
  radius ``rolling_radius``, and a trapezoidal flange on the back face. The contact point is on the
  tread at ``(rolling_radius, contact_y)``, the nominal rolling circles ``2*contact_y = 1.493`` m
  apart;
* optional axle-mounted **brake discs** (``brake_disc_y``: centre planes, ``y >= 0``; a disc centred
  at ``y = 0`` is cut in half by the symmetry plane).

Mass properties (:meth:`WheelsetGeometry.mass_properties`) are exact: the volume integrals
``2*pi*rho*∫ r^p y^q dA`` over each polygon are turned into boundary integrals by Green's theorem
(Pappus-Guldinus) and evaluated with Gauss-Legendre rules of sufficient degree, so they are exact
up to rounding.

How the defaults were chosen
----------------------------
The paper gives only the mass (1105.2 kg), the rolling radius (0.43 m) and the mesh picture
(Fig. 3) of its wheelset. Start: typical CRH380 values (860 mm wheel, 135 mm rim, 28 mm web,
Ø200 mm seat, Ø180 mm body, Ø130 mm journals with the axle-box load at ±1.0 m, hollow axle).
That wheelset (1001 kg) had its first bending mode at 95 Hz and its rim-radial modes 10 % low.
Then, in this order, with the FE model at rest:

1. the web: 38 mm (the equivalent uniform thickness of a web that tapers from about 45 mm at
   the hub and rim to 28 mm in the middle) brought the m = 2, 3, 4 radial and the m = 0 modes and
   the second m = 1 mode (351.5 Hz) to within 4 % of Table 2;
2. the axle: Ø200 mm body and Ø220 mm wheel seat raised the first bending mode to 119 Hz;
3. the journals: a longer overhang (journal from 0.89 to 1.15 m, axle-box load at 1.0 m) brought
   the axle's higher bending modes (899.5 and 1504 Hz in Table 2, 1080 and 1775 Hz before) down
   without moving the first;
4. the bore (Ø83 mm) sets the total mass: 1104.8 kg (-0.04 %).

Result (``FlexibleWheelset.paper()``, default mesh of 2244 nodes; each Table 2 mode matched to
the nearest natural frequency of the same order; ``tests/test_wheelset_rotating.py``):

==  ==========  =========  ==========
m   paper (Hz)  ours (Hz)  difference
==  ==========  =========  ==========
1   119.0       119.0      +0.0 %
1   351.5       345.9      -1.6 %
1   899.5       898.0      -0.2 %
1   1504        1513.0     +0.6 %
2   2154        2139.9     -0.7 %
2   2515        2416.7     -3.9 %
3   2825        2903.9     +2.8 %
0   3291        3290.3     -0.0 %
4   3547        3676.8     +3.7 %
1   3797        3766.4     -0.8 %
==  ==========  =========  ==========
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import asdict, dataclass, fields

import numpy as np

from .._toml import table_fields
from .._validate import finite, non_negative, positive

#: Gauss-Legendre rule used for the boundary integrals (exact for polynomials up to degree 19).
_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(10)


@dataclass(frozen=True)
class WheelsetGeometry:
    """Half cross-section of a wheelset of revolution; all lengths in m, density in kg/m^3.

    Parameters
    ----------
    rolling_radius : float
        Nominal rolling radius R of the tread (m).
    contact_y : float
        Axial position of the nominal rolling circle (contact point), half the 1.493 m spacing.
    rim_back_y : float
        Axial position of the rim's back (flange-side) face; half the 1.353 m back-to-back distance.
    rim_width : float
        Axial width of the rim (m).
    rim_thickness : float
        Radial thickness of the rim below the tread (m).
    flange_height : float
        Flange height above the tread (m).
    flange_width : float
        Flange width at the tread; the flange tip is half as wide (m).
    web_thickness : float
        Axial thickness of the straight web (m).
    web_y : float
        Axial position of the web's centre plane (m).
    hub_outer_radius : float
        Outer radius of the hub (m); its bore is the wheel seat.
    hub_width : float
        Axial length of the hub and of the wheel seat (m).
    hub_y : float
        Axial position of the hub's centre (m).
    seat_radius : float
        Radius of the wheel seat (m).
    body_radius : float
        Radius of the axle body between the wheels (m).
    collar_radius : float
        Radius of the dust-guard collar between wheel seat and journal (m).
    journal_start_y : float
        Axial position where the journal begins (m).
    journal_radius : float
        Radius of the journal carrying the axle-box bearing (m).
    journal_load_y : float
        Axial position of the axle-box load (bearing centre), 1.0 m for CRH (m).
    axle_end_y : float
        Axial position of the axle end face (m).
    bore_radius : float
        Radius of the central bore of a hollow axle; 0 for a solid axle (m).
    brake_disc_y : tuple of float
        Centre planes of axle-mounted brake discs in the half model (m, >= 0); empty for none.
    brake_disc_hub_radius : float
        Outer radius of a brake disc's hub ring, which sits on the axle body (m).
    brake_disc_hub_width : float
        Axial width of a brake disc's hub ring (m).
    brake_disc_outer_radius : float
        Outer radius of a brake disc's friction ring (m).
    brake_disc_thickness : float
        Axial thickness of a brake disc plate (solid equivalent of the ventilated ring) (m).
    """

    rolling_radius: float = 0.43
    contact_y: float = 0.7465
    rim_back_y: float = 0.6765
    rim_width: float = 0.135
    rim_thickness: float = 0.072
    flange_height: float = 0.028
    flange_width: float = 0.032
    web_thickness: float = 0.038
    web_y: float = 0.735
    hub_outer_radius: float = 0.15
    hub_width: float = 0.18
    hub_y: float = 0.75
    seat_radius: float = 0.11
    body_radius: float = 0.10
    collar_radius: float = 0.085
    journal_start_y: float = 0.89
    journal_radius: float = 0.065
    journal_load_y: float = 1.0
    axle_end_y: float = 1.15
    bore_radius: float = 0.0415
    brake_disc_y: tuple[float, ...] = ()
    brake_disc_hub_radius: float = 0.13
    brake_disc_hub_width: float = 0.12
    brake_disc_outer_radius: float = 0.32
    brake_disc_thickness: float = 0.06

    def __post_init__(self) -> None:
        """Check the fields; a bad one raises ``ValueError`` naming it."""
        for f in fields(self):
            if f.name == "brake_disc_y":
                continue
            value = getattr(self, f.name)
            if f.name == "bore_radius":
                non_negative(f.name, value, "m")
            else:
                positive(f.name, value, "m")
        discs = self.brake_disc_y
        if isinstance(discs, str) or not isinstance(discs, Iterable):
            raise ValueError(f"brake_disc_y must be a list of positions (m), got {discs!r}")
        discs = tuple(finite("brake_disc_y", y, "m") for y in discs)
        object.__setattr__(self, "brake_disc_y", discs)
        self._check_axle()
        self._check_wheel()
        self._check_discs()

    def to_dict(self) -> dict:
        """Every field as plain data (``brake_disc_y`` as a list), for TOML."""
        out = asdict(self)
        out["brake_disc_y"] = list(self.brake_disc_y)
        return out

    @classmethod
    def from_dict(cls, data: dict) -> WheelsetGeometry:
        """Inverse of :meth:`to_dict`; unknown, misspelt or missing keys raise ``ValueError``."""
        names = tuple(f.name for f in fields(cls))
        return cls(**table_fields("WheelsetGeometry", data, names))

    # ---------------------------------------------------------------- validation
    def _check_axle(self) -> None:
        if not 0.0 <= self.bore_radius < min(self.body_radius, self.journal_radius):
            raise ValueError(
                f"bore_radius={self.bore_radius} must be >= 0 and smaller than body_radius and "
                f"journal_radius ({min(self.body_radius, self.journal_radius)} m)"
            )
        if self.seat_radius <= max(self.body_radius, self.collar_radius):
            raise ValueError(
                f"seat_radius={self.seat_radius} must exceed body_radius and collar_radius so the "
                "wheel seat stands proud of the axle body; increase seat_radius"
            )
        if self.journal_radius > self.collar_radius:
            raise ValueError(
                f"journal_radius={self.journal_radius} must not exceed collar_radius="
                f"{self.collar_radius}; reduce journal_radius"
            )
        seat_end = self.hub_y + self.hub_width / 2
        if self.hub_y - self.hub_width / 2 <= 0.0:
            raise ValueError(
                "hub_y - hub_width/2 must be > 0: the two hubs overlap at the centre plane; "
                "move hub_y outwards or shorten hub_width"
            )
        if not seat_end < self.journal_start_y < self.journal_load_y < self.axle_end_y:
            raise ValueError(
                "axial order must be hub end (hub_y + hub_width/2 = "
                f"{seat_end:.4f}) < journal_start_y ({self.journal_start_y}) < journal_load_y "
                f"({self.journal_load_y}) < axle_end_y ({self.axle_end_y}); "
                "fix the overlapping parts"
            )

    def _check_wheel(self) -> None:
        R = self.rolling_radius
        rim_inner = R - self.rim_thickness
        if rim_inner <= self.hub_outer_radius:
            raise ValueError(
                f"rim_thickness={self.rim_thickness} puts the rim inside the hub (rim inner radius "
                f"{rim_inner:.4f} <= hub_outer_radius {self.hub_outer_radius}); thin the rim or "
                "shrink the hub"
            )
        if self.hub_outer_radius <= self.seat_radius:
            raise ValueError(
                f"hub_outer_radius={self.hub_outer_radius} must exceed seat_radius="
                f"{self.seat_radius}"
            )
        rim_front = self.rim_back_y + self.rim_width
        web0, web1 = self.web_y - self.web_thickness / 2, self.web_y + self.web_thickness / 2
        hub0, hub1 = self.hub_y - self.hub_width / 2, self.hub_y + self.hub_width / 2
        if not (self.rim_back_y <= web0 and web1 <= rim_front):
            raise ValueError(
                f"the web [{web0:.4f}, {web1:.4f}] must lie within the rim's width "
                f"[{self.rim_back_y:.4f}, {rim_front:.4f}]; move web_y or widen the rim"
            )
        if not (hub0 <= web0 and web1 <= hub1):
            raise ValueError(
                f"the web [{web0:.4f}, {web1:.4f}] must lie within the hub's width "
                f"[{hub0:.4f}, {hub1:.4f}]; move web_y or hub_y"
            )
        tread0 = self.rim_back_y + self.flange_width
        if not tread0 < self.contact_y < rim_front:
            raise ValueError(
                f"contact_y={self.contact_y} is off the tread [{tread0:.4f}, {rim_front:.4f}] "
                "(between flange and rim front face); move contact_y or the rim"
            )
        if self.rim_back_y <= 0.0:
            raise ValueError("rim_back_y must be > 0 (the wheels would overlap at the centre)")

    def _check_discs(self) -> None:
        hub0 = self.hub_y - self.hub_width / 2
        spans = []
        for y in self.brake_disc_y:
            half = self.brake_disc_hub_width / 2
            if y < 0.0 or (0.0 < y < half):
                raise ValueError(
                    f"brake_disc_y entry {y} must be 0 (a disc on the centre plane) or >= "
                    f"brake_disc_hub_width/2 = {half} so the disc lies in the half model"
                )
            if y + half >= hub0:
                raise ValueError(
                    f"brake disc at y={y} overlaps the wheel seat (starts at {hub0:.4f} m); "
                    "move it inwards"
                )
            spans.append((y - half, y + half))
        spans.sort()
        for (a0, a1), (b0, _) in zip(spans, spans[1:], strict=False):
            if b0 < a1:
                raise ValueError(
                    f"brake discs overlap ([{a0}, {a1}] and from {b0}); space them out"
                )
        if self.brake_disc_y and not (
            self.body_radius < self.brake_disc_hub_radius < self.brake_disc_outer_radius
        ):
            raise ValueError(
                "brake discs need body_radius < brake_disc_hub_radius < brake_disc_outer_radius"
            )
        if self.brake_disc_y and self.brake_disc_thickness > self.brake_disc_hub_width:
            raise ValueError("brake_disc_thickness must not exceed brake_disc_hub_width")

    # ---------------------------------------------------------------- outline
    @property
    def contact_point(self) -> tuple[float, float]:
        """``(r, y)`` of the contact point on the tread (m)."""
        return (self.rolling_radius, self.contact_y)

    @property
    def journal_point(self) -> tuple[float, float]:
        """``(r, y)`` of the axle-box load point on the journal surface (m)."""
        return (self.journal_radius, self.journal_load_y)

    def outline(self) -> dict[str, np.ndarray]:
        """Half cross-section as non-overlapping polygons.

        Returns
        -------
        dict of str to ndarray
            ``{"axle": (n, 2), "wheel": (n, 2), "disc0": ...}``, vertices ``(r, y)`` in m,
            counter-clockwise in the ``(r, y)`` plane; neighbouring parts share edges. The contact
            and journal load points are vertices (so a mesh has nodes there).
        """
        rb = self.bore_radius
        hub0, hub1 = self.hub_y - self.hub_width / 2, self.hub_y + self.hub_width / 2
        discs = [(y, max(0.0, y - self.brake_disc_hub_width / 2)) for y in self.brake_disc_y]
        # axle: body surface broken at the disc hubs so the parts share edges
        body = [(self.body_radius, 0.0)]
        for y, y0 in sorted(discs):
            y1 = y + self.brake_disc_hub_width / 2
            if y0 > 0.0:
                body.append((self.body_radius, y0))
            body.append((self.body_radius, y1))
        axle = [(rb, 0.0), *body,
                (self.body_radius, hub0), (self.seat_radius, hub0), (self.seat_radius, hub1),
                (self.collar_radius, hub1), (self.collar_radius, self.journal_start_y),
                (self.journal_radius, self.journal_start_y),
                (self.journal_radius, self.journal_load_y),
                (self.journal_radius, self.axle_end_y), (rb, self.axle_end_y)]
        R = self.rolling_radius
        ri = R - self.rim_thickness
        yb, yf = self.rim_back_y, self.rim_back_y + self.rim_width
        w0, w1 = self.web_y - self.web_thickness / 2, self.web_y + self.web_thickness / 2
        fw, fh = self.flange_width, self.flange_height
        wheel = [(self.seat_radius, hub0), (self.hub_outer_radius, hub0),
                 (self.hub_outer_radius, w0), (ri, w0), (ri, yb), (R + fh, yb),
                 (R + fh, yb + fw / 2), (R, yb + fw), (R, self.contact_y), (R, yf), (ri, yf),
                 (ri, w1), (self.hub_outer_radius, w1), (self.hub_outer_radius, hub1),
                 (self.seat_radius, hub1)]
        parts = {"axle": _ccw(np.array(_dedupe(axle))), "wheel": _ccw(np.array(wheel))}
        for k, (y, y0) in enumerate(discs):
            y1 = y + self.brake_disc_hub_width / 2
            t0 = max(0.0, y - self.brake_disc_thickness / 2)
            t1 = y + self.brake_disc_thickness / 2
            disc = [(self.body_radius, y0), (self.body_radius, y1),
                    (self.brake_disc_hub_radius, y1), (self.brake_disc_hub_radius, t1),
                    (self.brake_disc_outer_radius, t1),
                    (self.brake_disc_outer_radius, t0), (self.brake_disc_hub_radius, t0),
                    (self.brake_disc_hub_radius, y0)]
            parts[f"disc{k}"] = _ccw(np.array(_dedupe(disc)))
        return parts

    def thinnest_section(self) -> float:
        """Smallest wall thickness of the wheel and discs (m); sets the local mesh size."""
        t = [self.web_thickness, self.rim_thickness, self.hub_outer_radius - self.seat_radius]
        if self.brake_disc_y:
            t.append(self.brake_disc_thickness)
        return min(t)

    # ---------------------------------------------------------------- mass properties
    def mass_properties(self, density: float = 7850.0) -> dict[str, float]:
        """Exact mass properties of the whole wheelset and of its half model.

        Parameters
        ----------
        density : float
            Mass density (kg/m^3).

        Returns
        -------
        dict
            ``mass`` (kg, whole wheelset), ``half_mass`` (kg), ``half_centre_y`` (m, centre of mass
            of the half ``y >= 0``), ``inertia_axle`` (kg m^2, whole wheelset about the axle axis),
            ``inertia_diameter`` (kg m^2, whole wheelset about a diameter through its centre), and
            per part ``mass_<part>`` (kg, both halves).
        """
        rho = float(density)
        out: dict[str, float] = {}
        tot = dict.fromkeys(("r1", "r1y1", "r3", "r1y2"), 0.0)
        for name, poly in self.outline().items():
            ints = {
                "r1": polygon_moment(poly, 1, 0),
                "r1y1": polygon_moment(poly, 1, 1),
                "r3": polygon_moment(poly, 3, 0),
                "r1y2": polygon_moment(poly, 1, 2),
            }
            for k in tot:
                tot[k] += ints[k]
            out[f"mass_{name}"] = 2 * 2 * math.pi * rho * ints["r1"]
        half_mass = 2 * math.pi * rho * tot["r1"]
        out["half_mass"] = half_mass
        out["mass"] = 2 * half_mass
        out["half_centre_y"] = tot["r1y1"] / tot["r1"]
        # I_axle = ∫ r^2 dm; I_diameter (about x) = ∫ (y^2 + r^2 cos^2θ) dm
        out["inertia_axle"] = 2 * 2 * math.pi * rho * tot["r3"]
        out["inertia_diameter"] = 2 * (2 * math.pi * rho * tot["r1y2"] + math.pi * rho * tot["r3"])
        return out

    def part_mass_properties(self, part: str, density: float = 7850.0) -> dict[str, float]:
        """Mass properties of one part of the half model, about the part's own centre.

        Parameters
        ----------
        part : str
            A key of :meth:`outline` (``"axle"``, ``"wheel"``, ``"disc0"``, ...).
        density : float
            Mass density (kg/m^3).

        Returns
        -------
        dict
            ``mass`` (kg), ``centre_y`` (m, axial centre), ``polar`` (kg m^2, about the axle
            axis) and ``diametral`` (kg m^2, about a diameter through ``centre_y``): what a
            rigid-disc rotor model of the wheelset needs.
        """
        poly = self.outline()[part]
        rho = float(density)
        m = 2 * math.pi * rho * polygon_moment(poly, 1, 0)
        yc = polygon_moment(poly, 1, 1) / polygon_moment(poly, 1, 0)
        jp = 2 * math.pi * rho * polygon_moment(poly, 3, 0)
        jd = 2 * math.pi * rho * polygon_moment(poly, 1, 2) - m * yc**2 + jp / 2
        return {"mass": m, "centre_y": yc, "polar": jp, "diametral": jd}


def polygon_moment(poly: np.ndarray, p: int, q: int) -> float:
    """Exact ``∫∫ r^p y^q dr dy`` over a simple polygon (vertices ``(r, y)``, counter-clockwise).

    Green's theorem turns it into ``∮ r^(p+1)/(p+1) y^q dy``; on each straight edge the integrand
    is a polynomial of degree ``p + q + 1`` in the edge parameter, integrated exactly by
    Gauss-Legendre.
    """
    a = np.asarray(poly, dtype=float)
    b = np.roll(a, -1, axis=0)
    t = 0.5 * (_GAUSS_X + 1.0)
    r = a[:, :1] + (b[:, :1] - a[:, :1]) * t
    y = a[:, 1:] + (b[:, 1:] - a[:, 1:]) * t
    dy = (b[:, 1] - a[:, 1])[:, None]
    return float(np.sum(0.5 * _GAUSS_W * r ** (p + 1) / (p + 1) * y**q * dy))


def _ccw(poly: np.ndarray) -> np.ndarray:
    return poly if polygon_moment(poly, 0, 0) > 0 else poly[::-1].copy()


def _dedupe(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    out: list[tuple[float, float]] = []
    for p in points:
        if not out or abs(p[0] - out[-1][0]) + abs(p[1] - out[-1][1]) > 1e-12:
            out.append(p)
    if len(out) > 1 and abs(out[0][0] - out[-1][0]) + abs(out[0][1] - out[-1][1]) <= 1e-12:
        out.pop()
    return out
