"""Simulated checks of the picks of a kinematic campaign: ``gearopt verify``.

The selected designs of a run folder (or its global Pareto front) are sized to a common
displacement (or a given module and width), placed at their dual-flank centre distance with the
Section 4.4 grooves made for each (by default ``section4.4-overlap``: maximum delivery with
Section 4.4.1's 1 deg porting overlap, the practical layout of a built pump; the exact eta = 0
placement leaves every space sealed at the switch, which a real plate avoids), and simulated at one or more operating points. One task per
design (its chamber table is built once for all its operating points), in local processes or on
a Dask cluster; a design the simulator cannot run is a row with its reason. ``verified.csv``
gets one row per design and operating point; the run's ``report.html`` is rebuilt with a section
that ranks the kinematic picks by their simulated behaviour.

Beside each design: ``pick_row`` (its data row in ``selected.csv`` or ``pareto.csv``, from 0),
``case_id`` (its problem's folder under ``cases/``, ``z{z}-tw{TW*1e4}``), ``tip_width`` (the
tip-land width w_tip/m in module units, as the kinematic evaluation reports it in
``selected.csv``; evaluated when the file has none, as ``pareto.csv``), ``tip_width_mm`` (after
sizing) and ``tip_width_min`` (the problem's tip-width bound TW: the row's own column, written by
the runner for every problem of a sweep, else the single value of the campaign's
``constraints.tip_width_min``).
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np
import pandas as pd

from gearmodel import GearPair, evaluate
from gearmodel.data.validation import read_yaml
from gearopt.errors import InputError
from gearopt.inputs.design import pair_mapping
from gearopt.inputs.simulation import validate
from gearopt.reports.campaign import build_report
from gearopt.services.opmap import KEYS, MECHANICS
from gearopt.services.simulate import (
    build_table,
    run_errors,
    simulate_prepared,
    variant,
)
from gearopt.inputs.simulation_si import first_line
from gearopt.storage.atomic import atomic_path, check_writable
from gearopt.storage.execution import check_n_jobs, executor
from gearopt.storage.store import case_id

#: the columns of verified.csv after the design and operating point
VERIFIED_KEYS = ("volumetric_efficiency", "flow_ripple_p2p_lpm", "flow_ripple_rms_lpm",
                 "pressure_ripple_p2p_bar", "max_chamber_pressure_bar",
                 "min_chamber_pressure_bar", "max_gas_volume_fraction")
#: the columns of verified.csv that place each design against the tip-width bound
TIP_WIDTH_KEYS = ("pick_row", "case_id", "tip_width", "tip_width_mm", "tip_width_min")


#: the columns a pick needs in ``selected.csv`` or ``pareto.csv`` (``alpha_c_deg`` and ``rho_c``
#: default to the drive side's)
PICK_COLUMNS = ("teeth", "x", "ha", "hb", "alpha_d_deg", "rho_d")


def load_picks(run_dir, front=False):
    """``(family, designs)``: the selected designs (``selected.csv``) or the global front
    (``pareto.csv`` rows with ``front == global``) of a kinematic run, user variables."""
    run_dir = Path(run_dir).absolute()
    camp = run_dir / "campaign.yaml"
    if not camp.is_file():
        raise InputError(f"verify: {run_dir}: no campaign.yaml (not a gearopt run folder)")
    family = str(read_yaml(camp, "campaign").get("family", "involute-asymmetric"))
    if not family.startswith("involute"):
        raise InputError(f"verify: {run_dir}: family '{family}': the simulator runs involute "
                         "pumps (involute-asymmetric, involute-symmetric)")
    name = "pareto.csv" if front else "selected.csv"
    path = run_dir / name
    if not path.is_file():
        raise InputError(f"verify: {run_dir}: no {name}")
    try:
        df = pd.read_csv(path)
    except (ValueError, pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
        raise InputError(f"verify: {path}: not a readable CSV ({first_line(exc)})") from None
    need = PICK_COLUMNS + (("front",) if front else ())
    missing = [c for c in need if c not in df.columns]
    if missing:
        raise InputError(f"verify: {path}: missing column{'s' if len(missing) > 1 else ''} "
                         f"{', '.join(missing)} (needed: {', '.join(need)})")
    df["pick_row"] = range(len(df))
    if front:
        df = df[df["front"].astype(str) == "global"]
    df = df.dropna(subset=["x"]).reset_index(drop=True)
    if df.empty:
        raise InputError(f"verify: {run_dir}: {name} holds no design")
    return family, df


def campaign_tip_widths(run_dir):
    """The tip-width bounds of a run's ``campaign.yaml`` (``constraints.tip_width_min``, one
    value or the list of a sweep; the schema's default 0 when not given)."""
    data = read_yaml(Path(run_dir) / "campaign.yaml", "campaign")
    cons = data.get("constraints") or {}
    tw = cons.get("tip_width_min", 0.0) if isinstance(cons, dict) else 0.0
    vals = tw if isinstance(tw, (list, tuple)) else [tw]
    try:
        return [float(v) for v in vals]
    except (TypeError, ValueError):
        return []


def _finite(v):
    try:
        v = float(v)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def tip_width_columns(row, pair, bounds=()):
    """``pick_row``, ``case_id``, ``tip_width`` [module units], ``tip_width_mm`` and
    ``tip_width_min`` of a pick ``row`` sized to ``pair``; ``bounds`` the campaign's tip-width
    bounds (used when the row has no ``tip_width_min`` and the campaign has one value)."""
    tw = _finite(row.get("tip_width"))
    if tw is None:                      # pareto.csv: the kinematic evaluation of the design
        tw = float(evaluate(pair.teeth, pair.variables()[None, :]).tip_width[0])
    bound = _finite(row.get("tip_width_min"))
    if bound is None and len(bounds) == 1:
        bound = float(bounds[0])
    pick = _finite(row.get("pick_row"))
    return {"pick_row": -1 if pick is None else int(pick),
            "case_id": "" if bound is None else case_id(pair.teeth, bound),
            "tip_width": tw, "tip_width_mm": tw * pair.module * 1e3,
            "tip_width_min": math.nan if bound is None else bound}


def size_pair(row, displacement_cc=20.0, width_modules=10.0, module_mm=None, width_mm=None):
    """The :class:`gearmodel.GearPair` of a pick: module and width given, or the module that
    gives ``displacement_cc`` with the face width ``width_modules`` modules (Eq 125's mean
    flow, ``V = 2 pi q m^2 b``). Dual-flank centre distance."""
    ad = math.radians(float(row["alpha_d_deg"]))
    ac = math.radians(float(row.get("alpha_c_deg", row["alpha_d_deg"])))
    rd = float(row["rho_d"])
    rc = float(row.get("rho_c", rd)) if not pd.isna(row.get("rho_c", rd)) else rd
    z = int(row["teeth"])
    x, ha, hb = float(row["x"]), float(row["ha"]), float(row["hb"])
    if module_mm is None:
        ev = evaluate(z, np.array([[x, ha, hb, ad, ac, rd, rc]]))
        q = float(ev.mean_flow[0])
        m = (displacement_cc * 1e-6 / (2.0 * math.pi * q * width_modules)) ** (1.0 / 3.0)
        b = width_modules * m
    else:
        m = module_mm * 1e-3
        b = (width_mm if width_mm is not None else width_modules * module_mm) * 1e-3
    return GearPair(z, x, ha, hb, ad, ac, rd, rc, module=m, width=b,
                    name=f"z{z}-x{x:+.4f}")


def _verify_design(data, ops, where):
    """All operating points of one design on one chamber table: rows (never raises)."""
    rows = []
    table, table_error = None, None
    for speed, dp, circuit in ops:
        t0 = time.perf_counter()
        rec = {"speed_rpm": speed, "delta_p_bar": dp, "circuit": circuit}
        try:
            prep = variant(data, where, None, circuit=circuit,
                           operating_point={"speed_rpm": speed, "delta_p_bar": dp})
            if table_error is not None:
                raise table_error
            if table is None:
                try:
                    table = build_table(prep)
                except run_errors() as exc:       # the chamber model cannot build the pair
                    table_error = InputError(f"chamber model: {str(exc).splitlines()[0]}")
                    raise table_error from None
            res, _, _, _, _ = simulate_prepared(prep, table)
            m = res.metrics
            mech = m.get("mechanics") or {}
            rec.update({"status": "ok", "reason": ""}, **{k: m.get(k) for k in KEYS},
                       **{k: mech.get(k) for k in MECHANICS})
        except run_errors() as exc:
            rec.update({"status": "failed", "reason": str(exc).splitlines()[0]})
        rec["seconds"] = time.perf_counter() - t0
        rows.append(rec)
    return rows


def design_steps(steps, teeth):
    """The angular steps of a design of ``teeth`` for ``--steps``: rounded up to a multiple
    of 2N, at least three of them."""
    per = 2 * int(teeth)
    return per * max(math.ceil(int(steps) / per), 3)


def verify_run(run_dir, ops, front=False, sizing=None, steps=None, max_revolutions=None,
               n_jobs=2, execution=None, out=None, progress=None, grooves="section4.4-overlap"):
    """Simulate the picks of ``run_dir`` at the operating points ``ops`` (speed rpm, bar,
    circuit); writes ``out`` (default ``run_dir/verified.csv``, never overwritten) and
    rebuilds ``run_dir/report.html``. ``grooves``: the layout made for each design
    (``section4.4-overlap``, ``section4.4`` or ``none``), recorded in the ``grooves`` column.
    Returns the frame."""
    run_dir = Path(run_dir).absolute()
    check_n_jobs(n_jobs, "verify: --n-jobs: ")
    out = Path(out) if out is not None else run_dir / "verified.csv"
    if out.exists():
        raise InputError(f"verify: {out} exists (earlier results are never overwritten); give "
                         "--out NEW.csv")
    check_writable(out, "verify: --out")
    family, picks = load_picks(run_dir, front)
    bounds = campaign_tip_widths(run_dir)
    sizing = dict(sizing or {})
    tasks, heads = [], []
    for _, row in picks.iterrows():
        head = {"teeth": int(row["teeth"])}
        head.update({k: row[k] for k in picks.columns
                     if k in ("x", "ha", "hb", "alpha_d_deg", "alpha_c_deg", "rho_d", "rho_c",
                              "of1", "of2")})
        try:
            pair = size_pair(row, **sizing)
            data = {"design": pair_mapping(pair), "grooves": grooves}
            if steps is not None:               # a multiple of 2N for every tooth count
                data["geometry"] = {"steps": design_steps(steps, pair.teeth)}
            if max_revolutions is not None:
                k = int(max_revolutions)
                data["solver"] = {"max_revolutions": k, "min_revolutions": min(k, 3)}
            validate(data, "verify")
        except (ValueError, InputError) as exc:
            raise InputError(f"verify: design z = {head['teeth']}: {str(exc).splitlines()[0]}"
                             ) from None
        head.update(module_mm=pair.module * 1e3, width_mm=pair.width * 1e3, grooves=grooves,
                    **tip_width_columns(row, pair, bounds))
        heads.append(head)
        tasks.append((data, list(ops), f"verify z={head['teeth']}"))
    rows = []
    start = time.perf_counter()
    with executor(execution, n_jobs) as map_tasks:
        for k, res in enumerate(map_tasks(_verify_design, tasks)):
            rows += [{**heads[k], **r} for r in res]
            if progress is not None:
                el = time.perf_counter() - start
                progress(k + 1, len(tasks), res, el / (k + 1) * (len(tasks) - k - 1))
    frame = pd.DataFrame(rows)
    with atomic_path(out) as tmp:
        frame.to_csv(tmp, index=False)
    try:
        build_report(run_dir)
    except (OSError, ValueError) as exc:            # the CSV is kept either way
        raise InputError(f"verify: {out} written; the report could not be rebuilt: {exc}"
                         ) from None
    return frame
