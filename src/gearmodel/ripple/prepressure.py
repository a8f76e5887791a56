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
    IN, OUT, LINE = 0, 1, 2
    src_in, src_out = S, S + 1
    side = {IN: p_low, src_in: p_low, OUT: p_high, LINE: p_high, src_out: p_high}
    dc = np.zeros(S, dtype=bool)
    for sl in net.dc_slices.values():
        dc[sl] = True
    h = (2.0 * np.pi / n) / omega
    g_lin = net.g_cond / viscosity
    cou = net.g_couette * omega
    # orifices between two spaces (backflow grooves, mesh openings): secant conductance
    dp_ref = max(p_high - p_low, 1.0)
    g_o = cq * net.o_area * np.sqrt(2.0 / (density * dp_ref))
    p = np.full(S, p_low)
    p[[OUT, LINE]] = p_high
    out = np.zeros((n, S))
    for rev in range(int(revolutions)):
        for i in range(n):
            fixed = ~dc.copy()
            value = np.where(fixed, 0.0, 0.0)
            value[IN], value[OUT], value[LINE] = p_low, p_high, p_high
            # a space joined by an open orifice to a port side is at that port's pressure
            a = net.o_area[i]
            for k in np.flatnonzero(a > 0.0):
                u, d = int(net.o_up[k]), int(net.o_dn[k])
                for node, other in ((u, d), (d, u)):
                    if node < S and dc[node] and other in side and not fixed[node]:
                        fixed[node] = True
                        value[node] = side[other]
            free = np.flatnonzero(~fixed)
            if free.size:
                idx = -np.ones(S + 2, dtype=int)
                idx[free] = np.arange(free.size)
                cap = net.volume[i, free] / bulk_modulus
                M = np.diag(cap / h)
                rhs = cap / h * p[free]
                full = np.concatenate([np.where(fixed, value, p), [p_low, p_high]])

                system = (M, rhs, idx, full)
                for k in range(len(net.g_up)):
                    _couple(system, int(net.g_up[k]), int(net.g_dn[k]), g_lin[i, k], cou[i, k])
                for k in np.flatnonzero(g_o[i] > 0.0):
                    u, d = int(net.o_up[k]), int(net.o_dn[k])
                    if u < S and d < S and dc[u] and dc[d]:
                        _couple(system, u, d, g_o[i, k], 0.0)
                p[free] = np.linalg.solve(M, rhs)
            p[fixed[:S]] = value[:S][fixed[:S]]
            if rev == int(revolutions) - 1:
                out[i] = p
    return out


def _couple(system, up, down, g, q):
    """Add a connection of conductance ``g`` and Couette flow ``q`` (from ``up`` to ``down``)
    to the implicit step ``M p = rhs`` of the free nodes (``idx`` their rows, -1 for fixed
    nodes whose pressures ``full`` holds)."""
    M, rhs, idx, full = system
    for node, other, sign in ((up, down, 1.0), (down, up, -1.0)):
        j = idx[node]
        if j < 0:
            continue
        # flow out of the node: g (p_node - p_other), plus the Couette flow out of up
        M[j, j] += g
        jo = idx[other]
        if jo >= 0:
            M[j, jo] -= g
        else:
            rhs[j] += g * full[other]
        rhs[j] -= sign * q
