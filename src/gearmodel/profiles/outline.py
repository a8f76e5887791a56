"""Tooth, gear and gear-pair outlines as point polygons (for drawings and geometric checks).

The outlines are built from the same functions as the design model: the involute of
:mod:`gearmodel.profiles.involute` (Eqs 1-5, mirrored per ERRATA E1), the generated root fillet of
:mod:`gearmodel.profiles.fillet` (Eqs 6-16) and the start of the working involute ``r_uc`` of
:mod:`gearmodel.profiles.undercut` (Eqs 17-18, E4). Lengths are in module units (callers scale by the
module), angles in radians.

Conventions
-----------
A tooth has its centreline on +y; the drive flank is the right-hand (x > 0) flank, the coast
flank its mirror image computed with the coast pressure angle and fillet radius. Polar angles
``psi`` are measured from +y towards +x, so a point is ``(r sin psi, r cos psi)``.

The root space between the drive flank of one tooth and the coast flank of the next consists
of the drive fillet (from ``r_uc,d`` down to the root circle ``r_r = z/2 + x - h_b``, E3), the
root arc cut by the cutter tip land and the coast fillet of the next tooth. The tooth outline
runs from the middle of the left root space (``psi = -pi/z``) to the middle of the right one
(``psi = +pi/z``). When a fillet reaches the root circle beyond the half pitch (strongly
asymmetric cutters, e.g. the z = 12 row of Table 15) it is clipped at the half-pitch line and
its remainder appears at the other end of the next tooth's outline, so that copies of the
tooth rotated by ``2 pi / z`` join into the exact gear boundary.
"""

from __future__ import annotations

import numpy as np

from gearmodel.numerics import BISECT_STEPS, bisect
from gearmodel.profiles.fillet import fillet_polar
from gearmodel.profiles.involute import (
    addendum_radius,
    base_radius,
    involute_polar_angle,
    root_radius,
    tooth_thickness_angle,
)
from gearmodel.profiles.planar import repeat_teeth, rotate
from gearmodel.profiles.rack import fillet_center
from gearmodel.profiles.undercut import undercut_radius

__all__ = ["gear_outline", "interlock_phase", "mesh_phase", "overlap_area", "pair_outline",
    "tooth_outline"]

_LAM_MIN = 1e-6          # as in gearmodel.profiles.undercut: keeps cot(lam) finite for alpha = 0


class _Flank:
    """One flank (right-hand convention) of the rack-generated tooth, in polar form."""

    def __init__(self, teeth, x, ha, hb, alpha, rho):
        self.z, self.x, self.hb, self.alpha, self.rho = int(teeth), float(x), float(hb), float(alpha), float(rho)
        self.ra = float(addendum_radius(teeth, x, ha))
        self.rr = float(root_radius(teeth, x, hb))
        self.rb = float(base_radius(teeth, alpha))
        r_uc, _, _ = undercut_radius(teeth, x, hb, alpha, rho, self.ra)
        # tolerate designs that are infeasible (no involute): keep r_uc within [r_b, r_a]
        self.r_uc = float(np.clip(r_uc[0], max(self.rb, self.rr), self.ra))
        self.lam0 = max(self.alpha, _LAM_MIN)
        self.lam_uc = self._lam_at_radius(self.r_uc)
        x0, _ = fillet_center(hb, alpha, rho)
        self.psi_root = float(x0) / (self.z / 2.0)      # fillet end on the root circle

    # fillet --------------------------------------------------------------------------
    def fillet(self, lam):
        r, psi = fillet_polar(self.z, self.x, self.hb, self.alpha, self.rho, np.asarray(lam, dtype=float))
        return np.asarray(r, dtype=float), np.asarray(psi, dtype=float)

    def _r(self, lam):
        return float(self.fillet(lam)[0])

    def _psi(self, lam):
        return float(self.fillet(lam)[1])

    def _lam_at_radius(self, radius):
        """Fillet parameter of the crossing with the involute, from the root side.

        Past the crossing the fillet radius decreases monotonically with ``lam`` down to
        ``r_r`` at ``lam = pi/2``; scanning from the root upwards brackets the crossing.
        """
        hi = np.pi / 2.0
        if radius <= self.rr:
            return hi
        lams = np.linspace(self.lam0, hi, 257)
        r = self.fillet(lams)[0]
        above = np.nonzero(r >= radius)[0]
        if above.size == 0:                 # fillet never reaches r_uc (clamped designs)
            return self.lam0
        k = above[-1]
        if k == lams.size - 1:
            return hi
        return bisect(lambda t: self._r(t) - radius, lams[k], lams[k + 1])

    def lam_at_angle(self, psi):
        """Fillet parameter in ``[lam_uc, pi/2]`` where the polar angle equals ``psi``."""
        return bisect(lambda t: self._psi(t) - psi, self.lam_uc, np.pi / 2.0)

    def fillet_polyline(self, lam_a, lam_b, n):
        lam = np.linspace(lam_a, lam_b, max(int(n), 2))
        return self.fillet(lam)

    # involute ------------------------------------------------------------------------
    def involute_polyline(self, r_top, n):
        """Involute from ``r_top`` down to ``r_uc``, uniform in the roll length."""
        s_top = np.sqrt(max(r_top * r_top - self.rb * self.rb, 0.0))
        s_uc = np.sqrt(max(self.r_uc * self.r_uc - self.rb * self.rb, 0.0))
        s = np.linspace(s_top, s_uc, max(int(n), 2))
        r = np.sqrt(self.rb * self.rb + s * s)
        r[0], r[-1] = r_top, self.r_uc
        return r, np.asarray(involute_polar_angle(r, self.z, self.x, self.alpha), dtype=float)

    def psi_involute(self, r):
        return float(involute_polar_angle(r, self.z, self.x, self.alpha))


def _arc(r, psi_a, psi_b, step=0.02):
    n = max(int(np.ceil(abs(psi_b - psi_a) / step)) + 1, 2)
    psi = np.linspace(psi_a, psi_b, n)
    return np.full(n, float(r)), psi


def _tip_radius(drive, coast, teeth, x, alpha_d, alpha_c):
    """Outer radius of the tooth: ``r_a``, or where the flanks cross on a pointed tooth."""
    ra = drive.ra

    def thickness(r):
        return float(tooth_thickness_angle(r, teeth, x, alpha_d, alpha_c))

    if thickness(ra) >= 0.0:
        return ra
    lo = max(drive.r_uc, coast.r_uc)
    if thickness(lo) <= 0.0:
        return lo
    return bisect(thickness, lo, ra)


def _space_curve(drive, coast, n_fillet):
    """Root-space boundary from the drive flank's ``r_uc`` to the next tooth's coast ``r_uc``.

    Returns polar ``(r, psi)`` in the frame of the left tooth, split at the half-pitch line
    ``psi = pi/z`` into the part that belongs to this tooth (right end of its outline) and the
    part that belongs to the next tooth (expressed in this tooth's frame, ``psi > pi/z``).
    """
    z = drive.z
    half = np.pi / z
    pitch = 2.0 * np.pi / z
    psi_root_c = pitch - coast.psi_root       # coast fillet of the next tooth on the root circle
    if drive.psi_root >= half:                # drive fillet crosses the half-pitch line
        lam_h = drive.lam_at_angle(half)
        r1, p1 = drive.fillet_polyline(drive.lam_uc, lam_h, n_fillet)
        r2a, p2a = drive.fillet_polyline(lam_h, np.pi / 2.0, max(n_fillet // 3, 2))
        r2b, p2b = _arc(drive.rr, drive.psi_root, psi_root_c)
        rc, pc = coast.fillet_polyline(np.pi / 2.0, coast.lam_uc, n_fillet)
        right = (r1, p1)
        beyond = (np.concatenate([r2a, r2b[1:], rc[1:]]),
                  np.concatenate([p2a, p2b[1:], pitch - pc[1:]]))
    elif psi_root_c <= half:                  # coast fillet of the next tooth crosses it
        lam_h = coast.lam_at_angle(pitch - half)
        rd, pd = drive.fillet_polyline(drive.lam_uc, np.pi / 2.0, n_fillet)
        ra_, pa_ = _arc(drive.rr, drive.psi_root, psi_root_c)
        rc1, pc1 = coast.fillet_polyline(np.pi / 2.0, lam_h, max(n_fillet // 3, 2))
        rc2, pc2 = coast.fillet_polyline(lam_h, coast.lam_uc, n_fillet)
        right = (np.concatenate([rd, ra_[1:], rc1[1:]]),
                 np.concatenate([pd, pa_[1:], pitch - pc1[1:]]))
        beyond = (rc2, pitch - pc2)
    else:                                     # half-pitch line on the root arc
        rd, pd = drive.fillet_polyline(drive.lam_uc, np.pi / 2.0, n_fillet)
        r1, p1 = _arc(drive.rr, drive.psi_root, half)
        r2, p2 = _arc(drive.rr, half, psi_root_c)
        rc, pc = coast.fillet_polyline(np.pi / 2.0, coast.lam_uc, n_fillet)
        right = (np.concatenate([rd, r1[1:]]), np.concatenate([pd, p1[1:]]))
        beyond = (np.concatenate([r2, rc[1:]]), np.concatenate([p2, pitch - pc[1:]]))
    # the split point lies exactly on the half-pitch line
    right[1][-1] = half
    beyond[1][0] = half
    return right, beyond


def _polar_to_xy(r, psi):
    return np.column_stack([r * np.sin(psi), r * np.cos(psi)])


def tooth_outline(teeth, x, ha, hb, alpha_d, alpha_c, rho_d, rho_c, n_involute=40, n_fillet=30):
    """One tooth from the middle of the left root space to the middle of the right one.

    Parameters
    ----------
    teeth : int
    x, ha, hb : float
        Profile shift, addendum and dedendum [module units].
    alpha_d, alpha_c : float
        Drive and coast cutter pressure angles [rad].
    rho_d, rho_c : float
        Drive and coast cutter tip fillet radii [module units].
    n_involute, n_fillet : int
        Points per involute and per fillet.

    Returns
    -------
    ndarray, shape (n, 2)
        Points ``(x, y)`` [module units], tooth centreline on +y, running from the left
        half-pitch line (``psi = -pi/z``) over the coast flank (x < 0), the tip and the drive
        flank (x > 0) to the right half-pitch line (``psi = +pi/z``): coast root arc/fillet,
        coast involute from ``r_uc,c`` to ``r_a``, tip arc, drive involute down to ``r_uc,d``,
        drive fillet down to the root circle ``r_r = z/2 + x - h_b`` (E3). A pointed tooth
        (negative tip width, Eq 28) ends where the two involutes cross below ``r_a``.
    """
    z = int(teeth)
    drive = _Flank(z, x, ha, hb, alpha_d, rho_d)
    coast = _Flank(z, x, ha, hb, alpha_c, rho_c)
    r_tip = _tip_radius(drive, coast, z, x, alpha_d, alpha_c)
    pitch = 2.0 * np.pi / z

    # right end: drive involute (top -> r_uc) + own part of the right root space
    rdi, pdi = drive.involute_polyline(r_tip, n_involute)
    (rs1, ps1), (rs2, ps2) = _space_curve(drive, coast, n_fillet)
    # left end: the part of the left root space beyond the half pitch of the previous tooth,
    # i.e. ``beyond`` rotated by one pitch, followed by the coast involute (r_uc -> top)
    rci, pci = coast.involute_polyline(r_tip, n_involute)
    rci, pci = rci[::-1], -pci[::-1]
    ps2 = ps2 - pitch
    # tip arc from the coast to the drive involute (a single point on a pointed tooth)
    p_c_top, p_d_top = -coast.psi_involute(r_tip), drive.psi_involute(r_tip)
    if p_d_top > p_c_top:
        rt, pt = _arc(r_tip, p_c_top, p_d_top, step=0.01)
    else:
        rt, pt = np.array([r_tip]), np.array([0.5 * (p_c_top + p_d_top)])
        pci[-1] = pdi[0] = pt[0]
    # consecutive pieces share their end points; _dedupe removes the repeats
    r = np.concatenate([rs2, rci, rt, rdi, rs1])
    psi = np.concatenate([ps2, pci, pt, pdi, ps1])
    r = np.clip(r, drive.rr, drive.ra)
    return _dedupe(_polar_to_xy(r, psi))


def _dedupe(pts, tol=1e-12):
    keep = np.ones(len(pts), dtype=bool)
    keep[1:] = np.any(np.abs(np.diff(pts, axis=0)) > tol, axis=1)
    return pts[keep]


def gear_outline(teeth, x, ha, hb, alpha_d, alpha_c, rho_d, rho_c, n_involute=40, n_fillet=30):
    """Closed polygon ``(N, 2)`` of the whole gear, centred at the origin [module units].

    Tooth 0 is :func:`tooth_outline` (centreline on +y); the others are copies rotated by
    multiples of ``2 pi / z``. The polygon is counter-clockwise and closed (last point equals
    the first).
    """
    z = int(teeth)
    tooth = tooth_outline(z, x, ha, hb, alpha_d, alpha_c, rho_d, rho_c, n_involute, n_fillet)
    tooth = tooth[:-1]                    # the last point is the next tooth's first point
    # the tooth outline runs clockwise (left to right over the top); rotate copies
    # clockwise so that the chain continues, then reverse to counter-clockwise
    poly = repeat_teeth(tooth, z)[::-1]
    return np.vstack([poly, poly[:1]])


def _place_gear2(poly1, center_distance, phase):
    """Gear 2: point reflection of gear 1 about the pitch point, rotated by ``phase``."""
    reflected = -poly1                    # rotation by pi about gear 1's centre
    rotated = rotate(reflected, phase)
    return rotated + np.array([center_distance, 0.0])


def overlap_area(poly1, poly2):
    """Area of the intersection of two polygons given as point arrays [module units^2]."""
    from shapely.geometry import Polygon
    return float(Polygon(poly1).intersection(Polygon(poly2)).area)


def mesh_phase(teeth, x, ha, hb, alpha_d, alpha_c, rho_d, rho_c, center_distance, n_involute=40,
               n_fillet=30, n_scan=72, poly1=None):
    """Extra rotation of gear 2 [rad] that makes the teeth interlock without overlap.

    Gear 2 is the point reflection of gear 1 about the pitch point (identical gears turning
    in opposite senses) rotated counter-clockwise about its centre by the returned phase in
    ``[0, 2 pi / z)``. The overlap area (shapely) is scanned over one pitch; the result is
    the middle of the zero-overlap interval, whose edges are refined by bisection. The
    interval shrinks to a point at the dual-flank centre distance; below it (no zero) the
    phase of the smallest overlap is returned (golden-section refinement).

    Returns
    -------
    phase : float
    min_overlap : float
        Overlap area at that phase [module units^2] (0 when the gears mesh freely).
    """
    z = int(teeth)
    if poly1 is None:
        poly1 = gear_outline(z, x, ha, hb, alpha_d, alpha_c, rho_d, rho_c, n_involute, n_fillet)
    phase, overlap, _ = interlock_phase(poly1, z, center_distance,
                                        float(addendum_radius(z, x, ha)), n_scan)
    return phase, overlap


def _overlap_areas(g1, base, center_distance, window, phases):
    """Overlap areas of gear 1 (``g1``, a polygon inside ``window``) with the reflected gear
    2 ``base`` (the coordinates of its closed ring about the origin) turned
    counter-clockwise by each of ``phases`` [rad] and moved to ``(center_distance, 0)``.

    The coordinates are those of ``shapely.affinity.rotate`` about the origin and
    ``translate`` (the same operations, for all phases at once); gear 2 is clipped to
    ``window`` (xmin, ymin, xmax, ymax) before the overlay, which leaves the overlap with
    ``g1`` as it is and the overlay a few times cheaper.

    Returns
    -------
    ndarray
        Areas [area units], one per phase.
    """
    import shapely

    ph = np.atleast_1d(np.asarray(phases, dtype=float))
    c, s = np.cos(ph), np.sin(ph)
    c = np.where(np.abs(c) < 2.5e-16, 0.0, c)[:, None]
    s = np.where(np.abs(s) < 2.5e-16, 0.0, s)[:, None]
    x, y = base[:, 0], base[:, 1]
    xr = c * x + -s * y + (0.0 - 0.0 * c + 0.0 * s)
    yr = s * x + c * y + (0.0 - 0.0 * s - 0.0 * c)
    xy = np.stack([1.0 * xr + 0.0 * yr + float(center_distance), 0.0 * xr + 1.0 * yr + 0.0],
                  axis=-1)
    g2 = shapely.clip_by_rect(shapely.polygons(xy), *window)
    return shapely.area(shapely.intersection(g1, g2))


def interlock_phase(ring, teeth, center_distance, outer_radius, n_scan=72):
    """Interlocking phase of two identical gears of any outline ``ring`` (closed or open).

    Gear 2 is the point reflection of ``ring`` rotated counter-clockwise by the phase and
    moved to ``(center_distance, 0)``. The overlap area inside the lens box is scanned over
    one pitch (:func:`_overlap_areas`); the free (zero-overlap) interval's edges are refined
    by bisection (:func:`_free_edges`).

    Returns
    -------
    phase : float
        Middle of the free interval [rad] in ``[0, 2 pi / z)``; without one, the phase of
        the smallest overlap (golden section); ``0`` when the gears never touch.
    min_overlap : float
        Overlap at ``phase`` [area units] (0 when the gears mesh freely).
    free_width : float
        Width of the free interval [rad]: ``2 pi / z`` when the gears never touch, 0 when
        they always overlap.
    """
    import shapely
    from shapely.geometry import Polygon, box

    z = int(teeth)
    poly1 = np.asarray(ring, dtype=float)
    a = float(center_distance)
    ra = float(outer_radius)
    # only the region where both addendum discs overlap matters
    bounds = (a - ra - 1e-9, -ra, ra + 1e-9, ra)
    g1 = Polygon(poly1).intersection(box(*bounds))
    shapely.prepare(g1)
    # reflected gear 2, still centred at the origin: its closed ring
    base = shapely.get_coordinates(Polygon(-poly1).exterior)
    tooth_area = Polygon(poly1).area / z
    zero_tol = 1e-13 * max(tooth_area, 1e-300)

    def area(phase):
        return float(_overlap_areas(g1, base, a, bounds, phase)[0])

    pitch = 2.0 * np.pi / z
    phases = np.arange(n_scan) * pitch / n_scan
    areas = _overlap_areas(g1, base, a, bounds, phases)
    zero = areas <= zero_tol
    if zero.all():                        # gears do not touch at all (far apart)
        return 0.0, 0.0, pitch
    if not zero.any():
        # no free interval found on the scan: golden section around the scan minimum, then
        # look for a zero-overlap interval inside the bracket
        k = int(np.argmin(areas))
        lo, hi = phases[k] - pitch / n_scan, phases[k] + pitch / n_scan
        g = (np.sqrt(5.0) - 1.0) / 2.0
        c, d = hi - g * (hi - lo), lo + g * (hi - lo)
        fc, fd = area(c), area(d)
        for _ in range(80):
            if fc <= zero_tol or fd <= zero_tol or hi - lo < 1e-14:
                break
            if fc < fd:
                hi, d, fd = d, c, fc
                c = hi - g * (hi - lo)
                fc = area(c)
            else:
                lo, c, fc = c, d, fd
                d = lo + g * (hi - lo)
                fd = area(d)
        best = c if fc <= fd else d
        fbest = min(fc, fd)
        if fbest > zero_tol:
            return float(np.mod(best, pitch)), fbest, 0.0
        left_out, right_out, inside = best - pitch / n_scan, best + pitch / n_scan, best
    else:
        # zero-overlap run on the (periodic) scan: the longest one
        k = _longest_run_start(zero)
        m = _run_length(zero, k)
        inside = phases[k] + 0.5 * (m - 1) * pitch / n_scan
        left_out = phases[k] - pitch / n_scan
        right_out = phases[k] + m * pitch / n_scan
    lo, hi = _free_edges(lambda p: _overlap_areas(g1, base, a, bounds, p) <= zero_tol,
                         np.array([left_out, right_out]), np.array([inside, inside]))
    phase = 0.5 * (lo + hi)
    return float(np.mod(phase, pitch)), area(phase), float(hi - lo)


def _free_edges(free, outside, inside):
    """Edges of a free interval by bisection, both at once: per edge, between a phase
    ``outside`` it (overlap) and one ``inside`` (free), ``BISECT_STEPS`` halvings (each
    edge stops where the midpoint no longer moves or the bracket is below 1e-13 rad).

    Parameters
    ----------
    free : callable
        Phases [rad] (array) -> whether the gears are free there (bool array).
    outside, inside : ndarray (2,)
        Brackets [rad] of the two edges.

    Returns
    -------
    lo, hi : float
        The free ends of the two brackets [rad].
    """
    out, ins = outside.astype(float).copy(), inside.astype(float).copy()
    active = np.ones(out.size, dtype=bool)
    for _ in range(BISECT_STEPS):
        mid = 0.5 * (out + ins)
        active &= (mid != out) & (mid != ins)
        ids = np.nonzero(active)[0]
        if not ids.size:
            break
        ok = free(mid[ids])
        ins[ids] = np.where(ok, mid[ids], ins[ids])
        out[ids] = np.where(ok, out[ids], mid[ids])
        active[ids] &= ~(np.abs(out[ids] - ins[ids]) < 1e-13)
    return float(ins[0]), float(ins[1])




def _run_length(mask, start):
    n = mask.size
    m = 0
    while m < n and mask[(start + m) % n]:
        m += 1
    return m


def _longest_run_start(mask):
    n = mask.size
    best, best_len = 0, -1
    for s in range(n):
        if mask[s] and not mask[(s - 1) % n]:
            length = _run_length(mask, s)
            if length > best_len:
                best, best_len = s, length
    return best


def pair_outline(teeth, x, ha, hb, alpha_d, alpha_c, rho_d, rho_c, center_distance, phase=None,
                 n_involute=40, n_fillet=30):
    """Two meshing gears: gear 1 at the origin, gear 2 at ``(center_distance, 0)``.

    Gear 2 is the point reflection of gear 1 about the pitch point ``(a/2, 0)`` rotated about
    its own centre by ``phase`` [rad]; ``phase=None`` takes the interlocking phase of
    :func:`mesh_phase`. All in module units.

    Returns
    -------
    gear1, gear2 : ndarray, shape (N, 2)
        Closed polygons.
    """
    poly1 = gear_outline(teeth, x, ha, hb, alpha_d, alpha_c, rho_d, rho_c, n_involute, n_fillet)
    if phase is None:
        phase, _ = mesh_phase(teeth, x, ha, hb, alpha_d, alpha_c, rho_d, rho_c, center_distance,
                              n_involute, n_fillet, poly1=poly1)
    return poly1, _place_gear2(poly1, float(center_distance), float(phase))
