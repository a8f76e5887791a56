"""Port overlay of the chamber model (Section 3.2.3): the inlet/outlet variable areas, the fixed
port areas and the total area per step (Rule 5).

The variable areas lie in the sectors (undeformed shapes) of the deformed DCs, outside every
DC and both gears. Per window phase the part of a deformed DC's sector that neither the DC, the
other gear nor the other gear's DCs across the segments cover is found once
(:func:`leftover_areas`: a few small pieces beyond the segments); per step the variable areas
are those pieces less any other DC near them (:func:`step_areas`, each piece overlaid only
inside its bounding box). The straightforward overlay of whole sectors, DCs and gears per step
that this replaced gave the same areas to 1e-11 of the variable areas (:data:`_OFFSET`)."""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import Point, Polygon, box

from gearmodel.chambers.openings import classify_openings, undeformed_template
from gearmodel.chambers.placement import OVERLAY_GRID
from gearmodel.chambers.polylines import offset_ring, placed_near_rect

#: ring teeth of the other gear, about the tooth in a DC's space (ring tooth 1), that
#: :func:`leftover_areas` takes as the part of that gear which can reach the DC's sector (the
#: sector lies in the DC's gear's addendum disc, which only the teeth next to the mesh enter)
_NEAR_TEETH = (-1, 0, 1, 2, 3)
#: offset [module units] of the outlines that bound the :func:`leftover_areas` into the
#: fluid: the sector's own outline by one, the other gear's by two. No edge of the pieces then
#: lies on (or within rounding of) an outline edge of a DC or of the other pieces, which
#: GEOS overlays several times faster; the pieces lose bands of this width along the gear
#: outlines (about 2e-12 module units squared per step, 3e-12 of the variable areas; the
#: opening probes are 1e-6 away from every edge). Much smaller offsets come within rounding
#: of the outline edges and slow the overlays down again.
_OFFSET = 1e-12


def _offset_ring(g, eps):
    """The gear-frame outline :attr:`ChamberGeometry.ring` moved ``eps`` [module units] into
    the fluid (:func:`gearmodel.chambers.polylines.offset_ring`)."""
    return offset_ring(g.ring, eps)


def _near_teeth(g, psi, which, ring=None, rects=None):
    """Gear ``which`` at the pair phases ``psi`` cut down to the ring teeth ``_NEAR_TEETH``,
    closed through its centre: one polygon per phase, equal to the whole gear within the
    other gear's addendum disc (``ring``: the gear-frame outline to place, default
    :attr:`ChamberGeometry.ring`). With ``rects`` (one rectangle per phase) each polygon
    keeps only the vertices that its clip to that rectangle needs
    (:func:`gearmodel.chambers.polylines.placed_near_rect`, the same clipped polygons)."""
    z, nt = g.teeth, g.tooth_points
    ring = g.ring if ring is None else ring
    pts = ring
    if z > len(_NEAR_TEETH) + 1:
        idx = np.concatenate([np.arange(nt) + (t % z) * nt for t in _NEAR_TEETH])
        pts = np.vstack([ring[idx], np.zeros((1, 2))])          # the gear centre closes it
    if rects is not None:
        psi = np.asarray(psi, dtype=float)
        t = -psi if which == 1 else psi + g.phase + np.pi       # as ChamberGeometry.gear1/2
        return placed_near_rect(pts, np.cos(t), np.sin(t),
                                0.0 if which == 1 else g.center_distance, rects)
    return shapely.polygons((g.gear1 if which == 1 else g.gear2)(psi, pts))


def leftover_areas(g, psi, dcs, which, ug, neighbours=(), known=None):
    """The parts of the sectors of the deformed DCs ``dcs`` (DC ``which`` of pair 0 at the
    pair phases ``psi``) that neither the DC nor the other gear covers (module units).

    The sector is the undeformed DC (the space closed by the addendum arc); the deformed DC
    covers it up to its segments and the other gear's tooth in it, so what remains are the
    pieces beyond the segments, where the variable areas lie, and the parts of the other
    gear's spaces inside the sector (:func:`step_areas` removes the other DCs from them).
    The sector's outline chain and the other gear are taken ``_OFFSET`` and ``2 _OFFSET``
    into the fluid (:func:`_offset_ring`), so that no two operands share an edge. The
    ``neighbours`` (the other gear's DCs across the segments, which cover most of those
    spaces) are removed here too, which leaves the variable areas' pieces.

    Parameters
    ----------
    psi : ndarray (M,)
        Pair phases [rad].
    dcs : ndarray of object (M,)
        The deformed DCs (after the Rule 5 clipping).
    which : {1, 2}
    ug : ndarray (K, 2)
        :meth:`ChamberGeometry.undeformed_coords`.
    neighbours : sequence of ndarray of object (M,)
        DCs to remove as well (any that cover part of the sector).
    known : tuple, optional
        ``(dcs_valid, [neighbours_valid, ...])``: bool arrays marking the DCs known to be
        valid polygons (not tested, :func:`_valid`).

    Returns
    -------
    ndarray of object (M,)
        Polygonal geometries (possibly empty or multi-part).
    """
    if len(psi) == 0:
        return np.empty(0, dtype=object)
    place = g.gear1 if which == 1 else g.gear2
    nt = g.tooth_points
    lo, hi = g.drive[0], nt + g.coast[1] + 1                  # the body of ``ug``
    sect_ring = np.vstack([_offset_ring(g, _OFFSET)[lo:hi], ug[hi - lo:]])
    sect = shapely.polygons(place(psi, sect_ring))
    bb = shapely.bounds(sect)
    bb[:, :2] -= 1e-3
    bb[:, 2:] += 1e-3
    other = _near_teeth(g, psi, 3 - which, _offset_ring(g, 2.0 * _OFFSET), bb)
    part = np.array([shapely.clip_by_rect(o, *b) for o, b in zip(other, bb)], dtype=object)
    known_dcs, known_nbs = (None, [None] * len(neighbours)) if known is None else known
    out = shapely.difference(shapely.difference(sect, _valid(dcs, known_dcs),
                                                grid_size=OVERLAY_GRID),
                             part, grid_size=OVERLAY_GRID)
    for other_dcs, valid in zip(neighbours, known_nbs):
        out = shapely.difference(out, _valid(other_dcs, valid), grid_size=OVERLAY_GRID)
    return out


def _clip(geoms, rect):
    """``geoms`` clipped to the rectangle ``rect`` (xmin, ymin, xmax, ymax); a geometry that
    GEOS's rectangle clipper cannot take (a degenerate ring of a sliver) is intersected with
    the rectangle instead."""
    try:
        return shapely.clip_by_rect(geoms, *rect)
    except shapely.errors.GEOSException:
        frame = box(*rect)
        return np.array([_clip_one(q, rect, frame) for q in geoms], dtype=object)


def _clip_one(geom, rect, frame):
    """:func:`_clip` of one geometry (``frame``: the rectangle as a polygon)."""
    try:
        return shapely.clip_by_rect(geom, *rect)
    except shapely.errors.GEOSException:
        return shapely.intersection(geom, frame, grid_size=OVERLAY_GRID)


def _valid(geoms, known=None):
    """``geoms`` (object array) with the invalid ones made valid (for the overlays); ``known``
    (bool per geometry) marks those known to be valid (not tested)."""
    out = np.array(geoms, dtype=object)
    test = np.arange(len(out)) if known is None else np.nonzero(~np.asarray(known))[0]
    bad = test[~shapely.is_valid(out[test])]
    if bad.size:
        out[bad] = shapely.make_valid(out[bad])
    return out


def port_areas(g, phi):
    """Fixed inlet and outlet port areas and the fluid area at the gear-1 rotations ``phi``.

    The fixed port areas are the casing discs minus the addendum regions (tip lands
    included), split at ``y = 0``; the fluid area (Rule 5 reference) is the casing discs
    minus the gears.

    Parameters
    ----------
    phi : ndarray (n,)
        Gear-1 rotations [rad].

    Returns
    -------
    ndarray (n, 3)
        ``fixed_in, fixed_out, total`` [module units squared].
    """
    phi = np.asarray(phi, dtype=float)
    ah = g.addendum_coords()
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
    A1, A2 = shapely.polygons(g.gear1(phi, ah)), shapely.polygons(g.gear2(phi, ah))
    lens = shapely.intersection(shapely.clip_by_rect(A1, *lens_box),
                                shapely.clip_by_rect(A2, *lens_box))
    lens_up = shapely.area(shapely.clip_by_rect(lens, -big, 0.0, big, big))
    a_up = (shapely.area(shapely.clip_by_rect(A1, -big, 0.0, big, big))
            + shapely.area(shapely.clip_by_rect(A2, -big, 0.0, big, big)) - lens_up)
    a_all = 2.0 * add_area - shapely.area(lens)
    fixed_out = cas_up - a_up
    fixed_in = (cas_area - cas_up) - (a_all - a_up)
    # the gears with only the vertices their clips to the lens box need (the same clips)
    rects = np.tile(lens_box, (phi.size, 1))
    t2 = phi + g.phase + np.pi                              # as ChamberGeometry.gear2
    G1 = placed_near_rect(g.ring, np.cos(-phi), np.sin(-phi), 0.0, rects)
    G2 = placed_near_rect(g.ring, np.cos(t2), np.sin(t2), a, rects)
    gear_lens = shapely.area(shapely.intersection(shapely.clip_by_rect(G1, *lens_box),
                                                  shapely.clip_by_rect(G2, *lens_box)))
    total = cas_area - (2.0 * gear_area - gear_lens)
    return np.column_stack([fixed_in, fixed_out, total])


def step_areas(tasks, ctx):
    """Variable areas and Figure 57 openings per step (Section 3.2.3).

    The variable areas are the :func:`leftover_areas` of the step's deformed DCs less every
    DC of the step, overlaid inside the bounding box of those pieces (the DCs clipped to it);
    parts with centroid ``y > 0`` form ``A_var,out``, the others ``A_var,in``.

    Parameters
    ----------
    tasks : list
        Per step ``(i, phi_i, [(psi, dc1 or None, dc2 or None, k), ...], leftovers, walls,
        parts, direct)``: the pairs ``k`` in the mesh window with their deformed DCs (None:
        undeformed), the :func:`leftover_areas` of the deformed ones, per pair the outline
        runs of the deformed DCs as built (``ChamberGeometry.pair_chambers``, None where
        unknown), the step's variable parts when they are known (``(var_in, var_out,
        out_parts, in_parts)``, the leftovers are then not overlaid), else None, and the DCs
        whose openings are wanted (per DC1, DC2 of each pair in turn: bool; None: all).
    ctx : dict
        ``g`` (ChamberGeometry), ``ug`` (:meth:`~ChamberGeometry.undeformed_coords`).

    Returns
    -------
    list
        Per step ``((var_in, var_out), rows, parts)`` with the Figure 57 lengths of each pair
        (``out1, in1, out2, in2, fg1, cl1, fg2, cl2``; NaN for a DC not wanted) and the
        variable parts.
    """
    g, ug = ctx["g"], ctx["ug"]
    if not tasks:
        return []
    nb = g.tooth_points + g.coast[1] + 1 - g.drive[0]          # body vertices of ``ug``
    template = undeformed_template(g, ug, nb)
    out = []
    for i, phi, items, lefts, walls, parts, direct in tasks:
        G1, G2 = g.gear_index(1, phi), g.gear_index(2, phi)
        psi = np.array([it[0] for it in items], dtype=float)
        # the undeformed DCs where the pair has them (placed for all, built where needed)
        U1, U2 = (_undeformed_polygons(place(psi, ug), [it[j] is None for it in items])
                  for j, place in ((1, g.gear1), (2, g.gear2)))
        dcs, labels, runs, where = [], [], [], []
        for j, ((ph, p1, p2, k), (w1, w2)) in enumerate(zip(items, walls)):
            dcs += [U1[j] if p1 is None else p1, U2[j] if p2 is None else p2]
            labels += [(k, 1), (k, 2)]
            runs += [((0, nb),) if p1 is None else w1, ((0, nb),) if p2 is None else w2]
            where += [(1, ph) if p1 is None else None, (2, ph) if p2 is None else None]
        want = np.ones(len(dcs), dtype=bool) if direct is None else np.array(direct, bool)
        if g.repair_invalid:
            valid = [d.is_valid for d in dcs]
            dcs = [d if ok else shapely.make_valid(d) for d, ok in zip(dcs, valid)]
            runs = [r if ok else None for r, ok in zip(runs, valid)]
            where = [w if ok else None for w, ok in zip(where, valid)]
            want |= ~np.array(valid, dtype=bool)
        if parts is None:                # the undeformed sectors are valid polygons
            parts = _variable_parts(dcs, lefts, [w is not None for w in where])
        vin, vout, out_parts, in_parts = parts
        ops = classify_openings(g, G1, G2, dcs, labels, out_parts, in_parts, runs,
                                (template, where), np.nonzero(want)[0])
        none = (np.nan,) * 4
        rows = [ops.get((k, 1), none)[:2] + ops.get((k, 2), none)[:2]
                + ops.get((k, 1), none)[2:] + ops.get((k, 2), none)[2:] for _, _, _, k in items]
        out.append(((vin, vout), rows, parts))
    return out


def _undeformed_polygons(rings, need):
    """Polygons of the placed rings ``rings`` (M, K, 2) where ``need`` (M,) holds, None
    elsewhere (an object array)."""
    out = np.full(len(rings), None, dtype=object)
    need = np.asarray(need, dtype=bool)
    if need.any():
        out[need] = shapely.polygons(rings[need])
    return out


def _variable_parts(dcs, lefts, valid=None):
    """``(var_in, var_out, out_parts, in_parts)`` of one step: the ``lefts`` pieces
    (:func:`leftover_areas`) less the DCs ``dcs`` (``valid``: those known to be valid
    polygons, :func:`_valid`), split by the sign of each part's centroid ``y``.

    Each piece is overlaid with the DCs near it only, clipped to its bounding box (the
    pieces lie at either end of the mesh, far apart), and the results are merged (the
    pieces of the two gears' sectors overlap).
    """
    pieces = [q for q in shapely.get_parts(np.array(lefts, dtype=object)) if not q.is_empty]
    if not pieces:
        return 0.0, 0.0, [], []
    arr = _valid(dcs, valid)
    b = shapely.bounds(arr)
    rest = []
    for piece in pieces:
        xmin, ymin, xmax, ymax = piece.bounds
        bx = (xmin - 1e-3, ymin - 1e-3, xmax + 1e-3, ymax + 1e-3)
        near = (b[:, 0] <= bx[2]) & (b[:, 2] >= bx[0]) & (b[:, 1] <= bx[3]) & (b[:, 3] >= bx[1])
        if near.any():
            cover = shapely.union_all(_clip(arr[near], bx), grid_size=OVERLAY_GRID)
            piece = shapely.difference(piece, cover, grid_size=OVERLAY_GRID)
        if not piece.is_empty:
            rest.append(piece)
    if not rest:
        return 0.0, 0.0, [], []
    parts = shapely.get_parts(shapely.union_all(rest, grid_size=OVERLAY_GRID))
    if not len(parts):
        return 0.0, 0.0, [], []
    ar = shapely.area(parts)
    cy = shapely.get_coordinates(shapely.centroid(parts))[:, 1]
    return (float(ar[cy <= 0].sum()), float(ar[cy > 0].sum()), list(parts[cy > 0]),
            list(parts[cy <= 0]))
