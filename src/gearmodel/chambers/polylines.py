"""Polygon and polyline helpers of the chamber placement (:mod:`gearmodel.chambers.placement`):
the nearest points of many polyline pairs at once, the segments of a gear outline that leave
both addendum discs, the faces of a deformed chamber that lie inside both gears, and placed
outlines cut down to the vertices that their clips to a rectangle need
(:func:`placed_near_rect`).

Lengths in module units, as in the placement.
"""

from __future__ import annotations

import numpy as np
import shapely
from numba import njit
from shapely.geometry import Polygon

__all__ = ["clip_outlines", "clip_to_domain", "cut_outline", "drop_overlap_lobes", "fits_wedge",
           "line_locate", "nearest_points", "offset_ring", "placed_near_rect",
           "segment_leaves_discs"]


#: segments per block of the coarse pass of :func:`nearest_points`
_BLOCK = 16


def nearest_points(A, B):
    """End points of ``shapely.shortest_line`` between the polylines ``A[i]`` and ``B[i]``
    (``(n, P, 2)`` and ``(n, Q, 2)``): ``(n, 2, 2)``, the same numbers.

    GEOS takes the first nearest pair of segments in their order (and stops at the first
    pair that touches). No segment farther from the other line than the nearest pair of
    sampled vertices can hold a nearest pair; the lines are cut to the runs of segments that
    can (:func:`_candidate_runs`), which keeps every nearest pair in the same order, and GEOS
    finds it there.
    """
    runs = _candidate_runs(np.ascontiguousarray(A, dtype=float),
                           np.ascontiguousarray(B, dtype=float), _BLOCK)
    la = _sub_lines(A, runs[:, 0], runs[:, 1] + 1)
    lb = _sub_lines(B, runs[:, 2], runs[:, 3] + 1)
    return shapely.get_coordinates(shapely.shortest_line(la, lb)).reshape(-1, 2, 2)


@njit(cache=True, error_model="numpy")
def _candidate_runs(A, B, block):
    """Per row the first and last segment of ``A`` and of ``B`` that can hold a nearest pair
    of segments: ``(n, 4)`` (a0, a1, b0, b1).

    The nearest pair of vertices at the ends of blocks of ``block`` segments bounds the
    distance (times ``1 + 1e-9``, plus 1e-12). A segment of a nearest pair has a bounding box
    within the bound of its partner's, which lies in a block whose box is within the bound of
    its own block's: the blocks are paired first, then their segments.
    """
    n, P, Q = A.shape[0], A.shape[1] - 1, B.shape[1] - 1
    ka, kb = (P + block - 1) // block, (Q + block - 1) // block
    out = np.empty((n, 4), dtype=np.int64)
    abox, bbox = np.empty((ka, 4)), np.empty((kb, 4))
    for i in range(n):
        bound = np.inf
        for j in range(ka + 1):
            xa, ya = A[i, min(j * block, P), 0], A[i, min(j * block, P), 1]
            for k in range(kb + 1):
                d = np.hypot(xa - B[i, min(k * block, Q), 0], ya - B[i, min(k * block, Q), 1])
                bound = min(bound, d)
        bound = bound * (1.0 + 1e-9) + 1e-12
        _block_boxes(A[i], block, abox)
        _block_boxes(B[i], block, bbox)
        a0, a1, b0, b1 = P, -1, Q, -1
        for j in range(ka):
            for k in range(kb):
                if _box_gap(abox[j], bbox[k]) > bound:
                    continue
                for sa in range(j * block, min((j + 1) * block, P)):
                    boxa = _segment_box(A[i], sa)
                    for sb in range(k * block, min((k + 1) * block, Q)):
                        if _box_gap(boxa, _segment_box(B[i], sb)) <= bound:
                            a0, a1 = min(a0, sa), max(a1, sa)
                            b0, b1 = min(b0, sb), max(b1, sb)
        out[i, 0], out[i, 1], out[i, 2], out[i, 3] = a0, a1, b0, b1
    return out


@njit(cache=True, error_model="numpy")
def _block_boxes(X, block, box):
    """Bounding boxes (xmin, ymin, xmax, ymax) of the blocks of ``block`` segments of the
    polyline ``X`` (K, 2), into ``box``."""
    m = X.shape[0] - 1
    for j in range(box.shape[0]):
        lo, hi = j * block, min((j + 1) * block, m)
        box[j, 0], box[j, 1] = X[lo, 0], X[lo, 1]
        box[j, 2], box[j, 3] = X[lo, 0], X[lo, 1]
        for v in range(lo + 1, hi + 1):
            box[j, 0] = min(box[j, 0], X[v, 0])
            box[j, 1] = min(box[j, 1], X[v, 1])
            box[j, 2] = max(box[j, 2], X[v, 0])
            box[j, 3] = max(box[j, 3], X[v, 1])


@njit(cache=True, error_model="numpy")
def _segment_box(X, s):
    """Bounding box of segment ``s`` of the polyline ``X``."""
    return (min(X[s, 0], X[s + 1, 0]), min(X[s, 1], X[s + 1, 1]),
            max(X[s, 0], X[s + 1, 0]), max(X[s, 1], X[s + 1, 1]))


@njit(cache=True, error_model="numpy")
def _box_gap(p, q):
    """Distance between two bounding boxes (0 where they overlap)."""
    dx = max(0.0, max(p[0] - q[2], q[0] - p[2]))
    dy = max(0.0, max(p[1] - q[3], q[1] - p[3]))
    return np.hypot(dx, dy)


@njit(cache=True, error_model="numpy")
def line_locate(X, p):
    """``shapely.line_locate_point`` of the points ``p[i]`` (n, 2) on the polylines ``X[i]``
    (n, K, 2): the arc length [module units] from the start of the line to the point of it
    nearest to ``p[i]`` (the first such in the line's order), as GEOS computes it (the same
    operations in the same order: its ``LengthIndexOfPoint``), bit for bit."""
    out = np.empty(X.shape[0])
    for i in range(X.shape[0]):
        px, py = p[i, 0], p[i, 1]
        best, at, start = np.finfo(np.float64).max, -1.0, 0.0
        for k in range(X.shape[1] - 1):
            ax, ay, bx, by = X[i, k, 0], X[i, k, 1], X[i, k + 1, 0], X[i, k + 1, 1]
            d = _point_to_segment(px, py, ax, ay, bx, by)
            if px == ax and py == ay:
                f = 0.0
            elif px == bx and py == by:
                f = 1.0
            else:
                dx, dy = bx - ax, by - ay
                f = ((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy)
            length = np.sqrt((ax - bx) * (ax - bx) + (ay - by) * (ay - by))
            m = start if f <= 0.0 else (start + f * length if f <= 1.0 else start + length)
            if d < best and m > -1.0:
                at, best = m, d
            start += length
        out[i] = at
    return out


@njit(cache=True, error_model="numpy")
def _point_to_segment(px, py, ax, ay, bx, by):
    """Distance of ``(px, py)`` from the segment ``a -> b``, as GEOS's
    ``Distance::pointToSegment`` computes it."""
    if ax == bx and ay == by:
        return np.sqrt((px - ax) * (px - ax) + (py - ay) * (py - ay))
    len2 = (bx - ax) * (bx - ax) + (by - ay) * (by - ay)
    r = ((px - ax) * (bx - ax) + (py - ay) * (by - ay)) / len2
    if r <= 0.0:
        return np.sqrt((px - ax) * (px - ax) + (py - ay) * (py - ay))
    if r >= 1.0:
        return np.sqrt((px - bx) * (px - bx) + (py - by) * (py - by))
    s = ((ay - py) * (bx - ax) - (ax - px) * (by - ay)) / len2
    return np.abs(s) * np.sqrt(len2)


def _sub_lines(X, first, last):
    """Linestrings of the vertices ``first[i] .. last[i]`` (inclusive) of ``X[i]``."""
    cnt = last - first + 1
    rows = np.repeat(np.arange(len(X)), cnt)
    k = np.arange(rows.size) - np.repeat(np.cumsum(cnt) - cnt, cnt)
    return shapely.linestrings(X[rows, first[rows] + k], indices=rows)


def segment_leaves_discs(p1, p2, a, ra, n=16):
    """Per segment ``p1 -> p2`` (arrays (M, 2)): whether it leaves both addendum discs."""
    t = np.linspace(0.0, 1.0, n)[:, None, None]
    pts = p1[None] * (1.0 - t) + p2[None] * t                     # (n, M, 2)
    lim = ra * (1.0 + 1e-9)
    off = (np.hypot(pts[..., 0], pts[..., 1]) > lim) & (np.hypot(pts[..., 0] - a, pts[..., 1]) > lim)
    return off.any(axis=0)


#: largest share of the DC area in faces dropped by :func:`drop_overlap_lobes`
_SLIVER = 1e-6


def drop_overlap_lobes(dcs, X1, X2):
    """Deformed DCs (invalid rings) without the faces that lie inside both gears.

    The gear outlines are polylines. Where two flanks touch (both flanks at the dual-flank
    centre distance, the drive flanks in single flank) the two outlines may cross: the
    dual-flank phase of :func:`gearmodel.profiles.outline.mesh_phase` is the smallest overlap of
    the two polygons, not zero (3e-9 module units squared for a z = 14 Sobol design of
    ``table15_asymmetric``; 1.4e-6 where a tip corner, which is not part of the working
    profiles the segments are drawn between, cuts the mating flank; 1.9e-4 where the tip of
    one gear grazes the fillet of the other, which Eq 300's circles do not see). The segment
    between the facing flanks is then the zero-length line at one crossing, and the ring,
    running from it along one outline and back along the other, passes the second crossing
    twice: a bow-tie whose small lobe is the overlap. An invalid ring broke every later
    overlay (GEOS ``TopologyException: side location conflict`` / ``found non-noded
    intersection`` in the variable-area overlays of :mod:`gearmodel.chambers.ports`).

    The DC is the fluid the ring encloses: its ``make_valid`` faces less those inside both
    gears (an overlap's interior lies inside both outlines) and less hairline faces between an
    overlap and a segment (together below ``_SLIVER`` of the largest face; 7.5e-9 of 0.72).
    Where an overlap splits the chamber (a tip grazing the other gear's fillet between two
    contacts) the DC is the multi-part pocket. A ring with a face inside the material of one
    gear only (a segment across a tooth, far from the mesh) is returned unchanged, to be
    treated as before: Rule 2 takes an invalid DC as not formable. Valid rings never come
    here, so every table that built before is unchanged.
    """
    out = np.array(dcs, dtype=object)
    for j, dc in enumerate(out):
        parts = shapely.get_parts(shapely.make_valid(dc))
        faces = [p for p in parts if shapely.get_type_id(p) == 3 and p.area > 0.0]
        if not faces:
            continue
        pts = shapely.get_coordinates(shapely.point_on_surface(faces))
        in1 = shapely.contains_xy(Polygon(X1[j]), pts[:, 0], pts[:, 1])
        in2 = shapely.contains_xy(Polygon(X2[j]), pts[:, 0], pts[:, 1])
        fluid = sorted((f for f, s in zip(faces, in1 & in2) if not s), key=lambda f: -f.area)
        if not fluid:
            continue
        tiny = _SLIVER * fluid[0].area
        big = [f for f in fluid if f.area > tiny]
        hair = sum(f.area for f in fluid if f.area <= tiny)
        if hair > tiny or any(f.area > tiny for f, a, b in zip(faces, in1, in2) if a != b):
            continue
        out[j] = big[0] if len(big) == 1 else shapely.MultiPolygon(big)
    return out


#: ring units (teeth) that :func:`cut_outline` keeps, about ring unit 0: every chamber of pair
#: 0 lies at ring teeth 0 to 2 of either gear
_KEPT_UNITS = (-2, -1, 0, 1, 2, 3)
#: angular margin [rad] of :func:`fits_wedge`
_WEDGE_MARGIN = 1e-6


def cut_outline(ring, teeth):
    """A closed gear-frame ring of ``teeth`` equal units (a gear outline or its addendum
    outline) cut down to the units :data:`_KEPT_UNITS` and closed through the centre.

    Returns
    -------
    cut : ndarray (K, 2)
        Units 0 to 3, the centre, units ``N - 2`` and ``N - 1``: it starts where ``ring``
        starts and runs as it does.
    wedge : (float, float)
        Centre and half width [rad] of the polar-angle wedge in which the cut and the whole
        ring bound the same area: outside the angles of the units left out and of the two
        chords through the centre.

    None for fewer than 9 units (too few to leave any out).
    """
    z = int(teeth)
    if z < len(_KEPT_UNITS) + 3:
        return None
    per = len(ring) // z
    cut = np.vstack([ring[:4 * per], np.zeros((1, 2)), ring[(z - 2) * per:]])
    out = ring[4 * per - 1:(z - 2) * per + 1]            # units 4 .. N - 3 and the chord ends
    ang = np.unwrap(np.arctan2(out[:, 1], out[:, 0]))
    lo, hi = float(ang.min()), float(ang.max())
    return cut, (0.5 * (lo + hi) + np.pi, np.pi - 0.5 * (hi - lo))


def fits_wedge(rects, c, s, x0, wedge):
    """Whether each rectangle ``rects`` (M, 4: xmin, ymin, xmax, ymax; pump frame) lies in the
    polar-angle wedge ``(centre, half width)`` [rad] of a gear frame placed by the rotation
    ``(c, s)`` (M,) about its centre ``(x0, 0)`` (with :data:`_WEDGE_MARGIN`): it leaves the
    centre out and its four corners, which then span less than a half turn about it, lie in
    the wedge."""
    r = np.asarray(rects, dtype=float)
    x = r[:, [0, 2, 2, 0]] - x0
    y = r[:, [1, 1, 3, 3]]
    u = c[:, None] * x + s[:, None] * y
    v = c[:, None] * y - s[:, None] * x
    phi = np.angle(np.exp(1j * (np.arctan2(v, u) - wedge[0])))     # from the wedge centre
    holds = (r[:, 0] <= x0) & (r[:, 2] >= x0) & (r[:, 1] <= 0.0) & (r[:, 3] >= 0.0)
    return (~holds & (np.abs(phi).max(axis=1) < wedge[1] - _WEDGE_MARGIN)
            & (phi.max(axis=1) - phi.min(axis=1) < np.pi))


def offset_ring(ring, eps):
    """The clockwise closed ring ``ring`` (K, 2; the area on its right) moved ``eps`` [module
    units] to its left (out of the area) along the normal at each vertex, the mean of the
    unit directions of the vertex's two edges (repeated points skipped)."""

    def unit(d):
        n = np.hypot(d[:, 0], d[:, 1])
        return np.divide(d, n[:, None], out=np.zeros_like(d), where=n[:, None] > 0.0)

    t = unit(ring - np.roll(ring, 1, axis=0)) + unit(np.roll(ring, -1, axis=0) - ring)
    t = unit(t)
    return ring + eps * np.column_stack([-t[:, 1], t[:, 0]])


def clip_outlines(g, eps=0.0):
    """The outlines that :func:`clip_to_domain` clips a chamber of the geometry ``g``
    (:class:`gearmodel.chambers.placement.ChamberGeometry`) to: ``[(gear, ring, cut), ...]``
    for the addendum outline (gear 1, gear 2) and the gear outline (gear 1, gear 2), each
    with its :func:`cut_outline`. ``eps`` > 0 grows the addendum outline and shrinks the gear
    by ``eps`` [module units] (:func:`offset_ring`), off every edge a chamber shares with
    them."""
    out = []
    for ring in (offset_ring(g.addendum_coords(), eps) if eps else g.addendum_coords(),
                 offset_ring(g.ring, -eps) if eps else g.ring):
        cut = cut_outline(ring, g.teeth)
        out += [(1, ring, cut), (2, ring, cut)]
    return out


def clip_to_domain(g, dcs, turns, rows, outlines):
    """Chambers ``dcs`` at the phases ``rows`` of a batch (:meth:`ChamberGeometry.turns
    <gearmodel.chambers.placement.ChamberGeometry.turns>` ``turns``) clipped to the addendum
    discs and cut by the gears (:func:`clip_outlines` ``outlines``), overlaying only the parts
    of the outlines inside each chamber's bounding box.

    Where that box lies at the teeth near the mesh (:func:`fits_wedge`), the outlines are
    placed cut down to those teeth (:func:`cut_outline`), and each with only the vertices its
    clip to the box needs (:func:`placed_near_rect`): the clipped parts are the same, vertex
    for vertex.
    """
    bb = shapely.bounds(dcs)
    bb[:, :2] -= 1e-3
    bb[:, 2:] += 1e-3
    clip = np.empty((4, len(rows)), dtype=object)
    for q, (which, ring, cut) in enumerate(outlines):
        c, s = (turns[0], turns[1]) if which == 1 else (turns[2], turns[3])
        near = np.zeros(len(rows), dtype=bool) if cut is None else fits_wedge(
            bb, c[rows], s[rows], 0.0 if which == 1 else g.center_distance, cut[1])
        polys = np.empty(len(rows), dtype=object)
        x0 = 0.0 if which == 1 else float(g.center_distance)
        for sel, pts in ((near, None if cut is None else cut[0]), (~near, ring)):
            if sel.any():
                polys[sel] = placed_near_rect(pts, c[rows[sel]], s[rows[sel]], x0, bb[sel])
        clip[q] = [shapely.clip_by_rect(poly, *b) for poly, b in zip(polys, bb)]
    return shapely.difference(shapely.intersection(dcs, shapely.union(clip[0], clip[1])),
                              shapely.union(clip[2], clip[3]))


def placed_near_rect(ring, c, s, x0, rects):
    """Polygons of a gear-frame ring placed per row, each with only the vertices that
    ``shapely.clip_by_rect`` to its rectangle needs (:func:`_near_rect`): the clipped
    polygons are those of the whole placed ring, vertex for vertex, at a fraction of the
    vertices.

    Parameters
    ----------
    ring : ndarray (K, 2)
        Closed ring in the gear frame [module units], the first point not repeated.
    c, s : ndarray (M,)
        Cosine and sine of the rotation of each row about the gear centre.
    x0 : float
        The gear centre ``(x0, 0)`` [module units]: the coordinates are those of
        :meth:`ChamberGeometry.placed <gearmodel.chambers.placement.ChamberGeometry.placed>`
        (``c x - s y + x0, s x + c y``; no addition for ``x0 = 0``).
    rects : ndarray (M, 4)
        The rectangle of each row (xmin, ymin, xmax, ymax) [module units].

    Returns
    -------
    ndarray of object (M,)
        Polygons.
    """
    pts = np.ascontiguousarray(ring, dtype=float)
    xy, cnt = _near_rect(pts, np.ascontiguousarray(c, dtype=float),
                         np.ascontiguousarray(s, dtype=float), float(x0),
                         np.ascontiguousarray(rects, dtype=float), x0 != 0.0)
    index = np.repeat(np.arange(len(cnt)), cnt)
    return shapely.polygons(shapely.linearrings(xy, indices=index))


@njit(cache=True, error_model="numpy")
def _near_rect(ring, c, s, x0, rects, shifted):
    """The vertices of ``ring`` placed per row (``c * x - s * y (+ x0), s * x + c * y``) that
    a rectangle clip needs: those inside or on the rectangle, and the two ends of every edge
    whose region outside it (left, right, below, above or a corner: a convex region that
    leaves the rectangle out) changes; the first vertex always. A run of vertices in one
    outside region becomes the chord between its ends, which stays in that region: the ring
    keeps its crossings of the rectangle's boundary, and its winding about every point of
    the rectangle. A ring left with fewer than three vertices (all in one outside region) is
    kept whole. Returns the kept vertices (rows one after the other) and the count per row.
    """
    m, k = c.shape[0], ring.shape[0]
    out = np.empty((m * k, 2))            # an upper bound: only the kept rows are written
    cnt = np.zeros(m, dtype=np.int64)
    xy = np.empty((k, 2))
    code = np.empty(k, dtype=np.int64)
    n = 0
    for i in range(m):
        for v in range(k):
            x = c[i] * ring[v, 0] - s[i] * ring[v, 1]
            if shifted:
                x = x + x0
            y = s[i] * ring[v, 0] + c[i] * ring[v, 1]
            xy[v, 0], xy[v, 1] = x, y
            code[v] = ((1 if x < rects[i, 0] else 0) + (2 if x > rects[i, 2] else 0)
                       + (4 if y < rects[i, 1] else 0) + (8 if y > rects[i, 3] else 0))
        start = n
        for v in range(k):
            before, after = code[v - 1] if v > 0 else code[k - 1], code[(v + 1) % k]
            if v == 0 or code[v] == 0 or code[v] != before or code[v] != after:
                out[n, 0], out[n, 1] = xy[v, 0], xy[v, 1]
                n += 1
        if n - start < 3:
            n = start
            for v in range(k):
                out[n, 0], out[n, 1] = xy[v, 0], xy[v, 1]
                n += 1
        cnt[i] = n - start
    return out[:n], cnt
