"""The output files of a groove campaign (:mod:`gearopt.campaign.grooves`): the evaluation
log, the front, the selection against the baseline and the drawing data of the report."""

from __future__ import annotations

import math

import numpy as np

from gearmodel.chambers.placement import ChamberGeometry
from gearmodel.grooves.space import symmetry_indices
from gearopt.search.mcdm import select
from gearopt.services import grooves as sg
from gearopt.storage.atomic import atomic_path
from gearopt.storage.store import write_json


def bounds_mm(space, m_mm):
    out = {}
    for n, lo, hi in zip(space.names, space.lower, space.upper):
        if n in sg.ANGLES:
            out[f"{n}_deg"] = [math.degrees(lo), math.degrees(hi)]
        else:
            out[f"{n}_mm"] = [lo * m_mm, hi * m_mm]
    return out


def per_candidate(cache, order):
    secs = [cache[k]["seconds"] for k in order if cache[k]["status"] == "ok"]
    return float(np.mean(secs)) if secs else None


def write_log(run_dir, order, cache, space, scorer, points):
    """``evaluations.parquet``: every candidate in order of first evaluation."""
    import pandas as pd

    rows = []
    for k in order:
        r = cache[k]
        row = {key: r[key] for key in ("key", "stage", "generation", "status", "reason",
                                       "seconds")}
        row.update({n: r[n] for n in r if n.endswith(("_mm", "_deg"))})
        row["short_circuit_mm2"] = r.get("short_circuit_mm2")
        for n in r:
            if n.startswith("bushing_"):
                row[n] = r[n]
        for i, p in enumerate(r.get("points") or []):
            suffix = "" if len(points) == 1 else f"@{i}"
            row.update({f"{key}{suffix}": v for key, v in p.items()})
        f = scorer.objective_values(r)
        for o, v in zip(scorer.objectives, f):
            row[f"objective_{o.key}"] = v
        g = scorer.G(r)
        row["cv"] = float(np.maximum(g, 0.0).sum())
        row["feasible"] = bool(row["cv"] <= 0.0)
        row["_x"] = list(map(float, r["x"]))
        rows.append(row)
    frame = pd.DataFrame(rows)
    if len(frame):
        F = np.array([scorer.F(cache[k]) for k in order])
        feas = frame["feasible"].to_numpy()
        on = np.zeros(len(frame), dtype=bool)
        if feas.any():
            from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

            idx = np.flatnonzero(feas)
            nd = NonDominatedSorting().do(F[idx], only_non_dominated_front=True)
            on[idx[nd]] = True
        frame["on_front"] = on
    else:
        frame["on_front"] = np.zeros(0, dtype=bool)
    with atomic_path(run_dir / "evaluations.parquet") as tmp:
        frame.to_parquet(tmp, index=False)
    return frame


def pick(front, campaign):
    """Row indices of the front to re-simulate: the MCDM pick, then the best of objective 1."""
    if front.empty:
        return []

    keys = [f"objective_{o.key}" for o in campaign.objectives]
    sense = np.array([-1.0 if o.sense == "max" else 1.0 for o in campaign.objectives])
    F = front[keys].to_numpy(dtype=float) * sense
    if F.shape[1] == 1:
        order = list(np.argsort(F[:, 0], kind="stable"))
    else:
        w = campaign.mcdm.weights if F.shape[1] == 2 else (1.0,) * F.shape[1]
        first = select(F, campaign.mcdm.method, w).index
        order = [first] + [i for i in np.argsort(F[:, 0], kind="stable") if i != first]
    return [int(i) for i in order[:campaign.final.count]]


def write_selected(run_dir, front, picks, final, base_full, base_search, space, layout0,
                   campaign, scorer):
    """``selected.csv`` and the summary numbers of ``meta.json``."""
    import pandas as pd

    sym0 = symmetry_indices(layout0, space.center_distance)
    rows = []
    keys = sg.RECORD_KEYS + ("shaft_torque_Nm",)
    for j, (i, fin) in enumerate(zip(picks, final)):
        r = front.loc[i]
        row = {"label": f"selected-{j}", "key": r["key"],
               **{n: r[n] for n in front.columns if n.endswith(("_mm", "_deg"))
                  and not n.startswith("bushing_")},
               "short_circuit_mm2": r["short_circuit_mm2"], "full_status": fin["status"],
               "full_reason": fin["reason"]}
        # the symmetry of the mesh grooves (the notches sit on the delivery side only)
        sym = symmetry_indices(space.layout(np.array(r["_x"]), notches=False),
                               space.center_distance)
        row.update(symmetry_mirror=sym["mirror"], symmetry_point=sym["point"])
        n = len(base_full["points"])
        for p, (pf, pb, ps, pbs) in enumerate(zip(fin["points"] or [{}] * n, base_full["points"],
                                                 _search_points(r, keys, n),
                                                 base_search["points"])):
            suffix = "" if n == 1 else f"@{p}"
            for k in keys:
                row[f"{k}{suffix}"] = pf.get(k)
                row[f"search_{k}{suffix}"] = ps.get(k)
                row[f"baseline_{k}{suffix}"] = pb.get(k)
                row[f"baseline_search_{k}{suffix}"] = pbs.get(k)
        fake = {"status": fin["status"], "points": fin["points"],
                "short_circuit_mm2": r["short_circuit_mm2"]}
        g = scorer.G(fake) if fin["status"] == "ok" else None
        row["confirmed"] = bool(g is not None and np.all(g <= 0.0))
        o = campaign.objectives[0].key
        fv = [pt.get(o) for pt in fin["points"]] if fin["points"] else []
        bv = [pt.get(o) for pt in base_full["points"]]
        if fv and all(v is not None for v in fv + bv):
            row[f"{o}_change_pct"] = 100.0 * (float(scorer.weights @ np.array(fv)) /
                                              float(scorer.weights @ np.array(bv)) - 1.0)
        rows.append(row)
    frame = pd.DataFrame(rows)
    with atomic_path(run_dir / "selected.csv") as tmp:
        frame.to_csv(tmp, index=False)
    out = {"baseline_symmetry": sym0, "baseline_full": base_full["points"],
           "baseline_search": base_search["points"]}
    if rows:
        o = campaign.objectives[0].key
        out["selected_change_pct"] = rows[0].get(f"{o}_change_pct")
        out["selected_confirmed"] = rows[0]["confirmed"]
        out["selected_symmetry"] = {"mirror": rows[0]["symmetry_mirror"],
                                    "point": rows[0]["symmetry_point"]}
    return out


def _search_points(row, keys, n):
    out = []
    for p in range(n):
        suffix = "" if n == 1 else f"@{p}"
        out.append({k: row.get(f"{k}{suffix}") for k in keys})
    return out


def write_drawing(run_dir, base, space, layout0, front, picks):
    """Gear outlines at the mesh and the groove polygons of the baseline and the selected
    layouts (mm), for the report's Figure 213 view."""
    import shapely

    m_mm = base.pair.module * 1e3
    geo = ChamberGeometry.from_pair(base.pair, center_distance=space.center_distance)
    g1, g2 = geo.gear1(np.array([0.0]))[0], geo.gear2(np.array([0.0]))[0]

    def polys(layout):
        out = {}
        for kind in ("delivery", "suction", "backflow"):
            geom = layout.groove(kind, "top")
            out[kind] = [(np.asarray(shapely.get_coordinates(p.exterior)) * m_mm).tolist()
                         for p in shapely.get_parts(geom) if not p.is_empty]
        return out

    data = {"gear1": (np.asarray(g1) * m_mm).tolist(), "gear2": (np.asarray(g2) * m_mm).tolist(),
            "addendum_radius_mm": space.addendum_radius * m_mm,
            "center_distance_mm": space.center_distance * m_mm,
            "window_mm": [v * m_mm for v in space.window],
            "layouts": {"baseline": polys(layout0)}}
    for j, i in enumerate(picks):
        data["layouts"][f"selected-{j}"] = polys(space.layout(np.array(front.loc[i, "_x"])))
    write_json(run_dir / "drawing.json", data)
