"""The network's angle tables at one shaft angle, compiled: the inner loop of
:meth:`gearmodel.network.network.Network.at` (cubic Hermite volumes with their exact
derivative, CCHGP whole-space relabels, the volume floor, monotone cubic orifice areas with
their onset / closing laws and Rule 2 switch steps, linear gap conductances, Couette and
inertia factors, the Rule 2 relabel rates). :func:`pack_network` lays the tables out once per
network; the tests check :func:`geometry` against ``Network.at`` to round-off.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

TWO_PI = 2.0 * math.pi


def pack_network(net):
    """The tables of ``net`` as the tuple :func:`geometry` reads: contiguous float arrays
    (n, .), absent tables as their neutral values (NaN ramps and switches, zero inertia and
    relabels, no flips)."""
    n, S = net.volume.shape
    co, cg = net.o_area.shape[1], net.g_cond.shape[1]
    f = np.ascontiguousarray
    on, off, p_on, p_off = net.o_ramps
    nan_o = np.full((n, co), np.nan)
    return (f(net.volume, dtype=float), f(net.rate, dtype=float), f(net.o_area, dtype=float),
            f(net.o_slope, dtype=float), f(on, dtype=float), f(off, dtype=float),
            f(p_on, dtype=float), f(p_off, dtype=float), f(net.o_dh, dtype=float),
            f(net.o_switch, dtype=float) if net.o_switch is not None else nan_o,
            f(net.g_cond, dtype=float), f(net.g_couette, dtype=float),
            f(net.g_inertia, dtype=float) if net.g_inertia is not None else np.zeros((n, cg)),
            f(net.relabel, dtype=float) if net.relabel is not None else np.zeros((n, S)),
            f(net.relabel_port, dtype=np.int64) if net.relabel_port is not None
            else np.zeros((n, S), dtype=np.int64),
            f(net.flip, dtype=np.int64) if net.flip is not None
            else np.full((n, S), -1, dtype=np.int64),
            float(net.volume_floor))


@njit(cache=True, error_model="numpy")
def geometry(phi, tabs, vol, rate, area, dh, G, Cou, X, R, Rport):
    """Fill the node volumes [m^3] and rates [m^3/rad], orifice areas [m^2] and hydraulic
    diameters [m], gap conductances [m^4], Couette factors [m^3] and inertia factors [m^2],
    and the Rule 2 relabel rates [m^3/rad] with their ports, at shaft angle ``phi`` [rad]."""
    (volume, rate_t, o_area, o_slope, r_on, r_off, p_on, p_off, o_dh, o_switch, g_cond,
     g_cou, g_in, relabel, relabel_port, flip, floor) = tabs
    n = volume.shape[0]
    h = TWO_PI / n
    x = np.mod(phi, TWO_PI) * (n / TWO_PI)
    fx = math.floor(x)
    i0 = int(fx) % n
    i1 = (i0 + 1) % n
    w = x - fx
    w2, w3 = w * w, w * w * w
    hv0, hd0, hv1, hd1 = 2 * w3 - 3 * w2 + 1, w3 - 2 * w2 + w, -2 * w3 + 3 * w2, w3 - w2
    dv0, dd0 = 6 * w2 - 6 * w, 3 * w2 - 4 * w + 1
    dv1, dd1 = -6 * w2 + 6 * w, 3 * w2 - 2 * w
    for s in range(volume.shape[1]):
        v0, v1 = volume[i0, s], volume[i1, s]
        d0, d1 = rate_t[i0, s] * h, rate_t[i1, s] * h
        vv = hv0 * v0 + hd0 * d0 + hv1 * v1 + hd1 * d1
        rr = (dv0 * v0 + dd0 * d0 + dv1 * v1 + dd1 * d1) / h
        fl = flip[i0, s]
        if fl != -1:
            vv = v0 * (1.0 - w) + v1 * w
            rr = (v1 - v0) / h
        if vv < floor:
            vv = floor
            rr = 0.0
        vol[s], rate[s] = vv, rr
        R[s] = relabel[i0, s] * (1.0 - w) + relabel[i1, s] * w
        Rport[s] = relabel_port[i0, s] if w < 0.5 else relabel_port[i1, s]
        if fl >= 0:
            R[s] = rr
            Rport[s] = fl
    for c in range(o_area.shape[1]):
        a0, a1 = o_area[i0, c], o_area[i1, c]
        ar = hv0 * a0 + hd0 * o_slope[i0, c] + hv1 * a1 + hd1 * o_slope[i1, c]
        x_on, x_off = r_on[i0, c], r_off[i0, c]
        if not math.isnan(x_on):
            ar = a1 * min(max((w - x_on) / (1.0 - x_on), 0.0), 1.0) ** p_on[i0, c]
        elif not math.isnan(x_off):
            ar = a0 * min(max((x_off - w) / x_off, 0.0), 1.0) ** p_off[i0, c]
        d = o_dh[i0, c] * (1.0 - w) + o_dh[i1, c] * w
        ws = o_switch[i0, c]
        if not math.isnan(ws):
            # a jump at the Rule 2 switch: each side continues its own neighbouring cell
            if w < ws:
                ar = max(a0 + (a0 - o_area[(i0 - 1) % n, c]) * w, 0.0)
                d = o_dh[i0, c]
            else:
                ar = max(a1 - (o_area[(i1 + 1) % n, c] - a1) * (1.0 - w), 0.0)
                d = o_dh[i1, c]
        area[c], dh[c] = ar, d
    for g in range(g_cond.shape[1]):
        G[g] = g_cond[i0, g] * (1.0 - w) + g_cond[i1, g] * w
        Cou[g] = g_cou[i0, g] * (1.0 - w) + g_cou[i1, g] * w
        X[g] = g_in[i0, g] * (1.0 - w) + g_in[i1, g] * w
