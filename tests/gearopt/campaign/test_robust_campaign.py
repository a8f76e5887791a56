"""A campaign with ``robust: {center_distance_tolerance_um, module_mm}`` (in small):
every front design's robust OF1 >= its nominal OF1, both fronts reported, the
contact-mode changes counted; the option's refusals."""

from __future__ import annotations

import json

import pandas as pd
import pytest
import yaml

from gearopt.errors import InputError
from gearopt.inputs.campaign import load_campaign

BASE = {"name": "robust-small", "family": "involute-asymmetric", "teeth": [12],
        "sobol": {"n_designs": 2048}, "nsga2": {"pop_size": 20, "generations": 5, "islands": 1},
        "seed": 1, "n_jobs": 1,
        "robust": {"center_distance_tolerance_um": 20, "module_mm": 2.0}}


def _file(tmp_path, data):
    f = tmp_path / "c.yaml"
    f.write_text(yaml.safe_dump(data))
    return f


def test_robust_front_is_never_better_than_the_nominal(tmp_path):
    from gearopt.api import run_campaign

    out = tmp_path / "runs"
    run = run_campaign(load_campaign(_file(tmp_path, BASE)), out_dir=out, verbose=False)
    (run_dir,) = [p for p in out.iterdir() if p.is_dir()]
    pareto = pd.read_csv(run_dir / "pareto.csv")
    front = pareto[pareto["front"] == "teeth"]
    assert len(front) and (front["of1"] >= front["of1_nominal"]).all()
    assert (pareto["front"] == "nominal").any()
    meta = json.loads((run_dir / "meta.json").read_text())
    assert meta["tooth_counts"][0]["front_mode_changes"] == int(front["mode_change"].sum())
    ev = pd.read_parquet(run_dir / "evaluations.parquet")
    ok = ev[ev["feasible"]]
    assert (ok["of1"] >= ok["of1_nominal"]).all()
    page = (run_dir / "report.html").read_text()
    assert "Robust and nominal fronts" in page and "change contact mode" in page
    assert run is not None


def test_robust_refusals(tmp_path):
    c = load_campaign(_file(tmp_path, {**BASE, "robust": {"center_distance_tolerance_um": 20}}))
    assert c.robust.module_mm == 1.0                  # module units read as millimetres
    with pytest.raises(InputError, match="module_mm"):
        load_campaign(_file(tmp_path, {**BASE, "robust": {"center_distance_tolerance_um": 20,
                                                           "module_mm": 0}}))
    with pytest.raises(InputError, match="center_distance_tolerance_um"):
        load_campaign(_file(tmp_path, {**BASE, "robust": {"center_distance_tolerance_um": -1,
                                                           "module_mm": 2}}))
    with pytest.raises(InputError, match="involute"):
        load_campaign(_file(tmp_path, {**BASE, "family": "cosine"}))
