"""Relief grooves on the lateral bushings and their openings to the tooth spaces.

Sections 4.4 (groove positioning, Eqs 128-148, Figures 81 and 87), 5.4 (lateral openings,
Eq 191, Figures 102-103, Table 5 rows HG/LG; Table 6 row HS) and 8.3 (groove layouts of the
Section 8.3 gears, Figures 212-213) of the dissertation ([1]).

Frame and units
---------------
The pump frame of :mod:`gearmodel.chambers`: gear 1 centred at the origin turning clockwise,
gear 2 at ``(a, 0)`` turning counter-clockwise, pitch point ``P = (a/2, 0)``, outlet on
``y > 0`` and inlet on ``y < 0``. All lengths are in module units, areas in module units
squared (multiply by ``m^2`` for m^2), angles in radians. A groove is a shapely polygon in this
frame; a :class:`GrooveLayout` holds the delivery and suction grooves of the top and the bottom
bushing (and optionally a backflow groove, Table 6 "HS").

Groove placement (Section 4.4)
------------------------------
A tooth space in the mesh is sealed by two contact points; the one on the delivery side is
its highest point (largest ``y``) and the one on the suction side its lowest. A rectangular
groove whose inner edge is parallel to the line of centres at the distance ``e`` from it
(Figures 81, 87) overlaps the space as long as the space's extreme point lies beyond the
edge, so the space leaves the delivery groove when its delivery-side contact crosses
``y = e_d`` and joins the suction groove when its suction-side contact crosses
``y = -e_s``. A contact at the signed distance ``u`` from ``P`` along a line of action at the
working pressure angle ``alpha'`` (positive towards the suction side) lies at
``|y| = |u| cos(alpha')``, ``x = a/2 -+ u sin(alpha')`` (drive line: ``(a/2 + u sin, -u cos)``;
coast line: ``(a/2 - v sin, -v cos)``). The switching contact positions follow from the
delimiting-point motion of :mod:`gearmodel.kinematics.porting`:

* single flank (Eq 137): the combined space DC1 + DC2 switches when its upper contact is at
  ``u = -(gamma_d/2)(1 + (CR_p - 1) eta)``; its lower contact is one base pitch further, so
  ``e_d = (gamma_d/2)(1 + (CR_p - 1) eta) cos(alpha'_d)``,
  ``e_s = (gamma_d/2)(1 - (CR_p - 1) eta) cos(alpha'_d)``;
* dual flank (Eqs 147-148): DC1 (drive contact above, coast contact below) switches with the
  drive contact at ``u = -(pi/2) cos(alpha_d) C1`` while its coast contact is at
  ``v = (pi/2) cos(alpha_c)(1 - C1)``; DC2 (coast contact above, drive contact below) with
  ``v = -(pi/2) cos(alpha_c) C2`` and ``u = (pi/2) cos(alpha_d)(1 - C2)``. Hence
  ``e_d1 = (pi/2) cos(alpha_d) C1 cos(alpha'_d)``, ``e_s1 = (pi/2) cos(alpha_c)(1 - C1)
  cos(alpha'_c)``, ``e_d2 = (pi/2) cos(alpha_c) C2 cos(alpha'_c)``, ``e_s2 = (pi/2)
  cos(alpha_d)(1 - C2) cos(alpha'_d)``. For ``eta1 = eta2 = 0`` all four are ``d* cos(alpha')``
  with ``d*`` of Eq 121 (switch at the minimum volume, Eq 141); for ``eta = 1`` the drive
  contact is at the start of the sealed zone, ``CR_p gamma_d / 2`` (Eq 143).

DC1's switching contacts lie on the gear-1 side of ``P`` (``x < a/2``) and DC2's on the gear-2
side while ``C1, C2 < 1``, so an asymmetric dual-flank pair gets a stepped edge: ``e_d1`` /
``e_s1`` for ``x < a/2`` and ``e_d2`` / ``e_s2`` for ``x >= a/2`` (one straight edge for
symmetric gears with ``eta1 = eta2``). The edge positions decide the switching; the groove
extent only sets the opening area.

Symmetry (Section 8.3): the dual-flank switching contacts of a symmetric pair are mirror
images about the line of centres (DC1: ``(a/2 - s, +-e)``, DC2: ``(a/2 + s, +-e)``), the
single-flank ones are point images about ``P`` (upper contact ``(a/2 - s, e_d)``, lower
``(a/2 + s, -e_s)``: both contacts are on the primary line of action). With
``align="contacts"`` each groove is centred in ``x`` on the switching contacts it serves, which
gives the mirror-symmetric grooves of a dual-flank pump and point-symmetric, i.e. asymmetric
about the line of centres, grooves of a single-flank pump ("dual-flank gear pump should use
symmetric groove design, and single-flank gear pump should use asymmetric relief groove
design", Section 8.3). The Section 4.4 edge distances of a single-flank pump are equal at
``eta = 0`` (``e_d = e_s = (gamma_d/2) cos(alpha'_d)``); they differ for ``eta > 0``.

Lateral openings (Eq 191)
-------------------------
``HG(phi) = Area[dg_top & TS(phi - Theta/2)] + Area[dg_bottom & TS(phi + Theta/2)]`` and
likewise ``LG`` with the suction grooves. The overlap of a space with a groove depends only on
the pair phase ``psi = phi + 2 pi k / N`` (see :mod:`gearmodel.chambers`), so it is computed once
per distinct pair phase of the grid (``n N / gcd(n, N)`` phases, the ``phi`` grid itself when
``N`` divides ``n``) and mapped onto ``(n, N)``. Top face and helix: [1] says the top
cross-section lags the reference phase by ``Theta/2`` and the bottom one leads by ``Theta/2``;
in the frame of :mod:`gearmodel.chambers` a larger pair phase is further along the rotation
(outlet -> mesh -> inlet), so "lagging" is ``psi - Theta/2``. With
:mod:`gearmodel.chambers.helical` (section at axial position ``z`` at ``phi + Theta (1/2 -
z/H)``) the top plate is the face ``z = H`` and the bottom plate the face ``z = 0``, as in
:func:`gearmodel.hydraulics.openings.section_phase`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry
from shapely.geometry.polygon import orient

__all__ = ["GrooveLayout", "annular_sector", "backflow_sectors", "figure212_groove", "figure212_layout", "polygon_groove", "rectangular_groove"]

EMPTY = Polygon()
FACES = ("top", "bottom")


# ----------------------------------------------------------------------------------------
# polygons
# ----------------------------------------------------------------------------------------
def as_area(geom, what="groove"):
    """A valid polygonal geometry (empty for ``None``); ``make_valid`` repairs invalid input."""
    if geom is None:
        return EMPTY
    if not isinstance(geom, BaseGeometry):
        geom = Polygon(np.asarray(geom, dtype=float))
    if not geom.is_valid:
        geom = shapely.make_valid(geom)
    parts = [p for p in shapely.get_parts(geom) if p.geom_type in ("Polygon", "MultiPolygon")]
    if geom.geom_type not in ("Polygon", "MultiPolygon"):
        geom = shapely.union_all(parts) if parts else EMPTY
    if not geom.is_empty and geom.geom_type not in ("Polygon", "MultiPolygon"):
        raise ValueError(f"{what}: not a polygonal geometry ({geom.geom_type})")
    return geom


def polygon_groove(vertices, scale=1.0):
    """General groove from user-given vertices.

    Parameters
    ----------
    vertices : array_like, shape (k, 2)
        Closed or open ring in the pump frame (see the module docstring).
    scale : float
        Factor applied to the vertices: 1 for module units, ``1 / m_mm`` for millimetres.

    Returns
    -------
    shapely.Polygon or MultiPolygon
        Repaired with ``make_valid`` if the ring self-intersects.
    """
    pts = np.asarray(vertices, dtype=float) * float(scale)
    if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 3:
        raise ValueError("a groove needs at least three (x, y) vertices")
    return as_area(Polygon(pts))


def rectangular_groove(side, edge, x_min, x_max, outer, edge_right=None, x_split=None):
    """Rectangular relief groove with its inner edge parallel to the line of centres.

    Parameters
    ----------
    side : {+1, -1}
        +1 delivery groove (``y > 0``), -1 suction groove (``y < 0``).
    edge : float
        Distance of the inner edge from the line of centres [module units], measured
        towards the groove's own port (``y = side * edge``); a negative value puts the edge
        beyond the line of centres (minimum-delivery suction grooves, Eq 143).
    x_min, x_max : float
        ``x`` extent [module units].
    outer : float
        Distance of the outer edge from the line of centres (``y = side * outer``); must
        exceed the inner edge distance(s).
    edge_right, x_split : float, optional
        Stepped edge: ``edge`` for ``x < x_split`` and ``edge_right`` for ``x >= x_split``
        (Section 4.4 placement of an asymmetric dual-flank pair).

    Returns
    -------
    shapely.Polygon
    """
    s = 1.0 if side > 0 else -1.0
    x0, x1 = float(x_min), float(x_max)
    if not x1 > x0:
        raise ValueError("rectangular_groove: x_max must exceed x_min")
    e0 = float(edge)
    e1 = e0 if edge_right is None else float(edge_right)
    if not outer > max(e0, e1):
        raise ValueError("rectangular_groove: the outer edge must lie beyond the inner edge")
    if e1 == e0 or x_split is None or not (x0 < x_split < x1):
        e = e0 if x_split is None or x_split >= x1 else e1
        pts = [(x0, s * e), (x1, s * e), (x1, s * outer), (x0, s * outer)]
    else:
        xs = float(x_split)
        pts = [(x0, s * e0), (xs, s * e0), (xs, s * e1), (x1, s * e1), (x1, s * outer),
               (x0, s * outer)]
    return orient(Polygon(pts))


def figure212_groove(center_distance, side, distance, offset=0.0, width=2.0, tilt=0.0,
                     outer=None):
    """One groove of the Figure 212-like parametrisation (assumed; the figure is not in [1]).

    Parameters
    ----------
    center_distance : float
        ``a`` [module units].
    side : {+1, -1}
        +1 delivery groove (``y > 0``), -1 suction groove.
    distance : float
        Distance ``e`` of the inner edge from the line of centres at the groove's centre
        ``x_c = a/2 + offset`` [module units].
    offset : float
        ``x`` offset of the groove centre from the pitch point [module units], positive
        towards gear 2.
    width : float
        ``x`` extent of the groove [module units].
    tilt : float
        Inclination [rad] of the inner edge: ``y = side (e + (x - x_c) tan(tilt))``; positive
        tilts the edge away from the line of centres towards gear 2.
    outer : float, optional
        Distance of the outer (horizontal) edge from the line of centres; default
        ``e + |tan(tilt)| width / 2 + width``.

    Returns
    -------
    shapely.Polygon

    Notes
    -----
    Section 8.3 only says that the grooves were parametrised (Figure 212) and that the
    optimum is symmetric for the dual-flank Gear 1 and asymmetric for the single-flank
    Gear 2. Assumed here: each groove is a quadrilateral with a straight inner edge given by
    its distance from the line of centres, its position along it and its inclination, closed
    by a horizontal outer edge. ``offset = 0``, ``tilt = 0`` and ``width`` between the root
    circles is the Section 4.4 rectangle. Mirror-symmetric layouts have equal parameters for
    both grooves, point-symmetric ones (about ``P``) ``(e, -offset, width, -tilt)`` for the
    suction groove (:func:`figure212_layout`).
    """
    s = 1.0 if side > 0 else -1.0
    a = float(center_distance)
    w = float(width)
    if not w > 0.0:
        raise ValueError("figure212_groove: width must be positive")
    xc = 0.5 * a + float(offset)
    t = math.tan(float(tilt))
    x0, x1 = xc - 0.5 * w, xc + 0.5 * w
    e0, e1 = distance - 0.5 * w * t, distance + 0.5 * w * t
    h = float(outer) if outer is not None else max(e0, e1) + w
    if not h > max(e0, e1):
        raise ValueError("figure212_groove: the outer edge must lie beyond the inner edge")
    return Polygon([(x0, s * e0), (x1, s * e1), (x1, s * h), (x0, s * h)])


def figure212_layout(center_distance, delivery, suction=None, symmetry="mirror", outer=None,
                     name="", source="Figure 212 (assumed parametrisation)"):
    """Spur layout from the Figure 212-like parameters of :func:`figure212_groove`.

    Parameters
    ----------
    center_distance : float
        [module units].
    delivery : dict
        ``distance``, and optionally ``offset``, ``width``, ``tilt`` of the delivery groove
        (module units, radians).
    suction : dict, optional
        Same keys for the suction groove; default from ``symmetry``.
    symmetry : {"mirror", "point"}
        Used when ``suction`` is omitted: the mirror image of the delivery groove about the
        line of centres (dual flank) or its point image about the pitch point (single flank).
    outer : float, optional
        Outer edge distance for both grooves [module units].

    Returns
    -------
    GrooveLayout
    """
    d = {"offset": 0.0, "width": 2.0, "tilt": 0.0, **dict(delivery)}
    if suction is None:
        if symmetry == "mirror":
            s = dict(d)
        elif symmetry == "point":
            s = {**d, "offset": -d["offset"], "tilt": -d["tilt"]}
        else:
            raise ValueError(f"symmetry = {symmetry!r}: allowed 'mirror' or 'point'")
    else:
        s = {"offset": 0.0, "width": 2.0, "tilt": 0.0, **dict(suction)}
    dg = figure212_groove(center_distance, +1, d["distance"], d["offset"], d["width"],
                          d["tilt"], outer)
    sg = figure212_groove(center_distance, -1, s["distance"], s["offset"], s["width"],
                          s["tilt"], outer)
    return GrooveLayout.spur(dg, sg, name=name, source=source,
                             parameters={"kind": "figure212", "delivery": d, "suction": s,
                                         "symmetry": symmetry if suction is None else None,
                                         "center_distance": float(center_distance)})


def annular_sector(center, r_inner, r_outer, angle, half_angle, n_arc=32):
    """Annular sector polygon, e.g. a backflow groove bridging one tooth (Table 6, HS).

    Parameters
    ----------
    center : (float, float)
        Gear centre [module units]: ``(0, 0)`` for gear 1, ``(a, 0)`` for gear 2.
    r_inner, r_outer : float
        Radial extent [module units].
    angle : float
        Polar angle [rad] of the sector centre in the pump frame (from ``+x``,
        counter-clockwise).
    half_angle : float
        Half the angular extent [rad]; more than half the angular tooth thickness at
        ``r_inner`` for the groove to join two neighbouring spaces.
    n_arc : int
        Points per arc.
    """
    t = np.linspace(angle - half_angle, angle + half_angle, int(n_arc))
    cx, cy = center
    outer = np.column_stack([cx + r_outer * np.cos(t), cy + r_outer * np.sin(t)])
    inner = np.column_stack([cx + r_inner * np.cos(t[::-1]), cy + r_inner * np.sin(t[::-1])])
    return Polygon(np.vstack([outer, inner]))


def backflow_sectors(center_distance, edge, lead, lag, inner, outer, n_arc=32):
    """Backflow grooves of both gears at the delivery end of the casing arc (Section 7.3, Figure
    183; Table 6, HS).

    Each gear gets one annular sector on the delivery side (``y > 0``) that reaches from
    ``lag`` inside the delivery opening sector to ``lead`` onto the sealed casing arc, measured
    at the gear's centre from the casing edge at ``edge`` from the line of centres. While the
    sector bridges the tooth between the last sealed space and the space ahead of it (already
    open to the delivery), the sealed space is pressurized through it (``HS1``, ``HS2`` of
    :func:`gearmodel.grooves.openings.backflow_openings`) before its radial passage opens.

    Parameters
    ----------
    center_distance : float
        [module units]; gear 2 is centred at ``(a, 0)`` and gets the mirror image.
    edge : float
        Casing edge (port opening angle) [rad] from the line of centres.
    lead, lag : float
        Angular reach [rad] onto the sealed arc and into the opening sector; ``lead`` between
        a tip land and one pitch makes the groove join two spaces (earlier pressurization the
        longer it is).
    inner, outer : float
        Radial extent [module units], between the root and the addendum radius.

    Returns
    -------
    shapely geometry
        Both sectors (a MultiPolygon).
    """
    if not (lead > 0.0 and lag >= 0.0 and lead + lag < np.pi and 0.0 < inner < outer):
        raise ValueError(f"backflow groove needs lead > 0, lag >= 0, lead + lag < 180 deg and "
                         f"0 < inner < outer, got lead={lead}, lag={lag}, inner={inner}, "
                         f"outer={outer}")
    half = 0.5 * (lead + lag)
    mid = edge + 0.5 * (lead - lag)
    g1 = annular_sector((0.0, 0.0), inner, outer, mid, half, n_arc)
    g2 = annular_sector((float(center_distance), 0.0), inner, outer, np.pi - mid, half, n_arc)
    return shapely.union_all([g1, g2])


# ----------------------------------------------------------------------------------------
# layout
# ----------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class GrooveLayout:
    """Relief grooves of the top and bottom lateral bushings (pump frame, module units).

    Attributes
    ----------
    delivery_top, delivery_bottom : shapely geometry
        Delivery grooves (connected to the outlet) of the top (face ``z = H``) and bottom
        (face ``z = 0``) plates (Figure 102).
    suction_top, suction_bottom : shapely geometry
        Suction grooves (connected to the inlet).
    backflow_top, backflow_bottom : shapely geometry
        Optional backflow grooves (Table 6, HS1/HS2: connections between neighbouring spaces
        of one gear; see :func:`backflow_openings`); empty when absent.
    name, source : str
    parameters : dict
        How the layout was built (constructor inputs and derived numbers).
    """

    delivery_top: BaseGeometry
    delivery_bottom: BaseGeometry
    suction_top: BaseGeometry
    suction_bottom: BaseGeometry
    backflow_top: BaseGeometry = EMPTY
    backflow_bottom: BaseGeometry = EMPTY
    name: str = ""
    source: str = ""
    parameters: dict = field(default_factory=dict)

    def __post_init__(self):
        for key in ("delivery_top", "delivery_bottom", "suction_top", "suction_bottom",
                    "backflow_top", "backflow_bottom"):
            object.__setattr__(self, key, as_area(getattr(self, key), key))

    @classmethod
    def spur(cls, delivery, suction, backflow=None, **kwargs):
        """Layout with the same grooves on both plates (spur pumps, ``Theta = 0``)."""
        d, s, b = as_area(delivery), as_area(suction), as_area(backflow)
        return cls(d, d, s, s, b, b, **kwargs)

    def groove(self, kind, face):
        """The ``kind`` (``delivery``, ``suction``, ``backflow``) groove of ``face``
        (``top``, ``bottom``)."""
        if kind not in ("delivery", "suction", "backflow") or face not in FACES:
            raise ValueError(f"unknown groove {kind!r} on face {face!r}")
        return getattr(self, f"{kind}_{face}")

    @property
    def same_faces(self):
        """Whether top and bottom plates carry identical grooves."""
        return all(self.groove(k, "top").equals_exact(self.groove(k, "bottom"), 0.0)
                   for k in ("delivery", "suction", "backflow"))

    def with_backflow(self, top, bottom=None):
        """A copy with the backflow grooves ``top`` (and ``bottom``, default the same)."""
        import dataclasses

        params = dict(self.parameters)
        return dataclasses.replace(self, backflow_top=top,
                                   backflow_bottom=top if bottom is None else bottom,
                                   parameters=params)

    def with_faces(self, top=None, bottom=None, name=None):
        """A copy with the (delivery, suction) grooves of ``top`` and/or ``bottom`` replaced
        (helical pumps, Figure 102)."""
        dt, st = top if top is not None else (self.delivery_top, self.suction_top)
        db, sb = bottom if bottom is not None else (self.delivery_bottom, self.suction_bottom)
        return GrooveLayout(dt, db, st, sb, self.backflow_top, self.backflow_bottom,
                            self.name if name is None else name, self.source,
                            dict(self.parameters))
