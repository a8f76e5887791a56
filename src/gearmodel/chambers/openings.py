"""Opening lengths of Figure 57 from the control-volume partition (Section 3.3): every DC boundary
edge is assigned to the volume just outside it (gear wall, paired DC, port, annulus)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import shapely
from numba import njit

from gearmodel.chambers.probes import OutlineIndex, locate_point, polar_bins, polygon_index
from gearmodel.numerics import wrap_angle


def phase_index(grid, phases, tol=1e-9):
    """Index of the nearest entry of the sorted phase list ``grid`` to each wrapped phase, and
    whether it is the same phase (within ``tol`` [rad])."""
    w = wrap_angle(np.asarray(phases, dtype=float))
    j = np.clip(np.searchsorted(grid, w), 1, grid.size - 1)
    j = np.where(np.abs(grid[j - 1] - w) < np.abs(grid[j] - w), j - 1, j)
    return j, np.abs(grid[j] - w) < tol


def nanmean2(x):
    """Mean over the last axis ignoring NaN, 0 where all are NaN (no warning)."""
    ok = ~np.isnan(x)
    cnt = ok.sum(axis=-1)
    return np.where(cnt > 0, np.where(ok, x, 0.0).sum(axis=-1) / np.maximum(cnt, 1), 0.0)


def interval_overlap(lo, hi, a, b):
    """Length of ``[lo, hi]`` (angles, any turn) inside ``[a, b]`` (within ``(-pi, pi]``)."""
    c = wrap_angle(0.5 * (lo + hi))
    shift = c - 0.5 * (lo + hi)
    lo, hi = lo + shift, hi + shift
    return np.clip(np.minimum(hi, b) - np.maximum(lo, a), 0.0, None)


def _space_arc_angles(g):
    """Gear-frame polar angles (low, high) of the addendum arc of ring space 0."""
    nt = g.tooth_points
    body = g.ring[g.drive[0]:nt + g.coast[1] + 1]
    t = np.arctan2(body[[0, -1], 1], body[[0, -1], 0])
    return float(t.min()), float(t.max())


def arc_openings(g, psi):
    """``hvd, lvd, hvs, lvs`` of undeformed DCs away from the mesh: their addendum arcs inside
    the port opening sectors (``opening_angle`` from the line of centres), shape (4, M)."""
    psi = np.asarray(psi, dtype=float)
    t_lo, t_hi = _space_arc_angles(g)
    oa, ra = g.opening_angle, g.outer_radius
    # DC1 (gear 1 turns by -psi): fixed-frame polar angles at the gear-1 centre
    lo1, hi1 = t_lo - psi, t_hi - psi
    # DC2 (gear 2 turns by psi + phase + pi): angle from the -x axis at the gear-2 centre
    t = psi + g.phase + np.pi
    lo2, hi2 = np.pi - (t_hi + t), np.pi - (t_lo + t)
    return ra * np.array([interval_overlap(lo1, hi1, 0.0, oa), interval_overlap(lo1, hi1, -oa, 0.0),
                          interval_overlap(lo2, hi2, 0.0, oa), interval_overlap(lo2, hi2, -oa, 0.0)])


#: longest boundary edge [module units] of the opening classification (edges are split)
_EDGE = 0.01
#: outward offset [module units] of the edge midpoints that probe the neighbouring volume
PROBE = 1e-6
#: bisection steps that locate a change of neighbour inside a boundary edge: 0.01 / 2^24,
#: 6e-10 module units
_BISECT = 24
#: distance [module units] either side of a vertex at which a change of neighbour is taken
#: to be at the vertex itself (shared segments end at common vertices)
_AT_VERTEX = 1e-9


def classify_openings(g, G1, G2, dcs, labels, var_out, var_in, walls=None, placed=None,
                      own=None):
    """Opening lengths of the DCs of one step (Figure 57).

    Every boundary edge of each DC (split to at most ``_EDGE``) is assigned to the control
    volume just outside its midpoint: a gear (wall), another DC, a variable area, or the
    annulus outside the addendum discs, which is open to the port whose opening sector
    contains it and sealed by the casing elsewhere. Where the neighbour changes between two
    consecutive edges, the change is located on the boundary (at the shared vertex, or by
    bisection of the probe along the two half edges), so the lengths are continuous in the
    phase. Assigning whole edges made them staircases of ``_EDGE`` steps (Ref 2 spur: 0.86
    mm^2 of outlet opening per step, which the 726-, 1452- and 2904-step grids sampled
    differently; the flow ripple's peak-to-peak read 10.8, 11.9 and 12.8 L/min).

    Parameters
    ----------
    G1, G2 : shapely.Polygon or gearmodel.chambers.probes.OutlineIndex
        The two gears at this step (a placed outline:
        :meth:`gearmodel.chambers.placement.ChamberGeometry.gear_index`).
    dcs : list of shapely geometries
        The DCs in the mesh window at this step.
    labels : list of (k, which)
        Pair index and 1/2 (gear-1 / gear-2 space) of each DC.
    walls : list, optional
        Per DC, None or the runs ``(first, count)`` of consecutive ring vertices (as the
        polygon was built) that are points of a gear outline: the edges between them are
        walls and are not probed (:func:`_outline_walls`).
    placed : tuple, optional
        ``(template, where)``: the :func:`undeformed_template` of ``g`` and per DC None or
        ``(gear, psi)`` where the DC is the undeformed one placed by :meth:`ChamberGeometry.gear1
        <gearmodel.chambers.placement.ChamberGeometry.gear1>` (1) or ``gear2`` (2) at the pair
        phase ``psi``: its edges and walls are the template's, placed.
    own : array_like of int, optional
        The DCs whose openings are wanted (default all; the others are only neighbours).

    Returns
    -------
    dict (k, which) -> (out, in, L to its FG partner, L to its CL partner)
        For the DCs ``own``.
    """
    arr = np.array(dcs, dtype=object)
    own = np.arange(len(arr)) if own is None else np.asarray(own, dtype=int)
    e, wall = _dc_edges(g, arr, walls, placed, own)
    vols = _neighbour_volumes(g, G1, G2, arr, var_out, var_in)
    code = np.full(len(e.p0), -1, dtype=int)
    probe = np.nonzero(~wall)[0]
    code[probe] = _neighbour_codes(vols, e.p0[probe] + 0.5 * e.d[probe] + PROBE * e.nrm[probe],
                                   e.owner[probe])
    extra_owner, extra_code, extra_len = _neighbour_changes(vols, e, code)
    owner, length = e.owner, e.length
    if extra_owner:
        owner = np.concatenate([owner] + extra_owner)
        code = np.concatenate([code] + extra_code)
        length = np.concatenate([length] + extra_len)
    return _opening_sums(labels, g.teeth, owner, code, length, own)


class _Edges(NamedTuple):
    """Boundary edges of the DCs (:func:`_boundary_edges`)."""

    p0: np.ndarray       #: start points (M, 2)
    d: np.ndarray        #: edge vectors (M, 2)
    length: np.ndarray   #: lengths (M,), all > 0
    owner: np.ndarray    #: index of the DC that owns the edge (M,)
    ring: np.ndarray     #: index of the edge's ring (M,)
    u: np.ndarray        #: unit tangents (M, 2)
    nrm: np.ndarray      #: outward unit normals (M, 2)


def _boundary_edges(arr):
    """:class:`_Edges` of the DCs ``arr`` (object array), split to at most ``_EDGE``, the
    rings counter-clockwise (the outward normal on the right of each edge)."""
    seg = shapely.orient_polygons(shapely.segmentize(arr, _EDGE), exterior_cw=False)
    parts, pidx = shapely.get_parts(seg, return_index=True)
    rings, ridx = shapely.get_rings(parts, return_index=True)
    xy, cidx = shapely.get_coordinates(rings, return_index=True)
    d = xy[1:] - xy[:-1]
    length = np.hypot(d[:, 0], d[:, 1])
    # edges join consecutive vertices of one ring and have a length
    k = np.flatnonzero((cidx[:-1] == cidx[1:]) & (length > 0.0))
    p0, d, length, ring = xy[k], d[k], length[k], cidx[k]
    owner = pidx[ridx[ring]]
    u = d / length[:, None]                       # unit tangents
    nrm = np.column_stack([u[:, 1], -u[:, 0]])     # outward normals
    return _Edges(p0, d, length, owner, ring, u, nrm)


def undeformed_template(g, ug, body):
    """The :func:`_boundary_edges` and wall flags (:func:`_outline_walls`) of the undeformed
    DC ``ug`` (:meth:`~gearmodel.chambers.placement.ChamberGeometry.undeformed_coords`, gear
    frame) whose first ``body`` vertices are gear outline points."""
    U = shapely.polygons(np.asarray(ug, dtype=float)[None])
    e = _boundary_edges(U)
    return e, _outline_walls(U, e, [((0, body),)])


def _dc_edges(g, arr, walls, placed, own):
    """:class:`_Edges` of the DCs ``arr[own]`` and their wall flags; those that ``placed``
    names (:func:`classify_openings`) from the template, turned and moved as their gear."""
    where = [None] * len(arr) if placed is None else placed[1]
    built = np.zeros(len(arr), dtype=bool)
    built[own] = [where[j] is None for j in own]
    ids = np.nonzero(built)[0]
    e = _boundary_edges(arr[ids])
    wall = _outline_walls(arr[ids], e, None if walls is None else [walls[j] for j in ids])
    e = e._replace(owner=ids[e.owner])
    rest = np.array([j for j in own if where[j] is not None], dtype=int)
    if not rest.size:
        return e, wall
    t, t_wall = placed[0]
    which = np.array([where[j][0] for j in rest])
    psi = np.array([where[j][1] for j in rest], dtype=float)
    ang = np.where(which == 1, -psi, psi + g.phase + np.pi)
    c, sn = np.cos(ang)[:, None], np.sin(ang)[:, None]
    # the built edges, then each template edge turned (and moved) as its DC's gear, written
    # in place: (K, E, 2) blocks after the built ones
    nb, n_t, k = len(e.p0), len(t.p0), rest.size
    vec = {}
    for name in ("p0", "d", "u", "nrm"):
        v, out = getattr(t, name), np.empty((nb + k * n_t, 2))
        out[:nb] = getattr(e, name)
        tail = out[nb:].reshape(k, n_t, 2)
        np.subtract(c * v[:, 0], sn * v[:, 1], out=tail[..., 0])
        np.add(sn * v[:, 0], c * v[:, 1], out=tail[..., 1])
        vec[name] = out
    vec["p0"][nb:].reshape(k, n_t, 2)[..., 0] += np.where(which == 1, 0.0,
                                                          g.center_distance)[:, None]
    ring0 = (int(e.ring.max()) + 1 if len(e.ring) else 0) + (int(t.ring.max()) + 1) * np.arange(k)
    e = _Edges(vec["p0"], vec["d"], np.concatenate([e.length, np.tile(t.length, k)]),
               np.concatenate([e.owner, np.repeat(rest, n_t)]),
               np.concatenate([e.ring, (ring0[:, None] + t.ring[None]).ravel()]),
               vec["u"], vec["nrm"])
    return e, np.concatenate([wall, np.tile(t_wall, k)])


def _outline_walls(arr, e, walls):
    """Edges (bool over ``e``) between consecutive ring vertices of a DC that ``walls`` gives
    as points of a gear outline (runs ``(first, count)`` of vertices of the ring as built,
    which :func:`_boundary_edges` keeps from its first vertex on when it is
    counter-clockwise; the split points of its long edges lie between them).

    The probe of such an edge lies ``PROBE`` inside the gear whose outline edge it is (the
    gears are far thicker and their edges far longer than that): its code is the wall's, -1.
    A DC whose ring does not start where it was built (another orientation) is probed as
    usual.
    """
    wall = np.zeros(len(e.p0), dtype=bool)
    if walls is None:
        return wall
    # the edges of each DC: consecutive (the rings come DC by DC), else found one by one
    ordered = bool(np.all(e.owner[1:] >= e.owner[:-1]))
    lo = np.searchsorted(e.owner, np.arange(len(walls)), side="left")
    hi = np.searchsorted(e.owner, np.arange(len(walls)), side="right")
    for j, runs in enumerate(walls):
        if not runs:
            continue
        xy = shapely.get_coordinates(arr[j])
        own = np.arange(lo[j], hi[j]) if ordered else np.nonzero(e.owner == j)[0]
        if not own.size or not np.array_equal(e.p0[own[0]], xy[0]):
            continue
        px, py = e.p0[own, 0], e.p0[own, 1]
        for first, count in runs:
            if count < 2:
                continue
            a = np.nonzero((px == xy[first, 0]) & (py == xy[first, 1]))[0]
            if not a.size:
                continue
            last = first + count - 1
            b = np.nonzero((px[a[0]:] == xy[last, 0]) & (py[a[0]:] == xy[last, 1]))[0]
            if b.size:
                wall[own[a[0]:a[0] + b[0]]] = True
    return wall


def _neighbour_volumes(g, G1, G2, arr, var_out, var_in):
    """The control volumes a probe point can fall in: the gears, the variable areas and the
    DCs with their neighbour codes (-2 outlet, -3 inlet, ``j >= 0`` DC ``j``; later wins, so
    a DC over a sliver of a variable area), indexed for point location
    (:mod:`gearmodel.chambers.probes`): the arguments of :func:`_codes` after the points."""
    geoms = list(var_out) + list(var_in) + list(arr)
    kind = np.concatenate([np.full(len(var_out), -2), np.full(len(var_in), -3),
                           np.arange(len(arr))]).astype(np.int64)
    if isinstance(G1, OutlineIndex):        # one gear outline, placed as either gear
        gears, owner = G1, np.zeros(len(G1.edges), dtype=np.int64)
        rows = [(G.r_in, G.r_out, G.cos, G.sin, G.x0, 0.0) for G in (G1, G2)]
    else:                                   # two polygons as they lie, one outline each
        gears, owner = _polygon_outlines(G1, G2)
        rows = [(0.0, np.inf, 1.0, 0.0, 0.0, float(k)) for k in (0, 1)]
    return (gears.start, gears.items, gears.edges, owner, np.array(rows), *polygon_index(geoms),
            kind, len(var_out) + len(var_in), float(g.center_distance), float(g.opening_angle))


def _polygon_outlines(G1, G2):
    """:class:`gearmodel.chambers.probes.OutlineIndex` of the exteriors of two polygons as
    they lie (the gears given as polygons; an empty one contains nothing) and the polygon
    (0, 1) of each of its edges."""
    rings = [shapely.get_coordinates(shapely.get_exterior_ring(G))[:-1] if not G.is_empty
             else np.zeros((0, 2)) for G in (G1, G2)]
    edges = np.concatenate([np.column_stack([r, np.roll(r, -1, axis=0)]).reshape(-1, 4)
                            for r in rings])
    owner = np.concatenate([np.full(len(r), k, dtype=np.int64) for k, r in enumerate(rings)])
    return OutlineIndex(*polar_bins(edges), edges, 0.0, np.inf), owner


def _neighbour_codes(vols, q, qo):
    """Neighbour code of each probe point ``q`` (M, 2) of an edge of DC ``qo`` (M,): -1 wall,
    -2 outlet, -3 inlet, -4 sealed by the casing, ``j >= 0`` DC ``j`` (never its own DC)
    (:func:`_codes`)."""
    q = np.ascontiguousarray(q, dtype=float).reshape(-1, 2)
    return _codes(q, np.ascontiguousarray(qo, dtype=np.int64), *vols)


@njit(cache=True, error_model="numpy")
def _codes(q, qo, start, items, edges, owner, place, vb, vf, vs, vi, ve, kind, n_parts, a, oa):
    """Neighbour code of every probe point ``q`` (M, 2) of an edge of DC ``qo`` (M,): -1
    inside a gear (a wall; an outline of ``start, items, edges`` placed by a row ``(r_in,
    r_out, cos, sin, x0, polygon)`` of ``place`` holds it: the test of
    :func:`gearmodel.chambers.probes.in_outline` on the edges of that ``owner``, written out),
    else the code ``kind`` of the last volume (index ``vb .. ve``) that holds it, never the
    DC itself (volume ``qo + n_parts``). A point in no control volume lies in the annulus
    outside the addendum discs: open to the port whose opening sector (``oa`` from the line
    of centres at the nearer gear centre, centres ``a`` apart) contains it (-2 for
    ``y > 0``, -3 below), sealed by the casing elsewhere (-4)."""
    out = np.empty(q.shape[0], dtype=np.int64)
    nbin = start.shape[0] - 1
    scale = nbin / (2.0 * np.pi)
    for i in range(q.shape[0]):
        x, y = q[i, 0], q[i, 1]
        solid = False
        for k in range(place.shape[0]):
            dx = x - place[k, 4]
            u = place[k, 2] * dx + place[k, 3] * y
            v = place[k, 2] * y - place[k, 3] * dx
            r2 = u * u + v * v
            if r2 > place[k, 1] * place[k, 1]:
                continue
            if r2 < place[k, 0] * place[k, 0]:
                solid = True
                break
            area = int(place[k, 5])
            b = min(max(int(np.floor((np.arctan2(v, u) + np.pi) * scale)), 0), nbin - 1)
            for t in range(start[b], start[b + 1]):
                e = items[t]
                if owner[e] != area:
                    continue
                c0 = u * edges[e, 1] - v * edges[e, 0]
                c1 = u * edges[e, 3] - v * edges[e, 2]
                if (c0 > 0.0) != (c1 > 0.0):
                    f = c0 / (c0 - c1)
                    if (edges[e, 0] + f * (edges[e, 2] - edges[e, 0])) * u \
                            + (edges[e, 1] + f * (edges[e, 3] - edges[e, 1])) * v > r2:
                        solid = not solid
            if solid:
                break
        if solid:
            out[i] = -1
            continue
        j = locate_point(x, y, qo[i] + n_parts, vb, vf, vs, vi, ve)
        if j >= 0:
            out[i] = kind[j]
            continue
        if np.hypot(x, y) <= np.hypot(x - a, y):
            th = np.arctan2(y, x)
        else:
            th = np.arctan2(y, a - x)
        if np.abs(th) <= oa:
            out[i] = -2 if y > 0 else -3
        else:
            out[i] = -4
    return out


def _next_edges(ring):
    """Index of the next edge along each ring (rings are closed: the last edge meets the
    first)."""
    idx = np.arange(len(ring))
    nxt = idx + 1
    last = np.ones(len(ring), dtype=bool)
    last[:-1] = ring[1:] != ring[:-1]
    first = np.ones(len(ring), dtype=bool)
    first[1:] = ring[1:] != ring[:-1]
    if len(ring):
        nxt[last] = idx[first]
    return idx, nxt


def _neighbour_changes(vols, e, code):
    """Length corrections where the neighbour changes between consecutive edges ``a`` and
    ``b`` of a ring: none when the change is at their shared vertex (within ``_AT_VERTEX``),
    else the change is bisected along the two half edges and ``a``'s code gains the part past
    the vertex that ``b``'s loses (signed lengths).

    Returns
    -------
    extra_owner, extra_code, extra_len : list of ndarray
        Owners, codes and signed lengths to append to the edges'.
    """
    idx, nxt = _next_edges(e.ring)
    ca = np.nonzero(code != code[nxt])[0] if len(code) else idx
    cb = nxt[ca]
    extra_owner, extra_code, extra_len = [], [], []
    if ca.size:
        J = e.p0[cb]                                 # the shared vertex
        qa = J - _AT_VERTEX * e.u[ca] + PROBE * e.nrm[ca]
        qb = J + _AT_VERTEX * e.u[cb] + PROBE * e.nrm[cb]
        both = np.concatenate([qa, qb])
        c2 = _neighbour_codes(vols, both, np.concatenate([e.owner[ca], e.owner[ca]]))
        inner = ~((c2[:ca.size] == code[ca]) & (c2[ca.size:] == code[cb]))
        a_, b_ = ca[inner], cb[inner]
        if a_.size:
            shift = _bisect_change(vols, e, code, a_, b_)
            extra_owner += [e.owner[a_], e.owner[a_]]
            extra_code += [code[a_], code[b_]]
            extra_len += [shift, -shift]
    return extra_owner, extra_code, extra_len


def _bisect_change(vols, e, code, a_, b_):
    """Distance past the shared vertex at which the neighbour changes from edge ``a_``'s code
    to edge ``b_``'s, by ``_BISECT`` bisection steps of the probe from the midpoint of
    ``a_`` to the midpoint of ``b_`` (all changes at a time, :func:`_bisect_kernel`)."""
    return _bisect_kernel(e.p0[a_] + 0.5 * e.d[a_], e.u[a_], e.nrm[a_], e.p0[b_], e.u[b_],
                          e.nrm[b_], 0.5 * e.length[a_], 0.5 * e.length[b_],
                          e.owner[a_].astype(np.int64), code[a_].astype(np.int64), _BISECT,
                          PROBE, vols)


@njit(cache=True, error_model="numpy")
def _bisect_kernel(ma, ua, na, jb, ub, nb, ha, hb, owner, want, steps, probe, vols):
    """Per change ``m``: ``steps`` bisection steps over ``s`` in ``[0, ha + hb]`` of the probe
    that runs from the midpoint ``ma`` of edge ``a`` (unit tangent ``ua``, outward normal
    ``na``) through the shared vertex ``jb`` along edge ``b`` (``ub``, ``nb``), ``probe``
    outside the edges, for where its code (:func:`_codes` with the volumes ``vols``) stops
    being ``want``; returns how far past the vertex that is, ``s - ha`` (module units)."""
    lo, hi = np.zeros(ma.shape[0]), ha + hb
    q = np.empty((ma.shape[0], 2))
    for _ in range(steps):
        s = 0.5 * (lo + hi)
        for m in range(ma.shape[0]):
            if s[m] < ha[m]:
                q[m] = ma[m] + s[m] * ua[m] + probe * na[m]
            else:
                q[m] = jb[m] + (s[m] - ha[m]) * ub[m] + probe * nb[m]
        left = _codes(q, owner, *vols) == want
        lo = np.where(left, s, lo)
        hi = np.where(left, hi, s)
    return 0.5 * (lo + hi) - ha


def _opening_sums(labels, z, owner, code, length, own):
    """Per DC ``(k, which)`` of ``own`` the boundary lengths open to the outlet and the inlet
    and shared with its FG partner (the other DC of pair ``k``) and its CL partner (DC2 of
    pair ``k - 1`` for DC1, DC1 of pair ``k + 1`` for DC2)."""
    n = len(labels)
    index = {lab: j for j, lab in enumerate(labels)}
    fg = np.array([index.get((k, 3 - w), -99) for k, w in labels], dtype=int)
    cl = np.array([index.get(((k - 1) % z, 2) if w == 1 else ((k + 1) % z, 1), -99)
                   for k, w in labels], dtype=int)
    # one sum per DC and kind (the kinds exclude each other: a port code is negative, the FG
    # and CL partners are two different DCs), in the edges' order as four bincounts would add
    kind = np.select([code == -2, code == -3, code == fg[owner], code == cl[owner]],
                     [0, 1, 2, 3], -1)
    hit = kind >= 0
    sums = np.bincount(4 * owner[hit] + kind[hit], weights=length[hit],
                       minlength=4 * n).reshape(n, 4)
    return dict(zip([labels[j] for j in own], map(tuple, sums[own].tolist())))
