"""Batch evaluation of designs from a CSV file, vectorized end to end (pyarrow CSV I/O).

A problem of the whole file (not found, not a CSV, an unknown column, a required column
missing) refuses the file. A problem of one row (a value that is not a number, NaN or
infinity, out of the design-file range, a missing value, an inconsistent symmetric row) gives
that row its reason in the ``reasons`` column (``input: ...``, ``feasible`` false) with empty
metrics; every other row is evaluated. The columns are those of ``gearopt evaluate --json``;
the ranges those of the design-file schema (:class:`DesignFile`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.csv as pacsv

from gearmodel import ConstraintSettings, evaluate_pairs
from gearmodel.data.design_files import DESIGN_KEYS, FAMILIES, DesignFile
from gearmodel.data.validation import field_bounds, range_text
from gearopt.errors import InputError
from gearopt.inputs.design import output_record
from gearopt.storage.atomic import atomic_path, check_writable

_LENGTHS = ("addendum", "dedendum", "fillet_radius_drive", "fillet_radius_coast")
_TEXT = ("name", "source", "family")
#: columns every file needs (lengths: the module-unit or the _mm column)
_REQUIRED = ("teeth", "profile_shift", "pressure_angle_drive_deg")


def _read_table(path):
    """The CSV as a table of strings (no type guessing: ``true`` stays text, not 1)."""
    path = Path(path)
    if path.is_dir():
        raise InputError(f"designs file '{path}' is a folder (allowed: a CSV file)")
    if not path.is_file():
        raise InputError(f"designs file not found: {path}")
    try:
        names = pacsv.open_csv(path).schema.names
        table = pacsv.read_csv(path, convert_options=pacsv.ConvertOptions(
            column_types={n: pa.string() for n in names}, strings_can_be_null=True,
            null_values=[""]))                          # "nan", "NA" are values, refused
    except (pa.ArrowInvalid, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: not a readable CSV file: "
                         f"{str(exc).splitlines()[0] if str(exc) else exc}") from None
    unknown = [c for c in table.column_names if c not in DESIGN_KEYS]
    if unknown:
        raise InputError(f"{path}: unknown column '{unknown[0]}' "
                         f"(allowed: {', '.join(DESIGN_KEYS)})")
    for key in _REQUIRED:
        if key not in table.column_names:
            raise InputError(f"{path}: column '{key}' is required (allowed columns: "
                             f"{', '.join(DESIGN_KEYS)})")
    for key in _LENGTHS[:3]:
        if key not in table.column_names and f"{key}_mm" not in table.column_names:
            raise InputError(f"{path}: column '{key}' (or '{key}_mm') is required")
    if table.num_rows == 0:
        raise InputError(f"{path}: no design rows (allowed: a header and one row per design)")
    return table


class _Rows:
    """The first reason of each row (``""``: the row is good so far)."""

    def __init__(self, n):
        self.why = np.full(n, "", dtype=object)

    def flag(self, bad, text):
        """Give every good row of the mask ``bad`` the reason ``text`` (a str, or a callable
        of the row index)."""
        for i in np.flatnonzero(np.asarray(bad) & (self.why == "")):
            self.why[i] = text(i) if callable(text) else text

    @property
    def ok(self):
        return self.why == ""


def _numbers(table, name, rows):
    """Column ``name`` as floats (NaN where empty or absent); a cell that is not a number,
    NaN or infinity gives its row a reason."""
    n = table.num_rows
    if name not in table.column_names:
        return np.full(n, np.nan)
    col = pc.utf8_trim_whitespace(table.column(name))
    empty = pc.fill_null(pc.equal(col, ""), True).to_numpy(zero_copy_only=False)
    col = pc.if_else(pc.fill_null(pc.equal(col, ""), True), pa.scalar(None, pa.string()), col)
    try:
        x = pc.cast(col, pa.float64()).to_numpy(zero_copy_only=False).astype(float)
    except (pa.ArrowInvalid, pa.ArrowNotImplementedError):
        cells = col.to_pylist()
        x = np.full(n, np.nan)
        for i, text in enumerate(cells):
            try:
                x[i] = np.nan if text is None else float(text)
            except ValueError:
                rows.flag(np.arange(n) == i, f"{name}: {text!r} is not a number "
                          f"(allowed: {_range(name)})")
    x = np.where(empty, np.nan, x)
    bad = ~empty & ~np.isfinite(x)
    rows.flag(bad & (rows.why == ""), lambda i: f"{name}: {x[i]} is not a finite number "
              f"(allowed: {_range(name)})")
    x[bad] = np.nan
    return x


def _range(name):
    lo, lo_in, hi, hi_in = field_bounds(DesignFile, name)
    return range_text(lo, hi, lo_in, hi_in) + (" and whole" if name == "teeth" else "")


def _check_ranges(v, rows):
    """Every given value within the design-file range of its column."""
    for key, x in v.items():
        lo, lo_in, hi, hi_in = field_bounds(DesignFile, key)
        with np.errstate(invalid="ignore"):
            out = np.zeros(x.shape, dtype=bool)
            if lo is not None:
                out |= (x < lo) if lo_in else (x <= lo)
            if hi is not None:
                out |= (x > hi) if hi_in else (x >= hi)
        if key == "teeth":
            out |= np.isfinite(x) & (x != np.round(x))
        out &= np.isfinite(x)
        rows.flag(out, lambda i, key=key, x=x: f"{key} = {x[i]:g}: out of range "
                  f"(allowed: {_range(key)})")


def _families(table, rows):
    n = table.num_rows
    if "family" not in table.column_names:
        return np.zeros(n, dtype=bool)
    fam = np.asarray([f if f is not None else FAMILIES[0]
                      for f in table.column("family").to_pylist()], dtype=object)
    rows.flag(~np.isin(fam, FAMILIES), lambda i: f"family = {fam[i]!r}: not an involute "
              f"design (allowed: {', '.join(FAMILIES)}, the others by gearopt evaluate "
              "DESIGN.yaml)")
    return fam == "involute-symmetric"


def _symmetric_pairs(v, symmetric, rows):
    """A symmetric row: the coast values equal the drive values, or are empty."""
    for drive, coast in (("pressure_angle_drive_deg", "pressure_angle_coast_deg"),
                         ("fillet_radius_drive", "fillet_radius_coast"),
                         ("fillet_radius_drive_mm", "fillet_radius_coast_mm")):
        differ = symmetric & np.isfinite(v[coast]) & (v[coast] != v[drive])
        rows.flag(differ, f"involute-symmetric: '{coast}' must equal '{drive}' or be empty")


def _module_lengths(v, symmetric, rows):
    """The lengths in module units (one of ``key`` and ``key_mm`` per row) and the coast
    pressure angle [deg]."""
    m_mm = v["module_mm"]
    mu = {}
    for key in _LENGTHS:
        a, b = v[key], v[f"{key}_mm"]
        rows.flag(np.isfinite(a) & np.isfinite(b), f"give only one of '{key}' and '{key}_mm'")
        rows.flag(np.isfinite(b) & ~np.isfinite(m_mm), f"'{key}_mm' needs 'module_mm'")
        mu[key] = np.where(np.isfinite(a), a, b / m_mm)
    a_c = np.where(np.isfinite(v["pressure_angle_coast_deg"]), v["pressure_angle_coast_deg"],
                   np.where(symmetric, v["pressure_angle_drive_deg"], np.nan))
    mu["fillet_radius_coast"] = np.where(np.isfinite(mu["fillet_radius_coast"]),
                                         mu["fillet_radius_coast"],
                                         np.where(symmetric, mu["fillet_radius_drive"], np.nan))
    for key, arr in (("teeth", v["teeth"]), ("profile_shift", v["profile_shift"]),
                     ("pressure_angle_drive_deg", v["pressure_angle_drive_deg"]),
                     ("addendum", mu["addendum"]), ("dedendum", mu["dedendum"]),
                     ("fillet_radius_drive", mu["fillet_radius_drive"]),
                     ("fillet_radius_coast", mu["fillet_radius_coast"]),
                     ("pressure_angle_coast_deg", a_c)):
        alt = f" (or '{key}_mm')" if key in _LENGTHS else ""
        rows.flag(np.isnan(arr), f"'{key}'{alt} is required (the cell is empty)")
    # a module-unit length from millimetres: within the module-unit range too
    _check_ranges({k: mu[k] for k in _LENGTHS}, rows)
    return mu, a_c


def read_designs(path):
    """Design arrays of every row of a CSV whose columns are design keys, with ``ok`` (the
    rows that can be evaluated) and ``input_error`` (the reason of every other row, ``""``
    for a good one). A problem of the whole file raises :class:`InputError`."""
    table = _read_table(path)
    n = table.num_rows
    rows = _Rows(n)
    v = {k: _numbers(table, k, rows) for k in DESIGN_KEYS if k not in _TEXT}
    _check_ranges(v, rows)
    symmetric = _families(table, rows)
    _symmetric_pairs(v, symmetric, rows)
    mu, a_c = _module_lengths(v, symmetric, rows)
    ok = rows.ok
    X = np.column_stack([v["profile_shift"], mu["addendum"], mu["dedendum"],
                         np.radians(v["pressure_angle_drive_deg"]), np.radians(a_c),
                         mu["fillet_radius_drive"], mu["fillet_radius_coast"]])
    names = (np.asarray(table.column("name").cast(pa.string()).to_pylist(), dtype=object)
             if "name" in table.column_names else None)
    return dict(name=names, teeth=np.where(ok, np.nan_to_num(v["teeth"]), 0).astype(int), X=X,
                module=v["module_mm"] * 1e-3, width=v["width_mm"] * 1e-3,
                center_distance=v["center_distance_mm"] * 1e-3,
                helix_angle=np.radians(np.nan_to_num(v["helix_angle_deg"])),
                ok=ok, input_error=rows.why)


def _records(d, settings):
    """The metrics of the good rows, and empty metrics with the reason for the others."""
    ok, n = d["ok"], d["ok"].size
    good = np.flatnonzero(ok)
    rec = None
    if good.size:
        res = evaluate_pairs(d["teeth"][good], d["X"][good], module=d["module"][good],
                             width=d["width"][good], center_distance=d["center_distance"][good],
                             helix_angle=d["helix_angle"][good], settings=settings)
        rec = output_record(res, d["module"][good], settings)
    else:                                # nothing to evaluate: the columns of one design
        res = evaluate_pairs([12], np.array([[0.0, 1.0, 1.25, 0.35, 0.35, 0.3, 0.3]]),
                             settings=settings)
        rec = {k: v[:0] for k, v in output_record(res, np.array([np.nan]), settings).items()}
    out = {}
    for k, v in rec.items():
        v = np.asarray(v)
        if v.dtype == bool:
            full = np.zeros(n, dtype=bool)
        elif v.dtype.kind in "fiu":
            full = np.full(n, np.nan)
        else:
            full = np.full(n, "", dtype=object)
        full[good] = v
        out[k] = full
    out["teeth"] = np.where(ok, out["teeth"], np.nan)
    out["reasons"] = np.where(ok, out["reasons"],
                              np.array([f"input: {w}" for w in d["input_error"]], dtype=object))
    return out


def evaluate_csv(path, out, settings=None, overwrite=False):
    """Evaluate every good row of ``path`` and write one metrics row per row to ``out`` (a
    row that cannot be evaluated gets ``input: REASON`` in ``reasons`` and empty metrics);
    returns ``(out, number of rows, rows refused: [(data row, reason), ...])``."""
    out = Path(out)
    if out.is_dir():
        raise InputError(f"evaluate: --out '{out}' is a folder (allowed: a metrics .csv file; "
                         "--overwrite replaces a file, never a folder)")
    if out.exists() and not overwrite:
        raise InputError(f"{out} exists; choose another --out (earlier results are never overwritten)")
    check_writable(out, "evaluate: --out")
    settings = settings or ConstraintSettings()
    d = read_designs(path)
    rec = _records(d, settings)
    if d["name"] is not None:
        rec["name"] = d["name"]
    # a number that is not reported (NaN) is an empty cell
    table = pa.table({k: (pa.array(v.astype(str)) if v.dtype == object or v.dtype.kind == "U"
                          else pa.array(v, from_pandas=True)) for k, v in rec.items()})
    with atomic_path(out) as tmp:
        pacsv.write_csv(table, tmp)
    refused = [(int(i) + 1, str(d["input_error"][i])) for i in np.flatnonzero(~d["ok"])]
    return out, table.num_rows, refused
