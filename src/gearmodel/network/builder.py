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

import numpy as np

from gearmodel.errors import InputError
from gearmodel.network.leakage import _leakages
from gearmodel.network.network import Network, _Builder, relabel_flips, switch_cells
from gearmodel.network.openings import (
    cchgp_openings,
    groove_connections,
    involute_openings,
)
from gearmodel.network.settings import LeakageSettings, PortSettings

__all__ = ["build_network"]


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
    relabel_port = np.zeros((n, S), dtype=np.int16)
    node_switch = np.full((n, S), np.nan)
    for name in clusters:
        volume[:, dc[name]] = table.volumes[name] + dead
        rate[:, dc[name]] = table.rates[name]
        if name in table.relabel:
            relabel[:, dc[name]] = table.relabel[name]
            relabel_port[:, dc[name]] = np.where(table.relabel[name + "_side"] > 0, OUT, IN)
        if name + "_switch" in table.relabel:
            node_switch[:, dc[name]] = table.relabel[name + "_switch"]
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
    prev = np.roll(np.arange(z), 1)           # k - 1
    if cchgp:
        cchgp_openings(b, table, dc, clusters, OUT, IN, prev, vl_area)
    else:
        involute_openings(b, table, dc, OUT, IN, prev)
    if grooves:
        groove_connections(b, table, grooves, dc, OUT, IN)
    groups = b.groups
    drains = []
    if leakage.enabled:
        # the journal bearings drain to the inlet (tank) side outside the pump volumes, so
        # that the inlet port flow is the outlet flow plus the drained leakage
        _leakages(table, leakage, b, dc, clusters, SRC_IN, groups, drains)
    o_names = [c[0] for c in b.o]
    g_names = [c[0] for c in b.g]
    stack = (lambda rows, j: np.column_stack([r[j] for r in rows]) if rows else np.zeros((n, 0)))
    o_up = np.array([c[1] for c in b.o], dtype=int)
    o_dn = np.array([c[2] for c in b.o], dtype=int)
    o_area = stack(b.o, 3)
    o_switch = (switch_cells(o_area, node_switch, o_up, o_dn)
                if np.any(~np.isnan(node_switch)) else None)
    g_inertia = stack(b.g, 5)
    return Network(
        n_states=S, dc_slices={c: slice(int(dc[c][0]), int(dc[c][-1]) + 1) for c in clusters},
        phi=table.phi, volume=volume, rate=rate,
        o_up=o_up, o_dn=o_dn, o_area=o_area, o_dh=stack(b.o, 4), o_names=o_names,
        o_switch=o_switch,
        g_up=np.array([c[1] for c in b.g], dtype=int), g_dn=np.array([c[2] for c in b.g], dtype=int),
        g_cond=stack(b.g, 3), g_couette=stack(b.g, 4), g_names=g_names,
        g_inertia=g_inertia if np.any(g_inertia) else None, restriction=restriction, outlet_port=outlet_port, inlet_port=inlet_port,
        drains=np.array(drains, dtype=int), relabel=relabel, relabel_port=relabel_port,
        volume_floor=0.5 * dead, flip=relabel_flips(volume, dc) if cchgp else None,
        groups={k: np.array(v) for k, v in groups.items()})
