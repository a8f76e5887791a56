"""The surface of :mod:`gearopt.api` (issue 26): run folders read back by ``load_run``, the
command line's one-line errors as typed exceptions, type hints on every public function
(``mypy --strict`` on the module), one ``n_jobs`` default and a clean ``help()``."""

from __future__ import annotations

import inspect
import json
import pydoc
import typing
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from gearopt import api
from gearopt.errors import InputError, SolverError, cli_message

ROOT = Path(__file__).resolve().parents[2]
SRC = ROOT / "src"
TIMING = {"seconds_per_revolution", "geometry_seconds", "simulation_seconds", "geometry_reused",
          "geometry_file", "inputs"}


# ----------------------------------------------------------------------------------------
# load_run
# ----------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def quickstart(tmp_path_factory):
    """The shipped quickstart campaign run through the API (about 15 s on two cores)."""
    out = tmp_path_factory.mktemp("runs")
    return api.run_campaign(ROOT / "campaigns" / "quickstart.yaml", out_dir=out, verbose=False)


def test_load_run_of_a_quickstart_folder_gives_its_picks_and_global_front(quickstart):
    run = api.load_run(quickstart)
    assert isinstance(run, api.CampaignResult) and run.kind == "campaign"
    assert run.folder == quickstart and quickstart.name.startswith("quickstart-")
    pd.testing.assert_frame_equal(run.selected, pd.read_csv(quickstart / "selected.csv"))
    pareto = pd.read_csv(quickstart / "pareto.csv")
    pd.testing.assert_frame_equal(run.pareto, pareto)
    front = pareto[pareto["front"] == "global"].reset_index(drop=True)
    assert len(front) > 1
    pd.testing.assert_frame_equal(run.front, front)
    assert sorted(run.selected["teeth"]) == [12, 14, 16]
    # pymoo's Result: X the variables of the front, F its objectives, row for row
    assert run.variables == ["teeth", "x", "ha", "hb", "alpha_d_deg", "alpha_c_deg", "rho_d",
                             "rho_c"]
    np.testing.assert_array_equal(run.X, front[run.variables].to_numpy(dtype=float))
    np.testing.assert_array_equal(run.F, front[["of1", "of2"]].to_numpy(dtype=float))
    meta = json.loads((quickstart / "meta.json").read_text())
    config = json.loads((quickstart / "config.json").read_text())
    assert run.meta == meta and run.inputs == config["resolved"] and run.hash == config["hash"]
    assert run.inputs == yaml.safe_load((quickstart / "campaign.yaml").read_text())
    assert run.global_picks.to_dict("records") == meta["selected_global"]
    assert len(run.evaluations) == sum(c["evaluations"] for c in meta["tooth_counts"])
    pd.testing.assert_frame_equal(run.convergence, pd.read_csv(quickstart / "convergence.csv"))
    assert run.verified is None
    assert "3 picks" in repr(run)


def test_load_run_of_a_simulation_folder_gives_its_summary_and_time_series(tmp_path,
                                                                           gearopt_cli):
    folder = tmp_path / "sim"
    code, _, err = gearopt_cli("simulate", "ref2-spur", "--steps", "110", "--max-revolutions",
                               "1", "--n-jobs", "1", "--out", folder)
    assert code == 0, err
    sim = api.load_run(str(folder))
    assert isinstance(sim, api.SimulationFolderResult) and sim.kind == "simulation"
    summary = json.loads((folder / "summary.json").read_text())
    assert sim.summary == summary == sim.meta
    frame = sim.timeseries
    pd.testing.assert_frame_equal(frame, pd.read_parquet(folder / "timeseries.parquet"))
    assert {"phi_deg", "outlet_flow_lpm", "p_outlet_bar"} <= set(frame.columns)
    assert frame["outlet_flow_lpm"].mean() == pytest.approx(summary["mean_outlet_flow_lpm"],
                                                            rel=1e-3)
    pd.testing.assert_frame_equal(sim.history, pd.read_csv(folder / "history.csv"))
    pd.testing.assert_frame_equal(sim.forces, pd.read_parquet(folder / "forces.parquet"))
    assert sim.inputs["design"]["name"] == "ref2-spur"
    assert sim.inputs["geometry"]["steps"] == 110
    assert sim.geometry_file == folder / "geometry.npz" and sim.films_file is None

    # the API writes the same folder, and takes its geometry table back
    again = api.simulate_design("ref2-spur", steps=110, max_revolutions=1, n_jobs=1,
                                out=tmp_path / "api")
    mine = api.load_run(tmp_path / "api")
    assert set(mine.summary) == set(summary)
    for key, value in summary.items():
        if key not in TIMING:
            assert mine.summary[key] == value, key
    assert again.result.metrics["volumetric_efficiency"] == summary["volumetric_efficiency"]
    reused = api.simulate_design("ref2-spur", max_revolutions=1, geometry=sim.geometry_file)
    assert reused.table.n_steps == 110
    assert reused.result.metrics["volumetric_efficiency"] == summary["volumetric_efficiency"]


def test_load_run_of_ripple_and_map_folders(tmp_path):
    summary, _, _ = api.ripple_design("ref2-spur", delta_p_bar=100.0, steps=110, n_jobs=1,
                                      out=tmp_path / "ripple")
    ripple = api.load_run(tmp_path / "ripple")
    assert isinstance(ripple, api.RippleResult) and ripple.inputs is None
    assert ripple.summary["tau1_s"] == pytest.approx(summary["tau1_s"])
    pd.testing.assert_frame_equal(ripple.harmonics, pd.read_csv(tmp_path / "ripple" / "harmonics.csv"))
    assert "total_lpm" in ripple.series.columns
    frame, info = api.map_design("ref2-spur", [1000, 2000], [100], tmp_path / "map", steps=110,
                                 max_revolutions=1, n_jobs=1)
    grid = api.load_run(tmp_path / "map")
    assert isinstance(grid, api.MapResult)
    assert grid.speeds_rpm == [1000.0, 2000.0] and grid.pressures_bar == [100.0]
    assert len(grid.points) == len(frame) == 2 and grid.meta["points"] == info["points"]
    assert grid.inputs["geometry"]["steps"] == 110


def test_run_campaign_runs_a_groove_campaign_file_and_load_run_reads_it(tmp_path, monkeypatch,
                                                                      groove_surrogate):
    import gearopt.services.grooves as sg

    monkeypatch.setattr(sg, "simulate_point", groove_surrogate())
    (tmp_path / "sim.yaml").write_text(yaml.safe_dump({
        "name": "g1", "design": "gear1", "circuit": "VT", "grooves": "gear1-section8.3",
        "operating_point": {"speed_rpm": 2000, "delta_p_bar": 200},
        "geometry": {"center_distance_mm": 35.0, "steps": 112}}))
    f = tmp_path / "campaign.yaml"
    f.write_text(yaml.safe_dump({"name": "g1", "problem": "grooves", "simulation": "sim.yaml",
                                 "search": {"initial": 5, "pop_size": 4, "generations": 2},
                                 "final": {"count": 2}, "seed": 3, "n_jobs": 1}))
    folder = api.run_campaign(f, out_dir=tmp_path / "runs", verbose=False)
    run = api.load_run(folder)
    assert isinstance(run, api.GrooveCampaignResult) and run.kind == "grooves"
    pd.testing.assert_frame_equal(run.front, pd.read_csv(folder / "front.csv"))
    pd.testing.assert_frame_equal(run.selected, pd.read_csv(folder / "selected.csv"))
    assert run.objectives == ["flow_ripple_rms_lpm", "max_chamber_pressure_bar"]
    assert run.X.shape == (len(run.front), len(run.variables)) and len(run.variables) == 6
    assert run.F.shape == (len(run.front), 2)
    assert run.inputs["problem"] == "grooves" and run.inputs["simulation_input"]
    assert len(run.baseline) == 1 and set(run.series) >= {"baseline-0"}


def test_load_run_refuses_what_no_command_wrote(tmp_path):
    with pytest.raises(InputError, match="no such run folder"):
        api.load_run(tmp_path / "missing")
    with pytest.raises(InputError, match="not a run folder"):
        api.load_run(tmp_path)
    (tmp_path / "summary.json").write_text("{}")
    (tmp_path / "timeseries.parquet").write_text("")
    with pytest.raises(InputError, match=r"not a finished simulation folder \(simulation.yaml"):
        api.load_run(tmp_path)
    (tmp_path / "map.json").write_text("{not json")
    (tmp_path / "map.csv").write_text("speed_rpm\n1000\n")
    with pytest.raises(InputError, match="map.json: not valid JSON"):
        api.load_run(tmp_path)


# ----------------------------------------------------------------------------------------
# the command line's errors
# ----------------------------------------------------------------------------------------
def _cli_error(gearopt_cli, *argv):
    """The one-line message of a ``gearopt`` command refused with status 2."""
    code, _, err = gearopt_cli(*argv)
    assert code == 2, err
    lines = [x for x in err.splitlines() if x.startswith("gearopt: error: ")]
    assert len(lines) == 1, err
    return lines[0].removeprefix("gearopt: error: ")


def test_evaluate_design_takes_the_names_the_command_line_takes(gearopt_cli):
    for name in ("gear1", "ref3"):
        code, out, err = gearopt_cli("evaluate", name, "--json")
        assert code == 0, err
        assert api.evaluate_design(name) == json.loads(out)
    assert api.evaluate_design(api.load_design("gear1")) == api.evaluate_design("gear1")
    with pytest.raises(InputError) as exc:
        api.evaluate_design("gear9")
    assert str(exc.value) == _cli_error(gearopt_cli, "evaluate", "gear9")
    with pytest.raises(InputError, match="expected a GearPair"):
        api.evaluate_design(12)


def test_load_design_points_a_cchgp_to_the_api():
    with pytest.raises(InputError) as exc:
        api.load_design("ref3")
    msg = str(exc.value)
    assert "api.evaluate_design('ref3')" in msg and "gearopt evaluate" not in msg
    assert "\n" not in msg


@pytest.mark.parametrize("solver", [{"kernel": "fast"}, "fast", {"rtol": -1}])
def test_a_bad_solver_gives_the_command_lines_error(solver, tmp_path, gearopt_cli):
    f = tmp_path / "sim.yaml"
    f.write_text(yaml.safe_dump({"design": "ref2-spur"}))
    with pytest.raises(InputError) as exc:
        api.simulate_design(f, solver=solver)
    f.write_text(yaml.safe_dump({"design": "ref2-spur", "solver": solver}))
    assert str(exc.value) == _cli_error(gearopt_cli, "simulate", f, "--out", tmp_path / "out")
    assert str(exc.value).startswith(f"{f}: solver")
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("data", [{"name": "x", "teeth": "a"},
                                  {"name": "x", "teeth": [12], "sobol": {"n": 1}},
                                  {"teeth": [12]},
                                  {"name": "x", "teeth": [12], "problem": "other"}])
def test_load_campaign_of_a_bad_mapping_gives_the_command_lines_error(data, tmp_path,
                                                                      gearopt_cli):
    with pytest.raises(InputError) as exc:
        api.load_campaign(data)
    f = tmp_path / "c.yaml"
    f.write_text(yaml.safe_dump(data))
    cli = _cli_error(gearopt_cli, "run", f)
    assert cli.startswith(f"{f}: ")
    assert str(exc.value) == "campaign: " + cli.removeprefix(f"{f}: ")


def test_a_mapping_is_the_campaign_its_file_is():
    data = yaml.safe_load((ROOT / "campaigns" / "quickstart.yaml").read_text())
    shipped = api.load_campaign(ROOT / "campaigns" / "quickstart.yaml")
    assert api.load_campaign(data) == shipped
    # tuples, paths and numpy numbers are the lists, strings and numbers of a file
    data.update(teeth=(12, np.int64(14), 16), output=Path("runs"))
    assert api.load_campaign(data) == shipped
    assert api.load_campaign(shipped) is shipped
    with pytest.raises(InputError, match="^campaign: cannot represent"):
        api.load_campaign({**data, "output": object()})


def test_run_campaign_of_a_missing_file_gives_the_command_lines_error(tmp_path, monkeypatch,
                                                                      gearopt_cli):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(InputError) as exc:
        api.run_campaign("missing.yaml")
    assert str(exc.value) == _cli_error(gearopt_cli, "run", "missing.yaml")
    assert str(exc.value) == "campaign file not found: missing.yaml"
    assert list(tmp_path.iterdir()) == []
    _, _, err = gearopt_cli("run", "missing.yaml")
    assert cli_message(exc.value) == err.strip()
    assert cli_message(SolverError("integration failed at t = 1 s\ndetails")) == (
        "gearopt: failed: integration failed at t = 1 s")


# ----------------------------------------------------------------------------------------
# signatures, help() and the type checker
# ----------------------------------------------------------------------------------------
def _public_functions():
    return {n: getattr(api, n) for n in api.__all__ if inspect.isfunction(getattr(api, n))}


def test_every_public_function_is_typed_with_no_private_parameter():
    functions = _public_functions()
    assert {"load_run", "run_campaign", "simulate_design", "map_design"} <= set(functions)
    for name, f in functions.items():
        hints = typing.get_type_hints(f)
        assert "return" in hints, name
        for p in inspect.signature(f).parameters.values():
            assert not p.name.startswith("_"), (name, p.name)
            assert p.name in hints, (name, p.name)


def test_one_n_jobs_default_across_the_api():
    defaults = {name: inspect.signature(f).parameters["n_jobs"].default
                for name, f in _public_functions().items()
                if "n_jobs" in inspect.signature(f).parameters}
    assert len(defaults) >= 6 and set(defaults.values()) == {None}, defaults
    assert api.N_JOBS == 2


def test_help_lists_the_api_and_no_pydantic_internals():
    text = pydoc.render_doc(api, renderer=pydoc.plaintext)
    for name in api.__all__:
        assert name in text, name
    for noise in ("pydantic", "model_validate", "model_config", "__annotations__"):
        assert noise not in text, noise
    assert api.Campaign is not None and "Campaign" not in api.__all__   # importable, not listed


#: the modules of the API (its face, the run-folder readers, the errors it raises)
MYPY_FILES = ("api.py", "api_results.py", "errors.py")
MYPY_INI = """\
[mypy]
strict = True
follow_imports = silent
untyped_calls_exclude = gearmodel,gearopt

[mypy-pandas.*,yaml.*,pyarrow.*]
ignore_missing_imports = True
"""


def test_mypy_strict_passes_on_the_api(tmp_path):
    """``mypy --strict`` on the API's modules; the modules they import are read for their
    types but not checked (``follow_imports = silent``), and calls into them, untyped, are
    allowed (``untyped_calls_exclude``)."""
    mypy_api = pytest.importorskip("mypy.api")
    ini = tmp_path / "mypy.ini"
    ini.write_text(MYPY_INI)
    out, err, status = mypy_api.run(["--config-file", str(ini), "--cache-dir",
                                     str(tmp_path / "cache"),
                                     *(str(SRC / "gearopt" / f) for f in MYPY_FILES)])
    assert status == 0, out + err
