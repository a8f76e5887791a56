"""Seed NSGA-II with an already evaluated population built from the Sobol search.

pymoo's duplicate elimination compares all pairs of the sampling population (about 80 GB for
100k designs), so the Sobol designs are not handed over as ``sampling``: duplicates are removed
here, the pool is cut to ``pop_size`` by pymoo's rank-and-crowding survival (feasible designs
first; fewer feasible than ``pop_size`` are filled with the least violating ones), and the
result is passed as a :class:`pymoo.core.population.Population` whose individuals are marked
evaluated.
"""

from __future__ import annotations

import numpy as np
from pymoo.core.population import Population
from pymoo.operators.survival.rank_and_crowding import RankAndCrowding


def evaluated_population(X, F, G):
    """A pymoo Population with X, F, G set and marked evaluated (no re-evaluation)."""
    pop = Population.new("X", X, "F", F, "G", G, "H", np.zeros((len(X), 0)))
    for ind in pop:
        ind.evaluated.update({"F", "G", "H"})
    return pop


def initial_population(problem, X, F, G, pop_size, seed):
    """Reduce evaluated designs to ``pop_size`` seeds by feasibility, rank and crowding.

    Parameters
    ----------
    problem : pymoo Problem
    X, F, G : ndarray
        Evaluated decision vectors, objectives and constraint margins.
    pop_size : int
    seed : int
        For the random tie-breaks of the survival.
    """
    X = np.asarray(X)
    _, first = np.unique(X, axis=0, return_index=True)
    first = np.sort(first)
    X, F, G = X[first], F[first], G[first]
    cv = np.maximum(G, 0.0).sum(axis=1)
    feas = np.nonzero(cv <= 0.0)[0]
    infeas = np.nonzero(cv > 0.0)[0]
    # the pool: all feasible designs and, to fill up, the least violating ones
    fill = infeas[np.argsort(cv[infeas], kind="stable")[:max(pop_size - len(feas), 0) + pop_size]]
    pool = np.concatenate([feas, fill])
    pop = evaluated_population(X[pool], F[pool], G[pool])
    if len(pop) <= pop_size:
        return pop
    return RankAndCrowding().do(problem, pop, n_survive=pop_size,
                                random_state=np.random.default_rng(seed))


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
