"""Leakage connections (Tables 6 and 8): radial tip gaps (RL) of centred or eccentric gears,
lateral gaps over the teeth (LL) and the journal drains (DL), for involute pumps and the upper
and lower DCs of the CCHGP.

The radial gaps follow the tooth's real outline by default
(:class:`gearmodel.hydraulics.tip_gap.TipGapLaw`, ``LeakageSettings.radial_law = "outline"``);
``"table6"`` keeps the dissertation's flat-land law and the CCHGP's modified orifices.
"""


from __future__ import annotations

import numpy as np

from gearmodel.chambers.table import tip_angles
from gearmodel.errors import InputError
from gearmodel.hydraulics.gap import couette_flow, gap_conductance
from gearmodel.hydraulics.openings import (
    radial_tip_gap,
    tip_helix_angle,
)
from gearmodel.hydraulics.tip_gap import TipGapLaw


def _tip_angles(table):
    """Tip centre angles (n, N) of the tooth between spaces k and k+1: gear 1 from +x at
    its centre, gear 2 from +x at its centre (for the eccentric gap)."""
    return tip_angles(table.phi, table.teeth, table.inputs.get("gear2_phase_rad", 0.0))


def tip_land(table):
    """Normal tip-land width ``L`` [m] of the radial gap (Table 6) and ``cos(beta_a)`` of the
    tip helix (Eqs 192-193)."""
    z, H, ra = table.teeth, table.width, table.outer_radius
    cr_helix = table.rotation * z / (2.0 * np.pi)
    beta_a = float(tip_helix_angle(ra, z, cr_helix, H)) if cr_helix else 0.0
    cos_b = np.cos(beta_a)
    return 2.0 * ra * table.tip_half_angle * cos_b, cos_b


def tip_gap_law(table, settings):
    """The radial tip-gap law of the table's tooth for ``settings``
    (:class:`gearmodel.network.settings.LeakageSettings`): a
    :class:`gearmodel.hydraulics.tip_gap.TipGapLaw` of its outline, or ``None`` for the
    flat-land law of Table 6 (``radial_law = "table6"``)."""
    if settings.radial_law == "table6":
        return None
    prof = table.tip_profile
    if not prof:
        raise InputError("geometry table: written by an older version without the tooth's tip "
                         "outline (the radial tip-gap law needs it): rebuild the table, or set "
                         "leakage.radial_law: table6")
    _, cos_b = tip_land(table)
    return TipGapLaw(np.asarray(prof["s"]), np.asarray(prof["delta"]), float(cos_b),
                     float(settings.tip_loss))


def _pairs(up_a, up_b):
    """Face fractions joining two spaces with upper-face fractions ``up_a``, ``up_b``:
    (upper-upper, lower-lower, upper a - lower b, lower a - upper b)."""
    uu = np.minimum(up_a, up_b)
    ll = np.minimum(1.0 - up_a, 1.0 - up_b)
    return uu, ll, np.maximum(up_a - up_b, 0.0), np.maximum(up_b - up_a, 0.0)


def _leakages(table, s, b, dc, clusters, IN, groups, drains):
    """RL, LL and DL of Tables 6 and 8.

    For the CCHGP every leakage of a tooth space is shared by its upper and lower DC in the
    proportion of the face above and below its sealing surface (``table.fractions``); a
    connection between neighbouring spaces joins upper to upper, lower to lower and, between
    the two sealing positions, the upper DC of one to the lower DC of the other.
    """
    z, H = table.teeth, table.width
    ra, rr, a = table.outer_radius, table.root_radius, table.center_distance
    nominal = s.radial_clearance if s.radial_clearance is not None else table.casing_radius - ra
    rc = ra + nominal
    th1, th2 = _tip_angles(table)
    h1 = radial_tip_gap(th1, rc, ra, *s.eccentricity1)
    h2 = radial_tip_gap(th2, rc, ra, *s.eccentricity2)
    tip_len, cos_b = tip_land(table)                       # normal tip-land width [m]
    law = tip_gap_law(table, s)
    nxt = np.roll(np.arange(z), -1)                         # k + 1
    u_tip, u_pitch = ra, 0.5 * a                            # speeds per rad/s
    cou = 1.0 if s.couette else 0.0
    thick = table.tooth_thickness_pitch
    shaft = s.shaft(rr)
    if not shaft < rr:
        raise InputError(f"leakage.shaft_radius = {shaft}: allowed < root radius {rr}")
    hl = s.lateral_gap
    cchgp = table.family == "cchgp"
    n = table.n_steps
    if cchgp:
        gears = (("V1", "V3", h1, table.tip1, table.fractions["up1"]),
                 ("V2", "V4", h2, table.tip2, table.fractions["up2"]))
    else:
        ones = np.ones((n, z))
        gears = (("V1", None, h1, table.tip1, ones), ("V2", None, h2, table.tip2, ones))

    for upper, lower, h, tip, up in gears:
        # the tip-gap law at every tooth's gap in one call (n, N) each
        coef = law.coefficients(h) if law is not None else None
        for k in range(z):
            kn = nxt[k]
            if coef is not None:
                g_unit, h_couette, inertia = (c[:, k] for c in coef)
            # (lead node, trail node, face fraction) for every upper/lower combination
            if lower is None:
                combos = [(dc[upper][kn], dc[upper][k], np.ones(n))]
            else:
                uu, ll, un_lk, ln_uk = _pairs(up[:, kn], up[:, k])
                combos = [(dc[upper][kn], dc[upper][k], uu), (dc[lower][kn], dc[lower][k], ll),
                          (dc[upper][kn], dc[lower][k], un_lk),
                          (dc[lower][kn], dc[upper][k], ln_uk)]
            for j, (lead, trail, frac) in enumerate(combos):
                width = H * tip[:, k] * frac / cos_b
                tag = f"{k}" if lower is None else f"{k}_{j}"
                if law is not None:
                    # the channel crosses the tip normal to its helix: width H / cos(beta_a);
                    # the tip's speed across it is u cos(beta_a), so the Couette flow is
                    # u H_c H / 2 per unit sealed face
                    b.gap(f"RL_{upper}_{tag}", lead, trail, g_unit * width,
                          cou * 0.5 * u_tip * h_couette * width * cos_b, inertia)
                elif tip_len > 1e-9 and not cchgp:
                    b.gap(f"RL_{upper}_{tag}", lead, trail,
                          gap_conductance(h[:, k], tip_len, width),
                          cou * couette_flow(h[:, k], width, u_tip))
                else:
                    # rounded tip (CCHGP, Table 8: modified orifice over the tip gap)
                    idx = b.orifice(f"RL_{upper}_{tag}", lead, trail, h[:, k] * width,
                                    2.0 * h[:, k])
                    groups.setdefault("RL", []).append(idx)
            if hl <= 0.0:
                continue
            # the DC that owns the top / bottom section of a space (weights over the grid)
            faces = []
            for kk in (kn, k):
                if lower is None:
                    faces.append({"top": [(dc[upper][kk], 1.0)], "bot": [(dc[upper][kk], 1.0)]})
                else:
                    top_up = (up[:, kk] > 0.0).astype(float)
                    bot_lo = (up[:, kk] < 1.0).astype(float)
                    faces.append({"top": [(dc[upper][kk], top_up), (dc[lower][kk], 1.0 - top_up)],
                                  "bot": [(dc[lower][kk], bot_lo), (dc[upper][kk], 1.0 - bot_lo)]})
            for face in ("top", "bot"):
                # LL: one lateral face over the tooth, b = r_a - r_r, L = tooth thickness on
                # the pitch circle, wall speed the pitch-line speed (Table 6)
                for lead, wl in faces[0][face]:
                    for trail, wt in faces[1][face]:
                        w = np.broadcast_to(wl * wt, (n,))
                        if not np.any(w):
                            continue
                        bl = (ra - rr) * w
                        b.gap(f"LL_{face}_{lead}_{trail}", lead, trail,
                              gap_conductance(hl, thick, bl), cou * couette_flow(hl, bl, u_pitch))
                if s.journal_drain:
                    # DL: the face of the space to the journal bearing at inlet pressure,
                    # b = tooth thickness on the pitch circle, L = r_r - r_shaft (Table 6)
                    for node, w in faces[1][face]:
                        w = np.broadcast_to(w, (n,))
                        if np.any(w):
                            drains.append(b.gap(f"DL_{face}_{node}", node, IN,
                                                gap_conductance(hl, rr - shaft, thick * w), 0.0))
