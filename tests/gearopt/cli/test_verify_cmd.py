"""``gearopt verify`` : the picks of a small kinematic run simulated,
one row per design and operating point, a point the simulator cannot run a row with its reason,
the report's ranking section, refusals.

The run: two tooth counts of the quickstart problem with tiny budgets; the simulations run on
a coarse grid for one revolution (the machinery is tested, not converged numbers).
"""

from __future__ import annotations

import pandas as pd
import pytest


@pytest.fixture(scope="module")
def small_run(tmp_path_factory):
    from gearopt.api import run_campaign
    from gearopt.inputs.campaign import load_campaign

    from pathlib import Path

    import yaml

    root = Path(__file__).resolve().parents[3]
    data = yaml.safe_load((root / "campaigns" / "quickstart.yaml").read_text())
    data.update(teeth=[12, 14], sobol={"n_designs": 1024},
                nsga2={"pop_size": 12, "generations": 3, "islands": 1}, n_jobs=1)
    f = tmp_path_factory.mktemp("camp") / "c.yaml"
    f.write_text(yaml.safe_dump(data))
    out = tmp_path_factory.mktemp("runs")
    run_dir = run_campaign(load_campaign(f), out_dir=out, verbose=False)
    return Path(getattr(run_dir, "run_dir", run_dir))


def test_verify_writes_one_row_per_design_and_point(small_run, gearopt_cli):
    code, text, err = gearopt_cli("verify", small_run, "--speed-rpm", "2000",
                                  "--delta-p-bar", "100,0", "--circuit", "VT,RT", "--steps",
                                  "120", "--max-revolutions", "1", "--n-jobs", "1", "--quiet")
    assert code == 0, err
    frame = pd.read_csv(small_run / "verified.csv")
    selected = pd.read_csv(small_run / "selected.csv")
    assert len(frame) == 4 * len(selected)
    for key in ("volumetric_efficiency", "flow_ripple_p2p_lpm", "flow_ripple_rms_lpm",
                "pressure_ripple_p2p_bar", "max_chamber_pressure_bar",
                "min_chamber_pressure_bar", "max_gas_volume_fraction", "shaft_torque_Nm"):
        assert key in frame.columns
    # RT at 0 bar has no restriction to size: a row with the reason, not a crash
    bad = frame[(frame["circuit"] == "RT") & (frame["delta_p_bar"] == 0)]
    assert (bad["status"] == "failed").all() and bad["reason"].str.contains("RT").all()
    # every other row ran, or says why not (tiny budgets pick odd designs: here the chamber
    # model cannot build one of them, a shapely topology error, and says so)
    assert frame["status"].isin(["ok", "failed"]).all()
    assert frame.loc[frame["status"] == "failed", "reason"].str.len().gt(10).all()
    good = frame[(frame["delta_p_bar"] == 100) & (frame["status"] == "ok")]
    assert len(good) >= 2                   # one revolution on a coarse grid: not converged
    assert good["volumetric_efficiency"].notna().all()
    # every design at the common displacement: its kinematic mean flow is 20 cc/rev x speed
    vt = good[good["circuit"] == "VT"]
    assert vt["kinematic_mean_flow_lpm"].to_numpy() == pytest.approx(20e-3 * 2000, rel=2e-2)
    page = (small_run / "report.html").read_text()
    assert "Simulated check of the picks" in page
    code, _, err = gearopt_cli("verify", small_run, "--n-jobs", "1", "--quiet")
    assert code == 2 and "never overwritten" in err


def test_verify_refusals(tmp_path, gearopt_cli, small_run):
    code, _, err = gearopt_cli("verify", tmp_path, "--quiet")
    assert code == 2 and "campaign.yaml" in err
    code, _, err = gearopt_cli("verify", small_run, "--circuit", "XX", "--quiet")
    assert code == 2 and "--circuit XX" in err
    code, _, err = gearopt_cli("verify", small_run, "--speed-rpm", "-3", "--quiet")
    assert code == 2 and "--speed-rpm -3" in err
