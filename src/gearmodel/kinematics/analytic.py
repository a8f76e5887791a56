"""Analytical kinematic flow of involute external gear pumps (Chapter 4, Eqs 98-127, 157).

Flows are normalised by ``m^2 b omega`` and lengths by ``m`` (Table 13) unless a function
takes a module and width; ``u`` is the distance from the pitch point to the contact point
that bounds the volume-decreasing chambers.
"""

from __future__ import annotations

import numpy as np

from gearmodel.meshing.contact import backlash_interval_half, base_pitch


def bonacini_flow(outer_radius, pitch_radius, u):
    """Instantaneous flow ``Q/(b omega) = r_a^2 - r_p^2 - u^2`` (Eq 98, ERRATA E21)."""
    return outer_radius ** 2 - pitch_radius ** 2 - np.asarray(u) ** 2


def contact_half_range(alpha_d, alpha_c, dual_flank=True):
    """Half range of ``u``: ``d*`` (Eq 121) for dual flank, ``gamma_d/2`` (Eq 99) single flank."""
    if dual_flank:
        return backlash_interval_half(alpha_d, alpha_c)
    return 0.5 * base_pitch(alpha_d) * np.ones_like(np.asarray(alpha_c, dtype=float))


def mean_flow(outer_radius, pitch_radius, alpha_d, alpha_c, dual_flank=True):
    """Mean kinematic flow ``Q_mean / (m^2 b omega)`` (Eqs 102, 126).

    ``r_a^2 - r_p^2 - d^2/3`` with ``d`` the half range of ``u``: ``d*`` of Eq 121 for dual
    flank (Eq 126; ``gamma/4`` for symmetric gears, Eq 102) and ``gamma_d/2`` for single
    flank (Eq 102). ``pitch_radius`` is the operating pitch radius (``r'_p`` in dual flank).
    """
    d = contact_half_range(alpha_d, alpha_c, dual_flank)
    return outer_radius ** 2 - pitch_radius ** 2 - d * d / 3.0


def flow_peak_to_peak(alpha_d, alpha_c, dual_flank=True):
    """Peak-to-peak kinematic flow ``delta / (m^2 b omega) = d^2`` (Eqs 103-104, 127)."""
    d = contact_half_range(alpha_d, alpha_c, dual_flank)
    return d * d


def non_uniformity(outer_radius, pitch_radius, alpha_d, alpha_c, dual_flank=True):
    """Flow non-uniformity ``delta / Q_mean`` [-] (OF1, Eqs 127/126)."""
    return (flow_peak_to_peak(alpha_d, alpha_c, dual_flank)
            / mean_flow(outer_radius, pitch_radius, alpha_d, alpha_c, dual_flank))


def helical_flow_offset(helix_angle, width_over_module, alpha_d, alpha_c, dual_flank=True):
    """Reduction of the normalised mean flow by the helix (Eq 157), ``/(m^2 b omega)``.

    ``(tan(beta) H/m)^2 c / 12``; for symmetric gears ``c = cos^2(alpha)`` as in Eq 157.

    Notes
    -----
    Eq 157 is derived for symmetric gears, ``u(z) = u0 + tan(beta) cos(alpha) z``. For an
    asymmetric dual-flank pair the bounding contact alternates between the coast flank (a
    fraction ``cos(alpha_d)/(cos(alpha_d)+cos(alpha_c))`` of the time, slope
    ``tan(beta) cos(alpha_c)``) and the drive flank; the time-averaged squared slope is
    ``tan^2(beta) cos(alpha_d) cos(alpha_c)``, which reduces to Eq 157 when the angles are
    equal. Single flank uses the drive flank only, ``cos^2(alpha_d)``. Valid while Eqs
    160/161 hold; beyond them it remains the estimate the dissertation recommends.
    """
    t = np.tan(helix_angle) * width_over_module
    c = np.cos(alpha_d) * np.cos(alpha_c) if dual_flank else np.cos(alpha_d) ** 2
    return t * t * c / 12.0


def helical_flow_is_exact(contact_ratio, helix_contact_ratio, dual_flank=True):
    """Validity of Eq 157: a contact bounds the chambers on every section (Eqs 158-161).

    ``CR_p - CR_helix >= 1`` for single flank (Eq 160) and ``>= 0.5`` for dual flank
    (Eq 161). Beyond it Eq 157 remains a close estimate (Figure 90).
    """
    return np.asarray(contact_ratio) - np.asarray(helix_contact_ratio) >= (0.5 if dual_flank else 1.0)


def displacement(outer_radius, pitch_radius, alpha_d, alpha_c, module, width,
                 dual_flank=True, helix_angle=0.0):
    """Kinematic displacement per revolution [m^3/rev] for module and width in metres.

    ``V = 2 pi m^2 b (Q_mean/(m^2 b omega) - helical offset)`` (Eqs 102, 126, 157).
    """
    q = mean_flow(outer_radius, pitch_radius, alpha_d, alpha_c, dual_flank)
    q = q - helical_flow_offset(helix_angle, width / module, alpha_d, alpha_c, dual_flank)
    return 2.0 * np.pi * module * module * width * q


def flow_over_pitch(outer_radius, pitch_radius, alpha_d, alpha_c, teeth, dual_flank=True,
                    n=400):
    """Kinematic flow over one angular pitch ``2 pi / N`` (Eq 125, ERRATA E22).

    Returns
    -------
    angle : ndarray, shape (n,)
        Gear rotation from the instant the coast contact passes the pitch point [rad].
    flow : ndarray, shape (n,)
        ``Q / (m^2 b omega)``.

    Notes
    -----
    Eq 125's leading ``N omega`` is ``H omega`` (E22). The coast contact moves along its line
    of action at ``r_bc omega`` and bounds the chambers while ``|u| <= d*``, i.e. for a gear
    rotation ``2 d*/r_bc``; the drive contact then takes over for ``2 d*/r_bd``; together
    they span one pitch ``2 pi/N`` (Eq 120). Single flank: only the drive contact, ``u``
    running over ``[-gamma_d/2, gamma_d/2]``.
    """
    z = float(teeth)
    pitch = 2.0 * np.pi / z
    angle = np.linspace(0.0, pitch, n, endpoint=False)
    rbd = z / 2.0 * np.cos(alpha_d)
    rbc = z / 2.0 * np.cos(alpha_c)
    if dual_flank:
        d = backlash_interval_half(alpha_d, alpha_c)
        t_c = 2.0 * d / rbc
        phase = np.mod(angle + d / rbc, pitch)       # start of the coast interval at -d*
        u = np.where(phase < t_c, -d + rbc * phase, -d + rbd * (phase - t_c))
    else:
        g = 0.5 * base_pitch(alpha_d)
        u = -g + rbd * np.mod(angle + g / rbd, pitch)
    return angle, bonacini_flow(outer_radius, pitch_radius, u)
