"""``gearopt geometry``: files, summary keys and the refusal to overwrite."""

from __future__ import annotations

import argparse
import json

import numpy as np
import pytest

from gearopt.cli.geometry import run
from gearopt.errors import InputError
from gearopt.services.geometry import load_geometry

KEYS = ("contact_mode", "mean_flow_numerical", "mean_flow_analytical", "peak_to_peak_numerical",
        "peak_to_peak_analytical", "non_uniformity_numerical", "non_uniformity_analytical",
        "ripple_fundamental_per_rev", "area_conservation_error", "steps", "seconds")


def _args(out, steps=120, design="ref2-spur"):
    return argparse.Namespace(design=design, steps=steps, center_distance_mm=None,
                              casing_radius_mm=None, n_jobs=1, out=str(out))


def test_geometry_command_writes_its_folder(tmp_path, capsys):
    out = tmp_path / "g"
    assert run(_args(out)) == 0
    s = json.loads((out / "summary.json").read_text())
    assert all(k in s for k in KEYS)
    assert s["contact_mode"] == "dual-flank" and s["ripple_fundamental_per_rev"] == 22
    # Table 3: 22.27 cc/rev; 120 steps resolve the mean to about 0.2 % (central differences)
    assert s["mean_flow_analytical"] == pytest.approx(22.27, abs=5e-3)
    assert s["mean_flow_numerical"] == pytest.approx(s["mean_flow_analytical"], rel=3e-3)
    assert s["area_conservation_error"] < 1e-6
    data, inputs = load_geometry(out / "geometry.npz")
    assert inputs["steps"] == 120 and data["area1"].shape[0] == 120
    assert np.allclose(data["cv_sum"], data["total"], rtol=1e-6)
    flow = (out / "flow.csv").read_text().splitlines()
    assert flow[0].startswith("phi_deg,q_numerical") and len(flow) == 121
    assert "plotly" in (out / "geometry.html").read_text()[:200000]
    with pytest.raises(InputError, match="not empty"):
        run(_args(out))


def test_geometry_command_rejects_bad_input(tmp_path):
    with pytest.raises(InputError, match="steps"):
        run(_args(tmp_path / "a", steps=5))



def test_geometry_command_helical(tmp_path, capsys):
    out = tmp_path / "h"
    assert run(_args(out, steps=220, design="ref2-helical")) == 0
    s = json.loads((out / "summary.json").read_text())
    # Table 3: 21.40 cc/rev (Eq 157); 220 steps resolve the mean to about 0.1 %
    assert s["mean_flow_analytical"] == pytest.approx(21.40, abs=5e-3)
    assert s["mean_flow_numerical"] == pytest.approx(s["mean_flow_analytical"], rel=2e-3)


def test_geometry_command_cchgp(tmp_path, capsys):
    out = tmp_path / "r3"
    assert run(_args(out, steps=480, design="ref3")) == 0
    s = json.loads((out / "summary.json").read_text())
    # Table 4: 18.875 cc/rev ideal displacement with the untruncated tip (E19); CR_helix = 1
    assert s["mean_flow_numerical"] == pytest.approx(18.875, rel=1e-3)
    assert s["non_uniformity_numerical"] < 5e-3
