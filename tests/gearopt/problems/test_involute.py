"""``gearopt.problems.involute.InvolutePumpProblem``: a whole population per call, the same F
and G as :func:`gearmodel.evaluate`, printed objective values, the robust OF1.

Independent references: the closed forms of Eqs 303/306 with ERRATA E11/E12
(``OF1 = (pi K)^2 / (4 r_a^2 - 4 r'_p^2 - (pi K)^2/3)``, ``OF2 = 4 r_a (r'_p + r_a) / Q``,
``Q = r_a^2 - r'_p^2 - (pi K)^2/12``); Table 18 (Gear 1: 24.8204 cc/rev, contact ratio 1.3276,
tip width 0.9280 mm); Tables 15 and 16 (OF1, OF2 to 1e-4 relative, ERRATA E15); Gear 2's
single-flank non-uniformity at 35 mm from Eq 102, 0.1186 (ERRATA E17).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearmodel import ConstraintSettings, evaluate
from gearmodel.data.design_files import load_design
from gearopt.problems.involute import InvolutePumpProblem
from gearopt.problems.space import DesignSpace

DEG = math.pi / 180
#: Gear 1 (Table 18) in the symmetric decision vector: x, ha, hb, alpha, rho (module units)
GEAR1 = np.array([[0.0, 3.0 / 2.5, 3.15 / 2.5, 20 * DEG, 0.4 / 2.5]])

#: Table 15 (asymmetric, TW = 0): z, x, ha, hb, alpha_d, alpha_c [deg], rho_d, rho_c, OF1 [%], OF2
TABLE15 = [
    (12, -0.2117, 1.3617, 1.5147, 26.115, 22.411, 0.0798, 0.0699, 2.8838, 20.8013),
    (14, -0.0998, 1.5040, 1.6180, 20.933, 17.992, 0.3262, 0.2770, 2.3894, 22.4247),
    (17, -0.2371, 1.5641, 1.7346, 21.861, 19.625, 0.0963, 0.2712, 1.8801, 24.7453),
    (19, -0.1440, 1.6711, 1.8016, 18.699, 16.708, 0.2318, 0.3259, 1.6393, 26.3182),
]
#: Table 16 (symmetric, TW = 0): z, x, ha, hb, alpha [deg], rho, OF1 [%], OF2 (E14 readings)
TABLE16 = [
    (12, -0.2274, 1.3276, 1.4629, 25.527, 0.1376, 2.9156, 21.1764),
    (14, -0.313, 1.3907, 1.5445, 25.182, 0.0845, 2.4029, 22.6153),
    (18, -0.32528, 1.5469, 1.7212, 22.340, 0.0871, 1.7584, 25.6668),
]


def _population(problem, n, seed=0):
    rng = np.random.default_rng(seed)
    return problem.xl + rng.random((n, problem.n_var)) * (problem.xu - problem.xl)


def _FG(problem, X):
    return problem.evaluate(X, return_values_of=["F", "G"])


@pytest.mark.parametrize("family", ["involute-asymmetric", "involute-symmetric"])
def test_population_equals_gearmodel_evaluate_in_one_call(family, monkeypatch):
    p = InvolutePumpProblem(13, DesignSpace.create(family))
    X = _population(p, 200)
    calls = []
    original = p.evaluate_model
    monkeypatch.setattr(p, "evaluate_model", lambda X: calls.append(len(X)) or original(X))
    F, G = _FG(p, X)
    assert calls == [200]                               # the whole population in one call
    ref = evaluate(13, p.space.to_model(X))
    assert np.array_equal(F, ref.F) and np.array_equal(G, ref.G)
    assert F.shape == (200, 2) and G.shape == (200, len(p.constraint_names))
    # each row alone gives the same numbers: nothing couples the designs of a population
    for i in (0, 57, 199):
        Fi, Gi = _FG(p, X[i:i + 1])
        assert np.array_equal(Fi[0], F[i]) and np.array_equal(Gi[0], G[i])


def test_gear1_objectives_are_the_closed_forms_and_table18():
    p = InvolutePumpProblem(14, DesignSpace.create("involute-symmetric"))
    assert np.all(GEAR1 >= p.xl) and np.all(GEAR1 <= p.xu)
    F, G = _FG(p, GEAR1)
    ra, rp = 7.0 + 1.2, 7.0                      # x = 0, symmetric: r'_p = z/2
    pk = math.pi * math.cos(20 * DEG) / 2        # pi K, K = cos^2 a / (2 cos a)
    q = ra ** 2 - rp ** 2 - pk ** 2 / 12
    assert F[0, 0] == pytest.approx(pk ** 2 / (4 * ra ** 2 - 4 * rp ** 2 - pk ** 2 / 3), rel=1e-12)
    assert F[0, 1] == pytest.approx(4 * ra * (rp + ra) / q, rel=1e-12)
    # the displacement behind OF2: V = 2 pi Q m^2 b with m = 2.5 mm, b = 35 mm
    v_cc = 2 * math.pi * (4 * ra * (rp + ra) / F[0, 1]) * 2.5e-3 ** 2 * 35e-3 * 1e6
    assert v_cc == pytest.approx(24.8204, abs=5e-5)
    assert np.all(G <= 0.0)                           # a feasible design
    extra, G2 = p.summary(GEAR1)
    assert extra["contact_ratio"][0] == pytest.approx(1.3276, abs=5e-4)
    assert extra["tip_width"][0] * 2.5 == pytest.approx(0.9280, abs=5e-5)
    assert extra["pitch_radius_dual_flank"][0] == pytest.approx(7.0, abs=1e-12)
    assert np.array_equal(G2, G)


@pytest.mark.parametrize("row", TABLE15, ids=[f"z{r[0]}" for r in TABLE15])
def test_table15_objectives(row):
    z, x, ha, hb, ad, ac, rd, rc, of1, of2 = row
    F, _ = _FG(InvolutePumpProblem(z), np.array([[x, ha, hb, ad * DEG, ac * DEG, rd, rc]]))
    assert F[0, 0] * 100 == pytest.approx(of1, rel=1e-4)
    assert F[0, 1] == pytest.approx(of2, rel=1e-4)


@pytest.mark.parametrize("row", TABLE16, ids=[f"z{r[0]}" for r in TABLE16])
def test_table16_objectives(row):
    z, x, ha, hb, a, rho, of1, of2 = row
    p = InvolutePumpProblem(z, DesignSpace.create("involute-symmetric"))
    F, _ = _FG(p, np.array([[x, ha, hb, a * DEG, rho]]))
    assert F[0, 0] * 100 == pytest.approx(of1, rel=1e-4)
    assert F[0, 1] == pytest.approx(of2, rel=1e-4)


def test_settings_shift_the_tip_width_margin_and_drop_bc():
    X = _population(InvolutePumpProblem(15), 30, seed=3)
    base = InvolutePumpProblem(15)
    tw = InvolutePumpProblem(15, settings=ConstraintSettings(tip_width_min=0.1))
    nobc = InvolutePumpProblem(15, settings=ConstraintSettings(backlash_check=False))
    assert nobc.n_ieq_constr == base.n_ieq_constr - 1 and "bc" not in nobc.constraint_names
    _, G0 = _FG(base, X)
    _, G1 = _FG(tw, X)
    k = base.constraint_names.index("eq298")
    e = evaluate(15, X)
    ok = e.finite
    assert np.allclose(G1[ok, k] - G0[ok, k], 0.1, atol=1e-12)   # Eq 298: TW - w_tip
    others = [j for j in range(G0.shape[1]) if j != k]
    assert np.array_equal(G1[:, others], G0[:, others])
    _, G2 = _FG(nobc, X)
    assert np.array_equal(G2, G0[:, :-1])


def test_robust_of1_without_tolerance_is_the_nominal():
    g2 = load_design("gear2")
    X = np.array([[g2.profile_shift, g2.addendum, g2.dedendum, g2.alpha_d, g2.rho_d]])
    space = DesignSpace.create("involute-symmetric")
    nominal = _FG(InvolutePumpProblem(14, space), X)[0]
    p = InvolutePumpProblem(14, space, robust=(0.0, g2.module, 5))
    assert np.array_equal(_FG(p, X)[0], nominal)
    extra = p.extra_columns(X)
    assert extra["of1_nominal"][0] == nominal[0, 0] and not extra["mode_change"][0]
    assert InvolutePumpProblem(14, space).extra_columns(X) == {}


def test_robust_of1_of_gear2_reaches_its_single_flank_value_at_35_mm():
    """Gear 2 runs single flank at 35 mm, above its dual-flank centre distance; the band up
    to 35 mm contains that point, where Eq 102 gives 0.1186 (ERRATA E17)."""
    g2 = load_design("gear2")
    X = np.array([[g2.profile_shift, g2.addendum, g2.dedendum, g2.alpha_d, g2.rho_d]])
    m = g2.metrics()
    tol = 0.035 - m["center_distance_dual_flank"]
    assert tol > 0
    p = InvolutePumpProblem(14, DesignSpace.create("involute-symmetric"),
                            robust=(tol, g2.module, 5))
    F, _ = _FG(p, X)
    assert F[0, 0] == pytest.approx(0.1186, abs=5e-5)
    assert F[0, 0] == pytest.approx(m["non_uniformity_operating"], rel=1e-9)
    extra = p.extra_columns(X)
    assert extra["of1_nominal"][0] == pytest.approx(m["of1"], rel=1e-12)
    assert extra["of1_nominal"][0] < F[0, 0]
    assert extra["mode_change"][0]
    assert F[0, 1] == _FG(InvolutePumpProblem(14, p.space), X)[0][0, 1]   # OF2 is unchanged
