"""Objective functions of the involute profile optimisation (Section 8.1.2, Eqs 303-306)."""

from __future__ import annotations

import numpy as np

from gearmodel.kinematics.analytic import flow_peak_to_peak, mean_flow

#: objective values are capped here, so that designs with no displacement stay finite
OBJECTIVE_CAP = 1e6


def pump_volume(outer_radius, pitch_radius):
    """Bounding-box volume of the gear pair ``V_pump/(m^2 b) = 4 r_a (r'_p + r_a)`` (Eq 305)."""
    return 4.0 * outer_radius * (pitch_radius + outer_radius)


def _capped_ratio(num, den):
    with np.errstate(divide="ignore", invalid="ignore"):
        val = num / den
    return np.where((den > 0) & np.isfinite(val), np.minimum(val, OBJECTIVE_CAP), OBJECTIVE_CAP)


def of1_non_uniformity(outer_radius, pitch_radius, alpha_d, alpha_c):
    """OF1: flow non-uniformity ``delta/Q_mean`` of a dual-flank pair (Eq 303).

    Notes
    -----
    Eq 303 of [1] has a lone ``cos(alpha)`` in one denominator; it is ``cos(alpha_c)``:
    ``OF1 = (pi K)^2 / (4 r_a^2 - 4 r'_p^2 - (pi K)^2/3)``, ``K = cos(alpha_d) cos(alpha_c) /
    (cos(alpha_d) + cos(alpha_c))`` with the design angles (ERRATA E11). This is Eq 127
    divided by Eq 126. Capped at :data:`OBJECTIVE_CAP` where the mean flow is not positive.
    """
    return _capped_ratio(flow_peak_to_peak(alpha_d, alpha_c),
                         mean_flow(outer_radius, pitch_radius, alpha_d, alpha_c))


def of2_volume_per_displacement(outer_radius, pitch_radius, alpha_d, alpha_c):
    """OF2: pump volume per specific displacement ``V_pump/Q_mean`` (Eq 306).

    Notes
    -----
    Eq 306 of [1] prints ``+ r'_p^2`` in the denominator; the mean flow of Eq 126 has
    ``- r'_p^2`` (ERRATA E12): ``OF2 = 4 r_a (r'_p + r_a) / (r_a^2 - r'_p^2 - (pi K)^2/12)``.
    """
    return _capped_ratio(pump_volume(outer_radius, pitch_radius),
                         mean_flow(outer_radius, pitch_radius, alpha_d, alpha_c))
