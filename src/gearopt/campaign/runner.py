"""Run a campaign: Sobol chunks, then NSGA-II islands, for every problem, then the outputs.

A campaign has one problem per ``(tip_width_min, teeth)`` case. The work is a flat list of
tasks run through :mod:`gearopt.storage.execution` (local processes or Dask): first the Sobol chunks
of all cases, then the islands of all cases. Every result is streamed into the run folder
(:mod:`gearopt.storage.store`) as it arrives, so an interrupted run resumes where it stopped
(``resume=RUN_DIR``) and ends with the same files as an uninterrupted one.

Files of a finished run, written atomically:

``campaign.yaml``       the resolved campaign; ``config.json`` its hash (checked on resume)
``meta.json``           versions, seed, timings, Sobol statistics per case, warnings
``evaluations.parquet`` every evaluated design (Sobol and NSGA-II), merged from ``cases/``
``pareto.csv``          the front per case and the global front
``selected.csv``        the MCDM pick per case (a Table-15-like table)
``convergence.csv``     hypervolume per generation, per island and per case
``report.html``         the plotly report
"""

from __future__ import annotations

import math
import platform
import sys
import time
from importlib import metadata
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from gearmodel.design.constraints import EXPLICIT, explicit_margins
from gearmodel.design.evaluation import USER_VARIABLES
from gearopt.campaign.checks import check_output, run_jobs
from gearopt.reports.campaign import build_report
from gearopt.search.islands import (
    CaseSpec,
    IslandConfig,
    island_history,
    island_parts,
    run_island,
)
from gearopt.search.mcdm import select
from gearopt.search.pareto import hypervolume_2d, pareto_mask
from gearopt.search.seeding import initial_population, island_pools
from gearopt.search.sobol import CHUNK, MAX_DRAW_FACTOR, evaluate_chunk, sobol_points
from gearopt.services.curves import write_curves
from gearopt.storage import store
from gearopt.storage.atomic import atomic_path
from gearopt.storage.execution import executor
from gearopt.storage.progress import CampaignProgress
from gearopt.storage.records import decision_matrix, evaluation_records

#: a constraint counts as active at a design when its margin is within this distance of
#: zero (module units; about 1/1000 of a module). Eq 302's margin is ``|g| - eps`` with
#: ``g`` ~ 1e-15 at a solution, so it is active only when ``|g|`` comes within eps/10.
ACTIVE_TOL = 1e-3
SELECTED_TAIL = ("active_constraints", "mcdm_method", "extreme", "tip_width_min")
#: chunks without a single explicit-feasible design after which a case's box is given up
EMPTY_CHUNKS = 8
#: the hypervolume reference point is the worst feasible Sobol design times this factor
REF_FACTOR = 1.05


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


class Case:
    """One problem of a campaign, its seeds and its folder in the run store."""

    def __init__(self, campaign, tw, z, seed_seq, run_dir):
        c = campaign
        rb = c.robust
        self.spec = CaseSpec(teeth=z, tip_width_min=tw, family=c.family,
                             bounds=tuple(sorted(c.bounds.resolved(c.family).items())),
                             settings=c.constraints.settings(tw).__dict__,
                             robust=() if rb is None else (rb.center_distance_tolerance_um * 1e-6,
                                                           rb.module_mm * 1e-3, rb.samples))
        self.teeth, self.tip_width_min = z, tw
        self.islands = max(c.nsga2.islands, 1)
        s_sobol, s_cluster, *s_islands = seed_seq.spawn(2 + self.islands)
        self.sobol_seed = int(s_sobol.generate_state(1)[0])
        self.cluster_seed = int(s_cluster.generate_state(1)[0])
        self.island_seeds = [tuple(int(s.generate_state(1)[0]) for s in si.spawn(2))
                             for si in s_islands]
        self.dir = Path(run_dir) / "cases" / self.spec.case_id
        self.label = f"z={z}" + (f", TW={tw:g}" if len(c.constraints.tip_widths) > 1 else "")

    @property
    def sobol_dir(self):
        return self.dir / "sobol"

    def island_dir(self, k):
        return self.dir / f"island-{k:02d}"


def _cases(campaign, run_dir):
    seeds = np.random.SeedSequence(campaign.seed).spawn(len(campaign.cases))
    return [Case(campaign, tw, z, s, run_dir) for (tw, z), s in zip(campaign.cases, seeds)]


# ---- stage 1: Sobol chunks -------------------------------------------------------------

def _sobol_task(spec, seed, index, limit):
    problem = spec.problem()
    r = evaluate_chunk(problem, seed, index, CHUNK, limit)
    return spec.case_id, r


def _sobol_stage(campaign, cases, run_tasks, progress):
    n = campaign.sobol.n_designs
    state = {}
    for c in cases:
        done = c.sobol_dir / "done.json"
        parts = store.sobol_parts(c.dir)
        kept = sum(pq.ParquetFile(p).metadata.num_rows for p in parts)
        state[c.spec.case_id] = {"case": c, "kept": kept, "next": len(parts),
                                 "done": done.exists(), "feasible": None}
        progress.sobol(c, kept, n)
    by_id = {c.spec.case_id: c for c in cases}
    while True:
        todo = [s for s in state.values() if not s["done"] and s["kept"] < n]
        if not todo:
            break
        tasks = []
        for s in todo:
            c = s["case"]
            rate = s["kept"] / (s["next"] * CHUNK) if s["next"] else 0.0
            need = n - s["kept"]
            count = 1 if rate <= 0 else max(1, math.ceil(need / (rate * CHUNK)))
            limit = MAX_DRAW_FACTOR * max(n, CHUNK) // CHUNK - s["next"]
            if s["kept"] == 0 and s["next"] >= EMPTY_CHUNKS:
                limit = 0                     # nothing in the box satisfies Eqs 291-297
            for i in range(s["next"], s["next"] + min(count, max(limit, 0))):
                tasks.append((c.spec, c.sobol_seed, i, need))
            if limit <= 0:
                s["done"] = True
        for cid, r in run_tasks(_sobol_task, tasks):
            s = state[cid]
            c = by_id[cid]
            if s["done"] or s["kept"] >= n or r["index"] != s["next"]:
                continue                      # a chunk beyond what the case needs
            take = min(len(r["X"]), n - s["kept"])
            problem = c.spec.problem()
            table = evaluation_records(problem.space, problem.constraint_names, c.teeth,
                                       c.tip_width_min, "sobol", -1, -1, r["X"][:take],
                                       r["F"][:take], r["G"][:take],
                                       problem.extra_columns(r["X"][:take]))
            store.write_table(c.sobol_dir / f"chunk-{r['index']:06d}.parquet", table)
            s["kept"] += take
            s["next"] += 1
            progress.sobol(c, s["kept"], n)
    for s in state.values():
        c = s["case"]
        done = c.sobol_dir / "done.json"
        if not done.exists():
            c.sobol_dir.mkdir(parents=True, exist_ok=True)
            feas = sum(int(pq.read_table(p, columns=["feasible"]).column(0).to_numpy().sum())
                       for p in store.sobol_parts(c.dir))
            store.write_json(done, {"kept": s["kept"], "drawn": s["next"] * CHUNK,
                                    "feasible": feas})


# ---- stage 2: seeding and islands ------------------------------------------------------

def _seed_pools(campaign, case):
    """Initial populations of the islands and the hypervolume reference of one case.

    Reads the Sobol parts chunk by chunk and keeps only what seeding needs: the feasible
    designs and the least violating ones (bounded memory for large Sobol searches).
    """
    problem = case.spec.problem()
    names = list(problem.constraint_names)
    keep_infeasible = 2 * campaign.nsga2.pop_size * case.islands
    Xf, Ff, Gf, Xi, Fi, Gi = [], [], [], [], [], []
    for p in store.sobol_parts(case.dir):
        t = pq.read_table(p)
        X = decision_matrix(t, problem.space)
        F = np.column_stack([t.column("of1").to_numpy(), t.column("of2").to_numpy()])
        G = np.column_stack([t.column(nm).to_numpy().astype(float) for nm in names])
        feas = t.column("feasible").to_numpy(zero_copy_only=False)
        Xf.append(X[feas]), Ff.append(F[feas]), Gf.append(G[feas])
        Xi.append(X[~feas]), Fi.append(F[~feas]), Gi.append(G[~feas])
        # running selection of the least violating infeasible designs (stable order)
        Xc, Fc, Gc = (np.concatenate(a) for a in (Xi, Fi, Gi))
        order = np.argsort(np.maximum(Gc, 0.0).sum(axis=1), kind="stable")[:keep_infeasible]
        order.sort()
        Xi, Fi, Gi = [Xc[order]], [Fc[order]], [Gc[order]]
    Xf, Ff, Gf = (np.concatenate(a) if a else np.empty((0, k))
                  for a, k in ((Xf, problem.n_var), (Ff, 2), (Gf, len(names))))
    Xi, Fi, Gi = (a[0] if a else np.empty((0, k))
                  for a, k in ((Xi, problem.n_var), (Fi, 2), (Gi, len(names))))
    X, F, G = np.concatenate([Xf, Xi]), np.concatenate([Ff, Fi]), np.concatenate([Gf, Gi])
    ref = (Ff.max(axis=0) * REF_FACTOR).tolist() if len(Ff) else None
    pools = island_pools(problem, X, F, G, case.islands, case.cluster_seed)
    inits = []
    for k, pool in enumerate(pools):
        pop = initial_population(problem, X[pool], F[pool], G[pool], campaign.nsga2.pop_size,
                                 case.island_seeds[k][0])
        inits.append({"X": pop.get("X"), "F": pop.get("F"), "G": pop.get("G")})
    return inits, ref


def _island_task(spec, k, init, seed, cfg, ref, folder, stop_after=None):
    return spec.case_id, k, run_island(spec, k, init, seed, cfg, ref, folder, stop_after)


def _island_stage(campaign, cases, run_tasks, progress, stop_after=None):
    n = campaign.nsga2
    cfg = IslandConfig(pop_size=n.pop_size, generations=n.generations,
                       crossover_eta=n.crossover_eta, crossover_prob=n.crossover_prob,
                       mutation_eta=n.mutation_eta,
                       checkpoint_every=campaign.execution.checkpoint_every)
    tasks, refs = [], {}
    for c in cases:
        if n.generations <= 0:
            break
        inits, ref = _seed_pools(campaign, c)
        refs[c.spec.case_id] = ref
        store.write_json(c.dir / "reference.json", {"ref": ref})
        for k in range(c.islands):
            if k >= len(inits) or len(inits[k]["X"]) == 0:
                continue                      # no Sobol design to start from
            tasks.append((c.spec, k, inits[k], c.island_seeds[k][1], cfg, ref, c.island_dir(k),
                          stop_after))
    progress.islands(cases, n.generations)
    for _ in run_tasks(_island_task, tasks):
        pass                      # progress comes from the islands' status files
    return refs


# ---- stage 3: outputs ------------------------------------------------------------------

def _case_parts(case):
    parts = list(store.sobol_parts(case.dir))
    for d in store.island_dirs(case.dir):
        parts.extend(island_parts(d))
    return parts


class _CaseScan:
    """One pass over a case's parts: the merged log, its feasible rows and its history.

    Each part is read once; every row goes to the merged ``evaluations.parquet`` (without the
    bit-exact decision-vector columns that only the store needs), feasible rows are kept for
    the front and, by generation, for the convergence curve.
    """

    def __init__(self, case, writer):
        self.problem = case.spec.problem()
        self.n_eval = 0
        feas, self.by_gen = [], {}
        for p in _case_parts(case):
            t = pq.read_table(p)
            self.n_eval += t.num_rows
            writer.write(t.drop_columns([n for n in t.column_names if n.startswith("_d")]))
            f = t.filter(pa.array(t.column("feasible").to_numpy(zero_copy_only=False)))
            feas.append(f)
            F = np.column_stack([f.column("of1").to_numpy(), f.column("of2").to_numpy()])
            g = f.column("generation").to_numpy()
            for gen in np.unique(g):
                self.by_gen.setdefault(int(gen), []).append(F[g == gen])
        self.feasible = pa.concat_tables(feas) if feas else None

    def front(self):
        """Front rows (user units) and their decision vectors, sorted by OF1."""
        t = self.feasible
        if t is None or t.num_rows == 0:
            return (pd.DataFrame(columns=["of1", "of2", *self.problem.space.user_names]),
                    np.empty((0, self.problem.n_var)))
        extra = [k for k in ("of1_nominal", "mode_change") if k in t.column_names]
        df = t.select(["of1", "of2", *self.problem.space.user_names, *extra]).to_pandas()
        X = decision_matrix(t, self.problem.space)
        _, first = np.unique(X, axis=0, return_index=True)    # first occurrence of a design
        first = np.sort(first)
        df, X = df.iloc[first].reset_index(drop=True), X[first]
        F = df[["of1", "of2"]].to_numpy()
        keep = np.nonzero(pareto_mask(F))[0]
        keep = keep[np.argsort(F[keep, 0], kind="stable")]
        return df.iloc[keep].reset_index(drop=True), X[keep]

    def nominal_front(self):
        """A robust problem's front of the nominal OF1 against OF2 (same evaluations)."""
        t = self.feasible
        if t is None or t.num_rows == 0 or "of1_nominal" not in t.column_names:
            return None
        df = t.select(["of1_nominal", "of1", "of2", *self.problem.space.user_names]).to_pandas()
        df = df.drop_duplicates().reset_index(drop=True)
        F = df[["of1_nominal", "of2"]].to_numpy()
        keep = np.nonzero(pareto_mask(F))[0]
        return df.iloc[keep[np.argsort(F[keep, 0], kind="stable")]].reset_index(drop=True)

    def convergence(self, case, ref):
        """Hypervolume per generation: each island, and the case (islands and Sobol pooled)."""
        rows = []
        for d in store.island_dirs(case.dir):
            k = int(d.name.split("-")[1])
            for gen, hv, n_front, _ in island_history(d):
                rows.append((case.teeth, case.tip_width_min, k, gen, hv, n_front))
        if ref is None:
            return rows
        ref = np.asarray(ref)
        front = np.empty((0, 2))
        for gen in sorted(self.by_gen):
            F = np.concatenate([front] + self.by_gen[gen])
            front = F[pareto_mask(F)]
            if gen >= 0:
                rows.append((case.teeth, case.tip_width_min, -1, gen,
                             hypervolume_2d(front / ref, (1.0, 1.0)), len(front)))
        return rows


class _LogWriter:
    """Streams tables into one Parquet file (bounded memory)."""

    def __init__(self, path):
        self.path, self._writer = path, None

    def write(self, t):
        if self._writer is None:
            self._writer = pq.ParquetWriter(self.path, t.schema, compression="zstd")
        self._writer.write_table(t)

    def close(self):
        if self._writer is None:
            pq.write_table(pa.table({"teeth": pa.array([], pa.int16())}), self.path)
        else:
            self._writer.close()


def _explicit_blockers(problem):
    """Explicit constraints that reject every design of a sample of the box."""
    X = problem.xl + (problem.xu - problem.xl) * sobol_points(problem.n_var, 0, 0, 4096)
    G = explicit_margins(problem.teeth, *problem.space.to_model(X).T)
    always = [n for n, col in zip(EXPLICIT, G.T) if np.all(col > 0)]
    return "violated everywhere: " + ", ".join(always) if always else "jointly infeasible"


def _write_csv(df, path):
    with atomic_path(path) as tmp:
        df.to_csv(tmp, index=False, float_format="%.17g")


def _outputs(run_dir, campaign, cases, refs, versions, seconds):
    fronts, selected, warnings, meta_cases, conv = [], [], [], [], []
    with atomic_path(run_dir / "evaluations.parquet") as tmp:
        log = _LogWriter(tmp)
        scans = [_CaseScan(c, log) for c in cases]
        log.close()
    for c, scan in zip(cases, scans):
        df, X = scan.front()
        n_eval, problem = scan.n_eval, scan.problem
        conv.extend(scan.convergence(c, refs.get(c.spec.case_id)))
        eps = problem.settings.eps if problem.settings is not None else 0.0
        names = problem.constraint_names
        user = problem.space.user_names
        sob = store.read_json(c.sobol_dir / "done.json")
        islands = [store.load_checkpoint(d / "checkpoint.pkl")["summary"]
                   for d in store.island_dirs(c.dir) if (d / "checkpoint.pkl").exists()]
        meta_cases.append({
            "teeth": c.teeth, "tip_width_min": c.tip_width_min, "sobol_designs": sob["kept"],
            "sobol_drawn": sob["drawn"], "sobol_feasible": sob["feasible"],
            "sobol_feasible_rate": sob["feasible"] / max(sob["kept"], 1),
            "evaluations": n_eval, "front_size": int(len(df)), "islands": islands,
            "hv_reference": refs.get(c.spec.case_id)})
        if len(df) == 0:
            why = ("no Sobol design satisfies the explicit constraints Eqs 291-297 in the "
                   f"bounds ({_explicit_blockers(problem)})" if sob["kept"] == 0 else
                   "no feasible design found")
            warnings.append(f"{c.label}: {why}")
            continue
        extra, G = problem.summary(X)
        front = pd.DataFrame({"front": "teeth", "teeth": c.teeth, "of1": df.of1, "of2": df.of2,
                              **{k: df[k] for k in user}, "tip_width_min": c.tip_width_min})
        front["active_constraints"] = [";".join(active_constraints(names, g, eps)) for g in G]
        if "of1_nominal" in df.columns:
            # robust OF1: the nominal value and the contact-mode change beside it,
            # and the nominal front of the same evaluations for the report
            front["of1_nominal"] = df["of1_nominal"].to_numpy()
            front["mode_change"] = df["mode_change"].to_numpy().astype(bool)
            meta_cases[-1]["front_mode_changes"] = int(front["mode_change"].sum())
            nom = scan.nominal_front()
            if nom is not None and len(nom):
                fronts.append(pd.DataFrame({"front": "nominal", "teeth": c.teeth,
                                            "of1": nom.of1, "of2": nom.of2,
                                            **{k: nom[k] for k in user},
                                            "tip_width_min": c.tip_width_min,
                                            "of1_nominal": nom.of1_nominal}))
        fronts.append(front)
        sel = select(df[["of1", "of2"]].to_numpy(), campaign.mcdm.method, campaign.mcdm.weights)
        i = sel.index
        row = {"teeth": c.teeth, **{k: df[k].iloc[i] for k in user},
               "of1": df.of1.iloc[i], "of2": df.of2.iloc[i],
               **{k: v[i] for k, v in extra.items()},
               "active_constraints": front["active_constraints"].iloc[i],
               "mcdm_method": sel.method, "extreme": sel.extreme,
               "tip_width_min": c.tip_width_min}
        if sel.warning():
            warnings.append(f"{c.label}: {sel.warning()}")
        selected.append(row)
    user = cases[0].spec.problem().space.user_names if cases else USER_VARIABLES
    cols = ["front", "teeth", "of1", "of2", *user, "tip_width_min", "active_constraints"]
    if campaign.robust is not None:
        cols += ["of1_nominal", "mode_change"]
    per = pd.concat(fronts, ignore_index=True) if fronts else pd.DataFrame(columns=cols)
    nominal = per[per["front"] == "nominal"] if len(per) else per
    per = per[per["front"] != "nominal"] if len(per) else per
    globs, picks = [], []
    for tw, grp in per.groupby("tip_width_min", sort=False):
        glob = grp[pareto_mask(grp[["of1", "of2"]].to_numpy())].copy()
        glob["front"] = "global"
        glob = glob.sort_values(["of1", "of2"], kind="stable")
        globs.append(glob)
        sel = select(glob[["of1", "of2"]].to_numpy(), campaign.mcdm.method, campaign.mcdm.weights)
        picks.append({k: (v.item() if hasattr(v, "item") else v)
                      for k, v in glob.iloc[sel.index].to_dict().items()})
    pareto = pd.concat([per, *globs, nominal], ignore_index=True).reindex(columns=cols)
    _write_csv(pareto, run_dir / "pareto.csv")
    sel_cols = (["teeth", *user, "of1", "of2"]
                + [k for k in (selected[0] if selected else {}) if k not in ("teeth", *user, "of1", "of2", *SELECTED_TAIL)]
                + list(SELECTED_TAIL))
    _write_csv(pd.DataFrame(selected, columns=sel_cols), run_dir / "selected.csv")
    _write_csv(pd.DataFrame(conv, columns=["teeth", "tip_width_min", "island", "generation",
                                           "hv", "front_size"]), run_dir / "convergence.csv")
    meta = {"campaign": campaign.name, "seed": campaign.seed, "versions": versions,
            "seconds": seconds, "tooth_counts": meta_cases, "selected_global": picks,
            "warnings": warnings}
    store.write_json(run_dir / "meta.json", meta)
    return meta


# ---- the run ---------------------------------------------------------------------------

def _prepare(campaign, out_dir, resume):
    return store.open_run_folder(campaign.resolved(), out_dir or campaign.output, campaign.name,
                                 resume)


def run_campaign(campaign, out_dir=None, n_jobs=None, verbose=True, report=True, resume=None,
                 _stop_after=None):
    """Run ``campaign`` (or resume the run folder ``resume``) and return the run folder.

    A new run never overwrites an earlier one; a resumed run keeps every finished piece and
    recomputes only what was not committed, so its files equal an uninterrupted run's.
    """
    t0 = time.perf_counter()
    n_jobs = run_jobs(campaign, n_jobs)
    if resume is None:
        check_output(campaign, out_dir)
    # connect to the workers first: an unreachable scheduler must not leave a run folder
    with executor(campaign.execution, n_jobs) as run_tasks:
        run_dir = _prepare(campaign, out_dir, resume)
        versions = _versions()
        cases = _cases(campaign, run_dir)
        with CampaignProgress(run_dir, enabled=verbose) as progress:
            _sobol_stage(campaign, cases, run_tasks, progress)
            refs = _island_stage(campaign, cases, run_tasks, progress, _stop_after)
    if _stop_after is not None:
        return run_dir
    _outputs(run_dir, campaign, cases, refs, versions, time.perf_counter() - t0)
    if report:
        write_curves(run_dir)
        build_report(run_dir)
    return run_dir
