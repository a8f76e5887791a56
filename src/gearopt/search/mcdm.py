"""Multi-criteria selection of one design from a Pareto front (Section 8.1.3).

``linear``: the dissertation's linear MCDM, equal weights by default, on objectives normalised
over the front (min-max); ``pseudo-weights`` (Deb's pseudo-weight vector closest to the
weights); ``asf`` (weighted Chebyshev distance to the ideal point). In all three a larger
weight makes its objective more important: weights (1, 0) pick the OF1 minimum.
pymoo 0.6.2's CompromiseProgramming is not used (it is broken in that release).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

METHODS = ("linear", "pseudo-weights", "asf")


@dataclass(frozen=True)
class Selection:
    index: int
    method: str
    weights: tuple
    extreme: bool        # the pick minimises one objective over the front

    def warning(self):
        if self.extreme:
            return (f"MCDM '{self.method}' picked an extreme of the front (the minimum of one "
                    f"objective): the weights {self.weights} do not trade the objectives off")
        return None


def normalise(F):
    """Min-max normalisation over the front; constant columns map to 0."""
    F = np.asarray(F, dtype=float)
    lo, hi = F.min(axis=0), F.max(axis=0)
    span = np.where(hi > lo, hi - lo, 1.0)
    return (F - lo) / span


def linear_scores(F, weights):
    """Weighted sum of normalised objectives (lower is better)."""
    return normalise(F) @ np.asarray(weights, dtype=float)


def pseudo_weights(F):
    """Deb's pseudo-weights: ``w_i = ((f_i^max - f_i)/(f_i^max - f_i^min)) / sum``."""
    N = 1.0 - normalise(F)
    s = N.sum(axis=1, keepdims=True)
    return np.where(s > 0, N / np.where(s > 0, s, 1.0), 1.0 / F.shape[1])


def asf_scores(F, weights):
    """Weighted Chebyshev achievement ``max_i w_i (f_i - z_i*)`` on normalised objectives.

    The usual ASF divides by a direction vector, ``max_i (f_i - z_i*) / d_i``; with
    ``d_i = 1/w_i`` a larger weight means a more important objective, as for ``linear``.
    Ties (a zero weight) are broken by the weighted sum.
    """
    w = np.asarray(weights, dtype=float)
    N = normalise(F)
    return np.max(N * w, axis=1) + 1e-9 * (N @ w)


def select(F, method="linear", weights=(0.5, 0.5)):
    """Pick one design of the front ``F`` (n, 2); ties go to the lowest index."""
    F = np.atleast_2d(np.asarray(F, dtype=float))
    if method not in METHODS:
        raise ValueError(f"mcdm method must be one of {METHODS}, got {method!r}")
    if len(F) == 0:
        raise ValueError("cannot select from an empty front")
    w = np.asarray(weights, dtype=float)
    if method == "linear":
        i = int(np.argmin(linear_scores(F, w)))
    elif method == "asf":
        i = int(np.argmin(asf_scores(F, w)))
    else:
        i = int(np.argmin(np.linalg.norm(pseudo_weights(F) - w / w.sum(), axis=1)))
    extreme = len(F) > 1 and any(F[i, k] <= F[:, k].min() for k in range(F.shape[1]))
    return Selection(index=i, method=method, weights=tuple(map(float, w)), extreme=bool(extreme))
