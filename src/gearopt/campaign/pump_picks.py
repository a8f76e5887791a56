"""Stage 5 of a pump campaign (:mod:`gearopt.campaign.pump`): the picks and their finishing.

The simulated front is the non-dominated set of the judged designs that meet every limit
(four objectives). The first pick is the minimum of the MCDM score (weights in the order of
:data:`gearopt.inputs.pump.OBJECTIVES`, each objective normalised over the designs that meet
the limits, so that it scores at least as well as every kinematic pick that meets them);
further picks follow in score order, a new tooth count first. When no design meets every
limit the picks are the least violating ones and ``selected.csv`` says which limit each
misses and by how much.

Each pick then gets, in ``picks/pick-K/``: ``simulation.yaml`` (the sized design at its
first duty point with the Section 4.4 overlap grooves), its groove campaign at the duty
points (``problem: grooves``, folder ``pick-K-grooves-*``), ``grooves.yaml`` (the selected
layout as polygons, or the Section 4.4 overlap layout if the campaign found none better),
``loads.json`` (a run on moving journals at the first duty point with those grooves),
``map/`` (the operating map) and ``gear.dxf``, ``grooves.dxf`` (outlines in mm). Every piece
is resumable: the groove campaign and the map by their own resume, ``loads.json`` by its
existence.
"""

from __future__ import annotations

import json
import math
import time

import numpy as np
import pandas as pd
import yaml

from gearmodel import GearPair
from gearmodel.data.validation import json_ready, validate_model
from gearopt.campaign.grooves import run_groove_campaign
from gearopt.campaign.pump_records import feasible, objective_matrix, record_table, write_csv
from gearopt.inputs.design import pair_mapping
from gearopt.inputs.grooves import GrooveCampaign
from gearopt.search.pareto import nondominated_mask
from gearopt.services.opmap import run_map
from gearopt.services.profile import outline_mm, write_dxf
from gearopt.services.pump import UNJUDGED
from gearopt.services.simulate import run_errors, simulate_prepared, variant
from gearopt.services.verify import design_steps
from gearopt.storage import store
from gearopt.storage.atomic import write_text

__all__ = ["choose_picks", "requirement_checks", "scores", "stage_picks"]

#: the limits of a pump campaign: (margin name, requirement key, unit, sense)
REQUIREMENTS = (("volumetric_efficiency", "min_volumetric_efficiency", "", "min"),
                ("max_chamber_pressure", "max_chamber_pressure_bar", "bar", "max"),
                ("min_chamber_pressure", "min_chamber_pressure_bar", "bar", "min"),
                ("bearing_load", "max_bearing_load_N", "N", "max"),
                ("tip_land", "min_tip_land_mm", "mm", "min"),
                ("envelope", "displacement within module_mm / face_width_mm / "
                             "max_outer_diameter_mm", "", "fit"),
                ("kinematic", "the kinematic constraints", "", "fit"))
#: the value a requirement compares: a record key and how it reduces over the duty points
REQUIREMENT_VALUES = {"volumetric_efficiency": ("volumetric_efficiency", min),
                      "max_chamber_pressure": ("max_chamber_pressure_bar", max),
                      "min_chamber_pressure": ("min_chamber_pressure_bar", min),
                      "bearing_load": ("bearing_load_max_N", max)}


def violation(rec):
    """Sum of the positive margins of a simulated record (0: meets every limit)."""
    return float(sum(max(v, 0.0) for v in rec["margins"].values() if v < UNJUDGED))


def scores(recs, pool, weights):
    """The MCDM score (lower is better) of ``recs``: the weighted sum of the objectives
    normalised min-max over ``pool``."""
    P = objective_matrix(pool)
    lo, hi = P.min(axis=0), P.max(axis=0)
    span = np.where(hi > lo, hi - lo, 1.0)
    w = np.asarray(weights, dtype=float)
    return ((objective_matrix(recs) - lo) / span) @ (w / w.sum())


def choose_picks(records, count, weights):
    """``(picks, pool, met)``: up to ``count`` records, the pool they were chosen from (the
    designs that meet every limit, or when none does the simulated ones) and whether the
    picks meet every limit."""
    ok = [r for r in records if r["status"] == "ok"]
    feas = [r for r in ok if feasible(r)]
    if not ok:
        return [], [], False
    if feas:
        pool = feas
        front = [r for r, keep in zip(feas, nondominated_mask(objective_matrix(feas))) if keep]
        s = scores(front, pool, weights)
        order = [front[i] for i in np.argsort(s, kind="stable")]
    else:
        pool = ok
        order = sorted(ok, key=violation)
    picks, teeth = [], set()
    for prefer_new in (True, False):
        for r in order:
            if len(picks) >= count:
                break
            if r in picks or (prefer_new and r["teeth"] in teeth):
                continue
            picks.append(r)
            teeth.add(r["teeth"])
    return picks, pool, bool(feas)


def requirement_checks(rec, limits):
    """Per requirement of the campaign: the limit, the design's value, met or not and by how
    much (positive: the margin left; negative: the shortfall, in the limit's unit)."""
    out = []
    for margin, key, unit, sense in REQUIREMENTS:
        m = rec["margins"].get(margin, UNJUDGED)
        entry = {"requirement": key, "unit": unit, "met": bool(m <= 0.0)}
        if margin in REQUIREMENT_VALUES and rec["status"] == "ok":
            vk, reduce = REQUIREMENT_VALUES[margin]
            value = reduce(p[vk] for p in rec["points"])
            limit = limits[key] if limits[key] not in (None, 0.0) else None
            entry.update(limit=limit, value=value,
                         by=None if limit is None else (value - limit if sense == "min"
                                                        else limit - value))
        elif margin == "tip_land":
            entry.update(limit=limits[key], value=rec.get("tip_land_mm"),
                         by=(rec.get("tip_land_mm") or math.nan) - limits[key])
        out.append(entry)
    return out


# ----------------------------------------------------------------------------------------
# one pick: grooves, loads, map, drawings
# ----------------------------------------------------------------------------------------
def pick_pair(rec, name):
    x = [rec[k] for k in ("x", "ha", "hb", "alpha_d", "alpha_c", "rho_d", "rho_c")]
    return GearPair(int(rec["teeth"]), *map(float, x), module=rec["module_mm"] * 1e-3,
                    width=rec["width_mm"] * 1e-3, name=name)


def _simulation_data(ctx, pair, grooves, duty, **extra):
    speed, dp, inlet, _ = duty
    j = ctx.judge
    return {"name": pair.name, "design": pair_mapping(pair), "grooves": grooves,
            "circuit": j.circuit, "fluid": j.fluid,
            "operating_point": {"speed_rpm": speed, "delta_p_bar": dp, "inlet_bar": inlet},
            **extra}


def _write_once(path, text):
    if not path.is_file():
        write_text(path, text)


def _grooves(ctx, k, pdir, pair):
    """The pick's groove campaign (resumed if begun); returns its folder."""
    c, j = ctx.campaign, ctx.judge
    g = c.search.grooves
    data = {"name": f"pick-{k}-grooves", "problem": "grooves",
            "description": f"relief grooves of pick {k} of pump campaign {c.name}",
            "simulation": "simulation.yaml",
            "operating_points": [{"speed_rpm": s, "delta_p_bar": dp, "inlet_bar": i,
                                  "weight": w, "circuit": j.circuit} for s, dp, i, w in j.duty],
            # the pre-compression notch: at 200 bar the step pressurization of each space as
            # its radial passage opens dominates the delivered ripple (the README's grooves)
            "variables": {"symmetry": "free", "faces": "same", "backflow": False,
                          "notch": True},
            "search": {"initial": g.initial, "pop_size": g.pop_size,
                       "generations": g.generations,
                       "steps": design_steps(j.steps, pair.teeth), "min_revolutions": 1,
                       "max_revolutions": 2},
            "final": {"count": 1}, "seed": c.seed, "n_jobs": ctx.n_jobs,
            "execution": c.execution.model_dump(), "output": str(pdir)}
    path = pdir / "grooves-campaign.yaml"
    _write_once(path, yaml.safe_dump(data, sort_keys=False))
    gc = validate_model(GrooveCampaign, data, str(path))
    earlier = sorted(p for p in pdir.glob(f"{data['name']}-*") if (p / "config.json").is_file())
    return run_groove_campaign(gc, campaign_path=path, out_dir=pdir, n_jobs=ctx.n_jobs,
                               verbose=ctx.verbose, resume=earlier[-1] if earlier else None)


def _weighted(row, key, weights):
    """The weighted mean over the duty points of a groove ``selected.csv`` column ``key``
    (``key@i`` per point; ``key`` alone for one point)."""
    if len(weights) == 1:
        return float(row[key])
    return float(sum(w * row[f"{key}@{i}"] for i, w in enumerate(weights)))


def _improves(row, weights):
    """Whether the groove campaign's pick is better than the baseline on the full grid: a
    lower weighted flow-ripple RMS and a weighted peak chamber pressure at most 5 % above the
    baseline's (a pick that looked better on the search grid may not be)."""
    rms, rms0 = (_weighted(row, k, weights) for k in ("flow_ripple_rms_lpm",
                                                      "baseline_flow_ripple_rms_lpm"))
    peak, peak0 = (_weighted(row, k, weights) for k in ("max_chamber_pressure_bar",
                                                        "baseline_max_chamber_pressure_bar"))
    if not rms < rms0:
        return False, (f"the groove campaign's layout does not lower the flow-ripple RMS on the "
                       f"full grid ({rms:.4g} against {rms0:.4g} L/min)")
    if peak > 1.05 * peak0:
        return False, (f"the groove campaign's layout raises the peak chamber pressure on the "
                       f"full grid ({peak:.4g} against {peak0:.4g} bar)")
    return True, ""


def _selected_layout(gdir, weights):
    """``(mapping or None, summary)``: the groove campaign's confirmed pick as a polygons
    layout (mm, both plates the same) and its change of the first objective, if it is better
    than the baseline on the full grid (:func:`_improves`)."""
    sel = gdir / "selected.csv"
    drawing = gdir / "drawing.json"
    if not (sel.is_file() and drawing.is_file()):
        return None, {"grooves": "section4.4-overlap", "grooves_reason": "no selected layout"}
    try:
        rows = pd.read_csv(sel)
    except pd.errors.EmptyDataError:
        rows = pd.DataFrame()
    if rows.empty or not bool(rows.iloc[0].get("confirmed", False)):
        return None, {"grooves": "section4.4-overlap",
                      "grooves_reason": "no layout that meets the constraints confirmed"}
    better, why = _improves(rows.iloc[0], weights)
    if not better:
        return None, {"grooves": "section4.4-overlap", "grooves_reason": why}
    polys = json.loads(drawing.read_text(encoding="utf-8"))["layouts"]["selected-0"]
    mapping = {"name": "selected", "source": f"groove campaign {gdir.name}", "kind": "polygons",
               "units": "mm", "delivery": polys["delivery"], "suction": polys["suction"]}
    change = rows.iloc[0].get("flow_ripple_rms_lpm_change_pct")
    return mapping, {"grooves": "selected", "grooves_reason": "",
                     "grooves_rms_change_pct": None if pd.isna(change) else float(change)}


def _loads(ctx, pdir, pair, grooves):
    """``loads.json``: the pick on moving journals at its first duty point (never raises)."""
    path = pdir / "loads.json"
    if path.is_file():
        return store.read_json(path)
    t0 = time.perf_counter()
    data = _simulation_data(ctx, pair, grooves, ctx.judge.duty[0],
                            mechanics={"micromotion": True})
    out = {"status": "ok", "reason": ""}
    try:
        prep = variant(data, f"pick {pair.name} loads", None)
        res, _, _, _, _ = simulate_prepared(prep, n_jobs=1)
        m = res.metrics
        out.update({k: m.get(k) for k in ("volumetric_efficiency", "flow_ripple_rms_lpm",
                                          "max_chamber_pressure_bar", "revolutions",
                                          "periodic")}, mechanics=m.get("mechanics"))
    except run_errors() as exc:
        out.update(status="failed", reason=str(exc).splitlines()[0])
    out["seconds"] = time.perf_counter() - t0
    store.write_json(path, json_ready(out))
    return out


def _map_grid(ctx):
    g, duty = ctx.campaign.search.map, ctx.judge.duty
    speeds = g.speeds_rpm or sorted({d[0] for d in duty})
    pressures = g.pressures_bar or sorted({d[1] for d in duty})
    return np.array(speeds, dtype=float), np.array(pressures, dtype=float)


def _map(ctx, pdir, pair, grooves):
    out = pdir / "map"
    data = _simulation_data(ctx, pair, grooves, ctx.judge.duty[0])
    prep = variant(data, f"pick {pair.name} map", None)
    speeds, pressures = _map_grid(ctx)
    frame, info = run_map(prep, speeds, pressures, out, n_jobs=ctx.n_jobs,
                          execution=ctx.campaign.execution,
                          resume=(out / "map.json").is_file())
    ok = frame[frame["status"] == "ok"] if "status" in frame else frame
    return {"map_points": len(frame), "map_ok": int(len(ok))}


def _drawings(pdir, pair, mapping):
    """``gear.dxf`` (the gear outline) and ``grooves.dxf`` (the plate's grooves), in mm."""
    if not (pdir / "gear.dxf").is_file():
        write_dxf(pdir / "gear.dxf", [outline_mm(pair)])
    if mapping is not None and not (pdir / "grooves.dxf").is_file():
        rings = [(np.asarray(r), True) for r in mapping["delivery"] + mapping["suction"]]
        write_dxf(pdir / "grooves.dxf", rings)


def finish_pick(ctx, k, rec):
    """Grooves, loads, map and drawings of pick ``k``; the summary dict of its row."""
    pdir = ctx.run_dir / "picks" / f"pick-{k}"
    pdir.mkdir(parents=True, exist_ok=True)
    pair = pick_pair(rec, f"pick-{k}-z{rec['teeth']}")
    _write_once(pdir / "simulation.yaml", yaml.safe_dump(
        _simulation_data(ctx, pair, ctx.judge.grooves, ctx.judge.duty[0]), sort_keys=False))
    ctx.say(f"  pick {k} (z = {rec['teeth']}): groove campaign")
    gdir = _grooves(ctx, k, pdir, pair)
    mapping, summary = _selected_layout(gdir, ctx.judge.weights)
    grooves = ctx.judge.grooves
    if mapping is not None:
        _write_once(pdir / "grooves.yaml", yaml.safe_dump(mapping, sort_keys=False))
        grooves = str((pdir / "grooves.yaml").resolve())
    ctx.say(f"  pick {k}: loads on moving journals")
    loads = _loads(ctx, pdir, pair, grooves)
    ctx.say(f"  pick {k}: operating map")
    summary.update(_map(ctx, pdir, pair, grooves))
    _drawings(pdir, pair, mapping)
    mech = loads.get("mechanics") or {}
    summary.update(loads_status=loads["status"], loads_reason=loads["reason"],
                   eccentricity_ratio_max=mech.get("eccentricity_ratio_max"),
                   min_tip_gap_um=mech.get("min_tip_gap_um"))
    # the folder names carry the time of the run: kept beside the pick, not in selected.csv
    store.write_json(pdir / "summary.json", {**summary, "groove_run": gdir.name,
                                             "loads_seconds": loads.get("seconds")})
    return summary


# ----------------------------------------------------------------------------------------
# the stage
# ----------------------------------------------------------------------------------------
def _all_records(ctx):
    """``(records, meta)``: every judged design of stages 3 and 4 once (the first time it
    was judged) and its ``stage``, ``generation`` and ``kinematic_pick``."""
    first = {}
    for name in ("rerank.csv", "search.csv"):
        path = ctx.run_dir / name
        if not (path.is_file() and path.stat().st_size):
            continue
        try:
            frame = pd.read_csv(path)
        except pd.errors.EmptyDataError:
            continue
        for _, r in frame.iterrows():
            if r["key"] in ctx.cache and r["key"] not in first:
                first[r["key"]] = {"stage": r["stage"], "generation": int(r["generation"]),
                                   "kinematic_pick": bool(r["kinematic_pick"])}
    return [ctx.cache[k] for k in first], list(first.values())


def stage_picks(ctx):
    """``selected.csv``, ``front.csv``, ``evaluations.csv`` and ``picks/``."""
    c = ctx.campaign
    records, meta = _all_records(ctx)
    picks, pool, met = choose_picks(records, c.search.picks, c.mcdm.weights)
    table = record_table(records, meta)
    feas = [r for r in records if feasible(r)]
    table["on_front"] = False
    if feas:
        mask = nondominated_mask(objective_matrix(feas))
        front_keys = {r["key"] for r, keep in zip(feas, mask) if keep}
        table["on_front"] = table["key"].isin(front_keys)
    if pool:
        ok = table["status"] == "ok"
        table.loc[ok, "score"] = scores([r for r in records if r["status"] == "ok"], pool,
                                        c.mcdm.weights)
    write_csv(table, ctx.run_dir / "evaluations.csv")
    write_csv(table[table["on_front"]], ctx.run_dir / "front.csv")
    rows = []
    for k, rec in enumerate(picks):
        # selected.csv is the same for a resumed run as for an uninterrupted one: no times
        row = table[table["key"] == rec["key"]].drop(columns=["seconds"]).iloc[0].to_dict()
        checks = requirement_checks(rec, ctx.judge.limits)
        (ctx.run_dir / "picks" / f"pick-{k}").mkdir(parents=True, exist_ok=True)
        store.write_json(ctx.run_dir / "picks" / f"pick-{k}" / "requirements.json", checks)
        row.update(label=f"pick-{k}", meets_requirements=all(ch["met"] for ch in checks),
                   unmet="; ".join(_shortfall(ch) for ch in checks if not ch["met"]))
        row.update(finish_pick(ctx, k, rec))
        rows.append(row)
    selected = pd.DataFrame(rows)
    write_csv(selected, ctx.run_dir / "selected.csv")
    kin = table[table["kinematic_pick"]]
    score = dict(zip(table["key"], table["score"])) if "score" in table else {}
    ok = table[table["status"] == "ok"]
    return {"picks": [r["key"] for r in picks], "meet_requirements": met,
            "kinematic_picks": kin["key"].tolist(),
            "picks_changed": int(len({r["key"] for r in picks} - set(kin["key"]))),
            "tip_width_kinematic_picks": kin["tip_width"].tolist(),
            "tip_width_picks": [r["tip_width"] for r in picks],
            "score_picks": [score.get(r["key"]) for r in picks],
            "score_kinematic_picks": [score.get(k) for k in kin["key"]],
            "kinematic_picks_feasible": kin["feasible"].astype(bool).tolist(),
            "rank_correlation_of1_ripple": {
                str(z): rank_correlation(g["of1"], g["flow_ripple_rms_lpm"])
                for z, g in ok.groupby("teeth")},
            "no_design_meets": unmet_by_all(records, ctx.judge.limits),
            "front": int(table["on_front"].sum())}


def _shortfall(check):
    """``"min_volumetric_efficiency (short by 0.099)"`` of a requirement a pick misses."""
    if check.get("by") is None:
        return check["requirement"]
    unit = f" {check['unit']}" if check["unit"] else ""
    return f"{check['requirement']} (short by {-check['by']:.3g}{unit})"


def rank_correlation(a, b):
    """Spearman's rank correlation of two samples (NaN below three points)."""
    from scipy.stats import spearmanr

    if len(a) < 3:
        return float("nan")
    rho = spearmanr(a, b).statistic
    return float(rho) if np.isfinite(rho) else float("nan")


def unmet_by_all(records, limits):
    """The requirements no simulated design meets, each with the best value reached and by how
    much it falls short (in the limit's unit)."""
    ok = [r for r in records if r["status"] == "ok"]
    out = []
    for margin, key, unit, _ in REQUIREMENTS:
        if not ok or any(r["margins"].get(margin, UNJUDGED) <= 0.0 for r in ok):
            continue
        best = min(ok, key=lambda r: r["margins"].get(margin, UNJUDGED))
        check = next(c for c in requirement_checks(best, limits) if c["requirement"] == key)
        out.append({"requirement": key, "unit": unit, "limit": check.get("limit"),
                    "best": check.get("value"), "short_by": (None if check.get("by") is None
                                                             else -check["by"]),
                    "design": best["key"]})
    return out
