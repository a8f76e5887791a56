"""Pareto filtering (minimisation): two objectives in O(n log n), any number in O(n^2)."""

from __future__ import annotations

import numpy as np


def pareto_mask(F):
    """Mask of the non-dominated rows of ``F`` (n, 2); exact duplicates keep their first row.

    Sort by the first objective (ties by the second) and keep the rows whose second objective
    is strictly below every earlier row's: O(n log n).
    """
    F = np.asarray(F, dtype=float)
    n = len(F)
    mask = np.zeros(n, dtype=bool)
    if n == 0:
        return mask
    order = np.lexsort((F[:, 1], F[:, 0]))
    f2 = F[order, 1]
    best_before = np.minimum.accumulate(np.concatenate([[np.inf], f2[:-1]]))
    mask[order[f2 < best_before]] = True
    return mask


def hypervolume_2d(F, ref):
    """Area dominated by the points ``F`` (n, 2) and bounded by ``ref`` (minimisation).

    Points not strictly better than ``ref`` in both objectives add nothing.
    """
    F = np.asarray(F, dtype=float).reshape(-1, 2)
    F = F[np.all(F < np.asarray(ref, dtype=float), axis=1)]
    if len(F) == 0:
        return 0.0
    F = F[pareto_mask(F)]
    F = F[np.argsort(F[:, 0], kind="stable")]
    widths = np.diff(np.append(F[:, 0], ref[0]))
    return float(np.sum(widths * (ref[1] - F[:, 1])))


def nondominated_mask(F):
    """Mask of the non-dominated rows of ``F`` (n, k) for any ``k`` (minimisation); exact
    duplicates keep their first row. O(n^2 k): for the fronts of simulated designs (a few
    hundred rows)."""
    F = np.asarray(F, dtype=float)
    n = len(F)
    mask = np.ones(n, dtype=bool)
    for i in range(n):
        # a row dominates i: no worse everywhere, better somewhere; or an earlier duplicate
        le = np.all(F <= F[i], axis=1)
        lt = np.any(F < F[i], axis=1)
        dup = np.all(F == F[i], axis=1) & (np.arange(n) < i)
        if np.any(le & lt) or np.any(dup):
            mask[i] = False
    return mask
