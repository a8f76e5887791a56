"""Groove campaigns (``problem: grooves``): the relief grooves of a fixed design
optimised by the simulator (Section 8.3), with the guarantees of the kinematic campaigns.

Pipeline
--------
1. The geometry tables are built once: the search grid and the simulation file's (full)
   grid. The grooves do not change the chambers, so a candidate only recomputes its openings
   (Eq 191).
2. The baseline (the simulation file's layout, the shipped Section 4.4 one) is simulated on
   both grids at every operating point; its periodic state on the search grid is where every
   candidate starts (``search.warm_start``).
3. Sobol feasibility search: scrambled Sobol points of the groove box are screened by their
   geometry alone (bushing window, short circuit through a tooth space) until
   ``search.initial`` buildable ones are found; those are simulated.
4. NSGA-II (pymoo ask-and-tell) from them for ``search.generations`` generations; every
   candidate is one task (loky or Dask) that writes its record to ``cache/<key>.json``.
5. The non-dominated feasible records form the front; MCDM picks the layout, which is
   re-simulated on the full grid from a cold start (``final.count`` layouts: the pick, then
   the best of the first objective) beside the full-grid baseline.

Resume and caching: the loop is deterministic for a given campaign (seeded Sobol and
NSGA-II), and every candidate's record is keyed by its exact decision vector, so a resumed run
replays the same loop, finds every finished simulation in the cache and runs only the others;
a design repeated within a run is never simulated twice. Outputs: ``evaluations.parquet``
(every candidate: variables in mm, status, reason, the summary keys per operating point),
``front.csv``, ``selected.csv`` (variables, full-grid and search-grid keys, ``baseline_<key>``
columns, symmetry indices), ``meta.json``, ``drawing.json`` and ``report.html``.
"""

from __future__ import annotations

import dataclasses
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

from gearmodel.data.validation import json_ready
from gearmodel.grooves.placement import section44_layout
from gearmodel.grooves.space import GrooveSpace
from gearmodel.units import BAR
from gearmodel.units import LPM_PER_M3S as LPM
from gearopt.campaign import groove_outputs as go
from gearopt.campaign.checks import check_output, run_jobs
from gearopt.errors import InputError
from gearopt.inputs.grooves import constraint_bound, parse_constraint, simulation_path
from gearopt.reports.grooves import build_groove_report
from gearopt.services import grooves as sg
from gearopt.services.simulate import (
    prepare_input,
    run_errors,
    table_in,
    variant,
)
from gearopt.storage.atomic import atomic_path, write_text
from gearopt.storage.execution import executor
from gearopt.storage.store import open_run_folder, write_json

#: constraint value of a failed simulation (any positive value makes it infeasible)
FAILED = 1.0e3
#: objective value handed to NSGA-II for a candidate without a simulation (ranked by its
#: constraint violation first, so the value itself never competes)
UNSIMULATED = 1.0e9


# ----------------------------------------------------------------------------------------
# set-up
# ----------------------------------------------------------------------------------------
def preparations(campaign, sim_path):
    """``(base, points)``: the simulation file's :class:`Prepared` and one per operating point
    (the file's own point when the campaign gives none)."""
    try:
        base = prepare_input(sim_path)
    except (ValueError, TypeError) as exc:
        raise InputError(f"simulation: {sim_path}: {str(exc).splitlines()[0]}") from None
    if base.family != "involute":
        raise InputError("simulation: a groove campaign needs an involute design (a CCHGP "
                         "pump has no relief grooves)")
    if base.grooves in (None, "none"):
        raise InputError("simulation: the file needs a 'grooves' layout: it is the baseline")
    data = base.spec.model_dump()
    points = []
    for k, op in enumerate(campaign.operating_points or [None]):
        if op is None:
            points.append(base)
            continue
        sect = {"speed_rpm": op.speed_rpm, "delta_p_bar": op.delta_p_bar}
        if op.inlet_bar is not None:
            sect["inlet_bar"] = op.inlet_bar
        extra = {"circuit": op.circuit} if op.circuit else {}
        try:
            points.append(variant(data, f"operating_points[{k}]", None,
                                  operating_point=sect, **extra))
        except InputError:
            raise
        except (ValueError, TypeError) as exc:
            raise InputError(f"operating_points[{k}]: {str(exc).splitlines()[0]}") from None
    return base, points


def _weights(campaign, n):
    w = np.array([op.weight for op in campaign.operating_points] or [1.0], dtype=float)
    return w[:n] / w[:n].sum()


def _tables(run_dir, base, steps, n_jobs):
    """The search and full geometry tables, built once and kept in the run folder."""
    full = table_in(run_dir / "geometry-full.npz", base, n_jobs, "full geometry")
    if not steps or steps == base.steps:
        return full, full
    return table_in(run_dir / "geometry-search.npz", with_steps(base, steps), n_jobs,
                    "search geometry"), full


def with_steps(prep, steps):
    if steps is None or steps == prep.steps:
        return prep
    return variant(prep.spec.model_dump(), prep.where, None, geometry={"steps": steps})


# ----------------------------------------------------------------------------------------
# baseline and evaluation of populations
# ----------------------------------------------------------------------------------------
def _simulate_layout(path, preps, table, layout, series=None, key=None):
    """A layout simulated (cold start, the preparations' solver options) at every operating
    point, kept in ``path`` with the final states; a record there of the same ``key`` is
    reused. ``series``: the prefix of the per-point time series files (``None``: none)."""
    rec = sg.read_record(path)
    if rec is not None and rec.get("key") == key:
        return rec
    t0 = time.perf_counter()
    rec = {"key": key, "status": "ok", "reason": "", "points": [], "states": [], "seconds": []}
    try:
        openings = sg.openings_of(table, layout)
        for i, prep in enumerate(preps):
            t1 = time.perf_counter()
            m, res = sg.simulate_point(prep, table, openings)
            rec["points"].append(sg.point_record(m))
            rec["states"].append(res.final_state.tolist())
            rec["seconds"].append(time.perf_counter() - t1)
            if series is not None:
                _write_series(path.parent.parent / "series" / f"{series}-{i}.parquet", res)
    except run_errors() as exc:
        rec.update(status="failed", reason=str(exc).splitlines()[0])
    rec["total_seconds"] = time.perf_counter() - t0
    write_text(path, json.dumps(json_ready(rec)))
    return rec


def _write_series(path, res):
    """Outlet flow and the pressure of gear 1's tooth space 0 over the revolution."""
    import pandas as pd

    frame = pd.DataFrame({"phi_deg": np.degrees(res.phi), "outlet_flow_lpm": res.outlet_flow * LPM,
                          "tooth_space_pressure_bar": res.pressures["V1"][:, 0] / BAR})
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        frame.to_parquet(tmp, index=False)


class _Scorer:
    """Objectives and constraint margins of records (minimised, <= 0 feasible)."""

    def __init__(self, campaign, baseline_points, weights):
        self.objectives = campaign.objectives
        self.constraints = [parse_constraint(c) for c in campaign.constraints]
        self.texts = list(campaign.constraints)
        self.base = baseline_points
        self.weights = weights

    @property
    def n_constr(self):
        return len(self.constraints) + 1          # + "simulated"

    def objective_values(self, rec):
        if rec["status"] != "ok":
            return np.full(len(self.objectives), np.nan)
        out = []
        for o in self.objectives:
            vals = np.array([p[o.key] if p[o.key] is not None else np.nan
                             for p in rec["points"]], dtype=float)
            out.append(float(self.weights @ vals))
        return np.array(out)

    def F(self, rec):
        f = self.objective_values(rec)
        sense = np.array([-1.0 if o.sense == "max" else 1.0 for o in self.objectives])
        f = sense * f
        return np.where(np.isfinite(f), f, UNSIMULATED)

    def G(self, rec):
        g = []
        for parsed in self.constraints:
            key, op = parsed[0], parsed[1]
            if key == "short_circuit_mm2":
                vals, bases = [rec.get(key, np.inf)], [None]
            elif rec["status"] != "ok":
                g.append(FAILED)
                continue
            else:
                vals = [p[key] for p in rec["points"]]
                bases = [b[key] for b in self.base]
            worst = -np.inf
            for v, b in zip(vals, bases):
                bound = constraint_bound(parsed, b)
                if v is None or not np.isfinite(v) or bound is None or not np.isfinite(bound):
                    worst = FAILED
                    break
                scale = max(abs(bound), 1e-9)
                worst = max(worst, ((bound - v) if op == ">=" else (v - bound)) / scale)
            g.append(float(worst))
        g.append(0.0 if rec["status"] == "ok" else FAILED)
        return np.array(g)


def _evaluate(X, stage, generation, ctx, cache, run_dir, map_tasks, progress):
    """Records of the decision vectors ``X`` (cached ones reused, the others simulated in
    parallel, one task each)."""
    recs, todo = [None] * len(X), []
    seen = {}
    for i, x in enumerate(X):
        k = sg.candidate_key(x)
        if k in cache:
            recs[i] = cache[k]
        elif k in seen:
            seen[k].append(i)
        else:
            seen[k] = [i]
            todo.append((ctx, np.array(x), run_dir / "cache" / f"{k}.json", stage, generation))
    for rec in map_tasks(sg.evaluate_candidate, todo):
        cache[rec["key"]] = rec
        for i in seen[rec["key"]]:
            recs[i] = rec
        progress(rec)
    return recs


def _screen(space, ctx, n_initial, n_screen, seed):
    """The first ``n_initial`` scrambled-Sobol points whose geometry passes (bushing window,
    short circuit); ``(X, screened)``."""
    from scipy.stats import qmc

    d = len(space.names)
    sob = qmc.Sobol(d, scramble=True, seed=seed)
    keep, screened = [], 0
    limit = ctx.short_circuit_limit
    while len(keep) < n_initial and screened < n_screen:
        batch = min(64, n_screen - screened)
        u = sob.random(batch)
        for x in space.lower + u * (space.upper - space.lower):
            screened += 1
            if any(v > 0.0 for v in space.margins(x).values()):
                continue
            if sg.short_circuit_mm2(ctx.check_table, space.layout(x)) > limit:
                continue
            keep.append(x)
            if len(keep) >= n_initial:
                break
    return np.array(keep), screened


# ----------------------------------------------------------------------------------------
# the campaign
# ----------------------------------------------------------------------------------------
def run_groove_campaign(campaign, campaign_path=None, out_dir=None, n_jobs=None, verbose=True,
                        resume=None):
    """Run a groove campaign (or resume the run folder ``resume``); returns the run folder
    (see the module docstring). The workers are reached first: an unreachable scheduler
    leaves no run folder."""
    n_jobs = run_jobs(campaign, n_jobs)
    if resume is None:
        check_output(campaign, out_dir)
    with executor(campaign.execution, n_jobs) as map_tasks:
        return _run(campaign, campaign_path, out_dir, n_jobs, verbose, resume, map_tasks)


def _run(campaign, campaign_path, out_dir, n_jobs, verbose, resume, map_tasks):
    try:
        sim = simulation_path(campaign, campaign_path)
    except ValueError as exc:
        raise InputError(str(exc)) from None
    resolved = campaign.resolved()
    resolved["simulation_input"] = None
    base, points = preparations(campaign, sim)
    resolved["simulation_input"] = base.spec.model_dump(mode="json")
    run_dir = open_run_folder(resolved, Path(out_dir or campaign.output), campaign.name, resume)
    t_start = time.perf_counter()
    say = (lambda s: print(s, file=sys.stderr, flush=True)) if verbose else (lambda s: None)

    setup = _setup(campaign, run_dir, base, points, n_jobs, say)
    sc_limit = next((c for k, op, _, _, c in map(parse_constraint, campaign.constraints)
                     if k == "short_circuit_mm2"), 1e-3)
    base_search, base_full = _baseline(run_dir, points, setup, map_tasks, say)
    ctx = sg.GrooveContext(space=setup.space, points=setup.search_points, table=setup.search,
                           check_table=setup.full,
                           warm=[np.array(s) for s in base_search["states"]]
                           if campaign.search.warm_start else None,
                           module_mm=setup.module_mm, short_circuit_limit=sc_limit)
    scorer = _Scorer(campaign, base_search["points"], _weights(campaign, len(points)))
    cache = _read_cache(run_dir)
    reused = len(cache)
    progress = _Progress(campaign, say)
    X0, screened = _first_population(campaign, base, setup, ctx, reused, say)
    order = _search(campaign, setup.space, scorer, ctx, X0, cache, run_dir, map_tasks,
                    progress, points)
    search_seconds = time.perf_counter() - progress.start

    frame = go.write_log(run_dir, order, cache, setup.space, scorer, points)
    front = frame[frame["on_front"]].reset_index(drop=True)
    with atomic_path(run_dir / "front.csv") as tmp:
        front.to_csv(tmp, index=False)
    picks, final = _final(run_dir, front, campaign, setup, map_tasks, say)
    selected = go.write_selected(run_dir, front, picks, final, base_full, base_search,
                                 setup.space, setup.layout0, campaign, scorer)
    info = {"name": campaign.name, "simulation": sim, "run_dir": str(run_dir),
            **_space_meta(setup), "evaluated": len(order),
            "simulated_now": progress.simulated, "cache_reused": reused,
            "screened": screened, "feasible": int(frame["feasible"].sum()),
            "front": len(front), "search_seconds": search_seconds,
            "seconds_per_simulated_candidate": go.per_candidate(cache, order),
            "baseline_search_seconds": float(sum(base_search.get("seconds", []))),
            "baseline_full_seconds": float(sum(base_full.get("seconds", []))),
            "total_seconds": time.perf_counter() - t_start,
            "constraints": list(campaign.constraints),
            "objectives": [o.key for o in campaign.objectives], "n_jobs": n_jobs,
            "warnings": list(base.warnings) + _rt_warning(points, campaign.search)}
    if not picks:
        info["warnings"].append("no feasible layout found: selected.csv holds no row; widen "
                                "the space or relax the constraints")
    info.update(selected)
    write_json(run_dir / "meta.json", info)
    go.write_drawing(run_dir, base, setup.space, setup.layout0, front, picks)
    write_text(run_dir / "report.html", build_groove_report(run_dir))
    return run_dir


@dataclasses.dataclass
class _Setup:
    """What the search runs on: the search and full geometry tables, the baseline layout
    (and its decision vector ``x_base``, ``exact`` when the space holds it exactly), the
    groove space and the operating points on each grid."""

    search: object
    full: object
    layout0: object
    space: object
    x_base: object
    exact: bool
    search_points: list
    full_points: list
    module_mm: float


def _setup(campaign, run_dir, base, points, n_jobs, say):
    """The tables (built once, kept in the run folder), the baseline layout and the groove
    space around it (:class:`_Setup`)."""
    search, full = _tables(run_dir, base, campaign.search.steps, n_jobs)
    say(f"geometry: search grid {search.n_steps} steps, full grid {full.n_steps} steps")
    layout0 = base.layout
    space = GrooveSpace.for_pair(base.pair, search.opening_angle,
                                 center_distance=search.center_distance / base.pair.module,
                                 shaft_radius=base.leakage.shaft_radius,
                                 symmetry=campaign.variables.symmetry,
                                 faces=campaign.variables.faces,
                                 backflow=campaign.variables.backflow,
                                 notch=campaign.variables.notch)
    try:
        x_base, exact = space.point_of(layout0)
    except ValueError:
        x_base, exact = None, False
    search_points = [sg.search_options(with_steps(p, search.n_steps), campaign.search)
                     for p in points]
    full_points = [with_steps(p, full.n_steps) for p in points]
    return _Setup(search=search, full=full, layout0=layout0, space=space, x_base=x_base,
                  exact=exact, search_points=search_points, full_points=full_points,
                  module_mm=base.pair.module * 1e3)


def _space_meta(setup):
    """The ``meta.json`` entries of the groove space and the grids."""
    m_mm, space = setup.module_mm, setup.space
    return {"variables": list(space.names), "bounds_mm": go.bounds_mm(space, m_mm),
            "window_mm": [v * m_mm for v in space.window], "baseline_point_exact": setup.exact,
            "search_steps": int(setup.search.n_steps), "full_steps": int(setup.full.n_steps)}


def _baseline(run_dir, points, setup, map_tasks, say):
    """The baseline layout simulated on both grids (in parallel: one task per grid);
    ``(search-grid record, full-grid record)``. A baseline that cannot be simulated is an
    :class:`InputError`."""
    search, full, layout0 = setup.search, setup.full, setup.layout0
    t0 = time.perf_counter()
    grid_preps = [with_steps(p, search.n_steps) for p in points]
    jobs = [(run_dir / "baseline" / "search.json", grid_preps, search, layout0,
             "baseline" if full is search else None)]
    if full is not search:
        jobs.append((run_dir / "baseline" / "full.json", setup.full_points, full, layout0,
                     "baseline"))
    done = list(map_tasks(_simulate_layout, jobs))
    base_search = done[0]
    base_full = done[1] if len(done) > 1 else base_search
    if base_search["status"] != "ok":
        raise InputError(f"baseline: the simulation file's layout cannot be simulated: "
                         f"{base_search['reason']}")
    say(f"baseline simulated in {time.perf_counter() - t0:.0f} s "
        f"({', '.join(f'{k}={v:.4g}' for k, v in base_search['points'][0].items() if k in ('flow_ripple_rms_lpm', 'max_chamber_pressure_bar') and v is not None)})")
    return base_search, base_full


def _read_cache(run_dir):
    """The candidate records already in the run folder's ``cache``, by key."""
    cache = {}
    for f in sorted((run_dir / "cache").glob("*.json")):
        rec = sg.read_record(f)
        if rec is not None:
            cache[rec["key"]] = rec
    return cache


class _Progress:
    """Says each finished candidate with an estimate of the time left; ``simulated`` counts
    the simulations of this run, ``start`` is when the search began."""

    def __init__(self, campaign, say):
        s, v = campaign.search, campaign.variables
        self.total = (s.initial + 1 + len(s.seed_etas) + 3 * (v.notch or v.backflow)
                      + s.pop_size * s.generations)
        self.key = campaign.objectives[0].key
        self.say = say
        self.start = time.perf_counter()
        self.simulated = 0
        self.before = 0          # candidates done before this batch (cached ones included)
        self.n = 0               # candidates of this batch done

    def batch(self, before):
        """A new batch after ``before`` candidates."""
        self.before, self.n = before, 0

    def __call__(self, rec):
        self.n += 1
        self.simulated += 1
        el = time.perf_counter() - self.start
        done = self.before + self.n
        eta = el / self.simulated * max(self.total - done, 0)
        pt = rec["points"][0] if rec.get("points") else {}
        val = pt.get(self.key)
        self.say(f"[{done}/{self.total}] {rec['stage']} g{rec['generation']} "
                 f"{rec['status']}{' ' + rec['reason'][:60] if rec['reason'] else ''}"
                 f"{f' {self.key}={val:.4g}' if val is not None else ''} "
                 f"({rec['seconds']:.0f} s, ETA {_fmt(eta)})")


def _first_population(campaign, base, setup, ctx, reused, say):
    """The seeds (the baseline, Section 4.4 layouts, the baseline with its added features)
    before the buildable Sobol points; ``(X0, screened)``."""
    space, x_base = setup.space, setup.x_base
    X0, screened = _screen(space, ctx, campaign.search.initial, campaign.search.screen,
                           campaign.seed)
    seeds = ([x_base] if x_base is not None else []) + _section44_seeds(
        base, space, setup.layout0, campaign.search.seed_etas)
    seeds += _feature_seeds(space, x_base)
    if seeds:
        X0 = np.vstack([np.array(seeds), X0]) if len(X0) else np.array(seeds)
    if not len(X0):
        raise InputError(f"search.screen: none of {screened} Sobol points has a buildable "
                         "groove geometry; widen the space (variables) or raise search.screen")
    say(f"Sobol: {len(X0) - len(seeds)} buildable of {screened} screened, {len(seeds)} "
        f"seeds (the baseline first, Section 4.4 layouts, the baseline with its added "
        f"features); {reused} cached records")
    return X0, screened


def _search(campaign, space, scorer, ctx, X0, cache, run_dir, map_tasks, progress, points):
    """NSGA-II (pymoo ask-and-tell) from ``X0``, the log rewritten after every generation;
    returns the candidate keys in order of first evaluation."""
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.evaluator import Evaluator
    from pymoo.core.problem import Problem
    from pymoo.operators.crossover.sbx import SBX
    from pymoo.operators.mutation.pm import PM
    from pymoo.problems.static import StaticProblem

    problem = Problem(n_var=len(space.names), n_obj=len(campaign.objectives),
                      n_ieq_constr=scorer.n_constr, xl=space.lower, xu=space.upper)
    algorithm = NSGA2(pop_size=campaign.search.pop_size, sampling=X0,
                      crossover=SBX(eta=campaign.search.crossover_eta, prob=0.9),
                      mutation=PM(eta=campaign.search.mutation_eta),
                      eliminate_duplicates=True)
    algorithm.setup(problem, termination=("n_gen", campaign.search.generations + 1),
                    seed=campaign.seed, verbose=False)
    order = []               # keys in order of first evaluation
    gen = 0
    while algorithm.has_next():
        pop = algorithm.ask()
        X = pop.get("X")
        stage = "sobol" if gen == 0 else "nsga2"
        # cached candidates of this batch count as done (a resumed run says so first)
        hits = len({k for k in map(sg.candidate_key, X) if k in cache and k not in order})
        progress.batch(len(order) + hits)
        recs = _evaluate(X, stage, gen, ctx, cache, run_dir, map_tasks, progress)
        for r in recs:
            if r["key"] not in order:
                order.append(r["key"])
        static = StaticProblem(problem, F=np.array([scorer.F(r) for r in recs]),
                               G=np.array([scorer.G(r) for r in recs]))
        Evaluator().eval(static, pop)
        algorithm.tell(infills=pop)
        go.write_log(run_dir, order, cache, space, scorer, points)
        gen += 1
    return order


def _final(run_dir, front, campaign, setup, map_tasks, say):
    """The MCDM picks on the front re-simulated on the full grid from a cold start;
    ``(picks, records)``."""
    picks = go.pick(front, campaign)
    final = []
    if picks:
        t0 = time.perf_counter()
        tasks = [(run_dir / "final" / f"selected-{j}.json", setup.full_points, setup.full,
                  setup.space.layout(np.array(front.loc[i, "_x"]), name=f"selected-{j}"),
                  f"selected-{j}", front.loc[i, "key"]) for j, i in enumerate(picks)]
        final = list(map_tasks(_simulate_layout, tasks))
        say(f"selected layout(s) re-simulated on the full grid in "
            f"{time.perf_counter() - t0:.0f} s")
    return picks, final


def _section44_seeds(base, space, layout0, etas):
    """Decision vectors of the Section 4.4 layouts at the delivery-reduction ratios ``etas``
    (the baseline's contact mode and alignment; spur layouts only)."""
    p = layout0.parameters
    if base.pair.helix_angle or "contact" not in p:
        return []
    out = []
    for eta in etas:
        try:
            lay = section44_layout(base.pair, eta, eta, center_distance=space.center_distance,
                                   contact=p["contact"], align=p.get("align", "contacts"))
            x, _ = space.point_of(lay)
        except ValueError:
            continue
        if not any(np.array_equal(x, y) for y in out):
            out.append(x)
    return out


def _feature_seeds(space, x_base):
    """The baseline's mesh grooves with each added feature (notches, backflow grooves) at
    three points of its range, so that the first population holds the feature on the
    baseline's timing (a Sobol point changes every variable at once)."""
    if x_base is None:
        return []
    extra = [i for i, n in enumerate(space.names) if n.startswith(("notch_", "backflow_"))]
    out = []
    for fr in ((0.5, 0.5), (0.25, 0.75), (0.75, 0.25)):
        if not extra:
            break
        x = np.array(x_base, dtype=float)
        for i, f in zip(extra, fr * (len(extra) // 2 + 1)):
            x[i] = space.lower[i] + f * (space.upper[i] - space.lower[i])
        out.append(x)
    return out


def _rt_warning(points, search):
    """An RT point searched with fewer revolutions than its restriction sizing needs."""
    if search.max_revolutions < 3 and any(p.circuit == "RT" for p in points):
        note = (f"search.max_revolutions = {search.max_revolutions} with an RT operating point: "
                "the restriction is sized over several revolutions, so the search values of "
                "RT points are not periodic (the full-grid re-simulation is); raise "
                "search.min_revolutions/max_revolutions to 3 or more for RT")
        return [note]
    return []


def _fmt(seconds):
    return f"{seconds / 60:.1f} min" if seconds >= 90 else f"{math.ceil(seconds)} s"
