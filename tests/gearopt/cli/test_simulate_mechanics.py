"""``gearopt simulate --micromotion``: the moving-gear outputs and the refused mechanics inputs
. One cheap real run (Ref 2 spur, 110 steps, 1 revolution, about 10 s)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[3]
SIMULATIONS = ROOT / "campaigns" / "simulations"
RUN = ["simulate", "ref2-spur", "--center-distance-mm", "31.79", "--casing-radius-mm", "19.32",
       "--speed-rpm", "2000", "--delta-p-bar", "150", "--steps", "110", "--max-revolutions", "1",
       "--n-jobs", "1", "--micromotion"]


@pytest.fixture(scope="module")
def moving(simulate_run):
    return simulate_run("mm", *RUN[1:])


def test_summary_and_forces_carry_the_motion(moving):
    s = json.loads((moving / "summary.json").read_text())
    m = s["mechanics"]
    for key in ("bearing_eccentricity_mean_um", "eccentricity_ratio_max", "min_tip_gap_um",
                "dual_flank_fraction", "bearing_load_max_N", "casing_contact_fraction",
                "mesh_penetration_max_um", "min_film_thickness_um", "tip_gap_mean_um"):
        assert key in m, key
    assert set(m["bearing_eccentricity_mean_um"]) == {"driver_top", "driver_bottom",
                                                      "driven_top", "driven_bottom"}
    f = pd.read_parquet(moving / "forces.parquet")
    for col in ("bearing_driver_top_ex_um", "bearing_driven_bottom_min_film_um",
                "center_distance_top_mm", "contact_mode", "driver_min_tip_gap_um",
                "bearing_driver_top_Fx_total_N"):
        assert col in f.columns, col
    assert set(f["contact_mode"]) <= {"dual", "single"}
    assert np.mean(f["contact_mode"] == "dual") == pytest.approx(m["dual_flank_fraction"])
    ecc = np.hypot(f["bearing_driven_top_ex_um"], f["bearing_driven_top_ey_um"]) / 50.0
    np.testing.assert_allclose(ecc, f["bearing_driven_top_eccentricity_ratio"], rtol=1e-9)
    # the resolved input repeats the mechanics section
    sim = yaml.safe_load((moving / "simulation.yaml").read_text())
    assert sim["mechanics"]["micromotion"] is True
    assert sim["mechanics"]["journal"]["clearance_um"] == 50.0


def _sim_yaml(tmp_path, base="ref2-spur-vt.yaml", steps=110, lateral=None, **mechanics):
    d = yaml.safe_load((SIMULATIONS / base).read_text())
    d["geometry"] = {**(d.get("geometry") or {}), "steps": steps}
    d["mechanics"] = mechanics
    if lateral is not None:
        d["lateral"] = lateral
    f = tmp_path / "sim.yaml"
    f.write_text(yaml.safe_dump(d, sort_keys=False))
    return str(f)


def _other_casing(tmp_path):
    """A casing file of Gear 1 (not Ref 2)."""
    from gearmodel.chambers.revolution import chamber_areas
    from gearmodel.chambers.table import involute_table_from_chambers
    from gearmodel.data.design_files import load_design
    from gearmodel.mechanics.casing import CasingProfile

    pair = load_design("gear1")
    t = involute_table_from_chambers(pair, chamber_areas(pair, n_steps=12 * pair.teeth),
                                     outlines=False)
    path = tmp_path / "gear1-casing.npz"
    CasingProfile.new(t).save(path)
    return str(path)


BAD = {
    "zero-clearance": (lambda t: [_sim_yaml(t, micromotion=True, journal={"clearance_um": 0})],
                       ["mechanics.journal.clearance_um", "greater than 0"]),
    "negative-clearance": (lambda t: [_sim_yaml(t, micromotion=True,
                                                journal={"clearance_um": -5})],
                           ["mechanics.journal.clearance_um", "greater than 0"]),
    "bearing-too-long": (lambda t: [_sim_yaml(t, micromotion=True, journal={"length_mm": 40})],
                         ["mechanics.journal.length_mm = 40", "allowed (0, 30] mm"]),
    "journal-past-the-root": (lambda t: [_sim_yaml(t, micromotion=True,
                                                   journal={"radius_mm": 20})],
                              ["mechanics.journal.radius_mm = 20", "below the root radius"]),
    "wear-without-motion": (lambda t: [_sim_yaml(t, casing={"wear": "record"})],
                            ["mechanics", "needs mechanics.micromotion: true"]),
    "casing-file-missing": (lambda t: [_sim_yaml(t, micromotion=True,
                                                 casing={"profile": "nowhere.npz"})],
                            ["mechanics.casing.profile = 'nowhere.npz'", "no such file"]),
    "casing-of-another-design": (lambda t: [*RUN[1:2], "--steps", "110", "--micromotion",
                                            "--casing", _other_casing(t)],
                                 ["mechanics.casing.profile", "another design", "teeth = 14 in the file, 11 here"]),
    "cchgp-centre-tables": (lambda t: [_sim_yaml(t, "ref3.yaml", 160, micromotion=True,
                                                 center_distances=2)],
                            ["mechanics.center_distances = 2", "CCHGP", "allowed 1"]),
    "cchgp-films-on-journals": (lambda t: [_sim_yaml(t, "ref3.yaml", 160,
                                                     {"model": "reynolds"}, micromotion=True)],
                                ["lateral.model = reynolds with mechanics.micromotion",
                                 "family cchgp", "allowed: the films on centred journals"]),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_mechanics_input_is_one_line_naming_the_field(case, tmp_path, monkeypatch,
                                                          gearopt_cli):
    monkeypatch.chdir(tmp_path)
    argv, needles = BAD[case]
    argv = argv(tmp_path) if callable(argv) else argv
    code, stdout, stderr = gearopt_cli("simulate", *argv, "--out", "out")
    assert code == 2 and stdout == "", stderr
    assert stderr.startswith("gearopt: error: ") and stderr.count("\n") == 1, stderr
    for n in needles:
        assert n in stderr, (n, stderr)
    assert not (tmp_path / "out").exists()


def test_the_api_runs_the_same_moving_gears(moving):
    from gearopt import api

    result, _ = api.simulate_design(
        "ref2-spur", speed_rpm=2000, delta_p_bar=150, steps=110, center_distance_mm=31.79,
        casing_radius_mm=19.32, solver={"max_revolutions": 1, "min_revolutions": 1},
        mechanics={"micromotion": True})
    cli = json.loads((moving / "summary.json").read_text())["mechanics"]
    mine = result.metrics["mechanics"]
    for key in ("eccentricity_ratio_max", "dual_flank_fraction", "min_tip_gap_um"):
        assert mine[key] == pytest.approx(cli[key], rel=1e-9, abs=1e-12), key
    assert result.motion["journals"].shape == (result.phi.size, 8)


def test_the_report_shows_the_motion_from_the_files(moving):
    from gearopt.reports.simulation import rebuild_report

    titles = ("Axial forces on the gears", "Tilting moments", "Journal orbits in the bearings",
              "Micro-motion over the revolution", "Tip gap of one tooth around the casing",
              "largest journal eccentricity ratio")
    page = (moving / "report.html").read_text()
    missing = [t for t in titles if t not in page]        # (no multi-MB string diffs)
    assert not missing
    # rebuilt from the run folder's files alone (plotly's div ids differ between builds)
    rebuild_report(moving)
    page = (moving / "report.html").read_text()
    assert not [t for t in titles if t not in page]


def test_a_cchgp_moves_on_its_journals(simulate_run):
    # Ref 3 (96 steps, one revolution): the delivery pressure on the outlet side pushes
    # both gears towards the inlet, and the driver's axial load stays Eq 262's
    run = simulate_run("ref3-mm", "ref3", "--steps", "96", "--max-revolutions", "1",
                       "--n-jobs", "1", "--micromotion")
    m = json.loads((run / "summary.json").read_text())["mechanics"]
    for name, (ex, ey) in m["bearing_eccentricity_mean_um"].items():
        assert ey < -10.0, name
    assert m["axial_force_driver_N"] == pytest.approx(-m["eq262_axial_force_N"], rel=0.03)
    sim = yaml.safe_load((run / "simulation.yaml").read_text())
    assert sim["mechanics"]["center_distances"] == 1          # the CCHGP's default
    f = pd.read_parquet(run / "forces.parquet")
    assert np.all(np.isfinite(f["driver_min_tip_gap_um"]))
