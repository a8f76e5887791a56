"""``gearopt.problems.cosine.CosinePumpProblem`` (Section 8.2): one variable ``beta``.

Independent references: Table 17 (the optimum non-uniformity at the largest admissible beta,
ERRATA E26); :func:`gearmodel.profiles.cosine.flow_statistics_quadrature` (Gauss-Legendre over
the contact parameter, no time grid) for OF1 and the mean flow of OF2; the margins of Eq 57
(1.0727696, E25) and Eq 49 (``N/2 + beta - 4 beta^3``); Eq 50 for the equivalent pressure angle.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearmodel.design.objectives import OBJECTIVE_CAP
from gearmodel.profiles.cosine import flow_statistics_quadrature
from gearopt.problems.cosine import CosinePumpProblem

TABLE17 = {8: 5.233, 9: 4.588, 10: 4.074, 11: 3.655, 12: 3.308, 13: 3.015, 14: 2.766,
           15: 2.552, 16: 2.365, 17: 2.202}


def _FG(problem, X):
    return problem.evaluate(np.asarray(X, dtype=float), return_values_of=["F", "G"])


@pytest.mark.parametrize("z", sorted(TABLE17))
def test_table17_at_the_upper_bound(z):
    p = CosinePumpProblem(z)
    F, G = _FG(p, [[p.xu[0]]])
    assert F[0, 0] * 100 == pytest.approx(TABLE17[z], abs=1e-3)
    assert G[0, 1] == pytest.approx(0.0, abs=1e-12) and G[0, 0] < 0


def test_population_objectives_equal_the_quadrature():
    """More designs than a block (made 4 here, so that 11 designs take three blocks): the
    blocked evaluation equals the quadrature row by row."""
    z = 12
    p = CosinePumpProblem(z)
    p.BLOCK = 4
    beta = np.linspace(p.xl[0], p.xu[0], 11)
    F, G = _FG(p, beta[:, None])
    mean, _, of = flow_statistics_quadrature(z, beta)
    assert np.allclose(F[:, 0], of, rtol=1e-6, atol=0)
    ra = z / 2 + beta                         # within Eq 49 the tip radius is N/2 + beta
    assert np.allclose(F[:, 1], 4 * ra * (z / 2 + ra) / mean, rtol=1e-6, atol=0)
    assert np.all(G <= 1e-12)
    assert np.allclose(G[:, 0], 1.0727696 - beta, atol=1e-7)
    Fi, Gi = _FG(CosinePumpProblem(z), beta[9:10, None])
    assert np.array_equal(Fi[0], F[9]) and np.array_equal(Gi[0], G[9])


def test_constraint_margins_outside_the_bounds():
    z = 10
    p = CosinePumpProblem(z)
    assert p.constraint_names == ("eq57", "eq49")
    _, G = _FG(p, [[1.0], [1.3]])
    assert G[0, 0] > 0 and G[0, 1] < 0              # contact ratio below 1 (Eq 57)
    assert G[1, 0] < 0 and G[1, 1] > 0              # beyond the cusp (Eq 49)
    assert z / 2 + 1.3 - 4 * 1.3 ** 3 < 0           # the closed-form cusp condition agrees


def test_meaningless_beta_is_capped_and_finite():
    p = CosinePumpProblem(10)
    F, G = _FG(p, [[-1.0], [0.0], [np.nan]])
    assert np.all(F == OBJECTIVE_CAP)
    assert np.all(np.isfinite(G)) and np.all(G.max(axis=1) > 0)   # never feasible


def test_summary_columns():
    p = CosinePumpProblem(14)
    beta = np.array([[1.1], [p.xu[0]]])
    extra, G = p.summary(beta)
    assert np.allclose(extra["tip_radius"], 7 + beta[:, 0], rtol=1e-12)
    assert np.allclose(extra["equivalent_pressure_angle_deg"],
                       [math.degrees(math.atan(1 / (2 * b))) for b in beta[:, 0]], rtol=1e-12)
    assert np.all(extra["beta_min"] == p.xl[0]) and np.all(extra["beta_max"] == p.xu[0])
    assert np.array_equal(G, _FG(p, beta)[1])
    assert p.extra_columns(beta) == {}
