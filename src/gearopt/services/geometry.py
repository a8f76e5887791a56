"""``gearopt geometry DESIGN [--steps N] [--center-distance-mm A] --out DIR``.

Runs the displacement-chamber model (Chapter 3) over one revolution and writes, into a new
folder: ``geometry.npz`` (the geometry table with the inputs that produced it, reloadable
with :func:`load_geometry`), ``flow.csv`` (numerical and analytical kinematic flow),
``summary.json`` and ``geometry.html`` (area curves, segment lengths, variable areas and the
numerical against the analytical flow).
"""

from __future__ import annotations

import dataclasses

import json
import time

import numpy as np

from gearmodel.chambers.cchgp import helical_volumes, transverse_chambers
from gearmodel.chambers.cchgp import kinematic_flow as cchgp_kinematic_flow
from gearmodel.chambers.helical import helical_result
from gearmodel.chambers.revolution import chamber_areas
from gearmodel.chambers.table import (
    GeometryTable,
    cchgp_table_from_chambers,
    involute_table_from_chambers,
)
from gearmodel.data.design_files import load_design, read_design
from gearmodel.data.families import CchgpDesign
from gearmodel.data.validation import validate_model
from gearmodel.design.pair import check_operating_geometry, check_outline
from gearmodel.kinematics.analytic import (
    flow_over_pitch,
    flow_peak_to_peak,
    helical_flow_offset,
    mean_flow,
)
from gearmodel.kinematics.numerical import kinematic_flow
from gearmodel.kinematics.ripple import ripple
from gearmodel.meshing.contact import dual_flank_pitch_radius
from gearmodel.profiles import cchgp
from gearmodel.profiles.involute import addendum_radius
from gearopt.errors import InputError
from gearopt.reports.geometry import chamber_snapshots, geometry_page
from gearopt.inputs.limits import MAX_STEPS
from gearopt.inputs.simulation import MIN_STEPS
from gearopt.inputs.table_record import cchgp_design_record, involute_design_record, stamp
from gearopt.storage.atomic import atomic_path, check_out, write_text
from gearopt.storage.execution import check_n_jobs, processes


def analytic_flow(pair, a_mu, single, n=2000):
    """Mean and peak-to-peak of the analytical flow (Eqs 102, 126; Eq 157 offset for helical
    gears) and the flow over one pitch (``n`` samples), normalised by ``m^2 b omega``.

    ``a_mu`` is the operating centre distance [module units]; ``single`` the contact mode
    (:attr:`gearmodel.chambers.placement.ChamberGeometry.contact_mode`): the single-flank
    flow turns about ``a/2``, the dual-flank one about the dual-flank pitch radius."""
    ra = float(addendum_radius(pair.teeth, pair.profile_shift, pair.addendum))
    rw = a_mu / 2.0 if single else float(
        dual_flank_pitch_radius(pair.teeth, pair.profile_shift, pair.alpha_d, pair.alpha_c)[0])
    dual = not single
    off = float(helical_flow_offset(pair.helix_angle, pair.width / pair.module, pair.alpha_d,
                                    pair.alpha_c, dual)) if pair.helix_angle else 0.0
    ang, q = flow_over_pitch(ra, rw, pair.alpha_d, pair.alpha_c, pair.teeth, dual_flank=dual, n=n)
    return (float(mean_flow(ra, rw, pair.alpha_d, pair.alpha_c, dual)) - off,
            float(flow_peak_to_peak(pair.alpha_d, pair.alpha_c, dual)), ang, q - off)


def flow_summary(flow, mean_analytical, ptp_analytical, scale, steps, seconds, conservation):
    """The flow part of summary.json: numerical against analytical, in cc/rev.

    ``flow`` is normalised (a :class:`gearmodel.kinematics.numerical.FlowResult`), the analytical
    mean and peak-to-peak use the same normalisation, ``scale`` converts to cc/rev.
    """
    rp = ripple(flow.q_out)
    return {
        "mean_flow_numerical": flow.mean * scale, "mean_flow_analytical": mean_analytical * scale,
        "peak_to_peak_numerical": flow.peak_to_peak * scale,
        "peak_to_peak_analytical": ptp_analytical * scale,
        "non_uniformity_numerical": flow.peak_to_peak / flow.mean,
        "non_uniformity_analytical": ptp_analytical / mean_analytical,
        "ripple_fundamental_per_rev": rp.dominant,        # the old key: the largest harmonic
        "ripple_fundamental_order": rp.fundamental,       # repeats per revolution (2N, N)
        "ripple_dominant_order": rp.dominant,
        "ripple_rms_numerical": rp.rms * scale,
        "area_conservation_error": float(conservation),
        "steps": int(steps), "seconds": seconds,
    }


def geometry_summary(pair, result, flow, seconds):
    """The summary.json record of a chamber-model run (flows in cc/rev)."""
    g = result.geometry
    single = g.contact_mode == "single-flank"
    qa, pa, _, _ = analytic_flow(pair, g.center_distance, single)
    scale = 2.0 * np.pi * pair.module ** 2 * pair.width * 1e6      # Q/(m^2 b omega) -> cc/rev
    return {"design": pair.name, "teeth": pair.teeth,
            "center_distance_mm": g.center_distance * pair.module * 1e3,
            "contact_mode": "single-flank" if single else "dual-flank",
            **flow_summary(flow, qa, pa, scale, len(result.phi), seconds,
                           result.conservation_error)}


def load_geometry(path):
    """The arrays and the inputs of a saved ``geometry.npz``.

    Returns ``(data, inputs)``: the module-unit transverse arrays (``phi``, ``area1``,
    ``area2``, ``top``, ``mid``, ``bot``, ``total``, ``cv_sum``, ``hvd`` .. ``cl``), the SI
    arrays of the :class:`gearmodel.chambers.table.GeometryTable` under ``V1`` .. ``CL`` and
    the inputs. ``GeometryTable.load(path)`` gives the table itself (the simulator input).
    """
    table = GeometryTable.load(path)
    data = {"phi": table.phi, **table.extras, **table.volumes, **table.openings,
            "var_in": table.var_in, "var_out": table.var_out,
            "kinematic_flow": table.kinematic_flow}
    return data, dict(table.inputs)


def run_cchgp(design, data, where, out, steps, n_jobs):
    """Ref 3-type pumps: transverse chambers, sealing surfaces and the four-chamber flow."""

    d = validate_model(CchgpDesign, data, where).check(f"geometry: {where}")
    N, mt, H = d.teeth, d.transverse_module_mm, d.width_mm
    alpha, beta = np.radians(d.transverse_pressure_angle_deg), np.radians(d.helix_angle_deg)
    t0 = time.perf_counter()
    tc = transverse_chambers(N, alpha, n_steps=steps, n_jobs=n_jobs)
    rot = float(cchgp.helix_rotation(H, beta, N, mt))
    vol = helical_volumes(tc, rot)
    flow = cchgp_kinematic_flow(vol)
    seconds = time.perf_counter() - t0
    cr = float(cchgp.helix_contact_ratio(H, beta, mt))
    qa = float(cchgp.mean_flow(N, mt, alpha, H))              # mm^3/rad, untruncated tip (E19)
    pa = float(cchgp.flow_fluctuation(cr, N, mt, alpha, H)) if cr <= 1.5 else float("nan")
    norm = mt * mt * H                                        # mm^3/rad of Q/(m_t^2 H omega)
    summary = {"design": d.name, "teeth": N, "center_distance_mm": mt * N,
               "contact_mode": "continuous-contact", "helix_contact_ratio": cr,
               **flow_summary(flow, qa / norm, pa / norm, norm * 2.0 * np.pi / 1e3,
                              len(vol.phi), seconds, tc.result.conservation_error)}
    out.mkdir(parents=True, exist_ok=True)
    table = cchgp_table_from_chambers(tc, alpha, mt * 1e-3, H * 1e-3, beta)
    table.inputs.update({"design": str(design), "steps": steps})
    stamp(table, cchgp_design_record(d))
    with atomic_path(out / "geometry.npz") as tmp:
        table.save(tmp)
    lines = ["phi_deg,q_numerical"] + [f"{np.degrees(p):.6f},{q:.10g}"
                                        for p, q in zip(vol.phi, flow.q_out)]
    write_text(out / "flow.csv", "\n".join(lines) + "\n")
    write_text(out / "summary.json", json.dumps(summary, indent=2))
    return summary


def run_geometry(design, out, steps=1000, center_distance_mm=None, casing_radius_mm=None,
                 n_jobs=2):
    """Run the chamber model of ``design`` and write its folder; returns summary.json's record.

    Into the new (or empty) folder ``out``: ``geometry.npz``, ``flow.csv``, ``summary.json``
    and (involute pumps) ``geometry.html``. Bad input raises :class:`InputError` before any
    work is done.
    """
    out = check_out(out, "geometry")
    if steps < MIN_STEPS:
        raise InputError(f"geometry: --steps {steps} is too small (allowed: >= {MIN_STEPS})")
    if steps > MAX_STEPS:
        raise InputError(f"geometry: --steps {steps} is too large (allowed: {MIN_STEPS} .. "
                         f"{MAX_STEPS}, as for simulate; the chamber table grows with the steps)")
    n_jobs = processes(check_n_jobs(n_jobs, "geometry: --n-jobs: "))
    data, where = read_design(design)
    if data.get("family") == "cchgp":
        return run_cchgp(design, data, where, out, steps, n_jobs)
    pair = load_design(design)
    if pair.module is None or pair.width is None:
        raise InputError("geometry: the design needs 'module_mm' and 'width_mm'")
    mm = pair.module * 1e3
    check_operating_geometry(pair, None if center_distance_mm is None else center_distance_mm / 1e3,
                             None if casing_radius_mm is None else casing_radius_mm / 1e3,
                             where="geometry: --center-distance-mm/--casing-radius-mm: geometry")
    design_record = involute_design_record(pair)      # the design file's own pair
    if center_distance_mm is not None:
        pair = dataclasses.replace(pair, center_distance=center_distance_mm / 1e3)
    check_outline(pair, where=f"geometry: {design}", chambers=True)   # before any polygon
    a = None if center_distance_mm is None else center_distance_mm / mm
    rc = None if casing_radius_mm is None else casing_radius_mm / mm
    t0 = time.perf_counter()
    transverse = chamber_areas(pair, n_steps=steps, center_distance=a, casing_radius=rc,
                               n_jobs=n_jobs)
    table = involute_table_from_chambers(pair, transverse)
    result = transverse
    if pair.helix_angle:
        # Section 3.3.1: volumes from the transverse area curves over the helix (Eqs 71-75)
        result = helical_result(transverse, table.rotation)
    flow = kinematic_flow(result)
    seconds = time.perf_counter() - t0
    summary = geometry_summary(pair, result, flow, seconds)
    out.mkdir(parents=True, exist_ok=True)
    table.inputs.update({"design": design, "steps": steps})
    stamp(table, design_record)
    with atomic_path(out / "geometry.npz") as tmp:
        table.save(tmp)
    single = summary["contact_mode"] == "single-flank"
    _, _, ang, qa = analytic_flow(pair, result.geometry.center_distance, single)
    pitch = 2.0 * np.pi / pair.teeth
    qa_rev = np.interp(np.mod(result.phi, pitch), np.append(ang, pitch), np.append(qa, qa[0]))
    lines = ["phi_deg,q_numerical,q_analytical_phase_free"] + [
        f"{np.degrees(p):.6f},{qn:.10g},{qb:.10g}" for p, qn, qb in zip(result.phi, flow.q_out, qa_rev)]
    write_text(out / "flow.csv", "\n".join(lines) + "\n")
    write_text(out / "summary.json", json.dumps(summary, indent=2))
    write_text(out / "geometry.html", geometry_page(pair, result, flow, summary,
                                            chamber_snapshots(result.geometry)))
    return summary
