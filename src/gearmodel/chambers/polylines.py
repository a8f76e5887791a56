"""Polygon and polyline helpers of the chamber placement (:mod:`gearmodel.chambers.placement`):
the nearest points of many polyline pairs at once, the segments of a gear outline that leave
both addendum discs, and the faces of a deformed chamber that lie inside both gears.

Lengths in module units, as in the placement.
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import Polygon

__all__ = ["drop_overlap_lobes", "nearest_points", "segment_leaves_discs"]


#: segments per block of the coarse pass of :func:`nearest_points`
_BLOCK = 16


def nearest_points(A, B):
    """End points of ``shapely.shortest_line`` between the polylines ``A[i]`` and ``B[i]``
    (``(n, P, 2)`` and ``(n, Q, 2)``): ``(n, 2, 2)``, the same numbers.

    GEOS takes the first nearest pair of segments in their order (and stops at the first
    pair that touches). A segment pair lies in a pair of blocks of ``_BLOCK`` consecutive
    segments whose bounding boxes are no farther apart than the segments; none farther apart
    than the nearest pair of sampled vertices (the block ends) can hold a nearest pair. The
    lines are cut to the blocks that can, which keeps every nearest pair in the same order.
    """
    n, P, _ = A.shape
    Q = B.shape[1]

    def blocks(X):
        m = X.shape[1] - 1
        k = -(-m // _BLOCK)
        idx = np.minimum(np.arange(k * _BLOCK + 1).reshape(1, -1), m)[0]
        V = X[:, idx]                                               # padded with the last
        lo = np.minimum.reduce([V[:, j:j + k * _BLOCK:_BLOCK] for j in range(_BLOCK + 1)])
        hi = np.maximum.reduce([V[:, j:j + k * _BLOCK:_BLOCK] for j in range(_BLOCK + 1)])
        ends = V[:, ::_BLOCK]                                      # block end vertices
        return lo, hi, ends, k

    alo, ahi, aend, ka = blocks(A)
    blo, bhi, bend, kb = blocks(B)
    # an upper bound of the distance: the nearest pair of block end vertices
    dv = np.hypot(aend[:, :, None, 0] - bend[:, None, :, 0], aend[:, :, None, 1] - bend[:, None, :, 1])
    bound = dv.reshape(n, -1).min(axis=1) * (1.0 + 1e-9) + 1e-12
    gap = np.maximum(0.0, np.maximum(alo[:, :, None] - bhi[:, None], blo[:, None] - ahi[:, :, None]))
    near = np.hypot(gap[..., 0], gap[..., 1]) <= bound[:, None, None]      # (n, ka, kb)
    ka_hit, kb_hit = near.any(axis=2), near.any(axis=1)
    a0 = np.argmax(ka_hit, axis=1)
    a1 = ka - 1 - np.argmax(ka_hit[:, ::-1], axis=1)
    b0 = np.argmax(kb_hit, axis=1)
    b1 = kb - 1 - np.argmax(kb_hit[:, ::-1], axis=1)
    la = _sub_lines(A, a0 * _BLOCK, np.minimum((a1 + 1) * _BLOCK, P - 1))
    lb = _sub_lines(B, b0 * _BLOCK, np.minimum((b1 + 1) * _BLOCK, Q - 1))
    return shapely.get_coordinates(shapely.shortest_line(la, lb)).reshape(-1, 2, 2)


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
