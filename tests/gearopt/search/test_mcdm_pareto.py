"""Pareto filter, MCDM selection and NSGA-II seeding against brute force and known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pymoo.core.problem import Problem
from scipy.optimize import brentq

from gearopt.search import mcdm
from gearopt.search.pareto import pareto_mask
from gearopt.search.seeding import initial_population

# ---- pareto_mask ----------------------------------------------------------------------------

def brute_pareto(F):
    """O(n^2): non-dominated rows; of exact duplicates only the first is kept."""
    n = len(F)
    keep = np.ones(n, dtype=bool)
    for i in range(n):
        for j in range(n):
            if j == i:
                continue
            if np.all(F[j] <= F[i]) and np.any(F[j] < F[i]):
                keep[i] = False
            if j < i and np.all(F[j] == F[i]):
                keep[i] = False
    return keep


@pytest.mark.parametrize("seed", range(40))
def test_pareto_mask_equals_brute_force(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(0, 60))
    kind = seed % 4
    if kind == 0:                                  # small integer grid: many ties and duplicates
        F = rng.integers(0, 6, size=(n, 2)).astype(float)
    elif kind == 1:                                # continuous
        F = rng.random((n, 2))
    elif kind == 2:                                # a front with every point repeated
        t = np.sort(rng.random(max(n // 3, 1)))
        F = np.repeat(np.column_stack([t, 1 - t]), 3, axis=0)[:n]
        F = F[rng.permutation(len(F))]
    else:                                          # ties in one objective only
        F = np.column_stack([rng.integers(0, 4, n), rng.random(n)]).astype(float)
        if seed % 8 == 3:
            F = F[:, ::-1].copy()
    mask = pareto_mask(F)
    assert mask.dtype == bool and mask.shape == (len(F),)
    np.testing.assert_array_equal(mask, brute_pareto(F))


def test_pareto_mask_small_cases():
    assert pareto_mask(np.zeros((0, 2))).shape == (0,)
    np.testing.assert_array_equal(pareto_mask([[1, 1], [1, 1], [0, 2], [2, 0], [1, 2]]),
                                  [True, False, True, True, False])
    np.testing.assert_array_equal(pareto_mask([[0, 2], [0, 1]]), [False, True])   # tie in f1


# ---- mcdm.select ----------------------------------------------------------------------------

def quarter_circle(n=101, shuffle_seed=None):
    """Convex front f = (1 - cos t, 1 - sin t), t in [0, pi/2]; returns (F, t)."""
    t = np.linspace(0.0, math.pi / 2, n)
    if shuffle_seed is not None:
        t = t[np.random.default_rng(shuffle_seed).permutation(n)]
    return np.column_stack([1 - np.cos(t), 1 - np.sin(t)]), t


@pytest.mark.parametrize("seed", range(20))
def test_linear_equal_weights_minimise_the_normalised_sum(seed):
    rng = np.random.default_rng(seed)
    F = rng.random((int(rng.integers(2, 40)), 2)) * [3.0, 50.0] + [0.01, 20.0]
    lo, hi = F.min(axis=0), F.max(axis=0)
    score = ((F - lo) / (hi - lo)).sum(axis=1)
    sel = mcdm.select(F, "linear", (0.5, 0.5))
    assert sel.index == int(np.argmin(score))
    assert sel.method == "linear" and sel.weights == (0.5, 0.5)


def test_linear_ties_go_to_the_lowest_index():
    F = np.array([[0.0, 1.0], [0.5, 0.5], [1.0, 0.0], [0.5, 0.5]])
    assert mcdm.select(F, "linear").index == 0          # all three distinct scores tie at 1


@pytest.mark.parametrize("method", mcdm.METHODS)
def test_weight_on_one_objective_picks_its_minimum_and_flags_extreme(method):
    F, _ = quarter_circle(51, shuffle_seed=3)
    sel = mcdm.select(F, method, (1.0, 0.0))
    assert sel.index == int(np.argmin(F[:, 0]))
    assert sel.extreme is True and sel.warning() and "extreme" in sel.warning()
    if method == "linear":
        sel = mcdm.select(F, method, (0.0, 1.0))
        assert sel.index == int(np.argmin(F[:, 1])) and sel.extreme is True


@pytest.mark.parametrize("method", mcdm.METHODS)
def test_equal_weights_pick_the_middle_of_the_quarter_circle(method):
    F, t = quarter_circle(101, shuffle_seed=11)
    sel = mcdm.select(F, method, (0.5, 0.5))
    assert t[sel.index] == pytest.approx(math.pi / 4, abs=1e-12)
    assert sel.extreme is False and sel.warning() is None


@pytest.mark.parametrize("w1", [0.2, 0.35, 0.7])
@pytest.mark.parametrize("method", mcdm.METHODS)
def test_unequal_weights_known_answer_on_the_quarter_circle(method, w1):
    """linear: min w1 f1 + w2 f2 -> tan t = w2/w1; pseudo-weights: cos t/(cos t + sin t) = w1,
    the same t; asf (weighted Chebyshev, max_i w_i f_i): w1 (1 - cos t) = w2 (1 - sin t)."""
    n = 2001
    F, t = quarter_circle(n, shuffle_seed=5)
    w = (w1, 1.0 - w1)
    if method == "asf":
        target = brentq(lambda s: w[0] * (1 - math.cos(s)) - w[1] * (1 - math.sin(s)),
                        0.0, math.pi / 2)
    else:
        target = math.atan2(w[1], w[0])
    sel = mcdm.select(F, method, w)
    assert t[sel.index] == pytest.approx(target, abs=1.5 * (math.pi / 2) / (n - 1))
    assert not sel.extreme


def test_bad_method_and_empty_front_raise_value_error():
    with pytest.raises(ValueError, match="linear"):
        mcdm.select([[0.0, 1.0], [1.0, 0.0]], "topsis")
    with pytest.raises(ValueError):
        mcdm.select(np.zeros((0, 2)))


def test_single_point_is_not_extreme():
    sel = mcdm.select([[0.3, 0.4]], "linear")
    assert sel.index == 0 and sel.extreme is False


# ---- seeding.initial_population ----------------------------------------------------------

class _Toy(Problem):
    def __init__(self, n_ieq=2):
        super().__init__(n_var=3, n_obj=2, n_ieq_constr=n_ieq, xl=0.0, xu=1.0)


def _cv(G):
    return np.maximum(G, 0.0).sum(axis=1)


def _rows(pop):
    return {tuple(x) for x in pop.get("X")}


def test_returns_pop_size_unique_rows_all_feasible_when_enough():
    rng = np.random.default_rng(0)
    X = rng.random((60, 3))
    X = np.concatenate([X, X[:25]])                      # 25 exact duplicates
    F = rng.random((len(X), 2))
    G = np.where(np.arange(len(X))[:, None] % 2 == 0, -rng.random((len(X), 2)),
                 rng.random((len(X), 2)))               # even rows feasible (30 unique)
    F[60:], G[60:] = F[:25], G[:25]
    pop = initial_population(_Toy(), X, F, G, pop_size=20, seed=1)
    Xs = pop.get("X")
    assert len(pop) == 20
    assert len(np.unique(Xs, axis=0)) == 20
    assert np.all(_cv(pop.get("G")) == 0.0)
    # every individual is one of the given designs with its own F and G
    index = {tuple(x): i for i, x in enumerate(X[:60])}
    for x, f, g in zip(Xs, pop.get("F"), pop.get("G")):
        i = index[tuple(x)]
        np.testing.assert_array_equal(f, F[i])
        np.testing.assert_array_equal(g, G[i])
    assert all({"F", "G"} <= set(ind.evaluated) for ind in pop)


def test_feasible_ones_keep_the_nondominated_first():
    """With more feasible designs than pop_size the survivors include the whole first front."""
    rng = np.random.default_rng(4)
    t = np.linspace(0, 1, 8)
    front = np.column_stack([t, 1 - t])
    F = np.concatenate([front, front + 0.5 + rng.random((40, 1))[:8], rng.random((40, 2)) + 1.0])
    X = rng.random((len(F), 3))
    G = -np.ones((len(F), 1))
    pop = initial_population(_Toy(1), X, F, G, pop_size=15, seed=2)
    assert _rows(pop) >= {tuple(x) for x in X[:8]}


def test_few_feasible_are_filled_with_the_least_violating():
    rng = np.random.default_rng(1)
    n_feas, n_inf, pop_size = 5, 40, 20
    X = rng.random((n_feas + n_inf, 3))
    F = rng.random((len(X), 2))
    G = np.zeros((len(X), 2))
    G[:n_feas] = -rng.random((n_feas, 2))
    cv = rng.permutation(np.arange(1, n_inf + 1)) * 0.01    # distinct violations
    G[n_feas:, 0] = cv
    G[n_feas:, 1] = -1.0
    dup = np.concatenate([X, X[n_feas:n_feas + 10]])        # duplicates of infeasible rows
    pop = initial_population(_Toy(), dup, np.concatenate([F, F[n_feas:n_feas + 10]]),
                             np.concatenate([G, G[n_feas:n_feas + 10]]), pop_size, seed=3)
    assert len(pop) == pop_size
    got = _rows(pop)
    assert len(got) == pop_size
    assert {tuple(x) for x in X[:n_feas]} <= got
    least = n_feas + np.argsort(cv)[:pop_size - n_feas]
    assert got == {tuple(x) for x in X[:n_feas]} | {tuple(x) for x in X[least]}


def test_no_feasible_at_all_takes_the_least_violating():
    rng = np.random.default_rng(2)
    X = rng.random((30, 3))
    F = rng.random((30, 2))
    G = np.column_stack([rng.permutation(30) + 1.0, -np.ones(30)])
    pop = initial_population(_Toy(), X, F, G, pop_size=10, seed=0)
    assert _rows(pop) == {tuple(x) for x in X[np.argsort(G[:, 0])[:10]]}


def test_fewer_designs_than_pop_size_returns_all_unique():
    rng = np.random.default_rng(3)
    X = rng.random((6, 3))
    X = np.concatenate([X, X])
    F = np.concatenate([rng.random((6, 2))] * 2)
    G = -np.ones((12, 2))
    pop = initial_population(_Toy(), X, F, G, pop_size=10, seed=0)
    assert len(pop) == 6 and len(_rows(pop)) == 6
