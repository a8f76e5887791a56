"""Geometry and simulation commands refuse impossible operating geometry before any work
one line naming the field and its allowed range, exit status 2, nothing written."""

from __future__ import annotations

import pytest
import yaml

CASES = [
    # below the dual-flank 31.79 mm: the gears interpenetrate
    (["geometry", "ref2-spur", "--center-distance-mm", "25"], "center_distance_mm",
     "interpenetrate"),
    # beyond the largest distance with a contact ratio of 1 (2 r_a = 38.59 mm: no mesh)
    (["simulate", "ref2-spur", "--center-distance-mm", "40"], "center_distance_mm", "lose contact"),
    (["geometry", "ref2-spur", "--casing-radius-mm", "10"], "casing_radius_mm", "tip radius"),
    (["simulate", "ref2-spur", "--casing-radius-mm", "10"], "casing_radius_mm", "tip radius"),
]


@pytest.mark.parametrize("argv, key, why", CASES)
def test_refused_with_the_field_and_the_range(argv, key, why, tmp_path, gearopt_cli):
    out = tmp_path / "out"
    code, stdout, stderr = gearopt_cli(*argv, "--out", out)
    assert code == 2 and stdout == ""
    line = stderr.strip()
    assert "\n" not in line and key in line and why in line and "allowed" in line
    assert "mm" in line and not out.exists()


def test_simulation_file_with_an_interpenetrating_centre_distance(tmp_path, gearopt_cli):
    spec = {"design": "ref2-spur", "geometry": {"center_distance_mm": 25}}
    path = tmp_path / "sim.yaml"
    path.write_text(yaml.safe_dump(spec))
    code, stdout, stderr = gearopt_cli("simulate", path, "--out", tmp_path / "out")
    assert code == 2 and "geometry.center_distance_mm = 25" in stderr
    assert "31.7900" in stderr and stderr.count("\n") == 1


def test_the_allowed_range_holds_the_shipped_operating_points():
    from gearmodel.data.design_files import load_design
    from gearmodel.design.pair import center_distance_range, check_operating_geometry

    p = load_design("ref2-spur")
    lo, hi = center_distance_range(p)
    assert lo * p.module == pytest.approx(31.79e-3, rel=1e-6)      # Table 3 dual flank
    assert 32.01e-3 < hi * p.module < 2 * 19.295e-3                 # single flank at 32.01 mm runs
    # a contact ratio of exactly 1 at the upper end (Eq 19 at r_w = a/2)
    from gearmodel.design.evaluation import evaluate
    from gearmodel.meshing.contact import contact_ratio

    e = evaluate(p.teeth, p.variables()[None, :])
    cr = contact_ratio(hi / 2, e.base_radius_drive[0], e.r_uc_drive[0], e.outer_radius[0], p.alpha_d)
    assert float(cr) == pytest.approx(1.0, abs=1e-9)
    # Ref 1 runs at 33.36 mm, closer than its Eqs 68-70 distance (r_w < r_b,c): the outlines
    # interlock there, so it is accepted
    r1 = load_design("ref1")
    check_operating_geometry(r1, 33.36e-3)
