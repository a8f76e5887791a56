"""Batch evaluation of designs from a CSV file, vectorized end to end (pyarrow CSV I/O)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.csv as pacsv

from gearmodel import ConstraintSettings, evaluate_pairs
from gearmodel.data.design_files import DESIGN_KEYS, FAMILIES
from gearopt.storage.atomic import atomic_path, check_writable
from gearopt.errors import InputError
from gearopt.inputs.design import output_record

_LENGTHS = ("addendum", "dedendum", "fillet_radius_drive", "fillet_radius_coast")
_RANGES = {"teeth": (3, 1000), "module_mm": (0.0, 1000.0), "profile_shift": (-10.0, 10.0),
           "pressure_angle_drive_deg": (0.0, 90.0), "pressure_angle_coast_deg": (0.0, 90.0),
           "width_mm": (0.0, 1e4), "center_distance_mm": (0.0, 1e5),
           "helix_angle_deg": (-60.0, 60.0)}


def _numeric(table, name, n, path):
    if name not in table.column_names:
        return np.full(n, np.nan)
    col = table.column(name)
    try:
        return col.cast(pa.float64()).to_numpy(zero_copy_only=False)
    except (pa.ArrowInvalid, pa.ArrowNotImplementedError):
        raise InputError(f"{path}: column '{name}': values must be numbers") from None


def read_designs(path):
    """Design arrays from a CSV whose columns are design keys; bad columns raise InputError."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"designs file not found: {path}")
    try:
        table = pacsv.read_csv(path)
    except pa.ArrowInvalid as exc:
        raise InputError(f"{path}: not a readable CSV file: {exc}") from None
    unknown = [c for c in table.column_names if c not in DESIGN_KEYS]
    if unknown:
        raise InputError(f"{path}: unknown column '{unknown[0]}' (allowed: {', '.join(DESIGN_KEYS)})")
    n = table.num_rows
    v = {k: _numeric(table, k, n, path) for k in DESIGN_KEYS if k not in ("name", "source", "family")}
    for key in ("teeth", "profile_shift", "pressure_angle_drive_deg"):
        if np.isnan(v[key]).any():
            row = int(np.argmax(np.isnan(v[key]))) + 1
            raise InputError(f"{path}: column '{key}' is required (missing in data row {row})")
    for key, (lo, hi) in _RANGES.items():
        x = v[key]
        bad = ~np.isnan(x) & ((x < lo) | (x > hi))          # +-inf are out of range too
        if key == "teeth":
            bad |= ~np.isfinite(x) | (x != np.round(x))
        if bad.any():
            row = int(np.argmax(bad)) + 1
            raise InputError(f"{path}: column '{key}' must lie within [{lo}, {hi}]"
                             f"{' and be whole' if key == 'teeth' else ''} (data row {row}: {x[bad][0]})")
    symmetric = np.zeros(n, dtype=bool)
    if "family" in table.column_names:
        fam = np.asarray(table.column("family").to_pylist(), dtype=object)
        bad = ~np.isin(fam, FAMILIES)
        if bad.any():
            raise InputError(f"{path}: column 'family' must be one of {', '.join(FAMILIES)} "
                             f"(data row {int(np.argmax(bad)) + 1})")
        symmetric = fam == "involute-symmetric"
        for drive, coast in (("pressure_angle_drive_deg", "pressure_angle_coast_deg"),
                             ("fillet_radius_drive", "fillet_radius_coast"),
                             ("fillet_radius_drive_mm", "fillet_radius_coast_mm")):
            differ = symmetric & np.isfinite(v[coast]) & (v[coast] != v[drive])
            if differ.any():
                raise InputError(f"{path}: involute-symmetric rows need '{coast}' equal to "
                                 f"'{drive}' or empty (data row {int(np.argmax(differ)) + 1})")
    m_mm = v["module_mm"]
    mu = {}
    for key in _LENGTHS:
        a, b = v[key], v[f"{key}_mm"]
        both = np.isfinite(a) & np.isfinite(b)
        if both.any():
            raise InputError(f"{path}: give only one of '{key}' and '{key}_mm' (data row "
                             f"{int(np.argmax(both)) + 1})")
        need_m = np.isfinite(b) & ~np.isfinite(m_mm)
        if need_m.any():
            raise InputError(f"{path}: column '{key}_mm' needs 'module_mm' (data row "
                             f"{int(np.argmax(need_m)) + 1})")
        mu[key] = np.where(np.isfinite(a), a, b / m_mm)
    a_c = np.where(np.isfinite(v["pressure_angle_coast_deg"]), v["pressure_angle_coast_deg"],
                   np.where(symmetric, v["pressure_angle_drive_deg"], np.nan))
    mu["fillet_radius_coast"] = np.where(np.isfinite(mu["fillet_radius_coast"]),
                                         mu["fillet_radius_coast"],
                                         np.where(symmetric, mu["fillet_radius_drive"], np.nan))
    for key, arr in (("addendum", mu["addendum"]), ("dedendum", mu["dedendum"]),
                     ("fillet_radius_drive", mu["fillet_radius_drive"]),
                     ("fillet_radius_coast", mu["fillet_radius_coast"]),
                     ("pressure_angle_coast_deg", a_c)):
        if np.isnan(arr).any():
            raise InputError(f"{path}: column '{key}' (or '{key}_mm') is required "
                             f"(missing in data row {int(np.argmax(np.isnan(arr))) + 1})")
    X = np.column_stack([v["profile_shift"], mu["addendum"], mu["dedendum"],
                         np.radians(v["pressure_angle_drive_deg"]), np.radians(a_c),
                         mu["fillet_radius_drive"], mu["fillet_radius_coast"]])
    names = (np.asarray(table.column("name").cast(pa.string()).to_pylist(), dtype=object)
             if "name" in table.column_names else None)
    return dict(name=names, teeth=v["teeth"].astype(int), X=X, module=m_mm * 1e-3, width=v["width_mm"] * 1e-3,
                center_distance=v["center_distance_mm"] * 1e-3,
                helix_angle=np.radians(np.nan_to_num(v["helix_angle_deg"])))


def evaluate_csv(path, out, settings=None, overwrite=False):
    """Evaluate every design of ``path`` and write one metrics row per design to ``out``."""
    out = Path(out)
    if out.is_dir():
        raise InputError(f"evaluate: --out '{out}' is a folder (allowed: a metrics .csv file; "
                         "--overwrite replaces a file, never a folder)")
    if out.exists() and not overwrite:
        raise InputError(f"{out} exists; choose another --out (earlier results are never overwritten)")
    check_writable(out, "evaluate: --out")
    settings = settings or ConstraintSettings()
    d = read_designs(path)
    res = evaluate_pairs(d["teeth"], d["X"], module=d["module"], width=d["width"],
                         center_distance=d["center_distance"], helix_angle=d["helix_angle"],
                         settings=settings)
    rec = output_record(res, d["module"], settings)
    if d["name"] is not None:
        rec["name"] = d["name"]
    table = pa.table({k: (pa.array(v.astype(str)) if v.dtype == object or v.dtype.kind == "U"
                          else pa.array(v)) for k, v in rec.items()})
    with atomic_path(out) as tmp:
        pacsv.write_csv(table, tmp)
    return out, table.num_rows
