"""A batch CSV (``gearopt evaluate DESIGNS.csv``) evaluates every good row and gives each bad
row its reason (issue 27): a value that is not a number, a YAML-ish ``true``, NaN or infinity,
a value out of the design-file range (a 90 deg pressure angle, 2.5 teeth, a negative
addendum), an empty required cell, an inconsistent symmetric row, a family the batch does not
take. The file itself is refused only for what concerns every row (an unknown or missing
column, no rows, not a CSV).

The ranges are the design-file schema's (``DesignFile``): teeth 3 .. 1000 whole, profile shift
-10 .. 10, pressure angles 0 .. below 90 deg, lengths above 0.
"""

from __future__ import annotations

import csv
import math

import pytest

from gearopt.errors import InputError
from gearopt.inputs.batch import evaluate_csv, read_designs

HEAD = ("name,family,teeth,module_mm,profile_shift,addendum_mm,dedendum_mm,"
        "pressure_angle_drive_deg,pressure_angle_coast_deg,fillet_radius_drive_mm,"
        "fillet_radius_coast_mm,width_mm")
GEAR1 = ["gear1", "involute-symmetric", "14", "2.5", "0.0", "3.0", "3.15", "20", "20", "0.4",
         "0.4", "35"]
COLUMNS = HEAD.split(",")

#: id -> (column, cell, the reason's start)
BAD_ROWS = {
    "pressure-angle-90": ("pressure_angle_drive_deg", "90",
                          "pressure_angle_drive_deg = 90: out of range (allowed: 0.0 .. below 90.0)"),
    "profile-shift-inf": ("profile_shift", "inf",
                          "profile_shift: inf is not a finite number (allowed: -10.0 .. 10.0)"),
    "profile-shift-nan": ("profile_shift", "nan",
                          "profile_shift: nan is not a finite number (allowed: -10.0 .. 10.0)"),
    "teeth-inf": ("teeth", "inf", "teeth: inf is not a finite number (allowed: 3 .. 1000 and whole)"),
    "profile-shift-word": ("profile_shift", "zero",
                           "profile_shift: 'zero' is not a number (allowed: -10.0 .. 10.0)"),
    "profile-shift-true": ("profile_shift", "true",
                           "profile_shift: 'true' is not a number (allowed: -10.0 .. 10.0)"),
    "teeth-fractional": ("teeth", "2.5", "teeth = 2.5: out of range (allowed: 3 .. 1000 and whole)"),
    "teeth-2": ("teeth", "2", "teeth = 2: out of range (allowed: 3 .. 1000 and whole)"),
    "addendum-negative": ("addendum_mm", "-1",
                          "addendum_mm = -1: out of range (allowed: above 0.0 .. 10000.0)"),
    "empty-profile-shift": ("profile_shift", "", "'profile_shift' is required (the cell is empty)"),
    "symmetric-coast-angle": ("pressure_angle_coast_deg", "25",
                              "involute-symmetric: 'pressure_angle_coast_deg' must equal"),
    "family-cosine": ("family", "cosine", "family = 'cosine': not an involute design"),
}


def _write(path, rows):
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(COLUMNS)
        w.writerows(rows)
    return path


def _row(column, cell):
    row = list(GEAR1)
    row[COLUMNS.index(column)] = cell
    row[0] = f"bad-{column}"
    return row


@pytest.fixture(scope="module")
def batch(tmp_path_factory):
    """Every bad row between two good gear1 rows, evaluated in one call."""
    folder = tmp_path_factory.mktemp("batch")
    rows = [GEAR1] + [_row(c, v) for c, v, _ in BAD_ROWS.values()] + [GEAR1]
    out, n, refused = evaluate_csv(_write(folder / "d.csv", rows), folder / "m.csv")
    with open(out, newline="") as fh:
        metrics = list(csv.DictReader(fh))
    return n, dict(refused), metrics


@pytest.mark.parametrize("cid", list(BAD_ROWS))
def test_a_bad_row_gets_its_reason_naming_the_column(batch, cid):
    n, refused, metrics = batch
    k = list(BAD_ROWS).index(cid) + 1                      # 0: gear1
    _, _, reason = BAD_ROWS[cid]
    assert refused[k + 1].startswith(reason), refused[k + 1]    # data rows count from 1
    row = metrics[k]
    assert row["feasible"] == "false" and row["reasons"].startswith("input: " + reason)
    assert row["contact_ratio"] == "" and row["displacement_cc_rev"] == ""   # no 1.4e16
    assert "\n" not in row["reasons"] and ";" not in row["reasons"]


def test_the_good_rows_are_evaluated_and_equal(batch):
    n, refused, metrics = batch
    assert n == len(BAD_ROWS) + 2 and len(refused) == len(BAD_ROWS)
    first, last = metrics[0], metrics[-1]
    assert first["feasible"] == last["feasible"] == "true"
    # Table 18: gear1 displaces 24.82 cc/rev at 35 mm width (dual flank here)
    assert float(first["displacement_cc_rev"]) == pytest.approx(24.8204, abs=5e-4)
    assert float(first["contact_ratio"]) == pytest.approx(1.3277, abs=5e-5)
    assert {k: first[k] for k in first if k != "name"} == {k: last[k] for k in last
                                                            if k != "name"}


def test_the_pressure_angle_just_below_90_is_evaluated_without_absurd_numbers(tmp_path):
    """89.9 deg is inside the range: evaluated, infeasible with reasons, and every number it
    reports is finite (the contact ratio of the 90 deg row was 1.4e16)."""
    rows = [_row("pressure_angle_drive_deg", "89.9")]
    rows[0][COLUMNS.index("pressure_angle_coast_deg")] = "89.9"
    d = read_designs(_write(tmp_path / "d.csv", rows))
    assert d["ok"].tolist() == [True]
    out, _, refused = evaluate_csv(tmp_path / "d.csv", tmp_path / "m.csv")
    assert refused == []
    with open(out, newline="") as fh:
        row = next(csv.DictReader(fh))
    assert row["feasible"] == "false" and row["reasons"]
    for k, cell in row.items():
        if cell and k not in ("name", "contact_mode", "reasons", "feasible"):
            assert math.isfinite(float(cell)) and abs(float(cell)) < 1e7, (k, cell)


@pytest.mark.parametrize("text, part", [
    pytest.param(HEAD.replace(",profile_shift", "") + "\n", "column 'profile_shift' is required",
                 id="missing-column"),
    pytest.param(HEAD + ",colour\n", "unknown column 'colour'", id="unknown-column"),
    pytest.param(HEAD + "\n", "no design rows", id="no-rows"),
])
def test_a_problem_of_every_row_refuses_the_file(tmp_path, text, part):
    (tmp_path / "d.csv").write_text(text)
    with pytest.raises(InputError, match=part):
        evaluate_csv(tmp_path / "d.csv", tmp_path / "m.csv")
    assert not (tmp_path / "m.csv").exists()


def test_a_folder_as_designs_file_is_named(tmp_path):
    (tmp_path / "d.csv").mkdir()
    with pytest.raises(InputError, match="is a folder"):
        read_designs(tmp_path / "d.csv")
