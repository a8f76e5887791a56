"""The HTML report of a groove campaign: the front with the baseline, the groove
drawings over the gear outlines (Figure 213), and the outlet flow and tooth-space pressure of
the baseline against the selected layout. It reads the run folder only."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from gearopt.reports.html import CSS, TEMPLATE, color, esc, render

LABELS = {"flow_ripple_rms_lpm": "flow ripple RMS [L/min]",
          "flow_ripple_p2p_lpm": "flow ripple p2p [L/min]",
          "max_chamber_pressure_bar": "peak chamber pressure [bar]",
          "min_chamber_pressure_bar": "lowest chamber pressure [bar]",
          "volumetric_efficiency": "volumetric efficiency [-]",
          "pressure_ripple_p2p_bar": "delivery pressure ripple p2p [bar]"}


def _front_figure(evals, meta, selected):
    import plotly.graph_objects as go

    obj = meta["objectives"]
    fig = go.Figure()
    kx = f"objective_{obj[0]}"
    ky = f"objective_{obj[1]}" if len(obj) > 1 else "volumetric_efficiency"
    for mask, name, col, sym in ((~evals["feasible"], "infeasible", "#bbbbbb", "x"),
                                 (evals["feasible"] & ~evals["on_front"], "feasible", "#1f77b4",
                                  "circle-open"),
                                 (evals["on_front"], "front", "#d62728", "circle")):
        sub = evals[mask & evals[kx].notna()]
        fig.add_trace(go.Scatter(x=sub[kx], y=sub[ky], mode="markers", name=name,
                                 marker={"color": col, "symbol": sym, "size": 8},
                                 text=[f"{r['stage']} g{r['generation']}: {r['reason']}"
                                       for _, r in sub.iterrows()]))
    base = meta["baseline_search"][0]
    by = base.get(obj[1]) if len(obj) > 1 else base.get("volumetric_efficiency")
    fig.add_trace(go.Scatter(x=[base.get(obj[0])], y=[by], mode="markers",
                             name="baseline (search grid)",
                             marker={"color": "#000", "symbol": "star", "size": 14}))
    for j, (_, r) in enumerate(selected.iterrows()):
        fig.add_trace(go.Scatter(x=[r.get(f"search_{obj[0]}")],
                                 y=[r.get(f"search_{obj[1]}") if len(obj) > 1
                                    else r.get("search_volumetric_efficiency")],
                                 mode="markers", name=f"{r['label']} (search grid)",
                                 marker={"color": color(j + 2), "symbol": "diamond",
                                         "size": 14}))
    fig.update_layout(template=TEMPLATE, height=480, xaxis_title=LABELS.get(obj[0], obj[0]),
                      yaxis_title=LABELS.get(obj[1] if len(obj) > 1 else
                                             "volumetric_efficiency", ""),
                      title="Every simulated candidate (search grid)")
    return fig


def drawing_figure(drawing):
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    layouts = drawing["layouts"]
    fig = make_subplots(rows=1, cols=len(layouts), subplot_titles=list(layouts),
                        horizontal_spacing=0.04)
    a, ra = drawing["center_distance_mm"], drawing["addendum_radius_mm"]
    t = np.linspace(0.0, 2.0 * np.pi, 200)
    for c, (name, polys) in enumerate(layouts.items(), start=1):
        for key in ("gear1", "gear2"):
            g = np.asarray(drawing[key])
            fig.add_trace(go.Scatter(x=g[:, 0], y=g[:, 1], mode="lines", showlegend=False,
                                     line={"color": "#555", "width": 1}), row=1, col=c)
        for cx in (0.0, a):
            fig.add_trace(go.Scatter(x=cx + ra * np.cos(t), y=ra * np.sin(t), mode="lines",
                                     showlegend=False, line={"color": "#aaa", "dash": "dot",
                                                             "width": 1}), row=1, col=c)
        for kind, col in (("delivery", "#d62728"), ("suction", "#1f77b4"),
                          ("backflow", "#2ca02c")):
            for ring in polys.get(kind, []):
                r = np.asarray(ring)
                fig.add_trace(go.Scatter(x=r[:, 0], y=r[:, 1], mode="lines", fill="toself",
                                         name=kind, showlegend=(c == 1),
                                         line={"color": col}, opacity=0.6), row=1, col=c)
        fig.add_trace(go.Scatter(x=[0.5 * a], y=[0.0], mode="markers", showlegend=False,
                                 marker={"color": "#000", "size": 5}), row=1, col=c)
        # both casing bores (the notches sit at the delivery-side casing edges)
        fig.update_xaxes(range=[-1.05 * ra, a + 1.05 * ra], row=1, col=c, title_text="x [mm]")
        fig.update_yaxes(range=[-1.05 * ra, 1.05 * ra], row=1, col=c, scaleanchor=f"x{c}",
                         scaleratio=1)
    fig.update_layout(template=TEMPLATE, height=520,
                      title="Relief grooves on the top bushing over the gear outlines at the "
                            "mesh (Figure 213); outlet y > 0")
    return fig


def _series_figure(run_dir, selected):
    import pandas as pd
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    fig = make_subplots(rows=2, cols=1, shared_xaxes=True, vertical_spacing=0.08,
                        subplot_titles=("Outlet flow [L/min] (full grid, point 0)",
                                        "Pressure of gear 1's tooth space 0 [bar]"))
    labels = ["baseline"] + list(selected["label"]) if len(selected) else ["baseline"]
    for j, lab in enumerate(labels):
        f = Path(run_dir) / "series" / f"{lab}-0.parquet"
        if not f.is_file():
            continue
        s = pd.read_parquet(f)
        style = {"color": "#000" if j == 0 else color(j + 1)}
        fig.add_trace(go.Scatter(x=s["phi_deg"], y=s["outlet_flow_lpm"], name=lab,
                                 line=style), row=1, col=1)
        fig.add_trace(go.Scatter(x=s["phi_deg"], y=s["tooth_space_pressure_bar"], name=lab,
                                 line=style, showlegend=False), row=2, col=1)
    fig.update_layout(template=TEMPLATE, height=700)
    fig.update_xaxes(title_text="gear 1 rotation [deg]", row=2, col=1)
    return fig


def build_groove_report(run_dir):
    """The page (one string) of a groove campaign's run folder."""
    import pandas as pd

    run_dir = Path(run_dir)
    meta = json.loads((run_dir / "meta.json").read_text())
    evals = pd.read_parquet(run_dir / "evaluations.parquet")
    sel_path = run_dir / "selected.csv"
    selected = (pd.read_csv(sel_path) if sel_path.stat().st_size > 1 else pd.DataFrame())
    drawing = json.loads((run_dir / "drawing.json").read_text())
    figs = [("Front", _front_figure(evals, meta, selected)),
            ("Groove layouts", drawing_figure(drawing)),
            ("Baseline against the selected layout", _series_figure(run_dir, selected))]
    body = "".join(f"<h2>{esc(t)}</h2><div class='figure'>{render(f, f'g{k}', k == 0)}</div>"
                   for k, (t, f) in enumerate(figs))
    obj = meta["objectives"][0]
    notes = [f"<p class='note'>{esc(w)}</p>" for w in meta.get("warnings", [])]
    rows = []
    base = meta["baseline_full"][0] if meta["baseline_full"] else {}
    keys = list(dict.fromkeys(meta["objectives"] + ["volumetric_efficiency",
                                                    "min_chamber_pressure_bar"]))
    sym0 = meta["baseline_symmetry"]
    rows.append(["baseline (full grid)"] + [base.get(k) for k in keys]
                + [sym0["mirror"], sym0["point"], ""])
    for _, r in selected.iterrows():
        rows.append([f"{r['label']} (full grid)"] + [r.get(k) for k in keys]
                    + [r["symmetry_mirror"], r["symmetry_point"],
                       "yes" if r["confirmed"] else "no"])
    table = pd.DataFrame(rows, columns=["layout"] + keys + ["mirror index", "point index",
                                                            "constraints met"])
    summary = table.to_html(index=False, float_format=lambda v: f"{v:.4g}", classes="summary",
                            border=0)
    change = meta.get("selected_change_pct")
    head = (f"{esc(meta['name'])}: {meta['evaluated']} candidates ({meta['feasible']} feasible, "
            f"front {meta['front']}), search grid {meta['search_steps']} steps, full grid "
            f"{meta['full_steps']}; {meta['total_seconds']:.0f} s")
    if change is not None:
        head += esc(f"; {obj} {change:+.1f} % against the baseline on the full grid")
    var_table = pd.DataFrame([{"variable": k, "lower": v[0], "upper": v[1]}
                              for k, v in meta["bounds_mm"].items()]).to_html(
        index=False, float_format=lambda v: f"{v:.4g}", classes="summary", border=0)
    sel_table = (selected.drop(columns=[c for c in selected.columns
                                        if c.startswith(("baseline_search_", "search_"))])
                 .to_html(index=False, float_format=lambda v: f"{v:.4g}", classes="summary",
                          border=0) if len(selected) else "<p>no feasible layout</p>")
    return ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>GearOpt grooves</title>"
            f"<style>{CSS}</style></head><body><h1>Relief-groove campaign</h1>"
            f"<p class='meta'>{head}</p>{''.join(notes)}<h2>Summary</h2>{summary}"
            "<p>Symmetry indices: Jaccard distance of the suction groove from the mirror image "
            "(about the line of centres) and the point image (about the pitch point) of the "
            "delivery groove; 0 is exact symmetry.</p>"
            f"{body}<h2>Variables and bounds (mm)</h2>{var_table}<h2>selected.csv</h2>"
            f"{sel_table}</body></html>")
