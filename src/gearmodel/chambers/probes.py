"""Point location in many polygons at once: which of a list of polygonal areas contains each
probe point (the neighbour probes of :mod:`gearmodel.chambers.openings` and
:mod:`gearmodel.chambers.interfaces`), as compiled loops (numba).

The areas (shapely polygons or multi-polygons, holes included, in module units) are indexed
once (:func:`polygon_index`): their boundary edges sorted into horizontal slabs of each
area's bounding box. A point lies in an area when a ray from it in the ``+x`` direction
crosses the area's edges an odd number of times; only the edges in the point's slab can
cross. A gear outline, the same at every step, is indexed once in its own frame by the polar
angle about its centre (:func:`outline_index`) and placed per step; its ray runs away from
the centre, and only the edges at the point's polar angle can cross it. This is the
ray-crossing rule of GEOS's point-in-area locator behind ``shapely.contains_xy``: the two
agree except for points within rounding of an edge (GEOS takes a point on the boundary as
outside; the probes lie ``1e-6`` module units off every edge).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import shapely
from numba import njit

__all__ = ["OutlineIndex", "PolygonIndex", "in_outline", "locate", "locate_point", "outline_index",
           "polar_bins", "polygon_index"]

#: boundary edges per slab of an area (the slab count is the area's edge count over this)
_EDGES_PER_SLAB = 4
#: most slabs of one area
_MAX_SLABS = 4096
#: angular bins of an :class:`OutlineIndex`
_POLAR_BINS = 4096


class PolygonIndex(NamedTuple):
    """Boundary edges of ``M`` areas sorted into slabs (:func:`polygon_index`)."""

    box: np.ndarray      #: bounding boxes (M, 4): xmin, ymin, xmax, ymax
    first: np.ndarray    #: first slab of each area (M + 1,): area ``g`` has ``first[g+1] - first[g]``
    start: np.ndarray    #: first entry of each slab in ``items`` (S + 1,)
    items: np.ndarray    #: edge indices per slab
    edges: np.ndarray    #: edges (E, 4): x0, y0, x1, y1

    @property
    def size(self):
        return len(self.box)


class OutlineIndex(NamedTuple):
    """One closed outline in its own frame indexed by the polar angle about its origin, and
    its placement in the pump frame (:func:`outline_index`, :meth:`placed`).

    A point lies inside when the ray from it away from the origin crosses the outline an
    odd number of times; only the edges whose angular span holds the point's polar angle can
    cross it. Inside ``r_in`` of the origin every point is inside, beyond ``r_out`` outside.
    """

    start: np.ndarray    #: first entry of each angular bin in ``items`` (B + 1,)
    items: np.ndarray    #: edge indices per bin
    edges: np.ndarray    #: edges (E, 4): x0, y0, x1, y1 in the outline's frame
    r_in: float
    r_out: float
    cos: float = 1.0     #: the outline turned counter-clockwise by an angle of this cosine,
    sin: float = 0.0     #: this sine,
    x0: float = 0.0      #: and its origin moved to ``(x0, 0)``

    def placed(self, angle, x0=0.0):
        """The outline turned counter-clockwise by ``angle`` [rad] about its origin and moved
        to ``(x0, 0)``."""
        return self._replace(cos=float(np.cos(angle)), sin=float(np.sin(angle)), x0=float(x0))


def outline_index(ring, encloses_origin=False):
    """:class:`OutlineIndex` of the closed ring ``ring`` (K, 2; first point not repeated).

    With ``encloses_origin`` (a gear outline about its centre) ``r_in`` is the least distance
    of its edges from the origin and ``r_out`` the largest vertex radius (each moved off by
    1e-12 of itself for rounding); else 0 and infinity."""
    p0 = np.ascontiguousarray(ring, dtype=float).reshape(-1, 2)
    edges = np.column_stack([p0, np.roll(p0, -1, axis=0)]) if len(p0) else np.zeros((0, 4))
    r_in, r_out = 0.0, np.inf
    if encloses_origin and len(p0):
        d = edges[:, 2:] - p0
        t = np.clip(-np.einsum("ij,ij->i", p0, d) / np.maximum(np.einsum("ij,ij->i", d, d),
                                                               1e-300), 0.0, 1.0)
        r_in = float(np.hypot(*(p0 + t[:, None] * d).T).min()) * (1.0 - 1e-12)
        r_out = float(np.hypot(*p0.T).max()) * (1.0 + 1e-12)
    start, items = polar_bins(edges)
    return OutlineIndex(start, items, edges, r_in, r_out)


def polar_bins(edges):
    """``(start, items)`` of :class:`OutlineIndex`: the edges (E, 4) in angular bins about
    the origin (:func:`_polar_bins`)."""
    return _polar_bins(np.ascontiguousarray(edges, dtype=float).reshape(-1, 4), _POLAR_BINS)


def polygon_index(areas):
    """:class:`PolygonIndex` of the polygonal ``areas`` (sequence, in order: shapely
    geometries, None or empty ones containing nothing, or simple rings as ``(K, 2)`` arrays
    of their vertices, the first not repeated)."""
    m = len(areas)
    raw = [j for j, a in enumerate(areas) if isinstance(a, np.ndarray)]
    geo = np.array([j for j in range(m) if not isinstance(areas[j], np.ndarray)], dtype=np.int64)
    geoms = np.empty(geo.size, dtype=object)
    geoms[:] = [areas[j] for j in geo]
    parts, pidx = shapely.get_parts(geoms, return_index=True)
    rings, ridx = shapely.get_rings(parts, return_index=True)
    xy, cidx = shapely.get_coordinates(rings, return_index=True)
    owner = [geo[pidx[ridx]]]
    xys, ring_of = [xy], [cidx.astype(np.int64)]
    if raw and len({np.shape(areas[j]) for j in raw}) == 1:     # rings of one shape at once
        ring = np.asarray([areas[j] for j in raw], dtype=float)
        xys.append(np.concatenate([ring, ring[:, :1]], axis=1).reshape(-1, 2))
        ring_of.append(np.repeat(len(rings) + np.arange(len(raw), dtype=np.int64),
                                 ring.shape[1] + 1))
        owner.append(np.array(raw, dtype=np.int64))
        raw = []
    for k, j in enumerate(raw):                        # each ring closed, its own ring id
        ring = np.asarray(areas[j], dtype=float)
        xys.append(np.vstack([ring, ring[:1]]))
        ring_of.append(np.full(len(ring) + 1, len(rings) + k, dtype=np.int64))
        owner.append(np.array([j], dtype=np.int64))
    box, first, start, items, edges = _slabs(np.concatenate(xys), np.concatenate(ring_of),
                                             np.concatenate(owner).astype(np.int64), m,
                                             _EDGES_PER_SLAB, _MAX_SLABS)
    return PolygonIndex(box, first, start, items, edges)


def locate(index, q, exclude=None):
    """Index of the last area of the :class:`PolygonIndex` ``index`` that contains each point
    ``q`` (K, 2), -1 where none does; ``exclude`` (K,) names an area not to take for each
    point (-1: none)."""
    q = np.ascontiguousarray(q, dtype=float).reshape(-1, 2)
    ex = np.full(len(q), -1, dtype=np.int64) if exclude is None else \
        np.ascontiguousarray(exclude, dtype=np.int64)
    return _locate(q, ex, index.box, index.first, index.start, index.items, index.edges)


@njit(cache=True, error_model="numpy")
def _slabs(xy, ring, owner, m, per_slab, max_slabs):
    """Edges (consecutive vertices ``xy`` of one ring, rings ``ring`` of the areas ``owner``),
    bounding boxes, slab ranges and the slab lists of ``m`` areas."""
    k = np.nonzero(ring[:-1] == ring[1:])[0] if xy.shape[0] else np.zeros(0, dtype=np.int64)
    edges = np.empty((k.size, 4))
    area = np.empty(k.size, dtype=np.int64)
    box = np.empty((m, 4))
    box[:, 0] = np.inf
    box[:, 1] = np.inf
    box[:, 2] = -np.inf
    box[:, 3] = -np.inf
    count = np.zeros(m, dtype=np.int64)
    for e in range(k.size):
        edges[e, 0], edges[e, 1] = xy[k[e], 0], xy[k[e], 1]
        edges[e, 2], edges[e, 3] = xy[k[e] + 1, 0], xy[k[e] + 1, 1]
        g = owner[ring[k[e]]]
        area[e] = g
        count[g] += 1
        for c in (0, 2):
            box[g, 0] = min(box[g, 0], edges[e, c])
            box[g, 1] = min(box[g, 1], edges[e, c + 1])
            box[g, 2] = max(box[g, 2], edges[e, c])
            box[g, 3] = max(box[g, 3], edges[e, c + 1])
    first = np.zeros(m + 1, dtype=np.int64)
    for g in range(m):
        first[g + 1] = first[g] + max(1, min(max_slabs, count[g] // per_slab))
    fill = np.zeros(first[m] + 1, dtype=np.int64)
    lo = np.empty(k.size, dtype=np.int64)
    hi = np.empty(k.size, dtype=np.int64)
    for e in range(k.size):
        g = area[e]
        lo[e] = _slab_of(box, first, g, min(edges[e, 1], edges[e, 3]))
        hi[e] = _slab_of(box, first, g, max(edges[e, 1], edges[e, 3]))
        for s in range(lo[e], hi[e] + 1):
            fill[s + 1] += 1
    start = np.cumsum(fill)
    at = start[:-1].copy()
    items = np.empty(start[-1], dtype=np.int64)
    for e in range(k.size):
        for s in range(lo[e], hi[e] + 1):
            items[at[s]] = e
            at[s] += 1
    return box, first, start, items, edges


@njit(cache=True, error_model="numpy")
def _slab_of(box, first, g, y):
    """Global slab index of the height ``y`` in area ``g`` (clipped to its slabs)."""
    n = first[g + 1] - first[g]
    h = box[g, 3] - box[g, 1]
    s = int((y - box[g, 1]) / h * n) if h > 0.0 else 0
    return first[g] + min(max(s, 0), n - 1)


@njit(cache=True, error_model="numpy")
def locate_point(x, y, exclude, box, first, start, items, edges):
    """The last area of a :class:`PolygonIndex` (its arrays ``box`` .. ``edges``) other than
    ``exclude`` that holds the point ``(x, y)``, -1 if none: an odd number of the area's edges
    in the point's slab cross the ray from it to ``+x``."""
    for g in range(box.shape[0] - 1, -1, -1):
        if g == exclude or x < box[g, 0] or x > box[g, 2] or y < box[g, 1] or y > box[g, 3]:
            continue
        n = first[g + 1] - first[g]
        h = box[g, 3] - box[g, 1]
        s = int((y - box[g, 1]) / h * n) if h > 0.0 else 0
        s = first[g] + min(max(s, 0), n - 1)
        odd = False
        for t in range(start[s], start[s + 1]):
            e = items[t]
            y0, y1 = edges[e, 1], edges[e, 3]
            if (y0 > y) != (y1 > y):
                x0, x1 = edges[e, 0], edges[e, 2]
                if x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
                    odd = not odd
        if odd:
            return g
    return -1


@njit(cache=True, error_model="numpy")
def _locate(q, exclude, box, first, start, items, edges):
    """:func:`locate` on the arrays of a :class:`PolygonIndex`."""
    out = np.empty(q.shape[0], dtype=np.int64)
    for i in range(q.shape[0]):
        out[i] = locate_point(q[i, 0], q[i, 1], exclude[i], box, first, start, items, edges)
    return out


@njit(cache=True, error_model="numpy")
def _polar_bins(edges, nbin):
    """``(start, items)``: the edges whose angular span about the origin overlaps each of
    ``nbin`` equal bins of ``(-pi, pi]``, one bin of margin either side (an edge within
    1e-9 of its length of the origin: every bin)."""
    n = edges.shape[0]
    lo = np.empty(n, dtype=np.int64)
    cnt = np.empty(n, dtype=np.int64)
    scale = nbin / (2.0 * np.pi)
    for e in range(n):
        x0, y0, x1, y1 = edges[e, 0], edges[e, 1], edges[e, 2], edges[e, 3]
        dx, dy = x1 - x0, y1 - y0
        length = np.hypot(dx, dy)
        t = min(max(-(x0 * dx + y0 * dy) / max(length * length, 1e-300), 0.0), 1.0)
        if np.hypot(x0 + t * dx, y0 + t * dy) <= 1e-9 * length:
            lo[e], cnt[e] = 0, nbin
            continue
        a0, a1 = np.arctan2(y0, x0), np.arctan2(y1, x1)
        d = a1 - a0
        if d > np.pi:
            d -= 2.0 * np.pi
        elif d < -np.pi:
            d += 2.0 * np.pi
        first = a0 if d >= 0.0 else a1
        b0 = int(np.floor((first + np.pi) * scale)) - 1
        b1 = int(np.floor((first + abs(d) + np.pi) * scale)) + 1
        lo[e], cnt[e] = b0, min(b1 - b0 + 1, nbin)
    fill = np.zeros(nbin + 1, dtype=np.int64)
    for e in range(n):
        for k in range(cnt[e]):
            fill[(lo[e] + k) % nbin + 1] += 1
    start = np.cumsum(fill)
    at = start[:-1].copy()
    items = np.empty(start[-1], dtype=np.int64)
    for e in range(n):
        for k in range(cnt[e]):
            b = (lo[e] + k) % nbin
            items[at[b]] = e
            at[b] += 1
    return start, items


@njit(cache=True, error_model="numpy")
def in_outline(x, y, start, items, edges, r_in, r_out, c, s, x0):
    """Whether the pump-frame point ``(x, y)`` lies inside a placed :class:`OutlineIndex`
    (its fields in order): the point taken into the outline's frame, an odd number of its
    bin's edges cross the ray from it away from the origin."""
    dx = x - x0
    u, v = c * dx + s * y, c * y - s * dx
    r2 = u * u + v * v
    if r2 > r_out * r_out:
        return False
    if r2 < r_in * r_in:
        return True
    nbin = start.shape[0] - 1
    b = min(max(int(np.floor((np.arctan2(v, u) + np.pi) * (nbin / (2.0 * np.pi)))), 0),
            nbin - 1)
    odd = False
    for t in range(start[b], start[b + 1]):
        e = items[t]
        ex0, ey0, ex1, ey1 = edges[e, 0], edges[e, 1], edges[e, 2], edges[e, 3]
        c0, c1 = u * ey0 - v * ex0, u * ey1 - v * ex1
        if (c0 > 0.0) != (c1 > 0.0):
            f = c0 / (c0 - c1)
            if (ex0 + f * (ex1 - ex0)) * u + (ey0 + f * (ey1 - ey0)) * v > r2:
                odd = not odd
    return odd
