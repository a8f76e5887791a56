"""Operating maps: a design or simulation file simulated over a grid of speeds and
pressure rises, as pump catalogues show them. Shared by ``gearopt map`` and
:func:`gearopt.api.map_design`.

The chamber table is built once (speed and pressure do not change the geometry) and saved as
``geometry.npz``; every point is one task (joblib's loky processes or a Dask cluster) whose
summary is written atomically to ``points/<i>_<j>.json`` as soon as it finishes, so a killed
map resumed with ``resume`` re-runs only the points without a file. A point the simulator
cannot run is a row with its reason. ``map.csv`` holds one row per point (the summary keys of
``gearopt simulate`` and the mechanics keys), ``map.json`` the grid and the timings.
"""

from __future__ import annotations

import copy
import json
import math
import time
from pathlib import Path

import numpy as np

from gearmodel.data.validation import json_ready
from gearopt.errors import InputError
from gearopt.inputs.limits import MAX_MAP_POINTS, SECONDS_PER_REVOLUTION
from gearopt.reports.opmap import build_map_report
from gearopt.services.simulate import (
    run_errors,
    simulate_prepared,
    table_in,
    variant,
)
from gearopt.storage.atomic import atomic_path, check_out, write_text
from gearopt.storage.execution import check_n_jobs, check_scheduler, executor, processes
from gearopt.storage.progress import clock

#: the summary keys of every row of map.csv (then the mechanics keys)
KEYS = ("volumetric_efficiency", "mean_outlet_flow_lpm", "kinematic_mean_flow_lpm",
        "flow_ripple_p2p_lpm", "flow_ripple_rms_lpm", "pressure_ripple_p2p_bar",
        "mean_delivery_pressure_bar", "max_chamber_pressure_bar", "min_chamber_pressure_bar",
        "max_gas_volume_fraction", "mass_balance_error", "revolutions", "periodic",
        "seconds_per_revolution")
MECHANICS = ("shaft_torque_Nm", "ideal_torque_Nm", "axial_force_driver_N",
             "axial_force_driven_N", "eccentricity_ratio_max", "min_tip_gap_um",
             "dual_flank_fraction", "casing_contact_fraction", "mesh_penetration_max_um")


def parse_grid(text, option, low, high):
    """Values of ``A:B:N`` (``N`` evenly spaced from ``A`` to ``B``) or ``V1,V2,...``, each in
    ``[low, high]``; a bad grid names ``option`` and the allowed form."""
    s = str(text).strip()
    try:
        if ":" in s:
            a, b, n = s.split(":")
            n = int(n)
            if n < 1 or n > 200:
                raise ValueError
            vals = np.linspace(float(a), float(b), n) if n > 1 else np.array([float(a)])
        else:
            vals = np.array([float(v) for v in s.split(",") if v.strip()])
    except ValueError:
        raise InputError(f"map: {option} {text!r}: allowed 'A:B:N' (N from 1 to 200) or a "
                         "comma list of numbers") from None
    if vals.size == 0 or not np.all(np.isfinite(vals)):
        raise InputError(f"map: {option} {text!r}: no finite values")
    bad = vals[(vals < low) | (vals > high)]
    if bad.size:
        raise InputError(f"map: {option} {bad[0]:g}: allowed [{low:g}, {high:g}]")
    return [float(v) for v in vals]


def _point_prep(prep, speed, dp):
    return variant(prep.spec.model_dump(), prep.where, None,
                   operating_point={"speed_rpm": speed, "delta_p_bar": dp})


def _run_point(prep, table, speed, dp, path):
    """Simulate one point and write its record (never raises for a failed simulation)."""
    t0 = time.perf_counter()
    rec = {"speed_rpm": speed, "delta_p_bar": dp, "circuit": prep.circuit}
    try:
        p = _point_prep(prep, speed, dp)
        res, _, _, _, _ = simulate_prepared(p, table)
        m = res.metrics
        rec.update({"status": "ok", "reason": ""})
        rec.update({k: m.get(k) for k in KEYS})
        mech = m.get("mechanics") or {}
        rec.update({k: mech.get(k) for k in MECHANICS})
        peaks = {name: float(np.hypot(v[0], v[1]))
                 for name, v in (mech.get("bearing_load_max_N") or {}).items()}
        for name, v in peaks.items():
            rec[f"bearing_load_max_{name}_N"] = v
        if peaks:
            rec["bearing_load_max_N"] = max(peaks.values())
    except run_errors() as exc:
        rec.update({"status": "failed", "reason": str(exc).splitlines()[0]})
    rec["seconds"] = time.perf_counter() - t0
    write_text(path, json.dumps(json_ready(rec)))
    return rec


def point_seconds(prep):
    """``(low, high)``: the estimated seconds of one map point on one core, from the
    revolution bounds of its solver (``min_revolutions`` when it is periodic at once,
    ``max_revolutions`` when it never is) and the cost of its sub-models per revolution
    (:data:`gearopt.inputs.limits.SECONDS_PER_REVOLUTION`)."""
    spec = prep.spec
    per_rev = SECONDS_PER_REVOLUTION["fixed"]
    numpy_model = (spec.solver.kernel == "numpy" or spec.mechanics.casing.profile
                   or spec.mechanics.casing.wear == "record" or spec.lateral.axial == "dynamic")
    if numpy_model:
        per_rev *= SECONDS_PER_REVOLUTION["numpy"]
    elif spec.lateral.model == "reynolds":
        per_rev *= SECONDS_PER_REVOLUTION["reynolds"]
    elif spec.mechanics.micromotion:
        per_rev *= SECONDS_PER_REVOLUTION["micromotion"]
    return spec.solver.min_revolutions * per_rev, spec.solver.max_revolutions * per_rev


def map_estimate(prep, n_speeds, n_pressures, n_jobs):
    """``(seconds low, seconds high, text)``: the number of simulations of a map and the
    estimated time on ``n_jobs`` processes, said before it starts."""
    n = n_speeds * n_pressures
    lo, hi = point_seconds(prep)
    workers = max(min(processes(n_jobs), n), 1)
    rounds = math.ceil(n / workers)
    low, high = rounds * lo, rounds * hi
    solver = prep.spec.solver
    text = (f"{n} simulation{'s' if n > 1 else ''} ({n_speeds} speed{'s' if n_speeds > 1 else ''}"
            f" x {n_pressures} pressure{'s' if n_pressures > 1 else ''}) on {workers} "
            f"process{'es' if workers > 1 else ''}: about {clock(low)} to {clock(high)} "
            f"({solver.min_revolutions} to {solver.max_revolutions} revolutions a point, "
            f"about {lo / solver.min_revolutions:g} s each)")
    return low, high, text


def check_map_size(prep, speeds, pressures, n_jobs, max_points=None):
    """Refuse a map of more than ``max_points`` points (default
    :data:`gearopt.inputs.limits.MAX_MAP_POINTS`), naming the count, the time it would take
    and how to ask for it; returns the estimate's text."""
    limit = MAX_MAP_POINTS if max_points is None else int(max_points)
    if limit < 1:
        raise InputError(f"map: --max-points {limit}: allowed >= 1")
    n = len(speeds) * len(pressures)
    _, _, text = map_estimate(prep, len(speeds), len(pressures), n_jobs)
    if n > limit:
        raise InputError(f"map: {n} points ({len(speeds)} speeds x {len(pressures)} pressures)"
                         f": more than the {limit} allowed (allowed: at most {limit} points, "
                         f"each a whole simulation; this map: {text.split(': ', 1)[1]}); give "
                         f"--max-points {n} (api: max_points={n}) to run it")
    return text


def map_spec(prep, speeds, pressures):
    """What defines a map (compared on resume)."""
    return {"design": prep.design_name, "input": prep.spec.model_dump(mode="json"),
            "speeds_rpm": list(speeds), "pressures_bar": list(pressures)}


def run_map(prep, speeds, pressures, out, n_jobs=2, execution=None, resume=False,
            progress=None, max_points=None, announce=None):
    """Simulate the grid into ``out``; returns ``(frame, info)``.

    ``out`` is a new (or empty) folder, or with ``resume`` a map folder of the same grid and
    input: its finished points are kept and only the others run. A grid of more than
    ``max_points`` points (default :data:`MAX_MAP_POINTS`) is refused before anything is
    written; ``announce(text)`` is told the number of simulations and the time estimated.
    """
    import pandas as pd

    out = Path(out)
    check_n_jobs(n_jobs, "map: --n-jobs: ")
    estimate = check_map_size(prep, speeds, pressures, n_jobs, max_points)
    if execution is not None and getattr(execution, "backend", "loky") == "dask":
        check_scheduler(execution.scheduler, "map: --scheduler")
        if getattr(execution, "workers", 1) == -1:          # --n-jobs -1: every core
            execution = copy.copy(execution)
            execution.workers = processes(-1)
    spec = map_spec(prep, speeds, pressures)
    if resume:
        f = out / "map.json"
        if not f.is_file():
            raise InputError(f"map: --resume {out}: no map.json (not a map folder)")
        old = json.loads(f.read_text(encoding="utf-8"))
        if old.get("spec") != json.loads(json.dumps(spec)):
            raise InputError(f"map: --resume {out}: the folder holds another map (grid or "
                             "input differ); start a new folder")
    else:
        check_out(out, "map")
        for speed in speeds:                      # every point checked before any work
            for dp in pressures:
                _point_prep(prep, speed, dp)
    if announce is not None:
        announce(estimate)
    out.mkdir(parents=True, exist_ok=True)
    (out / "points").mkdir(exist_ok=True)
    t0 = time.perf_counter()
    table = table_in(out / "geometry.npz", prep, processes(n_jobs), "map geometry")
    write_text(out / "map.json", json.dumps({"spec": spec, "status": "running"}, indent=2))
    tasks, done = [], []
    for i, speed in enumerate(speeds):
        for j, dp in enumerate(pressures):
            path = out / "points" / f"{i:03d}_{j:03d}.json"
            if path.is_file():
                done.append(json.loads(path.read_text(encoding="utf-8")))
            else:
                tasks.append((prep, table, speed, dp, path))
    reused = len(done)
    start = time.perf_counter()
    with executor(execution, n_jobs) as map_tasks:
        for k, rec in enumerate(map_tasks(_run_point, tasks)):
            done.append(rec)
            if progress is not None:
                el = time.perf_counter() - start
                eta = el / (k + 1) * (len(tasks) - k - 1)
                progress(k + 1, len(tasks), rec, eta)
    wall = time.perf_counter() - start
    frame = pd.DataFrame(done).sort_values(["speed_rpm", "delta_p_bar"]).reset_index(drop=True)
    own = float(sum(r["seconds"] for r in done[reused:]))
    info = {"spec": spec, "status": "done", "points": len(done), "simulated": len(tasks),
            "reused": reused, "failed": int((frame["status"] != "ok").sum()),
            "wall_seconds": wall, "sum_point_seconds": own,
            "wall_over_sum": wall / own if own > 0 else None,
            "total_seconds": time.perf_counter() - t0, "n_jobs": n_jobs}
    with atomic_path(out / "map.csv") as tmp:
        frame.to_csv(tmp, index=False)

    write_text(out / "report.html", build_map_report(frame, info))
    write_text(out / "map.json", json.dumps(info, indent=2))
    return frame, info


def fmt_eta(seconds):
    return f"{seconds / 60:.1f} min" if seconds >= 90 else f"{math.ceil(seconds)} s"
