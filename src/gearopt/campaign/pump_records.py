"""The judgement records of a pump campaign (:func:`gearopt.services.pump.judge_design`) as
pymoo's objective and constraint vectors and as tables (``rerank.csv``, ``search.csv``,
``evaluations.csv``)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from gearopt.inputs.pump import OBJECTIVES
from gearopt.services.pump import MARGINS, UNJUDGED
from gearopt.storage.atomic import atomic_path

__all__ = ["RECORD_COLUMNS", "UNSIMULATED", "feasible", "margin_vector", "objective_matrix",
           "objective_vector", "record_table", "write_csv"]

#: objective value of a design the simulator did not judge (NSGA-II ranks it by its margins)
UNSIMULATED = 1.0e9
#: the columns of a record table before the per-point ones
RECORD_COLUMNS = ("key", "stage", "generation", "kinematic_pick", "status", "reason", "teeth",
                  "x", "ha", "hb", "alpha_d_deg", "alpha_c_deg", "rho_d", "rho_c", "of1", "of2",
                  "tip_width", "contact_ratio", "module_mm", "width_mm", "outer_diameter_mm",
                  "tip_land_mm", *OBJECTIVES, "feasible", "seconds")


def feasible(rec):
    """A judged design that meets every limit."""
    return rec["status"] == "ok" and all(v <= 0.0 for v in rec["margins"].values())


def objective_vector(rec):
    """The four objectives of a record (minimised; :data:`UNSIMULATED` if not simulated)."""
    if rec["status"] != "ok":
        return np.full(len(OBJECTIVES), UNSIMULATED)
    return np.array([rec[k] for k in OBJECTIVES], dtype=float)


def margin_vector(rec):
    return np.array([rec["margins"].get(k, UNJUDGED) for k in MARGINS], dtype=float)


def record_table(records, extra=None):
    """One row per record: the design in user units, the kinematic numbers, the sizing, the
    objectives, the margins (``margin_*``) and the duty points' metrics (``KEY@i``)."""
    rows = []
    for j, r in enumerate(records):
        row = {k: r.get(k) for k in RECORD_COLUMNS}
        row["alpha_d_deg"], row["alpha_c_deg"] = (float(np.degrees(r.get("alpha_d", np.nan))),
                                                  float(np.degrees(r.get("alpha_c", np.nan))))
        row["feasible"] = feasible(r)
        row.update(**(extra[j] if extra else {}))
        row.update({f"margin_{k}": v for k, v in r["margins"].items()})
        for i, p in enumerate(r.get("points") or []):
            row.update({f"{k}@{i}": v for k, v in p.items()})
        rows.append(row)
    return pd.DataFrame(rows)


def write_csv(frame, path):
    with atomic_path(path) as tmp:
        frame.to_csv(tmp, index=False)


def objective_matrix(records):
    """(n, 4) objectives of simulated records."""
    return np.array([[r[k] for k in OBJECTIVES] for r in records], dtype=float)
