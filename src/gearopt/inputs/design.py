"""Design files (YAML), shipped parameter sets and batch CSV evaluation (the unit edge).

Design keys (YAML or CSV columns): ``family``, ``teeth``, ``module_mm`` (optional; absent =
module units), ``profile_shift``, ``addendum``, ``dedendum``, ``pressure_angle_drive_deg``,
``pressure_angle_coast_deg``, ``fillet_radius_drive``, ``fillet_radius_coast`` (module units;
``addendum_mm``, ``dedendum_mm``, ``fillet_radius_drive_mm``, ``fillet_radius_coast_mm``
accepted instead), ``width_mm``, ``center_distance_mm`` (optional; default dual flank),
``helix_angle_deg`` (optional; ``module_mm`` is then the transverse module). ``name`` and
``source`` are free text.
"""

from __future__ import annotations

import numpy as np

from gearmodel import ConstraintSettings, evaluate_pairs
from gearmodel.design.objectives import OBJECTIVE_CAP
from gearmodel.data.design_files import load_design, read_design
from gearmodel.data.families import FAMILY_MODELS
from gearmodel.data.validation import (
    json_ready,
    validate_model,
)


def pair_mapping(pair):
    """The design-file mapping of an involute :class:`gearmodel.GearPair` with module and
    width (lengths in module units, angles in degrees)."""
    import math

    p = pair
    d = {"name": p.name, "family": "involute-asymmetric", "teeth": int(p.teeth),
         "module_mm": p.module * 1e3, "profile_shift": float(p.profile_shift),
         "addendum": float(p.addendum), "dedendum": float(p.dedendum),
         "pressure_angle_drive_deg": math.degrees(p.alpha_d),
         "pressure_angle_coast_deg": math.degrees(p.alpha_c),
         "fillet_radius_drive": float(p.rho_d), "fillet_radius_coast": float(p.rho_c),
         "width_mm": p.width * 1e3, "helix_angle_deg": math.degrees(p.helix_angle)}
    if p.center_distance is not None:
        d["center_distance_mm"] = p.center_distance * 1e3
    return d


def evaluate_any(name_or_path):
    """Metrics of a design of any family (involute, cosine, cchgp) as a JSON-ready dict."""
    data, where = read_design(name_or_path)
    model = FAMILY_MODELS.get(data.get("family"))
    if model is None:
        return evaluate_design(load_design(name_or_path))
    return validate_model(model, data, where).metrics()


def output_record(res, module, settings=None):
    """Map :func:`gearmodel.evaluate_pairs` output (arrays) to the user-facing columns.

    ``module`` [m] per design, NaN where the design is in module units only.
    """
    settings = settings or ConstraintSettings()
    mm = 1e3
    out = {
        "teeth": res["teeth"],
        "of1": res["of1"], "of2": res["of2"],
        "contact_ratio": res["contact_ratio"],
        "tip_width": res["tip_width_mu"], "tip_width_mm": res["tip_width_mu"] * module * mm,
        "backlash_check": res["backlash_check"],
        "backlash_mm": res["backlash"] * mm,
        "pitch_radius_dual_flank": res["pitch_radius_dual_flank_mu"],
        "center_distance_dual_flank_mm": res["center_distance_dual_flank"] * mm,
        "center_distance_mm": res["center_distance"] * mm,
        "contact_mode": np.where(res["single_flank"], "single-flank", "dual-flank"),
        "contact_ratio_operating": res["contact_ratio_operating"],
        "non_uniformity_operating": res["non_uniformity_operating"],
        # a degenerate design (pressure angle near 0) has its involute/fillet meeting point
        # far off the gear; the constraints use the raw value, the record one on the gear
        "r_uc_drive": np.clip(res["r_uc_drive_mu"], res["root_radius_mu"], res["outer_radius_mu"]),
        "r_uc_coast": np.clip(res["r_uc_coast_mu"], res["root_radius_mu"], res["outer_radius_mu"]),
        "outer_radius": res["outer_radius_mu"], "root_radius": res["root_radius_mu"],
        "root_clearance": res["root_clearance_operating_mu"],
        "helix_rotation_deg": np.degrees(res["helix_rotation"]),
        "helix_contact_ratio": res["helix_contact_ratio"],
        "total_contact_ratio": res["total_contact_ratio"],
        "displacement_cc_rev": res["displacement"] * 1e6,
    }
    for name in settings.names():
        out[name] = res[name]
    blanked = _blank_unphysical(out, res)
    out["feasible"] = res["feasible"] & ~blanked.any(axis=1)
    reasons = [list(r) for r in res["reasons"]]
    for j, text in enumerate(_UNPHYSICAL):
        for i in np.flatnonzero(blanked[:, j]):
            reasons[i].append(text)
    out["reasons"] = np.array([";".join(r) for r in reasons], dtype=object)
    return out


#: what :func:`_blank_unphysical` removes from the record of a design, as its reason
_UNPHYSICAL = (
    "no physical displacement (the mean flow is not between 0 and the tooth annulus "
    "r_a^2 - r_f^2 at the operating centre distance: displacement_cc_rev and "
    "non_uniformity_operating not reported)",
    "no physical contact ratio (negative or undefined: not reported)",
    "no objective value (the design model has no positive mean flow: of1 and of2 not reported)",
)


def _blank_unphysical(out, res):
    """Set to NaN, in place, the derived numbers of ``out`` that no gear pair can have (a
    negative displacement or contact ratio, a capped objective); returns ``(n, 3)`` flags
    in the order of :data:`_UNPHYSICAL`."""
    q = res["mean_flow_operating_mu"]
    ra, rf = res["outer_radius_mu"], res["root_radius_mu"]
    with np.errstate(invalid="ignore"):
        flow = ~((q > 0.0) & (q < ra * ra - rf * rf))
        cr = ~(np.asarray(out["contact_ratio"], dtype=float) >= 0.0) | ~(
            np.asarray(out["contact_ratio_operating"], dtype=float) >= 0.0)
        objectives = ~((out["of1"] < OBJECTIVE_CAP) & (out["of2"] < OBJECTIVE_CAP))
    for key in ("displacement_cc_rev", "non_uniformity_operating"):
        out[key] = np.where(flow, np.nan, out[key])
    for key in ("contact_ratio", "contact_ratio_operating", "total_contact_ratio"):
        out[key] = np.where(cr, np.nan, out[key])
    for key in ("of1", "of2"):
        out[key] = np.where(objectives, np.nan, out[key])
    return np.column_stack([flow, cr, objectives])


def evaluate_design(pair, settings=None):
    """User-facing metrics of one :class:`gearmodel.GearPair` as a JSON-ready dict.

    Quantities that need the module (``*_mm``, ``displacement_cc_rev``) are ``None`` when the
    design is in module units only.
    """
    module = np.array([np.nan if pair.module is None else pair.module])
    res = evaluate_pairs(
        np.array([pair.teeth]), pair.variables()[None, :], module=module,
        width=[np.nan if pair.width is None else pair.width],
        center_distance=[np.nan if pair.center_distance is None else pair.center_distance],
        helix_angle=[pair.helix_angle], settings=settings)
    rec = output_record(res, module, settings)
    out = json_ready({k: v[0] for k, v in rec.items()})
    out["reasons"] = out["reasons"].split(";") if out["reasons"] else []
    out["name"] = pair.name
    return out
