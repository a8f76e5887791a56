"""The shipped table15 campaign reaches the Table 15 designs, reproducibly, also when it is
killed with SIGKILL and resumed (slow: about 5 minutes)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pyarrow.parquet as pq
import pytest

from gearopt.campaign.runner import run_campaign
from gearopt.inputs.campaign import load_campaign

ROOT = Path(__file__).resolve().parents[2]

# Table 15 of the dissertation: OF1 [%] and OF2 of the selected design per tooth count
TABLE15 = {12: (2.8838, 20.8013), 13: (2.6256, 21.7377), 14: (2.3894, 22.4247),
           15: (2.1973, 23.2583), 16: (2.0268, 23.993), 17: (1.8801, 24.7453),
           18: (1.7445, 25.3673), 19: (1.6393, 26.3182)}
#: a front design counts when it is within 0.5 % of the Table 15 design on both objectives
#: or better (the Table 15 designs are themselves numerical optima, Section 8.1.3)
TOL = 0.005


@pytest.mark.slow
def test_table15_front_reaches_table15_and_is_reproducible(tmp_path):
    c = load_campaign(ROOT / "campaigns" / "table15_asymmetric.yaml")
    a = run_campaign(c, out_dir=tmp_path, n_jobs=2, verbose=False, report=False)
    front = pd.read_csv(a / "pareto.csv")
    front = front[front.front == "teeth"]
    misses = {}
    for z, (of1, of2) in TABLE15.items():
        f = front[front.teeth == z]
        hit = (100 * f.of1 <= of1 * (1 + TOL)) & (f.of2 <= of2 * (1 + TOL))
        if not hit.any():
            misses[z] = (100 * f.of1.min(), f.of2.min())
    assert not misses, f"no front design within {TOL:.1%} of Table 15 for {misses}"
    b = run_campaign(c, out_dir=tmp_path, n_jobs=1, verbose=False, report=False)
    assert (a / "pareto.csv").read_bytes() == (b / "pareto.csv").read_bytes()

    # SIGKILL the whole process group mid-way through the islands, then resume
    runs = tmp_path / "killed"
    cmd = [sys.executable, "-m", "gearopt.cli", "run",
           str(ROOT / "campaigns" / "table15_asymmetric.yaml"), "--out", str(runs), "--quiet"]
    proc = subprocess.Popen(cmd, start_new_session=True, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 600
    while time.monotonic() < deadline and proc.poll() is None:
        done = list(runs.glob("*/cases/*/island-*/checkpoint.pkl"))
        if len(done) >= 20:                   # about a third of the 64 islands started
            os.killpg(proc.pid, signal.SIGKILL)
            break
        time.sleep(0.2)
    proc.wait(timeout=60)
    (run_dir,) = list(runs.iterdir())
    assert not (run_dir / "pareto.csv").exists(), "the run finished before it was killed"
    r = subprocess.run(cmd[:-1] + ["--resume", str(run_dir), "--quiet"], capture_output=True,
                       text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    assert (run_dir / "pareto.csv").read_bytes() == (a / "pareto.csv").read_bytes()
    key = ["teeth", "stage", "island", "generation", "x", "ha", "hb", "alpha_d_deg"]
    la = pq.read_table(a / "evaluations.parquet").to_pandas().sort_values(key, kind="stable")
    lk = pq.read_table(run_dir / "evaluations.parquet").to_pandas().sort_values(key, kind="stable")
    pd.testing.assert_frame_equal(la.reset_index(drop=True), lk.reset_index(drop=True))
