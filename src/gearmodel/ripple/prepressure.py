"""Pre-pressurization of the tooth spaces on the sealed casing arc by leakage (Section 7.3.2,
configurations C3 and C4).

With tip and lateral clearances the spaces carried from the suction to the delivery are
pressurized along the casing arc by the leakage from their leading neighbours (the "slow
staircase" of a concentric tip gap), so a space reaches the delivery at ``p_on`` above the
suction pressure and its pressurization pulse (Eqs 280-285) only has ``p_high - p_on`` left.
Here the leakage network of the simulator (:func:`gearmodel.network.builder.build_network`:
RL, LL, DL gaps and the HS backflow grooves) is solved as a linear periodic system of the space
pressures over the revolution, every space open to a port held at that port's pressure.
"""

from __future__ import annotations

import numpy as np

__all__ = ["sealed_arc_pressures"]


def sealed_arc_pressures(net, p_low, p_high, omega, viscosity, bulk_modulus, density,
                         cq=0.7, revolutions=4):
    """Periodic pressures of the tooth spaces with the ports as fixed-pressure boundaries.

    Parameters
    ----------
    net : Network
        The simulator's network of the pump (:func:`gearmodel.network.builder.build_network`).
    p_low, p_high : float
        Suction and delivery pressure [Pa].
    omega : float
        Shaft speed [rad/s].
    viscosity : float
        Dynamic viscosity [Pa s] of the gaps' fluid.
    bulk_modulus, density : float
        [Pa], [kg/m^3] (the spaces' capacitance ``V/K``; the orifices between spaces, e.g. a
        backflow groove, as their secant conductance at ``p_high - p_low``).
    cq : float
        Discharge coefficient of those orifices.
    revolutions : int
        Revolutions of implicit Euler on the table grid (the spaces are renewed from the
        suction every revolution, so the state is periodic after one or two).

    Returns
    -------
    ndarray (n, S)
        Pressure [Pa] of every state node over the last revolution (ports at their boundary
        pressure; a space open to a port at that port's pressure).

    Notes
    -----
    A space is open to a port at a step where any orifice joins it to the inlet or outlet
    side (radial passages, relief grooves; the mesh openings of the spaces in the mesh join
    them to each other and are taken as such). On the sealed arc the space obeys
    ``(V/K) dp/dt = sum G (p_neighbour - p) + Q_couette`` with the laminar gap conductances
    ``h^3 b / (12 mu L)`` and Couette flows of the network (Eq 180). The volume on the sealed
    arc is constant, so no compression term enters.
    """
    n, S = net.volume.shape
    dc, port_p = _port_pressures(net, p_low, p_high)
    h = (2.0 * np.pi / n) / omega
    up, dn, g_all, q_all = _space_connections(net, dc, p_low, p_high, omega, viscosity,
                                              density, cq)
    o_up, o_dn = np.asarray(net.o_up, dtype=int), np.asarray(net.o_dn, dtype=int)
    # an orifice from a space to a port side opens the space to that port
    to_port = np.isfinite(port_p[o_dn]) & (o_up < S)
    from_port = np.isfinite(port_p[o_up]) & (o_dn < S)
    p = np.full(S + 2, p_low)
    p[[_OUT, _LINE, S + 1]] = p_high                       # the outlet side and its source
    out = np.zeros((n, S))
    for rev in range(int(revolutions)):
        for i in range(n):
            fixed, value = _held_nodes(net.o_area[i] > 0.0, dc, port_p, o_up, o_dn, to_port,
                                       from_port)
            value = np.where(fixed & np.isnan(value), p, value)
            free = np.flatnonzero(~fixed)
            if free.size:
                p[free] = _implicit_euler_step(p, fixed, free, value, g_all[i], q_all[i], up,
                                               dn, net.volume[i, free] / bulk_modulus, h)
            p[fixed] = value[fixed]
            if rev == int(revolutions) - 1:
                out[i] = p[:S]
    return out


#: node indices of the inlet, outlet and line volumes (the sources follow the S states)
_IN, _OUT, _LINE = 0, 1, 2


def _port_pressures(net, p_low, p_high):
    """The mask of the space nodes (S,) and the pressure each of the S + 2 nodes is held at
    when open to a port side (S + 2,): ``p_low`` for the inlet and its source, ``p_high`` for
    the outlet, the line and the outlet source, NaN for a node without a port."""
    S = net.volume.shape[1]
    src_in, src_out = S, S + 1
    dc = np.zeros(S, dtype=bool)
    for sl in net.dc_slices.values():
        dc[sl] = True
    port_p = np.full(S + 2, np.nan)
    port_p[[_IN, src_in]] = p_low
    port_p[[_OUT, _LINE, src_out]] = p_high
    return dc, port_p


def _space_connections(net, dc, p_low, p_high, omega, viscosity, density, cq):
    """Connections among the nodes: the gaps (laminar, Eq 180) and the orifices joining two
    spaces (backflow grooves, mesh openings) at their secant conductance at
    ``p_high - p_low``.

    Returns
    -------
    up, dn : ndarray of int
        Upstream and downstream node of each connection.
    g_all : ndarray (n, C)
        Conductances [m^3/(s Pa)].
    q_all : ndarray (n, C)
        Couette flows [m^3/s] from ``up`` to ``dn`` (zero for the orifices).
    """
    n, S = net.volume.shape
    dp_ref = max(p_high - p_low, 1.0)
    o_up, o_dn = np.asarray(net.o_up, dtype=int), np.asarray(net.o_dn, dtype=int)
    between = (o_up < S) & (o_dn < S)
    between &= dc[np.minimum(o_up, S - 1)] & dc[np.minimum(o_dn, S - 1)]
    up = np.concatenate([np.asarray(net.g_up, dtype=int), o_up[between]])
    dn = np.concatenate([np.asarray(net.g_dn, dtype=int), o_dn[between]])
    g_all = np.concatenate([net.g_cond / viscosity,
                            cq * net.o_area[:, between] * np.sqrt(2.0 / (density * dp_ref))],
                           axis=1)
    q_all = np.concatenate([net.g_couette * omega, np.zeros((n, int(between.sum())))], axis=1)
    return up, dn, g_all, q_all


def _held_nodes(open_, dc, port_p, o_up, o_dn, to_port, from_port):
    """Nodes held at a pressure at one step, and the pressures: every node that is not a
    space, and each space an open orifice (``open_``) joins to a port side, at that side's
    pressure (NaN for a node without a port pressure)."""
    fixed = ~np.concatenate([dc, [False, False]])
    value = port_p.copy()
    for cond, node, other in ((open_ & to_port, o_up, o_dn), (open_ & from_port, o_dn, o_up)):
        for k in np.flatnonzero(cond):
            nd = node[k]
            if dc[nd] and not fixed[nd]:
                fixed[nd] = True
                value[nd] = port_p[other[k]]
    return fixed, value


def _implicit_euler_step(p, fixed, free, value, g, q, up, dn, cap, h):
    """Pressures of the free nodes after one implicit Euler step ``h`` of
    ``cap dp/dt = -L p + src`` with the held nodes at ``value``: ``L`` the conductance matrix
    (Laplacian) of the connections ``g`` and ``src`` their Couette flows ``q``."""
    S2 = p.size
    # the conductance matrix of every node (Laplacian) in one call
    L = np.zeros((S2, S2))
    np.add.at(L, (up, up), g)
    np.add.at(L, (dn, dn), g)
    np.add.at(L, (up, dn), -g)
    np.add.at(L, (dn, up), -g)
    # Couette flow q from up to down: a source out of up, into down
    src = np.zeros(S2)
    np.add.at(src, up, -q)
    np.add.at(src, dn, q)
    fx = np.flatnonzero(fixed)
    M = np.diag(cap / h) + L[np.ix_(free, free)]
    rhs = cap / h * p[free] - L[np.ix_(free, fx)] @ value[fx] + src[free]
    return np.linalg.solve(M, rhs)
