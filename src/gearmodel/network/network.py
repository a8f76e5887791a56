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
    volume_floor: float = 0.0     # lower bound of the interpolated volumes [m^3]
    groups: dict = field(default_factory=dict)

    @property
    def n_nodes(self):
        return self.n_states + 2

    @property
    def o_slope(self):
        """Monotone (Fritsch-Carlson) node slopes of the orifice areas per step, (n, Co)."""
        if getattr(self, "_o_slope", None) is None or self._o_slope.shape != self.o_area.shape:
            self._o_slope = monotone_slopes(self.o_area)
        return self._o_slope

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
        # an emptied chamber (a CCHGP part whose sealing surface has left the face) keeps
        # the floor volume and is neither compressed nor expanded by interpolation overshoot
        empty = vol < self.volume_floor
        vol = np.where(empty, self.volume_floor, vol)
        rate = np.where(empty, 0.0, rate)
        a0, a1 = self.o_area[i0], self.o_area[i1]
        s0, s1 = self.o_slope[i0], self.o_slope[i1]
        area = ((2 * w3 - 3 * w2 + 1) * a0 + (w3 - 2 * w2 + w) * s0 + (-2 * w3 + 3 * w2) * a1
                + (w3 - w2) * s1)
        return (vol, rate, area, lerp(self.o_dh),
                lerp(self.g_cond), lerp(self.g_couette), lerp(self.relabel),
                self.relabel_port[np.where(w[:, 0] < 0.5, i0, i1)])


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

    def gap(self, name, up, dn, cond, couette):
        cond = np.broadcast_to(np.asarray(cond, dtype=float), (self.n,))
        cou = np.broadcast_to(np.asarray(couette, dtype=float), (self.n,))
        self.g.append((name, int(up), int(dn), np.maximum(cond, 0.0), cou))
        return len(self.g) - 1


def _rect_dh(area, width):
    """Hydraulic diameter of a rectangular slot of the given area and width (Eq 194)."""
    a = np.maximum(np.asarray(area, dtype=float), 0.0)
    return hydraulic_diameter(a, 2.0 * (a / width + width))
