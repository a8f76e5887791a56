"""Interfacial curves of the control areas with the gear outlines (Section 5.7.1, Figures 116-117):
which control area owns each edge of each gear's outline at each step (the same outer-side
probe as the opening lengths of :mod:`gearmodel.chambers.openings`), with the tooth-tip lands
inside the casing seal split at their middle between the neighbouring spaces."""


from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
from numba import njit

from gearmodel.chambers.openings import PROBE
from gearmodel.chambers.probes import locate, polygon_index

__all__ = ["OutlineEdges", "cchgp_control_labels", "control_labels", "edge_labels", "label_sums",
           "outline_edges"]


def control_labels(teeth):
    """Node labels of the control areas in the order of the force groups.

    ``V1_0 .. V1_(N-1)`` (gear-1 spaces), ``V2_0 .. V2_(N-1)`` (gear-2 spaces paired with them),
    ``in``, ``out``: the DC order of :class:`gearmodel.chambers.table.GeometryTable`
    (``volumes["V1"][:, k]``, ``volumes["V2"][:, k]``) followed by the inlet and outlet volumes.
    """
    z = int(teeth)
    return tuple([f"V1_{k}" for k in range(z)] + [f"V2_{k}" for k in range(z)] + ["in", "out"])


def cchgp_control_labels(teeth):
    """Control-area labels of the CCHGP force groups: the upper DCs ``V1_k``, ``V2_k``, the
    lower DCs ``V3_k``, ``V4_k`` (the table's ``volumes`` order, Table 9), ``in``, ``out``."""
    z = int(teeth)
    return tuple([f"V{j}_{k}" for j in (1, 2, 3, 4) for k in range(z)] + ["in", "out"])


# --------------------------------------------------------------------------------------------
# the gear outline as edges with their partition metadata
# --------------------------------------------------------------------------------------------
@dataclass
class OutlineEdges:
    """The clockwise gear outline as straight edges in the gear frame (module units).

    Attributes
    ----------
    p0, p1 : ndarray (E, 2)
        Edge end points in the gear frame (``ChamberGeometry.ring`` coordinates); consecutive
        edges share their end points exactly and the last ends at the first's start.
    space : ndarray (E,) of int
        Ring space of the edge when the DC of that space is undeformed (``-1`` on tip lands).
        Ring space ``j`` lies between ring teeth ``j`` and ``j + 1``.
    sealed : ndarray (E,) of int
        Ring space the edge goes to where it is casing-sealed: ``space`` on the space body, the
        neighbouring space of each half of a tip land (coast half: ``t - 1``, drive half:
        ``t``, for ring tooth ``t``).
    land : ndarray (E,) of bool
        Tip-land edges (between the coast and drive tip corners of a tooth).
    """

    p0: np.ndarray
    p1: np.ndarray
    space: np.ndarray
    sealed: np.ndarray
    land: np.ndarray

    @property
    def size(self):
        return len(self.p0)


def outline_edges(geometry, max_edge=0.02):
    """Edges of the gear outline with the tip-land middles inserted (module units).

    Parameters
    ----------
    geometry : ChamberGeometry
    max_edge : float
        Longest edge [module units]; longer ring edges are split into equal parts (this sets
        the resolution of the control-area assignment, not the accuracy of the integrals,
        which are exact on the polygon).

    Returns
    -------
    OutlineEdges

    Notes
    -----
    The tip land of ring tooth ``t`` runs from its coast tip corner (local index
    ``geometry.coast[1]``) to its drive tip corner (``geometry.drive[0]``); its middle (half
    the land's arc length) becomes a vertex so that the casing-sealed split is exact.
    """
    g = geometry
    z, nt = g.teeth, g.tooth_points
    ring = np.asarray(g.ring, dtype=float)
    M = len(ring)
    a, b = ring, np.roll(ring, -1, axis=0)
    idx = np.arange(M)
    tooth, local = idx // nt, idx % nt
    c_tip, d_tip = int(g.coast[1]), int(g.drive[0])
    land = (local >= c_tip) & (local < d_tip)
    space = np.where(local >= d_tip, tooth, (tooth - 1) % z)
    # middle of the land of tooth 0 by arc length: edge l_m at fraction f_m
    frac = np.zeros(M)            # split fraction of the edge (0: no split)
    half = np.zeros(M, dtype=int)  # 0: coast half, 1: drive half (land edges)
    if d_tip > c_tip:
        seg = np.hypot(*(b[c_tip:d_tip] - a[c_tip:d_tip]).T)
        cum = np.concatenate([[0.0], np.cumsum(seg)])
        s_mid = 0.5 * cum[-1]
        l_m = int(np.clip(np.searchsorted(cum, s_mid, side="right") - 1, 0, len(seg) - 1))
        f_m = (s_mid - cum[l_m]) / seg[l_m] if seg[l_m] > 0 else 0.0
        tol = 1e-9
        after = np.arange(len(seg)) > l_m
        if f_m < tol:
            after = np.arange(len(seg)) >= l_m
        elif f_m < 1.0 - tol:
            frac[land & (local == c_tip + l_m)] = f_m
        half_local = np.where(after, 1, 0)
        half[land] = half_local[local[land] - c_tip]
    # split the land-middle edges: (a, m) coast half, (m, b) drive half
    split = frac > 0
    rep = np.where(split, 2, 1)
    A = np.repeat(a, rep, axis=0)
    B = np.repeat(b, rep, axis=0)
    pos = np.cumsum(rep) - rep                     # first copy of each ring edge
    mid = a[split] + frac[split, None] * (b[split] - a[split])
    B[pos[split]] = mid
    A[pos[split] + 1] = mid
    e_space = np.repeat(space, rep)
    e_land = np.repeat(land, rep)
    e_half = np.repeat(half, rep)
    e_half[pos[split]] = 0
    e_half[pos[split] + 1] = 1
    e_tooth = np.repeat(tooth, rep)
    # equal subdivision to max_edge
    L = np.hypot(*(B - A).T)
    k = np.maximum(np.ceil(L / max_edge).astype(int), 1)
    owner = np.repeat(np.arange(len(A)), k)
    j = np.arange(owner.size) - np.repeat(np.cumsum(k) - k, k)
    t0 = (j / k[owner])[:, None]
    t1 = ((j + 1) / k[owner])[:, None]
    d = B[owner] - A[owner]
    p0 = A[owner] + t0 * d
    p1 = np.where(t1 >= 1.0, B[owner], A[owner] + t1 * d)
    land_e = e_land[owner]
    sp = np.where(land_e, -1, e_space[owner])
    sealed = np.where(land_e, np.where(e_half[owner] == 0, (e_tooth[owner] - 1) % z,
                                       e_tooth[owner]), e_space[owner])
    return OutlineEdges(p0=p0, p1=p1, space=sp.astype(int), sealed=sealed.astype(int),
                        land=land_e)


# --------------------------------------------------------------------------------------------
# partition of the outline at every step
# --------------------------------------------------------------------------------------------
def _ring_to_control(gear, ring_space, teeth):
    """Control index of ring space ``j`` of gear ``gear``: gear-1 ring space ``j`` is pair
    ``j`` (``V1_j``); gear-2 ring space ``j`` is pair ``-j mod N`` (``V2_(-j)``)."""
    z = int(teeth)
    j = np.asarray(ring_space)
    return j % z if gear == 1 else z + (-j) % z


def _probes(g, edges, phi):
    """Outer-side probe of every outline edge of both gears at the gear-1 rotations ``phi``
    (n,): per gear ``(q, in_other)``, the points ``PROBE`` outside the edge midpoints
    ``(n, E, 2)`` and whether they lie in the other gear's addendum disc ``(n, E)``."""
    out = []
    centres = (np.zeros(2), np.array([g.center_distance, 0.0]))
    # the probes in the gear frame, placed as the gear (the same points to rounding)
    d = edges.p1 - edges.p0
    length = np.hypot(d[:, 0], d[:, 1])
    local = (0.5 * (edges.p0 + edges.p1)
             + PROBE * np.column_stack([-d[:, 1], d[:, 0]]) / length[:, None])
    for gi, place in enumerate((g.gear1, g.gear2)):
        q = place(phi, local)
        other = centres[1 - gi]
        out.append((q, np.hypot(q[..., 0] - other[0], q[..., 1] - other[1]) < g.outer_radius))
    return out


def _step_labels(result, edges, i, probes=None, areas=None):
    """Control index of every outline edge of both gears at step ``i``: ``(2, E)``
    (``probes``: :func:`_probes` at that step, ``areas``: its :func:`_dc_areas`, computed
    when not given)."""
    g = result.geometry
    z, a, ra = g.teeth, g.center_distance, g.outer_radius
    IN, OUT = 2 * z, 2 * z + 1
    phi = float(result.phi[i])
    psi = phi + 2.0 * np.pi * np.arange(z) / z
    deformed = np.concatenate([result.deformed1[i], result.deformed2[i]])
    # undeformed first, deformed last (later wins: a deformed DC over a sliver)
    order = np.concatenate([np.nonzero(~deformed)[0], np.nonzero(deformed)[0]])
    areas = _dc_areas(result, psi[None])[0] if areas is None else areas
    index = polygon_index([areas[j] for j in order])
    labels = np.empty((2, edges.size), dtype=int)
    if probes is None:
        probes = [(q[0], inside[0]) for q, inside in _probes(g, edges, np.array([phi]))]
    for gi, own_def in enumerate((result.deformed1[i], result.deformed2[i])):
        gear = gi + 1
        q, in_other = probes[gi]
        lab = _ring_to_control(gear, np.maximum(edges.space, 0), z)
        # own spaces whose DC is deformed: their whole body is probed
        ring_def = np.zeros(z, dtype=bool)
        ks = np.nonzero(own_def)[0]
        ring_def[ks if gear == 1 else (-ks) % z] = True
        body_def = ring_def[np.maximum(edges.space, 0)] & (edges.space >= 0)
        cand = np.nonzero(edges.land | in_other | body_def)[0]
        qx, qy = q[cand, 0], q[cand, 1]
        # the last DC in ``order`` that holds each probe
        at = locate(index, q[cand])
        code = np.where(at >= 0, order[np.maximum(at, 0)], -1)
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


def _dc_areas(result, psi):
    """The DC outlines of :meth:`gearmodel.chambers.results.ChamberResult.dc_polygons` of
    gear 1 and then gear 2 at the pair phases ``psi`` (S, N) of ``S`` steps: per step a list,
    the deformed ones as polygons (made valid where their rings are not), the undeformed
    ones as the vertices of their placed sector (the same ring)."""
    g = result.geometry
    rows = np.empty((2,) + psi.shape, dtype=object)
    for w, which in enumerate((1, 2)):
        deformed = result.deformed_at(which, psi)
        und = np.nonzero(~deformed)
        ring = (g.gear1 if which == 1 else g.gear2)(psi[und], g.undeformed_coords())
        for j, (s, k) in enumerate(zip(*und)):
            rows[w, s, k] = ring[j]
        if deformed.any():
            polys = result.dc_polygons(which, psi[deformed])
            bad = ~shapely.is_valid(polys)
            if bad.any():
                polys[bad] = shapely.make_valid(polys[bad])
            rows[w][deformed] = polys
    return [list(rows[0, s]) + list(rows[1, s]) for s in range(psi.shape[0])]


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
    out = np.empty((len(steps), 2, edges.size), dtype=int)
    chunk = max(1, 32768 // max(edges.size, 1))            # probes placed a few steps at a time
    for s0 in range(0, len(steps), chunk):
        blk = steps[s0:s0 + chunk]
        phi = np.asarray(result.phi, dtype=float)[blk]
        pr = _probes(result.geometry, edges, phi)
        z = result.geometry.teeth
        areas = _dc_areas(result, phi[:, None] + (2.0 * np.pi * np.arange(z) / z)[None, :])
        for j, i in enumerate(blk):
            out[s0 + j] = _step_labels(result, edges, int(i),
                                       [(q[j], inside[j]) for q, inside in pr], areas[j])
    return out, edges


def label_sums(labels, values, size):
    """Sums of edge values over the edges of each control area, step by step.

    Parameters
    ----------
    labels : ndarray of int (n, E)
        Control index ``0 .. size - 1`` of every outline edge at each of ``n`` steps
        (:func:`edge_labels`).
    values : ndarray (K, E)
        ``K`` values per edge (any unit).
    size : int
        Number of control areas.

    Returns
    -------
    ndarray (n, size, K)
        The sums, each taken in the edges' order: the numbers of
        ``np.bincount(labels[i], weights=values[k], minlength=size)``.
    """
    return _label_sums(np.ascontiguousarray(labels, dtype=np.int64),
                       np.ascontiguousarray(values, dtype=float), int(size))


@njit(cache=True, error_model="numpy")
def _label_sums(labels, values, size):
    """:func:`label_sums` as a compiled loop."""
    n, e = labels.shape
    out = np.zeros((n, size, values.shape[0]))
    for i in range(n):
        for j in range(e):
            lab = labels[i, j]
            for k in range(values.shape[0]):
                out[i, lab, k] += values[k, j]
    return out
