"""Run a campaign: one problem per tooth count in parallel, then fronts, picks and files.

A run never overwrites anything: it makes a new folder ``OUTPUT/NAME-YYYYmmdd-HHMMSS`` and
writes every file atomically:

``campaign.yaml``       the resolved campaign (defaults filled in)
``meta.json``           versions, seed, timings, Sobol statistics per tooth count
``evaluations.parquet`` every evaluated design (Sobol and NSGA-II)
``pareto.csv``          the fronts per tooth count and the global front
``selected.csv``        the MCDM pick per tooth count (a Table-15-like table)
``report.html``         the plotly report
"""

from __future__ import annotations

import json
import platform
import sys
import time
from importlib import metadata
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import yaml
from joblib import Parallel, delayed

from gearmodel import evaluate

from .atomic import atomic_path, new_run_dir, write_text
from .mcdm import select
from .optimize import optimize_tooth_count
from .pareto import pareto_mask
from .problem import InvolutePumpProblem

USER_VARS = ("x", "ha", "hb", "alpha_d_deg", "alpha_c_deg", "rho_d", "rho_c")
#: a constraint counts as active at a selected design when its margin is within this
#: distance of zero (module units; about 1/1000 of a module). Eq 302's margin is
#: ``|g| - eps`` with ``g`` ~ 1e-15 at a solution, so it is active only when ``|g|`` comes
#: within a tenth of ``eps``.
ACTIVE_TOL = 1e-3


def active_constraints(names, margins, eps):
    """Names of the constraints whose margins are within tolerance of the bound."""
    tol = np.array([0.1 * eps if n.startswith("eq302") else ACTIVE_TOL for n in names])
    return [n for n, g, t in zip(names, margins, tol) if g > -t]


def _versions():
    out = {"python": sys.version.split()[0], "platform": platform.platform()}
    for pkg in ("gearopt", "numpy", "scipy", "pymoo", "pandas", "pyarrow", "joblib", "plotly",
                "pydantic", "shapely"):
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = None
    return out


def _solve(campaign, tw, z, seed, verbose):
    problem = InvolutePumpProblem(z, campaign.space(), campaign.constraints.settings(tw))
    nsga = campaign.nsga2
    res = optimize_tooth_count(
        problem, sobol_n=campaign.sobol.n_designs, pop_size=nsga.pop_size,
        generations=nsga.generations, islands=nsga.islands, seed=seed, crossover_eta=nsga.crossover_eta,
        crossover_prob=nsga.crossover_prob, mutation_eta=nsga.mutation_eta, verbose=verbose,
        label=f"z={z}" + (f", TW={tw:g}" if len(campaign.constraints.tip_widths) > 1 else ""))
    res.tip_width_min = tw
    return res


def solve_all(campaign, n_jobs=None, verbose=True):
    """Results per case (tip-width value, tooth count), in the campaign's order.

    Each case gets its own child of ``SeedSequence(campaign.seed)``, spawned in the order of
    :attr:`Campaign.cases`, so the same file and seed give the same result for any n_jobs.
    """
    cases = campaign.cases
    seeds = np.random.SeedSequence(campaign.seed).spawn(len(cases))
    n_jobs = campaign.n_jobs if n_jobs is None else n_jobs
    if n_jobs == 1 or len(cases) == 1:
        return [_solve(campaign, tw, z, s, verbose) for (tw, z), s in zip(cases, seeds)]
    return Parallel(n_jobs=n_jobs, backend="loky")(
        delayed(_solve)(campaign, tw, z, s, verbose) for (tw, z), s in zip(cases, seeds))


def _user_columns(space, X):
    return space.to_user(X)


def evaluations_table(campaign, results):
    """All evaluations as a pyarrow Table (variables in user units, margins as float32)."""
    space = campaign.space()
    names = campaign.constraints.settings().names()
    parts = []
    for r in results:
        cols = {"teeth": np.full(len(r.X), r.teeth, dtype=np.int16),
                "tip_width_min": np.full(len(r.X), r.tip_width_min),
                "stage": np.where(r.stage == 0, "sobol", "nsga2"),
                "generation": r.generation, "island": r.island}
        cols.update(_user_columns(space, r.X))
        cols.update(of1=r.F[:, 0], of2=r.F[:, 1], cv=r.cv, feasible=r.feasible)
        for k, n in enumerate(names):
            cols[n] = r.G[:, k].astype(np.float32)
        parts.append(pa.table(cols))
    return pa.concat_tables(parts)


def fronts_frame(campaign, results):
    """The per-tooth-count fronts and the global front as one DataFrame (pareto.csv)."""
    space = campaign.space()
    rows = []
    for r in results:
        d = {"front": "teeth", "tip_width_min": r.tip_width_min, "teeth": r.teeth,
             "of1": r.F[r.front, 0], "of2": r.F[r.front, 1]}
        d.update(_user_columns(space, r.X[r.front]))
        rows.append(pd.DataFrame(d))
    per = pd.concat(rows, ignore_index=True) if rows else pd.DataFrame()
    if len(per):
        globs = []
        for _, grp in per.groupby("tip_width_min", sort=False):
            glob = grp[pareto_mask(grp[["of1", "of2"]].to_numpy())].copy()
            glob["front"] = "global"
            globs.append(glob.sort_values(["of1", "of2"], kind="stable"))
        per = pd.concat([per, *globs], ignore_index=True)
    cols = ["front", "teeth", "of1", "of2", *USER_VARS, "tip_width_min"]
    return per.reindex(columns=cols)


def selected_frame(campaign, results):
    """MCDM pick per tooth count with its contact ratio, tip width, BC and active constraints."""
    space = campaign.space()
    rows, warnings = [], []
    for r in results:
        settings = campaign.constraints.settings(r.tip_width_min)
        names = settings.names()
        if len(r.front) == 0:
            warnings.append(f"z={r.teeth}: no feasible design found")
            continue
        sel = select(r.F[r.front], campaign.mcdm.method, campaign.mcdm.weights)
        i = r.front[sel.index]
        e = evaluate(r.teeth, space.to_model(r.X[i:i + 1]), settings)
        row = {"teeth": r.teeth}
        row.update({k: v[0] for k, v in _user_columns(space, r.X[i:i + 1]).items()})
        row.update(of1=r.F[i, 0], of2=r.F[i, 1], contact_ratio=e.contact_ratio[0],
                   tip_width=e.tip_width[0], backlash_check=e.backlash_check[0],
                   pitch_radius_dual_flank=e.pitch_radius_dual_flank[0],
                   active_constraints=";".join(active_constraints(names, e.G[0], settings.eps)),
                   mcdm_method=sel.method, extreme=sel.extreme, tip_width_min=r.tip_width_min)
        if sel.warning():
            warnings.append(f"z={r.teeth}: {sel.warning()}")
        rows.append(row)
    return pd.DataFrame(rows), warnings


def _write_csv(df, path):
    with atomic_path(path) as tmp:
        df.to_csv(tmp, index=False, float_format="%.17g")


def write_outputs(run_dir, campaign, results, versions, seconds):
    run_dir = Path(run_dir)
    with atomic_path(run_dir / "evaluations.parquet") as tmp:
        pq.write_table(evaluations_table(campaign, results), tmp, compression="zstd")
    fronts = fronts_frame(campaign, results)
    _write_csv(fronts, run_dir / "pareto.csv")
    selected, warnings = selected_frame(campaign, results)
    _write_csv(selected, run_dir / "selected.csv")
    meta = {
        "campaign": campaign.name, "seed": campaign.seed, "versions": versions,
        "seconds": seconds,
        "tooth_counts": [{
            "teeth": r.teeth, "tip_width_min": r.tip_width_min, "sobol_designs": r.n_sobol, "sobol_drawn": r.sobol_drawn,
            "sobol_feasible": r.n_sobol_feasible,
            "sobol_feasible_rate": r.n_sobol_feasible / max(r.n_sobol, 1),
            "evaluations": int(len(r.X)), "front_size": int(len(r.front)),
            "seconds": r.seconds, "timings": r.timings} for r in results],
        "warnings": warnings,
    }
    meta["selected_global"] = []
    if len(fronts):
        glob = fronts[fronts["front"] == "global"]
        for _, g in glob.groupby("tip_width_min", sort=False):
            sel = select(g[["of1", "of2"]].to_numpy(), campaign.mcdm.method, campaign.mcdm.weights)
            pick = g.iloc[sel.index]
            meta["selected_global"].append({k: (v.item() if hasattr(v, "item") else v)
                                            for k, v in pick.to_dict().items()})
    write_text(run_dir / "meta.json", json.dumps(meta, indent=2, default=float))
    return meta


def run_campaign(campaign, out_dir=None, n_jobs=None, verbose=True, report=True):
    """Run ``campaign`` and return the new run folder (never an existing one)."""
    t0 = time.perf_counter()
    run_dir = new_run_dir(out_dir or campaign.output, campaign.name)
    write_text(run_dir / "campaign.yaml", yaml.safe_dump(campaign.resolved(), sort_keys=False))
    versions = _versions()
    results = solve_all(campaign, n_jobs=n_jobs, verbose=verbose)
    meta = write_outputs(run_dir, campaign, results, versions, time.perf_counter() - t0)
    if report:
        from .report import build_report

        build_report(run_dir)
    if verbose:
        for w in meta["warnings"]:
            print(f"warning: {w}", file=sys.stderr)
    return run_dir
