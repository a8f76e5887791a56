"""``gearopt verify``: each pick's tip width (w_tip/m and mm after sizing) and the tip-width
bound of its problem beside the simulated results in ``verified.csv``.

Independent reference: Gear 1 (Table 18, z = 14, x = 0, alpha = 20 deg, r_a = 8.2 module
units), whose tip width on the tip circle is the involute tooth thickness at r_a,
``w = 2 r_a (pi/(2z) + inv(alpha) - inv(alpha_a))``, ``cos(alpha_a) = r_b/r_a`` (Eq 28).
The simulator is replaced by a stub: the tip-width columns do not depend on simulated values
(the leakage laws may change).
"""

from __future__ import annotations

import math

import pandas as pd
import pytest
import yaml

from gearopt.services import verify
from gearopt.services.verify import (
    TIP_WIDTH_KEYS,
    campaign_tip_widths,
    size_pair,
    tip_width_columns,
    verify_run,
)

GEAR1 = {"teeth": 14, "x": 0.0, "ha": 1.2, "hb": 1.26, "alpha_d_deg": 20.0,
         "alpha_c_deg": 20.0, "rho_d": 0.16, "rho_c": 0.16}
T15 = {"teeth": 14, "x": -0.0998, "ha": 1.5040, "hb": 1.6180, "alpha_d_deg": 20.933,
       "alpha_c_deg": 17.992, "rho_d": 0.3262, "rho_c": 0.2770}


def _inv(a):
    return math.tan(a) - a


def _tip_width_gear1():
    a = math.radians(20.0)
    ra, rb = 8.2, 7.0 * math.cos(a)
    return 2 * ra * (math.pi / 28 + _inv(a) - _inv(math.acos(rb / ra)))


def test_tip_width_evaluated_when_the_row_has_none():
    pair = size_pair(GEAR1, module_mm=2.5, width_mm=35.0)
    cols = tip_width_columns(pd.Series(GEAR1), pair, bounds=[0.1])
    assert cols["tip_width"] == pytest.approx(_tip_width_gear1(), rel=1e-9)
    assert cols["tip_width_mm"] == pytest.approx(2.5 * _tip_width_gear1(), rel=1e-9)
    assert cols["tip_width_min"] == 0.1 and cols["case_id"] == "z14-tw1000"
    assert cols["pick_row"] == -1


def test_row_values_win_and_a_sweep_without_the_column_has_no_bound():
    row = pd.Series({**GEAR1, "tip_width": 0.5, "tip_width_min": 0.3, "pick_row": 4})
    pair = size_pair(row)                               # 20 cc/rev, 10 modules wide
    cols = tip_width_columns(row, pair, bounds=[0.0, 0.3])
    assert cols["tip_width"] == 0.5 and cols["pick_row"] == 4
    assert cols["tip_width_mm"] == pytest.approx(0.5 * pair.module * 1e3, rel=1e-12)
    assert (cols["tip_width_min"], cols["case_id"]) == (0.3, "z14-tw3000")
    cols = tip_width_columns(pd.Series(GEAR1), pair, bounds=[0.0, 0.3])
    assert math.isnan(cols["tip_width_min"]) and cols["case_id"] == ""


def _run(folder, constraints, picks):
    folder.mkdir()
    camp = {"name": "t", "family": "involute-asymmetric", "teeth": [14]}
    if constraints is not None:
        camp["constraints"] = constraints
    (folder / "campaign.yaml").write_text(yaml.safe_dump(camp))
    pd.DataFrame(picks).to_csv(folder / "selected.csv", index=False)
    return folder


def test_campaign_bounds(tmp_path):
    assert campaign_tip_widths(_run(tmp_path / "a", None, [GEAR1])) == [0.0]   # schema default
    assert campaign_tip_widths(_run(tmp_path / "b", {"tip_width_min": 0.25}, [GEAR1])) == [0.25]
    sweep = _run(tmp_path / "c", {"tip_width_min": [0.0, 0.1, 0.2]}, [GEAR1])
    assert campaign_tip_widths(sweep) == [0.0, 0.1, 0.2]


def _stub(data, ops, where):
    """One 'ok' row per operating point; the values are arbitrary."""
    return [{"speed_rpm": s, "delta_p_bar": p, "circuit": c, "status": "ok", "reason": "",
             "volumetric_efficiency": 0.9, "flow_ripple_rms_lpm": 1.0,
             "flow_ripple_p2p_lpm": 3.0, "seconds": 0.0} for s, p, c in ops]


def test_verified_csv_carries_tip_width_and_bound(tmp_path, monkeypatch):
    monkeypatch.setattr(verify, "_verify_design", _stub)
    picks = [dict(GEAR1, of1=0.03, of2=27.6, tip_width=_tip_width_gear1(), tip_width_min=0.0),
             dict(T15, of1=0.024, of2=22.4, tip_width=0.2345, tip_width_min=0.2)]
    run = _run(tmp_path / "r", {"tip_width_min": [0.0, 0.2]}, picks)
    frame = verify_run(run, [(2000.0, 100.0, "VT"), (2000.0, 100.0, "RT")], n_jobs=1,
                       sizing={"module_mm": 2.5, "width_mm": 35.0})
    back = pd.read_csv(run / "verified.csv", keep_default_na=False)
    assert len(frame) == len(back) == 4
    assert set(TIP_WIDTH_KEYS) <= set(back.columns)
    assert back["pick_row"].tolist() == [0, 0, 1, 1]
    assert back["case_id"].tolist() == ["z14-tw0"] * 2 + ["z14-tw2000"] * 2
    assert back["tip_width_min"].astype(float).tolist() == [0.0, 0.0, 0.2, 0.2]
    assert back["tip_width"].astype(float).tolist() == pytest.approx(
        [_tip_width_gear1()] * 2 + [0.2345] * 2, rel=1e-12)
    assert back["tip_width_mm"].astype(float).tolist() == pytest.approx(
        [2.5 * _tip_width_gear1()] * 2 + [2.5 * 0.2345] * 2, rel=1e-12)
    # the columns sit beside the design, before the operating point and the simulated values
    cols = back.columns.tolist()
    assert cols.index("tip_width_min") < cols.index("speed_rpm") < cols.index(
        "volumetric_efficiency")
    page = (run / "report.html").read_text(encoding="utf-8")
    assert "fig-verified-tip-width" in page and "fig-verified-bound" in page


def test_front_picks_get_evaluated_tip_widths(tmp_path, monkeypatch):
    monkeypatch.setattr(verify, "_verify_design", _stub)
    run = _run(tmp_path / "f", {"tip_width_min": 0.1}, [dict(GEAR1, of1=0.03, of2=27.6)])
    front = [dict(GEAR1, of1=0.03, of2=27.6, front="teeth", tip_width_min=0.1),
             dict(GEAR1, of1=0.03, of2=27.6, front="global", tip_width_min=0.1)]
    pd.DataFrame(front).to_csv(run / "pareto.csv", index=False)
    frame = verify_run(run, [(1000.0, 50.0, "VT")], front=True, n_jobs=1,
                       sizing={"module_mm": 2.0})
    assert frame["pick_row"].tolist() == [1]            # the data row of pareto.csv
    assert frame["tip_width"].tolist() == pytest.approx([_tip_width_gear1()], rel=1e-9)
    assert frame["tip_width_mm"].tolist() == pytest.approx([2.0 * _tip_width_gear1()], rel=1e-9)
    assert frame["tip_width_min"].tolist() == [0.1] and frame["case_id"].tolist() == ["z14-tw1000"]
