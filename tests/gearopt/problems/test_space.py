"""``gearopt.problems.space.DesignSpace``: bounds of Table 14 in degrees at the edge, radians
in the decision vector; the symmetric family (Table 16) ties the coast side to the drive side;
the cosine family's default bounds are Eqs 57 and 49.

Independent references: ``math.radians``/``numpy.degrees``, the Table 14 box, the Eq 57 root
1.0727696 (ERRATA E25) and the Eq 49 cusp condition ``N/2 + beta - 4 beta^3 = 0``, and the
explicit constraints of :func:`gearmodel.evaluate` (Eqs 291-297).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearmodel import evaluate
from gearopt.problems.space import TABLE14_BOUNDS, DesignSpace

USER7 = ("x", "ha", "hb", "alpha_d_deg", "alpha_c_deg", "rho_d", "rho_c")


def _uniform(space, n, seed=0):
    rng = np.random.default_rng(seed)
    return space.xl + rng.random((n, len(space.names))) * (space.xu - space.xl)


def test_asymmetric_bounds_are_table14_with_angles_in_radians():
    s = DesignSpace.create()
    assert s.names == USER7
    for k, name in enumerate(s.names):
        lo, hi = TABLE14_BOUNDS[name]
        scale = math.pi / 180 if name.endswith("_deg") else 1.0
        assert s.xl[k] == lo * scale and s.xu[k] == hi * scale
    assert s.xu[3] == math.radians(30.0) and s.xl[0] == -1.0 and s.xu[5] == 0.5


def test_symmetric_space_has_five_variables():
    s = DesignSpace.create("involute-symmetric")
    assert s.names == ("x", "ha", "hb", "alpha_d_deg", "rho_d") and s.symmetric
    assert s.user_names == USER7          # files keep all seven columns


def test_to_user_converts_radians_to_degrees_and_back():
    s = DesignSpace.create()
    X = _uniform(s, 500)
    u = s.to_user(X)
    assert tuple(u) == USER7
    for k, name in enumerate(USER7):
        if name.endswith("_deg"):
            assert np.array_equal(u[name], np.degrees(X[:, k]))
            # back to radians within one ulp of the angle
            assert np.allclose(np.radians(u[name]), X[:, k], rtol=2.3e-16, atol=0)
        else:
            assert np.array_equal(u[name], X[:, k])          # lengths are passed bit-exact
    ub = s.to_user(s.xu[None, :])
    assert ub["alpha_d_deg"][0] == pytest.approx(30.0, rel=1e-15)
    assert ub["x"][0] == 2.0 and ub["rho_c"][0] == 0.5


def test_symmetric_to_model_ties_coast_to_drive():
    s = DesignSpace.create("involute-symmetric")
    X = _uniform(s, 50, seed=1)
    M = s.to_model(X)
    assert M.shape == (50, 7)
    assert np.array_equal(M[:, [0, 1, 2, 3, 5]], X)
    assert np.array_equal(M[:, 4], X[:, 3]) and np.array_equal(M[:, 6], X[:, 4])
    u = s.to_user(X)
    assert np.array_equal(u["alpha_c_deg"], u["alpha_d_deg"])
    assert np.array_equal(u["rho_c"], u["rho_d"])


def test_bounds_override_keeps_unknown_keys_out():
    s = DesignSpace.create("involute-asymmetric", {"x": (-0.5, 0.5), "alpha_d_deg": (10, 20),
                                                   "beta": (1.1, 1.2)})
    assert s.xl[0] == -0.5 and s.xu[0] == 0.5
    assert s.xl[3] == math.radians(10) and s.xu[3] == math.radians(20)
    assert s.names == USER7                               # 'beta' is not an involute variable


def test_cosine_default_bounds_are_eq57_and_eq49():
    for z in (8, 10, 17):
        s = DesignSpace.create("cosine", None, z)
        assert s.names == ("beta",) and s.user_names == ("beta",)
        lo, hi = s.xl[0], s.xu[0]
        assert lo == pytest.approx(1.0727696, abs=1e-7)           # ERRATA E25
        assert z / 2 + hi - 4 * hi ** 3 == pytest.approx(0.0, abs=1e-12)   # Eq 49 with equality
    assert DesignSpace.create("cosine", None, 10).xu[0] == pytest.approx(1.15445, abs=1e-5)
    s = DesignSpace.create("cosine", {"beta": (1.1, 1.12)}, 10)
    assert (s.xl[0], s.xu[0]) == (1.1, 1.12)
    X = np.array([[1.1], [1.11]])
    assert np.array_equal(s.to_model(X), X) and np.array_equal(s.to_user(X)["beta"], X[:, 0])
    assert s.explicit_ok(10, X).tolist() == [True, True]


def test_explicit_ok_equals_the_explicit_margins_of_evaluate():
    for family in ("involute-asymmetric", "involute-symmetric"):
        s = DesignSpace.create(family)
        X = _uniform(s, 400, seed=2)
        ok = s.explicit_ok(13, X)
        e = evaluate(13, s.to_model(X))
        explicit = [k for k, n in enumerate(e.constraint_names) if n in
                    tuple(f"eq{j}" for j in range(291, 298))]
        assert len(explicit) == 7
        assert np.array_equal(ok, np.all(e.G[:, explicit] <= 0.0, axis=1))
        assert 0 < ok.sum() < len(ok)                    # the sample has both kinds
