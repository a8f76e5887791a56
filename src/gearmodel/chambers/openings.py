"""Opening lengths of Figure 57 from the control-volume partition (Section 3.3): every DC boundary
edge is assigned to the volume just outside it (gear wall, paired DC, port, annulus)."""

from __future__ import annotations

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
    n_dc = len(dcs)
    arr = np.array(dcs, dtype=object)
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
    geoms = list(var_out) + list(var_in) + list(arr)      # later wins: a DC over a sliver
    kind = np.concatenate([np.full(len(var_out), -2), np.full(len(var_in), -3),
                           np.arange(n_dc)]).astype(int)
    bounds = shapely.bounds(np.array(geoms, dtype=object)) if geoms else np.zeros((0, 4))

    def classify(q, qo):
        # neighbour code: -1 wall, -2 outlet, -3 inlet, -4 sealed, j >= 0 DC index
        code = np.full(len(q), -9, dtype=int)
        solid = (shapely.contains_xy(G1, q[:, 0], q[:, 1])
                 | shapely.contains_xy(G2, q[:, 0], q[:, 1]))
        code[solid] = -1
        free = np.nonzero(~solid)[0]
        if free.size:
            qx, qy, qf = q[free, 0], q[free, 1], qo[free]
            for geom, kd, b in zip(geoms, kind, bounds):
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

    code = classify(p0 + 0.5 * d + PROBE * nrm, owner)
    # the next edge along each ring (rings are closed: the last edge meets the first)
    idx = np.arange(len(code))
    nxt = idx + 1
    last = np.ones(len(code), dtype=bool)
    last[:-1] = ring[1:] != ring[:-1]
    first = np.ones(len(code), dtype=bool)
    first[1:] = ring[1:] != ring[:-1]
    if len(code):
        nxt[last] = idx[first]
    ca = np.nonzero(code != code[nxt])[0] if len(code) else idx
    cb = nxt[ca]
    extra_owner, extra_code, extra_len = [], [], []
    if ca.size:
        J = p0[cb]                                   # the shared vertex
        qa = J - _AT_VERTEX * u[ca] + PROBE * nrm[ca]
        qb = J + _AT_VERTEX * u[cb] + PROBE * nrm[cb]
        both = np.concatenate([qa, qb])
        c2 = classify(both, np.concatenate([owner[ca], owner[ca]]))
        inner = ~((c2[:ca.size] == code[ca]) & (c2[ca.size:] == code[cb]))
        a_, b_ = ca[inner], cb[inner]
        if a_.size:
            ha, hb = 0.5 * length[a_], 0.5 * length[b_]
            lo, hi = np.zeros(a_.size), ha + hb
            ma = p0[a_] + 0.5 * d[a_]
            Jb = p0[b_]
            for _ in range(_BISECT):
                s_ = 0.5 * (lo + hi)
                on_a = s_ < ha
                q = np.where(on_a[:, None], ma + s_[:, None] * u[a_] + PROBE * nrm[a_],
                             Jb + (s_ - ha)[:, None] * u[b_] + PROBE * nrm[b_])
                c = classify(q, owner[a_])
                left = c == code[a_]
                lo = np.where(left, s_, lo)
                hi = np.where(left, hi, s_)
            shift = 0.5 * (lo + hi) - ha        # the change lies this far past the vertex
            extra_owner += [owner[a_], owner[a_]]
            extra_code += [code[a_], code[b_]]
            extra_len += [shift, -shift]
    if extra_owner:
        owner = np.concatenate([owner] + extra_owner)
        code = np.concatenate([code] + extra_code)
        length = np.concatenate([length] + extra_len)
    out = {}
    index = {lab: j for j, lab in enumerate(labels)}
    z = g.teeth
    for j, (k, which) in enumerate(labels):
        m = owner == j
        c, L = code[m], length[m]
        fg_mate = index.get((k, 3 - which), -99)
        cl_mate = index.get(((k - 1) % z, 2) if which == 1 else ((k + 1) % z, 1), -99)
        out[(k, which)] = (L[c == -2].sum(), L[c == -3].sum(), L[c == fg_mate].sum(),
                           L[c == cl_mate].sum())
    return out
