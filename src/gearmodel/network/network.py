"""The network of nodes and connections (Sections 5.4-5.5): the state and boundary nodes with
their volumes, the orifice and gap connections with their areas and conductances per step,
interpolated in the phase, and the builder that collects them."""


from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from gearmodel.hydraulics.openings import (
    hydraulic_diameter,
)


@dataclass
class Network:
    """Nodes, connections and their angle tables (see the module docstring).

    Node indices: ``0`` inlet volume, ``1`` outlet volume, ``2`` delivery line (RT only), then
    the DCs; boundary nodes follow the states (``n_states`` inlet source, ``n_states + 1``
    delivery source or tank).
    """

    n_states: int
    dc_slices: dict
    phi: np.ndarray
    volume: np.ndarray            # (n, S) [m^3]
    rate: np.ndarray              # (n, S) dV/dphi [m^3/rad]
    o_up: np.ndarray
    o_dn: np.ndarray
    o_area: np.ndarray            # (n, Co) [m^2]
    o_dh: np.ndarray              # (n, Co) [m]
    o_names: list
    g_up: np.ndarray
    g_dn: np.ndarray
    g_cond: np.ndarray            # (n, Cg) h^3 b / (12 L) [m^4]
    g_couette: np.ndarray         # (n, Cg) h b r / 2 per rad/s [m^3]
    g_names: list
    restriction: int | None       # index of the RT restriction in the orifices
    outlet_port: int
    inlet_port: int
    drains: np.ndarray            # gap indices of DL (journal drain to the inlet source)
    relabel: np.ndarray = None    # (n, S) Rule 2 switch part of ``rate`` [m^3/rad]
    relabel_port: np.ndarray = None  # (n, S) node (inlet 0 / outlet 1) the switch trades with
    #: (n, S) CCHGP relabel of a whole space between its lower and upper DC in the cell that
    #: starts at the node (:func:`relabel_flips`): the receiving DC holds the donor's node
    #: index, the donor -2, every other entry -1
    flip: np.ndarray = None
    volume_floor: float = 0.0     # lower bound of the interpolated volumes [m^3]
    #: (n, Co) fraction of the cell at which an orifice of a spur DC jumps with the DC's
    #: Rule 2 switch (:func:`switch_cells`), NaN elsewhere
    o_switch: np.ndarray = None
    groups: dict = field(default_factory=dict)
    #: (n, Cg) inertia factor ``X`` [m^2] of the short tip channels' entrance and exit losses
    #: (:func:`gearmodel.hydraulics.gap.conductance_flow`), 0 for the laminar gaps
    g_inertia: np.ndarray = None

    @property
    def n_nodes(self):
        return self.n_states + 2

    @property
    def o_slope(self):
        """Monotone (Fritsch-Carlson) node slopes of the orifice areas per step, (n, Co)."""
        if getattr(self, "_o_slope", None) is None or self._o_slope.shape != self.o_area.shape:
            self._o_slope = monotone_slopes(self.o_area)
        return self._o_slope

    @property
    def o_ramps(self):
        """Onset and closing cells of the orifice areas, (n, Co) each: the fraction of the
        cell at which an opening that is closed at one end of the cell starts or ends, and
        the power of its law (:func:`opening_ramps`), NaN elsewhere."""
        if getattr(self, "_o_ramps", None) is None or self._o_ramps[0].shape != self.o_area.shape:
            self._o_ramps = opening_ramps(self.o_area)
        return self._o_ramps

    def at(self, phi):
        """The angle tables at shaft angles ``phi`` (array (m,)).

        Volumes are cubic Hermite interpolants of the grid values with the grid rates as
        slopes, and the rate returned is the derivative of that interpolant, so that
        ``dV/dt = omega dV/dphi`` holds exactly along the solution (the pressure equation then
        conserves mass). Orifice areas are monotone cubic Hermite interpolants
        (:func:`monotone_slopes`); everything else is interpolated linearly.
        """
        n = len(self.phi)
        h = 2.0 * np.pi / n
        x = np.mod(np.asarray(phi, dtype=float), 2.0 * np.pi) * (n / (2.0 * np.pi))
        i0 = np.floor(x).astype(int) % n
        i1 = (i0 + 1) % n
        w = (x - np.floor(x))[:, None]

        def lerp(t):
            return t[i0] * (1.0 - w) + t[i1] * w

        w2, w3 = w * w, w * w * w
        v0, v1 = self.volume[i0], self.volume[i1]
        d0, d1 = self.rate[i0] * h, self.rate[i1] * h
        vol = ((2 * w3 - 3 * w2 + 1) * v0 + (w3 - 2 * w2 + w) * d0 + (-2 * w3 + 3 * w2) * v1
               + (w3 - w2) * d1)
        rate = ((6 * w2 - 6 * w) * v0 + (3 * w2 - 4 * w + 1) * d0 + (-6 * w2 + 6 * w) * v1
                + (3 * w2 - 2 * w) * d1) / h
        flip = None
        if self.flip is not None:
            fl = self.flip[i0]
            flip = fl != -1
            if np.any(flip):
                # a whole space changes label inside the cell: both DCs follow the chord, and
                # the receiver takes the donor's fluid with the volume (a relabelling, no flow)
                chord = (v1 - v0) / h
                vol = np.where(flip, lerp(self.volume), vol)
                rate = np.where(flip, chord, rate)
            else:
                flip = None
        # an emptied chamber (a CCHGP part whose sealing surface has left the face) keeps
        # the floor volume and is neither compressed nor expanded by interpolation overshoot
        empty = vol < self.volume_floor
        vol = np.where(empty, self.volume_floor, vol)
        rate = np.where(empty, 0.0, rate)
        a0, a1 = self.o_area[i0], self.o_area[i1]
        s0, s1 = self.o_slope[i0], self.o_slope[i1]
        area = ((2 * w3 - 3 * w2 + 1) * a0 + (w3 - 2 * w2 + w) * s0 + (-2 * w3 + 3 * w2) * a1
                + (w3 - w2) * s1)
        on, off, p_on, p_off = self.o_ramps
        x_on, x_off = on[i0], off[i0]
        ramp_on = ~np.isnan(x_on)
        ramp_off = ~np.isnan(x_off)
        if np.any(ramp_on) or np.any(ramp_off):
            with np.errstate(invalid="ignore", divide="ignore"):
                up = a1 * np.clip((w - x_on) / (1.0 - x_on), 0.0, 1.0) ** p_on[i0]
                down = a0 * np.clip((x_off - w) / x_off, 0.0, 1.0) ** p_off[i0]
            area = np.where(ramp_on, up, np.where(ramp_off, down, area))
        dh = lerp(self.o_dh)
        if self.o_switch is not None:
            # a jump at the Rule 2 switch: each side continues its own neighbouring cell
            ws = self.o_switch[i0]
            jump = ~np.isnan(ws)
            if np.any(jump):
                am, a2 = self.o_area[(i0 - 1) % n], self.o_area[(i1 + 1) % n]
                left = np.maximum(a0 + (a0 - am) * w, 0.0)
                right = np.maximum(a1 - (a2 - a1) * (1.0 - w), 0.0)
                before = w < ws
                area = np.where(jump, np.where(before, left, right), area)
                dh = np.where(jump, np.where(before, self.o_dh[i0], self.o_dh[i1]), dh)
        R = lerp(self.relabel)
        Rport = self.relabel_port[np.where(w[:, 0] < 0.5, i0, i1)]
        if flip is not None:
            recv = fl >= 0
            R = np.where(recv, rate, R)
            Rport = np.where(recv, fl, Rport)
        X = lerp(self.g_inertia) if self.g_inertia is not None else None
        return (vol, rate, area, dh, lerp(self.g_cond), lerp(self.g_couette), R, Rport, X)


def relabel_flips(volume, clusters, tol=1e-6):
    """Cells where a CCHGP space moves whole from one DC to its partner, (n, S) int.

    A space with no sealing surface is booked as its upper DC before its sealing phase and as
    its lower DC after it (:func:`gearmodel.chambers.cchgp.helical_volumes`), so half a
    revolution from the mesh, in the casing, its whole volume changes DC inside one grid cell
    while nothing moves. Interpolated, that cell would squeeze the donor to its dead volume
    and expand the receiver from it with the fluid left behind (Ref 3: 69 % of the inlet mass
    lost per revolution without leakage). The receiving DC's entry is the donor's node index,
    the donor's -2, every other -1.

    Parameters
    ----------
    volume : ndarray (n, S)
        Node volumes on the grid [m^3].
    clusters : dict
        ``{"V1": nodes, ..., "V4": nodes}`` (index arrays per gear tooth space).
    tol : float
        Relative mismatch of the two jumps (of the largest volume) still taken as one move.
    """
    n, S = volume.shape
    flip = np.full((n, S), -1, dtype=np.int16)
    vmax = float(np.max(volume[:, 3:])) if S > 3 else 0.0
    dv = np.roll(volume, -1, axis=0) - volume             # change over the cell i -> i + 1
    for upper, lower in (("V1", "V3"), ("V2", "V4")):
        if upper not in clusters or lower not in clusters:
            continue
        for a, b in zip(clusters[upper], clusters[lower]):
            da, db = dv[:, a], dv[:, b]
            move = (np.abs(da) > 0.5 * vmax) & (np.abs(da + db) <= tol * vmax)
            for i in np.nonzero(move)[0]:
                recv, donor = (a, b) if da[i] > 0 else (b, a)
                flip[i, recv], flip[i, donor] = donor, -2
    return flip


def switch_cells(area, node_switch, up, dn):
    """The cells in which an orifice jumps with a DC's Rule 2 switch, (n, Co).

    Parameters
    ----------
    area : ndarray (n, Co)
        Orifice areas on the grid.
    node_switch : ndarray (n, S)
        Per state node, the fraction of the cell at which it switches shape
        (:func:`gearmodel.chambers.table.switch_fractions`), NaN elsewhere.
    up, dn : ndarray (Co,)
        End nodes of the orifices (boundary nodes ``>= S`` never switch).

    Returns
    -------
    ndarray (n, Co)
        The switch fraction of an end node of the orifice (or, where neither end switches,
        of any DC switching in the cell) where the area's change over the cell exceeds twice
        that over each neighbouring cell (a jump, not the smooth change that a cubic
        interpolant follows), NaN elsewhere.
    """
    a = np.asarray(area, dtype=float)
    S = node_switch.shape[1]
    pad = np.concatenate([node_switch, np.full((len(a), 2), np.nan)], axis=1)
    su, sd = pad[:, np.minimum(up, S + 1)], pad[:, np.minimum(dn, S + 1)]
    ws = np.where(np.isnan(su), sd, su)
    # an orifice also jumps when a neighbour of its DC switches (the DC2 of a pair when its
    # DC1 does: they share the var_out boundary): any switch in the cell
    anyw = np.min(np.where(np.isnan(node_switch), np.inf, node_switch), axis=1)
    anyw = np.where(np.isfinite(anyw), anyw, np.nan)[:, None]
    ws = np.where(np.isnan(ws), anyw, ws)
    step = np.abs(np.roll(a, -1, axis=0) - a)
    before = np.abs(a - np.roll(a, 1, axis=0))
    after = np.abs(np.roll(a, -2, axis=0) - np.roll(a, -1, axis=0))
    jump = step > 2.0 * np.maximum(before, after)
    return np.where(jump, ws, np.nan)


def _power_onset(f1, f2, f3):
    """Fit ``f = c (x - x0)^a`` to three consecutive open node values ``f1 < f2 < f3`` (one
    cell apart) of an opening that is closed one cell before ``f1``: ``(u, a)`` with ``u``
    the distance [cells] of the ``f1`` node from the onset, in ``(0, 1]``, and ``a`` the
    power. NaN where the values do not grow or the fit leaves ``a`` in ``[0.5, 3]``.

    ``ln(f2/f1) = a ln((u+1)/u)`` and ``ln(f3/f2) = a ln((u+2)/(u+1))``; ``u`` is bisected
    on ``ln(f3/f2) ln((u+1)/u) - ln(f2/f1) ln((u+2)/(u+1))`` (positive as ``u -> 0``; an
    onset at the closed node itself, ``u = 1``, where it is not negative at 1).
    """
    ok = (f1 > 0.0) & (f2 > f1) & (f3 > f2)
    with np.errstate(divide="ignore", invalid="ignore"):
        L1, L2 = np.log(f2 / f1), np.log(f3 / f2)

        def g(u):
            return L2 * np.log((u + 1.0) / u) - L1 * np.log((u + 2.0) / (u + 1.0))

        lo, hi = np.full(np.shape(f1), 1e-6), np.ones(np.shape(f1))
        at_node = g(hi) >= 0.0
        for _ in range(50):
            mid = 0.5 * (lo + hi)
            pos = g(mid) > 0.0
            lo, hi = np.where(pos, mid, lo), np.where(pos, hi, mid)
        u = np.where(at_node, 1.0, 0.5 * (lo + hi))
        a = L1 / np.log((u + 1.0) / u)
    good = ok & np.isfinite(a) & (a >= 0.5) & (a <= 3.0)
    return np.where(good, u, np.nan), np.where(good, a, np.nan)


def opening_ramps(f):
    """Where and how each orifice of ``f`` (n, C; periodic uniform grid) opens or closes
    inside a cell: ``(on, off, p_on, p_off)``, each (n, C), NaN for other cells.

    A cell whose start node is closed (0) and whose next three nodes grow opens at the
    fraction ``x0`` of the cell with the power law ``f1 ((x - x0) / (1 - x0))^a`` fitted to
    those three nodes (:func:`_power_onset`); a cell that closes mirrors it with the three
    open nodes before it. The monotone cubic of the open cells (:func:`monotone_slopes`) has
    zero slope at the closed node and opens across the whole cell, which suits an opening
    that starts like ``(phi - phi0)^2`` at the node (a space's corner entering a groove) but
    not one that starts with a kink between the nodes: Ref 2 spur's outlet opening of the
    meshing space starts linearly (10 mm^2/deg) 0.25 of a 726-step cell before the next
    node, and the backflow through it depends on where the kink lies. Cells whose nodes do
    not fit a power between 0.5 and 3 keep the cubic.
    """
    f = np.asarray(f, dtype=float)
    def r(k):                                     # the values at node i + k
        return np.roll(f, -k, axis=0)

    start = (f == 0.0) & (r(1) > 0.0)
    end = (f > 0.0) & (r(1) == 0.0)
    out = [np.full(f.shape, np.nan) for _ in range(4)]
    # the fit only in the onset and closing cells (a few per column)
    u, a = _power_onset(r(1)[start], r(2)[start], r(3)[start])
    out[0][start], out[2][start] = 1.0 - u, a
    u, a = _power_onset(f[end], r(-1)[end], r(-2)[end])
    out[1][end], out[3][end] = u, a
    return tuple(out)


def monotone_slopes(f):
    """Node slopes (per grid step) of the periodic monotone cubic Hermite interpolant of the
    columns of ``f`` (n, C) on a uniform grid (Fritsch-Carlson, the PCHIP rule).

    The orifice areas are interpolated with it instead of linearly: an opening that starts
    like ``(phi - phi_0)^2`` (a space's corner entering a groove) was over-opened by the
    chord, 4.8 times the area a quarter step after the onset on the 726-step grid of Ref 2
    spur (0.0186 against 0.0039 mm^2 of the 2904-step curve), which started the outlet
    backflow early and made the flow dip 1.1 L/min shallower than at 1452 steps. The slope
    is zero at a node where the chords change sign or one of them is zero, so the
    interpolant stays between the node values (no negative area, and a closed orifice stays
    closed across a cell whose ends are zero) and follows monotone runs.
    """
    f = np.asarray(f, dtype=float)
    d_prev = f - np.roll(f, 1, axis=0)            # chord into the node
    d_next = np.roll(f, -1, axis=0) - f           # chord out of it
    same = d_prev * d_next > 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        hm = 2.0 * d_prev * d_next / (d_prev + d_next)
    return np.where(same, hm, 0.0)


class _Builder:
    def __init__(self, n):
        self.n = n
        self.o, self.g = [], []
        self.groups = {}

    def add(self, group, name, up, dn, area, width, dh=None):
        """An orifice of a connection family ``group``; ``dh`` default: a rectangular slot of
        the area over ``width`` (Eq 194)."""
        idx = self.orifice(name, up, dn, area, _rect_dh(area, width) if dh is None else dh)
        self.groups.setdefault(group, []).append(idx)
        return idx

    def orifice(self, name, up, dn, area, dh):
        area = np.broadcast_to(np.asarray(area, dtype=float), (self.n,))
        dh = np.broadcast_to(np.asarray(dh, dtype=float), (self.n,))
        self.o.append((name, int(up), int(dn), np.maximum(area, 0.0), np.maximum(dh, 0.0)))
        return len(self.o) - 1

    def gap(self, name, up, dn, cond, couette, inertia=0.0):
        cond = np.broadcast_to(np.asarray(cond, dtype=float), (self.n,))
        cou = np.broadcast_to(np.asarray(couette, dtype=float), (self.n,))
        x = np.broadcast_to(np.asarray(inertia, dtype=float), (self.n,))
        self.g.append((name, int(up), int(dn), np.maximum(cond, 0.0), cou, np.maximum(x, 0.0)))
        return len(self.g) - 1


def _rect_dh(area, width):
    """Hydraulic diameter of a rectangular slot of the given area and width (Eq 194)."""
    a = np.maximum(np.asarray(area, dtype=float), 0.0)
    return hydraulic_diameter(a, 2.0 * (a / width + width))
