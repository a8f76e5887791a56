"""``gearopt.storage.records``: the evaluation-log table of a batch of designs (columns,
dtypes, user units, the constraint violation ``cv`` = sum of positive margins) and the
bit-exact decision vectors it keeps."""

from __future__ import annotations

import math

import numpy as np
import pyarrow as pa
import pytest

from gearmodel import ConstraintSettings
from gearopt.problems.space import DesignSpace
from gearopt.storage.records import decision_matrix, evaluation_records

NAMES = ConstraintSettings().names()


def _batch(space, n=4, seed=0):
    rng = np.random.default_rng(seed)
    X = space.xl + rng.random((n, len(space.names))) * (space.xu - space.xl)
    F = rng.random((n, 2)) + 0.1
    G = np.full((n, len(NAMES)), -0.5)
    G[1, 0], G[1, 3] = 0.25, 1.5             # two violations: cv 1.75
    G[2, -1] = 1e-3                           # one small violation
    G[3, :] = 0.0                             # on every bound: feasible, cv 0
    return X, F, G


def test_columns_dtypes_and_units():
    s = DesignSpace.create()
    X, F, G = _batch(s)
    t = evaluation_records(s, NAMES, 14, 0.1, "nsga2", 3, 17, X, F, G,
                           extra={"of1_nominal": F[:, 0] * 0.9})
    head = ["teeth", "tip_width_min", "stage", "island", "generation", *s.user_names,
            "of1", "of2", "cv", "feasible", "of1_nominal", *NAMES,
            *(f"_d{k}" for k in range(7))]
    assert t.column_names == head
    types = dict(zip(t.column_names, t.schema.types))
    assert types["teeth"] == pa.int16() and types["island"] == pa.int16()
    assert types["generation"] == pa.int32() and types["stage"] == pa.string()
    assert types["feasible"] == pa.bool_() and types["cv"] == pa.float64()
    assert all(types[n] == pa.float32() for n in NAMES)
    assert all(types[f"_d{k}"] == pa.float64() for k in range(7))
    assert t.column("teeth").to_pylist() == [14] * 4
    assert t.column("stage").to_pylist() == ["nsga2"] * 4
    assert t.column("generation").to_pylist() == [17] * 4
    assert np.allclose(t.column("alpha_d_deg").to_numpy(), X[:, 3] * 180 / math.pi,
                       rtol=1e-15, atol=0)
    assert np.array_equal(t.column("of2").to_numpy(), F[:, 1])
    assert np.array_equal(t.column(NAMES[3]).to_numpy(), G[:, 3].astype(np.float32))


def test_cv_is_the_sum_of_positive_margins():
    s = DesignSpace.create()
    X, F, G = _batch(s)
    t = evaluation_records(s, NAMES, 12, 0.0, "sobol", 0, 0, X, F, G)
    assert t.column("cv").to_pylist() == pytest.approx([0.0, 1.75, 1e-3, 0.0], abs=1e-15)
    assert t.column("feasible").to_pylist() == [True, False, False, True]


def test_decision_vectors_round_trip_bit_exact_and_generation_per_row():
    s = DesignSpace.create("involute-symmetric")
    X, F, G = _batch(s, n=5, seed=1)
    gens = np.array([0, 0, 1, 1, 2])
    t = evaluation_records(s, NAMES, 13, 0.0, "nsga2", 1, gens, X, F, G)
    assert np.array_equal(decision_matrix(t, s), X)
    assert t.column("generation").to_pylist() == gens.tolist()
    # the symmetric family logs all seven user columns, the coast side tied to the drive
    assert np.array_equal(t.column("alpha_c_deg").to_numpy(), t.column("alpha_d_deg").to_numpy())
    assert [c for c in t.column_names if c.startswith("_d")] == [f"_d{k}" for k in range(5)]


def test_empty_batch_has_the_same_schema():
    s = DesignSpace.create()
    X, F, G = _batch(s)
    full = evaluation_records(s, NAMES, 12, 0.0, "sobol", 0, 0, X, F, G)
    empty = evaluation_records(s, NAMES, 12, 0.0, "sobol", 0, 0, X[:0], F[:0], G[:0])
    assert empty.num_rows == 0
    assert empty.column_names == full.column_names
    assert empty.schema.types == full.schema.types
    assert pa.concat_tables([full, empty]).num_rows == 4


def test_cosine_records_hold_beta():
    s = DesignSpace.create("cosine", None, 10)
    X = np.array([[1.08], [1.1]])
    F, G = np.ones((2, 2)), np.array([[-0.01, -0.05], [0.2, -0.1]])
    t = evaluation_records(s, ("eq57", "eq49"), 10, 0.0, "sobol", 0, 0, X, F, G)
    assert t.column("beta").to_pylist() == [1.08, 1.1]
    assert t.column("cv").to_pylist() == pytest.approx([0.0, 0.2])
    assert np.array_equal(decision_matrix(t, s), X)
