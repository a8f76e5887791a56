"""Chamber model and simulator over many kinematically feasible designs of ``table15_asymmetric``.

python benchmarks/bench_feasible_sweep.py [--run-dir RUN] [--n 300] [--steps N] [--n-jobs 2]
                                          [--build-only] [--seed 0]

Draws ``--n`` designs, as evenly as the run allows over the tooth counts 10..15, from the
feasible Sobol points (``evaluations.parquet``, stage ``sobol``) and the Pareto fronts
(``pareto.csv``) of a ``table15_asymmetric`` run folder. Without ``--run-dir`` the campaign is run
first with z = 10..15 and a reduced budget into a temporary folder. Each design is sized as
``gearopt verify`` sizes it (:func:`gearopt.services.verify.size_pair`: 20 cm^3/rev, face width
10 modules, dual-flank centre distance, the Section 4.4 grooves made for it), its chamber table
is built and one revolution is simulated at 2000 rpm / 200 bar (VT), over ``--n-jobs`` joblib
processes.

Prints the count built, the count simulated with a finite eta_v in (0, 1], the failure reasons
(exception class and first line of the message, numbers masked, grouped, with the stage:
``size``, ``prepare`` (the simulation input and its grooves), ``table``, ``simulate``), the
tables' Rule 5 error and displacement over the kinematic one, and the seconds per design.
Every failure is caught and tabulated.

Measured on 2 shared cores, a z = 10..15 run with 16384 Sobol designs per tooth count (36 front
and 264 Sobol designs), ``--steps 360 --build-only``: before the chamber model dropped the
gear-overlap faces of its deformed DCs 191 of 300 built (109 GEOS ``TopologyException``: 99
"side location conflict", 10 "found non-noded intersection"), after it 300 of 300, the 191
unchanged to the last bit; 2.2 s per design. The displacement of 98 of the 300 tables was then
1.2 to 1.6 times the kinematic one (their deformed DC's area never exceeded the undeformed one,
so the Rule 2 switch never came); simulated (``--n 30 --steps 360 --seed 1``) all 30 ran with
eta_v in (0, 1]: median 0.82 for the 19 with the kinematic displacement, 0.49 for the 11 with
that defect; 14 s per design on 2 processes (40 s with the default steps). The switch at the
deformed area's maximum (:mod:`gearmodel.chambers.revolution`) brought 26 of 26 checked
designs within 1 % of the kinematic displacement (17 before).
"""

from __future__ import annotations

import argparse
import math
import re
import tempfile
import time
import traceback
from collections import Counter
from pathlib import Path

import numpy as np
import pandas as pd

#: tooth counts of the sweep
TEETH = tuple(range(10, 16))
#: the operating point of the sweep
SPEED_RPM, DELTA_P_BAR, CIRCUIT = 2000.0, 200.0, "VT"
_COLUMNS = ("teeth", "x", "ha", "hb", "alpha_d_deg", "alpha_c_deg", "rho_d", "rho_c")


# ----------------------------------------------------------------------------------------
# designs
# ----------------------------------------------------------------------------------------
def run_reduced_campaign(out_dir, n_designs=8192, pop_size=40, generations=30, islands=2,
                         n_jobs=2):
    """Run ``campaigns/table15_asymmetric.yaml`` with z = 10..15 and a reduced budget into
    ``out_dir``; returns the run folder."""
    from gearopt.campaign.runner import run_campaign
    from gearopt.inputs.campaign import load_campaign

    path = Path(__file__).resolve().parents[1] / "campaigns" / "table15_asymmetric.yaml"
    c = load_campaign(path)
    c = c.model_copy(update={
        "teeth": list(TEETH), "n_jobs": int(n_jobs),
        "sobol": c.sobol.model_copy(update={"n_designs": int(n_designs)}),
        "nsga2": c.nsga2.model_copy(update={"pop_size": int(pop_size),
                                            "generations": int(generations),
                                            "islands": int(islands)})})
    return Path(run_campaign(c, out_dir=out_dir, verbose=False, report=False))


def draw_designs(run_dir, n=300, seed=0, teeth=TEETH):
    """``n`` design rows (dicts of :data:`_COLUMNS` and ``source``) of a run folder: per
    tooth count an equal share, half from its Pareto front rows (``pareto.csv``, all fronts)
    and the rest from its feasible Sobol points; a tooth count short of designs leaves its
    share to the others."""
    run_dir = Path(run_dir)
    rng = np.random.default_rng(seed)
    pools = {}
    ev = pd.read_parquet(run_dir / "evaluations.parquet",
                         columns=[*_COLUMNS, "stage", "feasible"])
    sob = ev[(ev["stage"] == "sobol") & ev["feasible"].astype(bool)]
    front = pd.read_csv(run_dir / "pareto.csv").dropna(subset=["x"])
    for z in teeth:
        f = front[front["teeth"] == z].drop_duplicates(subset=list(_COLUMNS))
        s = sob[sob["teeth"] == z].drop_duplicates(subset=list(_COLUMNS))
        f = f.iloc[rng.permutation(len(f))]
        s = s.iloc[rng.permutation(len(s))]
        # alternate front and Sobol rows so that any prefix mixes both
        rows, i, j = [], 0, 0
        while i < len(f) or j < len(s):
            if i < len(f):
                rows.append({**{k: f.iloc[i][k] for k in _COLUMNS}, "source": "front"})
                i += 1
            if j < len(s):
                rows.append({**{k: s.iloc[j][k] for k in _COLUMNS}, "source": "sobol"})
                j += 1
        pools[z] = rows
    out, k = [], 0
    while len(out) < n and any(pools.values()):
        z = teeth[k % len(teeth)]
        if pools[z]:
            out.append(pools[z].pop(0))
        k += 1
    for r in out:
        r["teeth"] = int(r["teeth"])
        for c in _COLUMNS[1:]:
            r[c] = float(r[c])
    return out


# ----------------------------------------------------------------------------------------
# one design
# ----------------------------------------------------------------------------------------
def _reason(exc):
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0] if text else ''}"


def _group(reason):
    """A failure reason with its numbers (coordinates, values) masked, for grouping."""
    return re.sub(r"[-+]?\d+\.\d+(?:[eE][-+]?\d+)?", "#", reason)


def sweep_one(row, steps=None, simulate=True, revolutions=1):
    """Size, build and (optionally) simulate one design row; never raises.

    Returns a dict with the design, ``built`` (bool), ``status`` (``ok`` or the failed stage
    ``size``, ``prepare``, ``table``, ``simulate``), ``reason`` (class and first message
    line), ``eta_v``, ``conservation`` (the table's Rule 5 error), ``displacement_ratio``
    (the table's displacement over the kinematic one of :func:`gearmodel.evaluate`, both for
    the sized pair) and the seconds of the table and of the simulation.
    """
    rec = {**row, "built": False, "status": "size", "reason": "", "eta_v": math.nan,
           "conservation": math.nan, "displacement_ratio": math.nan,
           "table_seconds": math.nan, "sim_seconds": math.nan}
    t0 = time.perf_counter()
    try:
        from gearopt.inputs.design import pair_mapping
        from gearopt.services.simulate import build_table, simulate_prepared, variant
        from gearopt.services.verify import size_pair

        pair = size_pair(row)
        data = {"design": pair_mapping(pair)}
        if steps is not None:             # a multiple of 2N, as gearopt verify rounds it
            per = 2 * pair.teeth
            data["geometry"] = {"steps": per * max(math.ceil(int(steps) / per), 3)}
        k = int(revolutions)
        data["solver"] = {"max_revolutions": k, "min_revolutions": min(k, 3)}
        rec["status"] = "prepare"         # the simulation input with its Section 4.4 grooves
        prep = variant(data, f"sweep z={pair.teeth}", None, circuit=CIRCUIT,
                       operating_point={"speed_rpm": SPEED_RPM, "delta_p_bar": DELTA_P_BAR})
        rec["status"] = "table"
        table = build_table(prep)
        rec["table_seconds"] = time.perf_counter() - t0
        rec["built"] = True
        ex = table.extras
        rec["conservation"] = float(np.max(np.abs(ex["cv_sum"] - ex["total"]) / ex["total"]))
        rec["displacement_ratio"] = table.displacement / _kinematic_displacement(pair)
        if simulate:
            rec["status"] = "simulate"
            t1 = time.perf_counter()
            res, _, _, _, _ = simulate_prepared(prep, table)
            rec["sim_seconds"] = time.perf_counter() - t1
            rec["eta_v"] = float(res.metrics.get("volumetric_efficiency", math.nan))
        rec["status"] = "ok"
    except Exception as exc:              # noqa: BLE001 -- every failure is a tabulated row
        rec["reason"] = _reason(exc)
        rec["where"] = traceback.extract_tb(exc.__traceback__)[-1].name
    rec["seconds"] = time.perf_counter() - t0
    return rec


def _kinematic_displacement(pair):
    """The kinematic displacement [m^3/rev] of :func:`gearmodel.evaluate` for the sized pair
    (``2 pi q m^2 b``, Eq 125's mean flow at the dual-flank centre distance)."""
    from gearmodel import evaluate

    ev = evaluate(pair.teeth, np.array([list(pair.variables())]))
    return float(2.0 * math.pi * ev.mean_flow[0] * pair.module ** 2 * pair.width)


def sweep(rows, steps=None, n_jobs=2, simulate=True, revolutions=1):
    """:func:`sweep_one` of every row over ``n_jobs`` joblib processes; a frame."""
    from joblib import Parallel, delayed

    if n_jobs and n_jobs > 1:
        recs = Parallel(n_jobs=n_jobs)(delayed(sweep_one)(r, steps, simulate, revolutions)
                                       for r in rows)
    else:
        recs = [sweep_one(r, steps, simulate, revolutions) for r in rows]
    return pd.DataFrame(recs)


def summary(frame, simulate=True):
    """The printed summary of a sweep frame (a string)."""
    n = len(frame)
    built = int(frame["built"].sum())
    eta = frame["eta_v"]
    good = int(((eta > 0.0) & (eta <= 1.0) & np.isfinite(eta)).sum())
    lines = [f"designs: {n}", f"built: {built} of {n}"]
    if simulate:
        sim = int((frame["status"] == "ok").sum())
        lines += [f"simulated: {sim} of {built}",
                  f"finite eta_v in (0, 1]: {good} of {n}"]
        if sim:
            e = eta[frame["status"] == "ok"]
            lines.append(f"eta_v: min {e.min():.4f}, median {e.median():.4f}, "
                         f"max {e.max():.4f}; <= 0: {int((e <= 0).sum())}, "
                         f"> 1: {int((e > 1).sum())}, non-finite: "
                         f"{int((~np.isfinite(e)).sum())}")
    if built:
        b = frame[frame["built"]]
        lines.append(f"Rule 5 error: max {b['conservation'].max():.2e}; displacement / "
                     f"kinematic: {b['displacement_ratio'].min():.6f} .. "
                     f"{b['displacement_ratio'].max():.6f}")
    per_tooth = frame.groupby("teeth")["built"].agg(["sum", "count"])
    lines.append("built per tooth count: " + ", ".join(
        f"z={z}: {int(r['sum'])}/{int(r['count'])}" for z, r in per_tooth.iterrows()))
    fails = frame[frame["reason"] != ""]
    lines.append(f"failures: {len(fails)}")
    if len(fails):
        cnt = Counter(zip(fails["status"], fails["reason"].map(_group).str.slice(0, 160)))
        lines.append("  count  stage     reason")
        for (stage, reason), k in cnt.most_common():
            lines.append(f"  {k:5d}  {stage:8s}  {reason}")
    sec = frame["seconds"]
    lines.append(f"seconds per design: mean {sec.mean():.1f}, median {sec.median():.1f}, "
                 f"max {sec.max():.1f} (table {frame['table_seconds'].mean():.1f}, "
                 f"simulation {frame['sim_seconds'].mean():.1f})")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run-dir", type=Path, default=None,
                    help="a table15_asymmetric run folder (default: run it, reduced, z=10..15)")
    ap.add_argument("--n", type=int, default=300, help="designs (default 300)")
    ap.add_argument("--steps", type=int, default=None,
                    help="angular steps per revolution, rounded up to a multiple of 2N "
                         "(default the simulator's)")
    ap.add_argument("--n-jobs", type=int, default=2, help="processes (default 2)")
    ap.add_argument("--revolutions", type=int, default=1, help="simulated revolutions")
    ap.add_argument("--build-only", action="store_true", help="build the tables only")
    ap.add_argument("--seed", type=int, default=0, help="draw of the designs")
    ap.add_argument("--csv", type=Path, default=None, help="write the per-design rows")
    args = ap.parse_args(argv)
    run_dir = args.run_dir
    if run_dir is None:
        tmp = Path(tempfile.mkdtemp(prefix="sweep-run-"))
        t = time.perf_counter()
        run_dir = run_reduced_campaign(tmp, n_jobs=args.n_jobs)
        print(f"campaign: {run_dir} ({time.perf_counter() - t:.0f} s)", flush=True)
    rows = draw_designs(run_dir, args.n, args.seed)
    print(f"drawn: {len(rows)} designs from {run_dir} "
          f"({sum(r['source'] == 'front' for r in rows)} front, "
          f"{sum(r['source'] == 'sobol' for r in rows)} Sobol)", flush=True)
    t = time.perf_counter()
    frame = sweep(rows, args.steps, args.n_jobs, not args.build_only, args.revolutions)
    wall = time.perf_counter() - t
    if args.csv is not None:
        frame.to_csv(args.csv, index=False)
    print(summary(frame, not args.build_only))
    print(f"wall: {wall:.0f} s, {wall / max(len(frame), 1):.1f} s per design on "
          f"{args.n_jobs} processes")


if __name__ == "__main__":
    main()
