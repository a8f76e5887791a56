"""The HTML report of ``gearopt map``: contour maps over speed and pressure rise of the
points in ``map.csv`` (nothing is recomputed here)."""

from __future__ import annotations

import json

import numpy as np

from gearopt.reports.html import CSS, TEMPLATE, esc, render

#: (column, title) of the maps, in order
MAPS = (("volumetric_efficiency", "volumetric efficiency [-]"),
        ("mean_outlet_flow_lpm", "mean outlet flow [L/min]"),
        ("flow_ripple_p2p_lpm", "flow ripple p2p [L/min]"),
        ("pressure_ripple_p2p_bar", "delivery pressure ripple p2p [bar]"),
        ("max_chamber_pressure_bar", "peak chamber pressure [bar]"),
        ("shaft_torque_Nm", "shaft torque [N m]"),
        ("bearing_load_max_N", "peak bearing load (any bearing) [N]"))


def build_map_report(frame, info):
    """The page (one string) of a map: ``frame`` is ``map.csv``, ``info`` ``map.json``."""
    import plotly.graph_objects as go

    ok = frame[frame["status"] == "ok"]
    speeds = np.unique(frame["speed_rpm"].to_numpy())
    dps = np.unique(frame["delta_p_bar"].to_numpy())
    body = []
    k = 0
    for col, title in MAPS:
        if col not in ok.columns or ok[col].isna().all():
            continue
        z = np.full((len(dps), len(speeds)), np.nan)
        for _, r in ok.iterrows():
            z[np.searchsorted(dps, r["delta_p_bar"]), np.searchsorted(speeds, r["speed_rpm"])] = r[col]
        if len(speeds) > 1 and len(dps) > 1:
            fig = go.Figure(go.Contour(x=speeds, y=dps, z=z, colorbar={"title": ""},
                                       contours={"showlabels": True}))
            fig.add_trace(go.Scatter(x=ok["speed_rpm"], y=ok["delta_p_bar"], mode="markers",
                                     marker={"color": "#000", "size": 5}, name="points",
                                     showlegend=False))
            fig.update_layout(xaxis_title="speed [rpm]", yaxis_title="pressure rise [bar]")
        else:
            fig = go.Figure()
            along, name = (speeds, "speed [rpm]") if len(speeds) > 1 else (dps, "pressure rise [bar]")
            fig.add_trace(go.Scatter(x=along, y=z.ravel(), mode="lines+markers"))
            fig.update_layout(xaxis_title=name)
        fig.update_layout(title=title, template=TEMPLATE, height=420)
        body.append(f"<h2>{esc(title)}</h2><div class='figure'>{render(fig, f'map{k}', k == 0)}</div>")
        k += 1
    failed = frame[frame["status"] != "ok"]
    notes = "".join(f"<p class='note'>{r['speed_rpm']:g} rpm, {r['delta_p_bar']:g} bar: "
                    f"{esc(r['reason'])}</p>" for _, r in failed.iterrows())
    table = frame.to_html(index=False, float_format=lambda v: f"{v:.4g}", classes="summary",
                          border=0)
    spec = info.get("spec", {})
    head = esc(f"{spec.get('design')}: {len(speeds)} speeds x {len(dps)} pressures, "
               f"{info.get('points')} points ({info.get('failed')} failed), wall "
               f"{info.get('wall_seconds', 0):.0f} s")
    dump = esc(json.dumps({k: v for k, v in info.items() if k != "spec"}, indent=2, default=str))
    return ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>GearOpt map</title>"
            f"<style>{CSS}</style></head><body><h1>Operating map</h1><p class='meta'>{head}</p>"
            f"{notes}{''.join(body)}<h2>Points</h2>{table}<h2>map.json</h2><pre>{dump}</pre>"
            "</body></html>")
