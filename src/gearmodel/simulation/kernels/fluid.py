"""Compiled lookups of the tabulated fluid (:class:`gearmodel.fluid.table.TabulatedFluid`).

Each function is the scalar inner loop of the method it names, on the table's arrays
``(p, L, dL, nu)`` (pressure nodes [Pa], ``ln rho``, ``1/K`` [1/Pa], kinematic viscosity
[m^2/s]); the tests check them against the methods to round-off.
"""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True, error_model="numpy", inline="always")
def right_index(a, x):
    """``np.searchsorted(a, x, side="right") - 1`` of an increasing array by bisection."""
    lo, hi = 0, a.shape[0]
    while lo < hi:
        mid = (lo + hi) >> 1
        if x < a[mid]:
            hi = mid
        else:
            lo = mid + 1
    return lo - 1


@njit(cache=True, error_model="numpy", inline="always")
def cell(p, tp, guess=-1):
    """``(p, i, h, t)``: the pressure clipped to the table, its cell, the cell width [Pa] and
    the position in the cell (``TabulatedFluid._cell``); ``guess``, a cell index from an
    earlier lookup, is tried first (the same cell as the bisection's)."""
    n = tp.shape[0]
    if p < tp[0]:
        p = tp[0]
    elif p > tp[n - 1]:
        p = tp[n - 1]
    if 0 <= guess <= n - 2 and tp[guess] <= p < tp[guess + 1]:
        i = guess
    else:
        i = right_index(tp, p)
    if i < 0:
        i = 0
    if i > n - 2:
        i = n - 2
    h = tp[i + 1] - tp[i]
    return p, i, h, (p - tp[i]) / h


@njit(cache=True, error_model="numpy", inline="always")
def state(p, tp, L, dL, nu, guess=-1):
    """``(rho, K, nu, i)`` at pressure ``p`` [Pa] (``TabulatedFluid.state``): the cubic Hermite
    interpolant of ``ln rho`` with slopes ``1/K``, ``K = 1/L'``, ``nu`` linear; ``i`` is the
    cell, the ``guess`` of the next lookup (see :func:`cell`)."""
    _, i, h, t = cell(p, tp, guess)
    t2, t3 = t * t, t * t * t
    L0, L1, d0, d1 = L[i], L[i + 1], dL[i] * h, dL[i + 1] * h
    Lv = ((2 * t3 - 3 * t2 + 1) * L0 + (t3 - 2 * t2 + t) * d0 + (-2 * t3 + 3 * t2) * L1
          + (t3 - t2) * d1)
    dLv = ((6 * t2 - 6 * t) * L0 + (3 * t2 - 4 * t + 1) * d0 + (-6 * t2 + 6 * t) * L1
           + (3 * t2 - 2 * t) * d1) / h
    return math.exp(Lv), 1.0 / dLv, nu[i] * (1.0 - t) + nu[i + 1] * t, i


@njit(cache=True, error_model="numpy", inline="always")
def pressure(rho, tp, L, dL, guess=-1):
    """Pressure [Pa] of a density [kg/m^3] (``TabulatedFluid.pressure`` with its three Newton
    steps and its laws beyond the table); ``guess``, a cell to try first (``ln rho``
    increases along the table: the cell of the pressure is the cell of the density)."""
    Lr = math.log(max(rho, 1e-300))
    n = L.shape[0]
    if 0 <= guess <= n - 2 and L[guess] <= Lr < L[guess + 1]:
        i = guess
    else:
        i = right_index(L, Lr)
    i = min(max(i, 0), n - 2)
    p0, p1 = tp[i], tp[i + 1]
    h = p1 - p0
    L0, L1 = L[i], L[i + 1]
    dLc = L1 - L0
    d0, d1 = dL[i] * h, dL[i + 1] * h
    u = min(max((Lr - L0) / dLc, 0.0), 1.0)
    u2, u3 = u * u, u * u * u
    t = (-2 * u3 + 3 * u2) + ((u3 - 2 * u2 + u) * dLc / d0 + (u3 - u2) * dLc / d1)
    t = min(max(t, 0.0), 1.0)
    for _ in range(3):
        t2, t3 = t * t, t * t * t
        g = ((2 * t3 - 3 * t2 + 1) * L0 + (t3 - 2 * t2 + t) * d0 + (-2 * t3 + 3 * t2) * L1
             + (t3 - t2) * d1 - Lr)
        dg = (6 * t2 - 6 * t) * (L0 - L1) + (3 * t2 - 4 * t + 1) * d0 + (3 * t2 - 2 * t) * d1
        t = min(max(t - g / (dg if dg > 0.0 else 1.0), 0.0), 1.0)
    p = p0 + t * h
    if Lr < L[0]:
        K0 = 1.0 / dL[0]
        p = tp[0] * math.exp(min(K0 * (Lr - L[0]) / tp[0], 0.0))
    elif Lr > L[n - 1]:
        p = tp[n - 1] + (1.0 / dL[n - 1]) * (Lr - L[n - 1])
    return p
