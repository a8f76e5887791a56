"""The campaign report's verification section: the picks' tip widths and tip-width bounds in
the table, η_v against the tip width, and in a tip-width sweep η_v and the flow-ripple RMS
against the bound (figure and table).

The run folder is synthetic: ``campaign.yaml``, ``selected.csv`` and a ``verified.csv`` with
the columns ``gearopt verify`` writes; the simulated numbers are arbitrary (the report draws
what the file holds, it does not recompute).
"""

from __future__ import annotations

import base64
import json

import numpy as np
import pandas as pd
import pytest
import yaml

from gearopt.reports.campaign import build_report
from gearopt.services.verify import TIP_WIDTH_KEYS, VERIFIED_KEYS

DESIGN = {"x": 0.0, "ha": 1.2, "hb": 1.26, "alpha_d_deg": 20.0, "alpha_c_deg": 20.0,
          "rho_d": 0.16, "rho_c": 0.16}
TWS = (0.0, 0.1, 0.2)


def _eta(z, tw, circuit):
    return 0.9 + 0.001 * z + 0.05 * tw + (0.002 if circuit == "RT" else 0.0)


def _rms(z, tw, circuit):
    return 2.0 - tw + 0.01 * z + (0.1 if circuit == "RT" else 0.0)


def _rows(tws=TWS, teeth=(12, 14), ops=((2000.0, 100.0),)):
    rows, k = [], 0
    for tw in tws:
        for z in teeth:
            w = tw + 0.05 + 0.001 * z                   # the pick's tip width >= its bound
            for speed, dp in ops:
                for c in ("VT", "RT"):
                    rows.append({"teeth": z, **DESIGN, "x": 0.01 * k, "of1": 0.03, "of2": 25.0,
                                 "module_mm": 2.5, "width_mm": 25.0, "pick_row": k,
                                 "case_id": f"z{z}-tw{int(round(tw * 1e4))}", "tip_width": w,
                                 "tip_width_mm": 2.5 * w, "tip_width_min": tw,
                                 "speed_rpm": speed, "delta_p_bar": dp, "circuit": c,
                                 "status": "ok", "reason": "",
                                 "volumetric_efficiency": _eta(z, tw, c),
                                 "flow_ripple_rms_lpm": _rms(z, tw, c),
                                 "flow_ripple_p2p_lpm": 3 * _rms(z, tw, c)})
            k += 1
    return rows


def _folder(path, rows, tws=TWS, drop=()):
    path.mkdir()
    camp = {"name": "v", "teeth": [12, 14],
            "constraints": {"tip_width_min": list(tws) if len(tws) > 1 else tws[0]}}
    (path / "campaign.yaml").write_text(yaml.safe_dump(camp))
    frame = pd.DataFrame(rows)
    sel = frame.drop_duplicates("pick_row")[["teeth", *DESIGN, "of1", "of2", "tip_width",
                                             "tip_width_min"]]
    sel.to_csv(path / "selected.csv", index=False)
    assert set(frame.columns) <= (set(["teeth", *DESIGN, "of1", "of2", "module_mm", "width_mm",
                                       "speed_rpm", "delta_p_bar", "circuit", "status",
                                       "reason"]) | set(TIP_WIDTH_KEYS) | set(VERIFIED_KEYS))
    frame.drop(columns=list(drop)).to_csv(path / "verified.csv", index=False)
    return path


def _figure(text, div_id):
    """``(data, layout)`` that plotly.newPlot writes for ``div_id``."""
    start = text.index(f'Plotly.newPlot(                        "{div_id}",')
    dec = json.JSONDecoder()
    data, end = dec.raw_decode(text, text.index("[", start))
    layout, _ = dec.raw_decode(text, text.index("{", end))
    return data, layout


def _arr(v):
    if isinstance(v, dict) and "bdata" in v:
        return np.frombuffer(base64.b64decode(v["bdata"]), dtype=np.dtype(v["dtype"]))
    return np.asarray(v, dtype=float)


def _title(axis):
    t = axis.get("title", {})
    return t.get("text", "") if isinstance(t, dict) else str(t)


@pytest.fixture(scope="module")
def sweep_page(tmp_path_factory):
    rows = _rows()
    rows[0].update(status="failed", reason="chamber model: test", volumetric_efficiency=None)
    folder = _folder(tmp_path_factory.mktemp("v") / "run", rows)
    return rows, build_report(folder).read_text(encoding="utf-8")


def test_table_has_tip_width_and_bound_columns(sweep_page):
    _, text = sweep_page
    for col in ("tip_width_min", "tip_width", "tip_width_mm", "volumetric_efficiency",
                "flow_ripple_rms_lpm", "flow_ripple_p2p_lpm"):
        assert f"<th>{col}</th>" in text
    # the answers come before the ranks; the problem and row are in the hover, not the table
    assert text.index("<th>volumetric_efficiency</th>") < text.index("<th>simulated_rank</th>")
    assert "z12-tw1000" in text and "could not be built" not in text


def test_eta_against_tip_width_one_trace_per_circuit(sweep_page):
    rows, text = sweep_page
    data, layout = _figure(text, "fig-verified-tip-width")
    by_name = {t["name"]: t for t in data}
    assert {"VT", "RT", "z = 12", "z = 14"} <= set(by_name)
    assert _title(layout["xaxis"]) == "w_tip / m [-]" and "[-]" in _title(layout["yaxis"])
    for c in ("VT", "RT"):
        t = by_name[c]
        # the points in the report's (ranked) order: the design's row is in the hover data
        by_row = {r["pick_row"]: r for r in rows if r["circuit"] == c and r["status"] == "ok"}
        ok = [by_row[d[0]] for d in t["customdata"]]
        assert sorted(by_row) == sorted(d[0] for d in t["customdata"])
        assert _arr(t["x"]) == pytest.approx([r["tip_width"] for r in ok])
        assert _arr(t["y"]) == pytest.approx([r["volumetric_efficiency"] for r in ok])
        # hover: the design's row, tooth count and problem
        assert [d[1] for d in t["customdata"]] == [r["teeth"] for r in ok]
        assert [d[2] for d in t["customdata"]] == [r["case_id"] for r in ok]
        assert "z = %{customdata[1]}" in t["hovertemplate"]
        # the marker colours follow the tooth counts
        colours = dict(zip([r["teeth"] for r in ok], t["marker"]["color"]))
        assert colours[12] == by_name["z = 12"]["marker"]["color"] != colours[14]
    assert len(_arr(by_name["VT"]["x"])) == len(TWS) * 2 - 1          # the failed row left out


def test_sweep_figure_and_table_against_the_bound(sweep_page):
    _, text = sweep_page
    data, layout = _figure(text, "fig-verified-bound")
    eta = {t["name"]: t for t in data if t.get("yaxis", "y") == "y"}
    rms = {t["name"]: t for t in data if t.get("yaxis") == "y2"}
    assert set(eta) == set(rms) == {f"z = {z}, {c}" for z in (12, 14) for c in ("VT", "RT")}
    assert _arr(eta["z = 14, RT"]["x"]) == pytest.approx(TWS)
    assert _arr(eta["z = 14, RT"]["y"]) == pytest.approx([_eta(14, tw, "RT") for tw in TWS])
    assert _arr(rms["z = 12, RT"]["y"]) == pytest.approx([_rms(12, tw, "RT") for tw in TWS])
    assert _arr(eta["z = 12, VT"]["x"]) == pytest.approx(TWS[1:])      # TW = 0: failed
    assert _arr(rms["z = 12, VT"]["y"]) == pytest.approx([_rms(12, tw, "VT") for tw in TWS[1:]])
    assert _title(layout["xaxis2"]).endswith("[-]") and "[m]" not in _title(layout["xaxis2"])
    assert "L/min" in _title(layout["yaxis2"])
    for head in ("TW [-]", "η_v [-] z = 12", "RMS [L/min] z = 14"):
        assert f"<th>{head}</th>" in text


def test_one_bound_no_sweep_figure(tmp_path):
    folder = _folder(tmp_path / "one", _rows(tws=(0.1,)), tws=(0.1,))
    text = build_report(folder).read_text(encoding="utf-8")
    assert "fig-verified-tip-width" in text and "fig-verified-bound" not in text


def test_several_operating_points_name_their_traces(tmp_path):
    folder = _folder(tmp_path / "ops", _rows(ops=((1000.0, 50.0), (2000.0, 100.0))))
    text = build_report(folder).read_text(encoding="utf-8")
    names = {t["name"] for t in _figure(text, "fig-verified-tip-width")[0]}
    assert {"VT, 1000 rpm, 50 bar", "RT, 2000 rpm, 100 bar"} <= names
    names = {t["name"] for t in _figure(text, "fig-verified-bound")[0]}
    assert "z = 12, VT, 2000 rpm, 100 bar" in names


def test_older_verified_file_gets_tip_widths_from_selected(tmp_path):
    rows = _rows()
    folder = _folder(tmp_path / "old", rows,
                     drop=("pick_row", "case_id", "tip_width", "tip_width_mm", "tip_width_min"))
    text = build_report(folder).read_text(encoding="utf-8")
    data, _ = _figure(text, "fig-verified-tip-width")
    vt = next(t for t in data if t["name"] == "VT")
    assert sorted(_arr(vt["x"])) == pytest.approx(
        sorted(r["tip_width"] for r in rows if r["circuit"] == "VT"))
    assert "fig-verified-bound" in text and "<th>tip_width_mm</th>" in text
