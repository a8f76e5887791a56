"""``gearopt simulate``: one real run end to end, geometry reuse, refusals and input errors.

The simulator is slow (seconds per revolution), so one cheap real case is run once per module
(Ref 2 spur at 31.79 mm, 3000 rpm / 50 bar, 110 steps, 3 revolutions: about 10 s) and reused;
the shipped simulation files are only loaded and resolved, not run.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from gearopt.cli.main import main

ROOT = Path(__file__).resolve().parents[3]
SIMULATIONS = ROOT / "campaigns" / "simulations"
REF2 = yaml.safe_load((ROOT / "src" / "gearmodel" / "data" / "designs" / "ref2-spur.yaml").read_text())

RUN = ["simulate", "ref2-spur", "--center-distance-mm", "31.79", "--speed-rpm", "3000",
       "--delta-p-bar", "50", "--steps", "110", "--max-revolutions", "2", "--n-jobs", "1"]
FILES = ("geometry.npz", "timeseries.parquet", "summary.json", "history.csv", "simulation.yaml",
         "report.html", "forces.parquet")     # forces.parquet: loads on the gears
KEYS = ("volumetric_efficiency", "mean_outlet_flow_lpm", "kinematic_mean_flow_lpm",
        "flow_ripple_p2p_lpm", "flow_ripple_rms_lpm", "pressure_ripple_p2p_bar",
        "ripple_fundamental_per_rev", "max_chamber_pressure_bar", "min_chamber_pressure_bar",
        "max_gas_volume_fraction", "revolutions", "seconds_per_revolution")
#: summary entries that may differ between identical runs
TIMING = {"seconds_per_revolution", "geometry_seconds", "simulation_seconds", "geometry_reused",
          "geometry_file"}


def _cli(argv):
    """``(status, stdout, stderr)`` of ``gearopt`` run in-process."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def run1(tmp_path_factory):
    out = tmp_path_factory.mktemp("sim") / "ref2"
    code, stdout, stderr = _cli(RUN + ["--json", "--out", str(out)])
    assert code == 0, stderr
    return out, stdout, stderr


def _snapshot(folder):
    return {p.name: (p.stat().st_size, p.stat().st_mtime_ns) for p in sorted(folder.iterdir())}


def test_end_to_end_files_and_numbers(run1):
    from gearmodel.chambers.table import GeometryTable

    out, stdout, _ = run1
    assert sorted(p.name for p in out.iterdir()) == sorted(FILES)
    s = json.loads((out / "summary.json").read_text())
    assert json.loads(stdout) == s                       # --json prints the summary
    for k in KEYS:
        assert k in s and isinstance(s[k], (int, float)) and math.isfinite(s[k]), k
    assert (s["design"], s["circuit"], s["fluid"], s["grooves"]) == (
        "ref2-spur", "VT", "iso-vg46-table11", "section4.4")
    assert s["contact_mode"] == "dual-flank" and s["revolutions"] == 2 and s["steps"] == 110
    assert s["speed_rpm"] == 3000 and s["delta_p_bar"] == pytest.approx(50.0)
    assert 0.5 < s["volumetric_efficiency"] < 1.0
    assert s["ripple_fundamental_per_rev"] == 22          # 2N: dual flank, 11 teeth
    # the numbers come from the files of the run
    df = pd.read_parquet(out / "timeseries.parquet")
    for col in ("phi_rad", "phi_deg", "t_s", "outlet_flow_m3s", "inlet_flow_m3s",
                "kinematic_flow_m3s", "outlet_flow_lpm", "kinematic_flow_lpm", "p_inlet_pa",
                "p_outlet_pa", "p_outlet_bar", "p_V1_0_pa", "p_V2_10_pa", "leak_RL_m3s",
                "leak_LL_m3s", "leak_DL_m3s", "mdot_outlet_kgs"):
        assert col in df.columns, col
    # samples at most 0.1 deg apart on a multiple of the 110-step grid (the ripple
    # metrics of grid samples missed pulses narrower than a step)
    assert len(df) == 110 * 33 and np.all(np.diff(df["phi_rad"]) > 0)
    # the mean is the exact cycle mean (integrated outlet mass at the mean port density);
    # the 3630 samples of the last revolution give it to a fraction of a percent
    assert s["mean_outlet_flow_lpm"] == pytest.approx(df["outlet_flow_m3s"].mean() * 60e3,
                                                      rel=1e-2)
    if "mass_per_revolution_kg" in s:
        q = s["mass_per_revolution_kg"]["outlet"] / (60.0 / 3000) / s["port_density_kg_m3"]["outlet"]
        assert s["mean_outlet_flow_lpm"] == pytest.approx(q * 60e3, rel=1e-12)
    else:
        assert s["mean_outlet_flow_lpm"] == pytest.approx(df["outlet_flow_lpm"].mean(), rel=1e-12)
    assert s["flow_ripple_p2p_lpm"] == pytest.approx(np.ptp(df["outlet_flow_lpm"]), rel=1e-9)
    assert s["flow_ripple_rms_lpm"] == pytest.approx(np.std(df["outlet_flow_lpm"]), rel=1e-9)
    assert s["volumetric_efficiency"] == pytest.approx(
        s["mean_outlet_flow_lpm"] / s["kinematic_mean_flow_lpm"], rel=1e-12)
    table = GeometryTable.load(out / "geometry.npz")
    assert table.n_steps == 110 and table.teeth == 11
    assert table.center_distance == pytest.approx(31.79e-3, rel=1e-12)
    assert s["kinematic_mean_flow_lpm"] == pytest.approx(table.displacement * 3000 * 1e3,
                                                         rel=1e-12)
    assert s["displacement_cc_rev"] == pytest.approx(table.displacement * 1e6, rel=1e-12)
    assert s["displacement_cc_rev"] == pytest.approx(22.27, rel=5e-3)      # Table 3
    hist = pd.read_csv(out / "history.csv")
    assert list(hist["revolution"]) == [1, 2]
    # per revolution: the sampled mean outlet flow (the last one is the Parquet revolution)
    assert hist["mean_outlet_flow_lpm"].iloc[-1] == pytest.approx(df["outlet_flow_lpm"].mean(),
                                                                   rel=1e-9)
    page = (out / "report.html").read_text()
    assert page.count("plotly-graph-div") >= 5 and "Figures 135, 141" in page
    assert "harmonic order" in page and "Convergence" in page


def test_resolved_simulation_yaml_reproduces_the_inputs(run1):
    from gearmodel.chambers.table import GeometryTable
    from gearopt.inputs.simulation import load_simulation
    from gearopt.inputs.simulation_si import prepare, resolved_dict

    out, _, _ = run1
    s = json.loads((out / "summary.json").read_text())
    spec, base = load_simulation(out / "simulation.yaml")
    assert spec.design["name"] == "ref2-spur" and spec.geometry.steps == 110
    assert spec.operating_point.speed_rpm == 3000 and spec.solver.max_revolutions == 2
    prep = prepare(spec, "simulation.yaml", base)
    assert resolved_dict(prep, GeometryTable.load(out / "geometry.npz")) == s["inputs"]


def test_rerun_into_the_same_folder_is_refused(run1):
    out = run1[0]
    before = _snapshot(out)
    code, stdout, stderr = _cli(RUN + ["--out", str(out)])
    assert code == 2 and stdout == ""
    assert stderr.count("\n") == 1 and "not empty" in stderr and "overwritten" in stderr
    assert _snapshot(out) == before


def test_api_simulate_design(run1):
    from gearopt import api

    out = run1[0]
    result, table = api.simulate_design(
        "ref2-spur", speed_rpm=3000, delta_p_bar=50, geometry=out / "geometry.npz",
        solver={"max_revolutions": 1, "min_revolutions": 1})
    assert table.n_steps == 110 and result.metrics["revolutions"] == 1
    assert result.metrics["kinematic_mean_flow_lpm"] == pytest.approx(
        table.displacement * 3000 * 1e3, rel=1e-12)
    assert result.pressures["V1"].shape == (110 * 33, 11)     # output_samples(110)


def _sim_yaml(tmp_path, **changes):
    d = yaml.safe_load((SIMULATIONS / "ref2-spur-vt.yaml").read_text())
    for path, value in changes.items():
        *parents, leaf = path.split("__")
        node = d
        for p in parents:
            node = node.setdefault(p, {})
        node[leaf] = value
    f = tmp_path / "sim.yaml"
    f.write_text(yaml.safe_dump(d, sort_keys=False))
    return str(f)


def _groove_file(tmp_path, **keys):
    f = tmp_path / "g.yaml"
    f.write_text(yaml.safe_dump({"name": "test", "kind": "section4.4", **keys}))
    return "g.yaml"                      # relative to the simulation file


# id -> (argv after "simulate" (a callable of tmp_path for files), substrings of the error)
BAD = {
    "negative-speed": (["ref2-spur", "--speed-rpm", "-100"],
                       ["--speed-rpm", "operating_point.speed_rpm", "greater than 0",
                        "allowed: above 0.0 .. 100000.0"]),
    "rt-without-pressure-rise": (["ref2-spur", "--circuit", "RT", "--delta-p-bar", "0"],
                                 ["operating_point.delta_p_bar", "RT", "above the inlet",
                                  "allowed: delta_p_bar > 0"]),
    "unknown-fluid": (["ref2-spur", "--fluid", "water"],
                      ["--fluid water", "fluid", "allowed: iso-vg46-table11, iso-vg46-50c, stiff"]),
    "unknown-grooves": (["ref2-spur", "--grooves", "spiral"],
                        ["grooves", "'spiral'", "allowed: none, section4.4", "gear1-section8.3"]),
    "grooves-on-cchgp": (["ref3", "--grooves", "section4.4"], ["grooves", "allowed: none"]),
    "missing-geometry": (["ref2-spur", "--geometry", "nowhere/geometry.npz"],
                         ["--geometry", "nowhere/geometry.npz", "not found"]),
    "steps-not-multiple": (["ref2-spur", "--steps", "100"],
                           ["geometry.steps", "multiple of 2N = 22", "allowed"]),
    "steps-too-few": (["ref2-spur", "--steps", "20"], ["geometry.steps", "allowed: 60 .. 100000"]),
    "unknown-design": (["ref9"], ["ref9", "neither a file nor a shipped design", "ref2-spur"]),
    "yaml-unknown-key": (lambda t: [_sim_yaml(t, colour="red")],
                         ["sim.yaml", "colour", "unknown key", "allowed keys", "operating_point"]),
    "yaml-unknown-nested-key": (lambda t: [_sim_yaml(t, leakage__gap_um=20)],
                                ["leakage.gap_um", "unknown key", "lateral_gap_um"]),
    "yaml-out-of-range": (lambda t: [_sim_yaml(t, leakage__lateral_gap_um=5000)],
                          ["sim.yaml", "leakage.lateral_gap_um", "allowed: 0.0 .. 1000.0"]),
    "yaml-speed-out-of-range": (lambda t: [_sim_yaml(t, operating_point__speed_rpm=0)],
                                ["operating_point.speed_rpm", "allowed: above 0.0 .. 100000.0"]),
    "yaml-bad-circuit": (lambda t: [_sim_yaml(t, circuit="open")],
                         ["circuit", "allowed: VT, RT"]),
    "yaml-grooves-file-missing": (lambda t: [_sim_yaml(t, grooves="nowhere/min.yaml")],
                                  ["sim.yaml: grooves", "nowhere/min.yaml", "not found",
                                   "or a .yaml file"]),
    "yaml-grooves-file-bad-eta": (lambda t: [_sim_yaml(t, grooves=_groove_file(t, eta1=1.5))],
                                  ["sim.yaml: grooves", "g.yaml", "outside [0, 1]"]),
    "yaml-inline-design-bad-key": (lambda t: [_sim_yaml(t, design={**REF2, "colour": 1})],
                                   ["sim.yaml: design: colour", "unknown key", "module_mm"]),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_input_is_one_line_naming_the_field(case, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    argv, needles = BAD[case]
    argv = argv(tmp_path) if callable(argv) else argv
    code, stdout, stderr = _cli(["simulate", *argv, "--out", "out"])
    assert code == 2 and stdout == ""
    assert stderr.startswith("gearopt: error: ") and stderr.count("\n") == 1, stderr
    for n in needles:
        assert n in stderr, (n, stderr)
    assert not (tmp_path / "out").exists()


def test_unreadable_geometry_file(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "broken.npz").write_bytes(b"not a zip file")
    code, _, stderr = _cli(["simulate", "ref2-spur", "--geometry", "broken.npz", "--out", "o"])
    assert code == 2 and stderr.count("\n") == 1 and "not a GearOpt geometry table" in stderr


SHIPPED = {
    "ref2-spur-vt": ("ref2-spur", "VT", "ref2-spur-section4.4", 31.79),
    "ref2-spur-rt": ("ref2-spur", "RT", "ref2-spur-section4.4", 31.79),
    "ref2-helical-vt": ("ref2-helical", "VT", "section4.4", 31.79),
    "ref2-helical-rt": ("ref2-helical", "RT", "section4.4", 31.79),
    "ref2-helical-rt-single-dc": ("ref2-helical", "RT", "section4.4", 31.79),
    "ref3": ("ref3", "VT", "none", None),
    "gear1-grooves": ("gear1", "VT", "gear1-section8.3", 35.0),
    "gear2-grooves": ("gear2", "VT", "gear2-section8.3", 35.0),
}


def test_shipped_simulation_files_validate():
    from gearopt.inputs.simulation import load_simulation
    from gearopt.inputs.simulation_si import prepare

    moving = {"ref2-helical-rt-micromotion": (2000, 200, 19.32e-3),
              "ref2-helical-breakin": (600, 250, 19.32e-3),
              "ref3-micromotion": (2000, 200, 18.78e-3)}
    films = {"ref2-helical-rt-films": ("static", False, (0.0, 0.0), "RT"),
             "ref2-helical-rt-films-dynamic": ("dynamic", True, (8.5e-3, 0.0), "RT"),
             "ref3-films": ("static", False, (0.0, 0.0), "VT"),
             "ref3-films-dynamic": ("dynamic", False, (12e-3, 6e-3), "VT"),
             "ref3-films-balanced": ("dynamic", False, (13.75e-3, 9.69e-3), "VT")}
    assert sorted(p.stem for p in SIMULATIONS.glob("*.yaml")) == sorted([*SHIPPED, *moving,
                                                                          *films])
    for name, (axial, micromotion, pistons, circuit) in films.items():
        # Ref 2 helical and Ref 3 with the Reynolds films
        spec, base = load_simulation(SIMULATIONS / f"{name}.yaml")
        prep = prepare(spec, name, base)
        assert prep.lateral.on and prep.lateral.axial == axial
        assert prep.lateral.gap == pytest.approx(20e-6) and prep.lateral.steps == 90
        assert prep.lateral.pistons == pytest.approx(pistons)
        assert prep.mechanics.micromotion == micromotion
        assert prep.operating_point.delta_p == pytest.approx(200e5) and prep.circuit == circuit
    for name, (speed, dp, casing) in moving.items():
        # Ref 2 helical on moving gears in the Figure 109 casing (25 um tips); Ref 3
        # in Table 4's casing, at its nominal centre distance only
        spec, base = load_simulation(SIMULATIONS / f"{name}.yaml")
        prep = prepare(spec, name, base)
        assert prep.mechanics.micromotion and prep.mechanics.clearance == pytest.approx(50e-6)
        assert prep.mechanics.wear == name.endswith("breakin")
        assert prep.casing_radius == pytest.approx(casing, rel=1e-12)
        assert prep.mechanics.center_distances == (1 if name.startswith("ref3") else 2)
        assert prep.operating_point.speed_rpm == speed
        assert prep.operating_point.delta_p == pytest.approx(dp * 1e5)
    for name, (design, circuit, grooves, cd) in SHIPPED.items():
        spec, base = load_simulation(SIMULATIONS / f"{name}.yaml")
        prep = prepare(spec, name, base)
        assert prep.design_name == design and prep.circuit == circuit
        assert prep.grooves == grooves and prep.fluid == "iso-vg46-table11"
        assert prep.operating_point.speed_rpm == 2000
        assert prep.operating_point.delta_p == pytest.approx(200e5)
        # the single-DC problem of Section 7.3.1 has sealed spaces
        assert prep.leakage.enabled == (not name.endswith("single-dc"))
        assert prep.leakage.lateral_gap == 20e-6
        assert prep.steps % (2 * prep.teeth) == 0
        if cd is not None:
            assert prep.center_distance == pytest.approx(cd * 1e-3, rel=1e-12)
        if design.startswith("ref2"):
            assert prep.casing_radius == pytest.approx(19.36e-3, rel=1e-12)
        if design == "ref3":
            assert prep.family == "cchgp" and prep.opening_angle == pytest.approx(np.radians(70))
        else:
            assert prep.layout is not None and not prep.warnings


def test_run_warnings_flag_an_rt_line_pressure_off_target():
    from types import SimpleNamespace

    from gearmodel.simulation.options import OperatingPoint, SimulationOptions
    from gearopt.services.simulate import run_warnings

    prep = SimpleNamespace(circuit="RT", operating_point=OperatingPoint.from_delta_p(2000, 200),
                           options=SimulationOptions())
    res = SimpleNamespace(metrics={"periodic": True, "mean_delivery_pressure_bar": 319.8},
                          history=[{"revolution": 10, "pressure_change": 1e-3}])
    (note,) = run_warnings(prep, res)
    assert "RT circuit" in note and "319.8" in note and "restriction_iterations" in note
    res.metrics["mean_delivery_pressure_bar"] = 203.0
    assert run_warnings(prep, res) == []
    res.metrics["periodic"] = False
    assert "not periodic after 10 revolutions" in run_warnings(prep, res)[0]
    # a sealed space beyond the fluid table (minimum-delivery grooves at 0 bar without
    # leakage reach 47542 bar for Ref 2 spur at 2000 rpm)
    res.metrics.update(periodic=True, max_chamber_pressure_bar=47542.0)
    (note,) = run_warnings(prep, res)
    assert "47542 bar" in note and "20000 bar" in note and "sealed" in note


def test_mechanics_block_and_forces_file(run1):
    """Fixed gears: the summary's mechanics block and forces.parquet agree, the
    torque is of the size of Delta p V / 2 pi, spur gears carry no axial load."""
    out, stdout, _ = run1
    s = json.loads((out / "summary.json").read_text())
    m = s["mechanics"]
    for key in ("axial_force_driver_N", "axial_force_driven_N", "axial_pressure_force_driver_N",
                "axial_contact_force_driver_N", "eq262_axial_force_N", "shaft_torque_Nm",
                "ideal_torque_Nm", "bearing_load_max_N"):
        assert key in m
    assert set(m["bearing_load_max_N"]) == {"driver_top", "driver_bottom", "driven_top",
                                            "driven_bottom"}
    assert m["axial_force_driver_N"] == 0.0 and m["eq262_axial_force_N"] == 0.0   # spur
    f = pd.read_parquet(out / "forces.parquet")
    assert f["shaft_torque_Nm"].mean() == pytest.approx(m["shaft_torque_Nm"], rel=1e-12)
    assert 0.8 < m["shaft_torque_Nm"] / m["ideal_torque_Nm"] < 1.3


#: summary entries that name the route rather than describe the result
ROUTE = TIMING | {"name", "description", "source"}


def _same_summary(a, b):
    """The two summaries agree in every entry but the route's own names and the timings."""
    def strip(s):
        return {k: v for k, v in s.items() if k not in ROUTE}

    a, b = strip(a), strip(b)
    a["inputs"] = {k: v for k, v in a["inputs"].items() if k not in ROUTE}
    b["inputs"] = {k: v for k, v in b["inputs"].items() if k not in ROUTE}
    assert a == b


def test_the_same_inputs_give_the_same_summary_by_every_route(tmp_path, monkeypatch):
    """CLI flags, a YAML file with the same inputs, the flags run's own
    ``simulation.yaml`` and the Python API give the same summary to the last digit (the
    chamber model and the integration are deterministic; before the tolerance fix two routes
    differed by 0.5 % in eta_v because the run ended on round-off, and until the default
    casing radius was resolved in metres a rerun of simulation.yaml differed by 4e-5 in the
    ripple RMS), and a saved table (``--geometry``) skips the chamber model with the same
    summary. One revolution per route keeps it cheap: the identity does not depend on how far
    the run goes."""
    from gearopt import api

    monkeypatch.chdir(tmp_path)
    flags = [a if a != "2" else "1" for a in RUN]            # --max-revolutions 1
    code, from_flags, err = _cli(flags + ["--json", "--out", "f"])
    assert code == 0, err
    from_flags = json.loads(from_flags)
    f = tmp_path / "same.yaml"
    f.write_text(yaml.safe_dump({
        "name": "same-inputs", "design": "ref2-spur",
        "operating_point": {"speed_rpm": 3000, "delta_p_bar": 50},
        "geometry": {"center_distance_mm": 31.79, "steps": 110},
        "solver": {"max_revolutions": 1, "min_revolutions": 1}}, sort_keys=False))
    code, from_yaml, err = _cli(["simulate", str(f), "--n-jobs", "1", "--json", "--out", "y"])
    assert code == 0, err
    code, again, err = _cli(["simulate", "f/simulation.yaml", "--n-jobs", "1", "--json",
                             "--out", "a"])
    assert code == 0, err
    _same_summary(from_flags, json.loads(from_yaml))
    _same_summary(from_flags, json.loads(again))
    result, _ = api.simulate_design("ref2-spur", speed_rpm=3000, delta_p_bar=50, steps=110,
                                    center_distance_mm=31.79,
                                    solver={"max_revolutions": 1, "min_revolutions": 1})
    for k in KEYS:
        if k not in TIMING:
            assert result.metrics[k] == from_flags[k], k
    # a saved table (--geometry) skips the chamber model and gives the same summary
    import gearmodel.chambers.revolution
    import gearmodel.chambers.table
    import gearopt.services.simulate

    def boom(*a, **k):
        raise AssertionError("the chamber model ran although --geometry was given")

    monkeypatch.setattr(gearmodel.chambers.table, "involute_table", boom)
    monkeypatch.setattr(gearmodel.chambers.revolution, "chamber_areas", boom)
    monkeypatch.setattr(gearopt.services.simulate, "build_table", boom)
    argv = [a for a in flags if a not in ("--steps", "110")]
    code, reused, err = _cli(argv + ["--geometry", "f/geometry.npz", "--json", "--out", "g"])
    assert code == 0, err
    reused = json.loads(reused)
    assert reused["geometry_reused"] is True and reused["geometry_seconds"] == 0.0
    assert {k: v for k, v in from_flags.items() if k not in TIMING} == \
        {k: v for k, v in reused.items() if k not in TIMING}
    assert (tmp_path / "g" / "geometry.npz").is_file()


def test_a_groove_layout_file_builds_its_section44_rule(tmp_path):
    """``grooves: FILE.yaml`` (the groove-layout schema): minimum delivery (eta = 1) with a
    porting overlap gives the grooves of :func:`section44_layout` with the same arguments; the
    resolved path is absolute so the run's simulation.yaml reruns from anywhere."""
    from shapely import equals_exact

    from gearmodel.grooves.placement import section44_layout
    from gearopt.inputs.simulation import load_simulation
    from gearopt.inputs.simulation_si import prepare

    f = Path(_sim_yaml(tmp_path, grooves=_groove_file(tmp_path, eta1=1.0, eta2=1.0,
                                                       overlap_deg=1.0)))
    spec, base = load_simulation(f)
    prep = prepare(spec, "sim.yaml", base)
    assert prep.spec.grooves == str((tmp_path / "g.yaml").resolve())
    layout = prep.layout
    ref = section44_layout(prep.pair, eta=1.0, eta2=1.0, overlap=math.radians(1.0))
    assert layout.parameters["eta1"] == 1.0 and layout.parameters["overlap_deg"] == 1.0
    for kind in ("delivery", "suction"):
        assert equals_exact(layout.groove(kind, "top"), ref.groove(kind, "top"), 1e-12)
