"""``gearopt verify`` prints each pick's tip-width bound and tip width (module units and mm)
beside its simulated η_v and flow ripple. The simulator is replaced by a stub (the columns,
not simulated values, are tested)."""

from __future__ import annotations

import pandas as pd
import yaml

from gearopt.services import verify

GEAR1 = {"teeth": 14, "x": 0.0, "ha": 1.2, "hb": 1.26, "alpha_d_deg": 20.0,
         "alpha_c_deg": 20.0, "rho_d": 0.16, "rho_c": 0.16, "of1": 0.03, "of2": 27.6}


def _stub(data, ops, where):
    return [{"speed_rpm": s, "delta_p_bar": p, "circuit": c, "status": "ok", "reason": "",
             "volumetric_efficiency": 0.9, "flow_ripple_rms_lpm": 1.0,
             "flow_ripple_p2p_lpm": 3.0, "seconds": 0.0} for s, p, c in ops]


def test_summary_prints_tip_width_columns(tmp_path, monkeypatch, gearopt_cli):
    monkeypatch.setattr(verify, "_verify_design", _stub)
    (tmp_path / "campaign.yaml").write_text(yaml.safe_dump(
        {"name": "t", "family": "involute-asymmetric", "constraints": {"tip_width_min": [0.0, 0.3]}}))
    pd.DataFrame([dict(GEAR1, tip_width=0.3712, tip_width_min=0.3)]).to_csv(
        tmp_path / "selected.csv", index=False)
    code, text, err = gearopt_cli("verify", tmp_path, "--circuit", "VT,RT", "--module-mm", "2",
                                  "--n-jobs", "1", "--quiet")
    assert code == 0, err
    head = text.splitlines()[0].split()
    for col in ("teeth", "tip_width_min", "tip_width", "tip_width_mm", "circuit",
                "volumetric_efficiency", "flow_ripple_rms_lpm", "flow_ripple_p2p_lpm"):
        assert col in head
    assert head.index("tip_width") < head.index("volumetric_efficiency")
    first = dict(zip(head, text.splitlines()[1].split()))
    assert float(first["tip_width"]) == 0.3712 and float(first["tip_width_min"]) == 0.3
    assert float(first["tip_width_mm"]) == 0.7424
