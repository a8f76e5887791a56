"""``gearopt evaluate``: JSON of one design, unit edge (module units vs mm) and the CSV batch.

Reference values are the dissertation's: Gear 1 (Table 18), Gear 2 (Table 19), Ref 2 (Table 3).
The six CLI calls run together in a module fixture.
"""

from __future__ import annotations

import csv
import json
import math
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest
import yaml

from gearmodel.data.design_files import load_design
from gearopt.inputs.design import evaluate_design

ROOT = Path(__file__).resolve().parents[3]
SETS = ROOT / "src" / "gearmodel" / "data" / "designs"

REQUIRED = ["of1", "of2", "contact_ratio", "tip_width", "tip_width_mm", "backlash_check",
            "backlash_mm", "pitch_radius_dual_flank", "center_distance_dual_flank_mm",
            "r_uc_drive", "r_uc_coast", "helix_rotation_deg", "displacement_cc_rev",
            *(f"eq{k}" for k in range(291, 302)), "eq302_drive", "eq302_coast",
            "feasible", "reasons"]
TEXT_COLUMNS = {"contact_mode", "reasons", "feasible", "name"}

GEAR1_MU = {   # gear1 in module units (m = 2.5 mm): no module, width or centre distance
    "name": "gear1-mu", "family": "involute-symmetric", "teeth": 14, "profile_shift": 0.0,
    "addendum": 3.0 / 2.5, "dedendum": 3.15 / 2.5, "pressure_angle_drive_deg": 20.0,
    "pressure_angle_coast_deg": 20.0, "fillet_radius_drive": 0.4 / 2.5,
    "fillet_radius_coast": 0.4 / 2.5}
GEAR1_MM = {   # the same design in mm, dual flank (no centre distance given)
    "name": "gear1-mm", "family": "involute-symmetric", "teeth": 14, "module_mm": 2.5,
    "profile_shift": 0.0, "addendum_mm": 3.0, "dedendum_mm": 3.15,
    "pressure_angle_drive_deg": 20.0, "pressure_angle_coast_deg": 20.0,
    "fillet_radius_drive_mm": 0.4, "fillet_radius_coast_mm": 0.4, "width_mm": 35.0}

BATCH_COLUMNS = ["name", "family", "teeth", "module_mm", "profile_shift", "addendum_mm",
                 "dedendum_mm", "pressure_angle_drive_deg", "pressure_angle_coast_deg",
                 "fillet_radius_drive_mm", "fillet_radius_coast_mm", "width_mm",
                 "center_distance_mm", "helix_angle_deg"]
BATCH_ROWS = [
    ["gear1", "involute-symmetric", 14, 2.5, 0.0, 3.0, 3.15, 20, 20, 0.4, 0.4, 35, 35, ""],
    ["nonsense", "involute-asymmetric", 12, 2.0, 0.3, -1.0, 1.2, 25, 18, 0.2, 0.3, 20, "", ""],
    ["ref2-helical", "involute-symmetric", 11, 2.89, 0.0, 3.4, 3.43, 22, 22, 0.4, 0.4, 30, 31.79, 15],
    ["asym", "involute-asymmetric", 16, 3.0, 0.2, 3.0, 3.6, 28, 16, 0.6, 0.9, 25, "", ""],
]


def _cli(folder, *argv):
    return subprocess.run([sys.executable, "-m", "gearopt.cli", *argv], cwd=folder,
                          capture_output=True, text=True, timeout=120,
                          env=dict(os.environ, COLUMNS="200"))


@pytest.fixture(scope="module")
def cli(tmp_path_factory):
    folder = tmp_path_factory.mktemp("evaluate")
    (folder / "mu.yaml").write_text(yaml.safe_dump(GEAR1_MU))
    (folder / "mm.yaml").write_text(yaml.safe_dump(GEAR1_MM))
    with open(folder / "designs.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(BATCH_COLUMNS)
        w.writerows(BATCH_ROWS)
    calls = {"gear1": ("evaluate", "gear1", "--json"), "gear2": ("evaluate", "gear2", "--json"),
             "ref2-helical": ("evaluate", "ref2-helical", "--json"),
             "mu": ("evaluate", "mu.yaml", "--json"), "mm": ("evaluate", "mm.yaml", "--json"),
             "batch": ("evaluate", "designs.csv", "--out", "metrics.csv")}
    with ThreadPoolExecutor(max_workers=4) as pool:
        futures = {k: pool.submit(_cli, folder, *argv) for k, argv in calls.items()}
        procs = {k: f.result() for k, f in futures.items()}
    for k, p in procs.items():
        assert p.returncode == 0, (k, p.stderr)
        assert "Traceback" not in p.stderr
    out = {k: json.loads(procs[k].stdout) for k in ("gear1", "gear2", "ref2-helical", "mu", "mm")}
    with open(folder / "metrics.csv", newline="") as fh:
        reader = csv.DictReader(fh)
        out["batch_columns"] = reader.fieldnames
        out["batch"] = list(reader)
    out["batch_stderr"] = procs["batch"].stderr
    return out


def test_json_has_the_documented_keys(cli):
    rec = cli["gear1"]
    missing = [k for k in REQUIRED if k not in rec]
    assert not missing, missing
    assert rec["feasible"] is True and rec["reasons"] == []
    for k in REQUIRED:
        if k not in ("feasible", "reasons"):
            assert isinstance(rec[k], float) and math.isfinite(rec[k]), k


def test_gear1_table18(cli):
    rec = cli["gear1"]
    assert rec["displacement_cc_rev"] == pytest.approx(24.8204, abs=5e-5)
    assert rec["tip_width_mm"] == pytest.approx(0.9280, abs=5e-5)
    assert rec["contact_mode"] == "dual-flank"
    assert rec["center_distance_dual_flank_mm"] == pytest.approx(35.0, abs=1e-9)
    assert rec["tip_width_mm"] == pytest.approx(rec["tip_width"] * 2.5, rel=1e-12)


def test_gear2_table19_single_flank(cli):
    rec = cli["gear2"]
    assert rec["backlash_mm"] == pytest.approx(0.2709, abs=5e-5)
    assert rec["contact_mode"] == "single-flank"
    assert rec["center_distance_dual_flank_mm"] < 35.0 == rec["center_distance_mm"]


def test_ref2_helical_table3(cli):
    rec = cli["ref2-helical"]
    assert rec["helix_rotation_deg"] == pytest.approx(28.976, abs=5e-4)
    assert rec["displacement_cc_rev"] == pytest.approx(21.40, abs=5e-3)


def test_module_units_file_equals_mm_file(cli):
    mu, mm = cli["mu"], cli["mm"]
    for k in ("of1", "of2", "contact_ratio", "tip_width", "backlash_check", "r_uc_drive",
              "pitch_radius_dual_flank"):
        assert mu[k] == pytest.approx(mm[k], rel=1e-12, abs=1e-15), k
    assert mu["of1"] == pytest.approx(cli["gear1"]["of1"], rel=1e-12)   # gear1 is dual flank
    # without a module nothing in mm can be given
    assert mu["tip_width_mm"] is None and mu["displacement_cc_rev"] is None
    assert mm["tip_width_mm"] == pytest.approx(0.9280, abs=5e-5)


def test_module_units_equal_mm_asymmetric_in_process(tmp_path):
    """Same unit check in-process on an asymmetric design with a profile shift (Ref 1 values)."""
    ref1 = yaml.safe_load((SETS / "ref1.yaml").read_text())
    m = ref1["module_mm"]
    mu = {k: v for k, v in ref1.items() if k not in ("module_mm", "width_mm", "center_distance_mm")}
    for key in ("addendum", "dedendum", "fillet_radius_drive", "fillet_radius_coast"):
        mu[key] = mu.pop(f"{key}_mm") / m
    mm = {k: v for k, v in ref1.items() if k != "center_distance_mm"}
    (tmp_path / "mu.yaml").write_text(yaml.safe_dump(mu))
    (tmp_path / "mm.yaml").write_text(yaml.safe_dump(mm))
    a = evaluate_design(load_design(str(tmp_path / "mu.yaml")))
    b = evaluate_design(load_design(str(tmp_path / "mm.yaml")))
    for k in ("of1", "of2", "contact_ratio", "tip_width", "r_uc_drive", "r_uc_coast"):
        assert a[k] == pytest.approx(b[k], rel=1e-12, abs=1e-15), k
    assert a["contact_mode"] == b["contact_mode"] == "dual-flank"


def test_batch_one_row_per_design_with_the_json_columns(cli):
    assert len(cli["batch"]) == len(BATCH_ROWS)
    assert cli["batch_stderr"].startswith(f"{len(BATCH_ROWS)} designs -> metrics.csv")
    assert cli["batch_columns"] == list(cli["gear1"])     # the same keys, name included


def test_batch_carries_the_design_name(cli):
    assert cli["batch_columns"] == list(cli["gear1"])
    assert [r["name"] for r in cli["batch"]] == [r[0] for r in BATCH_ROWS]


def _cell_equals(cell, value):
    if value is None:
        return cell == "" or math.isnan(float(cell))
    if isinstance(value, bool):
        return cell == str(value).lower()
    if isinstance(value, list):
        return cell == ";".join(value)
    if isinstance(value, str):
        return cell == value
    return float(cell) == pytest.approx(value, rel=1e-12, abs=1e-15)


def test_batch_gear1_row_equals_single_evaluation(cli):
    row = cli["batch"][0]
    bad = {k: (row[k], v) for k, v in cli["gear1"].items() if k != "name" and not _cell_equals(row[k], v)}
    assert not bad, bad


def test_batch_helical_row_equals_single_evaluation(cli):
    row = cli["batch"][2]
    bad = {k: (row[k], v) for k, v in cli["ref2-helical"].items()
           if k != "name" and not _cell_equals(row[k], v)}
    assert not bad, bad


def test_batch_nonsense_row_gets_its_reason_and_the_others_are_evaluated(cli):
    """A negative addendum (out of the design-file range) refuses that row, not the file."""
    row = cli["batch"][1]
    assert row["feasible"] == "false"
    assert row["reasons"] == "input: addendum_mm = -1: out of range (allowed: above 0.0 .. 10000.0)"
    assert all(row[k] == "" for k in row if k not in TEXT_COLUMNS), row
    assert "data row 2 not evaluated: addendum_mm = -1" in cli["batch_stderr"]
    assert cli["batch"][0]["feasible"] == "true" and cli["batch"][0]["reasons"] == ""
    assert [r["feasible"] for r in cli["batch"]] == ["true", "false", "true", "true"]


def test_batch_every_numeric_cell_finite_or_empty(cli):
    """A feasible row has every number; an infeasible one a number or nothing, never an
    absurd value (issue 27)."""
    for i, row in enumerate(cli["batch"]):
        for k, cell in row.items():
            if k in TEXT_COLUMNS or (cell == "" and row["feasible"] == "false"):
                continue
            assert math.isfinite(float(cell)), (i, k, cell)


def test_other_families_evaluate_from_their_shipped_files():
    from gearopt.inputs.design import evaluate_any

    r3 = evaluate_any("ref3")                       # Table 4: 18.875 cc/rev ideal (E19)
    assert r3["displacement_cc_rev"] == pytest.approx(18.875, rel=1e-3)
    assert r3["helix_contact_ratio"] == pytest.approx(1.0, abs=1e-4)   # beta_p = 21.44 deg
    assert r3["non_uniformity"] < 5e-3 and r3["feasible"]
    c = evaluate_any("cosine-z10")                   # Figure 205 lies beyond the Eq 49 bound
    assert not c["feasible"] and "Eq 49" in c["reasons"][0]
    assert c["beta_min"] == pytest.approx(1.07277, abs=5e-6)            # Eq 57 (E25)
