"""Rows of the evaluation log: one per evaluated design, as a pyarrow table."""

from __future__ import annotations

import numpy as np
import pyarrow as pa

STAGES = ("sobol", "nsga2")


def evaluation_records(space, names, teeth, tip_width_min, stage, island, generation, X, F, G,
                       extra=None):
    """The evaluation-log table of designs ``X`` (decision vectors) with ``F`` and ``G``.

    Variables in user units (degrees for angles), constraint margins as float32 columns
    named by equation; ``extra`` columns (e.g. ``of1_nominal`` of a robust problem) after the
    objectives.
    """
    n = len(X)
    cols = {
        "teeth": np.full(n, teeth, dtype=np.int16),
        "tip_width_min": np.full(n, float(tip_width_min)),
        "stage": pa.array([stage] * n, type=pa.string()),
        "island": np.full(n, island, dtype=np.int16),
        "generation": np.broadcast_to(np.asarray(generation, dtype=np.int32), (n,)).copy(),
    }
    cols.update({k: np.asarray(v, dtype=float) for k, v in space.to_user(X).items()} if n else
                {k: np.empty(0) for k in space.user_names})
    cv = np.maximum(G, 0.0).sum(axis=1) if n else np.empty(0)
    cols.update(of1=F[:, 0] if n else np.empty(0), of2=F[:, 1] if n else np.empty(0), cv=cv,
                feasible=(cv <= 0.0) if n else np.empty(0, dtype=bool))
    for k, v in (extra or {}).items():
        cols[k] = np.asarray(v)
    for k, name in enumerate(names):
        cols[name] = G[:, k].astype(np.float32) if n else np.empty(0, dtype=np.float32)
    # the decision vector itself, bit-exact, for the front and for resume checks
    for k in range(len(space.names)):
        cols[f"_d{k}"] = X[:, k] if n else np.empty(0)
    return pa.table(cols)


def decision_matrix(table, space):
    """Decision vectors of an evaluation-log table."""
    return np.column_stack([table.column(f"_d{k}").to_numpy() for k in range(len(space.names))])
