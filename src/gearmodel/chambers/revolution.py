"""Revolution driver of the chamber model (Sections 3.2-3.4): pair phases, deformed/undeformed
switching, Rule 5 clipping and the parallel evaluation over the angle grid."""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import Polygon

from gearmodel.chambers.openings import (
    arc_openings,
    nanmean2,
    phase_index,
)
from gearmodel.chambers.placement import ChamberGeometry
from gearmodel.chambers.ports import var_chunk
from gearmodel.chambers.results import ChamberResult
from gearmodel.numerics import wrap_angle

__all__ = ["chamber_areas", "rule2_switch_phases"]


def _transition_mask(psi_sorted, crit, mid):
    """Deformed flags along sorted phases: deformed from ``mid`` outwards until ``crit``."""
    deformed = np.ones(psi_sorted.size, dtype=bool)
    up = psi_sorted >= mid
    down = ~up
    hit_up = np.cumsum(crit & up) > 0
    deformed[up & hit_up] = False
    rev = np.cumsum((crit & down)[::-1])[::-1] > 0
    deformed[down & rev] = False
    return deformed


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


def _pair_phases(g, n_steps, window):
    """Grid angles ``phi`` (n,), pair phases ``psi`` (n, N), the mask of the phases inside the
    deformable window, the distinct phases in it (sorted) and the index of each masked phase
    among them.

    The window (default: the lens half angle ``arccos(a / 2 r_a)`` plus 1.5 pitches) runs
    from ``dc2_mid_phase - window`` to ``window``.
    """
    z, a, ra = g.teeth, g.center_distance, g.outer_radius
    pitch = 2.0 * np.pi / z
    if window is None:
        window = np.arccos(min(a / (2.0 * ra), 1.0)) + 1.5 * pitch
    lo, hi = g.dc2_mid_phase - window, window
    phi = 2.0 * np.pi * np.arange(n_steps) / n_steps
    # pair phases from integer numerators (exact repeats: psi of pair k at step i + n/N is
    # bit-identical to that of pair k + 1 at step i when N divides n)
    num = (np.arange(n_steps)[:, None] * z + np.arange(z)[None, :] * n_steps) % (n_steps * z)
    psi_all = wrap_angle(2.0 * np.pi * num / (n_steps * z))                  # (n, N)
    inwin = (psi_all >= lo) & (psi_all <= hi)
    psi_list, inv = np.unique(psi_all[inwin], return_inverse=True)
    return phi, psi_all, inwin, psi_list, inv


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


def _dc_arrays(n, z, inwin, inv, def1, def2, ev, A_u1, A_u2):
    """DC areas, deformed flags and the top, mid and bottom segment lengths of every pair at
    every step (n, N): the window's values where deformed, the undeformed area elsewhere."""
    area1 = np.full((n, z), A_u1)
    area2 = np.full((n, z), A_u2)
    d1 = np.zeros((n, z), dtype=bool)
    d2 = np.zeros((n, z), dtype=bool)
    top = np.full((n, z), np.nan)
    mid = np.full((n, z), np.nan)
    bot = np.full((n, z), np.nan)
    d1[inwin] = def1[inv]
    d2[inwin] = def2[inv]
    area1[inwin] = np.where(def1[inv], ev["area1"][inv], A_u1)
    area2[inwin] = np.where(def2[inv], ev["area2"][inv], A_u2)
    top[inwin], mid[inwin], bot[inwin] = ev["top"][inv], ev["mid"][inv], ev["bot"][inv]
    return area1, area2, d1, d2, top, mid, bot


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


def _openings(g, psi_list, psi_all, inwin, inv, pos, tasks, res):
    """Segment lengths of Figure 57 (n, N): ``hv1, lv1, hv2, lv2`` (the DCs' boundary open to
    the outlet and inlet), ``fg`` and ``cl`` (shared with the paired DCs), per distinct phase
    from the computed steps inside the window and from the addendum arcs outside it
    (:func:`arc_openings`)."""
    n, z = psi_all.shape
    per_psi = np.full((psi_list.size, 8), np.nan)
    for (i, _, items), (_, ops) in zip(tasks, res):
        for (_, _, _, k), row in zip(items, ops):
            per_psi[pos[i, k]] = row
    op = np.full((n, z, 8), np.nan)
    op[inwin] = per_psi[inv]
    arc = arc_openings(g, psi_all[~inwin])
    op[~inwin] = np.column_stack([arc[0], arc[1], arc[2], arc[3],
                                  np.zeros((arc.shape[1], 4))])
    hv1, lv1, hv2, lv2 = (op[..., j] for j in range(4))
    fg = nanmean2(op[..., [4, 6]])
    cl_pairs = np.stack([op[..., 5], np.roll(op[..., 7], 1, axis=1)], axis=-1)
    cl = nanmean2(cl_pairs)
    return hv1, lv1, hv2, lv2, fg, cl


def _port_flags(g, psi_all):
    """Port flags of every space (n, N) from its centre angle, measured from the line of
    centres: +1 in the outlet opening, -1 in the inlet opening, 0 sealed by the casing."""
    th1 = wrap_angle(-psi_all)                              # gear-1 space centre angle
    th2 = wrap_angle(np.pi + g.phase + psi_all - np.pi)     # gear-2 space angle from the -x axis
    oa = g.opening_angle
    port1 = np.where((th1 > 0) & (th1 <= oa), 1, np.where((th1 < 0) & (th1 >= -oa), -1, 0))
    port2 = np.where((th2 < 0) & (th2 >= -oa), 1, np.where((th2 > 0) & (th2 <= oa), -1, 0))
    return port1, port2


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
    a0 = g.evaluate_pair(m)[key]
    a1 = g.evaluate_pair(m + direction * dpsi)[key]
    return _undeformed_free(g, m, ug, A_u, which) & (a1 < a0)


#: bisection steps of :func:`rule2_switch_phases`: a 0.5 deg grid cell to 5e-10 deg
_SWITCH_BISECT = 30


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
    peak = ~_rule2_criterion(g, b, g.evaluate_pair(b), ug, A_u)[which - 1]
    direction = np.array([-1.0, 1.0])
    for _ in range(_SWITCH_BISECT):
        m = 0.5 * (a + b)
        crit = _rule2_criterion(g, m, g.evaluate_pair(m), ug, A_u)[which - 1]
        if np.any(peak):
            crit = np.where(peak, _peak_criterion(g, m, direction, which, ug, A_u), crit)
        a, b = np.where(crit, a, m), np.where(crit, m, b)
    return float(0.5 * (a[0] + b[0])), float(0.5 * (a[1] + b[1]))


def _clip_by_undeformed_neighbours(g, psi_list, ev, def1, def2, ug):
    """End every deformed DC at the boundary of its undeformed neighbours (Rule 5).

    A DC switches to its undeformed shape (Rule 2, Figure 48) once that shape is free of the
    other gear, but the neighbouring DC across the shared segment may still be deformed and
    reach into it (Ref 3: 9e-5 module units squared, Rule 5 off by 2.7e-6). The undeformed DC
    is a fixed region, so the deformed neighbour is cut back to it. Neighbours of pair-0 DC1
    at phase ``psi``: DC2 at ``psi`` (mid segment) and at ``psi - pitch`` (top); of DC2: DC1 at
    ``psi`` and at ``psi + pitch`` (bot). Modifies ``ev`` in place.
    """
    pitch = 2.0 * np.pi / g.teeth

    def flag(deformed, phases):
        j, hit = phase_index(psi_list, phases)
        return np.where(hit, deformed[j], False)

    for key, own_def, others in (("1", def1, ((def2, g.gear2, 0.0), (def2, g.gear2, -pitch))),
                                 ("2", def2, ((def1, g.gear1, 0.0), (def1, g.gear1, pitch)))):
        ids = np.nonzero(own_def)[0]
        for other_def, place, shift in others:
            if not ids.size:
                break
            ph = psi_list[ids] + shift
            und = ~flag(other_def, ph)
            sel = ids[und]
            if not sel.size:
                continue
            U = shapely.polygons(place(psi_list[sel] + shift, ug))
            dc = ev["dc" + key][sel]
            # a ring that was not simple as built stays as it was (its polygon is repaired
            # for the overlays only, :meth:`ChamberGeometry.evaluate_pair`)
            hit = shapely.intersects(dc, U) & ev["valid" + key][sel]
            if np.any(hit):
                cut = shapely.difference(dc[hit], U[hit])
                cut_ids = sel[hit]
                keep = shapely.area(cut) < ev["area" + key][cut_ids]
                ev["dc" + key][cut_ids[keep]] = cut[keep]
                ev["area" + key][cut_ids[keep]] = shapely.area(cut[keep])


def _evaluate(g, psi, n_jobs):
    """:meth:`ChamberGeometry.evaluate_pair` over ``psi``, split over ``n_jobs`` processes."""
    if not n_jobs or n_jobs <= 1 or psi.size < 64:
        return g.evaluate_pair(psi)
    from joblib import Parallel, delayed
    # interleaved chunks balance the costly large chambers near the transitions
    idx = [np.arange(k, psi.size, n_jobs) for k in range(n_jobs)]
    outs = Parallel(n_jobs=n_jobs)(delayed(g.evaluate_pair)(psi[i]) for i in idx)
    ev = {}
    for key, val in outs[0].items():
        arr = np.empty(psi.size, dtype=val.dtype)
        for i, o in zip(idx, outs):
            arr[i] = o[key]
        ev[key] = arr
    return ev
