"""One groove candidate, simulated (Section 8.3): the layout of a decision vector, its
openings on the prebuilt geometry table (Eq 191, the only thing the grooves change), the
geometric checks that need no simulation, and the simulator at every operating point.

:func:`evaluate_candidate` runs in a worker (loky or Dask) and writes its record atomically to
the run folder's cache before it returns, so a killed campaign keeps every finished simulation
and a resumed one finds it. It never raises for an unbuildable layout or a failed simulation:
the record says ``status: infeasible`` or ``failed`` with the reason.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gearmodel.data.validation import json_ready
from gearmodel.grooves.openings import backflow_openings, lateral_openings
from gearmodel.grooves.space import short_circuit_area
from gearmodel.simulation.inputs import Conditions, Physics, Pump
from gearmodel.simulation.solver import simulate
from gearopt.services.simulate import run_errors, run_loads
from gearopt.storage.atomic import write_text

#: summary keys kept per operating point in every record
RECORD_KEYS = ("volumetric_efficiency", "mean_outlet_flow_lpm", "flow_ripple_p2p_lpm",
               "flow_ripple_rms_lpm", "pressure_ripple_p2p_bar", "mean_delivery_pressure_bar",
               "max_chamber_pressure_bar", "min_chamber_pressure_bar",
               "max_gas_volume_fraction", "mass_balance_error", "revolutions", "periodic")


#: groove variables that are angles [rad] (degrees in the outputs)
ANGLES = ("backflow_lead", "notch_length")


@dataclass
class GrooveContext:
    """What every candidate of a campaign shares (pickled to each task once per task).

    ``points`` are the prepared simulations per operating point (search options), ``table``
    the search grid's geometry table, ``check_table`` the full-resolution one the short
    circuit is measured on, ``warm`` the baseline's periodic states per point (or ``None``),
    ``short_circuit_limit`` the campaign's bound on ``short_circuit_mm2`` [mm^2].
    """

    space: object
    points: list
    table: object
    check_table: object
    warm: list | None = None
    module_mm: float = 1.0
    short_circuit_limit: float = 1e-3


def candidate_key(x):
    """Cache key of a decision vector: its exact bits (a repeated vector is never re-run)."""
    return hashlib.sha256(np.ascontiguousarray(x, dtype=float).tobytes()).hexdigest()[:20]


def user_variables(space, x, module_mm):
    """``{name_mm | name_deg: value}`` of a decision vector (the campaign file's units)."""
    out = {}
    for name, v in space.as_dict(x).items():
        if name in ANGLES:
            out[f"{name}_deg"] = float(np.degrees(v))
        else:
            out[f"{name}_mm"] = float(v * module_mm)
    return out


def openings_of(table, layout):
    """Groove openings [m^2] of a layout on a table (``HG1 LG1 HG2 LG2`` and, with backflow
    grooves, ``HS1 HS2``)."""
    out = lateral_openings(table, layout).as_dict(table.module)
    if not (layout.backflow_top.is_empty and layout.backflow_bottom.is_empty):
        hs = backflow_openings(table, layout)
        out.update({k: hs[k] * table.module ** 2 for k in ("HS1", "HS2")})
    return out


def short_circuit_mm2(table, layout):
    """Largest simultaneous opening of a tooth space to both grooves [mm^2], over both gears
    (:func:`gearmodel.grooves.space.short_circuit_area`) on ``table``'s grid."""
    o = openings_of(table, layout)
    return 1e6 * max(short_circuit_area(o["HG1"], o["LG1"]),
                     short_circuit_area(o["HG2"], o["LG2"]))


def geometry_checks(ctx, layout, x):
    """``(margins, short_circuit_mm2)``: the bushing margins [mm] and the short circuit."""
    margins = {k: v * ctx.module_mm for k, v in ctx.space.margins(x).items()}
    return margins, short_circuit_mm2(ctx.check_table, layout)


def simulate_point(prep, table, openings, initial_state=None):
    """Metrics and the final state of one simulation with the given openings."""
    res = simulate(Pump(table, grooves=openings, vl_area=prep.vl_area),
                   Conditions(prep.operating_point, circuit=prep.circuit, fluid=prep.fluid,
                              ports=prep.ports),
                   Physics(leakage=prep.leakage), prep.options, initial_state=initial_state)
    m = dict(res.metrics)
    torque = None

    loads = run_loads(prep, table, res)
    if loads is not None:
        torque = float(np.mean(loads.shaft_torque))
    m["shaft_torque_Nm"] = torque
    return m, res


def point_record(metrics):
    return {k: metrics.get(k) for k in RECORD_KEYS + ("shaft_torque_Nm",)}


def evaluate_candidate(ctx, x, path, stage, generation):
    """Simulate one candidate at every operating point and write its record to ``path``."""
    t0 = time.perf_counter()
    x = np.asarray(x, dtype=float)
    rec = {"key": candidate_key(x), "x": x.tolist(), "stage": stage, "generation": generation,
           **user_variables(ctx.space, x, ctx.module_mm), "status": "ok", "reason": "",
           "points": []}
    try:
        layout = ctx.space.layout(x)
        margins, sc = geometry_checks(ctx, layout, x)
        rec.update(margins)
        rec["short_circuit_mm2"] = sc
        bad = [k for k, v in margins.items() if v > 0.0]
        if bad:
            rec.update(status="infeasible",
                       reason=f"{bad[0]}: the groove reaches {margins[bad[0]]:.3g} mm beyond "
                              "the bushing window (shaft bore land)")
        else:
            openings = openings_of(ctx.table, layout)
            for i, prep in enumerate(ctx.points):
                init = ctx.warm[i] if ctx.warm else None
                m, _ = simulate_point(prep, ctx.table, openings, init)
                rec["points"].append(point_record(m))
    except run_errors() as exc:
        rec.update(status="failed", reason=str(exc).splitlines()[0] or type(exc).__name__)
        rec["points"] = []
    rec["seconds"] = time.perf_counter() - t0
    write_text(path, json.dumps(json_ready(rec)))
    return rec


def search_options(prep, search):
    """``prep`` with the search's revolution limits and periodicity tolerance (a
    warm-started candidate is periodic after fewer revolutions than a cold run)."""
    out = dataclasses.replace(prep)
    out.options = dataclasses.replace(prep.options, min_revolutions=search.min_revolutions,
                                      max_revolutions=max(search.max_revolutions,
                                                          search.min_revolutions),
                                      periodic_tol=search.periodic_tol)
    return out


def read_record(path):
    try:
        return json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
