"""Kinematic flow with the relief-groove porting of Section 4.4 (Eqs 128-148).

The relief grooves decide at which angle a displacement chamber switches from the delivery to
the suction port, and so which contact point bounds the volume-decreasing chambers: the
delivery-reduction ratio ``eta`` runs from the maximum-delivery porting (``eta = 0``, switch
at the minimum-volume angle) to the minimum-delivery porting (``eta = 1``, switch at the end of
the tooth-flank sealing). Lengths in module units, flows normalised by ``m^2 b omega`` (Table 13).
"""

from __future__ import annotations

import numpy as np

from gearmodel.kinematics.analytic import bonacini_flow
from gearmodel.meshing.contact import (
    action_to_mate_tip,
    action_to_working_start,
    base_pitch,
)


def secondary_contact_ratio(pitch_radius, base_radius_coast, start_radius_coast, outer_radius,
                            alpha_c):
    """Contact ratio on the secondary (coast) line of action ``CR_s`` (Section 4.4.3).

    ``CR_s = min(L1c, L2c) / gamma_c`` with the coast lengths of Eqs 26-27 and
    ``gamma_c = pi m cos(alpha_c)``. Eq 142, ``CR_s > cos(alpha_d)/(cos(alpha_d) +
    cos(alpha_c))``, is then the backlash check ``BC > 1`` of Eq 25.
    """
    half = np.minimum(action_to_working_start(pitch_radius, base_radius_coast, start_radius_coast),
                      action_to_mate_tip(pitch_radius, base_radius_coast, outer_radius))
    return 2.0 * half / base_pitch(alpha_c)


def delimiting_point_single_flank(phase, teeth, alpha_d, contact_ratio, eta=0.0):
    """``u`` over one pitch for single-flank contact and groove ratio ``eta`` (Eqs 129, 135, 137).

    Parameters
    ----------
    phase : array_like
        Gear rotation within the pitch, ``omega (t - T)`` in ``[0, 2 pi / N)`` [rad].
    teeth, alpha_d, contact_ratio : float
        ``N``, drive pressure angle [rad], primary contact ratio ``CR_p``.
    eta : float
        Delivery-reduction ratio in [0, 1].

    Notes
    -----
    ``u = -(gamma_d / 2) [1 + (CR_p - 1) eta] + (N/2) cos(alpha_d) omega (t - T)`` (Eq 137);
    ``eta = 0`` is Eq 129, ``eta = 1`` Eq 135.
    """
    g = base_pitch(alpha_d)
    return -0.5 * g * (1.0 + (contact_ratio - 1.0) * eta) + 0.5 * teeth * np.cos(alpha_d) * np.asarray(phase)


def mean_flow_single_flank(outer_radius, center_distance, alpha_d, contact_ratio, eta=0.0):
    """Mean flow ``Q/(m^2 b omega)`` of a single-flank pump with groove ratio ``eta`` (Eq 140).

    ``r_a^2 - i^2/4 - gamma_d^2 [1 + 3 (CR_p - 1)^2 eta^2] / 12``.
    """
    g = base_pitch(alpha_d)
    e = (contact_ratio - 1.0) * eta
    return outer_radius ** 2 - center_distance ** 2 / 4.0 - g * g * (1.0 + 3.0 * e * e) / 12.0


def dual_flank_switch_parameters(alpha_d, alpha_c, cr_p, cr_s, eta1=0.0, eta2=0.0):
    """``C1, C2`` of Eq 148 (delivery-reduction ratios ``eta1``, ``eta2`` of V1 and V2).

    Notes
    -----
    Eq 148 of [1] reads ``C2 := CR_s eta_s + ...``; ``eta_s`` is ``eta_2`` (ERRATA E22).
    """
    cd, cc = np.cos(alpha_d), np.cos(alpha_c)
    c1 = cr_p * eta1 + (1.0 - eta1) * cc / (cd + cc)
    c2 = cr_s * eta2 + (1.0 - eta2) * cd / (cd + cc)
    return c1, c2


def delimiting_point_dual_flank(phase, teeth, alpha_d, alpha_c, cr_p, cr_s, eta1=0.0, eta2=0.0):
    """``u`` over one pitch for dual-flank contact with groove ratios (Eqs 144, 146, 147).

    ``phase`` is ``omega (t - T)`` measured from the start of the drive interval, in
    ``[0, 2 pi / N)``. The drive contact bounds the chambers for a rotation
    ``(pi/N)(C1 + 1 - C2)``, ``u = -(pi/2) cos(alpha_d) C1 + (N/2) cos(alpha_d) phi``; then the
    coast contact for ``(pi/N)(C2 - C1 + 1)``, ``u = -(pi/2) cos(alpha_c) C2 + (N/2)
    cos(alpha_c) phi'``. With ``eta1 = eta2 = 0`` this is Eq 125 (``u`` in ``[-d*, d*]``).
    Valid for ``|C1 - C2| < 1`` (Section 4.4.3).
    """
    c1, c2 = dual_flank_switch_parameters(alpha_d, alpha_c, cr_p, cr_s, eta1, eta2)
    phase = np.asarray(phase, dtype=float)
    t_drive = np.pi / teeth * (c1 + 1.0 - c2)
    u_drive = -0.5 * np.pi * np.cos(alpha_d) * c1 + 0.5 * teeth * np.cos(alpha_d) * phase
    u_coast = (-0.5 * np.pi * np.cos(alpha_c) * c2
               + 0.5 * teeth * np.cos(alpha_c) * (phase - t_drive))
    return np.where(phase < t_drive, u_drive, u_coast)


def groove_flow_over_pitch(outer_radius, pitch_radius, teeth, alpha_d, alpha_c, cr_p,
                           cr_s=None, eta1=0.0, eta2=0.0, dual_flank=True, n=2000):
    """Flow ``Q/(m^2 b omega)`` over one pitch with groove porting (Eqs 128 with 137 or 147).

    Returns ``(phase, flow)`` at the ``n`` midpoints of an even split of ``[0, 2 pi / N)`` (so
    that the sample mean is the mean flow to ``O(1/n^2)``); single flank uses ``eta1``.
    """
    phase = (np.arange(n) + 0.5) * (2.0 * np.pi / teeth / n)
    if dual_flank:
        u = delimiting_point_dual_flank(phase, teeth, alpha_d, alpha_c, cr_p, cr_s, eta1, eta2)
    else:
        u = delimiting_point_single_flank(phase, teeth, alpha_d, cr_p, eta1)
    return phase, bonacini_flow(outer_radius, pitch_radius, u)
