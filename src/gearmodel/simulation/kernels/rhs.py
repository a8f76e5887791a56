"""The compiled right-hand side of the lumped model and its sparse finite-difference Jacobian
(fixed gears, static fluid model): the inner loops of
:meth:`gearmodel.simulation.model._Model.__call__` and :meth:`~gearmodel.simulation.model._Model.jacobian`.

:func:`evaluate` is the same sequence of named relations as the numpy model: the network's
tables at the angle (:func:`gearmodel.simulation.kernels.network.geometry`), the node
pressures of the states (pressure, mass or density form), one fluid-table lookup per node and
per connection mean pressure, every orifice and gap flow, the node balances with the Rule 2
relabels, the state rates and the eight port / budget mass rates.

:func:`jacobian` differences the same functions column by column with the numpy model's
steps, but recomputes only what one state moves: its node's pressure and fluid state, the
connections that touch the node (the network's incidence, a few per node) and the relabels
it donates to. The result equals the dense forward difference of the numpy model to
round-off at a cost of a few connection flows per column instead of a whole right-hand side.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from gearmodel.simulation.kernels import connections as cn
from gearmodel.simulation.kernels import fluid as fk
from gearmodel.simulation.kernels.network import geometry

#: state forms (:class:`gearmodel.simulation.model._Model`)
PRESSURE, MASS, DENSITY = 0, 1, 2
#: the eight mass-rate rows after the node states (``_Model.MASS_NAMES``)
N_MASS = 8


def incidence(up, dn, n_states):
    """CSR ``(ptr, idx)`` of the connections touching each state node."""
    lists = [[] for _ in range(n_states)]
    for k, (u, d) in enumerate(zip(up, dn)):
        for node in (u, d):
            if node < n_states:
                lists[node].append(k)
    ptr = np.zeros(n_states + 1, dtype=np.int64)
    ptr[1:] = np.cumsum([len(x) for x in lists])
    idx = np.array([k for x in lists for k in x], dtype=np.int64)
    return ptr, idx


def workspace(S, co, cg, extra=0):
    """The arrays :func:`evaluate` fills (see its docstring; ``extra`` states between the
    node states and the mass rates: the journals of micro-motion) and the fluid-table cells
    of the last lookups of the nodes, orifices and gaps
    (:func:`gearmodel.simulation.kernels.fluid.cell`)."""
    f = np.zeros
    work = (f(S), f(S), f(co), f(co), f(cg), f(cg), f(cg), f(S), np.zeros(S, dtype=np.int64),
            f(S + 2), f(S + 2), f(S + 2), f(S + 2), f(co), f(co), f(co), f(cg), f(cg), f(cg),
            f(S), f(S + extra + N_MASS))
    return work, tuple(np.full(k, -1, dtype=np.int64) for k in (S + 2, co, cg)) + (
        np.full(1, np.nan),)


@njit(cache=True, error_model="numpy", inline="always")
def node_pressure(form, y, V, rho_ref, tp, L, dL, guess=-1):
    """Pressure [Pa] of one node's state: the state itself, ``p(y / V + rho_ref)`` (excess
    mass) or ``p(rho_ref exp(y))`` (log density); ``guess`` a table cell to try first."""
    if form == MASS:
        return fk.pressure(y / V + rho_ref, tp, L, dL, guess)
    if form == DENSITY:
        return fk.pressure(rho_ref * math.exp(y), tp, L, dL, guess)
    return y


@njit(cache=True, error_model="numpy", inline="always")
def orifice(k, pu, pd, cu, cd, area, dh, area_scale, fl, par, cells):
    """``(q, m)``: volume flow [m^3/s] and mass flow [kg/s] of orifice ``k`` between node
    pressures ``pu``, ``pd`` with the nodes' sound speeds ``cu``, ``cd`` (``cells``: the
    fluid-table cells of the orifices' last lookups, updated)."""
    tp, L, dL, nu = fl
    omega, form, cq_max, lambda_crit, sharpness, choking = par
    a = area[k] * area_scale[k]
    if not a > 0.0:
        return 0.0, 0.0                  # closed: no flow whatever the pressures
    rho_m, _, nu_m, cells[k] = fk.state(0.5 * (pu + pd), tp, L, dL, nu, cells[k])
    if choking:
        q = cn.choked_orifice_flow(pu, pd, a, rho_m, dh[k], nu_m, cu, cd, cq_max, lambda_crit,
                                   sharpness)
    else:
        q = cn.orifice_flow(pu, pd, a, rho_m, dh[k], nu_m, cq_max, lambda_crit)
    return q, rho_m * q


@njit(cache=True, error_model="numpy", inline="always")
def gap(k, pu, pd, G, Cou, X, fl, omega, cells):
    """``(q, m)`` of gap ``k`` between node pressures ``pu``, ``pd``."""
    tp, L, dL, nu = fl
    if G[k] == 0.0 and Cou[k] == 0.0:
        return 0.0, 0.0                  # closed
    rho_g, _, nu_g, cells[k] = fk.state(0.5 * (pu + pd), tp, L, dL, nu, cells[k])
    q = cn.conductance_flow(pu, pd, G[k], Cou[k] * omega, rho_g * nu_g, X[k], rho_g)
    return q, rho_g * q


@njit(cache=True, error_model="numpy")
def tables(t, tabs, par, W, at):
    """The network's tables at time ``t`` [s] into the workspace ``W`` (:func:`workspace`:
    vol, rate, area, dh, G, Cou, X, R, Rport), interpolated once per time (the integrator's
    Newton iterations call at one time; ``at[0]`` the angle of the tables in ``W``)."""
    phi = par[0] * t
    if phi != at[0]:
        geometry(phi, tabs, W[0], W[1], W[2], W[3], W[4], W[5], W[6], W[7], W[8])
        at[0] = phi


@njit(cache=True, error_model="numpy")
def nodes(y, fl, par, rho_ref, boundary, W, cells):
    """The node pressures of the states ``y`` and the nodes' fluid states into ``W``: the
    pressures, densities, bulk moduli and sound speeds of the S + 2 nodes (the boundary nodes
    last), from the volumes in ``W``; ``cells`` are the fluid-table cells (updated)."""
    n_cells = cells[0]
    vol, P, rho_n, K_n, c_n = W[0], W[9], W[10], W[11], W[12]
    tp, L, dL, nu = fl
    form = par[1]
    S = vol.shape[0]
    for s in range(S):
        P[s] = node_pressure(form, y[s], vol[s], rho_ref[s], tp, L, dL, n_cells[s])
    P[S], P[S + 1] = boundary[0], boundary[1]
    for s in range(S + 2):
        r, K, _, n_cells[s] = fk.state(P[s], tp, L, dL, nu, n_cells[s])
        rho_n[s], K_n[s], c_n[s] = r, K, math.sqrt(K / r)


@njit(cache=True, error_model="numpy", inline="always")
def prepare(t, y, tabs, fl, par, rho_ref, boundary, W, cells):
    """:func:`tables` at ``t``, then :func:`nodes` of ``y``."""
    tables(t, tabs, par, W, cells[3])
    nodes(y, fl, par, rho_ref, boundary, W, cells)


def no_films(n_states):
    """The ``film`` entry of ``topo`` of a model of ``n_states`` node states without lateral
    films (:func:`film_flows`)."""
    return film_arrays(np.zeros(0, dtype=np.int64), n_states)


def film_arrays(nodes, n_states):
    """The ``film`` entry of ``topo`` for the film nodes ``nodes`` (nf,) of a network of
    ``n_states`` node states: ``(nodes, pos, L, q0, dl, d0)``, ``pos`` (S,) the position of a
    state in ``nodes`` (-1: no film), the film step's maps (zero until
    :meth:`gearmodel.simulation.kernels.CompiledModel.load_films` fills them)."""
    nodes = np.ascontiguousarray(nodes, dtype=np.int64)
    pos = np.full(n_states, -1, dtype=np.int64)
    pos[nodes] = np.arange(len(nodes))
    nf = len(nodes)
    return nodes, pos, np.zeros((nf, nf)), np.zeros(nf), np.zeros(nf), np.zeros(1)


@njit(cache=True, error_model="numpy", inline="always")
def film_flows(film, P, mdot):
    """The lateral films' mass flows of the film step (:meth:`gearmodel.lubrication.films.
    LateralFilms.flows`, static axial: ``Q = -(L p + q0)`` into the film nodes) added to
    ``mdot``; returns the flow into the shaft drains ``-(dl p + d0)`` [kg/s]."""
    nodes, _, L, q0, dl, d0 = film
    nf = nodes.shape[0]
    drain = -d0[0] if nf else 0.0
    for a in range(nf):
        acc = q0[a]
        for b in range(nf):
            acc += L[a, b] * P[nodes[b]]
        mdot[nodes[a]] -= acc
        drain -= dl[a] * P[nodes[a]]
    return drain


@njit(cache=True, error_model="numpy", inline="always")
def film_column(film, j, dp, dm):
    """The change of the film flows into ``dm`` when node ``j``'s pressure moves by ``dp``
    [Pa] (column ``j`` of :func:`film_flows`); returns the drain's change."""
    nodes, pos, L, _, dl, _ = film
    b = pos[j]
    if b < 0:
        return 0.0
    for a in range(nodes.shape[0]):
        dm[nodes[a]] -= L[a, b] * dp
    return -dl[b] * dp


@njit(cache=True, error_model="numpy")
def balance(fl, topo, par, rho_ref, area_scale, hold, W, cells, G, Cou, X, tail0):
    """Every orifice and gap flow (the gaps' conductances ``G`` [m^4], Couette factors
    ``Cou`` [m^3] and inertia factors ``X`` [m^2]), the node mass balances with the Rule 2
    relabels, the node states' rates into ``W[-1][:S]`` and the eight mass rates into
    ``W[-1][tail0:]``, from the state :func:`prepare` left in ``W``."""
    n_cells, o_cells, g_cells, at = cells
    (vol, rate, area, dh, _, _, _, R, Rport, P, rho_n, K_n, c_n, q_o, m_o, rho_o, q_g, m_g,
     rho_g, mdot, out) = W
    (o_up, o_dn, g_up, g_dn, is_drain, to_out, to_in, inlet_port, outlet_port,
     o_ptr, o_idx, g_ptr, g_idx, film) = topo
    omega, form = par[0], par[1]
    S = vol.shape[0]
    for s in range(S):
        mdot[s] = 0.0
    back = carry = suction = drain = 0.0
    for k in range(o_up.shape[0]):
        u, d = o_up[k], o_dn[k]
        q, m = orifice(k, P[u], P[d], c_n[u], c_n[d], area, dh, area_scale, fl, par, o_cells)
        q_o[k], m_o[k] = q, m
        if u < S:
            mdot[u] -= m
        if d < S:
            mdot[d] += m
        back += to_out[k] * max(-m, 0.0)
        carry += to_in[k] * max(m, 0.0)
        suction += to_in[k] * max(-m, 0.0)
    for k in range(g_up.shape[0]):
        u, d = g_up[k], g_dn[k]
        q, m = gap(k, P[u], P[d], G, Cou, X, fl, omega, g_cells)
        q_g[k], m_g[k] = q, m
        if u < S:
            mdot[u] -= m
        if d < S:
            mdot[d] += m
        if is_drain[k]:
            drain += m
    drain += film_flows(film, P, mdot)
    rel_in = rel_out = 0.0
    for s in range(S):
        if R[s] != 0.0:
            pt = Rport[s]
            m_rel = omega * R[s] * (rho_n[pt] if R[s] > 0.0 else rho_n[s])
            mdot[s] += m_rel
            if pt == 0:
                rel_in += m_rel
            elif pt == 1:
                rel_out += m_rel
            elif pt >= 3:
                mdot[pt] -= m_rel
    mdot[0] -= rel_in
    mdot[1] -= rel_out
    for s in range(S):
        out[s] = node_rate(form, mdot[s], rho_n[s], K_n[s], vol[s], rate[s], rho_ref[s], omega)
    if hold:
        out[2] = 0.0
    out[tail0] = m_o[inlet_port]
    out[tail0 + 1] = m_o[outlet_port]
    out[tail0 + 2] = drain
    out[tail0 + 3] = back
    out[tail0 + 4] = carry
    out[tail0 + 5] = suction
    out[tail0 + 6] = rel_in
    out[tail0 + 7] = rel_out


@njit(cache=True, error_model="numpy", inline="always")
def evaluate(t, y, tabs, fl, topo, par, rho_ref, boundary, area_scale, hold, W, cells):
    """The state rates at time ``t`` [s] of states ``y`` (S + 8,) into ``W[-1]`` (fixed gears:
    :func:`prepare`, then :func:`balance` with the network's gap tables)."""
    prepare(t, y, tabs, fl, par, rho_ref, boundary, W, cells)
    balance(fl, topo, par, rho_ref, area_scale, hold, W, cells, W[4], W[5], W[6],
            W[0].shape[0])


@njit(cache=True, error_model="numpy", inline="always")
def node_rate(form, mdot, rho, K, V, dV, rho_ref, omega):
    """Rate of one node's state from its mass balance ``mdot`` [kg/s] (Eq 176): ``dz/dt``,
    ``d ln(rho)/dt`` or ``dp/dt``."""
    if form == MASS:
        return mdot - rho_ref * omega * dV
    if form == DENSITY:
        return (mdot / rho - omega * dV) / V
    return K / V * (mdot / rho - omega * dV)


@njit(cache=True, error_model="numpy")
def pressure_column(j, hj, y, fl, topo, par, rho_ref, area_scale, hold, W, cells, G, Cou, X,
                    tail0, J, dm, tail, drate):
    """Column ``j`` (a node state, step ``hj``) of the forward-difference Jacobian into ``J``
    from the state :func:`prepare` and :func:`balance` left in ``W``: the node's pressure and
    fluid state moved, the connections that touch it, the relabels it donates to and its own
    rate recomputed (``dm``, ``tail``: scratch (S,), (8,); ``drate`` (S,) the change of the
    volume rates [m^3/rad] that the moved pressure makes, zero with fixed gears). Returns the
    moved pressure [Pa]."""
    n_cells, o_cells, g_cells, _ = cells
    (vol, rate, area, dh, _, _, _, R, Rport, P, rho_n, K_n, c_n, q_o, m_o, rho_o, q_g, m_g,
     rho_g, mdot, out) = W
    (o_up, o_dn, g_up, g_dn, is_drain, to_out, to_in, inlet_port, outlet_port,
     o_ptr, o_idx, g_ptr, g_idx, film) = topo
    tp, L, dL, nu = fl
    omega, form = par[0], par[1]
    S = vol.shape[0]
    pj = node_pressure(form, y[j] + hj, vol[j], rho_ref[j], tp, L, dL, n_cells[j])
    rj, Kj, _, _ = fk.state(pj, tp, L, dL, nu, n_cells[j])
    cj = math.sqrt(Kj / rj)
    for s in range(S):
        dm[s] = 0.0
    for i in range(N_MASS):
        tail[i] = 0.0
    for e in range(o_ptr[j], o_ptr[j + 1]):
        k = o_idx[e]
        u, d = o_up[k], o_dn[k]
        pu, cu = (pj, cj) if u == j else (P[u], c_n[u])
        pd, cd = (pj, cj) if d == j else (P[d], c_n[d])
        _, m = orifice(k, pu, pd, cu, cd, area, dh, area_scale, fl, par, o_cells)
        delta = m - m_o[k]
        if u < S:
            dm[u] -= delta
        if d < S:
            dm[d] += delta
        if k == inlet_port:
            tail[0] += delta
        if k == outlet_port:
            tail[1] += delta
        tail[3] += to_out[k] * (max(-m, 0.0) - max(-m_o[k], 0.0))
        tail[4] += to_in[k] * (max(m, 0.0) - max(m_o[k], 0.0))
        tail[5] += to_in[k] * (max(-m, 0.0) - max(-m_o[k], 0.0))
    for e in range(g_ptr[j], g_ptr[j + 1]):
        k = g_idx[e]
        u, d = g_up[k], g_dn[k]
        pu = pj if u == j else P[u]
        pd = pj if d == j else P[d]
        _, m = gap(k, pu, pd, G, Cou, X, fl, omega, g_cells)
        delta = m - m_g[k]
        if u < S:
            dm[u] -= delta
        if d < S:
            dm[d] += delta
        if is_drain[k]:
            tail[2] += delta
    tail[2] += film_column(film, j, pj - P[j], dm)
    for s in range(S):
        if R[s] != 0.0:
            pt = Rport[s]
            donor = pt if R[s] > 0.0 else s
            if donor != j:
                continue
            delta = omega * R[s] * (rj - rho_n[j])
            dm[s] += delta
            if pt == 0:
                tail[6] += delta
                dm[0] -= delta
            elif pt == 1:
                tail[7] += delta
                dm[1] -= delta
            elif pt >= 3:
                dm[pt] -= delta
    for s in range(S):
        if s == j:
            new = node_rate(form, mdot[j] + dm[j], rj, Kj, vol[j], rate[j] + drate[j],
                            rho_ref[j], omega)
            J[s, j] = (new - out[s]) / hj
        elif dm[s] != 0.0 or drate[s] != 0.0:
            J[s, j] = (node_rate(form, mdot[s] + dm[s], rho_n[s], K_n[s], vol[s],
                                 rate[s] + drate[s], rho_ref[s], omega) - out[s]) / hj
    if hold:
        J[2, j] = 0.0
    for i in range(N_MASS):
        J[tail0 + i, j] = tail[i] / hj
    return pj


@njit(cache=True, error_model="numpy")
def jacobian(t, y, steps, tabs, fl, topo, par, rho_ref, boundary, area_scale, hold, W, cells,
             J):
    """Forward-difference Jacobian (S + 8, S + 8) into ``J`` with the state steps ``steps``
    (S,) (:func:`pressure_column` for every node state); the mass-rate states do not feed
    back (zero columns)."""
    evaluate(t, y, tabs, fl, topo, par, rho_ref, boundary, area_scale, hold, W, cells)
    S = W[0].shape[0]
    J[:, :] = 0.0
    dm = np.zeros(S)
    tail = np.zeros(N_MASS)
    drate = np.zeros(S)
    for j in range(S):
        pressure_column(j, steps[j], y, fl, topo, par, rho_ref, area_scale, hold, W, cells,
                        W[4], W[5], W[6], S, J, dm, tail, drate)
