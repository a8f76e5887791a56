"""Compiled moving gears (micro-motion, Sections 5.7-5.8): the inner loops of
:class:`gearmodel.mechanics.micromotion.MicroMotion`'s ``state`` (tip gaps of every axial
section and tooth from the four journal positions, the sealed fractions, the centre
distances), ``conductances`` (the tip-gap law at every section's gap,
:class:`gearmodel.hydraulics.tip_gap.TipGapLaw`, or Table 6's flat land), ``loads`` (Eq 245:
pressure, contact, dual-flank correction springs of Eq 239 and the rigid casing's contact)
and ``rates`` (the short-bearing journal velocities of Eqs 240-242), and the right-hand side
and Jacobian of the network with the eight journal states.

:func:`pack_motion` lays a ``MicroMotion`` out once, with the tables of the pump at several
centre distances blended in the mid-face centre distance
(:class:`gearmodel.mechanics.centre.CentreBlend`: the chambers' volumes, openings, gaps and
loads, and the volume rate ``dV/da da/dt`` of the moving centres), or returns None where the
compiled model does not cover it (a casing profile or wear, the CCHGP's Table 8 tip
orifices); the tests check the right-hand side and Jacobian against the numpy model to
round-off.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from gearmodel.simulation.kernels.network import pack_network
from gearmodel.simulation.kernels.rhs import (
    N_MASS,
    balance,
    nodes,
    pressure_column,
    tables,
)
from gearmodel.simulation.kernels.rhs import node_pressure as rhs_node_pressure

#: tip-leakage modes: the tip-gap law of the outline on involute tips, Table 6's flat land on
#: involute tips, the tip-gap law scaling the network's CCHGP tips
LAW, TABLE6, CCHGP = 0, 1, 2
N_JOURNAL = 8


def pack_motion(mech):
    """``(geo, tips, loads, journal, ns, blend)``: the arrays and constants of ``mech`` the
    kernels read (``blend`` None with one table, else the stacked tables of the centre
    distances, their distances and scratch), or None if the compiled model does not cover it
    (a casing profile, wear, CCHGP tip orifices)."""
    if mech.casing is not None or not mech.rigid or mech.rl_orifices is not None:
        return None
    f = np.ascontiguousarray
    ns = len(mech.z_sec)
    Cb, Sb, Cc, Sc = (f(np.broadcast_to(a, (2, 1, 1, a.shape[-1]))[:, 0, 0, :], dtype=float)
                      for a in mech._tip_trig)
    law = mech.law
    if law is None:
        mode = TABLE6
        lh = lg = lc = lx = np.zeros(2)
        lo = hi = 1.0
        loss = False
        g0 = c0 = 1.0
    else:
        mode = CCHGP if mech.cchgp else LAW
        lh, lg, lc, lx = (f(a, dtype=float) for a in law._log)
        lo, hi = float(law.GRID[0]), float(law.GRID[-1])
        loss = bool(law.loss > 0.0)
        g0, c0 = (float(np.asarray(v)) for v in law.coefficients(mech.h_nominal)[:2])
    rl = f(np.asarray(mech.rl).ravel(), dtype=np.int64)
    tooth = (f(mech.rl_tooth, dtype=np.int64) if mech.rl_tooth is not None
             else np.arange(len(rl), dtype=np.int64))
    cos_b = float(getattr(mech, "cos_b", 1.0))
    geo = (f(mech._E_all, dtype=float), f(mech._twist, dtype=float), Cb, Sb, Cc, Sc,
           f(mech._seal, dtype=float), float(mech.ra), float(mech.rc), float(mech.a))
    tips = (int(mode), rl, tooth, lh, lg, lc, lx, lo, hi, loss, g0, c0,
            float(mech.H / cos_b), float(mech.c_factor * cos_b), float(mech.g_factor),
            float(mech.c_factor), float(mech.h_nominal))
    loads = (f(mech._loads, dtype=float), f(mech.ctrl, dtype=np.int64), int(mech._nc),
             f(mech._B, dtype=float), float(mech.k_mesh), float(mech.H), float(mech.dual_flank),
             float(mech.k_sec), f(mech.z_sec, dtype=float))
    journal = (float(mech.R), float(mech.L), float(mech.C), float(mech.mu), float(mech.omega),
               float(mech.settings.metal_contact))
    blend = None
    if mech.blend is not None:
        st = mech.blend.stacked
        K = mech.blend.K
        S, co, cg = st.n_states, st.o_area.shape[1] // K, st.g_cond.shape[1] // K
        z = np.zeros
        work = (z(K * S), z(K * S), z(K * co), z(K * co), z(K * cg), z(K * cg), z(K * cg),
                z(K * S), np.zeros(K * S, dtype=np.int64))
        blend = (pack_network(st), f(mech.blend.a, dtype=float), work, np.full(1, np.nan),
                 z(S))
    return geo, tips, loads, journal, ns, blend


def workspace(ns, N):
    """Scratch arrays of the motion state: gaps, sealed fractions and tip directions x, y
    (2, s, N), the centre-distance components x, y and length (bottom, top, mid-face), the
    journal loads (8,) of the pressures, the correction springs and the casing contact."""
    z = np.zeros
    return (z((2, ns, N)), z((2, ns, N)), z((2, ns, N)), z((2, ns, N)), z(3), z(3), z(3),
            z(8), z(8), z(8))


@njit(cache=True, error_model="numpy", inline="always")
def blend_weights(a, a_tab):
    """``(k0, w, inside)`` of centre distance ``a`` [m] among the tables' ``a_tab``
    (``CentreBlend.weights``)."""
    K = a_tab.shape[0]
    x = np.interp(a, a_tab, np.arange(K).astype(np.float64))
    k0 = min(int(math.floor(x)), K - 2)
    return k0, x - k0, (a > a_tab[0]) and (a < a_tab[K - 1])


@njit(cache=True, error_model="numpy", inline="always")
def _blend(src, out, k0, w):
    n = out.shape[0]
    for c in range(n):
        lo, hi = src[k0 * n + c], src[(k0 + 1) * n + c]
        out[c] = lo + (hi - lo) * w


@njit(cache=True, error_model="numpy")
def blend_tables(k0, w, inside, a_tab, SW, W, dvda):
    """The tables of the centre distance of weights ``(k0, w, inside)`` from the stacked
    tables ``SW`` into ``W`` and ``dV/da`` [m^3/m] into ``dvda`` (zero outside the range)
    (``CentreBlend.blend``: linear, the Rule 2 port of the nearer table)."""
    _blend(SW[0], W[0], k0, w)
    _blend(SW[1], W[1], k0, w)
    _blend(SW[2], W[2], k0, w)
    _blend(SW[3], W[3], k0, w)
    _blend(SW[4], W[4], k0, w)
    _blend(SW[5], W[5], k0, w)
    _blend(SW[6], W[6], k0, w)
    _blend(SW[7], W[7], k0, w)
    n = W[8].shape[0]
    for c in range(n):
        W[8][c] = SW[8][k0 * n + c] if w < 0.5 else SW[8][(k0 + 1) * n + c]
    step = a_tab[k0 + 1] - a_tab[k0]
    for c in range(n):
        lo, hi = SW[0][k0 * n + c], SW[0][(k0 + 1) * n + c]
        dvda[c] = (hi - lo) / step if inside else 0.0


@njit(cache=True, error_model="numpy")
def motion_state(phi, Jv, geo, MW):
    """Tip gaps [m], sealed fractions and tip directions of both gears (2, s, N) and the
    centre-distance components (bottom, top, mid-face) of journal states ``Jv`` (8,) at driver
    angle ``phi`` [rad] into ``MW`` (``MicroMotion.state``)."""
    E, twist, Cb, Sb, Cc, Sc, seal_t, ra, rc, a = geo
    gap, seal, cbx, sby, dx, dy, dist = MW[0], MW[1], MW[2], MW[3], MW[4], MW[5], MW[6]
    ns = twist.shape[0]
    nz = ns + 3
    N = Cb.shape[1]
    # the axes at the sections, the two faces and mid-face: XY (x|y, gear, z)
    XY = np.zeros((2, 2, nz))
    for c in range(2):
        for g in range(2):
            for z in range(nz):
                row = (c * 2 + g) * nz + z
                s = 0.0
                for k in range(8):
                    s += E[row, k] * Jv[k]
                XY[c, g, z] = s
    n = seal_t.shape[0]
    x = np.mod(phi, 2.0 * math.pi) * (n / (2.0 * math.pi))
    fx = math.floor(x)
    i0 = int(fx) % n
    i1 = (i0 + 1) % n
    w = x - fx
    for s in range(ns):
        ang = phi + twist[s]
        ca, sa = math.cos(ang), math.sin(ang)
        for g in range(2):
            ax, ay = XY[0, g, s], XY[1, g, s]
            for k in range(N):
                cos = ca * Cc[g, k] - sa * Sc[g, k]
                sin = -(sa * Cb[g, k] + ca * Sb[g, k])
                px = ax + ra * cos
                py = ay + ra * sin
                r = math.sqrt(px * px + py * py)
                gap[g, s, k] = rc - r
                cbx[g, s, k] = px / r
                sby[g, s, k] = py / r
                v = seal_t[i0, g, s, k] * (1.0 - w) + seal_t[i1, g, s, k] * w
                seal[g, s, k] = v if v > 1e-9 else 0.0
    for j in range(3):
        dx[j] = a + XY[0, 1, ns + j] - XY[0, 0, ns + j]
        dy[j] = XY[1, 1, ns + j] - XY[1, 0, ns + j]
        dist[j] = math.sqrt(dx[j] * dx[j] + dy[j] * dy[j])
    return i0, i1, w


@njit(cache=True, error_model="numpy", inline="always")
def grid_cell(x, xp):
    """``(i, t)``: the cell of ``x`` on the (evenly spaced, increasing) grid ``xp`` and the
    position in it, clipped to the grid (``np.interp``'s ends)."""
    n = xp.shape[0]
    if not x > xp[0]:
        return 0, 0.0
    if not x < xp[n - 1]:
        return n - 2, 1.0
    i = min(max(int((x - xp[0]) / (xp[n - 1] - xp[0]) * (n - 1)), 0), n - 2)
    while i > 0 and x < xp[i]:
        i -= 1
    while i < n - 2 and x >= xp[i + 1]:
        i += 1
    return i, (x - xp[i]) / (xp[i + 1] - xp[i])


@njit(cache=True, error_model="numpy", inline="always")
def law_coefficients(h0, lh, lg, lc, lx, lo, hi, loss):
    """``(G, H_c, X)`` per unit width of the tip-gap law at clearance ``h0`` [m]
    (``TipGapLaw.coefficients``): log-log interpolation on its even log grid, zero for a
    sealed tip."""
    if not h0 > 0.0:
        return 0.0, 0.0, 0.0
    i, t = grid_cell(math.log(min(max(h0, lo), hi)), lh)
    G = math.exp(lg[i] + (lg[i + 1] - lg[i]) * t)
    Hc = math.exp(lc[i] + (lc[i + 1] - lc[i]) * t)
    X = math.exp(lx[i] + (lx[i + 1] - lx[i]) * t) if loss else 0.0
    return G, Hc, X


@njit(cache=True, error_model="numpy")
def tip_conductances(tips, MW, G0, Cou0, X0, G, Cou, X):
    """The gap tables ``G, Cou, X`` of the network's at the nominal centres (``G0, Cou0,
    X0``) with the radial-leakage gaps at the tips' gaps (``MicroMotion.conductances``)."""
    (mode, rl, tooth, lh, lg, lc, lx, lo, hi, loss, g0, c0, H_cos, c_cos, g_factor, c_factor,
     h_nom) = tips
    gap, seal = MW[0], MW[1]
    for k in range(G0.shape[0]):
        G[k], Cou[k], X[k] = G0[k], Cou0[k], X0[k]
    ns, N = gap.shape[1], gap.shape[2]
    he = np.empty(2 * N)
    for g in range(2):
        for k in range(N):
            ws = sw = 0.0
            for s in range(ns):
                ws += seal[g, s, k]
                sw += seal[g, s, k] * max(gap[g, s, k], 0.0)
            he[g * N + k] = sw / ws if ws > 0.0 else h_nom
    if mode == CCHGP:
        for i in range(rl.shape[0]):
            g1, c1, x1 = law_coefficients(he[tooth[i]], lh, lg, lc, lx, lo, hi, loss)
            G[rl[i]] = G0[rl[i]] * (g1 / g0)
            Cou[rl[i]] = Cou0[rl[i]] * (c1 / c0)
            X[rl[i]] = x1
        return
    for g in range(2):
        for k in range(N):
            sg = sc = 0.0
            for s in range(ns):
                h = max(gap[g, s, k], 0.0)
                w = seal[g, s, k]
                if mode == TABLE6:
                    sg += w * h * h * h
                    sc += w * h
                else:
                    gu, hc, _ = law_coefficients(h, lh, lg, lc, lx, lo, hi, loss)
                    sg += w * gu
                    sc += w * hc
            i = rl[g * N + k]
            if mode == TABLE6:
                G[i] = g_factor * (sg / ns)
                Cou[i] = c_factor * (sc / ns)
            else:
                G[i] = H_cos * (sg / ns)
                Cou[i] = c_cos * (sc / ns)
                X[i] = law_coefficients(he[g * N + k], lh, lg, lc, lx, lo, hi, loss)[2]


@njit(cache=True, error_model="numpy")
def fixed_loads(i0, i1, w, k0, wb, Jv, loads, MW):
    """The journal loads that do not depend on the pressures (``MicroMotion.loads``): the
    dual-flank correction springs (Eq 239) and the rigid casing's contact, into ``MW[8]``,
    ``MW[9]``; returns the load table's row (per unit pressure, torque and contact)
    interpolated in the angle (``i0, i1, w``) and blended in the centre distance
    (``k0, wb``; ``k0 = 0, wb = 0`` with one table)."""
    (tab, ctrl, C, B, k_mesh, H, dual, k_sec, z_sec) = loads
    gap, seal, cbx, sby, dx, dy, dist = MW[0], MW[1], MW[2], MW[3], MW[4], MW[5], MW[6]
    corr, casing = MW[8], MW[9]
    lo = tab[k0, i0] * (1.0 - w) + tab[k0, i1] * w
    if tab.shape[0] > 1:
        hi = tab[k0 + 1, i0] * (1.0 - w) + tab[k0 + 1, i1] * w
        row = lo + (hi - lo) * wb
    else:
        row = lo
    k_end = 0.5 * k_mesh * H
    fb = k_end * max(dual - dist[0], 0.0)
    ft = k_end * max(dual - dist[1], 0.0)
    nx, ny = dx[2] / dist[2], dy[2] / dist[2]
    f = ft + fb
    lever = 0.5 * H * (ft - fb)
    FM = (-f * nx, -f * ny, lever * ny, -lever * nx)          # the driver's (Fx, Fy, Mx, My)
    for r in range(4):
        v = B[r, 0] * FM[0] + B[r, 1] * FM[1] + B[r, 2] * FM[2] + B[r, 3] * FM[3]
        corr[r], corr[4 + r] = v, -v
    for r in range(8):
        casing[r] = 0.0
    ns, N = gap.shape[1], gap.shape[2]
    cut_any = False
    for g in range(2):
        for s in range(ns):
            for k in range(N):
                if gap[g, s, k] < 0.0:
                    cut_any = True
    if cut_any:
        for g in range(2):
            Fx = Fy = Mx = My = 0.0
            for s in range(ns):
                fx = fy = 0.0
                for k in range(N):
                    fk = -k_sec * (max(-gap[g, s, k], 0.0) * seal[g, s, k])
                    fx += fk * cbx[g, s, k]
                    fy += fk * sby[g, s, k]
                zc = z_sec[s] - 0.5 * H
                Fx += fx
                Fy += fy
                Mx -= fy * zc
                My += fx * zc
            for r in range(4):
                casing[4 * g + r] = B[r, 0] * Fx + B[r, 1] * Fy + B[r, 2] * Mx + B[r, 3] * My
    return row


@njit(cache=True, error_model="numpy", inline="always")
def pressure_loads(row, P, loads, MW):
    """Pressure loads (8,) into ``MW[7]`` and the driven load torque's linear part (returned)
    from the node pressures ``P`` and the interpolated load table ``row``."""
    (tab, ctrl, C, B, k_mesh, H, dual, k_sec, z_sec) = loads
    press = MW[7]
    for b in range(8):
        s = 0.0
        for c in range(C):
            s += row[b * C + c] * P[ctrl[c]]
        press[b] = s
    T = 0.0
    for c in range(C):
        T += row[8 * C + c] * P[ctrl[c]]
    return T


@njit(cache=True, error_model="numpy")
def journal_rates(Jv, row, T_lin, loads, journal, MW, out, o0):
    """Journal velocities [m/s] (Eqs 240-242) under the total loads into ``out[o0:o0 + 8]``
    (``MicroMotion.rates``; the loads in ``MW``: pressure, correction, casing, with the
    contact load of the torque ``max(T_lin, 0)``)."""
    (tab, ctrl, C, B, k_mesh, H, dual, k_sec, z_sec) = loads
    R, Lb, Cl, mu, omega, _ = journal
    press, corr, casing = MW[7], MW[8], MW[9]
    T = max(T_lin, 0.0)
    lam2 = (Lb / (2.0 * R)) ** 2
    scale = (Cl / R) ** 2 / (mu * Lb * 2.0 * R)
    for b in range(4):
        fx = press[2 * b] + row[9 * C + 2 * b] * T + corr[2 * b] + casing[2 * b]
        fy = press[2 * b + 1] + row[9 * C + 2 * b + 1] * T + corr[2 * b + 1] + casing[2 * b + 1]
        wj = -omega if b < 2 else omega
        exr, eyr = Jv[2 * b] / Cl, Jv[2 * b + 1] / Cl
        f = math.sqrt(fx * fx + fy * fy)
        cphi, sphi = (fx / f, fy / f) if f > 0.0 else (1.0, 0.0)
        xi = exr * cphi + eyr * sphi
        eta = -exr * sphi + eyr * cphi
        one = max(1.0 - xi, 0.0)
        m_xi = one ** 2.5 / (math.pi * lam2)
        m_eta = -4.0 * eta * one ** 1.5 / (math.pi ** 2 * lam2)
        wv = f * scale
        wbar = 0.5 * wj
        out[o0 + 2 * b] = Cl * (wv * m_xi * cphi - wv * m_eta * sphi - wbar * eyr)
        out[o0 + 2 * b + 1] = Cl * (wv * m_xi * sphi + wv * m_eta * cphi + wbar * exr)


@njit(cache=True, error_model="numpy", inline="always")
def centre_rate(rates, S, geo, MW):
    """``da/dt`` [m/s] of the mid-face centre distance from the journal velocities
    ``rates[S:S + 8]`` (``MicroMotion.volume_rate``)."""
    E, twist = geo[0], geo[1]
    ns = twist.shape[0]
    nz = ns + 3
    v = np.zeros((2, 2))
    for c in range(2):
        for g in range(2):
            row = (c * 2 + g) * nz + ns + 2
            s = 0.0
            for k in range(8):
                s += E[row, k] * rates[S + k]
            v[c, g] = s
    dx, dy, dist = MW[4], MW[5], MW[6]
    return (dx[2] * (v[0, 1] - v[0, 0]) + dy[2] * (v[1, 1] - v[1, 0])) / dist[2]


@njit(cache=True, error_model="numpy")
def motion_tables(t, Jv, tabs, par, W, cells, geo, blend, MW):
    """The motion state of journals ``Jv`` and the network's tables at its centre distance
    into ``W``; returns the angle and centre-distance weights ``(i0, i1, w, k0, wb)``."""
    i0, i1, w = motion_state(par[0] * t, Jv, geo, MW)
    if blend is None:
        tables(t, tabs, par, W, cells[3])
        return i0, i1, w, 0, 0.0
    stabs, a_tab, SW, sat, dvda = blend
    tables(t, stabs, par, SW, sat)
    k0, wb, inside = blend_weights(MW[6][2], a_tab)
    blend_tables(k0, wb, inside, a_tab, SW, W, dvda)
    return i0, i1, w, k0, wb


@njit(cache=True, error_model="numpy")
def add_volume_rate(blend, W, a_rate):
    """Add the volume rates ``dV/da a_rate`` [m^3/rad] of the centre distance's motion
    (``a_rate`` [m/rad]) to the tables' rates in ``W`` (nothing with one table)."""
    if blend is None:
        return
    dvda = blend[4]
    for s in range(dvda.shape[0]):
        W[1][s] += dvda[s] * a_rate


@njit(cache=True, error_model="numpy")
def volume_rate_change(blend, drate, da):
    """``drate = dV/da da`` [m^3/rad] (zero with one table)."""
    if blend is None:
        for s in range(drate.shape[0]):
            drate[s] = 0.0
        return
    dvda = blend[4]
    for s in range(drate.shape[0]):
        drate[s] = dvda[s] * da


@njit(cache=True, error_model="numpy")
def evaluate_motion(t, y, tabs, fl, topo, par, rho_ref, boundary, area_scale, hold, W, cells,
                    mot, MW, GW):
    """The state rates (S + 8 + 8,) of the network with moving gears at time ``t`` into
    ``W[-1]``: the node states, the journal velocities, the mass rates. ``mot`` is
    :func:`pack_motion`'s tuple, ``MW`` :func:`workspace`'s, ``GW`` the gap tables at the
    tips' gaps (3 arrays (Cg,))."""
    geo, tips, loads, journal, ns, blend = mot
    S = W[0].shape[0]
    Jv = y[S:S + N_JOURNAL]
    i0, i1, w, k0, wb = motion_tables(t, Jv, tabs, par, W, cells, geo, blend, MW)
    nodes(y, fl, par, rho_ref, boundary, W, cells)
    row = fixed_loads(i0, i1, w, k0, wb, Jv, loads, MW)
    T = pressure_loads(row, W[9], loads, MW)
    journal_rates(Jv, row, T, loads, journal, MW, W[-1], S)
    # the chambers also change with the centre distance: dV/da da/dt
    add_volume_rate(blend, W, centre_rate(W[-1], S, geo, MW) / par[0])
    tip_conductances(tips, MW, W[4], W[5], W[6], GW[0], GW[1], GW[2])
    balance(fl, topo, par, rho_ref, area_scale, hold, W, cells, GW[0], GW[1], GW[2],
            S + N_JOURNAL)


@njit(cache=True, error_model="numpy", inline="always")
def metal_margin(y, S, journal):
    """``metal_contact - max eccentricity ratio`` of the four journals (the terminal event of
    :func:`gearmodel.simulation.motion.metal_contact_event`)."""
    Cl, limit = journal[2], journal[5]
    e = 0.0
    for b in range(4):
        e = max(e, math.sqrt(y[S + 2 * b] ** 2 + y[S + 2 * b + 1] ** 2) / Cl)
    return limit - e


@njit(cache=True, error_model="numpy")
def jacobian_motion(t, y, steps, jsteps, tabs, fl, topo, par, rho_ref, boundary, area_scale,
                    hold, W, cells, mot, MW, GW, J):
    """Forward-difference Jacobian of :func:`evaluate_motion` into ``J``: the node-state
    columns by :func:`pressure_column`, with the journal rows from the moved pressure's loads
    and the volume rates of the centre distance they move; the eight journal columns (steps
    ``jsteps``) by whole evaluations."""
    geo, tips, loads, journal, ns, blend = mot
    S = W[0].shape[0]
    n = y.shape[0]
    evaluate_motion(t, y, tabs, fl, topo, par, rho_ref, boundary, area_scale, hold, W, cells,
                    mot, MW, GW)
    f0 = W[-1].copy()
    J[:, :] = 0.0
    Jv = y[S:S + N_JOURNAL].copy()
    i0, i1, w, k0, wb = motion_tables(t, Jv, tabs, par, W, cells, geo, blend, MW)
    row = fixed_loads(i0, i1, w, k0, wb, Jv, loads, MW)
    press0 = MW[7].copy()
    T0 = pressure_loads(row, W[9], loads, MW)
    a_rate0 = centre_rate(f0, S, geo, MW)
    add_volume_rate(blend, W, a_rate0 / par[0])     # the tables carry the base's dV/da da/dt
    (tab, ctrl, C, B, k_mesh, H, dual, k_sec, z_sec) = loads
    where = np.full(S + 2, -1, dtype=np.int64)
    for c in range(C):
        where[ctrl[c]] = c
    dm = np.zeros(S)
    tail = np.zeros(N_MASS)
    drate = np.zeros(S)
    rates = np.empty(S + N_JOURNAL)
    for j in range(S):
        c = where[j]
        volume_rate_change(blend, drate, 0.0)
        if c >= 0:
            pj = rhs_node_pressure(par[1], y[j] + steps[j], W[0][j], rho_ref[j], fl[0], fl[1],
                                   fl[2], cells[0][j])
            dp = pj - W[9][j]
            for b in range(8):
                MW[7][b] = press0[b] + row[b * C + c] * dp
            journal_rates(Jv, row, T0 + row[8 * C + c] * dp, loads, journal, MW, rates, S)
            for r in range(N_JOURNAL):
                J[S + r, j] = (rates[S + r] - f0[S + r]) / steps[j]
            volume_rate_change(blend, drate, (centre_rate(rates, S, geo, MW) - a_rate0)
                               / par[0])
        pressure_column(j, steps[j], y, fl, topo, par, rho_ref, area_scale, hold, W, cells,
                        GW[0], GW[1], GW[2], S + N_JOURNAL, J, dm, tail, drate)
    for b in range(8):
        MW[7][b] = press0[b]
    yj = y.copy()
    for jc in range(N_JOURNAL):
        col = S + jc
        yj[col] = y[col] + jsteps[jc]
        evaluate_motion(t, yj, tabs, fl, topo, par, rho_ref, boundary, area_scale, hold, W,
                        cells, mot, MW, GW)
        for r in range(n):
            J[r, col] = (W[-1][r] - f0[r]) / jsteps[jc]
        yj[col] = y[col]
    # leave the workspace at the state y
    evaluate_motion(t, y, tabs, fl, topo, par, rho_ref, boundary, area_scale, hold, W, cells,
                    mot, MW, GW)
