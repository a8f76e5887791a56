"""The lumped-parameter network of a gear pump: nodes and connections (Sections 5.4-5.5).

:func:`build_network` turns a :class:`gearmodel.chambers.table.GeometryTable` into arrays the
solver of :mod:`gearmodel.simulation.solver` evaluates in one vectorized call per right-hand side:

- state nodes: the inlet volume, the outlet volume, the delivery line (restriction-termination
  circuit only) and one node per displacement chamber (Figure 101: V1_k, V2_k; Figure 106:
  V1_k .. V4_k for the CCHGP);
- boundary nodes at fixed pressure: the inlet source and the delivery source (VT) or tank (RT);
- orifice connections (Eq 177 with Eqs 178-179 and the sonic limit of Eqs 187-190): the
  radial openings HV/LV and the meshing openings FG/CL of Tables 5 and 7, the relief grooves
  HG/LG (Eq 191), the CCHGP axial leakage VL and tip leakage RL (Table 8), and the ports;
- laminar gap connections (Eq 180): the tip leakage RL of involute pumps (Table 6, with the
  radial gap of Figure 109 and the helical tip area of Eqs 192-193), the lateral leakage LL and
  the journal-bearing drain DL.

Every connection carries a table over the angular grid (area and hydraulic diameter, or the
gap conductance ``h^3 b / (12 L)`` and the Couette flux per unit speed), interpolated at the
current shaft angle.

Conventions
-----------
A connection's flow is positive from its ``up`` node to its ``down`` node. Gap flows carry the
Couette term of the moving gear surface in the frame of the chambers, where the casing and the
bushings move backwards (from the leading to the trailing tooth space): Table 6 gives the
speeds (``r_a omega`` at the tip, the pitch-line speed on the lateral faces).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from gearmodel.errors import InputError
from gearmodel.hydraulics.openings import (
    hydraulic_diameter,
    radial_tip_gap,
    tip_helix_angle,
)

__all__ = ["LeakageSettings", "Network", "PortSettings", "build_network"]


@dataclass(frozen=True)
class LeakageSettings:
    """Leakage gaps (Tables 6 and 8) [m].

    Attributes
    ----------
    enabled : bool
        False removes RL, LL and DL (the FG/CL/VL openings stay: they are geometry).
    radial_clearance : float, optional
        Nominal tip clearance; default casing radius minus tip radius of the table.
    lateral_gap : float
        Lateral gap height on each side (Table 11, condition C2: 20 um).
    shaft_radius : float, optional
        Journal radius for the drain length ``r_r - r_shaft``; default ``0.6 r_r`` (not
        printed for the reference pumps).
    eccentricity1, eccentricity2 : tuple of float
        Displacement ``(dx, dy)`` [m] of gear 1 / gear 2 in the casing (Figure 109; negative
        ``dy`` is towards the inlet).
    journal_drain : bool
        Include DL.
    couette : bool
        Include the moving-wall (Couette) term of RL and LL.
    """

    enabled: bool = True
    radial_clearance: float | None = None
    lateral_gap: float = 20e-6
    shaft_radius: float | None = None
    eccentricity1: tuple = (0.0, 0.0)
    eccentricity2: tuple = (0.0, 0.0)
    journal_drain: bool = True
    couette: bool = True

    def __post_init__(self):
        if self.radial_clearance is not None and not self.radial_clearance > 0.0:
            raise InputError(f"leakage.radial_clearance = {self.radial_clearance}: allowed > 0 m")
        if not self.lateral_gap >= 0.0:
            raise InputError(f"leakage.lateral_gap = {self.lateral_gap}: allowed >= 0 m")
        if self.shaft_radius is not None and not self.shaft_radius > 0.0:
            raise InputError(f"leakage.shaft_radius = {self.shaft_radius}: allowed > 0 m")


@dataclass(frozen=True)
class PortSettings:
    """Port and circuit volumes [m^3] and areas [m^2]; ``None`` picks a default from the table.

    Defaults: port volumes of twice the displacement each; port orifice areas of one radial
    tooth-space opening (``(r_a - r_r) H``) times four; delivery line of ten displacements.
    """

    inlet_volume: float | None = None
    outlet_volume: float | None = None
    inlet_area: float | None = None
    outlet_area: float | None = None
    line_volume: float | None = None

    def resolved(self, table):
        disp = table.displacement
        area = 4.0 * (table.outer_radius - table.root_radius) * table.width
        vals = dict(inlet_volume=self.inlet_volume or 2.0 * disp,
                    outlet_volume=self.outlet_volume or 2.0 * disp,
                    inlet_area=self.inlet_area or area, outlet_area=self.outlet_area or area,
                    line_volume=self.line_volume or 10.0 * disp)
        for k, v in vals.items():
            if not v > 0.0:
                raise InputError(f"ports.{k} = {v}: allowed > 0")
        return vals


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

    def at(self, phi):
        """The angle tables at shaft angles ``phi`` (array (m,)).

        Volumes are cubic Hermite interpolants of the grid values with the grid rates as
        slopes, and the rate returned is the derivative of that interpolant, so that
        ``dV/dt = omega dV/dphi`` holds exactly along the solution (the pressure equation then
        conserves mass). Everything else is interpolated linearly.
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
        return (vol, rate, lerp(self.o_area), lerp(self.o_dh),
                lerp(self.g_cond), lerp(self.g_couette), lerp(self.relabel),
                self.relabel_port[np.where(w[:, 0] < 0.5, i0, i1)])


class _Builder:
    def __init__(self, n):
        self.n = n
        self.o, self.g = [], []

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


def _tip_angles(table):
    """Tip centre angles (n, N) of the tooth between spaces k and k+1: gear 1 from +x at
    its centre, gear 2 from +x at its centre (for the eccentric gap)."""
    z = table.teeth
    psi = table.phi[:, None] + 2.0 * np.pi * np.arange(z)[None, :] / z
    th1 = -psi - np.pi / z
    phase = table.inputs.get("gear2_phase_rad", 0.0)
    th2 = np.pi - (-(psi + phase) - np.pi / z)
    return th1, th2


def build_network(table, circuit="VT", leakage=None, ports=None, grooves=None,
                  vl_area=None, dead_volume_fraction=1e-4):
    """Network of the pump of ``table`` in the VT or RT circuit (Figure 44).

    Parameters
    ----------
    table : GeometryTable
    circuit : {"VT", "RT"}
        Volume termination: the outlet volume discharges through the outlet port into a
        constant-pressure source. Restriction termination: through the port into the delivery
        line volume and from there through the restriction into the tank.
    leakage : LeakageSettings, optional
    ports : PortSettings, optional
    grooves : dict of ndarray (n, N), optional
        Relief-groove openings [m^2] ``HG1, LG1, HG2, LG2`` (Eq 191) and, with a backflow
        groove, ``HS1, HS2`` (Table 6).
    vl_area : float or tuple, optional
        CCHGP axial leakage areas ``(VL1, VL2)`` [m^2] overriding the table's minimum-area
        values (Section 5.5: a centre distance above the pitch one opens them).
    dead_volume_fraction : float
        Dead volume added to every DC as a fraction of the largest DC volume, so that the
        CCHGP chambers that vanish at their sealing surfaces keep a finite capacitance.
    """
    leakage = leakage or LeakageSettings()
    pr = (ports or PortSettings()).resolved(table)
    circuit = str(circuit).upper()
    if circuit not in ("VT", "RT"):
        raise InputError(f"circuit = {circuit!r}: allowed 'VT' or 'RT'")
    n, z = table.n_steps, table.teeth
    cchgp = table.family == "cchgp"
    clusters = ["V1", "V2", "V3", "V4"] if cchgp else ["V1", "V2"]
    first = 3
    dc = {}
    for j, name in enumerate(clusters):
        dc[name] = np.arange(first + j * z, first + (j + 1) * z)
    S = first + len(clusters) * z
    IN, OUT, LINE, SRC_IN, SRC_OUT = 0, 1, 2, S, S + 1
    vmax = max(float(v.max()) for v in table.volumes.values())
    dead = dead_volume_fraction * vmax
    volume = np.zeros((n, S))
    rate = np.zeros((n, S))
    volume[:, IN] = pr["inlet_volume"] + table.fixed_in + table.var_in
    volume[:, OUT] = pr["outlet_volume"] + table.fixed_out + table.var_out
    rate[:, IN], rate[:, OUT] = table.dvar_in, table.dvar_out
    volume[:, LINE] = pr["line_volume"]
    relabel = np.zeros((n, S))
    relabel_port = np.zeros((n, S), dtype=np.int8)
    for name in clusters:
        volume[:, dc[name]] = table.volumes[name] + dead
        rate[:, dc[name]] = table.rates[name]
        if name in table.relabel:
            relabel[:, dc[name]] = table.relabel[name]
            relabel_port[:, dc[name]] = np.where(table.relabel[name + "_side"] > 0, OUT, IN)
    H = table.width
    b = _Builder(n)
    # ports and circuit
    port_dh = float(np.sqrt(4.0 * pr["inlet_area"] / np.pi))
    inlet_port = b.orifice("inlet_port", SRC_IN, IN, pr["inlet_area"], port_dh)
    out_dh = float(np.sqrt(4.0 * pr["outlet_area"] / np.pi))
    restriction = None
    if circuit == "VT":
        outlet_port = b.orifice("outlet_port", OUT, SRC_OUT, pr["outlet_area"], out_dh)
    else:
        outlet_port = b.orifice("outlet_port", OUT, LINE, pr["outlet_area"], out_dh)
        restriction = b.orifice("restriction", LINE, SRC_OUT, 1e-6, 1e-3)   # sized later
    groups = {}

    def add(group, name, up, dn, area, width, dh=None):
        idx = b.orifice(name, up, dn, area, _rect_dh(area, width) if dh is None else dh)
        groups.setdefault(group, []).append(idx)

    o = table.openings
    prev = np.roll(np.arange(z), 1)           # k - 1
    if not cchgp:
        hyd = table.hydraulic

        def dh(key, k):
            # Eqs 194-198 where the table has them (involute), else a rectangular slot
            return hyd[key][:, k] if key in hyd else None

        for k in range(z):
            d1, d2 = dc["V1"][k], dc["V2"][k]
            add("HV", f"HV1_{k}", d1, OUT, o["HV1"][:, k], H, dh("HV1", k))
            add("LV", f"LV1_{k}", d1, IN, o["LV1"][:, k], H, dh("LV1", k))
            add("HV", f"HV2_{k}", d2, OUT, o["HV2"][:, k], H, dh("HV2", k))
            add("LV", f"LV2_{k}", d2, IN, o["LV2"][:, k], H, dh("LV2", k))
            add("FG", f"FG_{k}", d1, d2, o["FG"][:, k], H, dh("FG", k))
            add("CL", f"CL_{k}", d1, dc["V2"][prev[k]], o["CL"][:, k], H, dh("CL", k))
    else:
        f = table.flags
        for k in range(z):
            v1, v2, v3, v4 = (dc[c][k] for c in clusters)
            v2p, v4p = dc["V2"][prev[k]], dc["V4"][prev[k]]
            for j, v in zip((1, 2, 3, 4), (v1, v2, v3, v4)):
                add("HV", f"HV{j}_{k}", v, OUT, o[f"HV{j}"][:, k], H)
                add("LV", f"LV{j}_{k}", v, IN, o[f"LV{j}"][:, k], H)
            add("FG", f"FG1_{k}", v1, v2, o["FG1"][:, k], H)
            add("FG", f"FG2_{k}", v3, v4, o["FG2"][:, k], H)
            up = f["FG3_drive_upper"][:, k].astype(float)
            add("FG", f"FG3a_{k}", v1, v4, o["FG3"][:, k] * up, H)
            add("FG", f"FG3b_{k}", v3, v2, o["FG3"][:, k] * (1.0 - up), H)
            add("CL", f"CL1_{k}", v1, v2p, o["CL1"][:, k], H)
            add("CL", f"CL2_{k}", v3, v4p, o["CL2"][:, k], H)
            up = f["CL3_drive_upper"][:, k].astype(float)
            add("CL", f"CL3a_{k}", v1, v4p, o["CL3"][:, k] * up, H)
            add("CL", f"CL3b_{k}", v3, v2p, o["CL3"][:, k] * (1.0 - up), H)
        # a space with no sealing surface in the face is one chamber, booked as its upper DC
        # before the sealing surface arrives and as its lower DC after it has left; where the
        # booking moves the whole space from one node to the other (half a turn from the
        # engagement, inside the casing) the two nodes are joined by a port-size opening for
        # the two steps either side, so the fluid moves with its volume
        big = (table.outer_radius - table.root_radius) * H
        for key, (a_name, c_name) in (("up1", ("V1", "V3")), ("up2", ("V2", "V4"))):
            up_ = table.fractions[key]
            switch = np.abs(np.roll(up_, -1, axis=0) - up_) > 0.5
            near = np.zeros_like(switch)
            for sh in (-1, 0, 1, 2):
                near |= np.roll(switch, sh, axis=0)
            for k in range(z):
                if near[:, k].any():
                    add("BK", f"BK{a_name}{c_name}_{k}", dc[a_name][k], dc[c_name][k],
                        big * near[:, k], H, np.sqrt(big) * near[:, k])
        vl = (table.vl["VL1"], table.vl["VL2"]) if vl_area is None else (
            np.broadcast_to(np.atleast_1d(vl_area)[0], (z,)),
            np.broadcast_to(np.atleast_1d(vl_area)[-1], (z,)))
        for k in range(z):
            for j, (a, c) in enumerate(((dc["V1"][k], dc["V3"][k]), (dc["V2"][k], dc["V4"][k]))):
                area = float(vl[j][k])
                add("VL", f"VL{j + 1}_{k}", a, c, area, max(np.sqrt(area), 1e-9))
    if grooves:
        # HS (Table 6): a backflow groove joins space k and space k + 1 of one gear, opening
        # ``gearmodel.grooves.openings.backflow_openings`` [m^2], as a modified orifice
        nxt = np.roll(np.arange(z), -1)
        for hs, name in (("HS1", "V1"), ("HS2", "V2")):
            if hs in grooves and np.any(grooves[hs]):
                for k in range(z):
                    add("HS", f"{hs}_{k}", dc[name][nxt[k]], dc[name][k], grooves[hs][:, k],
                        table.outer_radius - table.root_radius)
        for k in range(z):
            for g, node, tgt in (("HG1", dc["V1"][k], OUT), ("LG1", dc["V1"][k], IN),
                                 ("HG2", dc["V2"][k], OUT), ("LG2", dc["V2"][k], IN)):
                if g in grooves:
                    area = grooves[g][:, k]
                    # a groove opening is a shallow slot: D_h from its area and the space
                    # width scale (the radial tooth depth)
                    add("HG" if g[0] == "H" else "LG", f"{g}_{k}", node, tgt, area,
                        table.outer_radius - table.root_radius)
    drains = []
    if leakage.enabled:
        # the journal bearings drain to the inlet (tank) side outside the pump volumes, so
        # that the inlet port flow is the outlet flow plus the drained leakage
        _leakages(table, leakage, b, dc, clusters, SRC_IN, groups, drains)
    o_names = [c[0] for c in b.o]
    g_names = [c[0] for c in b.g]
    stack = (lambda rows, j: np.column_stack([r[j] for r in rows]) if rows else np.zeros((n, 0)))
    return Network(
        n_states=S, dc_slices={c: slice(int(dc[c][0]), int(dc[c][-1]) + 1) for c in clusters},
        phi=table.phi, volume=volume, rate=rate,
        o_up=np.array([c[1] for c in b.o], dtype=int), o_dn=np.array([c[2] for c in b.o], dtype=int),
        o_area=stack(b.o, 3), o_dh=stack(b.o, 4), o_names=o_names,
        g_up=np.array([c[1] for c in b.g], dtype=int), g_dn=np.array([c[2] for c in b.g], dtype=int),
        g_cond=stack(b.g, 3), g_couette=stack(b.g, 4), g_names=g_names,
        restriction=restriction, outlet_port=outlet_port, inlet_port=inlet_port,
        drains=np.array(drains, dtype=int), relabel=relabel, relabel_port=relabel_port,
        volume_floor=0.5 * dead,
        groups={k: np.array(v) for k, v in groups.items()})


def _pairs(up_a, up_b):
    """Face fractions joining two spaces with upper-face fractions ``up_a``, ``up_b``:
    (upper-upper, lower-lower, upper a - lower b, lower a - upper b)."""
    uu = np.minimum(up_a, up_b)
    ll = np.minimum(1.0 - up_a, 1.0 - up_b)
    return uu, ll, np.maximum(up_a - up_b, 0.0), np.maximum(up_b - up_a, 0.0)


def _leakages(table, s, b, dc, clusters, IN, groups, drains):
    """RL, LL and DL of Tables 6 and 8.

    For the CCHGP every leakage of a tooth space is shared by its upper and lower DC in the
    proportion of the face above and below its sealing surface (``table.fractions``); a
    connection between neighbouring spaces joins upper to upper, lower to lower and, between
    the two sealing positions, the upper DC of one to the lower DC of the other.
    """
    z, H = table.teeth, table.width
    ra, rr, a = table.outer_radius, table.root_radius, table.center_distance
    nominal = s.radial_clearance if s.radial_clearance is not None else table.casing_radius - ra
    rc = ra + nominal
    th1, th2 = _tip_angles(table)
    h1 = radial_tip_gap(th1, rc, ra, *s.eccentricity1)
    h2 = radial_tip_gap(th2, rc, ra, *s.eccentricity2)
    cr_helix = table.rotation * z / (2.0 * np.pi)
    beta_a = float(tip_helix_angle(ra, z, cr_helix, H)) if cr_helix else 0.0
    cos_b = np.cos(beta_a)
    tip_len = 2.0 * ra * table.tip_half_angle * cos_b      # normal tip-land width [m]
    nxt = np.roll(np.arange(z), -1)                         # k + 1
    u_tip, u_pitch = ra, 0.5 * a                            # speeds per rad/s
    cou = 1.0 if s.couette else 0.0
    thick = table.tooth_thickness_pitch
    shaft = s.shaft_radius if s.shaft_radius is not None else 0.6 * rr
    if not shaft < rr:
        raise InputError(f"leakage.shaft_radius = {shaft}: allowed < root radius {rr}")
    hl = s.lateral_gap
    cchgp = table.family == "cchgp"
    n = table.n_steps
    if cchgp:
        gears = (("V1", "V3", h1, table.tip1, table.fractions["up1"]),
                 ("V2", "V4", h2, table.tip2, table.fractions["up2"]))
    else:
        ones = np.ones((n, z))
        gears = (("V1", None, h1, table.tip1, ones), ("V2", None, h2, table.tip2, ones))

    for upper, lower, h, tip, up in gears:
        for k in range(z):
            kn = nxt[k]
            # (lead node, trail node, face fraction) for every upper/lower combination
            if lower is None:
                combos = [(dc[upper][kn], dc[upper][k], np.ones(n))]
            else:
                uu, ll, un_lk, ln_uk = _pairs(up[:, kn], up[:, k])
                combos = [(dc[upper][kn], dc[upper][k], uu), (dc[lower][kn], dc[lower][k], ll),
                          (dc[upper][kn], dc[lower][k], un_lk),
                          (dc[lower][kn], dc[upper][k], ln_uk)]
            for j, (lead, trail, frac) in enumerate(combos):
                width = H * tip[:, k] * frac / cos_b
                tag = f"{k}" if lower is None else f"{k}_{j}"
                if tip_len > 1e-9 and not cchgp:
                    cond = h[:, k] ** 3 * width / (12.0 * tip_len)
                    b.gap(f"RL_{upper}_{tag}", lead, trail, cond,
                          cou * u_tip * h[:, k] * width / 2.0)
                else:
                    # rounded tip (CCHGP, Table 8: modified orifice over the tip gap)
                    idx = b.orifice(f"RL_{upper}_{tag}", lead, trail, h[:, k] * width,
                                    2.0 * h[:, k])
                    groups.setdefault("RL", []).append(idx)
            if hl <= 0.0:
                continue
            # the DC that owns the top / bottom section of a space (weights over the grid)
            faces = []
            for kk in (kn, k):
                if lower is None:
                    faces.append({"top": [(dc[upper][kk], 1.0)], "bot": [(dc[upper][kk], 1.0)]})
                else:
                    top_up = (up[:, kk] > 0.0).astype(float)
                    bot_lo = (up[:, kk] < 1.0).astype(float)
                    faces.append({"top": [(dc[upper][kk], top_up), (dc[lower][kk], 1.0 - top_up)],
                                  "bot": [(dc[lower][kk], bot_lo), (dc[upper][kk], 1.0 - bot_lo)]})
            for face in ("top", "bot"):
                # LL: one lateral face over the tooth, b = r_a - r_r, L = tooth thickness on
                # the pitch circle, wall speed the pitch-line speed (Table 6)
                for lead, wl in faces[0][face]:
                    for trail, wt in faces[1][face]:
                        w = np.broadcast_to(wl * wt, (n,))
                        if not np.any(w):
                            continue
                        bl = (ra - rr) * w
                        b.gap(f"LL_{face}_{lead}_{trail}", lead, trail,
                              hl ** 3 * bl / (12.0 * thick), cou * u_pitch * hl * bl / 2.0)
                if s.journal_drain:
                    # DL: the face of the space to the journal bearing at inlet pressure,
                    # b = tooth thickness on the pitch circle, L = r_r - r_shaft (Table 6)
                    for node, w in faces[1][face]:
                        w = np.broadcast_to(w, (n,))
                        if np.any(w):
                            drains.append(b.gap(f"DL_{face}_{node}", node, IN,
                                                hl ** 3 * thick * w / (12.0 * (rr - shaft)), 0.0))
