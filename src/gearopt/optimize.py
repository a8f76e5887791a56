"""Sobol search -> seeded NSGA-II -> Pareto front, for one tooth count (Section 8.1.3)."""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field

import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.operators.crossover.sbx import SBX
from pymoo.operators.mutation.pm import PM
from pymoo.termination import get_termination

from .pareto import pareto_mask
from .seeding import initial_population
from .sobol import sobol_search


@dataclass
class ToothCountResult:
    """Everything one tooth count produced.

    ``X``/``F``/``G`` hold every evaluation in order (Sobol first), ``stage`` and
    ``generation`` say where each came from; ``front`` indexes the feasible non-dominated
    evaluations (duplicates removed).
    """

    teeth: int
    X: np.ndarray
    F: np.ndarray
    G: np.ndarray
    stage: np.ndarray
    generation: np.ndarray
    front: np.ndarray
    n_sobol: int
    n_sobol_feasible: int
    sobol_drawn: int
    seconds: float
    timings: dict = field(default_factory=dict)
    tip_width_min: float = 0.0

    @property
    def feasible(self):
        return np.all(self.G <= 0.0, axis=1)

    @property
    def cv(self):
        return np.maximum(self.G, 0.0).sum(axis=1)


def _say(verbose, msg):
    if verbose:
        print(msg, file=sys.stderr, flush=True)


def optimize_tooth_count(problem, *, sobol_n, pop_size, generations, seed, crossover_eta=10.0,
                         crossover_prob=0.9, mutation_eta=10.0, verbose=True, progress_every=100,
                         label=None):
    """Run the Section 8.1.3 pipeline for ``problem.teeth``.

    Parameters
    ----------
    problem : InvolutePumpProblem
    sobol_n : int
        Explicit-feasible Sobol designs to evaluate.
    pop_size, generations : int
        NSGA-II population and number of generations.
    crossover_eta, crossover_prob, mutation_eta : float
        SBX and polynomial-mutation settings. The optima sit on several active constraints
        at once (CR, TW, BC); pymoo's defaults (eta 15/20) converge onto a narrow patch of
        the front away from them, eta = 10 reaches the Table 15 designs.
    seed : numpy.random.SeedSequence
        Source of the Sobol scramble and NSGA-II seeds (spawned per tooth count).
    """
    t0 = time.perf_counter()
    z = problem.teeth
    label = label or f"z={z}"
    s_sobol, s_seed, s_ga = (int(s.generate_state(1)[0]) for s in seed.spawn(3))
    sob = sobol_search(problem, sobol_n, s_sobol)
    t1 = time.perf_counter()
    _say(verbose, f"{label}: Sobol {len(sob.X)} explicit-feasible of {sob.drawn} drawn "
                  f"({100 * sob.explicit_rate:.1f} %), {sob.n_feasible} feasible "
                  f"({100 * sob.feasible_rate:.3f} %) in {t1 - t0:.1f} s")
    Xs, Fs, Gs = [sob.X], [sob.F], [sob.G]
    stages = [np.zeros(len(sob.X), dtype=np.int8)]
    gens = [np.full(len(sob.X), -1, dtype=np.int32)]
    if generations > 0 and len(sob.X) > 0:
        pop = initial_population(problem, sob.X, sob.F, sob.G, pop_size, s_seed)
        algorithm = NSGA2(pop_size=pop_size, sampling=pop, eliminate_duplicates=True,
                          crossover=SBX(eta=crossover_eta, prob=crossover_prob),
                          mutation=PM(eta=mutation_eta))
        algorithm.setup(problem, termination=get_termination("n_gen", generations + 1),
                        seed=s_ga, verbose=False)
        gen = 0
        algorithm.next()              # generation 0: the seeded population (already evaluated)
        while algorithm.has_next():
            algorithm.next()
            gen += 1
            off = algorithm.off
            if off is not None and len(off):
                Xs.append(off.get("X"))
                Fs.append(off.get("F"))
                Gs.append(off.get("G"))
                stages.append(np.ones(len(off), dtype=np.int8))
                gens.append(np.full(len(off), gen, dtype=np.int32))
            if gen % progress_every == 0 or gen == generations:
                opt = algorithm.opt
                n_front = int(np.sum(opt.get("FEAS"))) if opt is not None else 0
                _say(verbose, f"{label}: generation {gen}/{generations}, {n_front} on the front")
    X, F, G = np.concatenate(Xs), np.concatenate(Fs), np.concatenate(Gs)
    feas = np.all(G <= 0.0, axis=1)
    idx = np.nonzero(feas)[0]
    # one row per distinct design (first occurrence), then the non-dominated ones
    _, first = np.unique(X[idx], axis=0, return_index=True)
    idx = idx[np.sort(first)]
    front = idx[pareto_mask(F[idx])]
    front = front[np.argsort(F[front, 0], kind="stable")]
    t2 = time.perf_counter()
    _say(verbose, f"{label}: front of {len(front)} designs after {len(X)} evaluations "
                  f"in {t2 - t0:.1f} s")
    return ToothCountResult(teeth=z, X=X, F=F, G=G, stage=np.concatenate(stages),
                            generation=np.concatenate(gens), front=front,
                            n_sobol=len(sob.X), n_sobol_feasible=sob.n_feasible,
                            sobol_drawn=sob.drawn, seconds=t2 - t0,
                            timings={"sobol": t1 - t0, "nsga2": t2 - t1})
