"""Meshing of two identical involute gears (Sections 2.1.3 and 2.4.1, Eqs 19-28, 64-70).

Lengths in module units, angles in radians, arrays broadcast over designs. The drive flank is
the flank with base radius ``r_bd = z/2 cos(alpha_d)``, the coast flank ``r_bc``.
"""

from __future__ import annotations

import numpy as np

from gearmodel.profiles.involute import inv, inv_of_radius, tooth_thickness_angle

_NEWTON_STEPS = 12

#: backlash [m] above which a pair runs in single-flank contact (Eq 90 text: eps = 3 um)
DUAL_FLANK_BACKLASH = 3e-6


def _tan_at(radius, base):
    return np.sqrt(np.maximum(radius * radius - base * base, 0.0)) / base


def dual_flank_pitch_radius(teeth, profile_shift, alpha_d, alpha_c):
    """Dual-flank (zero-backlash) pitch radius ``r'_p`` and its existence (Eqs 68-70).

    Parameters
    ----------
    teeth : int or array_like
    profile_shift, alpha_d, alpha_c : array_like
        ``x`` [-] and the cutter pressure angles [rad].

    Returns
    -------
    r_w : ndarray
        ``r'_p`` [module units]: half the dual-flank centre distance. Where Eq 68 has no
        solution it is the largest base radius (the nearest admissible value).
    exists : ndarray of bool
        Whether Eq 68 has a solution.
    residual : ndarray
        ``inv(alpha'_d) + inv(alpha'_c) - RHS`` at the largest base radius: <= 0 where a
        dual-flank centre distance exists (the margin of that condition).

    Notes
    -----
    Eq 69 states that both flanks share the pitch circle, ``cos(alpha'_f) = r_bf / r'_p``;
    Eq 68 then is one equation in ``r'_p``:
    ``inv(alpha'_d) + inv(alpha'_c) = (2x/N + 1)(tan(alpha_d) + tan(alpha_c)) - alpha_d - alpha_c``.
    Its left side is increasing and convex in ``r'_p`` (``d inv(alpha')/d r'_p = tan(alpha')/r'_p``),
    so Newton's method started to the right of the root converges monotonically.
    """
    z = np.asarray(teeth, dtype=float)
    rp = z / 2.0
    rbd = rp * np.cos(alpha_d)
    rbc = rp * np.cos(alpha_c)
    rhs = inv(alpha_d) + inv(alpha_c) + 2.0 * profile_shift * (np.tan(alpha_d) + np.tan(alpha_c)) / z
    rb_max = np.maximum(rbd, rbc)
    residual = inv_of_radius(rb_max, rbd) + inv_of_radius(rb_max, rbc) - rhs
    exists = residual <= 1e-14
    # start right of the root: inv(a0) >= rhs with a0 = (3 rhs)^(1/3) (inv(a) >= a^3/3)
    a0 = np.minimum(np.cbrt(3.0 * np.maximum(rhs, 0.0)), 1.5)
    r = rb_max * np.sqrt(1.0 + np.tan(a0) ** 2)
    r = np.where(exists, r, rb_max)
    for _ in range(_NEWTON_STEPS):
        td = _tan_at(r, rbd)
        tc = _tan_at(r, rbc)
        f = td - np.arctan(td) + tc - np.arctan(tc) - rhs
        slope = np.maximum((td + tc) / r, 1e-300)
        r = np.maximum(r - f / slope, rb_max)
    return np.where(exists, r, rb_max), exists, residual


def working_pressure_angle(pitch_radius, base_radius):
    """Working pressure angle ``alpha' = arccos(r_b / r'_p)`` [rad] (Eq 23), clipped to [0, pi/2]."""
    return np.arccos(np.clip(base_radius / pitch_radius, -1.0, 1.0))


def action_to_working_start(pitch_radius, base_radius, start_radius):
    """Half of ``L1`` (Eqs 20, 26): pitch point to the start of the working involute.

    ``L1 / 2 = r'_p sin(alpha') - sqrt(r_uc^2 - r_b^2)`` along the line of action.
    """
    return _leg(pitch_radius, base_radius) - _leg(start_radius, base_radius)


def action_to_mate_tip(pitch_radius, base_radius, outer_radius):
    """Half of ``L2`` (Eqs 21, 27): pitch point to the mate's addendum circle.

    Notes
    -----
    Eq 21 of [1] prints ``4(r'_p - r_a^2)`` under the root; the correct form, as in Eq 27,
    is ``4(r'_p^2 - r_a^2)`` (ERRATA E5). With it, and ``cos(pi/2 + alpha') = -sin(alpha')``,
    ``L2/2 = sqrt(r_a^2 - r_b^2) - r'_p sin(alpha')``.
    """
    return _leg(outer_radius, base_radius) - _leg(pitch_radius, base_radius)


def _leg(radius, base_radius):
    return np.sqrt(np.maximum(radius * radius - base_radius * base_radius, 0.0))


def base_pitch(pressure_angle):
    """Base pitch ``gamma = pi cos(alpha)`` [module units] (Eqs 93, 116)."""
    return np.pi * np.cos(pressure_angle)


def contact_ratio(pitch_radius, base_radius_drive, start_radius_drive, outer_radius, alpha_d):
    """Profile contact ratio ``CR = min(L1, L2) / gamma_d`` (Eq 19, ERRATA E5-E6).

    Uses the dual-flank (or operating) pitch radius and the design drive pressure angle in
    ``gamma_d = pi m cos(alpha_d)``. Where the undercut does not limit it, it equals the ISO
    21771 transverse contact ratio of two identical gears.
    """
    half = np.minimum(action_to_working_start(pitch_radius, base_radius_drive, start_radius_drive),
                      action_to_mate_tip(pitch_radius, base_radius_drive, outer_radius))
    return 2.0 * half / base_pitch(alpha_d)


def backlash_interval_half(alpha_d, alpha_c):
    """``d*`` (Eq 121): contact-point distance from the pitch point at the DC minimum volume.

    ``d* = (pi/2) m cos(alpha_d) cos(alpha_c) / (cos(alpha_d) + cos(alpha_c))`` [module units],
    with the design (cutter) angles (ERRATA E11).
    """
    ca, cc = np.cos(alpha_d), np.cos(alpha_c)
    return 0.5 * np.pi * ca * cc / (ca + cc)


def backlash_check(pitch_radius, base_radius_coast, start_radius_coast, outer_radius,
                   alpha_d, alpha_c):
    """Backlash check ``BC = min(L1c, L2c) / (2 d*)`` (Eqs 25-27); > 1 seals dual flank."""
    half = np.minimum(action_to_working_start(pitch_radius, base_radius_coast, start_radius_coast),
                      action_to_mate_tip(pitch_radius, base_radius_coast, outer_radius))
    return half / backlash_interval_half(alpha_d, alpha_c)


def tip_width(outer_radius, teeth, profile_shift, alpha_d, alpha_c):
    """Tooth width on the tip circle ``TW`` [module units] (Eq 28).

    Notes
    -----
    Eq 28 of [1] writes ``inv(arctan(r_b/r_a))``; the pressure angle at the tip is
    ``arccos(r_b/r_a)`` (ERRATA E9). This is Eq 67's tooth-thickness angle at ``r_a`` times
    ``r_a``.
    """
    return outer_radius * tooth_thickness_angle(outer_radius, teeth, profile_shift, alpha_d, alpha_c)


def backlash(center_distance, teeth, profile_shift, alpha_d, alpha_c):
    """Circumferential backlash on the operating pitch circle ``r_w = a/2`` [module units].

    Notes
    -----
    Eq 24 of [1] as printed is the space width on the pitch circle, not the backlash
    (ERRATA E8). The backlash is space minus tooth on ``r_w``, from Eq 67 with the operating
    angles ``alpha_w = arccos(r_b / r_w)``:
    ``j = r_w [-4x(tan(alpha_d) + tan(alpha_c))/N + 2(inv(alpha_w,c) - inv(alpha_c))
    + 2(inv(alpha_w,d) - inv(alpha_d))]``.
    """
    rw = np.asarray(center_distance, dtype=float) / 2.0
    z = np.asarray(teeth, dtype=float)
    space = 2.0 * np.pi / z - tooth_thickness_angle(rw, teeth, profile_shift, alpha_d, alpha_c)
    return rw * (space - tooth_thickness_angle(rw, teeth, profile_shift, alpha_d, alpha_c))


def single_flank(backlash_mu, module=None, eps=DUAL_FLANK_BACKLASH):
    """True where a pair runs in single-flank contact: backlash above ``eps`` (Eq 90).

    Parameters
    ----------
    backlash_mu : array_like
        Backlash on the operating pitch circle [module units] (:func:`backlash`).
    module : float or array_like, optional
        Module [m]; without it ``eps`` is taken in module units.
    eps : float
        Threshold [m] (3 um in the text of Eq 90).

    Notes
    -----
    This is the one decision of the contact mode for every stage (design evaluation, chamber
    placement, groove placement, commands): a pair at its dual-flank centre distance has zero
    backlash and runs dual flank; any centre distance whose backlash exceeds ``eps`` runs
    single flank.
    """
    eps_mu = eps if module is None else eps / np.asarray(module, dtype=float)
    return np.asarray(backlash_mu) > eps_mu


def contact_mode(center_distance, teeth, profile_shift, alpha_d, alpha_c, module=None,
                 eps=DUAL_FLANK_BACKLASH):
    """``"single-flank"`` or ``"dual-flank"`` at an operating centre distance [module units]."""
    j = backlash(center_distance, teeth, profile_shift, alpha_d, alpha_c)
    return "single-flank" if bool(single_flank(j, module, eps)) else "dual-flank"
