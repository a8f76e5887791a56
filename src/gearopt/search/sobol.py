"""Sobol feasibility search (Section 8.1.3): explicit constraints by rejection, then the model.

The scrambled Sobol sequence of a problem is cut into chunks of :data:`CHUNK` points; chunk
``i`` is points ``[i C, (i+1) C)`` of the one sequence (``fast_forward``), so chunks can be
computed anywhere, in any order, and give the same designs. The kept designs are the first
``n`` points, in sequence order, that satisfy Eqs 291-297 (rejection with refill).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.stats import qmc

#: raw Sobol points per chunk (a power of two keeps the sequence's balance)
CHUNK = 1 << 16
#: the search gives up once it has drawn this many times the requested number of designs
#: (a design box in which almost nothing satisfies Eqs 291-297)
MAX_DRAW_FACTOR = 256


@dataclass
class SobolResult:
    """Decision vectors satisfying Eqs 291-297 and their model evaluation."""

    X: np.ndarray
    F: np.ndarray
    G: np.ndarray
    feasible: np.ndarray
    drawn: int

    @property
    def n_feasible(self):
        return int(self.feasible.sum())

    @property
    def feasible_rate(self):
        return self.n_feasible / max(len(self.X), 1)

    @property
    def explicit_rate(self):
        return len(self.X) / max(self.drawn, 1)


def sobol_points(dim, seed, index, size=CHUNK):
    """Points ``[index*size, (index+1)*size)`` of the scrambled Sobol sequence of ``seed``."""
    sampler = qmc.Sobol(d=dim, scramble=True, seed=np.random.default_rng(seed))
    if index:
        sampler.fast_forward(index * size)
    return sampler.random(size)


def explicit_chunk(problem, seed, index, size=CHUNK):
    """Decision vectors of chunk ``index`` that satisfy Eqs 291-297, in sequence order."""
    X = problem.xl + (problem.xu - problem.xl) * sobol_points(problem.n_var, seed, index, size)
    return X[problem.space.explicit_ok(problem.teeth, X)]


def evaluate_chunk(problem, seed, index, size=CHUNK, limit=None):
    """Kept designs of one chunk with their objectives and constraint margins.

    ``limit``: evaluate at most the first ``limit`` kept designs (no more can be used when the
    search needs only ``limit`` more designs).
    """
    X = explicit_chunk(problem, seed, index, size)
    if limit is not None:
        X = X[:limit]
    e = problem.evaluate_model(X)
    return {"index": index, "drawn": size, "X": X, "F": e.F, "G": e.G}


def explicit_sobol(problem, n, seed, size=CHUNK):
    """The first ``n`` explicit-feasible Sobol decision vectors and the points drawn."""
    kept, total, index = [], 0, 0
    while total < n and index * size < MAX_DRAW_FACTOR * max(n, size):
        X = explicit_chunk(problem, seed, index, size)
        kept.append(X)
        total += len(X)
        index += 1
    X = np.concatenate(kept)[:n] if kept else np.empty((0, problem.n_var))
    return X, index * size


def sobol_search(problem, n, seed, size=CHUNK):
    """Explicit-feasible Sobol designs and their evaluation, in one process."""
    X, drawn = explicit_sobol(problem, n, seed, size)
    F = np.empty((len(X), 2))
    G = np.empty((len(X), problem.n_ieq_constr))
    for lo in range(0, len(X), size):
        e = problem.evaluate_model(X[lo:lo + size])
        F[lo:lo + size], G[lo:lo + size] = e.F, e.G
    return SobolResult(X=X, F=F, G=G, feasible=np.all(G <= 0.0, axis=1), drawn=drawn)
