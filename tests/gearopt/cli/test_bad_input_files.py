"""Bad input never escapes (issue 27), the second slice: one reader for every input file, the
messages that misled, geometry that cannot be built, a report over a folder of another kind,
the size of an operating map, and a saved chamber table reused for another input.

Each refusal is checked the same way (``_refused``): status 2, one ``gearopt: error:`` line
holding the field and the allowed range (or the numbers that decide), no traceback, nothing
written or changed in the folder.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from gearmodel.data.families import CchgpDesign
from gearmodel.design.pair import GearPair
from gearopt import api
from gearopt.errors import InputError

ROOT = Path(__file__).resolve().parents[3]
DESIGNS = ROOT / "src" / "gearmodel" / "data" / "designs"
GROOVES = ROOT / "src" / "gearmodel" / "data" / "grooves"
QUICKSTART = ROOT / "campaigns" / "quickstart.yaml"
QUICK = ["--steps", "110", "--max-revolutions", "1", "--n-jobs", "1"]
GEAR1_QUICK = ["--steps", "112", "--max-revolutions", "1", "--n-jobs", "1"]     # 2N = 28




def _edit(src, tmp_path, name, *subs):
    """``src`` (a shipped file) with each ``(pattern, replacement)`` applied to its text (raw
    YAML: a key given twice stays twice), written as ``tmp_path/name``."""
    text = Path(src).read_text()
    for pattern, repl in subs:
        text, n = re.subn(pattern, repl, text, count=1, flags=re.M)
        assert n == 1, pattern
    out = tmp_path / name
    out.write_text(text)
    return out


# ---- 1. one reader: booleans, keys given twice, NaN and infinity, in every kind of file ------

DESIGN_CASES = {
    "boolean": ((r"^addendum_mm: 3.4$", "addendum_mm: true"),
                ["addendum_mm: true is a YAML boolean, not a number",
                 "(allowed: above 0.0 .. 10000.0)"]),
    "teeth-twice": ((r"^teeth: 11$", "teeth: 11\nteeth: 13"),
                    ["teeth: key given twice (lines 5 and 6", "allowed: each key once"]),
    "nan": ((r"^profile_shift: 0.0$", "profile_shift: .nan"),
            ["profile_shift: nan is not a finite number (allowed: -10.0 .. 10.0)"]),
    "inf": ((r"^width_mm: 30.0$", "width_mm: .inf"),
            ["width_mm: inf is not a finite number (allowed: above 0.0 .. 10000.0)"]),
    "inf-text": ((r"^profile_shift: 0.0$", "profile_shift: '-inf'"),
                 ["profile_shift: '-inf' is not a finite number"]),
    "negative-addendum": ((r"^addendum_mm: 3.4$", "addendum: -1"),
                          ["addendum: Input should be greater than 0 (allowed: above 0.0 .. 10.0)"]),
    "family-list": ((r"^family: involute-symmetric$", "family: []"),      # found by the fuzz
                    ["family: [] is not a name (allowed: involute-asymmetric, "
                     "involute-symmetric, cosine, cchgp)"]),
    "pressure-angle-90": ((r"^pressure_angle_drive_deg: 22.0$", "pressure_angle_drive_deg: 90"),
                          ["pressure_angle_drive_deg", "(allowed: 0.0 .. below 90.0)"]),
}
COMMANDS = {
    "evaluate": lambda f, d: ["evaluate", f, "--json"],
    "geometry": lambda f, d: ["geometry", f, "--steps", "110", "--out", d / "g"],
    "profile": lambda f, d: ["profile", f, "--out", d / "p.csv"],
    "simulate": lambda f, d: ["simulate", f, *QUICK, "--out", d / "s"],
    "ripple": lambda f, d: ["ripple", f, "--steps", "110", "--out", d / "r"],
}


@pytest.mark.parametrize("command", list(COMMANDS))
@pytest.mark.parametrize("case", list(DESIGN_CASES))
def test_a_design_file_value_pydantic_would_coerce_isrefused(refused, tmp_path, case,
                                                               command):
    sub, parts = DESIGN_CASES[case]
    f = _edit(DESIGNS / "ref2-spur.yaml", tmp_path, "d.yaml", sub)
    refused(tmp_path, *COMMANDS[command](f, tmp_path), parts=["d.yaml", *parts])


SIM = "design: ref2-spur\noperating_point: {speed_rpm: 2000, delta_p_bar: 50}\ncircuit: VT\n"


@pytest.mark.parametrize("text, parts", [
    pytest.param(SIM.replace("2000", "true"),
                 ["operating_point.speed_rpm: true is a YAML boolean, not a number",
                  "(allowed: above 0.0 .. 100000.0)"], id="speed-true"),
    pytest.param(SIM.replace("50}", ".nan}"),
                 ["operating_point.delta_p_bar: nan is not a finite number",
                  "(allowed: 0.0 .. 5000.0)"], id="pressure-nan"),
    pytest.param(SIM + "circuit: RT\n", ["circuit: key given twice (lines 3 and 4"],
                 id="circuit-twice"),
    pytest.param(SIM + "mechanics: {micromotion: 1}\n",
                 ["mechanics.micromotion: 1 is a number, not a yes/no value (allowed: true, false)"],
                 id="number-as-yes-no"),
    pytest.param(SIM + "geometry: {steps: .inf}\n", ["geometry.steps: inf is not a finite number"],
                 id="steps-inf"),
])
@pytest.mark.parametrize("command", ["simulate", "ripple", "map"])
def test_a_simulation_file_value_pydantic_would_coerce_isrefused(refused, tmp_path, text,
                                                                   parts, command):
    f = tmp_path / "sim.yaml"
    f.write_text(text)
    argv = {"simulate": ["simulate", f, "--out", tmp_path / "s"],
            "ripple": ["ripple", f, "--out", tmp_path / "r"],
            "map": ["map", f, "--speeds", "1000", "--pressures", "50", "--out", tmp_path / "m"],
            }[command]
    refused(tmp_path, *argv, parts=["sim.yaml", *parts])


@pytest.mark.parametrize("option, value", [("--speed-rpm", "nan"), ("--delta-p-bar", "inf")])
def test_a_non_finite_option_is_named(gearopt_cli, refused, tmp_path, option, value):
    refused(tmp_path, "simulate", "ref2-spur", option, value, "--out",
             tmp_path / "s", parts=[f"ref2-spur: {option} {value}", "is not a finite number"])


@pytest.mark.parametrize("sub, parts", [
    pytest.param((r"pop_size: 60", "pop_size: true"),
                 ["nsga2.pop_size: true is a YAML boolean, not a number", "(allowed: 4 .. 10000)"],
                 id="pop-size-true"),
    pytest.param((r"weights: \[0.5, 0.5\]", "weights: [.nan, 0.5]"),
                 ["mcdm.weights.0: nan is not a finite number"], id="weight-nan"),
    pytest.param((r"^seed: 1$", "seed: 1\nseed: 2"), ["seed: key given twice"], id="seed-twice"),
    pytest.param((r"tip_width_min: 0.0", "tip_width_min: .inf"),
                 ["constraints.tip_width_min: inf is not a finite number"], id="tip-width-inf"),
    pytest.param((r"backlash_check: true", "backlash_check: 1"),
                 ["constraints.backlash_check: 1 is a number, not a yes/no value"],
                 id="number-as-yes-no"),
    pytest.param((r"teeth: \[12, 14, 16\]", "teeth: [12, true]"),
                 ["teeth.1: true is a YAML boolean, not a number"], id="tooth-true"),
])
def test_a_campaign_value_pydantic_would_coerce_isrefused(refused, tmp_path, sub, parts):
    f = _edit(QUICKSTART, tmp_path, "c.yaml", sub)
    refused(tmp_path, "run", f, "--quiet", "--out", tmp_path / "runs",
             parts=["c.yaml", *parts])
    with pytest.raises(InputError):                       # the API reads it the same way
        api.load_campaign(f)


@pytest.mark.parametrize("sub, parts", [
    pytest.param((r"^eta1: 0.0$", "eta1: true"),
                 ["eta1: true is a YAML boolean, not a number"], id="boolean"),
    pytest.param((r"^eta1: 0.0$", "eta1: .nan"), ["eta1: nan is not a finite number"], id="nan"),
    pytest.param((r"^eta1: 0.0$", "eta1: 0.0\neta1: 0.1"),
                 ["eta1: key given twice (lines 12 and 13"], id="twice"),
    pytest.param((r"^eta1: 0.0$", "eta1: fast"), ["eta1: 'fast' is not a number"], id="word"),
    pytest.param((r"^kind: section4.4$", "kinds: section4.4"),
                 ["kind: required (allowed: section4.4, figure212, polygons)"], id="no-kind"),
])
def test_a_groove_layout_file_goes_through_the_same_reader(gearopt_cli, refused, tmp_path, sub, parts):
    f = _edit(GROOVES / "gear1-section8.3.yaml", tmp_path, "g.yaml", sub)
    refused(tmp_path, "simulate", "gear1", "--grooves", f, *GEAR1_QUICK, "--out",
             tmp_path / "s", parts=["gear1: grooves", "g.yaml", *parts])


def test_a_binary_groove_layout_is_not_a_text_yaml_file(gearopt_cli, refused, tmp_path):
    f = tmp_path / "g.yaml"
    f.write_bytes(bytes(range(256)))
    refused(tmp_path, "simulate", "gear1", "--grooves", f, *GEAR1_QUICK, "--out",
             tmp_path / "s", parts=["g.yaml", "not a text YAML file"])


# ---- 2. messages that misled ---------------------------------------------------------------

@pytest.mark.parametrize("command, argv", [
    ("ripple", ["ripple", "nosuch", "--out", "{d}/r"]),
    ("map", ["map", "nosuch", "--speeds", "1000", "--pressures", "50", "--out", "{d}/m"]),
    ("simulate", ["simulate", "nosuch", "--out", "{d}/s"]),
])
def test_each_command_names_itself(gearopt_cli, refused, tmp_path, command, argv):
    argv = [a.format(d=tmp_path) for a in argv]
    refused(tmp_path, *argv,
             parts=[f"gearopt: error: {command}: 'nosuch' is neither a file nor a shipped design"])


def test_ripple_names_the_option_that_set_a_bad_value(gearopt_cli, refused, tmp_path):
    refused(tmp_path, "ripple", "gear1", "--speed-rpm", "-5", "--out",
             tmp_path / "r", parts=["gear1: --speed-rpm -5.0: operating_point.speed_rpm",
                                    "(allowed: above 0.0 .. 100000.0)"])


@pytest.mark.parametrize("argv", [["evaluate", "{f}"], ["profile", "{f}", "--out", "{d}/p.csv"],
                                  ["simulate", "{f}", "--out", "{d}/s"]])
def test_a_folder_given_as_a_design_is_named_a_folder(gearopt_cli, refused, tmp_path, argv):
    (tmp_path / "adir").mkdir()
    argv = [a.format(f=tmp_path / "adir", d=tmp_path) for a in argv]
    refused(tmp_path, *argv, parts=["adir' is a folder",
                                                  "allowed: a YAML file or a shipped design name"])


# ---- 3. geometry that cannot be built, numbers that cannot be ------------------------------

def _three_teeth(tmp_path):
    # ref2-spur with 3 teeth at its dual-flank distance: the flanks cross 0.41 modules below
    # the tip (tip width -0.4079 module units)
    return _edit(DESIGNS / "ref2-spur.yaml", tmp_path, "z3.yaml", (r"^teeth: 11$", "teeth: 3"),
                 (r"^center_distance_mm: 31.79\n", ""))


@pytest.mark.parametrize("argv", [
    pytest.param(["geometry", "{f}", "--steps", "60", "--out", "{d}/g"], id="geometry"),
    pytest.param(["simulate", "{f}", "--steps", "60", "--out", "{d}/s"], id="simulate"),
    pytest.param(["profile", "{f}", "--out", "{d}/p.csv"], id="profile-analytic"),
    pytest.param(["profile", "{f}", "--generator", "cutting", "--out", "{d}/p.csv"],
                 id="profile-cutting"),
])
def test_a_three_tooth_design_is_refused_before_any_polygon(gearopt_cli, refused, tmp_path, argv):
    f = _three_teeth(tmp_path)
    argv = [a.format(f=f, d=tmp_path) for a in argv]
    refused(tmp_path, *argv,
             parts=["z3.yaml: cannot be built: tip width -0.4079 module units",
                    "allowed: tip width >= 0"])


def test_a_three_tooth_design_evaluates_infeasible_without_a_negative_contact_ratio(tmp_path):
    rec = api.evaluate_design(_three_teeth(tmp_path))
    assert rec["feasible"] is False and "eq298" in rec["reasons"]
    assert rec["contact_ratio"] is None                       # -0.0917 before: blanked
    assert "no physical contact ratio (negative or undefined: not reported)" in rec["reasons"]


def test_far_centre_distance_and_negative_addendum_report_no_negative_displacement():
    """At 500 mm (a gear1 pair meshes between 35.0 and 37.07 mm) the model's displacement is
    -7828 cc/rev: not reported, with the reason; a negative addendum through the API (the
    design file refuses it) gives no negative contact ratio or displacement."""
    pair = api.load_design("gear1")
    import dataclasses

    far = api.evaluate_design(dataclasses.replace(pair, center_distance=0.5))
    assert far["feasible"] is False and far["displacement_cc_rev"] is None
    assert any(r.startswith("no physical displacement") for r in far["reasons"])
    neg = api.evaluate_design(dataclasses.replace(pair, addendum=-1.0 / 2.5))
    assert neg["feasible"] is False and neg["reasons"]
    for key in ("displacement_cc_rev", "contact_ratio", "contact_ratio_operating", "of2"):
        assert neg[key] is None or neg[key] >= 0, (key, neg[key])
    assert isinstance(pair, GearPair)


REF3 = DESIGNS / "ref3.yaml"


@pytest.mark.parametrize("sub, parts", [
    pytest.param((r"^teeth: 8$", "teeth: 3"),
                 ["addendum_radius_mm = 18.755: allowed 7.7020", ".. 8.7739 (the tip R + r of "
                  "Eq 35 for 3 teeth at 28 deg)"], id="three-teeth"),
    pytest.param((r"^transverse_pressure_angle_deg: 28.0$", "transverse_pressure_angle_deg: 89"),
                 ["addendum_radius_mm = 18.755: allowed 16.0548", ".. 16.0548"], id="89-deg"),
    pytest.param((r"^transverse_pressure_angle_deg: 28.0$", "transverse_pressure_angle_deg: 5"),
                 ["transverse_pressure_angle_deg = 5: the involute does not reach the root arc "
                  "with 8 teeth (Eq 36; allowed: >= 11.1087)"], id="5-deg"),
])
def test_a_cchgp_whose_tip_is_not_on_its_profile(gearopt_cli, refused, tmp_path, sub, parts):
    """Ref 3's tip check: the truncated tip lies between the involute's end and R + r."""
    f = _edit(REF3, tmp_path, "c.yaml", sub)
    rec = api.evaluate_design(f)
    assert rec["feasible"] is False and parts[0] in rec["reasons"][0]
    assert rec["displacement_truncated_cc_rev"] is None     # 62.97 above the ideal 7.72 before
    for argv in (["simulate", f, "--out", tmp_path / "s"],
                 ["geometry", f, "--out", tmp_path / "g"], ["profile", f, "--out",
                                                             tmp_path / "p.csv"]):
        refused(tmp_path, *argv, parts=["c.yaml: cannot be built:", *parts])


def test_ref3_itself_is_feasible_and_its_tip_in_range():
    rec = api.evaluate_design("ref3")
    assert rec["feasible"] is True and rec["reasons"] == []
    assert rec["displacement_truncated_cc_rev"] == pytest.approx(18.736, abs=5e-4)   # E19
    d = CchgpDesign(**{k: v for k, v in __import__("yaml").safe_load(REF3.read_text()).items()})
    assert d.problems() == []


@pytest.mark.parametrize("end, ok", [(10.0, False), (290.0, True), (300.0, False)])
def test_a_casing_opening_end_is_honoured_orrefused(refused, tmp_path, end, ok):
    """The chamber model opens the casing symmetrically: end = 360 - start (70 -> 290)."""
    f = _edit(REF3, tmp_path, "c.yaml", (r"^casing_opening_end_deg: 290.0$",
                                         f"casing_opening_end_deg: {end}"))
    if ok:
        assert api.evaluate_design(f)["feasible"] is True
        return
    refused(tmp_path, "evaluate", f,
             parts=[f"casing_opening_end_deg = {end:g}: the chamber model opens the casing "
                    "symmetrically", "(allowed: 360 - casing_opening_start_deg = 290, or omit it)"])


# ---- 4. a report over a folder of another kind -----------------------------------------------

def test_build_report_refuses_a_simulation_folder_and_leaves_its_report(gearopt_cli, refused, tmp_path):
    sim = tmp_path / "sim"
    sim.mkdir()
    (sim / "summary.json").write_text("{}")
    (sim / "timeseries.parquet").write_bytes(b"PAR1")
    (sim / "report.html").write_bytes(b"<html>6.6 MB of simulation report</html>")
    for name in ("campaign.yaml", "pareto.csv", "selected.csv", "evaluations.parquet"):
        (sim / name).write_text("")           # even with a campaign's file names beside
    before = {p: p.read_bytes() for p in sorted(sim.rglob('*')) if p.is_file()}
    with pytest.raises(InputError, match="a simulation folder, not a kinematic campaign run"):
        api.build_report(sim)
    assert {p: p.read_bytes() for p in sorted(sim.rglob('*')) if p.is_file()} == before
    refused(tmp_path, "report", sim,
             parts=["sim: a simulation folder, not a kinematic campaign run",
                    "allowed: the folder of gearopt run or api.run_campaign"])


# ---- 5. the size of an operating map ---------------------------------------------------------

def test_a_map_beyond_400_points_is_refused_with_its_count_and_time(gearopt_cli, refused, tmp_path):
    line = refused(tmp_path, "map", "ref2-spur", "--speeds", "1000:2000:200",
                    "--pressures", "20:250:200", "--out", tmp_path / "m",
                    parts=["map: 40000 points (200 speeds x 200 pressures)",
                           "more than the 400 allowed", "give --max-points 40000"])
    # 40000 points of 3 to 40 revolutions at about 2 s each on 2 processes
    assert "about 33.3 h to 444.4 h (3 to 40 revolutions a point, about 2 s each)" in line
    assert not (tmp_path / "m").exists()


def test_max_points_lets_a_larger_map_past_the_limit(gearopt_cli, refused, tmp_path):
    (tmp_path / "m").mkdir()
    (tmp_path / "m" / "keep.txt").write_text("earlier\n")
    # past the size check, the next one (the folder) refuses: nothing runs
    refused(tmp_path, "map", "ref2-spur", "--speeds", "1000:2000:30",
             "--pressures", "20:250:20", "--max-points", "600", "--out", tmp_path / "m",
             parts=["map: --out", "exists and is not empty"])


def test_map_design_takes_the_same_limit():
    with pytest.raises(InputError, match=r"401 points .* more than the 400 allowed"):
        api.map_design("ref2-spur", list(np.linspace(1000, 2000, 401)), [50.0], "unused")


def test_a_map_says_its_simulations_and_time_before_it_starts(gearopt_cli, tmp_path):
    code, out, err = gearopt_cli("map", "ref2-spur", "--speeds", "1000", "--pressures", "50",
                                 *QUICK, "--out", tmp_path / "m")
    assert code == 0, err
    first = err.splitlines()[0]
    # 1 point of 1 revolution at about 2 s on 1 process
    assert first == ("map: 1 simulation (1 speed x 1 pressure) on 1 process: about 2.0 s to "
                     "2.0 s (1 to 1 revolutions a point, about 2 s each)")


# ---- 6. a saved chamber table is the table of its input ----------------------------------------

@pytest.fixture(scope="module")
def table(tmp_path_factory, gearopt_cli):
    folder = tmp_path_factory.mktemp("table")
    code, _, err = gearopt_cli("geometry", "ref2-spur", "--steps", "110", "--n-jobs", "1",
                               "--out", folder / "g")
    assert code == 0, err
    code, _, err = gearopt_cli("geometry", "ref2-spur", "--steps", "110", "--n-jobs", "1",
                               "--center-distance-mm", "32", "--out", folder / "g32")
    assert code == 0, err
    return folder / "g" / "geometry.npz", folder / "g32" / "geometry.npz"


@pytest.mark.parametrize("sub, parts", [
    pytest.param((r"^addendum_mm: 3.4$", "addendum_mm: 3.3"),
                 ["addendum 1.17647 (table) vs 1.14187 (input)"], id="addendum"),
    pytest.param((r"^fillet_radius_drive_mm: 0.4\nfillet_radius_coast_mm: 0.4$",
                  "fillet_radius_drive_mm: 0.3\nfillet_radius_coast_mm: 0.3"),
                 ["rho_d 0.138408 (table) vs 0.103806 (input)"], id="fillet"),
    pytest.param((r"^profile_shift: 0.0$", "profile_shift: 0.05"),
                 ["profile_shift 0 (table) vs 0.05 (input)"], id="profile-shift"),
    pytest.param((r"^dedendum_mm: 3.43$", "dedendum_mm: 3.5"),
                 ["dedendum 1.18685 (table) vs 1.21107 (input)"], id="dedendum"),
    pytest.param((r"^pressure_angle_drive_deg: 22.0$", "pressure_angle_drive_deg: 21.0"),
                 ["alpha_d 22 deg (table) vs 21 deg (input)"], id="pressure-angle"),
])
def test_a_table_of_another_design_is_refused_naming_what_differs(gearopt_cli, refused, tmp_path, table,
                                                                   sub, parts):
    """Issue 27: a table of another addendum gave eta_v -49.75 (0.812 on the right design)."""
    f = _edit(DESIGNS / "ref2-spur.yaml", tmp_path, "d.yaml", sub)
    if "profile_shift" in sub[1]:         # shifted: its own dual-flank centre distance
        f = _edit(f, tmp_path, "d.yaml", (r"^center_distance_mm: 31.79\n", ""))
    if "pressure_angle_drive" in sub[1]:
        f = _edit(f, tmp_path, "d.yaml", (r"^pressure_angle_coast_deg: 22.0$",
                                          "pressure_angle_coast_deg: 21.0"))
    refused(tmp_path, "simulate", f, "--geometry", table[0], "--out",
             tmp_path / "s", parts=["d.yaml: geometry table: built for another input:", *parts,
                                    "rebuild it: leave the saved table out"])


def test_a_table_of_another_centre_distance_isrefused(refused, tmp_path, table):
    refused(tmp_path, "simulate", "ref2-spur", "--geometry", table[1], "--out",
             tmp_path / "s", parts=["center_distance 32 mm (table) vs 31.79 mm (input)"])


def _rewrite(src, dst, change):
    from gearmodel.chambers.table import GeometryTable

    t = GeometryTable.load(src)
    change(t.inputs)
    t.save(dst)
    return dst


@pytest.mark.parametrize("change, part", [
    pytest.param(lambda d: d.pop("shaped_by"), "no record of the design and geometry", id="none"),
    pytest.param(lambda d: d["shaped_by"]["design"].update(addendum=1.14187), "does not match "
                 "its SHA-256 (the file was altered)", id="altered"),
])
def test_a_table_without_its_record_or_with_an_altered_one_isrefused(refused, tmp_path,
                                                                      table, change, part):
    f = _rewrite(table[0], tmp_path / "t.npz", change)
    refused(tmp_path, "simulate", "ref2-spur", "--geometry", f, "--out",
             tmp_path / "s", parts=["ref2-spur: geometry table:", part])


def test_the_api_refuses_a_table_of_another_design(tmp_path, table):
    f = _edit(DESIGNS / "ref2-spur.yaml", tmp_path, "d.yaml",
              (r"^dedendum_mm: 3.43$", "dedendum_mm: 3.5"))
    with pytest.raises(InputError, match=r"dedendum 1.18685 \(table\) vs 1.21107 \(input\)"):
        api.simulate_design(f, geometry=table[0], max_revolutions=1)


def test_the_table_of_its_own_design_is_used(gearopt_cli, tmp_path, table):
    code, _, err = gearopt_cli("simulate", "ref2-spur", "--geometry", table[0],
                               "--max-revolutions", "1", "--json", "--out", tmp_path / "s")
    assert code == 0, err
    from gearmodel.chambers.table import GeometryTable

    rec = GeometryTable.load(tmp_path / "s" / "geometry.npz").inputs
    assert rec["shaped_by"]["geometry"]["steps"] == 110 and len(rec["shaped_by_sha256"]) == 64
