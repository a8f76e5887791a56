"""The pump campaign (problem: pump): its file, the choice of the picks on known records, and
(slow) a small campaign end to end, killed in every stage and resumed, and on a Dask cluster."""
from __future__ import annotations

import copy
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from gearmodel.errors import InputError
from gearopt import api
from gearopt.campaign.pump import run_pump_campaign, spread
from gearopt.campaign.pump_picks import choose_picks, requirement_checks, scores
from gearopt.inputs.campaign import load_campaign
from gearopt.inputs.pump import PumpCampaign
from gearopt.services.pump import MARGINS, UNJUDGED

pytestmark = pytest.mark.xdist_group("tiny-pump")

ROOT = Path(__file__).resolve().parents[3]


def test_the_shipped_pump_campaign_reads():
    c = load_campaign(ROOT / "campaigns" / "pump_20cc.yaml")
    assert isinstance(c, PumpCampaign)
    assert c.requirements.displacement_cc == 20.0 and c.search.teeth == list(range(10, 17))
    assert [d.speed_rpm for d in c.requirements.duty_points] == [1500, 2500, 800]


@pytest.mark.parametrize("where, value, match", [
    ("requirements.duty_points", [], "duty_points"),
    ("requirements.limits.module_mm", [4, 2],
     r"module_mm: two values \[low, high\] with 0.05 <= low < high <= 100"),
    ("mcdm.weights", [0.5, 0.5], "weights"),
    ("search.steps", 10, "search.steps"),
    ("search.colour", 1, "colour"),
])
def test_bad_pump_files_name_the_field(tmp_path, tiny_pump_spec, where, value, match):
    data = copy.deepcopy(tiny_pump_spec)
    *path, last = where.split(".")
    node = data
    for k in path:
        node = node.setdefault(k, {})
    node[last] = value
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(InputError, match=match):
        load_campaign(path)


def test_spread_takes_both_ends_and_the_middle():
    assert spread(9, 3) == [0, 4, 8]
    assert spread(2, 5) == [0, 1]
    assert spread(1, 4) == [0]


def _rec(key, teeth, f, margins=None, status="ok"):
    m = dict.fromkeys(MARGINS, 0.0)
    m.update(margins or {})
    return {"key": key, "teeth": teeth, "status": status, "margins": m,
            "leakage": f[0], "flow_ripple_rms_lpm": f[1], "max_chamber_pressure_bar": f[2],
            "bearing_load_max_N": f[3], "points": [], "tip_land_mm": 0.2}


def test_picks_are_the_best_scored_designs_of_the_simulated_front():
    """The first pick minimises the weighted normalised objectives over the designs that
    meet every limit (so it scores at least as well as any kinematic pick that meets them);
    a dominated or infeasible design is never picked; the second pick prefers a new tooth
    count."""
    recs = [_rec("a", 12, [0.10, 1.0, 400, 9000]), _rec("b", 12, [0.12, 0.8, 390, 9000]),
            _rec("c", 13, [0.11, 0.9, 395, 9100]), _rec("d", 13, [0.20, 2.0, 450, 9900]),
            _rec("e", 14, [0.01, 0.1, 100, 1000], {"volumetric_efficiency": 0.2}),
            _rec("f", 14, [0.0, 0.0, 0.0, 0.0], status="failed")]
    w = (0.4, 0.3, 0.15, 0.15)
    picks, pool, met = choose_picks(recs, 2, w)
    assert met and {r["key"] for r in pool} == {"a", "b", "c", "d"}
    s = dict(zip("abcd", scores(recs[:4], pool, w)))
    assert picks[0]["key"] == min(s, key=s.get)
    assert picks[1]["teeth"] != picks[0]["teeth"]
    assert all(r["key"] not in ("d", "e", "f") for r in picks)
    # the score is the weighted sum of min-max normalised objectives
    F = np.array([[0.10, 1.0, 400, 9000], [0.12, 0.8, 390, 9000], [0.11, 0.9, 395, 9100],
                  [0.20, 2.0, 450, 9900]])
    N = (F - F.min(0)) / (F.max(0) - F.min(0))
    assert s["a"] == pytest.approx(N[0] @ np.array(w) / sum(w))


def test_without_a_feasible_design_the_least_violating_are_picked():
    recs = [_rec("a", 12, [0.3, 1.0, 400, 9000], {"volumetric_efficiency": 0.3}),
            _rec("b", 13, [0.2, 1.0, 400, 9000], {"volumetric_efficiency": 0.1}),
            _rec("c", 13, [0.2, 1.0, 400, 9000], {"tip_land": UNJUDGED}, status="failed")]
    picks, pool, met = choose_picks(recs, 1, (1, 1, 1, 1))
    assert not met and picks[0]["key"] == "b"


def test_requirement_checks_say_by_how_much():
    rec = _rec("a", 12, [0.2, 1.0, 400, 9000], {"volumetric_efficiency": 0.1})
    rec["points"] = [{"volumetric_efficiency": 0.72, "max_chamber_pressure_bar": 400.0,
                      "min_chamber_pressure_bar": 0.3, "bearing_load_max_N": 9000.0},
                     {"volumetric_efficiency": 0.9, "max_chamber_pressure_bar": 420.0,
                      "min_chamber_pressure_bar": 0.25, "bearing_load_max_N": 8000.0}]
    limits = {"min_volumetric_efficiency": 0.8, "max_chamber_pressure_bar": 450.0,
              "min_chamber_pressure_bar": None, "max_bearing_load_N": 10000.0,
              "min_tip_land_mm": 0.1}
    checks = {c["requirement"]: c for c in requirement_checks(rec, limits)}
    eta = checks["min_volumetric_efficiency"]
    assert not eta["met"] and eta["value"] == 0.72 and eta["by"] == pytest.approx(-0.08)
    assert checks["max_chamber_pressure_bar"]["by"] == pytest.approx(30.0)
    assert checks["max_bearing_load_N"]["by"] == pytest.approx(1000.0)
    assert checks["min_tip_land_mm"]["by"] == pytest.approx(0.1)
    assert checks["min_chamber_pressure_bar"]["limit"] is None


# ----------------------------------------------------------------------------------------
# a small campaign end to end (slow)
# ----------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def reference(tiny_pump):
    return tiny_pump[1]


@pytest.mark.slow
def test_a_small_pump_campaign_end_to_end(reference):
    """Every stage's file; the picks meet the requirements (or say which they miss); the
    first pick scores at least as well as every kinematic pick that meets them; the stage
    split in meta.json."""
    run = Path(reference)
    for name in ("sized.csv", "rerank.csv", "search.csv", "evaluations.csv", "front.csv",
                 "selected.csv", "stages.json", "meta.json"):
        assert (run / name).is_file(), name
    sel = pd.read_csv(run / "selected.csv")
    ev = pd.read_csv(run / "evaluations.csv")
    assert len(sel) == 1
    pick = sel.iloc[0]
    if pick["meets_requirements"]:
        feasible_kin = ev[ev["kinematic_pick"] & ev["feasible"]]
        assert (pick["score"] <= feasible_kin["score"] + 1e-12).all()
    else:
        assert isinstance(pick["unmet"], str) and pick["unmet"]
    meta = yaml.safe_load((run / "meta.json").read_text())
    assert list(meta["stages"]) == ["kinematic", "sizing", "rerank", "search", "picks"]
    pdir = run / "picks" / "pick-0"
    for name in ("simulation.yaml", "loads.json", "requirements.json", "gear.dxf",
                 "summary.json", "map/map.csv"):
        assert (pdir / name).is_file(), name
    assert list(pdir.glob("pick-0-grooves-*/selected.csv"))
    # the API reads the folder back
    res = api.load_run(run)
    assert res.kind == "pump"
    pd.testing.assert_frame_equal(res.selected, sel)
    assert len(res.requirements) == len(sel)


def _finished_records(run):
    """Every cached judgement, groove candidate and map point of a run folder: path ->
    modification time."""
    pats = ("cache/*.json", "picks/*/pick-*-grooves-*/cache/*.json", "picks/*/map/points/*.json")
    return {p: p.stat().st_mtime_ns for pat in pats for p in Path(run).glob(pat)}


def _run_until(cmd, cwd, log, trigger, timeout=600):
    """Run ``cmd`` with stderr to ``log``; SIGKILL its process group at the first line that
    holds ``trigger``. Returns True if killed, False if it finished first."""
    with open(log, "w") as err:
        proc = subprocess.Popen(cmd, cwd=cwd, start_new_session=True, stdout=subprocess.DEVNULL,
                                stderr=err)
    deadline = time.monotonic() + timeout
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            if trigger in Path(log).read_text(errors="replace"):
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait(timeout=60)
                return True
            time.sleep(0.05)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=60)
    return False


@pytest.mark.slow
def test_sigkill_in_every_stage_then_resume(reference, tiny_pump_spec, tmp_path):
    """Killed in stages 1, 3, 4 and 5 and resumed each time: no finished simulation is run
    again and the final selected.csv equals the uninterrupted run's."""
    spec = tmp_path / "tiny.yaml"
    spec.write_text(yaml.safe_dump({**tiny_pump_spec, "output": str(tmp_path / "runs")}))
    cmd = [sys.executable, "-m", "gearopt.cli", "run", str(spec)]
    triggers = ["run: z=", "stage 3 rerank: 1/", "generation 1/1: 1/", "pick 0: loads"]
    run = None
    killed = []
    for k, trigger in enumerate(triggers):
        extra = ["--resume", str(run)] if run is not None else []
        before = _finished_records(run) if run is not None else {}
        killed.append(_run_until(cmd + extra, tmp_path, tmp_path / f"log{k}", trigger))
        if run is None:
            (run,) = list((tmp_path / "runs").iterdir())
        after = _finished_records(run)
        assert all(after.get(p) == t for p, t in before.items()), "a finished piece re-ran"
    before = _finished_records(run)
    r = subprocess.run(cmd + ["--resume", str(run)], cwd=tmp_path, capture_output=True,
                       text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    assert sum(killed) >= 3, killed
    after = _finished_records(run)
    assert all(after.get(p) == t for p, t in before.items()), "a finished piece re-ran"
    assert (run / "selected.csv").read_bytes() == (Path(reference) / "selected.csv").read_bytes()


@pytest.mark.slow
def test_dask_scheduler_and_workers_match_loky(reference, tiny_pump_spec, tmp_path, dask_apart):
    with dask_apart(tmp_path) as address:
        c = PumpCampaign(**{**tiny_pump_spec, "output": str(tmp_path / "runs"),
                            "execution": {"backend": "dask", "scheduler": address}})
        run = run_pump_campaign(c, verbose=False)
    assert (run / "selected.csv").read_bytes() == (Path(reference) / "selected.csv").read_bytes()
