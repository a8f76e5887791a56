"""``gearopt map``: the grid, one real (cheap) map end to end, resume without
re-running finished points, refusals.

The cheap case: Ref 2 spur at 31.79 mm on 110 steps, one revolution per point (the numbers are
not converged; the machinery is what is tested). Each point's summary must equal the same point
simulated alone (``gearopt simulate`` of the same input): the map adds no physics.
"""

from __future__ import annotations

import json

import pandas as pd
import pytest

from gearopt.errors import InputError
from gearopt.services.opmap import parse_grid

BASE = ["ref2-spur", "--steps", "110", "--max-revolutions", "1", "--n-jobs", "1", "--quiet"]


def test_parse_grid():
    assert parse_grid("500:3000:6", "--speeds", 1, 1e5) == [500, 1000, 1500, 2000, 2500, 3000]
    assert parse_grid("20, 250", "--pressures", 0, 5000) == [20.0, 250.0]
    with pytest.raises(InputError, match="--speeds '1:2'.*A:B:N"):
        parse_grid("1:2", "--speeds", 1, 1e5)
    with pytest.raises(InputError, match=r"--pressures -5: allowed \[0, 5000\]"):
        parse_grid("-5,10", "--pressures", 0, 5000)


@pytest.fixture(scope="module")
def small_map(tmp_path_factory):
    from gearopt.cli.main import main

    out = tmp_path_factory.mktemp("map") / "m"
    code = main(["map", *BASE, "--speeds", "2000,3000", "--pressures", "50", "--out", str(out)])
    assert code == 0
    return out


def test_map_writes_every_point(small_map, gearopt_cli, tmp_path):
    out = small_map
    for name in ("map.csv", "map.json", "geometry.npz", "report.html"):
        assert (out / name).is_file()
    frame = pd.read_csv(out / "map.csv")
    assert list(frame["speed_rpm"]) == [2000, 3000] and set(frame["status"]) == {"ok"}
    info = json.loads((out / "map.json").read_text())
    assert info["points"] == 2 and info["simulated"] == 2 and info["reused"] == 0
    # a point equals the same run of gearopt simulate
    code, text, err = gearopt_cli("simulate", "ref2-spur", "--steps", "110", "--max-revolutions",
                                  "1", "--speed-rpm", "3000", "--delta-p-bar", "50", "--n-jobs",
                                  "1", "--json", "--out", str(tmp_path / "sim"))
    assert code == 0, err
    alone = json.loads(text)
    row = frame[frame["speed_rpm"] == 3000].iloc[0]
    for key in ("volumetric_efficiency", "flow_ripple_p2p_lpm", "max_chamber_pressure_bar"):
        assert row[key] == pytest.approx(alone[key], rel=1e-9)
    assert row["shaft_torque_Nm"] == pytest.approx(alone["mechanics"]["shaft_torque_Nm"], rel=1e-9)


def test_resume_runs_only_the_missing_points(small_map, gearopt_cli):
    out = small_map
    before = pd.read_csv(out / "map.csv")
    (out / "points" / "001_000.json").unlink()          # as if killed before that point ended
    code, text, err = gearopt_cli("map", *BASE, "--speeds", "2000,3000", "--pressures", "50",
                                  "--resume", str(out), "--json")
    assert code == 0, err
    info = json.loads(text)
    assert info["simulated"] == 1 and info["reused"] == 1
    after = pd.read_csv(out / "map.csv")
    assert after["volumetric_efficiency"].tolist() == pytest.approx(
        before["volumetric_efficiency"].tolist(), rel=1e-12)


def test_map_refusals(small_map, gearopt_cli, tmp_path):
    out = small_map
    code, _, err = gearopt_cli("map", *BASE, "--speeds", "2000", "--pressures", "50", "--out",
                               str(out))
    assert code == 2 and "not empty" in err
    code, _, err = gearopt_cli("map", *BASE, "--speeds", "2000", "--pressures", "50",
                               "--resume", str(out))
    assert code == 2 and "another map" in err
    code, _, err = gearopt_cli("map", *BASE, "--speeds", "2000", "--pressures", "50",
                               "--resume", str(tmp_path))
    assert code == 2 and "not a map folder" in err
    code, _, err = gearopt_cli("map", *BASE, "--speeds", "0:10:3", "--pressures", "50",
                               "--out", str(tmp_path / "bad"))
    assert code == 2 and "--speeds 0" in err and not (tmp_path / "bad").exists()


@pytest.mark.slow
def test_map_on_a_dask_cluster_matches_local_processes(small_map, gearopt_cli, tmp_path):
    pytest.importorskip("dask.distributed")
    out = tmp_path / "dask"
    code, _, err = gearopt_cli("map", *BASE[:-3], "--n-jobs", "2", "--quiet", "--scheduler",
                               "local", "--speeds", "2000,3000", "--pressures", "50",
                               "--out", str(out))
    assert code == 0, err
    a, b = pd.read_csv(out / "map.csv"), pd.read_csv(small_map / "map.csv")
    for key in ("volumetric_efficiency", "flow_ripple_rms_lpm", "shaft_torque_Nm"):
        assert a[key].tolist() == pytest.approx(b[key].tolist(), rel=1e-12)
