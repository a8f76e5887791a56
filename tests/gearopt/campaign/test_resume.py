"""Interrupted campaigns resume to the same result; Dask gives the same result as loky."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pandas as pd
import pyarrow.parquet as pq
import pytest
import yaml

from gearopt.campaign.runner import run_campaign
from gearopt.errors import InputError
from gearopt.inputs.campaign import Campaign

SMALL = dict(name="resume", teeth=[12, 16], sobol={"n_designs": 8192},
             nsga2={"pop_size": 24, "generations": 12, "islands": 2}, seed=11,
             execution={"checkpoint_every": 4})

KEY = ["teeth", "stage", "island", "generation"]


def _log(run_dir):
    ev = pq.read_table(run_dir / "evaluations.parquet").to_pandas()
    return ev.sort_values(KEY + ["x", "ha", "hb", "alpha_d_deg"], kind="stable").reset_index(drop=True)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    out = tmp_path_factory.mktemp("ref")
    return run_campaign(Campaign(**SMALL), out_dir=out, n_jobs=1, verbose=False, report=False)


def test_stopped_islands_resume_to_the_same_files(reference, tmp_path):
    c = Campaign(**SMALL)
    # every island stops after 6 generations: a checkpoint at 4, parts of 5 and 6 uncommitted
    run_dir = run_campaign(c, out_dir=tmp_path, n_jobs=1, verbose=False, report=False,
                           _stop_after=6)
    assert not (run_dir / "pareto.csv").exists()
    assert list(run_dir.glob("cases/*/island-*/gens-000005-000005.parquet"))
    again = run_campaign(c, n_jobs=2, verbose=False, report=False, resume=run_dir)
    assert again == run_dir
    assert (run_dir / "pareto.csv").read_bytes() == (reference / "pareto.csv").read_bytes()
    assert (run_dir / "selected.csv").read_bytes() == (reference / "selected.csv").read_bytes()
    a, b = _log(run_dir), _log(reference)
    pd.testing.assert_frame_equal(a, b)
    # no generation is logged twice
    n = a[a.stage == "nsga2"].groupby(KEY).size()
    assert (n <= 24).all()


def test_resume_refuses_a_changed_campaign(reference):
    changed = Campaign(**{**SMALL, "seed": 12, "nsga2": {**SMALL["nsga2"], "pop_size": 30}})
    with pytest.raises(InputError) as err:
        run_campaign(changed, verbose=False, report=False, resume=reference)
    msg = str(err.value)
    assert "seed: 11 -> 12" in msg and "nsga2.pop_size: 24 -> 30" in msg
    # execution settings do not change results and do not block a resume
    same = Campaign(**{**SMALL, "n_jobs": 2, "execution": {"checkpoint_every": 7}})
    assert run_campaign(same, verbose=False, report=False, resume=reference) == reference


def test_sigkill_mid_run_then_resume(reference, tmp_path):
    spec = tmp_path / "c.yaml"
    spec.write_text(yaml.safe_dump({**SMALL, "n_jobs": 2, "output": str(tmp_path / "runs")}))
    cmd = [sys.executable, "-m", "gearopt.cli", "run", str(spec), "--quiet"]
    proc = subprocess.Popen(cmd, cwd=tmp_path, start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    killed = False
    while time.monotonic() < deadline and proc.poll() is None:
        parts = list((tmp_path / "runs").glob("*/cases/*/island-*/gens-*.parquet"))
        if len(parts) >= 6:                  # islands are under way
            os.killpg(proc.pid, signal.SIGKILL)
            killed = True
            break
        time.sleep(0.05)
    proc.wait(timeout=60)
    if not killed:
        pytest.skip("the run finished before it could be killed")
    (run_dir,) = list((tmp_path / "runs").iterdir())
    assert not (run_dir / "pareto.csv").exists()
    r = subprocess.run(cmd[:-1] + ["--resume", str(run_dir), "--quiet"], cwd=tmp_path,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert (run_dir / "pareto.csv").read_bytes() == (reference / "pareto.csv").read_bytes()
    pd.testing.assert_frame_equal(_log(run_dir), _log(reference))


def test_dask_local_cluster_matches_loky(reference, tmp_path):
    pytest.importorskip("dask.distributed")
    c = Campaign(**{**SMALL, "execution": {"backend": "dask", "scheduler": "local", "workers": 2,
                                           "checkpoint_every": 4}})
    run_dir = run_campaign(c, out_dir=tmp_path, verbose=False, report=False)
    assert (run_dir / "pareto.csv").read_bytes() == (reference / "pareto.csv").read_bytes()
    pd.testing.assert_frame_equal(_log(run_dir), _log(reference))


def test_unreachable_scheduler_is_an_input_error(tmp_path):
    pytest.importorskip("dask.distributed")
    c = Campaign(**{**SMALL, "execution": {"backend": "dask", "scheduler": "tcp://127.0.0.1:9"}})
    with pytest.raises(InputError, match="execution.scheduler"):
        run_campaign(c, out_dir=tmp_path / "runs", verbose=False, report=False)
    assert not (tmp_path / "runs").exists()             # nothing written


@pytest.mark.slow
def test_dask_scheduler_and_workers_started_apart_match_loky(reference, tmp_path, dask_apart):
    """Kinematic campaigns: a ``dask scheduler`` and two ``dask worker``
    processes started separately on 127.0.0.1, the way a cluster user runs them, give the
    loky result."""
    with dask_apart(tmp_path) as address:
        c = Campaign(**{**SMALL, "execution": {"backend": "dask", "scheduler": address,
                                               "checkpoint_every": 4}})
        run_dir = run_campaign(c, out_dir=tmp_path / "runs", verbose=False, report=False)
    assert (run_dir / "pareto.csv").read_bytes() == (reference / "pareto.csv").read_bytes()
    pd.testing.assert_frame_equal(_log(run_dir), _log(reference))
