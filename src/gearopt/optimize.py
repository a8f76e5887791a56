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

    ``X``/``F``/``G`` hold every evaluation in order (Sobol first), ``stage``,
    ``island`` and ``generation`` say where each came from; ``front`` indexes the feasible non-dominated
    evaluations (duplicates removed).
    """

    teeth: int
    X: np.ndarray
    F: np.ndarray
    G: np.ndarray
    stage: np.ndarray
    generation: np.ndarray
    island: np.ndarray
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


def island_pools(problem, X, F, G, islands, seed):
    """Split the Sobol designs into ``islands`` start pools, by basin of the design space.

    The feasible designs are clustered with k-means on decision vectors scaled to the box
    (``scipy.cluster.vq.kmeans2``, k-means++ start): the Section 8.1 problem has separate
    feasible basins (e.g. for z = 12 one near x = -0.2, alpha = 26/22 deg and one near
    x = 0.5, alpha = 12/6 deg) between which NSGA-II does not travel, so one island per
    cluster finds the basins a single population misses. Each pool gets its cluster and, to
    fill up, the least violating infeasible designs. Returns a list of index arrays.
    """
    from scipy.cluster.vq import kmeans2

    feas = np.nonzero(np.all(G <= 0.0, axis=1))[0]
    infeas = np.nonzero(~np.all(G <= 0.0, axis=1))[0]
    cv = np.maximum(G[infeas], 0.0).sum(axis=1)
    filler = infeas[np.argsort(cv, kind="stable")]
    if islands <= 1 or len(feas) < 2 * islands:
        labels = np.arange(len(feas)) % max(islands, 1)
    else:
        span = np.where(problem.xu > problem.xl, problem.xu - problem.xl, 1.0)
        U = (X[feas] - problem.xl) / span
        _, labels = kmeans2(U, islands, seed=np.random.default_rng(seed), minit="++")
    pools = []
    for k in range(max(islands, 1)):
        own = feas[labels == k]
        pools.append(np.concatenate([own, filler[k::max(islands, 1)]]))
    return pools


def optimize_tooth_count(problem, *, sobol_n, pop_size, generations, seed, islands=8,
                         crossover_eta=10.0, crossover_prob=0.9, mutation_eta=10.0,
                         verbose=True, progress_every=50, label=None):
    """Run the Section 8.1.3 pipeline for ``problem.teeth``.

    Parameters
    ----------
    problem : InvolutePumpProblem
    sobol_n : int
        Explicit-feasible Sobol designs to evaluate.
    pop_size, generations : int
        NSGA-II population and generations per island.
    seed : numpy.random.SeedSequence
        Source of the Sobol scramble, clustering and NSGA-II seeds (spawned per tooth count).
    islands : int
        Independent NSGA-II runs, one per k-means cluster of the feasible Sobol designs
        (:func:`island_pools`); their evaluations are pooled for the front.
    crossover_eta, crossover_prob, mutation_eta : float
        SBX and polynomial-mutation settings. The optima sit on several active constraints
        at once (CR, TW, BC); eta = 10 explores more than pymoo's defaults (15/20).
    """
    t0 = time.perf_counter()
    z = problem.teeth
    label = label or f"z={z}"
    s_sobol, s_cluster, *s_islands = seed.spawn(2 + max(islands, 1))
    sob = sobol_search(problem, sobol_n, int(s_sobol.generate_state(1)[0]))
    t1 = time.perf_counter()
    _say(verbose, f"{label}: Sobol {len(sob.X)} explicit-feasible of {sob.drawn} drawn "
                  f"({100 * sob.explicit_rate:.1f} %), {sob.n_feasible} feasible "
                  f"({100 * sob.feasible_rate:.3f} %) in {t1 - t0:.1f} s")
    Xs, Fs, Gs = [sob.X], [sob.F], [sob.G]
    stages = [np.zeros(len(sob.X), dtype=np.int8)]
    gens = [np.full(len(sob.X), -1, dtype=np.int32)]
    isl = [np.full(len(sob.X), -1, dtype=np.int16)]
    if generations > 0 and len(sob.X) > 0:
        pools = island_pools(problem, sob.X, sob.F, sob.G, islands,
                             int(s_cluster.generate_state(1)[0]))
        for k, (pool, s_k) in enumerate(zip(pools, s_islands)):
            s_seed, s_ga = (int(s.generate_state(1)[0]) for s in s_k.spawn(2))
            pop = initial_population(problem, sob.X[pool], sob.F[pool], sob.G[pool],
                                     pop_size, s_seed)
            algorithm = NSGA2(pop_size=pop_size, sampling=pop, eliminate_duplicates=True,
                              crossover=SBX(eta=crossover_eta, prob=crossover_prob),
                              mutation=PM(eta=mutation_eta))
            algorithm.setup(problem, termination=get_termination("n_gen", generations + 1),
                            seed=s_ga, verbose=False)
            gen = 0
            algorithm.next()          # generation 0: the seeded population (already evaluated)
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
                    isl.append(np.full(len(off), k, dtype=np.int16))
                if gen == generations or gen % progress_every == 0:
                    opt = algorithm.opt
                    n_front = int(np.sum(opt.get("FEAS"))) if opt is not None else 0
                    best = (f", min OF1 {100 * opt.get('F')[:, 0].min():.4f} %"
                            if n_front else "")
                    _say(verbose and gen == generations,
                         f"{label}: island {k + 1}/{len(pools)} generation {gen}/{generations}, "
                         f"{n_front} on its front{best}")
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
                            generation=np.concatenate(gens), island=np.concatenate(isl),
                            front=front, n_sobol=len(sob.X), n_sobol_feasible=sob.n_feasible,
                            sobol_drawn=sob.drawn, seconds=t2 - t0,
                            timings={"sobol": t1 - t0, "nsga2": t2 - t1})
