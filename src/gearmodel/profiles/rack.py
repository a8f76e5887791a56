"""Asymmetric rack cutter of Figure 8 (Eqs 10-14) in module units.

The cutter frame has ``v`` along the cutter reference line and ``zeta`` towards the gear
outside; the gear tooth that a cutter *space* forms is centred on ``v = 0``. The right-hand
cutter flank (``v > 0``) cuts the right-hand gear flank, which is the drive flank in this
package; the coast flank is handled by mirroring (same formulas with the coast angle and
fillet radius).
"""

from __future__ import annotations

import numpy as np


def fillet_center(dedendum, pressure_angle, fillet_radius):
    """Centre ``(x0, y0)`` of the cutter tip fillet arc [module units] (Eqs 12-13).

    Notes
    -----
    Eq 12 of [1] writes ``(h_b - rho)/tan(pi/2 - alpha)``, which is ``(h_b - rho) tan(alpha)``
    (ERRATA E2); it is written so here, which stays finite at ``alpha = 0``.
    ``x0 = (h_b - rho) tan(alpha) + pi/4 + rho/cos(alpha)``, ``y0 = -h_b + rho``.
    """
    x0 = (
        (dedendum - fillet_radius) * np.tan(pressure_angle)
        + np.pi / 4.0
        + fillet_radius / np.cos(pressure_angle)
    )
    y0 = -np.asarray(dedendum, dtype=float) + fillet_radius
    return x0, y0


def flank_fillet_tangent_height(dedendum, pressure_angle, fillet_radius):
    """Height ``zeta_t`` of the point where the straight flank meets the tip fillet.

    ``zeta_t = -h_b + rho (1 - sin(alpha))`` [module units], measured from the cutter
    reference line (positive towards the gear outside).
    """
    return -np.asarray(dedendum, dtype=float) + fillet_radius * (1.0 - np.sin(pressure_angle))


def cutter_outline(dedendum, addendum, pressure_angle_drive, pressure_angle_coast,
                   fillet_radius_drive, fillet_radius_coast, n_arc=32, periods=1):
    """Polyline of the rack cutter edge over ``periods`` pitches [module units].

    The returned ``(n, 2)`` array runs along ``v`` from the gear-tooth centre ``v = 0`` at the
    cutter top line ``zeta = h_a`` (where the cutter space of the gear tooth closes) down the
    right flank, round the drive tip fillet, along the tip line and up the coast side of the
    next gear tooth (centred at ``v = pi``). Used for drawings and for the virtual-cutting
    check of the analytic profile.
    """
    pts = []
    for k in range(periods):
        off = np.pi * k
        x0d, y0d = fillet_center(dedendum, pressure_angle_drive, fillet_radius_drive)
        x0c, y0c = fillet_center(dedendum, pressure_angle_coast, fillet_radius_coast)
        # right flank of the gear-tooth space: v = pi/4 - zeta tan(alpha_d)
        pts.append((off + np.pi / 4.0 - addendum * np.tan(pressure_angle_drive), addendum))
        lam = np.linspace(pressure_angle_drive, np.pi / 2.0, n_arc)
        pts.extend(zip(off + x0d - fillet_radius_drive * np.cos(lam),
                       y0d - fillet_radius_drive * np.sin(lam)))
        # coast fillet of the next tooth, mirrored about v = pi
        lam = np.linspace(np.pi / 2.0, pressure_angle_coast, n_arc)
        pts.extend(zip(off + np.pi - (x0c - fillet_radius_coast * np.cos(lam)),
                       y0c - fillet_radius_coast * np.sin(lam)))
        pts.append((off + np.pi - (np.pi / 4.0 - addendum * np.tan(pressure_angle_coast)), addendum))
    return np.asarray(pts, dtype=float)
