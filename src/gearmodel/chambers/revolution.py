"""Revolution driver of the chamber model (Sections 3.2-3.4): pair phases, deformed/undeformed
switching, Rule 5 clipping and the evaluation over the angle grid.

The deformed DCs are built only where Rule 2 can need them: from the middle of the mesh
outwards on either side of each DC until its first Rule 2 switch (:class:`_WindowDC`), the
phases beyond it being undeformed whatever their deformed shape. Where the gear-2 phase is a
whole number of grid steps (a symmetric dual-flank pair on a grid of a multiple of ``2N``
steps), the half-turn symmetry of the pump (:mod:`gearmodel.chambers.symmetry`) gives DC2's
Rule 2 flags and switch phases from DC1's and half the steps of a pitch from the others
(:func:`_variable_areas`)."""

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
from gearmodel.chambers.polylines import placed_near_rect
from gearmodel.chambers.ports import leftover_areas, port_areas, step_areas
from gearmodel.chambers.results import ChamberResult
from gearmodel.chambers.symmetry import (
    half_turn,
    half_turn_partners,
    half_turn_shift,
    half_turn_steps,
)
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
    ug = g.undeformed_coords()
    A_u1 = A_u2 = float(shapely.area(Polygon(ug)))
    # the half-turn partner of every window phase where the gear-2 phase is on the grid
    # (:mod:`gearmodel.chambers.symmetry`): DC2's Rule 2 flags and switches are then DC1's
    # images, and half the steps of a pitch are overlaid
    shift = half_turn_shift(g, n_steps)
    mirror = None if shift is None else half_turn_partners(psi_list, g)
    ev, def1, def2, needs_shift = _window_chambers(g, psi_list, ug, A_u1, mirror)
    _clip_by_undeformed_neighbours(g, psi_list, ev, def1, def2, ug)
    transitions = _transitions(g, psi_list, def1, def2, ug, A_u1, A_u2, mirror)
    n = n_steps
    area1, area2, d1, d2, top, mid, bot = _dc_arrays(n, z, inwin, inv, def1, def2, ev, A_u1,
                                                     A_u2)
    # variable areas and Rule 5 -----------------------------------------------------------
    pos = np.full((n, z), -1)
    pos[inwin] = inv
    scal, per_psi = _variable_areas(g, phi, psi_all, inwin, pos, ev, (def1, def2), d1, d2, ug,
                                    n_jobs, None if mirror is None else (shift, mirror))
    if len(scal) < n:
        scal = np.tile(scal, (n // len(scal), 1))
    var_in, var_out, fixed_in, fixed_out, total = scal.T
    hv1, lv1, hv2, lv2, fg, cl = _openings(g, psi_all, inwin, inv, per_psi)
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


def _window_chambers(g, psi_list, ug, A_u, mirror=None):
    """Segments at every phase of the window, the deformed DCs where Rule 2 needs them and
    the deformed flags of DC1 and DC2 (Rule 2, Figure 48), and whether Section 3.2.4 would
    be needed (a DC deformed although larger than undeformed).

    With ``mirror`` (the half-turn partner of every phase,
    :func:`gearmodel.chambers.symmetry.half_turn_partners`) DC2's flags are DC1's at the
    partner phases and DC2 is built at its deformed phases only. Its polygons are built, not
    mapped: the overlays of :meth:`ChamberGeometry.pair_chambers` leave hairline parts
    (area 1e-17, perimeter up to 0.1 module units) that differ between a DC and the image of
    its partner, and the openings count their perimeter.

    Returns
    -------
    ev : dict
        ``psi``, ``top``, ``mid``, ``bot`` at every phase; ``dc1``, ``area1``, ``valid1``,
        ``walls1`` (and for DC2, see :meth:`ChamberGeometry.pair_chambers`) built from the
        middle of the mesh up to and including the first Rule 2 switch on either side (None /
        NaN beyond, where the DC is undeformed).
    def1, def2 : ndarray of bool
    needs_shift : bool

    Raises RuntimeError when a DC is still deformed at an edge of the window.
    """
    turns = g.turns(psi_list)
    segs = g.pair_segments(psi_list, turns)
    ev = dict(psi=psi_list, top=segs["top"]["length"], mid=segs["mid"]["length"],
              bot=segs["bot"]["length"])
    flags = []
    for which, mid in ((1, 0.0), (2, g.dc2_mid_phase)):
        dc = _WindowDC(g, psi_list, segs, turns, which, ug, A_u)
        if which == 2 and mirror is not None:
            deformed = flags[0][0][mirror]
            # built as the walk builds them: out to the first undeformed phase either side
            # (:meth:`ChamberResult.dc_polygons` may read it there, an ulp inside)
            ids = np.nonzero(deformed)[0]
            dc.build(np.arange(ids.min() - 1, ids.max() + 2))
            flags.append((deformed, flags[0][1][mirror]))
        else:
            deformed = _transition_mask(psi_list, _rule2_switches(dc, mid), mid)
            flags.append((deformed, dc.candidate(np.arange(psi_list.size))))
        ev.update({f"dc{which}": dc.dc, f"area{which}": dc.area, f"valid{which}": dc.valid,
                   f"walls{which}": dc.walls})
    (def1, cand1), (def2, cand2) = flags
    # Section 3.2.4 would be needed where a DC stays deformed although larger than undeformed
    needs_shift = bool(np.any(def1 & cand1) or np.any(def2 & cand2))
    if def1[0] or def1[-1] or def2[0] or def2[-1]:
        raise RuntimeError("chamber window too narrow: a DC is still deformed at its edge")
    return ev, def1, def2, needs_shift


class _WindowDC:
    """DC ``which`` (1 or 2) of pair 0 at the phases ``psi`` of the window, built on demand
    (:meth:`ChamberGeometry.pair_chambers` on the window's :meth:`~ChamberGeometry.pair_segments`),
    with the two conditions of the Rule 2 criterion (Figure 48).

    Attributes
    ----------
    dc : ndarray of object
        The deformed DC polygons (None where not built).
    walls : ndarray of object
        Their outline runs where the ring is kept as built (``walls<w>`` of
        :meth:`ChamberGeometry.pair_chambers`).
    area : ndarray
        Their areas [module units squared] (NaN where not built).
    valid : ndarray of bool
        Whether the ring as built is simple (True where not built).
    """

    def __init__(self, g, psi, segs, turns, which, ug, A_u):
        self.g, self.psi, self.segs, self.turns = g, psi, segs, turns
        self.which, self.ug, self.A_u = which, ug, A_u
        n = psi.size
        self.dc = np.full(n, None, dtype=object)
        self.walls = np.full(n, None, dtype=object)
        self.area = np.full(n, np.nan)
        self.valid = np.ones(n, dtype=bool)
        self._built = np.zeros(n, dtype=bool)
        self._free = np.zeros(n, dtype=bool)
        self._free_known = np.zeros(n, dtype=bool)

    def build(self, ids):
        """Build the deformed DC at the phases ``ids`` (indices) not built yet."""
        ids = np.asarray(ids, dtype=int)
        ids = ids[~self._built[ids]]
        if ids.size:
            segs = {k: {q: v[ids] for q, v in s.items()} for k, s in self.segs.items()}
            turns = tuple(t[ids] for t in self.turns)
            key = str(self.which)
            r = self.g.pair_chambers(self.psi[ids], segs, (self.which,), turns)
            self.dc[ids] = r["dc" + key]
            self.walls[ids] = r["walls" + key]
            self.area[ids] = r["area" + key]
            self.valid[ids] = r["valid" + key]
            self._built[ids] = True

    def candidate(self, ids):
        """First condition of Rule 2 at the built phases ``ids``: the deformed DC larger than
        the undeformed one, or not a valid polygon (False where not built)."""
        return (self.area[ids] > self.A_u) | ~self.valid[ids]

    def free(self, ids):
        """Second condition of Rule 2 at the phases ``ids``: the undeformed DC free of the
        other gear (:func:`_undeformed_free`, computed once per phase)."""
        ids = np.asarray(ids, dtype=int)
        todo = ids[~self._free_known[ids]]
        if todo.size:
            self._free[todo] = _undeformed_free(self.g, self.psi[todo], self.ug, self.A_u,
                                                self.which)
            self._free_known[todo] = True
        return self._free[ids]


#: phases whose undeformed shape is tested at a time while looking for the first free one
_FREE_CHUNK = 64
#: most phases built at a time past the first free phase while looking for the Rule 2 switch
_SWITCH_CHUNK = 8


def _first_switch(dc, order):
    """Position along ``order`` (phase indices, walking away from the middle of the mesh) of
    the first phase at which the Rule 2 criterion holds (``order.size`` if none), with the DC
    built at every phase up to it.

    The criterion needs the undeformed DC free of the other gear: the phases before the first
    free one are built in one batch, the following ones a few at a time (1, 2, 4, .. up to
    ``_SWITCH_CHUNK``) so that little is built past the switch.
    """
    first_free = order.size
    for lo in range(0, order.size, _FREE_CHUNK):
        hit = np.nonzero(dc.free(order[lo:lo + _FREE_CHUNK]))[0]
        if hit.size:
            first_free = lo + int(hit[0])
            break
    dc.build(order[:first_free])
    pos, size = first_free, 1
    while pos < order.size:
        chunk = order[pos:pos + size]
        dc.build(chunk)
        hit = np.nonzero(dc.candidate(chunk) & dc.free(chunk))[0]
        if hit.size:
            return pos + int(hit[0])
        pos += chunk.size
        size = min(2 * size, _SWITCH_CHUNK)
    return order.size


def _rule2_switches(dc, mid):
    """Phases (bool, along ``dc.psi``) at which DC ``dc`` switches to undeformed on either
    side of its mid phase ``mid``: the first phase outwards that meets the Rule 2 criterion
    (deformed larger than undeformed, or not a valid polygon, and the undeformed shape free
    of the other gear), or the earlier switch where the deformed area stops rising.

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
    psi = dc.psi
    crit = np.zeros(psi.size, dtype=bool)
    up = psi >= mid
    for order in (np.nonzero(up)[0], np.nonzero(~up)[0][::-1]):
        first = _first_switch(dc, order)
        if first < order.size:
            crit[order[first]] = True
            if dc.valid[order[first]] and dc.area[order[first]] > dc.A_u:
                continue                                 # the Figure 48 switch
        if order.size < 2:
            continue
        head = order[:first]
        falls = np.zeros(head.size, dtype=bool)
        falls[1:] = dc.area[head[1:]] < dc.area[head[:-1]]
        cand = np.nonzero(falls)[0]                 # the freedom tested where it can count
        cand = cand[dc.free(head[cand])]
        if cand.size:
            crit[head[cand[0]]] = True
    return crit


def _transitions(g, psi_list, def1, def2, ug, A_u1, A_u2, mirror=None):
    """``ChamberResult.transitions``: the last deformed grid phases of DC1 and DC2 on either
    side of their deformed intervals and the bisected Rule 2 switch phases (with ``mirror``,
    DC2's are the half-turn images ``-psi - phase`` of DC1's)."""
    lo1, hi1 = rule2_switch_phases(g, psi_list, def1, 1, ug, A_u1)
    if mirror is None:
        switch2 = rule2_switch_phases(g, psi_list, def2, 2, ug, A_u2)
    else:
        switch2 = (-hi1 - g.phase, -lo1 - g.phase)
    return {
        "dc1": (psi_list[~def1 & (psi_list < 0)].max(), psi_list[~def1 & (psi_list > 0)].min()),
        "dc2": (psi_list[~def2 & (psi_list < g.dc2_mid_phase)].max(),
                psi_list[~def2 & (psi_list > g.dc2_mid_phase)].min()),
        "dc1_switch": (lo1, hi1),
        "dc2_switch": switch2,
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


#: the Figure 57 lengths of a window phase (``out1, in1, out2, in2, fg1, cl1, fg2, cl2``) from
#: those of its half-turn partner: DC1 is the partner's DC2 with the outlet and inlet exchanged
#: (its CL partner, DC2 of pair ``k - 1``, is the image of the partner's DC1 of pair ``k + 1``)
_HALF_TURN_ROWS = [3, 2, 1, 0, 6, 7, 4, 5]


def _variable_areas(g, phi, psi_all, inwin, pos, ev, deformed, d1, d2, ug, n_jobs, half=None):
    """Variable and fixed areas of the steps of a pitch and the Figure 57 openings of every
    window phase (:func:`gearmodel.chambers.ports.step_areas`), over ``n_jobs`` processes.

    They repeat every pitch: with ``N | n`` only the first ``n/N`` steps are computed. The
    parts of the deformed DCs' sectors that neither the DC nor the other gear covers are
    found once per window phase (:func:`_leftovers`) and the fixed port areas for all
    computed steps at once (:func:`~gearmodel.chambers.ports.port_areas`). With ``half =
    (shift, mirror)`` (:func:`gearmodel.chambers.symmetry.half_turn_steps` and
    ``half_turn_partners``) the variable parts of one step of each half-turn pair are
    overlaid; the other step's are their half-turn images (inlet and outlet exchanged, the
    fixed port areas too). Of its DCs only those that the overlays of
    :meth:`~gearmodel.chambers.placement.ChamberGeometry.pair_chambers` changed are
    classified (built, not mapped, :func:`_window_chambers`: their hairline parts count in
    the openings); the openings of the others are their partners' (:data:`_HALF_TURN_ROWS`).

    Returns
    -------
    scal : ndarray (n_var, 5)
        ``var_in, var_out, fixed_in, fixed_out, total`` of the computed steps
        [module units squared].
    per_psi : ndarray (M, 8)
        Per window phase the Figure 57 lengths ``out1, in1, out2, in2, fg1, cl1, fg2, cl2``
        [module units] (:func:`gearmodel.chambers.ports.step_areas`).
    """
    n, z = psi_all.shape
    n_var = n // z if n % z == 0 else n
    ctx = dict(ug=ug, g=g)
    steps, canonical = np.arange(n_var), np.ones(n_var, dtype=bool)
    if half is not None:
        partner, _, canonical = half_turn_steps(n_var, n, half[0])
    # the leftovers of the phases of the steps whose variable parts are overlaid
    need = np.zeros(ev["psi"].size, dtype=bool)
    need[pos[:n_var][canonical][inwin[:n_var][canonical]]] = True
    left = _leftovers(g, ev, deformed, ug, need)

    def task(i, parts=None):
        return _step_task(i, phi[i], inwin[i], pos[i], psi_all[i], ev, left, d1[i], d2[i],
                          parts, None if half is None else half[1])

    tasks = [task(i) for i in steps[canonical]]
    res = _run_steps(tasks, ctx, n_jobs)
    if half is not None:
        parts = {t[0]: r[2] for t, r in zip(tasks, res)}
        more = [task(i, _half_turn_parts(parts[partner[i]], g)) for i in steps[~canonical]]
        tasks, res = tasks + more, res + _run_steps(more, ctx, n_jobs)
    scal = np.empty((n_var, 5))
    per_psi = np.full((ev["psi"].size, 8), np.nan)
    for t, ((vin, vout), rows, _) in zip(tasks, res):
        scal[t[0], :2] = vin, vout
        for (_, _, _, k), row in zip(t[2], rows):
            per_psi[pos[t[0], k]] = row
    if half is not None:                 # the DCs not classified: their partners' images
        per_psi = np.where(np.isnan(per_psi), per_psi[half[1]][:, _HALF_TURN_ROWS], per_psi)
    scal[canonical, 2:] = port_areas(g, phi[:n_var][canonical])
    if half is not None:                 # fixed inlet and outlet areas exchanged, same total
        scal[~canonical, 2:] = scal[partner[~canonical]][:, [3, 2, 4]]
    return scal, per_psi


def _half_turn_parts(parts, g):
    """The variable parts ``(var_in, var_out, out_parts, in_parts)`` of a step
    (:func:`gearmodel.chambers.ports.step_areas`) for its half-turn partner step: the images,
    inlet and outlet exchanged."""
    vin, vout, out_parts, in_parts = parts
    image = [list(half_turn(np.array(q, dtype=object), g.center_distance))
             for q in (in_parts, out_parts)]
    return vout, vin, image[0], image[1]


def _leftovers(g, ev, deformed, ug, need):
    """Per window phase the :func:`gearmodel.chambers.ports.leftover_areas` of DC1 and DC2
    where deformed and ``need`` (bool per phase; None elsewhere): ``{1: ndarray of object,
    2: ...}``.

    Both are overlaid, also where DC2 is the half-turn image of DC1: the image of DC1's
    pieces runs within rounding of DC2's edges (not on them), which GEOS's later overlays
    of the pieces with the DCs cannot always node (a TopologyException for the CCHGP)."""
    psi_list = ev["psi"]
    pitch = 2.0 * np.pi / g.teeth
    left = {}
    for which, dfm in zip((1, 2), deformed):
        ids = np.nonzero(dfm & need)[0]
        # the other gear's DCs across the mid segment (same pair) and across the top (DC1:
        # DC2 of pair k - 1) or bot segment (DC2: DC1 of pair k + 1)
        shift = -pitch if which == 1 else pitch
        nbs = [_dc_at(g, psi_list, ev, deformed, 3 - which, psi_list[ids] + s, ug)
               for s in (0.0, shift)]
        # a DC whose ring was simple as built is a valid polygon (clipped or not)
        known = (ev[f"valid{which}"][ids], [valid for _, valid in nbs])
        left[which] = np.full(dfm.size, None, dtype=object)
        left[which][ids] = leftover_areas(g, psi_list[ids], ev[f"dc{which}"][ids], which, ug,
                                          [dcs for dcs, _ in nbs], known)
    return left


def _step_task(i, phi_i, inwin, pos, psi, ev, left, d1, d2, parts=None, mirror=None):
    """The :func:`gearmodel.chambers.ports.step_areas` task of step ``i`` from its rows of the
    window mask, phase index, pair phases and deformed flags: ``(i, phi_i, [(psi, dc1 or
    None, dc2 or None, k), ...], leftovers, walls, parts, direct)``.

    ``parts``: the variable parts when known (a half-turn image, :func:`_variable_areas`),
    else None. With them only the DCs that the overlays changed are classified (``direct``:
    the deformed DCs that are not kept as built, or whose half-turn partner at ``mirror`` is
    not); every other DC is the exact image of its partner (``direct`` None: all
    classified)."""
    items, lefts, walls, direct = [], [], [], []
    for k in np.nonzero(inwin)[0]:
        j = pos[k]
        items.append((psi[k], ev["dc1"][j] if d1[k] else None,
                      ev["dc2"][j] if d2[k] else None, int(k)))
        if parts is None:
            lefts += [left[1][j] if d1[k] else None, left[2][j] if d2[k] else None]
        w = (ev["walls1"][j] if d1[k] else None, ev["walls2"][j] if d2[k] else None)
        walls.append(w)
        if parts is not None:
            m = mirror[j]
            direct += [bool(d1[k]) and (w[0] is None or ev["walls2"][m] is None),
                       bool(d2[k]) and (w[1] is None or ev["walls1"][m] is None)]
    return (i, phi_i, items, [q for q in lefts if q is not None], walls, parts,
            None if parts is None else direct)


def _run_steps(tasks, ctx, n_jobs):
    """:func:`gearmodel.chambers.ports.step_areas` of ``tasks`` over ``n_jobs`` processes."""
    if n_jobs and n_jobs > 1 and len(tasks) > 1:
        from joblib import Parallel, delayed
        chunks = np.array_split(np.arange(len(tasks)), n_jobs)
        outs = Parallel(n_jobs=n_jobs)(delayed(step_areas)([tasks[i] for i in c], ctx)
                                       for c in chunks)
        return [r for o in outs for r in o]
    return step_areas(tasks, ctx)


def _dc_at(g, psi_list, ev, deformed, which, phases, ug):
    """DC ``which`` of pair 0 at the pair ``phases``: the window's deformed DC where it is
    deformed, else the undeformed shape (placed at the window's phase when it is one); and
    whether each is known to be a valid polygon (the undeformed ones, the deformed ones whose
    ring was simple as built)."""
    j, hit = phase_index(psi_list, phases)
    dfm = hit & deformed[which - 1][j]
    out = np.empty(len(phases), dtype=object)
    out[dfm] = ev[f"dc{which}"][j[dfm]]
    und = np.nonzero(~dfm)[0]
    if und.size:
        ph = np.where(hit, psi_list[j], wrap_angle(phases))[und]
        out[und] = shapely.polygons((g.gear1 if which == 1 else g.gear2)(ph, ug))
    return out, ~dfm | ev[f"valid{which}"][j]


def _openings(g, psi_all, inwin, inv, per_psi):
    """Segment lengths of Figure 57 (n, N): ``hv1, lv1, hv2, lv2`` (the DCs' boundary open to
    the outlet and inlet), ``fg`` and ``cl`` (shared with the paired DCs), per distinct phase
    from the computed steps inside the window (``per_psi``, :func:`_variable_areas`) and from
    the addendum arcs outside it (:func:`arc_openings`)."""
    n, z = psi_all.shape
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


def _rule2_criterion(g, psi, which, ug, A_u):
    """Rule 2 / Figure 48 criterion of DC ``which`` (1 or 2) of pair 0 at phases ``psi``: the
    deformed shape larger than the undeformed one (or not a valid polygon) and the undeformed
    shape free of the other gear. The DC is built only where the undeformed shape is free."""
    crit = np.zeros(psi.size, dtype=bool)
    ids = np.nonzero(_undeformed_free(g, psi, ug, A_u, which))[0]
    if ids.size:
        # a DC not larger than the undeformed one as built stays so when clipped (the margin
        # covers the round-off of the clipped area)
        area, valid = g.pair_areas(psi[ids], which, clip_above=A_u * (1.0 - 1e-12),
                                   exact=False)
        near = np.abs(area - A_u) <= _AREA_MARGIN * A_u
        if near.any():
            area[near] = g.pair_areas(psi[ids][near], which, clip_above=A_u * (1.0 - 1e-12))[0]
        crit[ids] = (area > A_u) | ~valid
    return crit


#: where the fast clipped areas of the bisection (:meth:`ChamberGeometry.pair_areas`, 1e-11
#: off) come within this share of the undeformed area of what they are compared with, they
#: are computed exactly: the comparisons are those of the exact areas
_AREA_MARGIN = 1e-10


def _undeformed_free(g, psi, ug, A_u, which):
    """Whether the undeformed DC ``which`` (1 or 2) of pair 0 is free of the other gear at
    the phases ``psi`` (overlap at most 1e-10 of the undeformed area ``A_u``; the second
    condition of the Rule 2 criterion).

    The overlap is taken in the other gear's own frame, where its outline is the one
    prepared polygon :attr:`ChamberGeometry.outline_polygon`: the undeformed DC placed at
    ``psi`` (:meth:`ChamberGeometry.gear1` / ``gear2``) is moved into that frame, tested
    against it and, where they meet, intersected with its part inside the DC's bounding box.
    """
    psi = np.atleast_1d(np.asarray(psi, dtype=float))
    if which == 1:
        P = g.gear1(psi, ug)
        t = psi + g.phase + np.pi                       # gear 2: q = R(-t) (P - (a, 0))
        c, s = np.cos(t)[:, None], np.sin(t)[:, None]
        x, y = P[..., 0] - g.center_distance, P[..., 1]
        Q = np.stack([c * x + s * y, c * y - s * x], axis=-1)
    else:
        P = g.gear2(psi, ug)
        c, s = np.cos(psi)[:, None], np.sin(psi)[:, None]   # gear 1: q = R(psi) P
        x, y = P[..., 0], P[..., 1]
        Q = np.stack([c * x - s * y, s * x + c * y], axis=-1)
    us = shapely.polygons(Q)
    gear = g.outline_polygon
    free = ~shapely.intersects(gear, us)
    ids = np.nonzero(~free)[0]
    if ids.size:
        bb = shapely.bounds(us[ids])
        bb[:, :2] -= 1e-3
        bb[:, 2:] += 1e-3
        # the outline with only the vertices its clip to each box needs (the same clips)
        one = np.ones(ids.size)
        part = np.array([shapely.clip_by_rect(q, *b) for q, b in zip(
            placed_near_rect(g.ring, one, 0.0 * one, 0.0, bb), bb)], dtype=object)
        free[ids] = shapely.area(shapely.intersection(us[ids], part)) <= 1e-10 * A_u
    return free


def _peak_criterion(g, m, direction, which, ug, A_u, dpsi=1e-6):
    """The peak-switch condition of :func:`_rule2_switches` at phases ``m`` for bisection:
    the undeformed DC free and the deformed area falling towards ``direction`` (+1 or -1
    per phase)."""
    out = _undeformed_free(g, m, ug, A_u, which)
    ids = np.nonzero(out)[0]
    if ids.size:
        both = np.concatenate([m[ids], m[ids] + direction[ids] * dpsi])
        area = g.pair_areas(both, which, exact=False)[0]
        near = np.abs(area[ids.size:] - area[:ids.size]) <= _AREA_MARGIN * A_u
        if near.any():
            redo = np.concatenate([near, near])
            area[redo] = g.pair_areas(both[redo], which)[0]
        out[ids] = area[ids.size:] < area[:ids.size]
    return out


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
    # a side switched where the deformed area stops rising (:func:`_rule2_switches`): that
    # condition is bisected instead
    peak = ~_rule2_criterion(g, b, which, ug, A_u)
    direction = np.array([-1.0, 1.0])
    for _ in range(_SWITCH_BISECT):
        m = 0.5 * (a + b)
        crit = np.zeros(2, dtype=bool)
        if not peak.all():
            crit[~peak] = _rule2_criterion(g, m[~peak], which, ug, A_u)
        if peak.any():
            crit[peak] = _peak_criterion(g, m[peak], direction[peak], which, ug, A_u)
        a, b = np.where(crit, a, m), np.where(crit, m, b)
    return float(0.5 * (a[0] + b[0])), float(0.5 * (a[1] + b[1]))


def _clip_by_undeformed_neighbours(g, psi_list, ev, def1, def2, ug, which=(1, 2)):
    """End every deformed DC at the boundary of its undeformed neighbours (Rule 5).

    A DC switches to its undeformed shape (Rule 2, Figure 48) once that shape is free of the
    other gear, but the neighbouring DC across the shared segment may still be deformed and
    reach into it (Ref 3: 9e-5 module units squared, Rule 5 off by 2.7e-6). The undeformed DC
    is a fixed region, so the deformed neighbour is cut back to it. Neighbours of pair-0 DC1
    at phase ``psi``: DC2 at ``psi`` (mid segment) and at ``psi - pitch`` (top); of DC2: DC1 at
    ``psi`` and at ``psi + pitch`` (bot). Only the DCs ``which`` are cut. Modifies ``ev`` in
    place.
    """
    pitch = 2.0 * np.pi / g.teeth

    def flag(deformed, phases):
        j, hit = phase_index(psi_list, phases)
        return np.where(hit, deformed[j], False)

    for key, own_def, others in (("1", def1, ((def2, g.gear2, 0.0), (def2, g.gear2, -pitch))),
                                 ("2", def2, ((def1, g.gear1, 0.0), (def1, g.gear1, pitch)))):
        if int(key) not in which:
            continue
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
                if "walls" + key in ev:                  # no longer the ring as built
                    ev["walls" + key][cut_ids[keep]] = None
