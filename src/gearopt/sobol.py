"""Sobol feasibility search (Section 8.1.3): explicit constraints by rejection, then the model."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.stats import qmc

#: designs drawn from the Sobol sequence per refill round (a power of two keeps its balance)
_DRAW = 1 << 14
#: the search gives up once it has drawn this many times the requested number of designs
#: (a design box in which almost nothing satisfies Eqs 291-297)
_MAX_DRAW_FACTOR = 256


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


def explicit_sobol(problem, n, seed, chunk_callback=None):
    """``n`` scrambled-Sobol decision vectors that satisfy the explicit constraints.

    Draws from one scrambled Sobol sequence in blocks of :data:`_DRAW` and keeps the points
    that satisfy Eqs 291-297 (rejection with refill), in sequence order, until ``n`` are
    kept. Returns ``(X, drawn)``.
    """
    sampler = qmc.Sobol(d=problem.n_var, scramble=True, seed=np.random.default_rng(seed))
    xl, xu = problem.xl, problem.xu
    kept, total, drawn = [], 0, 0
    while drawn < _MAX_DRAW_FACTOR * max(n, _DRAW):
        U = sampler.random(_DRAW)
        drawn += _DRAW
        X = xl + (xu - xl) * U
        X = X[problem.space.explicit_ok(problem.teeth, X)]
        kept.append(X)
        total += len(X)
        if chunk_callback:
            chunk_callback(min(total, n), n)
        if total >= n:
            break
    X = np.concatenate(kept)[:n] if kept else np.empty((0, problem.n_var))
    return X, drawn


def sobol_search(problem, n, seed, chunk=1 << 16, chunk_callback=None):
    """Explicit-feasible Sobol designs and their evaluation (F, G, feasibility).

    Parameters
    ----------
    problem : InvolutePumpProblem
    n : int
        Designs to keep (default campaign value 2^17).
    seed : int or numpy SeedSequence-derived int
    chunk : int
        Designs evaluated per call (bounds memory).
    """
    X, drawn = explicit_sobol(problem, n, seed, chunk_callback)
    F = np.empty((len(X), 2))
    G = np.empty((len(X), problem.n_ieq_constr))
    for lo in range(0, len(X), chunk):
        e = problem.evaluate_model(X[lo:lo + chunk])
        F[lo:lo + chunk], G[lo:lo + chunk] = e.F, e.G
    feasible = np.all(G <= 0.0, axis=1)
    return SobolResult(X=X, F=F, G=G, feasible=feasible, drawn=drawn)
