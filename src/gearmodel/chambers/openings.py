"""Opening lengths of Figure 57 from the control-volume partition (Section 3.3): every DC boundary
edge is assigned to the volume just outside it (gear wall, paired DC, port, annulus)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import shapely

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
#: bisection steps of :func:`_bisect_change` probed in one batch
_BISECT_LEVELS = 4
#: distance [module units] either side of a vertex at which a change of neighbour is taken
#: to be at the vertex itself (shared segments end at common vertices)
_AT_VERTEX = 1e-9


def classify_openings(g, G1, G2, dcs, labels, var_out, var_in, walls=None):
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
    dcs : list of shapely geometries
        The DCs in the mesh window at this step.
    labels : list of (k, which)
        Pair index and 1/2 (gear-1 / gear-2 space) of each DC.
    walls : list, optional
        Per DC, None or the runs ``(first, count)`` of consecutive ring vertices (as the
        polygon was built) that are points of a gear outline: the edges between them are
        walls and are not probed (:func:`_outline_walls`).

    Returns
    -------
    dict (k, which) -> (out, in, L to its FG partner, L to its CL partner)
    """
    arr = np.array(dcs, dtype=object)
    e = _boundary_edges(arr)
    vols = _neighbour_volumes(g, G1, G2, arr, var_out, var_in)
    wall = _outline_walls(arr, e, walls)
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
    return _opening_sums(labels, g.teeth, owner, code, length)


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
    for j, runs in enumerate(walls):
        if not runs:
            continue
        xy = shapely.get_coordinates(arr[j])
        own = np.nonzero(e.owner == j)[0]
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
    a DC over a sliver of a variable area) and bounding boxes."""
    geoms = list(var_out) + list(var_in) + list(arr)
    kind = np.concatenate([np.full(len(var_out), -2), np.full(len(var_in), -3),
                           np.arange(len(arr))]).astype(int)
    bounds = shapely.bounds(np.array(geoms, dtype=object)) if geoms else np.zeros((0, 4))
    return dict(g=g, G1=G1, G2=G2, geoms=geoms, kind=kind, bounds=bounds,
                gear_bounds=shapely.bounds(np.array([G1, G2], dtype=object)))


def _neighbour_codes(vols, q, qo):
    """Neighbour code of each probe point ``q`` (M, 2) of an edge of DC ``qo`` (M,): -1 wall,
    -2 outlet, -3 inlet, -4 sealed by the casing, ``j >= 0`` DC ``j`` (never its own DC).

    Points in no control volume lie in the annulus outside the addendum discs: open to the
    port whose opening sector (at the nearer gear centre) contains them, sealed elsewhere.
    """
    g, G1, G2 = vols["g"], vols["G1"], vols["G2"]
    code = np.full(len(q), -9, dtype=int)
    # only the probes inside a gear's bounding box and not yet in the other gear are tested
    # against its outline
    solid = np.zeros(len(q), dtype=bool)
    for G, b in zip((G1, G2), vols["gear_bounds"]):
        test = np.nonzero(~solid & (q[:, 0] >= b[0]) & (q[:, 0] <= b[2]) & (q[:, 1] >= b[1])
                          & (q[:, 1] <= b[3]))[0]
        if test.size:
            solid[test] = shapely.contains_xy(G, q[test, 0], q[test, 1])
    code[solid] = -1
    free = np.nonzero(~solid)[0]
    if free.size:
        qx, qy, qf = q[free, 0], q[free, 1], qo[free]
        b, kind = vols["bounds"], vols["kind"]
        # the probes inside each volume's bounding box (volumes in order: later wins)
        near = ((qx >= b[:, 0, None]) & (qx <= b[:, 2, None]) & (qy >= b[:, 1, None])
                & (qy <= b[:, 3, None]) & (qf != kind[:, None]))
        for j in np.nonzero(near.any(axis=1))[0]:
            cand = np.nonzero(near[j])[0]
            inside = shapely.contains_xy(vols["geoms"][j], qx[cand], qy[cand])
            code[free[cand[inside]]] = kind[j]
        rest = free[code[free] == -9]
        if rest.size:
            x, y = q[rest, 0], q[rest, 1]
            a = g.center_distance
            near1 = np.hypot(x, y) <= np.hypot(x - a, y)
            th = np.where(near1, np.arctan2(y, x), np.arctan2(y, a - x))
            inside = np.abs(th) <= g.opening_angle
            code[rest] = np.where(inside, np.where(y > 0, -2, -3), -4)
    return code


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
    ``a_`` to the midpoint of ``b_``.

    The steps are taken ``_BISECT_LEVELS`` at a time: the midpoints of every path of that
    many steps (a binary tree of intervals per change, halved exactly as one step after the
    other would) are probed in one batch and the path the probes choose is followed, so the
    result is that of the plain bisection with fewer, larger probe batches.
    """
    ha, hb = 0.5 * e.length[a_], 0.5 * e.length[b_]
    lo, hi = np.zeros(a_.size), ha + hb
    ma = e.p0[a_] + 0.5 * e.d[a_]
    Jb = e.p0[b_]
    owner, want = e.owner[a_], code[a_]
    cols = np.arange(a_.size)
    done = 0
    while done < _BISECT:
        levels = min(_BISECT_LEVELS, _BISECT - done)
        # level l of the tree: 2^l intervals; interval t halves at S[l][t], its children are
        # 2t (the change lies past the midpoint: (S, hi)) and 2t + 1 ((lo, S))
        LO, HI, S = lo[None], hi[None], []
        for level in range(levels):
            S.append(0.5 * (LO + HI))
            if level + 1 < levels:
                LO = np.stack([S[-1], LO], axis=1).reshape(-1, a_.size)
                HI = np.stack([HI, S[-1]], axis=1).reshape(-1, a_.size)
        s_all = np.concatenate(S)                              # (2^levels - 1, M)
        on_a = s_all < ha
        q = np.where(on_a[..., None], ma + s_all[..., None] * e.u[a_] + PROBE * e.nrm[a_],
                     Jb + (s_all - ha)[..., None] * e.u[b_] + PROBE * e.nrm[b_])
        c = _neighbour_codes(vols, q.reshape(-1, 2), np.tile(owner, len(s_all)))
        c = c.reshape(len(s_all), a_.size)
        t = np.zeros(a_.size, dtype=int)
        for level in range(levels):
            row = (2 ** level - 1) + t
            s_ = s_all[row, cols]
            left = c[row, cols] == want
            lo = np.where(left, s_, lo)
            hi = np.where(left, hi, s_)
            t = np.where(left, 2 * t, 2 * t + 1)
        done += levels
    return 0.5 * (lo + hi) - ha        # the change lies this far past the vertex


def _opening_sums(labels, z, owner, code, length):
    """Per DC ``(k, which)`` the boundary lengths open to the outlet and the inlet and shared
    with its FG partner (the other DC of pair ``k``) and its CL partner (DC2 of pair
    ``k - 1`` for DC1, DC1 of pair ``k + 1`` for DC2)."""
    out = {}
    index = {lab: j for j, lab in enumerate(labels)}
    for j, (k, which) in enumerate(labels):
        m = owner == j
        c, L = code[m], length[m]
        fg_mate = index.get((k, 3 - which), -99)
        cl_mate = index.get(((k - 1) % z, 2) if which == 1 else ((k + 1) % z, 1), -99)
        out[(k, which)] = (L[c == -2].sum(), L[c == -3].sum(), L[c == fg_mate].sum(),
                           L[c == cl_mate].sum())
    return out
