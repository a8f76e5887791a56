"""Laminar Couette-Poiseuille gap flow (Eq 180, corrected) for the radial and lateral leakages."""

from __future__ import annotations

import numpy as np

from gearmodel.hydraulics.orifice import nonneg

__all__ = ["conductance_flow", "couette_flow", "gap_conductance", "gap_flow"]


def gap_flow(p_up, p_down, height, length, width, wall_speed, dynamic_viscosity):
    """Laminar Couette-Poiseuille flow through a thin gap (Eq 180, corrected).

    Parameters
    ----------
    p_up, p_down : array_like
        Pressures at the two ends of the gap [Pa]; the flow is positive from ``p_up`` to
        ``p_down``.
    height : array_like
        Gap height ``h`` [m], >= 0 (negative values, i.e. contact, are treated as 0).
    length : array_like
        Gap length ``L`` along the flow [m], > 0.
    width : array_like
        Gap width ``b`` across the flow [m], >= 0.
    wall_speed : array_like
        Speed ``u`` of the moving wall (the other wall is at rest), positive in the direction
        from ``p_up`` to ``p_down`` [m/s].
    dynamic_viscosity : array_like
        ``mu`` [Pa s], > 0.

    Returns
    -------
    ndarray
        ``Q`` [m^3/s].

    Notes
    -----
    Eq 180 of [1] reads ``Q = [-h^3/(12 mu) dp/L + u/2] b``; the correct form is
    ``Q = [-h^3/(12 mu) dp/L + u h/2] b``: ``h^3 dp/(mu L)`` is a flow per unit width [m^2/s]
    while ``u/2`` is a speed [m/s], and the plane Couette flow between a wall at rest and a
    wall moving at ``u`` has the linear profile ``u y/h`` whose flux per unit width is
    ``u h/2``. In Eq 180 ``dp`` is the pressure rise along the flow direction, ``p(L) - p(0)``.
    Here, with ``dp = p_up - p_down``:

    ``Q = b [h^3 (p_up - p_down) / (12 mu L) + u h / 2]``.

    ``Q`` is linear in the pressures (smooth everywhere); note ``Q(p1, p2, u) =
    -Q(p2, p1, -u)``: with ``u != 0`` there is flow at ``dp = 0``. Table 8 gives ``h, b, L, u``
    for the lateral (LL) and journal-bearing (DL, ``u = 0``) leakages.
    """
    return conductance_flow(p_up, p_down, gap_conductance(height, length, width),
                            couette_flow(height, width, wall_speed), dynamic_viscosity)


def gap_conductance(height, length, width):
    """Poiseuille conductance ``h^3 b / (12 L)`` [m^4] of a gap: the flow is
    ``conductance * dp / mu`` (Eq 180 without the wall motion).

    Parameters
    ----------
    height, length, width : array_like
        ``h`` [m] (negative: contact, taken as 0), ``L`` [m] > 0, ``b`` [m] >= 0.
    """
    h = nonneg(height)
    return h ** 3 * np.asarray(width, dtype=float) / (12.0 * np.asarray(length, dtype=float))


def couette_flow(height, width, wall_speed):
    """Couette flow ``u h b / 2`` [m^3/s] of a gap whose one wall moves at ``u`` (Eq 180,
    corrected: see :func:`gap_flow`)."""
    return 0.5 * np.asarray(wall_speed, dtype=float) * nonneg(height) * np.asarray(width, dtype=float)


def conductance_flow(p_up, p_down, conductance, couette, dynamic_viscosity, inertia=None,
                     density=None):
    """Gap flow from its conductance [m^4] and Couette flow [m^3/s]:
    ``Q = conductance (p_up - p_down) / mu + couette`` (Eq 180), the form the simulator
    evaluates with the conductances of the network precomputed per step.

    ``inertia`` [m^2] (with ``density`` [kg/m^3]) adds the entrance and exit losses of a
    short channel (:func:`gearmodel.hydraulics.tip_gap.tip_gap_flow`): the pressure flow
    becomes ``2 G dp / (mu (1 + sqrt(1 + rho X |dp| / mu^2)))``, ``G dp / mu`` where ``X = 0``.
    """
    dp = np.asarray(p_up, dtype=float) - np.asarray(p_down, dtype=float)
    q = conductance * dp / dynamic_viscosity
    if inertia is not None:
        mu = np.asarray(dynamic_viscosity, dtype=float)
        q = 2.0 * q / (1.0 + np.sqrt(1.0 + density * inertia * np.abs(dp) / (mu * mu)))
    return q + couette
