"""Constraints of the involute profile optimisation (Section 8.1.1, Eqs 291-302, ERRATA E10).

Every constraint is a signed margin in the pymoo convention: ``G <= 0`` is satisfied. Margins
are in module units (or radians for Eq 297) so that the constraint violation adds like
quantities. Names are the equation numbers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gearmodel.errors import InputError
from gearmodel.profiles.involute import addendum_radius, root_radius

#: explicit constraints (functions of the design variables only)
EXPLICIT = ("eq291", "eq292", "eq293", "eq294", "eq295", "eq296", "eq297")
#: implicit constraints, in the order of the dissertation (302 per flank); ``eq68`` is the
#: existence of a dual-flank centre distance, ``bc`` the backlash check of Eq 25 (E10)
IMPLICIT = ("eq68", "eq298", "eq299", "eq300", "eq301", "eq302_drive", "eq302_coast", "bc")

DESCRIPTIONS = {
    "eq291": "h_a + h_b > rho_d (drive fillet fits the cutter)",
    "eq292": "h_a + h_b > rho_c (coast fillet fits the cutter)",
    "eq293": "h_b < (pi/2)/(tan alpha_d + tan alpha_c) (cutter tooth closes below its tip)",
    "eq294": "h_a < (pi/2)/(tan alpha_d + tan alpha_c) (cutter space closes above the tip)",
    "eq295": "cutter tip land is flat (drive and coast fillet centres in order)",
    "eq296": "r_a > max(r_bd, r_bc) (involute exists on both flanks)",
    "eq297": "alpha_d >= alpha_c",
    "eq68": "a dual-flank centre distance exists (Eq 68 has a solution)",
    "eq298": "tip width w_tip/m >= TW",
    "eq299": "contact ratio CR > 1",
    "eq300": "2 r'_p >= max(r_r + r_a + c_root, 2 r_uc,d, 2 r_uc,c) (no interference)",
    "eq301": "r'_p < r_a",
    "eq302_drive": "fillet and involute meet on the drive flank, |g| < eps m",
    "eq302_coast": "fillet and involute meet on the coast flank, |g| < eps m",
    "bc": "backlash check BC > 1 (coast contact seals the dual-flank interval, Eq 25)",
}


@dataclass(frozen=True)
class ConstraintSettings:
    """Parameters of the implicit constraints.

    Attributes
    ----------
    tip_width_min : float
        ``TW`` of Eq 298 [module units].
    root_clearance_min : float
        ``c_root/m`` of Eq 300 [module units].
    eps : float
        ``epsilon`` of Eq 302 [-].
    backlash_check : bool
        Whether ``BC > 1`` is enforced (E10).
    contact_ratio_min : float
        Lower bound of Eq 299 (1 in the dissertation).
    """

    tip_width_min: float = 0.0
    root_clearance_min: float = 0.0
    eps: float = 1e-4
    backlash_check: bool = True
    contact_ratio_min: float = 1.0

    def names(self):
        """Constraint names in column order of the margin matrix."""
        return EXPLICIT + (IMPLICIT if self.backlash_check else IMPLICIT[:-1])


def explicit_margins(teeth, x, ha, hb, alpha_d, alpha_c, rho_d, rho_c):
    """Margins of the explicit constraints Eqs 291-297, shape ``(n, 7)``.

    Notes
    -----
    Eqs 293/294 are multiplied through by ``tan(alpha_d) + tan(alpha_c)`` so that they stay
    finite at zero pressure angles: ``h (tan alpha_d + tan alpha_c) - pi/2 < 0``. Eq 295 uses
    ``(h_b - rho)/tan(pi/2 - alpha) = (h_b - rho) tan(alpha)`` (ERRATA E2).
    """
    z = np.asarray(teeth, dtype=float)
    ta, tc = np.tan(alpha_d), np.tan(alpha_c)
    t = ta + tc
    drive = (hb - rho_d) * ta + rho_d / np.cos(alpha_d)
    coast = (-hb + rho_c) * tc - rho_c / np.cos(alpha_c)
    ra = addendum_radius(z, x, ha)
    return np.stack(np.broadcast_arrays(
        rho_d - (ha + hb),
        rho_c - (ha + hb),
        hb * t - 0.5 * np.pi,
        ha * t - 0.5 * np.pi,
        drive - coast - 0.5 * np.pi,
        0.5 * z * np.maximum(np.cos(alpha_d), np.cos(alpha_c)) - ra,
        alpha_c - alpha_d,
    ), axis=-1)


def implicit_margins(settings, *, dual_residual, tip_width, contact_ratio, pitch_radius,
                     root_radius, outer_radius, r_uc_d, r_uc_c, g_d, g_c, backlash_check):
    """Margins of the implicit constraints (Eqs 68, 298-302, BC), shape ``(n, 7 or 8)``."""
    cols = [
        dual_residual,
        settings.tip_width_min - tip_width,
        settings.contact_ratio_min - contact_ratio,
        np.maximum(np.maximum(root_radius + outer_radius + settings.root_clearance_min,
                              2.0 * r_uc_d), 2.0 * r_uc_c) - 2.0 * pitch_radius,
        pitch_radius - outer_radius,
        np.abs(g_d) - settings.eps,
        np.abs(g_c) - settings.eps,
    ]
    if settings.backlash_check:
        cols.append(1.0 - backlash_check)
    return np.stack(np.broadcast_arrays(*cols), axis=-1)


#: smallest tooth count of the chamber model (a tooth space must lie between two teeth that
#: both face the mesh)
MIN_CHAMBER_TEETH = 3


def check_chamber_geometry(teeth, profile_shift, addendum, dedendum, center_distance,
                           where="design", module=None):
    """Refuse a pair whose displacement chambers cannot be built, before any polygon is made.

    The chamber model (:class:`gearmodel.chambers.placement.ChamberGeometry`) needs a gear
    outline that is a simple ring around its centre and two gears whose addendum discs
    overlap without one gear's tip circle cutting into the other's root circle. Three cheap
    conditions, in module units:

    * ``teeth >= 3``;
    * the root radius ``r_r = z/2 + x - h_b > 0``: at or below zero the root circle passes
      the gear centre and the tooth spaces of opposite teeth cross (3 teeth with Ref 2's
      dedendum of 1.73 modules: GEOS ``TopologyException: side location conflict``);
    * ``r_a + r_r <= a < 2 r_a``: beyond ``2 r_a`` the gears do not reach each other, below
      ``r_a + r_r`` the tip circle of each gear cuts the solid root disc of the other.

    Every kinematically feasible design meets them (Eq 300 gives ``a = 2 r'_p >= r_r + r_a``
    with ``c_root >= 0``, Eq 301 ``a < 2 r_a``, and no feasible design has ``r_r <= 0``).

    ``module`` [m], when given, adds the centre distance and its range in mm to the message.

    Raises
    ------
    gearmodel.errors.InputError
        Naming the quantity, its value and the allowed range.
    """
    z = int(teeth)
    if z < MIN_CHAMBER_TEETH:
        raise InputError(f"{where}.teeth = {z}: allowed >= {MIN_CHAMBER_TEETH} for the chamber "
                         "model")
    ra = float(addendum_radius(z, profile_shift, addendum))
    rr = float(root_radius(z, profile_shift, dedendum))
    if not rr > 0.0:
        raise InputError(f"{where}: root radius r_r = z/2 + x - h_b = {rr:.6g} module units: "
                         f"allowed > 0 (h_b < {0.5 * z + profile_shift:.6g} with z = {z}, "
                         f"x = {profile_shift:.6g}); the root circle passes the gear centre")
    a = float(center_distance)
    lo, hi = ra + rr, 2.0 * ra
    if not (np.isfinite(a) and lo * (1.0 - 1e-12) <= a < hi):
        why = ("no dual-flank centre distance (Eq 68) or none given" if not np.isfinite(a)
               else "the gears do not reach each other" if a >= hi
               else "the tip circle of each gear cuts into the root disc of the other")
        mm = ("" if module is None else f" ({a * module * 1e3:.6g} mm; allowed "
              f"[{lo * module * 1e3:.6g}, {hi * module * 1e3:.6g}) mm)")
        raise InputError(f"{where}: centre distance a = {a:.6g} module units: allowed "
                         f"[r_a + r_r, 2 r_a) = [{lo:.6g}, {hi:.6g}){mm}; {why}")
