"""Numerical kinematic flow from the displacement-chamber area curves (Section 4.1, Eqs 78-92).

Flows are ``Q / (b omega)`` in module units squared per radian, i.e. normalised as in
:mod:`gearmodel.kinematics.analytic` (``Q / (m^2 b omega)``), so they compare directly with
:func:`gearmodel.kinematics.analytic.mean_flow` and :func:`~gearmodel.kinematics.analytic.flow_peak_to_peak`.
Derivatives are central differences on the periodic angular grid (Section 4.2).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gearmodel.kinematics.ripple import ripple
from gearmodel.meshing.contact import DUAL_FLANK_BACKLASH

__all__ = ["FlowResult", "kinematic_flow", "ripple_harmonic", "central_difference", "refined_extremum"]


def central_difference(values, step):
    """Periodic central difference ``(f[i+1] - f[i-1]) / (2 h)`` along axis 0."""
    v = np.asarray(values, dtype=float)
    return (np.roll(v, -1, axis=0) - np.roll(v, 1, axis=0)) / (2.0 * step)


def refined_extremum(q, sign=+1):
    """Maximum (``sign = +1``) or minimum (``-1``) of a periodic sampled signal between samples.

    Around the extreme sample ``i`` two quadratics are fitted, through samples ``i-4..i-2``
    and ``i+2..i+4``; these are free of the central-difference smearing of a kink lying in
    ``(i-1, i+1)``. If their slopes at ``i`` differ by more than ten times their curvature
    the extremum is a kink, taken where the two quadratics meet (the root nearest ``i`` in
    ``[-2, 2]``); otherwise it is smooth and taken at the vertex of the parabola through
    ``i-1, i, i+1``. Falls back to the sample when neither applies.
    """
    v = sign * np.asarray(q, dtype=float)
    i = int(np.argmax(v))
    win = np.take(v, np.arange(i - 4, i + 5), mode="wrap")
    left = np.polyfit([-4.0, -3.0, -2.0], win[0:3], 2)
    right = np.polyfit([2.0, 3.0, 4.0], win[6:9], 2)
    d_left, d_right = left[1], right[1]                  # slopes at 0
    curv = max(abs(2.0 * left[0]), abs(2.0 * right[0]))
    best = v[i]
    if d_left - d_right > 10.0 * curv + 1e-12 * max(abs(v[i]), 1.0):
        roots = np.roots(left - right)
        roots = roots[np.isreal(roots)].real
        roots = roots[np.abs(roots) <= 2.0]
        if roots.size:
            x = roots[np.argmin(np.abs(roots))]
            best = max(best, float(np.polyval(left, x)))
    else:
        c = np.polyfit([-1.0, 0.0, 1.0], win[3:6], 2)
        if c[0] < 0.0 and abs(c[1] / (2.0 * c[0])) <= 1.0:
            best = max(best, float(np.polyval(c, -c[1] / (2.0 * c[0]))))
    return sign * best


@dataclass
class FlowResult:
    """Numerical kinematic flow over one revolution (``Q / (m^2 b omega)``).

    Attributes
    ----------
    phi : ndarray (n,)
    q_in, q_out : ndarray (n,)
        Inlet and outlet flows (Eqs 83/84 or 87/88, per pair as selected).
    single : ndarray (n, N) of bool
        Pairs booked with the single-flank grouping (Eqs 85-88) at each step.
    """

    phi: np.ndarray
    q_in: np.ndarray
    q_out: np.ndarray
    single: np.ndarray

    @property
    def mean(self):
        """Mean outlet flow."""
        return float(np.mean(self.q_out))

    @property
    def peak_to_peak(self):
        """Outlet flow ``max - min``."""
        return float(np.ptp(self.q_out))

    @property
    def peak_to_peak_refined(self):
        """Outlet flow ``max - min`` with the extrema located between the samples.

        The single-flank flow (and the dual-flank one at the contact switches) has kinks
        where the sealing contact changes teeth; the sampled extremum misses a kink lying
        between two samples by up to one step times the slope (2 % of the peak-to-peak per
        step for Ref 1 at 3600 steps; the error depends on where the grid falls, not on its
        size). See :func:`refined_extremum`.
        """
        return refined_extremum(self.q_out, +1) - refined_extremum(self.q_out, -1)

    @property
    def balance_error(self):
        """``max |Q_in - Q_out|`` (Eq 89)."""
        return float(np.max(np.abs(self.q_in - self.q_out)))

    def displacement(self, module, width):
        """Displacement per revolution [m^3/rev] for module and width in metres."""
        return 2.0 * np.pi * module * module * width * self.mean


def kinematic_flow(result, mode="auto", eps=DUAL_FLANK_BACKLASH):
    """Kinematic flow from a :class:`gearmodel.chambers.results.ChamberResult` (Section 4.1).

    Parameters
    ----------
    result : ChamberResult
    mode : {"auto", "dual", "single"}
        ``dual``: Eqs 83-84 for every pair; ``single``: Eqs 87-88 (DC1 + DC2 of a pair
        summed) for every pair; ``auto``: per pair and step, single flank where the mid
        segment (the backlash, Section 4.1) is longer than ``eps`` and the two derivatives
        have opposite signs (Eq 90), dual flank otherwise.
    eps : float
        Backlash threshold [m] (3 um in the text); divided by the module when known,
        otherwise taken in module units.

    Returns
    -------
    FlowResult

    Notes
    -----
    The variable areas count on their own side: ``Q_in = sum(V_dot > 0) + V_dot_var,in`` and
    ``Q_out = -sum(V_dot <= 0) - V_dot_var,out`` (Eqs 83/84, 87/88). A pair whose DCs are both
    undeformed has zero derivatives and contributes nothing in either grouping.
    """
    phi = result.phi
    h = phi[1] - phi[0]
    d1 = central_difference(result.area1, h)
    d2 = central_difference(result.area2, h)
    dvin = central_difference(result.var_in, h)
    dvout = central_difference(result.var_out, h)
    m = result.geometry.module
    eps_mu = eps / m if m is not None else eps
    if mode == "dual":
        single = np.zeros_like(d1, dtype=bool)
    elif mode == "single":
        single = np.ones_like(d1, dtype=bool)
    elif mode == "auto":
        mid = np.nan_to_num(result.mid, nan=0.0)
        single = (mid > eps_mu) & (d1 * d2 < 0.0)
    else:
        raise ValueError(f"mode must be 'auto', 'dual' or 'single', not {mode!r}")
    s = d1 + d2
    pos_d = np.maximum(d1, 0.0) + np.maximum(d2, 0.0)
    neg_d = np.minimum(d1, 0.0) + np.minimum(d2, 0.0)
    pos = np.where(single, np.maximum(s, 0.0), pos_d).sum(axis=1)
    neg = np.where(single, np.minimum(s, 0.0), neg_d).sum(axis=1)
    q_in = pos + dvin
    q_out = -neg - dvout
    return FlowResult(phi, q_in, q_out, single)


def ripple_harmonic(q):
    """Dominant ripple harmonic per revolution of a flow sampled over one revolution."""
    return ripple(q).dominant
