"""Numerical gear generator: virtual cutting by a rack cutter (Sections 2.3 and 2.4).

The rack cutter, any polyline in the rack frame ``(v, zeta)`` of :mod:`gearmodel.profiles.rack`
(``v`` along the cutter reference line, ``zeta`` towards the gear outside, cutter material
above its edge), rolls over a blank disc of radius ``r_a``. At the generating angle ``phi``
the gear has turned by ``phi`` and the rack has moved by ``r_p phi`` along its reference line,
which lies at ``r_p + x`` from the gear centre (Eq 6 of [1] with ``e = x``, ERRATA E2). In the
gear frame (tooth 0 on +y, polar angles ``psi`` from +y towards +x as in
:mod:`gearmodel.profiles.outline`) a cutter point is placed at

    ``(X, Y) = R(-phi) (v - r_p phi, r_p + x + zeta)``,

i.e. ``w = [v - r_p phi + i (zeta + r_p + x)] exp(-i phi)`` (Eq 6 up to the sign of ``phi``
and the mirror of ERRATA E1). ``steps`` positions over the generating range of one tooth are
placed at once (vectorized shapely 2 geometry creation), their union (``shapely.union_all``)
is subtracted from the blank, and the tooth sector ``|psi| <= pi/z`` of the result is copied
``z`` times into the gear, as the numerical generator of Section 2.3 does for one tooth.

Discretisation errors (module units): between two positions ``dphi`` apart a cutter edge
leaves a scallop of height ``~ R dphi^2 / 8`` on a generated curve of curvature radius ``R``
(the involute: ``R = sqrt(r^2 - r_b^2)``); a cutter arc of radius ``rho`` drawn as a polygon
with angular step ``dlam`` is short of the arc by ``rho dlam^2 / 8``; the blank circle, a
polygon of ``blank_segments`` sides, lies within ``r_a (pi / n)^2 / 2`` of ``r_a``.

All lengths are in module units (or any unit used consistently), angles in radians.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import LineString, Polygon

from gearmodel.profiles.helical import helix_rotation
from gearmodel.profiles.involute import base_radius, inv_of_radius, involute_base_angle
from gearmodel.profiles.rack import cutter_outline

__all__ = ["CutGear", "RACK_PITCH", "cut_gear", "cut_involute_gear", "flank_points",
    "generating_range", "helical_sections", "involute_deviation", "profile_deviation",
    "thickness_angle", "undercut_radius_from_cut"]

RACK_PITCH = np.pi           # rack pitch [module units]


@dataclass(frozen=True)
class CutGear:
    """Result of :func:`cut_gear`.

    Attributes
    ----------
    gear : shapely.Polygon
        Whole gear: ``z`` copies of the tooth sector [module units], counter-clockwise.
    tooth : ndarray, shape (n, 2)
        Boundary of tooth 0 from the left half-pitch line ``psi = -pi/z`` over the coast flank,
        the tip and the drive flank to ``psi = +pi/z`` (the order of
        :func:`gearmodel.profiles.outline.tooth_outline`).
    blank_cut : shapely.Polygon
        The blank after cutting (exact within the sector of tooth 0, partly cut elsewhere).
    phi : ndarray
        Generating angles of the cutter positions [rad].
    teeth, profile_shift, outer_radius : int, float, float
    """

    gear: Polygon
    tooth: np.ndarray
    blank_cut: Polygon
    phi: np.ndarray
    teeth: int
    profile_shift: float
    outer_radius: float

    @property
    def step(self):
        """Generating-angle step ``dphi`` between cutter positions [rad]."""
        return float(self.phi[1] - self.phi[0]) if self.phi.size > 1 else 0.0


def _circle(radius, n, a0=-np.pi, a1=np.pi, closed=False):
    a = np.linspace(a0, a1, n + 1)
    if closed:
        a = a[:-1]
    return np.column_stack([radius * np.sin(a), radius * np.cos(a)])


def generating_range(teeth, profile_shift, outer_radius, zeta_min):
    """Half range ``phi_max`` of generating angles that can reach the sector of tooth 0 [rad].

    A cutter point at depth ``zeta >= zeta_min`` lies at ``Y >= r_p + x + zeta_min`` in the
    rolling frame, so it is inside the blank only within ``arccos((r_p + x + zeta_min)/r_a)``
    of the +Y axis; it reaches ``|psi| <= pi/z`` only for
    ``|phi| <= pi/z + arccos((r_p + x + zeta_min)/r_a)``.
    """
    r_low = teeth / 2.0 + profile_shift + zeta_min
    gamma = np.arccos(np.clip(r_low / outer_radius, -1.0, 1.0))
    return float(np.pi / teeth + gamma)


def _cutter_template(cutter_polyline, periods, zeta_top, pitch):
    """Cutter polygons over ``periods`` pitches, centred on ``v = 0`` of the window.

    A closed polyline (first point == last point) is one cutter body, repeated every pitch
    (``periods`` polygons). An open polyline is the cutter edge over one pitch (as from
    :func:`gearmodel.profiles.rack.cutter_outline`); its copies are joined end to start and the chain
    is closed above the blank at ``zeta_top`` (one polygon).
    """
    pts = np.asarray(cutter_polyline, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 3:
        raise ValueError("cutter_polyline must be an (n >= 3, 2) array of (v, zeta)")
    closed = np.allclose(pts[0], pts[-1])
    k0 = -(periods // 2)
    if closed:
        body = pts[:-1]
        return [body + np.array([(k0 + k) * pitch, 0.0]) for k in range(periods)]
    chain = np.concatenate([pts + np.array([(k0 + k) * pitch, 0.0]) for k in range(periods)])
    top = np.array([[chain[-1, 0], zeta_top], [chain[0, 0], zeta_top]])
    return [np.vstack([chain, top])]


def _place(template, teeth, profile_shift, phi, pitch):
    """Cutter polygons at the generating angles ``phi`` in the gear frame (vectorized)."""
    rp = teeth / 2.0
    # integer pitch shifts keep the finite window centred on the blank (periodic rack)
    shift = np.round(rp * phi / pitch) * pitch - rp * phi
    c, s = np.cos(phi)[:, None], np.sin(phi)[:, None]
    out = []
    for body in template:
        xf = body[None, :, 0] + shift[:, None]
        yf = np.broadcast_to(body[None, :, 1] + rp + profile_shift, xf.shape)
        coords = np.stack([c * xf + s * yf, -s * xf + c * yf], axis=-1)
        out.append(shapely.polygons(coords))
    return np.concatenate(out)


def _largest(geom):
    if isinstance(geom, Polygon):
        return geom
    parts = [g for g in getattr(geom, "geoms", []) if isinstance(g, Polygon)]
    if not parts:
        raise ValueError("cutting removed the whole blank")
    return max(parts, key=lambda g: g.area)


def _tooth_chain(sector, half):
    """Boundary of the tooth sector without the two radial lines, from -half to +half."""
    ring = np.asarray(sector.exterior.coords)[:-1]
    r = np.hypot(ring[:, 0], ring[:, 1])
    k = int(np.argmin(r))                         # the wedge apex (gear centre)
    chain = np.roll(ring, -k, axis=0)[1:]
    if np.arctan2(chain[0, 0], chain[0, 1]) > 0.0:
        chain = chain[::-1]
    return chain


def cut_gear(cutter_polyline, teeth, profile_shift, steps, outer_radius, *, phi_max=None,
             blank_segments=4096, pitch=RACK_PITCH):
    """Cut a gear from a blank disc with a rolling rack cutter (Section 2.3, Eq 6).

    Parameters
    ----------
    cutter_polyline : array_like, shape (n, 2)
        Cutter in the rack frame ``(v, zeta)`` [module units], gear tooth 0 centred on
        ``v = 0``: either the open cutter edge over one pitch (e.g.
        :func:`gearmodel.profiles.rack.cutter_outline` with ``periods=1``), or a closed polyline (first
        point repeated) of one cutter body. It is repeated every ``pitch``.
    teeth : int
        ``z``; the generating (rolling) radius is ``r_p = z/2``.
    profile_shift : float
        ``x``: the cutter reference line lies at ``r_p + x`` from the gear centre (E2).
    steps : int
        Number of cutter positions, equally spaced in ``phi`` over ``[-phi_max, phi_max]``.
    outer_radius : float
        Blank radius ``r_a`` [module units].
    phi_max : float, optional
        Half generating range [rad]; default :func:`generating_range`, the range in which
        the cutter can touch the sector of tooth 0.
    blank_segments : int
        Sides of the blank polygon (its vertices lie on ``r_a``).
    pitch : float
        Rack pitch [module units], ``pi`` for a gear of ``z`` teeth.

    Returns
    -------
    CutGear

    Notes
    -----
    The scallop height left by the step ``dphi = 2 phi_max / (steps - 1)`` on a generated
    curve of curvature radius ``R`` is ``~ R dphi^2 / 8`` (module units).
    """
    z = int(teeth)
    steps = int(steps)
    if z < 3:
        raise ValueError("teeth must be >= 3")
    if steps < 2:
        raise ValueError("steps must be >= 2")
    ra = float(outer_radius)
    x = float(profile_shift)
    pts = np.asarray(cutter_polyline, dtype=float)
    if phi_max is None:
        phi_max = generating_range(z, x, ra, float(pts[:, 1].min()))
    phi = np.linspace(-phi_max, phi_max, steps)
    # the window must cover |X| <= r_a at every position (shift within +-pitch/2)
    periods = int(np.ceil(2.0 * (ra + pitch) / pitch)) + 2
    periods += (periods + 1) % 2                   # odd: symmetric about v = 0
    zeta_top = ra - (z / 2.0 + x) + 1.0 + pts[:, 1].max() - pts[:, 1].min()
    template = _cutter_template(pts, periods, zeta_top, pitch)
    cutters = _place(template, z, x, phi, pitch)
    blank = Polygon(_circle(ra, blank_segments, closed=True))
    # only the part of each cutter inside the blank's bounding box matters
    cutters = shapely.clip_by_rect(cutters, -ra, -ra, ra, ra)
    removed = shapely.union_all(cutters)
    blank_cut = _largest(blank.difference(removed))

    half = np.pi / z
    wedge = Polygon(np.vstack([[0.0, 0.0], _circle(2.0 * ra, 64, -half, half)]))
    sector = _largest(blank_cut.intersection(wedge))
    chain = _tooth_chain(sector, half)
    # gear: copies of the tooth rotated clockwise continue the chain (as outline.gear_outline)
    body = chain[:-1]
    parts = []
    for k in range(z):
        a = -2.0 * np.pi * k / z
        rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
        parts.append(body @ rot.T)
    gear = Polygon(np.concatenate(parts)[::-1])
    return CutGear(gear=gear, tooth=chain, blank_cut=blank_cut, phi=phi, teeth=z,
                   profile_shift=x, outer_radius=ra)


def cut_involute_gear(teeth, x, ha, hb, alpha_d, alpha_c, rho_d, rho_c, steps=400, n_arc=64,
                      **kwargs):
    """:func:`cut_gear` with the asymmetric rack cutter of Figure 8 (Eqs 10-14).

    Parameters
    ----------
    teeth : int
    x, ha, hb : float
        Profile shift, addendum and dedendum [module units]; the blank radius is
        ``r_a = z/2 + x + h_a`` (Eq 4).
    alpha_d, alpha_c : float
        Drive and coast cutter pressure angles [rad].
    rho_d, rho_c : float
        Cutter tip fillet radii [module units].
    steps : int
        Cutter positions.
    n_arc : int
        Points per cutter tip arc (:func:`gearmodel.profiles.rack.cutter_outline`); the polygon is
        short of the arc by ``rho ((pi/2 - alpha)/(n_arc - 1))^2 / 8``.
    **kwargs
        Passed to :func:`cut_gear`.
    """
    edge = cutter_outline(hb, ha, alpha_d, alpha_c, rho_d, rho_c, n_arc=n_arc, periods=1)
    ra = teeth / 2.0 + x + ha
    return cut_gear(edge, teeth, x, steps, ra, **kwargs)


# --- extraction helpers --------------------------------------------------------------------

def flank_points(cut, side="drive"):
    """Boundary points of one flank of tooth 0, from the tip down to the half-pitch line.

    Parameters
    ----------
    cut : CutGear
    side : {"drive", "coast"}
        The drive flank is the right-hand one (x > 0). The coast flank is returned mirrored
        to ``x > 0`` so that the right-hand formulas apply with the coast parameters.

    Returns
    -------
    ndarray, shape (n, 2)
        Points [module units]; the blank's tip-arc vertices (``r = r_a``) are left out, the
        point where the flank meets the tip circle is kept.
    """
    chain = cut.tooth
    r = np.hypot(chain[:, 0], chain[:, 1])
    on_tip = r >= cut.outer_radius * (1.0 - 1e-12)
    idx = np.nonzero(on_tip)[0]
    if idx.size:
        first, last = idx[0], idx[-1]
    else:                                          # pointed tooth: split at the top point
        first = last = int(np.argmax(r))
    if side == "drive":
        return chain[last + 1:] if idx.size else chain[last:]
    if side == "coast":
        pts = chain[:first][::-1] if idx.size else chain[:first + 1][::-1]
        return pts * np.array([-1.0, 1.0])
    raise ValueError("side must be 'drive' or 'coast'")


def involute_deviation(points, teeth, profile_shift, pressure_angle):
    """Signed normal distance of points from the right-hand involute flank [module units].

    Involutes of one base circle are parallel curves: the point at polar angle ``psi`` and
    radius ``r`` lies on the involute unwound at ``psi + inv(alpha_r)``, at the normal
    distance ``r_b (psi + inv(alpha_r) - phi_b)`` from the flank of Eq 2 (base angle
    ``phi_b`` of :func:`gearmodel.profiles.involute.involute_base_angle`). Positive: outside the
    analytic tooth (material left standing). Exact for ``r >= r_b``.
    """
    pts = np.atleast_2d(np.asarray(points, dtype=float))
    r = np.hypot(pts[:, 0], pts[:, 1])
    psi = np.arctan2(pts[:, 0], pts[:, 1])
    rb = float(base_radius(teeth, pressure_angle))
    phib = float(involute_base_angle(teeth, profile_shift, pressure_angle))
    return rb * (psi + inv_of_radius(r, rb) - phib)


def profile_deviation(points, reference):
    """Signed distance of points from a reference outline polyline [module units].

    Parameters
    ----------
    points : array_like, shape (n, 2)
    reference : array_like, shape (m, 2)
        Analytic outline, e.g. :func:`gearmodel.profiles.outline.tooth_outline` (open, closed through
        the gear centre for the sign) or :func:`gearmodel.profiles.outline.gear_outline` (closed).

    Returns
    -------
    ndarray
        Normal distance to the polyline, positive outside the reference region (material
        left standing), negative inside (material removed).
    """
    pts = np.atleast_2d(np.asarray(points, dtype=float))
    ref = np.asarray(reference, dtype=float)
    geoms = shapely.points(pts)
    dist = shapely.distance(geoms, LineString(ref))
    region = Polygon(ref if np.allclose(ref[0], ref[-1]) else np.vstack([ref, [[0.0, 0.0]]]))
    inside = shapely.contains_xy(region, pts[:, 0], pts[:, 1])
    return np.where(inside, -dist, dist)


def undercut_radius_from_cut(cut, pressure_angle, side="drive", tol=1e-9):
    """Radius where the cut flank leaves the involute (``r_uc`` from cutting) [module units].

    Going down the flank from the tip, the involute deviation
    (:func:`involute_deviation`) stays at the scallop level; below ``r_uc`` the tip fillet
    has removed material and the deviation falls steeply. ``r_uc`` is the zero of the
    deviation interpolated between the last point on the involute (the corner where a
    cutter flank position meets the cut fillet) and the first point below ``-tol``. Its
    error is the scallop height of the cut fillet divided by the slope of the deviation.

    Parameters
    ----------
    cut : CutGear
    pressure_angle : float
        Cutter pressure angle of this flank [rad].
    side : {"drive", "coast"}
    tol : float
        Deviation below ``-tol`` counts as leaving the involute [module units]. On the
        involute the cut points are scallop cusps or lie on a cutter flank, so their
        deviation is ``>= 0`` up to rounding; the default ``1e-9`` therefore marks the first
        fillet point. (A larger ``tol`` skips fillet points that cross the involute at a
        shallow angle and biases ``r_uc`` low.)
    """
    pts = flank_points(cut, side)
    d = involute_deviation(pts, cut.teeth, cut.profile_shift, pressure_angle)
    r = np.hypot(pts[:, 0], pts[:, 1])
    off = np.nonzero(d < -tol)[0]
    if off.size == 0:
        return float(r.min())
    k = int(off[0])
    if k == 0:
        return float(r[0])
    # the corner: zero of the deviation between the last involute point and the first
    # fillet point below it
    return float(np.interp(0.0, [d[k], d[k - 1]], [r[k], r[k - 1]]))


def thickness_angle(cut, radii, n_circle=4000):
    """Angular tooth thickness of tooth 0 at the given radii, from the cut polygon [rad].

    The circle of radius ``r`` over the sector ``|psi| <= pi/z`` (a polyline of ``n_circle``
    segments) is intersected with the gear; the angle spanned by the piece nearest to
    ``psi = 0`` (an asymmetric tooth is off the centreline near its tip) is the tooth
    thickness angle (compare Eq 67,
    :func:`gearmodel.profiles.involute.tooth_thickness_angle`).
    """
    half = np.pi / cut.teeth
    out = []
    for r in np.atleast_1d(np.asarray(radii, dtype=float)):
        arc = LineString(_circle(r, n_circle, -half, half))
        inter = cut.gear.intersection(arc)
        pieces = getattr(inter, "geoms", [inter])
        best, gap = np.nan, np.inf
        for g in pieces:
            c = np.asarray(getattr(g, "coords", []))
            if len(c) < 2:
                continue
            psi = np.arctan2(c[:, 0], c[:, 1])
            off = max(psi.min(), 0.0) - min(psi.max(), 0.0)     # 0 when it spans psi = 0
            if off < gap:
                best, gap = psi.max() - psi.min(), off
        out.append(best)
    return np.asarray(out)


# --- helical gears -------------------------------------------------------------------------

def helical_sections(transverse_outline, width, helix_angle, teeth, module, n_sections):
    """Transverse sections of a helical gear along the face width (Section 2.4, Eq 60).

    Parameters
    ----------
    transverse_outline : array_like, shape (n, 2)
        Transverse profile at the bottom face ``s = 0``, centred on the gear axis.
    width : float
        Face width ``H`` (same length unit as ``module``).
    helix_angle : float
        Pitch helix angle ``beta_p`` [rad]; positive turns the sections counter-clockwise
        with increasing ``s``.
    teeth : int
    module : float
        Transverse module ``m_t`` (Eq 60 writes ``m_r``, ERRATA E28).
    n_sections : int
        Number of sections, equally spaced over ``0 <= s <= H`` (>= 2).

    Returns
    -------
    s : ndarray, shape (n_sections,)
        Axial positions.
    rotation : ndarray, shape (n_sections,)
        Helix rotation of each section ``Theta s / H`` [rad], with the total
        ``Theta = 2 H tan(beta_p) / (N m_t)`` of Eq 60.
    outlines : ndarray, shape (n_sections, n, 2)
        The transverse outline rotated by ``rotation`` about the axis.
    """
    n_sections = int(n_sections)
    if n_sections < 2:
        raise ValueError("n_sections must be >= 2")
    pts = np.asarray(transverse_outline, dtype=float)
    total = float(helix_rotation(width, helix_angle, teeth, module))
    s = np.linspace(0.0, float(width), n_sections)
    rot = total * s / float(width)
    c, sn = np.cos(rot)[:, None], np.sin(rot)[:, None]
    outlines = np.stack([c * pts[None, :, 0] - sn * pts[None, :, 1],
                         sn * pts[None, :, 0] + c * pts[None, :, 1]], axis=-1)
    return s, rot, outlines
