"""Today's (pre issue 29) chamber-model pipeline, kept as the reference of the fast one.

:func:`chamber_areas` here is :func:`gearmodel.chambers.revolution.chamber_areas` as it was
before the fast path: every pair phase of the deformable window is evaluated with the
straightforward construction of :func:`evaluate_pair` (the whole outlines placed at every
phase, one ring per phase), the Rule 2 flags are read from all of them, and the variable
areas and Figure 57 openings of every computed step are overlaid from scratch
(:func:`var_chunk`, :func:`classify_openings`). It is reached with
``chamber_areas(..., method="reference")`` (and ``involute_table(..., method="reference")``)
and used by ``benchmarks/bench_chambers.py --table`` and by the tests that hold the fast
path to it; it is not meant for production runs (the fast path gives the same tables within
the golden-file tolerances in a fraction of the time).

Besides the chamber model it holds today's force groups (:func:`radial_groups_for_pair`,
:func:`transverse_groups`, :func:`edge_labels`) and outline packing (:func:`ragged`) of the
geometry table, which the fast modules compute in larger vectorised batches to the same
numbers, so that ``involute_table(..., method="reference")`` is today's table build end to
end.
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import Point, Polygon, box

from gearmodel.chambers.forces import TransverseGroups, _centred, edge_groups, radial_groups
from gearmodel.chambers.interfaces import _ring_to_control, control_labels, outline_edges
from gearmodel.chambers.openings import (
    _AT_VERTEX,
    _BISECT,
    _EDGE,
    PROBE,
    _Edges,
    _neighbour_volumes,
    _next_edges,
    _opening_sums,
)
from gearmodel.chambers.placement import (
    OVERLAY_GRID,
    ChamberGeometry,
    _drop_overlap_lobes,
    _segment_leaves_discs,
)
from gearmodel.chambers.results import ChamberResult
from gearmodel.chambers.revolution import (
    _SWITCH_BISECT,
    _clip_by_undeformed_neighbours,
    _dc_arrays,
    _openings,
    _pair_phases,
    _port_flags,
    _transition_mask,
)
from gearmodel.profiles.helical import helix_rotation

__all__ = ["chamber_areas", "edge_labels", "evaluate_pair", "radial_groups_for_pair", "ragged",
           "rule2_switch_phases", "transverse_groups", "var_chunk"]


# ------------------------------------------------------------------------------------------
# pair-0 chambers
# ------------------------------------------------------------------------------------------
def evaluate_pair(g, psi):
    """Today's :meth:`ChamberGeometry.evaluate_pair <gearmodel.chambers.placement.ChamberGeometry.evaluate_pair>`
    of geometry ``g``: deformed pair-0 chambers at pair phases ``psi`` (array).

    Returns
    -------
    dict
        ``dc1``, ``dc2`` (valid shapely polygons, multi-part where an overlap of the
        gears splits a DC, or the ring as built when it cannot be repaired), ``area1``,
        ``area2``, ``valid1``, ``valid2`` (whether the ring as built is a simple polygon;
        Rule 2 takes one that is not as a DC that cannot be formed), ``top``, ``mid``,
        ``bot`` (segment lengths) and the segment end points.
    """
    psi = np.atleast_1d(np.asarray(psi, dtype=float))
    X1, X2 = g.gear1(psi), g.gear2(psi)
    def line(X, tooth, flank):
        return shapely.linestrings(X[:, g._idx(tooth, flank)])
    g1t0d, g1t1c, g1t1d = line(X1, 0, "drive"), line(X1, 1, "coast"), line(X1, 1, "drive")
    g2t1d, g2t1c, g2t0d = line(X2, 1, "drive"), line(X2, 1, "coast"), line(X2, 0, "drive")
    segs = {}
    for name, la, lb in (("top", g1t0d, g2t1d), ("mid", g1t1c, g2t1c), ("bot", g1t1d, g2t0d)):
        sl = shapely.shortest_line(la, lb)
        pts = shapely.get_coordinates(sl).reshape(-1, 2, 2)
        pa, pb = shapely.points(pts[:, 0]), shapely.points(pts[:, 1])
        segs[name] = dict(p1=pts[:, 0], p2=pts[:, 1],
                          s1=shapely.line_locate_point(la, pa),
                          s2=shapely.line_locate_point(lb, pb),
                          length=np.hypot(*(pts[:, 1] - pts[:, 0]).T))
    s = g.s_ring
    base = {("g1", 0, "drive"): s[g._idx(0, "drive")[0]],
            ("g1", 1, "coast"): s[g._idx(1, "coast")[0]],
            ("g1", 1, "drive"): s[g._idx(1, "drive")[0]],
            ("g2", 1, "drive"): s[g._idx(1, "drive")[0]],
            ("g2", 1, "coast"): s[g._idx(1, "coast")[0]],
            ("g2", 0, "drive"): s[g._idx(0, "drive")[0]]}
    t_top1 = base["g1", 0, "drive"] + segs["top"]["s1"]
    t_top2 = base["g2", 1, "drive"] + segs["top"]["s2"]
    t_mid1 = base["g1", 1, "coast"] + segs["mid"]["s1"]
    t_mid2 = base["g2", 1, "coast"] + segs["mid"]["s2"]
    t_bot1 = base["g1", 1, "drive"] + segs["bot"]["s1"]
    t_bot2 = base["g2", 0, "drive"] + segs["bot"]["s2"]
    sv = s[:-1]
    n = psi.size
    rings1, rings2 = [], []
    for i in range(n):
        # DC1: top(g1) -> g1 outline -> mid(g1) -> mid(g2) -> g2 over the tip of 2A -> top(g2)
        k1 = np.nonzero((sv > t_top1[i]) & (sv < t_mid1[i]))[0]
        k2 = np.nonzero((sv > t_mid2[i]) & (sv < t_top2[i]))[0]
        rings1.append(np.vstack([segs["top"]["p1"][i][None], X1[i, k1],
                                 segs["mid"]["p1"][i][None], segs["mid"]["p2"][i][None],
                                 X2[i, k2], segs["top"]["p2"][i][None]]))
        # DC2: bot(g2) -> g2 outline -> mid(g2) -> mid(g1) -> g1 over the tip of 1B -> bot(g1)
        k3 = np.nonzero((sv > t_bot2[i]) & (sv < t_mid2[i]))[0]
        k4 = np.nonzero((sv > t_mid1[i]) & (sv < t_bot1[i]))[0]
        rings2.append(np.vstack([segs["bot"]["p2"][i][None], X2[i, k3],
                                 segs["mid"]["p2"][i][None], segs["mid"]["p1"][i][None],
                                 X1[i, k4], segs["bot"]["p1"][i][None]]))
    dc1, dc2 = _polygons(rings1), _polygons(rings2)
    # whether each ring is simple as built: Rule 2 and the clipping below keep reading an
    # invalid ring as a DC that cannot be formed; its polygon loses the faces inside both
    # gears so that the overlays downstream get a valid one (:func:`_drop_overlap_lobes`)
    simple = (shapely.is_valid(dc1), shapely.is_valid(dc2))
    for dc, ok in zip((dc1, dc2), simple):
        bad = np.nonzero(~ok)[0]
        if bad.size:
            dc[bad] = _drop_overlap_lobes(dc[bad], X1[bad], X2[bad])
    # the mobile domain ends at the addendum circles (Figure 52): clip the chambers whose
    # segments leave both addendum discs (long segments near the transitions)
    ah = g.addendum_coords()
    a_u = g.undeformed_area
    # the outline chords stay inside the addendum discs: only the segments can leave them
    off = {k: _segment_leaves_discs(segs[k]["p1"], segs[k]["p2"], g.center_distance,
                                    g.outer_radius) for k in ("top", "mid", "bot")}
    leaves = {False: off["top"] | off["mid"], True: off["mid"] | off["bot"]}
    for dc, ok in zip((dc1, dc2), simple):
        # near the transitions (large chambers) a segment may also cut a tooth corner
        big = shapely.area(dc) > 0.5 * a_u
        out = (big | leaves[dc is dc2]) & ok
        ids = np.nonzero(out)[0]
        if ids.size:
            # overlay only the parts of the outlines inside each chamber's bounding box
            a1 = shapely.polygons(g.gear1(psi[ids], ah))
            a2 = shapely.polygons(g.gear2(psi[ids], ah))
            g1 = shapely.polygons(X1[ids])
            g2 = shapely.polygons(X2[ids])
            bb = shapely.bounds(dc[ids])
            bb[:, :2] -= 1e-3
            bb[:, 2:] += 1e-3
            clip = np.empty((4, ids.size), dtype=object)
            for j, b in enumerate(bb):
                clip[:, j] = [shapely.clip_by_rect(q[j], *b) for q in (a1, a2, g1, g2)]
            dc[ids] = shapely.difference(
                shapely.intersection(dc[ids], shapely.union(clip[0], clip[1])),
                shapely.union(clip[2], clip[3]))
    return dict(psi=psi, dc1=dc1, dc2=dc2, area1=shapely.area(dc1), area2=shapely.area(dc2),
                valid1=simple[0], valid2=simple[1],
                top=segs["top"]["length"], mid=segs["mid"]["length"],
                bot=segs["bot"]["length"])


def _polygons(rings):
    lens = np.array([len(r) for r in rings])
    coords = np.vstack(rings)
    idx = np.repeat(np.arange(len(rings)), lens)
    return shapely.polygons(shapely.linearrings(coords, indices=idx))


# ------------------------------------------------------------------------------------------
# revolution driver
# ------------------------------------------------------------------------------------------
def chamber_areas(pair, n_steps=1000, center_distance=None, casing_radius=None,
                  opening_angle=np.pi / 3, n_involute=150, n_fillet=40, contact="auto",
                  window=None, geometry=None, n_jobs=1):
    """DC, variable and segment data over one revolution (Sections 3.2-3.4).

    Parameters
    ----------
    pair : GearPair
    n_steps : int
        Angular steps per revolution of gear 1.
    center_distance, casing_radius : float, optional
        [module units]; see :meth:`ChamberGeometry.from_pair`.
    opening_angle : float
        Port opening angle [rad] (Ref 2: 60 deg).
    n_involute, n_fillet : int
        Outline resolution.
    contact : {"auto", "dual", "single"}
        Placement of gear 2 (see :meth:`ChamberGeometry.from_pair`).
    window : float, optional
        Half width [rad] of the pair-phase window in which chambers may be deformed; default
        lens half angle ``arccos(a / 2 r_a)`` plus 1.5 pitches.
    geometry : ChamberGeometry, optional
        Reuse a built geometry.
    n_jobs : int
        Processes (joblib) for the per-step variable-area computation.

    Returns
    -------
    ChamberResult
    """
    g = geometry or ChamberGeometry.from_pair(pair, center_distance, casing_radius, opening_angle,
                                              n_involute, n_fillet, contact)
    z = g.teeth
    phi, psi_all, inwin, psi_list, inv = _pair_phases(g, n_steps, window)
    ev = _evaluate(g, psi_list, n_jobs)
    ug = g.undeformed_coords()
    A_u1 = A_u2 = float(shapely.area(Polygon(ug)))
    def1, def2, needs_shift = _deformed_flags(g, psi_list, ev, ug, A_u1)
    _clip_by_undeformed_neighbours(g, psi_list, ev, def1, def2, ug)
    transitions = _transitions(g, psi_list, def1, def2, ug, A_u1, A_u2)
    n = n_steps
    area1, area2, d1, d2, top, mid, bot = _dc_arrays(n, z, inwin, inv, def1, def2, ev, A_u1,
                                                     A_u2)
    # variable areas and Rule 5 -----------------------------------------------------------
    pos = np.full((n, z), -1)
    pos[inwin] = inv
    tasks, res = _variable_areas(g, phi, psi_all, inwin, pos, ev, d1, d2, ug, n_jobs)
    scal = np.array([r[0] for r in res])
    if len(tasks) < n:
        scal = np.tile(scal, (n // len(tasks), 1))
    var_in, var_out, fixed_in, fixed_out, total = scal.T
    hv1, lv1, hv2, lv2, fg, cl = _openings(g, psi_list, psi_all, inwin, inv, pos, tasks, res)
    cv_sum = area1.sum(axis=1) + area2.sum(axis=1) + var_in + var_out + fixed_in + fixed_out
    port1, port2 = _port_flags(g, psi_all)
    return ChamberResult(g, phi, area1, area2, d1, d2, var_in, var_out, top, mid, bot,
                         fixed_in, fixed_out, total, cv_sum, A_u1, A_u2, port1, port2,
                         transitions, needs_shift, hv1, lv1, hv2, lv2, fg, cl,
                         cache={"psi": psi_list, "dc1": ev["dc1"], "dc2": ev["dc2"]})


def _deformed_flags(g, psi_list, ev, ug, A_u):
    """Deformed flags of DC1 and DC2 at the window's phases (Rule 2, Figure 48) and whether
    Section 3.2.4 would be needed (a DC deformed although larger than undeformed).

    Raises RuntimeError when a DC is still deformed at an edge of the window.
    """
    # Rule 2 / Figure 48 criterion: deformed larger than undeformed (or not a valid polygon)
    # and the undeformed shape free of the other gear
    (crit1, cand1), (crit2, cand2) = _rule2_criterion(g, psi_list, ev, ug, A_u, both=True)
    # a DC whose deformed area never exceeds the undeformed one once that is free switches
    # where its deformed area stops rising (Rules 1, 2 and 4)
    crit1 = _peak_switch(g, psi_list, ev, ug, A_u, crit1, 1, 0.0)
    crit2 = _peak_switch(g, psi_list, ev, ug, A_u, crit2, 2, g.dc2_mid_phase)
    def1 = _transition_mask(psi_list, crit1, 0.0)
    def2 = _transition_mask(psi_list, crit2, g.dc2_mid_phase)
    # Section 3.2.4 would be needed where a DC stays deformed although larger than undeformed
    needs_shift = bool(np.any(def1 & cand1) or np.any(def2 & cand2))
    if def1[0] or def1[-1] or def2[0] or def2[-1]:
        raise RuntimeError("chamber window too narrow: a DC is still deformed at its edge")
    return def1, def2, needs_shift


def _transitions(g, psi_list, def1, def2, ug, A_u1, A_u2):
    """``ChamberResult.transitions``: the last deformed grid phases of DC1 and DC2 on either
    side of their deformed intervals and the bisected Rule 2 switch phases."""
    return {
        "dc1": (psi_list[~def1 & (psi_list < 0)].max(), psi_list[~def1 & (psi_list > 0)].min()),
        "dc2": (psi_list[~def2 & (psi_list < g.dc2_mid_phase)].max(),
                psi_list[~def2 & (psi_list > g.dc2_mid_phase)].min()),
        "dc1_switch": rule2_switch_phases(g, psi_list, def1, 1, ug, A_u1),
        "dc2_switch": rule2_switch_phases(g, psi_list, def2, 2, ug, A_u2),
    }


def _variable_areas(g, phi, psi_all, inwin, pos, ev, d1, d2, ug, n_jobs):
    """Variable and fixed areas and the Figure 57 openings of the DCs of each step
    (:func:`gearmodel.chambers.ports.var_chunk`), over ``n_jobs`` processes.

    They repeat every pitch: with ``N | n`` only the first ``n/N`` steps are computed.

    Returns
    -------
    tasks : list
        Per computed step ``(i, phi_i, [(psi, dc1 or None, dc2 or None, k), ...])``.
    res : list
        Per computed step the ``var_chunk`` result ``(scalars, openings)``.
    """
    n, z = psi_all.shape
    n_var = n // z if n % z == 0 else n
    tasks = []
    for i in range(n_var):
        ks = np.nonzero(inwin[i])[0]
        tasks.append((i, phi[i], [(psi_all[i, k], ev["dc1"][pos[i, k]] if d1[i, k] else None,
                                   ev["dc2"][pos[i, k]] if d2[i, k] else None, int(k))
                                  for k in ks]))
    ctx = dict(ug=ug, ah=g.addendum_coords(), g=g)
    if n_jobs and n_jobs > 1:
        from joblib import Parallel, delayed
        chunks = np.array_split(np.arange(n_var), n_jobs)
        outs = Parallel(n_jobs=n_jobs)(delayed(var_chunk)([tasks[i] for i in c], ctx)
                                       for c in chunks)
        res = [r for o in outs for r in o]
    else:
        res = var_chunk(tasks, ctx)
    return tasks, res


def _rule2_criterion(g, psi, ev, ug, A_u, both=False):
    """Rule 2 / Figure 48 criterion of the DC1 and DC2 of pair 0 at phases ``psi``: the
    deformed shape larger than the undeformed one (or not a valid polygon) and the undeformed
    shape free of the other gear. ``ev``: :meth:`ChamberGeometry.evaluate_pair` at ``psi``.
    ``both``: ``(criterion, first condition)`` per DC."""
    out = []
    for which in (1, 2):
        key = str(which)
        cand = (ev["area" + key] > A_u) | ~ev["valid" + key]
        free = np.zeros(psi.size, dtype=bool)
        ids = np.nonzero(cand)[0]
        if ids.size:
            free[ids] = _undeformed_free(g, psi[ids], ug, A_u, which)
        out.append((cand & free, cand) if both else cand & free)
    return out


def _undeformed_free(g, psi, ug, A_u, which):
    """Whether the undeformed DC ``which`` (1 or 2) of pair 0 is free of the other gear at
    the phases ``psi`` (overlap at most 1e-10 of the undeformed area ``A_u``; the second
    condition of :func:`_rule2_criterion`)."""
    own, other = (g.gear1, g.gear2) if which == 1 else (g.gear2, g.gear1)
    us = shapely.polygons(own(psi, ug))
    gs = shapely.polygons(other(psi))
    return shapely.area(shapely.intersection(us, gs)) <= 1e-10 * A_u


def _peak_switch(g, psi, ev, ug, A_u, crit, which, mid):
    """The Rule 2 criterion ``crit`` of DC ``which`` with the switch where the deformed area
    stops rising added on a side of the deformed interval where Rule 2 never switches the DC
    by its area.

    Leaving the mesh, a DC keeps its deformed shape until it becomes undeformed (Rules 1 and
    2, Section 3.4). Where the deformed DC outgrows the undeformed one (its area above the
    undeformed area, the undeformed shape free of the other gear) that is the switch of
    Figure 48, and such a side is left as it is. Where the top (DC1) or bottom (DC2) segment
    cuts across the tooth space, the deformed area peaks below the undeformed one (0.92-0.98
    of it) and the DC would stay deformed until its ring breaks, far outside the mesh, with
    a displacement up to 1.6 times the kinematic one. On such a side the DC switches at the
    first phase, from the mid phase outwards and before the Rule 2 switch, at which the
    undeformed shape is free and the deformed area falls (the DC is deformed up to its
    largest area, which keeps the volume curve as continuous as Rule 4 allows).
    """
    key = str(which)
    area, valid = ev["area" + key], ev["valid" + key]
    out = crit.copy()
    up = psi >= mid
    idx_up = np.nonzero(up)[0]
    idx_down = np.nonzero(~up)[0][::-1]                 # outwards: decreasing phase
    free = None
    for order in (idx_up, idx_down):
        if order.size < 2:
            continue
        hits = np.nonzero(crit[order])[0]
        first = hits[0] if hits.size else order.size
        if first < order.size:
            i0 = order[first]
            if valid[i0] and area[i0] > A_u:
                continue                                 # the Figure 48 switch
        if free is None:
            free = _undeformed_free(g, psi, ug, A_u, which)
        falls = np.zeros(order.size, dtype=bool)
        falls[1:] = area[order[1:]] < area[order[:-1]]
        cand = np.nonzero(falls[:first] & free[order[:first]])[0]
        if cand.size:
            out[order[cand[0]]] = True
    return out


def _peak_criterion(g, m, direction, which, ug, A_u, dpsi=1e-6):
    """The :func:`_peak_switch` condition at phases ``m`` for bisection: the undeformed DC
    free and the deformed area falling towards ``direction`` (+1 or -1 per phase)."""
    key = "area" + str(which)
    a0 = evaluate_pair(g, m)[key]
    a1 = evaluate_pair(g, m + direction * dpsi)[key]
    return _undeformed_free(g, m, ug, A_u, which) & (a1 < a0)


def rule2_switch_phases(g, psi_list, deformed, which, ug, A_u):
    """Pair phases [rad] at which DC ``which`` (1 or 2) switches from deformed to undeformed
    (Rule 2), on either side of its deformed interval: ``(low, high)``.

    The grid only says that the switch lies between the last deformed and the first
    undeformed phase; the criterion of :func:`_rule2_criterion` is bisected between them.
    The DC's outline, and with it its openings (HV, LV, FG, CL and the relief grooves),
    jump at the switch, and where the jump falls inside a grid cell decides how long the
    switching DC stays connected through which opening (Ref 2 spur at 2000 rpm / 200 bar:
    38 mm^2 of outlet opening at 23.9 deg).
    """
    idx = np.nonzero(deformed)[0]
    a = psi_list[[idx.min(), idx.max()]]             # deformed: criterion false
    b = psi_list[[idx.min() - 1, idx.max() + 1]]     # first undeformed: criterion true
    # a side switched where the deformed area stops rising (:func:`_peak_switch`): that
    # condition is bisected instead
    peak = ~_rule2_criterion(g, b, evaluate_pair(g, b), ug, A_u)[which - 1]
    direction = np.array([-1.0, 1.0])
    for _ in range(_SWITCH_BISECT):
        m = 0.5 * (a + b)
        crit = _rule2_criterion(g, m, evaluate_pair(g, m), ug, A_u)[which - 1]
        if np.any(peak):
            crit = np.where(peak, _peak_criterion(g, m, direction, which, ug, A_u), crit)
        a, b = np.where(crit, a, m), np.where(crit, m, b)
    return float(0.5 * (a[0] + b[0])), float(0.5 * (a[1] + b[1]))


def _evaluate(g, psi, n_jobs):
    """:meth:`ChamberGeometry.evaluate_pair` over ``psi``, split over ``n_jobs`` processes."""
    if not n_jobs or n_jobs <= 1 or psi.size < 64:
        return evaluate_pair(g, psi)
    from joblib import Parallel, delayed
    # interleaved chunks balance the costly large chambers near the transitions
    idx = [np.arange(k, psi.size, n_jobs) for k in range(n_jobs)]
    outs = Parallel(n_jobs=n_jobs)(delayed(evaluate_pair)(g, psi[i]) for i in idx)
    ev = {}
    for key, val in outs[0].items():
        arr = np.empty(psi.size, dtype=val.dtype)
        for i, o in zip(idx, outs):
            arr[i] = o[key]
        ev[key] = arr
    return ev


# ------------------------------------------------------------------------------------------
# port overlay (Section 3.2.3)
# ------------------------------------------------------------------------------------------
def var_chunk(tasks, ctx):
    """Variable, fixed and total areas per step (Section 3.2.3, Rule 5).

    The sector of an undeformed DC is covered by that DC, so the variable areas lie in the
    sectors (undeformed shapes) of the deformed DCs: ``rest = U(deformed sectors) - gears -
    U(all DCs)``, with the gears clipped to the bounding box of those sectors. The fixed port
    areas are the casing discs minus the addendum regions, split at ``y = 0``.
    """
    g, ug, ah = ctx["g"], ctx["ug"], ctx["ah"]
    a, rc, ra = g.center_distance, g.casing_radius, g.outer_radius
    cas = shapely.union(Point(0, 0).buffer(rc, quad_segs=1024),
                        Point(a, 0).buffer(rc, quad_segs=1024))
    up = box(-2 * rc, 0.0, a + 2 * rc, 2 * rc)
    cas_up = cas.intersection(up).area
    cas_area = cas.area
    big = 10.0 * (a + rc)
    gear_area = float(shapely.area(Polygon(g.ring)))
    add_area = float(shapely.area(Polygon(ah)))
    lens_box = (a - ra - 1e-6, -ra, ra + 1e-6, ra)
    out = []
    for i, phi, items in tasks:
        G1, G2 = Polygon(g.gear1(phi)), Polygon(g.gear2(phi))
        sect, dcs, labels = [], [], []
        for psi, p1, p2, k in items:
            if p1 is None:
                dcs.append(Polygon(g.gear1(psi, ug)))
            else:
                dcs.append(p1)
                sect.append(Polygon(g.gear1(psi, ug)))
            if p2 is None:
                dcs.append(Polygon(g.gear2(psi, ug)))
            else:
                dcs.append(p2)
                sect.append(Polygon(g.gear2(psi, ug)))
            labels += [(k, 1), (k, 2)]
        vout = vin = 0.0
        out_parts, in_parts = [], []
        if g.repair_invalid:
            dcs = [d if d.is_valid else shapely.make_valid(d) for d in dcs]
        all_dcs = list(dcs)
        if sect:
            region = shapely.union_all(sect, grid_size=OVERLAY_GRID)
            xmin, ymin, xmax, ymax = region.bounds
            bx = (xmin - 1e-3, ymin - 1e-3, xmax + 1e-3, ymax + 1e-3)
            dcs = np.array(dcs, dtype=object)
            b = shapely.bounds(dcs)
            near = (b[:, 0] <= bx[2]) & (b[:, 2] >= bx[0]) & (b[:, 1] <= bx[3]) & (b[:, 3] >= bx[1])
            cover = shapely.union_all([shapely.clip_by_rect(G1, *bx), shapely.clip_by_rect(G2, *bx),
                                       *dcs[near]], grid_size=OVERLAY_GRID)
            rest = shapely.difference(region, cover, grid_size=OVERLAY_GRID)
            parts = shapely.get_parts(rest)
            if len(parts):
                ar = shapely.area(parts)
                cy = shapely.get_coordinates(shapely.centroid(parts))[:, 1]
                vout, vin = float(ar[cy > 0].sum()), float(ar[cy <= 0].sum())
                out_parts, in_parts = list(parts[cy > 0]), list(parts[cy <= 0])
        # fixed port areas: casing discs minus the addendum regions (tip lands included)
        A1, A2 = Polygon(g.gear1(phi, ah)), Polygon(g.gear2(phi, ah))
        lens = shapely.intersection(shapely.clip_by_rect(A1, *lens_box),
                                    shapely.clip_by_rect(A2, *lens_box))
        lens_up = shapely.clip_by_rect(lens, -big, 0.0, big, big).area
        a_up = (shapely.clip_by_rect(A1, -big, 0.0, big, big).area
                + shapely.clip_by_rect(A2, -big, 0.0, big, big).area - lens_up)
        a_all = 2.0 * add_area - lens.area
        fixed_out = cas_up - a_up
        fixed_in = (cas_area - cas_up) - (a_all - a_up)
        gear_lens = shapely.intersection(shapely.clip_by_rect(G1, *lens_box),
                                         shapely.clip_by_rect(G2, *lens_box)).area
        total = cas_area - (2.0 * gear_area - gear_lens)
        ops = classify_openings(g, G1, G2, all_dcs, labels, out_parts, in_parts)
        rows = [ops[(k, 1)][:2] + ops[(k, 2)][:2] + ops[(k, 1)][2:] + ops[(k, 2)][2:]
                for _, _, _, k in items]
        out.append(((vin, vout, fixed_in, fixed_out, total), rows))
    return out


# ------------------------------------------------------------------------------------------
# opening lengths of Figure 57
# ------------------------------------------------------------------------------------------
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


# ------------------------------------------------------------------------------------------
# force groups and outlines of the geometry table
# ------------------------------------------------------------------------------------------
def radial_groups_for_pair(pair, result, max_edge=0.02):
    """Today's :func:`gearmodel.chambers.forces.radial_groups_for_pair` (with today's
    :func:`transverse_groups`)."""
    if pair.module is None or pair.width is None:
        raise ValueError("the pair needs 'module' and 'width' for the force groups")
    m, H = float(pair.module), float(pair.width)
    rot = float(helix_rotation(H, pair.helix_angle, pair.teeth, m)) if pair.helix_angle else 0.0
    return radial_groups(transverse_groups(result, max_edge), m, H, rot)


def transverse_groups(result, max_edge=0.02):
    """Transverse groups of Eq 200 of every control area on both gears over the revolution.

    Parameters
    ----------
    result : ChamberResult
        Transverse (spur or mid-section) chamber model.
    max_edge : float
        Assignment resolution [module units] (:func:`outline_edges`).

    Returns
    -------
    TransverseGroups

    Notes
    -----
    The outline edges are assigned to the control areas (module notes) and Eq 200 is
    integrated exactly on each edge (:func:`edge_groups`); the groups of a control area are
    the sums over its edges (an interfacial curve may have several pieces, e.g. an inlet area
    touching a gear on both sides of a DC). When ``N`` divides the step count the partition
    repeats every pitch (pair ``k`` at step ``i + n/N`` is pair ``k + 1`` at step ``i``, in the
    same pump-frame position), so it is evaluated on the first ``n/N`` steps and tiled, as in
    :func:`gearmodel.chambers.revolution.chamber_areas`.
    """
    g = result.geometry
    z = g.teeth
    n = len(result.phi)
    C = 2 * z + 2
    edges = outline_edges(g, max_edge)
    n_b = n // z if n % z == 0 else n
    base = np.arange(n_b)
    labels, _ = edge_labels(result, edges, base)                     # (n_b, 2, E)
    phi_b = result.phi[base]
    out = np.empty((n_b, 2, C, 7))
    for gi in range(2):
        P0 = _centred(g, gi + 1, phi_b, edges.p0)
        P1 = _centred(g, gi + 1, phi_b, edges.p1)
        eg = edge_groups(P0, P1).reshape(-1, 7)                        # (n_b E, 7)
        flat_idx = (np.arange(n_b)[:, None] * C + labels[:, gi]).ravel()
        for q in range(7):
            out[:, gi, :, q] = np.bincount(flat_idx, weights=eg[:, q],
                                           minlength=n_b * C).reshape(n_b, C)
    if n_b < n:
        full = np.empty((n, 2, C, 7))
        for j in range(z):
            blk = out.copy()
            # pair k at step i + j n/N is pair k + j at step i
            blk[:, :, :z] = np.roll(out[:, :, :z], -j, axis=2)
            blk[:, :, z:2 * z] = np.roll(out[:, :, z:2 * z], -j, axis=2)
            full[j * n_b:(j + 1) * n_b] = blk
        out = full
    return TransverseGroups(phi=np.asarray(result.phi, dtype=float), labels=control_labels(z),
                            groups=out, teeth=z)


def edge_labels(result, edges=None, steps=None, max_edge=0.02):
    """Control area of every outline edge of both gears at the given steps.

    Parameters
    ----------
    result : ChamberResult
        Transverse chamber model (:func:`gearmodel.chambers.revolution.chamber_areas`).
    edges : OutlineEdges, optional
        Default :func:`outline_edges` of ``result.geometry`` with ``max_edge``.
    steps : array_like of int, optional
        Step indices; default all.

    Returns
    -------
    labels : ndarray (len(steps), 2, E) of int
        Index into :func:`control_labels` (``k``: ``V1_k``, ``N + k``: ``V2_k``, ``2N``: in,
        ``2N + 1``: out) for gear 1 (``[:, 0]``) and gear 2 (``[:, 1]``).
    edges : OutlineEdges

    Notes
    -----
    See the module notes for the assignment rules.
    """
    edges = outline_edges(result.geometry, max_edge) if edges is None else edges
    steps = np.arange(len(result.phi)) if steps is None else np.atleast_1d(steps)
    return np.stack([_step_labels(result, edges, int(i)) for i in steps]), edges


def _step_labels(result, edges, i):
    """Control index of every outline edge of both gears at step ``i``: ``(2, E)``."""
    g = result.geometry
    z, a, ra = g.teeth, g.center_distance, g.outer_radius
    IN, OUT = 2 * z, 2 * z + 1
    phi = float(result.phi[i])
    psi = phi + 2.0 * np.pi * np.arange(z) / z
    polys = list(result.dc_polygons(1, psi)) + list(result.dc_polygons(2, psi))
    deformed = np.concatenate([result.deformed1[i], result.deformed2[i]])
    polys = [p if shapely.is_valid(p) else shapely.make_valid(p) for p in polys]
    # undeformed first, deformed last (later wins: a deformed DC over a sliver)
    order = np.concatenate([np.nonzero(~deformed)[0], np.nonzero(deformed)[0]])
    bounds = shapely.bounds(np.array(polys, dtype=object))
    centres = (np.zeros(2), np.array([a, 0.0]))
    labels = np.empty((2, edges.size), dtype=int)
    for gi, (place, own_def) in enumerate(((g.gear1, result.deformed1[i]),
                                           (g.gear2, result.deformed2[i]))):
        gear = gi + 1
        X0, X1 = place(phi, edges.p0), place(phi, edges.p1)
        lab = _ring_to_control(gear, np.maximum(edges.space, 0), z)
        # own spaces whose DC is deformed: their whole body is probed
        ring_def = np.zeros(z, dtype=bool)
        ks = np.nonzero(own_def)[0]
        ring_def[ks if gear == 1 else (-ks) % z] = True
        d = X1 - X0
        length = np.hypot(d[:, 0], d[:, 1])
        q = 0.5 * (X0 + X1) + PROBE * np.column_stack([-d[:, 1], d[:, 0]]) / length[:, None]
        other = centres[1 - gi]
        in_other = np.hypot(q[:, 0] - other[0], q[:, 1] - other[1]) < ra
        body_def = ring_def[np.maximum(edges.space, 0)] & (edges.space >= 0)
        cand = np.nonzero(edges.land | in_other | body_def)[0]
        code = np.full(cand.size, -1)
        qx, qy = q[cand, 0], q[cand, 1]
        for c in order:
            bx = bounds[c]
            sel = np.nonzero((qx >= bx[0]) & (qx <= bx[2]) & (qy >= bx[1]) & (qy <= bx[3]))[0]
            if sel.size:
                inside = shapely.contains_xy(polys[c], qx[sel], qy[sel])
                code[sel[inside]] = c
        rest = np.nonzero(code < 0)[0]
        if rest.size:
            x, y = qx[rest], qy[rest]
            r1, r2 = np.hypot(x, y), np.hypot(x - a, y)
            side = np.where(y > 0, OUT, IN)
            e = cand[rest]
            # a land probe is outside its own addendum region even where the polygonal land
            # (chords) dips below the circle r_a; a body-edge probe is inside it
            r_other = r2 if gi == 0 else r1
            in_disc = ~edges.land[e] | (r_other < ra)
            th = np.where(r1 <= r2, np.arctan2(y, x), np.arctan2(y, a - x))
            open_ = np.abs(th) <= g.opening_angle
            sealed = np.where(edges.land[e], _ring_to_control(gear, edges.sealed[e], z), lab[e])
            code[rest] = np.where(in_disc | open_, side, sealed)
        lab[cand] = code
        labels[gi] = lab
    return labels


def ragged(polys):
    import shapely

    xy, off = [], [0]
    for p in polys:
        parts = shapely.get_parts(p)
        ring = (np.asarray(max(parts, key=lambda q: q.area).exterior.coords)
                if len(parts) else np.zeros((0, 2)))
        xy.append(ring)
        off.append(off[-1] + len(ring))
    return {"xy": np.vstack(xy), "offsets": np.asarray(off, dtype=np.int64)}
