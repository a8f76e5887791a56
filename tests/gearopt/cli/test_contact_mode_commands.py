"""Every command decides the contact mode once, from the backlash at the operating centre
distance (Eq 90), and compares like with like at a single-flank centre distance."""

from __future__ import annotations

import json

import pytest


# steps: a multiple of 2N, so that the sampled flow repeats exactly every (half) pitch
@pytest.mark.parametrize("design, steps, a_mm, mode", [
    ("ref1", 720, 33.36, "single-flank"),      # Table 2: Ref 1 runs single flank at 33.36 mm
    ("ref2-spur", 704, 32.01, "single-flank"),  # Ref 2 backlash at 32.01 mm (Figure 72)
    ("ref2-spur", 704, 31.79, "dual-flank"),    # Ref 2 dual-flank distance
])
def test_geometry_compares_with_the_formula_of_its_contact_mode(design, steps, a_mm, mode,
                                                                 tmp_path, gearopt_cli):
    code, out, err = gearopt_cli("geometry", design, "--steps", steps, "--center-distance-mm", a_mm,
                                 "--n-jobs", 1, "--out", tmp_path / "g")
    assert code == 0, err
    s = json.loads((tmp_path / "g" / "summary.json").read_text())
    assert s["contact_mode"] == mode
    # the numerical chamber flow and the analytical flow of the same contact mode agree: the
    # mean to the chamber model's discretisation (0.5 %), the peak-to-peak to 10 % at ~700 steps
    # (the single-flank runs compared 22.20 with 15.56 cc/rev and 1.83 with 0.51)
    assert s["mean_flow_numerical"] == pytest.approx(s["mean_flow_analytical"], rel=5e-3)
    assert s["peak_to_peak_numerical"] == pytest.approx(s["peak_to_peak_analytical"], rel=0.10)
    assert s["ripple_fundamental_order"] == (2 if mode == "dual-flank" else 1) * s["teeth"]


def test_simulate_reports_single_flank_at_a_single_flank_distance(tmp_path, gearopt_cli):
    code, out, err = gearopt_cli("simulate", "ref2-spur", "--center-distance-mm", 32.01,
                                 "--steps", 110, "--max-revolutions", 1, "--delta-p-bar", 0,
                                 "--n-jobs", 1, "--out", tmp_path / "s")
    assert code == 0, err
    s = json.loads((tmp_path / "s" / "summary.json").read_text())
    assert s["contact_mode"] == "single-flank"
    page = (tmp_path / "s" / "report.html").read_text(encoding="utf-8")
    assert "single-flank" in page and "dual-flank" not in page
