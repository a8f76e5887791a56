"""Compiled flow laws of the network's connections: the scalar inner loops of
:func:`gearmodel.hydraulics.orifice.orifice_flow`,
:func:`~gearmodel.hydraulics.orifice.choked_orifice_flow` (Eqs 177-179, 187-190) and
:func:`gearmodel.hydraulics.gap.conductance_flow` (Eq 180 with the tip channel's entrance and
exit losses). Same operation order as the numpy forms; the tests check them to round-off.
"""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True, error_model="numpy")
def jet(dp, rho, dh, nu, cq_max, lambda_crit):
    """``(c_q, u)``: the discharge coefficient of Eqs 178-179 and the Bernoulli speed
    ``sqrt(2 |dp| / rho)`` [m/s] of Eq 187."""
    u = math.sqrt(abs(dp)) * math.sqrt(2.0 / rho)
    lam = max(dh, 0.0) * u / nu
    return cq_max * math.tanh(2.0 * lam / lambda_crit), u


@njit(cache=True, error_model="numpy")
def sign(x):
    return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else 0.0)


@njit(cache=True, error_model="numpy")
def orifice_flow(pu, pd, area, rho, dh, nu, cq_max, lambda_crit):
    """Volume flow [m^3/s] of the modified orifice (Eq 177), positive from ``pu`` to ``pd``."""
    dp = pu - pd
    cq, u = jet(dp, rho, dh, nu, cq_max, lambda_crit)
    return sign(dp) * max(area, 0.0) * (cq * u)


@njit(cache=True, error_model="numpy")
def power(x, n):
    """``x ** n`` of ``0 <= x <= 1``; by repeated squaring for the default ``n = 16``."""
    if n == 16.0:
        x = x * x
        x = x * x
        x = x * x
        return x * x
    return x ** n


@njit(cache=True, error_model="numpy")
def smooth_min(a, b, c, sharpness):
    """``(a^-n + b^-n + c^-n)^(-1/n)`` of non-negative ``a, b, c`` (the hard minimum for an
    infinite ``n``), evaluated as in :func:`gearmodel.hydraulics.orifice.smooth_min`: ``m (sum
    (m / x_i)^n)^(-1/n)`` with the hard minimum ``m``; a sum of exactly 1 (the other two
    terms below round-off, an unchoked jet) returns ``m``."""
    a, b, c = max(a, 0.0), max(b, 0.0), max(c, 0.0)
    m = min(min(a, b), c)
    if math.isinf(sharpness):
        return m
    ra = power(m / a, sharpness) if a > 0.0 else 1.0
    rb = power(m / b, sharpness) if b > 0.0 else 1.0
    rc = power(m / c, sharpness) if c > 0.0 else 1.0
    total = ra + (rb + rc)
    if total == 1.0:
        return m
    return m * total ** (-1.0 / sharpness)


@njit(cache=True, error_model="numpy")
def choked_orifice_flow(pu, pd, area, rho, dh, nu, c_up, c_down, cq_max, lambda_crit,
                        sharpness):
    """Orifice flow [m^3/s] with the jet speed capped at the chambers' speeds of sound
    ``c_up``, ``c_down`` [m/s] by the smooth minimum (Eqs 187-190)."""
    dp = pu - pd
    cq, u = jet(dp, rho, dh, nu, cq_max, lambda_crit)
    return sign(dp) * max(area, 0.0) * smooth_min(cq * u, c_up, c_down, sharpness)


@njit(cache=True, error_model="numpy")
def conductance_flow(pu, pd, G, couette, mu, X, rho):
    """Gap flow [m^3/s]: ``G dp / mu`` (Eq 180), with the inertia factor ``X`` [m^2] of the
    entrance and exit losses ``2 G dp / (mu (1 + sqrt(1 + rho X |dp| / mu^2)))``, plus the
    Couette flow ``couette`` [m^3/s]."""
    dp = pu - pd
    q = G * dp / mu
    if X != 0.0:
        q = 2.0 * q / (1.0 + math.sqrt(1.0 + rho * X * abs(dp) / (mu * mu)))
    return q + couette
