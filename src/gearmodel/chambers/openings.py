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
#: distance [module units] either side of a vertex at which a change of neighbour is taken
#: to be at the vertex itself (shared segments end at common vertices)
_AT_VERTEX = 1e-9


def classify_openings(g, G1, G2, dcs, labels, var_out, var_in):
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

    Returns
    -------
    dict (k, which) -> (out, in, L to its FG partner, L to its CL partner)
    """
    arr = np.array(dcs, dtype=object)
    e = _boundary_edges(arr)
    vols = _neighbour_volumes(g, G1, G2, arr, var_out, var_in)
    code = _neighbour_codes(vols, e.p0 + 0.5 * e.d + PROBE * e.nrm, e.owner)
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
    same = cidx[:-1] == cidx[1:]
    p0, p1 = xy[:-1][same], xy[1:][same]
    ring = cidx[:-1][same]
    owner = pidx[ridx[ring]]
    d = p1 - p0
    length = np.hypot(d[:, 0], d[:, 1])
    keep = length > 0.0
    p0, d, length, owner, ring = p0[keep], d[keep], length[keep], owner[keep], ring[keep]
    u = d / length[:, None]                       # unit tangents
    nrm = np.column_stack([u[:, 1], -u[:, 0]])     # outward normals
    return _Edges(p0, d, length, owner, ring, u, nrm)


def _neighbour_volumes(g, G1, G2, arr, var_out, var_in):
    """The control volumes a probe point can fall in: the gears, the variable areas and the
    DCs with their neighbour codes (-2 outlet, -3 inlet, ``j >= 0`` DC ``j``; later wins, so
    a DC over a sliver of a variable area) and bounding boxes."""
    geoms = list(var_out) + list(var_in) + list(arr)
    kind = np.concatenate([np.full(len(var_out), -2), np.full(len(var_in), -3),
                           np.arange(len(arr))]).astype(int)
    bounds = shapely.bounds(np.array(geoms, dtype=object)) if geoms else np.zeros((0, 4))
    return dict(g=g, G1=G1, G2=G2, geoms=geoms, kind=kind, bounds=bounds)


def _neighbour_codes(vols, q, qo):
    """Neighbour code of each probe point ``q`` (M, 2) of an edge of DC ``qo`` (M,): -1 wall,
    -2 outlet, -3 inlet, -4 sealed by the casing, ``j >= 0`` DC ``j`` (never its own DC).

    Points in no control volume lie in the annulus outside the addendum discs: open to the
    port whose opening sector (at the nearer gear centre) contains them, sealed elsewhere.
    """
    g, G1, G2 = vols["g"], vols["G1"], vols["G2"]
    code = np.full(len(q), -9, dtype=int)
    solid = (shapely.contains_xy(G1, q[:, 0], q[:, 1])
             | shapely.contains_xy(G2, q[:, 0], q[:, 1]))
    code[solid] = -1
    free = np.nonzero(~solid)[0]
    if free.size:
        qx, qy, qf = q[free, 0], q[free, 1], qo[free]
        for geom, kd, b in zip(vols["geoms"], vols["kind"], vols["bounds"]):
            cand = np.nonzero((qx >= b[0]) & (qx <= b[2]) & (qy >= b[1]) & (qy <= b[3])
                              & (qf != kd))[0]
            if cand.size:
                inside = shapely.contains_xy(geom, qx[cand], qy[cand])
                code[free[cand[inside]]] = kd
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
    ``a_`` to the midpoint of ``b_``."""
    ha, hb = 0.5 * e.length[a_], 0.5 * e.length[b_]
    lo, hi = np.zeros(a_.size), ha + hb
    ma = e.p0[a_] + 0.5 * e.d[a_]
    Jb = e.p0[b_]
    for _ in range(_BISECT):
        s_ = 0.5 * (lo + hi)
        on_a = s_ < ha
        q = np.where(on_a[:, None], ma + s_[:, None] * e.u[a_] + PROBE * e.nrm[a_],
                     Jb + (s_ - ha)[:, None] * e.u[b_] + PROBE * e.nrm[b_])
        c = _neighbour_codes(vols, q, e.owner[a_])
        left = c == code[a_]
        lo = np.where(left, s_, lo)
        hi = np.where(left, hi, s_)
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
