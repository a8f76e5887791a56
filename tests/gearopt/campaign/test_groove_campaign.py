"""Groove campaigns: the pipeline's guarantees on a surrogate of the simulator.

The simulator costs about a minute per candidate, so these tests replace
:func:`gearopt.services.grooves.simulate_point` (in process, ``n_jobs = 1``) by a closed form
of the openings (the ``groove_surrogate`` fixture of tests/conftest.py): the "ripple" is the
distance of the delivery groove's mean opening from a target and the "peak pressure" grows as the opening shrinks. What is tested is the campaign
around it: every candidate logged, a design never simulated twice, a crash resumed without
re-running a finished simulation and to the same selection, a failed simulation infeasible
with its reason, the baseline beside the result. The real simulator runs in the shipped
campaigns (the README's numbers) and in the slow Dask test.
"""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
import yaml

from gearopt.campaign.grooves import run_groove_campaign
from gearopt.errors import InputError
from gearopt.inputs.campaign import load_campaign

SIM = {"name": "g1", "design": "gear1",
       "operating_point": {"speed_rpm": 2000, "delta_p_bar": 200, "inlet_bar": 1.0},
       "circuit": "VT", "grooves": "gear1-section8.3",
       "geometry": {"center_distance_mm": 35.0, "steps": 112}}
CAMPAIGN = {"name": "g1", "problem": "grooves", "simulation": "sim.yaml",
            "search": {"initial": 5, "pop_size": 4, "generations": 2},
            "final": {"count": 2}, "seed": 3, "n_jobs": 1}


@pytest.fixture
def files(tmp_path):
    (tmp_path / "sim.yaml").write_text(yaml.safe_dump(SIM))

    def write(**changes):
        d = {**CAMPAIGN, **changes}
        f = tmp_path / "campaign.yaml"
        f.write_text(yaml.safe_dump(d))
        return f

    return tmp_path, write


def _run(monkeypatch, path, surrogate, **kw):
    import gearopt.services.grooves as sg

    monkeypatch.setattr(sg, "simulate_point", surrogate)
    return run_groove_campaign(load_campaign(path), path, verbose=False, **kw)


@pytest.fixture
def reference(files, monkeypatch, groove_surrogate):
    tmp, write = files
    f = write()
    s = groove_surrogate()
    run = _run(monkeypatch, f, s, out_dir=tmp / "ref")
    return run, s


def test_every_candidate_is_logged_once_with_the_baseline_beside(reference):
    run, s = reference
    ev = pd.read_parquet(run / "evaluations.parquet")
    meta = json.loads((run / "meta.json").read_text())
    # baseline point + 2 Section 4.4 seeds + 5 Sobol + up to 2 x 4 offspring, each simulated once (plus the
    # baseline runs: one, search grid = full grid)
    assert len(ev) == meta["evaluated"] == ev["key"].nunique()
    assert 8 <= len(ev) <= 16
    simulated = int((ev["status"] != "infeasible").sum())
    assert s.calls == simulated + 1 + 2          # + the baseline + two full re-simulations
    sel = pd.read_csv(run / "selected.csv")
    assert len(sel) == 2 and sel["full_status"].eq("ok").all()
    for col in ("baseline_flow_ripple_rms_lpm", "baseline_max_chamber_pressure_bar",
                "delivery_distance_mm", "suction_width_mm", "symmetry_mirror",
                "flow_ripple_rms_lpm_change_pct", "confirmed"):
        assert col in sel.columns
    # the baseline is a point of the space and was evaluated as a candidate too
    assert meta["baseline_point_exact"] is True
    assert ev.loc[0, "delivery_distance_mm"] == pytest.approx(1.7338100776298933)
    for f in ("report.html", "drawing.json", "front.csv", "campaign.yaml"):
        assert (run / f).is_file()


def test_killed_run_resumes_without_rerunning_and_selects_the_same(files, reference,
                                                                   monkeypatch, groove_surrogate):
    tmp, write = files
    run0, s0 = reference
    f = write()
    with pytest.raises(KeyboardInterrupt):
        _run(monkeypatch, f, groove_surrogate(fail_after=6), out_dir=tmp / "killed")
    run = next((tmp / "killed").iterdir())
    cached = len(list((run / "cache").glob("*.json")))
    assert cached == 5 and not (run / "selected.csv").exists()   # the baseline + 5 finished
    s = groove_surrogate()
    again = _run(monkeypatch, f, s, resume=run)
    assert again == run
    # nothing finished is simulated again: the resumed run does what the killed one left
    assert s.calls == s0.calls - 6
    a = pd.read_csv(run / "selected.csv")
    b = pd.read_csv(run0 / "selected.csv")
    pd.testing.assert_frame_equal(a, b)
    ev_a = pd.read_parquet(run / "evaluations.parquet").drop(columns=["seconds"])
    ev_b = pd.read_parquet(run0 / "evaluations.parquet").drop(columns=["seconds"])
    pd.testing.assert_frame_equal(ev_a, ev_b)


def test_failed_simulation_is_infeasible_with_its_reason(files, monkeypatch, groove_surrogate):
    tmp, write = files
    f = write(search={"initial": 12, "pop_size": 4, "generations": 0})
    run = _run(monkeypatch, f, groove_surrogate(fail_every=3), out_dir=tmp / "fail")
    ev = pd.read_parquet(run / "evaluations.parquet")
    failed = ev[ev["status"] == "failed"]
    assert len(failed) and failed["reason"].str.contains("integration failed").all()
    assert len(failed) == 5            # calls 3, 6, .., 15 of 16 (1: the baseline)
    assert not failed["feasible"].any() and failed["flow_ripple_rms_lpm"].isna().all()


def test_notch_campaign_seeds_the_baseline_with_notches(files, monkeypatch, groove_surrogate):
    tmp, write = files
    f = write(variables={"notch": True}, search={"initial": 2, "pop_size": 4, "generations": 0})
    run = _run(monkeypatch, f, groove_surrogate(), out_dir=tmp / "notch")
    ev = pd.read_parquet(run / "evaluations.parquet")
    # the baseline, two Section 4.4 layouts, the baseline with three notches, two Sobol points
    assert len(ev) == 8
    seeded = ev.iloc[3:6]
    assert (seeded["delivery_distance_mm"] == ev.loc[0, "delivery_distance_mm"]).all()
    assert seeded["notch_length_deg"].nunique() == 3
    meta = json.loads((run / "meta.json").read_text())
    lo, hi = meta["bounds_mm"]["notch_length_deg"]
    assert lo == pytest.approx(0.05 * 360 / 14) and hi == pytest.approx(1.5 * 360 / 14)
    assert meta["bounds_mm"]["notch_width_mm"][0] == pytest.approx(0.05 * 2.5)


def test_resume_refuses_another_campaign(files, reference):
    _, write = files
    run, _ = reference
    f = write(seed=4)
    with pytest.raises(InputError, match="another campaign"):
        run_groove_campaign(load_campaign(f), f, verbose=False, resume=run)


@pytest.mark.parametrize("bad, match", [
    ({"constraints": ["volumetric_efficiency > 0.9"]}, "allowed 'KEY >= NUMBER'"),
    ({"constraints": ["ripple >= 1"]}, "unknown key 'ripple'"),
    ({"objectives": ["torque"]}, "allowed volumetric_efficiency"),
    ({"search": {"min_revolutions": 5, "max_revolutions": 2}}, "min_revolutions = 5"),
    ({"variables": {"symmetry": "left"}}, "symmetry"),
    ({"problem": "gear"}, "problem = 'gear'"),
])
def test_bad_campaign_fields_are_named(files, bad, match):
    _, write = files
    with pytest.raises(InputError, match=match):
        load_campaign(write(**bad))


@pytest.mark.slow
def test_dask_scheduler_apart_matches_loky_with_the_simulator(tmp_path, dask_apart):
    """The same result on loky and Dask with the real simulator (one revolution per run on a
    112-step grid; the baseline and two Sobol candidates, about a minute per backend): a
    ``dask scheduler`` and two ``dask worker`` processes started apart give the loky result,
    every simulated value equal."""
    sim = {**SIM, "solver": {"max_revolutions": 1, "min_revolutions": 1}}
    (tmp_path / "sim.yaml").write_text(yaml.safe_dump(sim))
    base = {**CAMPAIGN, "n_jobs": 2, "final": {"count": 1},
            "search": {"initial": 2, "pop_size": 2, "generations": 0, "seed_etas": [],
                       "min_revolutions": 1, "max_revolutions": 1}}

    def run(name, **extra):
        f = tmp_path / f"{name}.yaml"
        f.write_text(yaml.safe_dump({**base, **extra}))
        return run_groove_campaign(load_campaign(f), f, out_dir=tmp_path / name, verbose=False)

    ref = run("loky")
    with dask_apart(tmp_path) as address:
        dask = run("dask", execution={"backend": "dask", "scheduler": address})
    a = pd.read_parquet(ref / "evaluations.parquet").drop(columns=["seconds"])
    b = pd.read_parquet(dask / "evaluations.parquet").drop(columns=["seconds"])
    assert len(a) == 3 and (a["status"] == "ok").all()
    pd.testing.assert_frame_equal(a, b)
    pd.testing.assert_frame_equal(pd.read_csv(ref / "selected.csv"),
                                  pd.read_csv(dask / "selected.csv"))


def test_gearopt_run_prints_the_selection_beside_the_baseline(files, monkeypatch, gearopt_cli,
                                                             chromium, groove_surrogate):
    import gearopt.services.grooves as sg

    tmp, write = files
    f = write(search={"initial": 3, "pop_size": 2, "generations": 1}, output=str(tmp / "cli"))
    monkeypatch.setattr(sg, "simulate_point", groove_surrogate())
    code, out, err = gearopt_cli("run", f, "--quiet")
    assert code == 0, err
    run = next((tmp / "cli").iterdir())
    assert out.strip() == str(run)
    assert "baseline" in err and "selected-0" in err and "against the baseline" in err
    # the report opens offline and plotly draws its three figures without an error
    html = (run / "report.html").read_text()
    assert html.count("Plotly.newPlot(") == 3
    dom, console = chromium(run / "report.html")
    assert dom.count("main-svg") >= 3, console
    assert not [c for c in console if "Error" in c], console


@pytest.mark.parametrize("name", ["grooves_gear1", "grooves_gear2"])
def test_shipped_groove_campaigns_load_and_start_from_their_baseline(name, repo_root):
    import math

    from gearmodel.grooves.space import GrooveSpace
    from gearopt.campaign.grooves import preparations
    from gearopt.inputs.grooves import simulation_path

    path = repo_root / "campaigns" / f"{name}.yaml"
    c = load_campaign(path)
    assert c.problem == "grooves" and c.variables.notch and c.variables.symmetry == "free"
    base, points = preparations(c, simulation_path(c, path))
    assert len(points) == 1 and points[0].circuit == "VT"
    space = GrooveSpace.for_pair(base.pair, math.radians(60.0), notch=True)
    x, _ = space.point_of(base.layout)
    # the Section 4.4 baseline is the space's point (the notch at its smallest)
    assert np.all(x[:6] > space.lower[:6]) and all(v < 0 for v in space.margins(x).values())
