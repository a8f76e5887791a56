"""Outputs and stop conditions of a simulation with moving gears
(:mod:`gearmodel.mechanics.micromotion`): the per-sample mechanical state, its summary, and the
metal-contact stop of a journal that reaches its bearing wall."""

from __future__ import annotations

import numpy as np

from gearmodel.errors import SolverError
from gearmodel.mechanics.gear_loads import BEARINGS

__all__ = ["metal_contact_error", "metal_contact_event", "motion_samples", "motion_summary"]


def metal_contact_event(model):
    """Terminal ``solve_ivp`` event: zero when the most eccentric journal reaches
    ``mechanics.metal_contact`` of its clearance."""
    mech, j0 = model.mech, model.j0

    def event(t, y):
        return mech.settings.metal_contact - float(np.max(mech.eccentricity_ratio(y[j0:j0 + 8])))

    event.terminal = True
    event.direction = -1.0
    return event


def metal_contact_error(model, sol, start, revolution):
    """The :class:`SolverError` of a run stopped by :func:`metal_contact_event`: which journal,
    when (time, revolution and shaft angle)."""
    mech = model.mech
    t = float(sol.t_events[0][0])
    y = sol.y_events[0][0]
    eps = mech.eccentricity_ratio(y[model.j0:model.j0 + 8])[:, 0]
    name = list(BEARINGS)[int(np.argmax(eps))]
    deg = np.degrees((t - start) * model.op.omega)
    return SolverError(
        f"simulate: journal {name} reached its bearing wall (eccentricity ratio "
        f"{float(eps.max()):.4f} >= mechanics.metal_contact = {mech.settings.metal_contact}: "
        f"metal contact) at t = {t:.6g} s (revolution {revolution}, {deg:.1f} deg); the load "
        f"is more than the {mech.C * 1e6:g} um bearing film carries at this speed")


def motion_samples(mech, st, P):
    """Per-sample mechanical state of a run with moving gears (arrays over the samples ``m``).

    Keys: ``journals`` (m, 8) [m] (:data:`gearmodel.mechanics.micromotion.JOURNAL_STATES`);
    ``eccentricity_ratio`` (m, 4); ``film`` (m, 4) minimum film thickness ``C (1 - e/C)`` [m];
    ``bearing_load`` (m, 8) [N] the total each bearing carries, with its parts
    ``bearing_correction`` and ``bearing_casing``; ``center_distance`` (m, 2) [m] at the bottom
    and top face; ``penetration`` (m, 2) [m] of the mesh below the dual-flank distance;
    ``correction_force`` (m, 2) [N]; ``dual_flank`` (m,) bool (a correction spring is
    compressed: both flanks in contact); ``casing_force`` (m, 2) [N] of the rigid casing on
    each gear; ``tip_gap`` (m, 2, N) [m] the section-mean gap of every tooth tip with
    ``tip_seal`` (m, 2, N) its sealed fraction and ``tip_theta`` (m, 2, N) its pump angle at
    mid-face [rad]; ``tip_gap_min`` (m, 2) [m] the smallest gap of
    any sealed tip section (negative: into a rigid casing); ``clearance``, ``dual_flank_distance``
    [m] scalars.
    """
    if "theta" not in st:
        st = mech.state(st["phi"], st["J"], angles=True)
    loads = mech.loads(st, P)
    J = st["J"]
    eps = mech.eccentricity_ratio(J)
    gap, seal = st["gap"], st["seal"]                             # (2, m, s, N)
    sealed_gap = np.where(seal > 0.0, gap, np.inf)
    pen = np.maximum(mech.dual_flank - loads["center_distance"], 0.0)
    return {
        "journals": J.T.copy(), "eccentricity_ratio": eps.T, "film": (mech.C * (1.0 - eps)).T,
        "bearing_load": loads["total"].T, "bearing_correction": loads["correction"].T,
        "bearing_casing": loads["casing"].T, "center_distance": loads["center_distance"],
        "penetration": pen, "correction_force": loads["correction_force"],
        "dual_flank": np.any(loads["correction_force"] > 0.0, axis=1),
        "casing_force": loads["casing_force"],
        "tip_gap": np.mean(gap, axis=2).transpose(1, 0, 2),
        "tip_seal": np.mean(seal, axis=2).transpose(1, 0, 2),
        "tip_gap_min": np.min(sealed_gap, axis=(2, 3)).T,
        "tip_theta": np.stack([th[:, th.shape[1] // 2] for th in st["theta"]], axis=1),
        "clearance": float(mech.C), "dual_flank_distance": float(mech.dual_flank),
    }


def motion_summary(motion):
    """The micro-motion keys of ``summary.json``'s ``mechanics`` block (cycle means and
    extremes over the samples of :func:`motion_samples`; lengths in um, forces in N)."""
    um = 1e6
    J = motion["journals"]
    ecc = {name: [float(np.mean(J[:, 2 * b]) * um), float(np.mean(J[:, 2 * b + 1]) * um)]
           for b, name in enumerate(BEARINGS)}
    tilt = {}
    for g, gear in enumerate(("driver", "driven")):
        tilt[gear] = [float(np.mean(J[:, 4 * g + 2 + c] - J[:, 4 * g + c]) * um) for c in (0, 1)]
    cd = motion["center_distance"]
    # sealed tips on the inlet (y < 0) and the outlet side, weighted by their sealed fraction
    gap, seal = np.maximum(motion["tip_gap"], 0.0), motion["tip_seal"]
    inlet = np.sin(motion["tip_theta"]) < 0.0
    sides = {}
    for g, gear in enumerate(("driver", "driven")):
        for side, mask in (("inlet", inlet[:, g]), ("outlet", ~inlet[:, g])):
            w = seal[:, g] * mask
            sides[f"{gear}_{side}"] = float(np.sum(w * gap[:, g]) / max(np.sum(w), 1e-30) * um)
    return {
        "bearing_eccentricity_mean_um": ecc,
        "bearing_tilt_top_minus_bottom_um": tilt,
        "eccentricity_ratio_max": float(np.max(motion["eccentricity_ratio"])),
        "eccentricity_ratio_mean": {n: float(np.mean(motion["eccentricity_ratio"][:, b]))
                                    for b, n in enumerate(BEARINGS)},
        "min_film_thickness_um": float(np.min(motion["film"]) * um),
        "min_tip_gap_um": float(max(np.min(motion["tip_gap_min"]), 0.0) * um),
        "tip_gap_mean_um": sides,
        "casing_penetration_max_um": float(max(-np.min(motion["tip_gap_min"]), 0.0) * um),
        "casing_contact_fraction": float(np.mean(np.any(motion["casing_force"] > 0.0, axis=1))),
        "dual_flank_fraction": float(np.mean(motion["dual_flank"])),
        "mesh_penetration_max_um": float(np.max(motion["penetration"]) * um),
        "center_distance_mean_mm": float(np.mean(cd) * 1e3),
        "dual_flank_distance_mm": motion["dual_flank_distance"] * 1e3,
        "center_distance_range_um": [float((np.min(cd) - motion["dual_flank_distance"]) * um),
                                     float((np.max(cd) - motion["dual_flank_distance"]) * um)],
        "bearing_load_total_max_N": {
            n: float(np.max(np.hypot(motion["bearing_load"][:, 2 * b],
                                     motion["bearing_load"][:, 2 * b + 1])))
            for b, n in enumerate(BEARINGS)},
        "journal_clearance_um": motion["clearance"] * um,
    }
