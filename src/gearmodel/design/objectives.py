"""Objective functions of the involute profile optimisation (Section 8.1.2, Eqs 303-306)."""

from __future__ import annotations

import numpy as np

from gearmodel.kinematics.analytic import flow_peak_to_peak, mean_flow
from gearmodel.meshing.contact import DUAL_FLANK_BACKLASH, backlash, single_flank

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


def robust_of1(outer_radius, pitch_radius, teeth, profile_shift, alpha_d, alpha_c, tolerance,
               module, samples=5, eps=None):
    """Worst OF1 over the centre distances ``[a_dual_flank, a_dual_flank + tolerance]``.

    Parameters
    ----------
    outer_radius, pitch_radius : array_like (n,)
        ``r_a`` and the dual-flank pitch radius ``r'_p`` (Eq 68) [module units].
    teeth : int
    profile_shift, alpha_d, alpha_c : array_like (n,)
        [module units], [rad].
    tolerance : float
        Centre-distance tolerance above the dual-flank distance [m].
    module : float
        [m] (converts the tolerance and the backlash threshold of Eq 90).
    samples : int
        Centre distances sampled in the band, both ends included.
    eps : float, optional
        Backlash threshold of single-flank contact [m] (default that of Eq 90).

    Returns
    -------
    worst : ndarray (n,)
        ``max_a OF1(a)``: at ``a = 2 r'_p`` OF1 of Eq 303 in dual flank; where the backlash
        on ``r_w = a / 2`` exceeds the threshold, the single-flank OF1 with the operating pitch
        radius ``a / 2`` (``u`` over the base pitch, Eqs 99, 102-104), else dual flank.
    single : ndarray of bool (n,)
        Whether the contact mode changes (to single flank) within the band.

    Notes
    -----
    A pump built at the nominal dual-flank distance and assembled a few microns wider runs
    single flank as soon as backlash appears: its ripple changes character (one contact per
    pitch instead of two) and its mean flow falls with ``r_w^2``. Vectorized over designs.
    """
    ra = np.asarray(outer_radius, dtype=float)[:, None]
    rw = np.asarray(pitch_radius, dtype=float)[:, None]
    x = np.asarray(profile_shift, dtype=float)[:, None]
    ad = np.asarray(alpha_d, dtype=float)[:, None]
    ac = np.asarray(alpha_c, dtype=float)[:, None]
    steps = np.linspace(0.0, float(tolerance) / float(module), max(int(samples), 2))[None, :]
    a = 2.0 * rw + steps
    with np.errstate(all="ignore"):
        j = backlash(a, int(teeth), x, ad, ac)
        single = single_flank(j, module, DUAL_FLANK_BACKLASH if eps is None else eps)
        single[:, 0] = False                    # the nominal pair is the dual-flank one
        dual = _capped_ratio(flow_peak_to_peak(ad, ac, True),
                             mean_flow(ra, 0.5 * a, ad, ac, True))
        one = _capped_ratio(flow_peak_to_peak(ad, ac, False),
                            mean_flow(ra, 0.5 * a, ad, ac, False))
    of1 = np.where(single, one, dual)
    of1 = np.where(np.isfinite(of1), of1, OBJECTIVE_CAP)
    return of1.max(axis=1), single.any(axis=1)
