"""Figures of the pump campaign report (:mod:`gearopt.reports.pump`): the cost of the stages,
the kinematic fronts with the simulated designs, the simulated objectives of every judged
design, the stage-4 search progress and each pick's operating map. Every figure is drawn from
the run folder's tables; a figure with nothing to draw is ``None``."""

from __future__ import annotations

import numpy as np
import pandas as pd

from gearopt.reports.campaign_fronts import fig_pareto
from gearopt.reports.html import TEMPLATE, color, esc
from gearopt.reports.opmap import MAPS
from gearopt.reports.pump_data import STAGES, finite

__all__ = ["fig_kinematic", "fig_map", "fig_search", "fig_simulated", "fig_stage_cost",
           "OBJECTIVE_AXES", "duty_label"]

#: the simulated objectives as drawn: (column, axis title, factor)
OBJECTIVE_AXES = (("leakage", "leakage: weighted 1 − η_v [%]", 100.0),
                  ("flow_ripple_rms_lpm", "flow ripple RMS, weighted [L/min]", 1.0),
                  ("max_chamber_pressure_bar", "peak chamber pressure [bar]", 1.0),
                  ("bearing_load_max_N", "peak bearing load [kN]", 1e-3))
FINAL = {"symbol": "diamond", "size": 19, "color": "#ff7f0e", "line": {"color": "#000",
                                                                        "width": 1.5}}
KINEMATIC = {"symbol": "star", "size": 12, "color": "gold", "line": {"color": "#000",
                                                                      "width": 1}}


def duty_label(d):
    """``1500 rpm, 200 bar`` of a duty point mapping."""
    return f"{d.get('speed_rpm', 0):g} rpm, {d.get('delta_p_bar', 0):g} bar"


def clock(seconds):
    """``84 s``, ``12 min 5 s``, ``2 h 3 min`` of a duration."""
    s = finite(seconds)
    if s is None:
        return "–"
    if s < 60:
        return f"{s:.1f} s" if s < 10 else f"{s:.0f} s"
    if s < 3600:
        return f"{int(s // 60)} min {int(round(s % 60))} s"
    return f"{int(s // 3600)} h {int(round(s % 3600 / 60))} min"


def fig_stage_cost(run):
    """Horizontal bars: the seconds of each stage, with its share of the run."""
    import plotly.graph_objects as go

    names = [s for s in STAGES if run.seconds(s) is not None]
    secs = [run.seconds(s) for s in names]
    total = sum(secs)
    if not names or total <= 0:
        return None
    text = [f"{clock(s)} ({100 * s / total:.0f} %)" for s in secs]
    fig = go.Figure(go.Bar(x=secs, y=[f"{STAGES.index(n) + 1} {n}" for n in names],
                           orientation="h", text=text, textposition="auto",
                           marker={"color": [color(STAGES.index(n)) for n in names]},
                           hovertemplate="%{y}: %{x:.1f} s<extra></extra>"))
    fig.update_layout(template=TEMPLATE, height=120 + 45 * len(names),
                      title=f"Wall time per stage (total {clock(total)})",
                      xaxis_title="wall time [s]", yaxis={"autorange": "reversed"},
                      margin={"l": 110})
    return fig


def _hover(frame):
    out = []
    for _, r in frame.iterrows():
        why = r.get("reason")
        why = "" if not isinstance(why, str) else f"<br>{esc(why[:90])}"
        score = finite(r.get("score"))
        out.append(f"z = {r.get('teeth')}, {r.get('stage')} g{r.get('generation')}, "
                   f"key {r.get('key')}<br>status {r.get('status')}"
                   + (f", score {score:.3g}" if score is not None else "") + why)
    return out


def fig_kinematic(run):
    """The stage-1 fronts OF2 against OF1 per tooth count (the kinematic campaign's picks as
    stars) with the designs the simulator judged and the final picks marked."""
    import plotly.graph_objects as go

    pareto, ev = run.kin_pareto, run.evaluations
    if pareto.empty or "front" not in pareto.columns:
        return None
    fig = fig_pareto(pareto, run.kin_selected, run.teeth)
    if fig is None:
        return None
    stars = [tr for tr in fig.data if tr.name == "selected (MCDM)"]
    fig.data = [tr for tr in fig.data if tr.name != "selected (MCDM)"]
    for tr in stars:                          # the campaign report's picks, in this context
        tr.name = "kinematic picks (stage 1 MCDM)"
        tr.marker.update(KINEMATIC)
    have = {"of1", "of2", "stage", "teeth"}.issubset(ev.columns)
    for stage, name, sym in (("rerank", "judged in stage 3 (rerank)", "circle-open"),
                             ("search", "judged in stage 4 (search)", "x-thin-open")):
        sub = ev[(ev["stage"] == stage) & ev["of1"].notna()] if have else ev.iloc[0:0]
        if sub.empty:
            continue
        fig.add_trace(go.Scatter(
            x=100 * sub["of1"], y=sub["of2"], mode="markers", name=name,
            marker={"symbol": sym, "size": 11 if stage == "rerank" else 8,
                    "color": [color(run.teeth.index(int(z))) if int(z) in run.teeth else "#777"
                              for z in sub["teeth"]], "line": {"width": 2}},
            text=_hover(sub), hovertemplate="%{text}<extra></extra>"))
    picks = run.selected
    if {"of1", "of2"}.issubset(picks.columns) and len(picks):
        fig.add_trace(go.Scatter(x=100 * picks["of1"], y=picks["of2"], mode="markers",
                                 name="final picks (stage 5)", marker=FINAL,
                                 text=[f"{r['label']}, z = {r['teeth']}"
                                       for _, r in picks.iterrows()],
                                 hovertemplate="%{text}<br>OF1 %{x:.4f} %<br>OF2 %{y:.4f}"
                                               "<extra></extra>"))
    for tr in stars:
        fig.add_trace(tr)
    fig.update_layout(title="Stage 1 kinematic fronts (lines) with the designs the simulator "
                            "judged and the picks", height=580)
    return fig


def _marks(fig, sub, row, col, xk, yk, fx, fy, name, marker, show):
    import plotly.graph_objects as go

    fig.add_trace(go.Scatter(x=sub[xk] * fx, y=sub[yk] * fy, mode="markers", name=name,
                             legendgroup=name, showlegend=show, marker=marker,
                             text=_hover(sub), hovertemplate="%{text}<extra></extra>"),
                  row=row, col=col)


def fig_simulated(run):
    """The simulated objectives of every judged design in two planes (leakage against the
    flow ripple; peak chamber pressure against peak bearing load) coloured by tooth count:
    the simulated front filled, the others open, designs that miss a limit as crosses; the
    kinematic picks as stars and the final picks as diamonds."""
    from plotly.subplots import make_subplots

    ev = run.evaluations
    need = {"status", "teeth", "feasible", "on_front"} | {c for c, _, _ in OBJECTIVE_AXES}
    if ev.empty or not need.issubset(ev.columns):
        return None
    ok = ev[(ev["status"] == "ok") & ev["leakage"].notna()]
    if ok.empty:
        return None
    (c1, t1, f1), (c2, t2, f2), (c3, t3, f3), (c4, t4, f4) = OBJECTIVE_AXES
    fig = make_subplots(rows=1, cols=2, horizontal_spacing=0.09,
                        subplot_titles=("leakage against flow ripple",
                                        "peak chamber pressure against peak bearing load"))
    planes = ((1, c1, c2, f1, f2), (2, c3, c4, f3, f4))
    for i, z in enumerate(run.teeth):
        g = ok[ok["teeth"] == z]
        for mask, what, sym, size in ((g["on_front"], "simulated front", "circle", 11),
                                      (g["feasible"] & ~g["on_front"], "meets every limit",
                                       "circle-open", 9),
                                      (~g["feasible"], "misses a limit", "x-thin-open", 9)):
            sub = g[mask]
            if sub.empty:
                continue
            marker = {"symbol": sym, "size": size, "color": color(i),
                      "line": {"width": 2, "color": "#000" if sym == "circle" else color(i)}}
            for col, xk, yk, fx, fy in planes:
                _marks(fig, sub, 1, col, xk, yk, fx, fy, f"z = {z}: {what}", marker, col == 1)
    kin = ok[ok["kinematic_pick"]] if "kinematic_pick" in ok.columns else ok.iloc[0:0]
    fin = ok[ok["key"].isin(run.result("picks").get("picks", []))] if "key" in ok else ok[:0]
    for sub, name, marker in ((fin, "final picks (stage 5)", FINAL),
                              (kin, "kinematic picks (stage 1)", KINEMATIC)):
        if len(sub):
            for col, xk, yk, fx, fy in planes:
                _marks(fig, sub, 1, col, xk, yk, fx, fy, name, marker, col == 1)
    fig.update_xaxes(title_text=t1, row=1, col=1)
    fig.update_yaxes(title_text=t2, row=1, col=1)
    fig.update_xaxes(title_text=t3, row=1, col=2)
    fig.update_yaxes(title_text=t4, row=1, col=2)
    fig.update_layout(template=TEMPLATE, height=560, legend={"orientation": "h", "y": -0.18},
                      title="Simulated objectives of every judged design (stages 3 and 4; "
                            "all four are minimised)")
    return fig


def fig_search(run):
    """Each simulated objective against the generation (0: the stage-3 designs that seed the
    search), with the best design meeting every limit so far."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    ev = run.evaluations
    if ev.empty or not {"generation", "stage"}.issubset(ev.columns) \
            or not (ev["stage"] == "search").any():
        return None
    ok = ev[(ev["status"] == "ok") & ev["leakage"].notna()]
    if ok.empty or ok["generation"].nunique() < 2:
        return None
    fig = make_subplots(rows=2, cols=2, shared_xaxes=True, vertical_spacing=0.12,
                        horizontal_spacing=0.09, subplot_titles=[t for _, t, _ in OBJECTIVE_AXES])
    gens = sorted(int(g) for g in ok["generation"].unique())
    for k, (col, title, f) in enumerate(OBJECTIVE_AXES):
        r, c = divmod(k, 2)
        for mask, name, sym, clr in ((ok["feasible"], "meets every limit", "circle", "#1f77b4"),
                                     (~ok["feasible"], "misses a limit", "x-thin-open",
                                      "#d62728")):
            sub = ok[mask]
            fig.add_trace(go.Scatter(x=sub["generation"], y=sub[col] * f, mode="markers",
                                     name=name, legendgroup=name, showlegend=k == 0,
                                     marker={"symbol": sym, "size": 8, "color": clr,
                                             "line": {"width": 2, "color": clr}},
                                     text=_hover(sub), hovertemplate="%{text}<extra></extra>"),
                          row=r + 1, col=c + 1)
        best = [ok[ok["feasible"] & (ok["generation"] <= g)][col].min() * f for g in gens]
        fig.add_trace(go.Scatter(x=gens, y=best, mode="lines", name="best meeting every "
                                 "limit so far", legendgroup="best", showlegend=k == 0,
                                 line={"color": "#000", "shape": "hv"}), row=r + 1, col=c + 1)
    fig.update_xaxes(title_text="generation (0: stage 3 designs)", dtick=1, row=2)
    fig.update_layout(template=TEMPLATE, height=640, title="Stage 4 search: the simulated "
                      "objectives per NSGA-II generation")
    return fig


def cell(v):
    """A heatmap cell's number: 4 significant digits, no exponent above 10^4."""
    f = finite(v)
    if f is None:
        return "–"
    return f"{f:,.0f}".replace(",", "\u202f") if abs(f) >= 1e4 else f"{f:.4g}"


def map_columns(frame):
    """``[(column, title), ...]`` of :data:`gearopt.reports.opmap.MAPS` that hold a finite,
    not all-zero value in ``frame``."""
    out = []
    for col, title in MAPS:
        if col not in frame.columns:
            continue
        v = pd.to_numeric(frame[col], errors="coerce").to_numpy(dtype=float)
        v = v[np.isfinite(v)]
        if v.size and np.any(v != 0.0):
            out.append((col, title))
    return out


def fig_map(frame, duty, label):
    """Heatmaps (values written in the cells, the duty points' cells labelled) over speed and
    pressure rise of the pick's operating map, one panel per quantity; lines when the map has
    one speed or one pressure; ``None`` for a single point."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    ok = frame[frame["status"] == "ok"] if "status" in frame.columns else frame
    cols = map_columns(ok)
    speeds = np.unique(ok["speed_rpm"].to_numpy(dtype=float)) if len(ok) else []
    dps = np.unique(ok["delta_p_bar"].to_numpy(dtype=float)) if len(ok) else []
    if not cols or len(ok) < 2:
        return None
    rows = (len(cols) + 1) // 2
    fig = make_subplots(rows=rows, cols=2, subplot_titles=[t for _, t in cols],
                        vertical_spacing=0.3 / rows, horizontal_spacing=0.1)
    grid = len(speeds) > 1 and len(dps) > 1
    for k, (col, title) in enumerate(cols):
        r, c = k // 2 + 1, k % 2 + 1
        if grid:
            z = np.full((len(dps), len(speeds)), np.nan)
            text = np.full(z.shape, "", dtype=object)
            for _, p in ok.iterrows():
                i, j = np.searchsorted(dps, p["delta_p_bar"]), np.searchsorted(speeds,
                                                                               p["speed_rpm"])
                z[i, j] = p[col]
                duty_cell = any(d["speed_rpm"] == p["speed_rpm"]
                                and d["delta_p_bar"] == p["delta_p_bar"] for d in duty)
                text[i, j] = (f"<b>{cell(p[col])}</b><br>duty point" if duty_cell
                              else cell(p[col]))
            fig.add_trace(go.Heatmap(x=speeds, y=dps, z=z, text=text, colorscale="Viridis",
                                     showscale=False, texttemplate="%{text}",
                                     hovertemplate="%{x:g} rpm, %{y:g} bar: %{z:.4g}"
                                                   f"<extra>{esc(title)}</extra>"), row=r, col=c)
            fig.update_xaxes(title_text="speed [rpm]", tickvals=speeds, row=r, col=c)
            fig.update_yaxes(title_text="pressure rise [bar]", tickvals=dps, row=r, col=c)
        else:
            along, name, key = ((speeds, "speed [rpm]", "speed_rpm") if len(speeds) > 1
                                else (dps, "pressure rise [bar]", "delta_p_bar"))
            line = ok.sort_values(key)
            fig.add_trace(go.Scatter(x=line[key], y=line[col], mode="lines+markers",
                                     showlegend=False, line={"color": color(k)}), row=r, col=c)
            fig.update_xaxes(title_text=name, row=r, col=c)
    fig.update_layout(template=TEMPLATE, height=120 + 330 * rows,
                      title=f"{label}: operating map ({len(ok)} points"
                            + ("" if grid else f" at {dps[0]:g} bar" if len(speeds) > 1
                               else f" at {speeds[0]:g} rpm") + ")")
    return fig
