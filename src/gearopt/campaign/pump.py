"""Run a pump campaign (``problem: pump``): from requirements to picks that meet them.

Stages, each resumable and each written to the run folder as it finishes (``stages.json``
holds which are done and their seconds):

1. ``kinematic``: the kinematic campaign of every tooth count (Sobol, NSGA-II islands, MCDM;
   :func:`gearopt.campaign.runner.run_campaign`) into its own folder ``<name>-kinematic-*``,
   with the tip-width bound of the smallest tip land at the largest module allowed.
2. ``sizing``: every design of each tooth count's kinematic front and each kinematic pick
   sized to the displacement within the envelope (:func:`gearopt.services.pump.size_design`):
   ``sized.csv``.
3. ``rerank``: a spread of each tooth count's front (``search.rerank.per_teeth`` designs evenly
   along OF1) and the kinematic picks judged by the simulator at every duty point
   (:func:`gearopt.services.pump.judge_design`): ``rerank.csv``, and the rank correlation of
   the kinematic OF1 with the simulated flow ripple per tooth count.
4. ``search``: NSGA-II (pymoo, ask and tell) over the tooth count and the geometry on the four
   simulated objectives with every limit as a constraint, seeded with stage 3: ``search.csv``.
5. ``picks``: the MCDM picks of the simulated front, each with its groove campaign, its loads
   on moving journals and its operating map (:mod:`gearopt.campaign.pump_picks`):
   ``selected.csv``, ``picks/``.

Every judgement is cached in ``cache/<key>.json`` (atomically, by the worker), so a killed
run resumed with ``resume=RUN_DIR`` re-runs no finished simulation and ends with the same
files. ``meta.json`` holds the stage split; ``report.html`` the report
(:func:`gearopt.reports.pump.build_pump_report`).
"""

from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from gearmodel import evaluate
from gearmodel.data.validation import json_ready
from gearopt.campaign.checks import check_output, run_jobs
from gearopt.campaign.pump_picks import rank_correlation, stage_picks
from gearopt.campaign.pump_records import (
    RECORD_COLUMNS,
    margin_vector,
    objective_vector,
    record_table,
    write_csv,
)
from gearopt.campaign.runner import run_campaign
from gearopt.inputs.campaign import Campaign
from gearopt.inputs.pump import OBJECTIVES, STAGES
from gearopt.problems.space import DesignSpace
from gearopt.reports.pump import build_pump_report
from gearopt.services.pump import MARGINS, Judge, design_key, judge_design, size_design
from gearopt.storage import store
from gearopt.storage.atomic import write_text
from gearopt.storage.execution import executor

__all__ = ["STAGES", "run_pump_campaign"]

@dataclass
class Context:
    """A run's shared state: the campaign, its folder, the task map and the judgement cache."""

    campaign: object
    run_dir: Path
    map_tasks: object
    n_jobs: int
    verbose: bool
    judge: Judge
    cache: dict = field(default_factory=dict)
    simulated_now: int = 0

    def say(self, text):
        if self.verbose:
            print(text, file=sys.stderr, flush=True)

    @property
    def space(self):
        s = self.campaign.search
        return DesignSpace.create(s.family, s.bounds.resolved(s.family))

    def judge_all(self, designs, label, meta=None):
        """Records of ``designs`` ``[(teeth, x7), ...]`` (cached ones reused, the others judged in
        parallel, one task each), with ``meta`` (a dict per design) merged into the table
        rows; prints one line per finished judgement."""
        keys = [design_key(z, x) for z, x in designs]
        todo, seen = [], set()
        for (z, x), k in zip(designs, keys):
            if k not in self.cache and k not in seen:
                seen.add(k)
                todo.append((self.judge, int(z), np.asarray(x, float),
                             self.run_dir / "cache" / f"{k}.json"))
        t0 = time.perf_counter()
        cached = len({k for k in keys if k in self.cache})
        if cached:
            self.say(f"  {label}: {cached} of {len(set(keys))} designs judged earlier (cache)")
        for j, rec in enumerate(self.map_tasks(judge_design, todo)):
            self.cache[rec["key"]] = rec
            self.simulated_now += 1
            el = time.perf_counter() - t0
            left = el / (j + 1) * (len(todo) - j - 1)
            self.say(f"  {label}: {j + 1}/{len(todo)} z = {rec['teeth']} {rec['status']}"
                     f"{' (' + rec['reason'][:70] + ')' if rec['reason'] else ''}, "
                     f"{rec['seconds']:.0f} s; {el:.0f} s elapsed, about {left:.0f} s left")
        return [self.cache[k] for k in keys]


def _read_cache(run_dir):
    cache = {}
    for p in sorted((run_dir / "cache").glob("*.json")):
        try:
            rec = json.loads(p.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue                      # a torn write (never: the writes are atomic)
        cache[rec["key"]] = rec
    return cache


# ----------------------------------------------------------------------------------------
# stages 1-4
# ----------------------------------------------------------------------------------------
def kinematic_campaign(campaign, run_dir):
    """The stage-1 campaign: the pump campaign's family, teeth, bounds and budgets."""
    s = campaign.search
    return Campaign(name=f"{campaign.name}-kinematic", family=s.family, teeth=s.teeth,
                    bounds=s.bounds.model_dump(), seed=campaign.seed, n_jobs=campaign.n_jobs,
                    constraints={"tip_width_min": Judge.of(campaign).tip_width_min},
                    sobol={"n_designs": s.kinematic.sobol_designs},
                    nsga2={"pop_size": s.kinematic.pop_size,
                           "generations": s.kinematic.generations,
                           "islands": s.kinematic.islands},
                    execution=campaign.execution.model_dump(), output=str(run_dir))


def stage_kinematic(ctx):
    kc = kinematic_campaign(ctx.campaign, ctx.run_dir)
    earlier = sorted(p for p in ctx.run_dir.glob(f"{kc.name}-*") if (p / "config.json").is_file())
    folder = run_campaign(kc, out_dir=ctx.run_dir, n_jobs=ctx.n_jobs, verbose=ctx.verbose,
                          resume=earlier[-1] if earlier else None)
    front = pd.read_csv(folder / "pareto.csv")
    return {"folder": folder.name, "front_designs": int((front["front"] == "teeth").sum())}


def _model_x(row):
    return np.array([row["x"], row["ha"], row["hb"], np.radians(row["alpha_d_deg"]),
                     np.radians(row["alpha_c_deg"]), row["rho_d"], row["rho_c"]], dtype=float)


def stage_sizing(ctx, kinematic):
    """``sized.csv``: each tooth count's front and the kinematic picks, sized."""
    folder = ctx.run_dir / kinematic["folder"]
    front = pd.read_csv(folder / "pareto.csv")
    front = front[front["front"] == "teeth"].drop(columns=["front"])
    picks = pd.read_csv(folder / "selected.csv")
    picks = picks[picks["x"].notna()]
    frame = pd.concat([front.assign(kinematic_pick=False),
                       picks[front.columns].assign(kinematic_pick=True)], ignore_index=True)
    rows = []
    for z, grp in frame.groupby("teeth", sort=True):
        X = np.array([_model_x(r) for _, r in grp.iterrows()])
        ev = evaluate(int(z), X)
        for k, (_, r) in enumerate(grp.iterrows()):
            m, b, over, why = size_design(ev.mean_flow[k], ev.outer_radius[k],
                                          ctx.judge.displacement, ctx.judge.limits,
                                          ctx.judge.width_modules)
            rows.append({**r.to_dict(), "key": design_key(z, X[k]),
                         "tip_width": float(ev.tip_width[k]), "module_mm": m * 1e3,
                         "width_mm": b * 1e3,
                         "outer_diameter_mm": 2.0 * float(ev.outer_radius[k]) * m * 1e3,
                         "tip_land_mm": float(ev.tip_width[k]) * m * 1e3, "fits": over <= 0.0,
                         "reason": why})
    sized = pd.DataFrame(rows)
    write_csv(sized, ctx.run_dir / "sized.csv")
    return {"designs": len(sized), "fit": int(sized["fits"].sum())}


def spread(n, k):
    """``k`` indices evenly along ``0 .. n-1`` (all of them when ``k >= n``)."""
    return sorted(set(np.round(np.linspace(0, n - 1, min(k, n))).astype(int).tolist()))


def stage_rerank(ctx):
    """``rerank.csv``: a spread of each tooth count's front and the kinematic picks, judged."""
    sized = pd.read_csv(ctx.run_dir / "sized.csv")
    designs, meta = [], []
    for z, grp in sized.groupby("teeth", sort=True):
        front = grp[~grp["kinematic_pick"] & grp["fits"]].sort_values("of1", kind="stable")
        chosen = [front.iloc[i] for i in spread(len(front), ctx.campaign.search.rerank.per_teeth)]
        chosen += [r for _, r in grp[grp["kinematic_pick"]].iterrows()]
        for r in chosen:
            designs.append((int(z), _model_x(r)))
            meta.append({"stage": "rerank", "generation": 0,
                         "kinematic_pick": bool(r["kinematic_pick"])})
    records = ctx.judge_all(designs, "stage 3 rerank")
    table = record_table(records, meta).drop_duplicates("key", keep="last")
    write_csv(table, ctx.run_dir / "rerank.csv")
    ok = table[table["status"] == "ok"]
    corr = {str(z): rank_correlation(g["of1"], g["flow_ripple_rms_lpm"])
            for z, g in ok.groupby("teeth")}
    return {"designs": len(table), "simulated": int(len(ok)),
            "feasible": int(table["feasible"].sum()),
            "rank_correlation_of1_ripple": corr}


def _search_problem(ctx):
    """The stage-4 decision space: the tooth count (a real rounded to the nearest count) and
    the family's decision variables."""
    space, teeth = ctx.space, ctx.campaign.search.teeth
    xl = np.concatenate([[min(teeth) - 0.49], space.xl])
    xu = np.concatenate([[max(teeth) + 0.49], space.xu])
    return space, np.array(sorted(teeth)), xl, xu


def _designs_of(X, space, teeth):
    """``[(teeth, x7), ...]`` of decision vectors (the count rounded to the nearest allowed)."""
    z = teeth[np.argmin(np.abs(teeth[None, :] - X[:, :1]), axis=1)]
    M = space.to_model(X[:, 1:])
    return [(int(zi), M[i]) for i, zi in enumerate(z)]


def _decision(rec, space):
    x = [rec[k] for k in ("x", "ha", "hb", "alpha_d", "alpha_c", "rho_d", "rho_c")]
    if space.symmetric:
        x = [x[0], x[1], x[2], x[3], x[5]]
    return np.array([rec["teeth"], *x], dtype=float)


def stage_search(ctx):
    """``search.csv``: NSGA-II on the simulated objectives, seeded with stage 3's designs."""
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.evaluator import Evaluator
    from pymoo.core.problem import Problem
    from pymoo.operators.crossover.sbx import SBX
    from pymoo.operators.mutation.pm import PM
    from pymoo.problems.static import StaticProblem

    s = ctx.campaign.search.simulated
    space, teeth, xl, xu = _search_problem(ctx)
    rerank = pd.read_csv(ctx.run_dir / "rerank.csv")
    seeds = [ctx.cache[k] for k in rerank["key"]]
    X0 = np.clip(np.array([_decision(r, space) for r in seeds]), xl, xu)
    problem = Problem(n_var=len(xl), n_obj=len(OBJECTIVES), n_ieq_constr=len(MARGINS),
                      xl=xl, xu=xu)
    algorithm = NSGA2(pop_size=s.pop_size, sampling=X0, crossover=SBX(eta=10.0, prob=0.9),
                      mutation=PM(eta=10.0), eliminate_duplicates=True)
    algorithm.setup(problem, termination=("n_gen", s.generations + 1), seed=ctx.campaign.seed,
                    verbose=False)
    records, meta, gen = [], [], 0
    while algorithm.has_next():
        pop = algorithm.ask()
        designs = _designs_of(pop.get("X"), space, teeth)
        recs = ctx.judge_all(designs, f"stage 4 search, generation {gen}/{s.generations}")
        if gen > 0:
            records += recs
            meta += [{"stage": "search", "generation": gen, "kinematic_pick": False}] * len(recs)
            write_csv(record_table(records, meta).drop_duplicates("key"),
                      ctx.run_dir / "search.csv")
        static = StaticProblem(problem, F=np.array([objective_vector(r) for r in recs]),
                               G=np.array([margin_vector(r) for r in recs]))
        Evaluator().eval(static, pop)
        algorithm.tell(infills=pop)
        gen += 1
    table = (record_table(records, meta).drop_duplicates("key") if records
             else pd.DataFrame(columns=list(RECORD_COLUMNS)))
    write_csv(table, ctx.run_dir / "search.csv")
    return {"designs": len(table), "simulated": int((table["status"] == "ok").sum()),
            "feasible": int(table["feasible"].astype(bool).sum()), "generations": s.generations}


# ----------------------------------------------------------------------------------------
# the run
# ----------------------------------------------------------------------------------------
class StageBook:
    """``stages.json``: the finished stages with their seconds and summaries."""

    def __init__(self, run_dir, say):
        self.path = Path(run_dir) / "stages.json"
        self.say = say
        self.done = store.read_json(self.path) if self.path.is_file() else {}

    def run(self, index, name, work):
        if name in self.done:
            d = self.done[name]
            self.say(f"stage {index}/{len(STAGES)} {name}: done earlier ({d['seconds']:.0f} s)")
            return d["result"]
        self.say(f"stage {index}/{len(STAGES)} {name} ...")
        t0 = time.perf_counter()
        result = work()
        seconds = time.perf_counter() - t0
        self.done[name] = {"seconds": seconds, "result": json_ready(result)}
        store.write_json(self.path, self.done)
        self.say(f"stage {index}/{len(STAGES)} {name}: {seconds:.0f} s")
        return self.done[name]["result"]


def run_pump_campaign(campaign, campaign_path=None, out_dir=None, n_jobs=None, verbose=True,
                      resume=None, stop_after=None):
    """Run a pump campaign (or resume the run folder ``resume``); returns the run folder.

    ``stop_after``: the name of a stage after which to stop (tests of the resume).
    """
    t0 = time.perf_counter()
    n_jobs = run_jobs(campaign, n_jobs)
    if resume is None:
        check_output(campaign, out_dir)
    with executor(campaign.execution, n_jobs) as map_tasks:
        run_dir = store.open_run_folder(campaign.resolved(), out_dir or campaign.output,
                                        campaign.name, resume)
        ctx = Context(campaign, run_dir, map_tasks, n_jobs, verbose, Judge.of(campaign),
                      _read_cache(run_dir))
        book = StageBook(run_dir, ctx.say)
        work = {"kinematic": lambda: stage_kinematic(ctx),
                "sizing": lambda: stage_sizing(ctx, book.done["kinematic"]["result"]),
                "rerank": lambda: stage_rerank(ctx),
                "search": lambda: stage_search(ctx),
                "picks": lambda: stage_picks(ctx)}
        for i, name in enumerate(STAGES, 1):
            book.run(i, name, work[name])
            if name == stop_after:
                return run_dir
    meta = {"name": campaign.name, "run_dir": str(run_dir), "n_jobs": n_jobs,
            "stages": {k: book.done[k]["seconds"] for k in STAGES},
            "stage_results": {k: book.done[k]["result"] for k in STAGES},
            "judged": len(ctx.cache), "simulated_now": ctx.simulated_now,
            "seconds_this_run": time.perf_counter() - t0}
    store.write_json(run_dir / "meta.json", meta)
    write_text(run_dir / "report.html", build_pump_report(run_dir))
    split = ", ".join(f"{k} {v:.0f} s" for k, v in meta["stages"].items())
    ctx.say(f"stages: {split} (total {sum(meta['stages'].values()):.0f} s)")
    return run_dir
