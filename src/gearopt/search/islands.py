"""One NSGA-II island of one problem, streamed to disk and resumable from checkpoints.

Each generation's offspring are written as a Parquet part as soon as they are evaluated (a
crash loses at most the generation under way); every ``checkpoint_every`` generations the
parts since the last checkpoint are merged and the pymoo algorithm (population, operators and
its random generator) is pickled. Resuming loads the checkpoint, removes the parts it does not
list and continues: the random stream is the same, so the result is the same as without the
interruption.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pyarrow as pa
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.operators.crossover.sbx import SBX
from pymoo.operators.mutation.pm import PM
from pymoo.termination import get_termination

from gearmodel import ConstraintSettings
from gearopt.storage import store
from gearopt.storage.records import evaluation_records
from gearopt.problems.registry import make_problem
from gearopt.search.pareto import hypervolume_2d
from gearopt.search.seeding import evaluated_population

__all__ = ["CaseSpec", "IslandConfig", "run_island", "island_history", "island_parts"]


@dataclass(frozen=True)
class CaseSpec:
    """Everything that defines one problem (picklable, small)."""

    teeth: int
    tip_width_min: float
    family: str
    bounds: tuple
    settings: dict = field(default_factory=dict)
    #: ``(tolerance [m], module [m], samples)`` of a robust OF1, or empty
    robust: tuple = ()

    def problem(self):
        settings = ConstraintSettings(**{**self.settings, "tip_width_min": self.tip_width_min})
        return make_problem(self.teeth, self.family, dict(self.bounds), settings,
                            robust=self.robust)

    @property
    def case_id(self):
        return store.case_id(self.teeth, self.tip_width_min)


@dataclass(frozen=True)
class IslandConfig:
    pop_size: int
    generations: int
    crossover_eta: float
    crossover_prob: float
    mutation_eta: float
    checkpoint_every: int = 25


def _hv(algorithm, ref):
    opt = algorithm.opt
    if opt is None or ref is None:
        return 0.0, 0
    F, feas = opt.get("F", "FEAS")
    F = F[feas.ravel()]
    return hypervolume_2d(F / ref, (1.0, 1.0)), int(len(F))


def run_island(spec, island, init, seed, cfg, ref_point, folder, stop_after=None):
    """Run (or resume) island ``island`` of ``spec``; returns its summary dict.

    Parameters
    ----------
    spec : CaseSpec
    island : int
    init : dict
        ``X``, ``F``, ``G`` of the evaluated initial population.
    seed : int
        NSGA-II seed of this island.
    cfg : IslandConfig
    ref_point : array_like or None
        Objective-space reference for the hypervolume (normalised to (1, 1)).
    folder : path
        The island's folder in the run store.
    stop_after : int, optional
        Stop (as if killed) after this many generations of this call; for tests.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    ckpt_path = folder / "checkpoint.pkl"
    problem = spec.problem()
    ref = None if ref_point is None else np.asarray(ref_point, dtype=float)
    if ckpt_path.exists():
        state = store.load_checkpoint(ckpt_path)
        if state["done"]:
            return state["summary"]
        algorithm = state["algorithm"]
        committed = list(state["parts"])
        history = list(state["history"])
        gen = state["generation"]
        for p in folder.glob("*.parquet"):      # parts after the checkpoint are redone
            if p.name not in committed:
                p.unlink()
    else:
        pop = evaluated_population(init["X"], init["F"], init["G"])
        algorithm = NSGA2(pop_size=cfg.pop_size, sampling=pop, eliminate_duplicates=True,
                          crossover=SBX(eta=cfg.crossover_eta, prob=cfg.crossover_prob),
                          mutation=PM(eta=cfg.mutation_eta))
        algorithm.setup(problem, termination=get_termination("n_gen", cfg.generations + 1),
                        seed=int(seed), verbose=False)
        algorithm.next()      # generation 0: the seeded population, already evaluated
        gen, committed = 0, []
        hv, n_front = _hv(algorithm, ref)
        history = [(0, hv, n_front, 0)]
        store.save_checkpoint(ckpt_path, _state(algorithm, 0, committed, history, False, None))
    space, names = problem.space, problem.constraint_names
    pending, pending_tables = [], []
    steps = 0
    last_status = 0.0
    while algorithm.has_next():
        if stop_after is not None and steps >= stop_after:
            return None
        algorithm.next()
        gen += 1
        steps += 1
        off = algorithm.off
        n_off = 0 if off is None else len(off)
        if n_off:
            X, F, G = off.get("X", "F", "G")
            table = evaluation_records(space, names, spec.teeth, spec.tip_width_min, "nsga2",
                                       island, gen, X, F, G, problem.extra_columns(X))
            part = folder / f"gens-{gen:06d}-{gen:06d}.parquet"
            store.write_table(part, table, fast=True)
            pending.append(part)
            pending_tables.append(table)
        hv, n_front = _hv(algorithm, ref)
        history.append((gen, hv, n_front, n_off))
        done = not algorithm.has_next()
        checkpoint = done or gen % cfg.checkpoint_every == 0
        now = time.monotonic()
        if checkpoint or now - last_status > 0.25:
            store.write_json(folder / "status.json", {"generation": gen, "front": n_front,
                                                      "generations": cfg.generations, "hv": hv})
            last_status = now
        if checkpoint:
            if pending:
                first = int(pending[0].name.split("-")[1])
                merged = folder / f"gens-{first:06d}-{gen:06d}.parquet"
                store.write_table(merged, pa.concat_tables(pending_tables))
                committed.append(merged.name)
            summary = ({"island": island, "generations": gen, "front": n_front, "hv": hv}
                       if done else None)
            store.save_checkpoint(ckpt_path, _state(algorithm if not done else None, gen,
                                                    committed, history, done, summary))
            for p in pending:
                if p.name not in committed:
                    p.unlink()
            pending, pending_tables = [], []
    state = store.load_checkpoint(ckpt_path)
    return state["summary"]


def _state(algorithm, gen, parts, history, done, summary):
    return {"algorithm": algorithm, "generation": gen, "parts": list(parts),
            "history": list(history), "done": done, "summary": summary}


def island_history(folder):
    """``(generation, hv, front size, offspring)`` rows of a finished or running island."""
    ckpt = Path(folder) / "checkpoint.pkl"
    if not ckpt.exists():
        return []
    return store.load_checkpoint(ckpt)["history"]


def island_parts(folder):
    """Committed evaluation parts of an island, in generation order."""
    ckpt = Path(folder) / "checkpoint.pkl"
    if not ckpt.exists():
        return []
    return [Path(folder) / p for p in store.load_checkpoint(ckpt)["parts"]]
