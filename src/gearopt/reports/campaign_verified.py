"""The simulated picks of ``gearopt verify`` against their tip widths, for the campaign report.

Reads the rows of a ``verified*.csv`` (one per design and operating point) as written: the
simulated volumetric efficiency and flow ripple beside each design's tip width ``tip_width``
(w_tip/m, module units), ``tip_width_mm`` and its problem's tip-width bound ``tip_width_min``.
Nothing is recomputed: a file written before those columns existed gets them from
``selected.csv`` (matched on the design variables) and the campaign's single bound, or goes
without.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from gearmodel.design.evaluation import USER_VARIABLES
from gearopt.reports.html import TEMPLATE, color

#: marker symbols and line dashes of the circuits
SYMBOLS = {"VT": "circle", "RT": "diamond"}
DASHES = {"VT": "solid", "RT": "dash"}
OP_KEYS = ("speed_rpm", "delta_p_bar")
TW_LABEL = "w_tip / m [-]"
BOUND_LABEL = "tip-width bound TW (w_tip / m ≥ TW) [-]"
ETA_LABEL = "simulated volumetric efficiency η_v [-]"
RMS_LABEL = "simulated flow-ripple RMS [L/min]"


def _single_bound(campaign):
    cons = campaign.get("constraints") if isinstance(campaign, dict) else None
    tw = cons.get("tip_width_min", 0.0) if isinstance(cons, dict) else 0.0
    vals = tw if isinstance(tw, (list, tuple)) else [tw]
    try:
        return float(vals[0]) if len(vals) == 1 else None
    except (TypeError, ValueError):
        return None


def with_tip_widths(frame, selected, campaign):
    """``frame`` with ``tip_width``, ``tip_width_mm`` and ``tip_width_min`` (older files: from
    ``selected.csv`` and a single-valued campaign bound; left out when not known)."""
    out = frame.copy()
    keys = [c for c in ("teeth",) + USER_VARIABLES if c in out.columns and c in selected.columns]
    add = [c for c in ("tip_width", "tip_width_min") if c in selected.columns
           and c not in out.columns]
    if add and "teeth" in keys and len(selected):
        sel = selected[keys + add].drop_duplicates(keys)
        for c in keys:
            out[c] = pd.to_numeric(out[c], errors="coerce")
        out = out.merge(sel, on=keys, how="left")
    bound = _single_bound(campaign)
    if "tip_width_min" not in out.columns and bound is not None:
        out["tip_width_min"] = bound
    if {"tip_width", "module_mm"} <= set(out.columns) and "tip_width_mm" not in out.columns:
        out["tip_width_mm"] = pd.to_numeric(out["tip_width"], errors="coerce") * out["module_mm"]
    for c in ("tip_width", "tip_width_mm", "tip_width_min", "volumetric_efficiency",
              "flow_ripple_rms_lpm", "teeth"):
        if c in out.columns:
            out[c] = pd.to_numeric(out[c], errors="coerce")
    return out


def _ok(frame, x):
    """The simulated rows with a finite ``x`` and η_v."""
    need = {"status", "circuit", "teeth", "volumetric_efficiency", x}
    if frame.empty or not need <= set(frame.columns):
        return frame.iloc[0:0]
    ok = (frame["status"].astype(str) == "ok") & np.isfinite(
        frame[[x, "volumetric_efficiency", "teeth"]].to_numpy(dtype=float)).all(axis=1)
    return frame[ok]


def _op_groups(df):
    """``(suffix, rows)`` per operating point (speed, Δp) and circuit; the suffix names the
    operating point only when there are several."""
    keys = [k for k in OP_KEYS if k in df.columns]
    ops = df[keys].drop_duplicates() if keys else pd.DataFrame()
    many = len(ops) > 1
    out = []
    for circuit in sorted(df["circuit"].astype(str).unique()):
        on_c = df[df["circuit"].astype(str) == circuit]
        for _, op in (ops.iterrows() if keys else [(0, {})]):
            sub = on_c
            for k in keys:
                sub = sub[sub[k] == op[k]]
            if sub.empty:
                continue
            tail = (f", {op['speed_rpm']:g} rpm, {op['delta_p_bar']:g} bar"
                    if many and len(keys) == 2 else "")
            out.append((circuit, tail, sub))
    return out


def _colour_index(teeth, zs):
    order = list(teeth) + sorted(set(int(z) for z in zs) - set(teeth))
    return {z: i for i, z in enumerate(order)}


def _col(df, name, default):
    return df[name].tolist() if name in df.columns else [default] * len(df)


def fig_verified_tip_width(frame, teeth):
    """η_v of each simulated pick against its tip width w_tip/m: one trace per circuit (and
    operating point), marker colours per tooth count (legend keys ``z = ..``)."""
    import plotly.graph_objects as go

    ok = _ok(frame, "tip_width")
    if ok.empty:
        return None
    ci = _colour_index(teeth, ok["teeth"])
    fig = go.Figure()
    for circuit, tail, sub in _op_groups(ok):
        zs = sub["teeth"].astype(int).tolist()
        custom = list(zip(_col(sub, "pick_row", ""), zs, _col(sub, "case_id", ""),
                          _col(sub, "tip_width_mm", np.nan), _col(sub, "tip_width_min", np.nan),
                          _col(sub, "flow_ripple_rms_lpm", np.nan)))
        fig.add_trace(go.Scatter(
            x=sub["tip_width"], y=sub["volumetric_efficiency"], mode="markers",
            name=circuit + tail, legendgroup=circuit + tail,
            marker={"color": [color(ci[z]) for z in zs], "size": 11,
                    "symbol": SYMBOLS.get(circuit, "square"),
                    "line": {"width": 1, "color": "#333"}},
            customdata=custom,
            hovertemplate=("row %{customdata[0]} (%{customdata[2]}), z = %{customdata[1]}"
                           "<br>w_tip / m = %{x:.4f}, w_tip = %{customdata[3]:.4f} mm"
                           "<br>TW = %{customdata[4]}<br>η_v = %{y:.5f}"
                           "<br>ripple RMS = %{customdata[5]:.4g} L/min"
                           f"<extra>{circuit + tail}</extra>")))
    for z in sorted(set(int(z) for z in ok["teeth"])):   # legend keys of the colours
        fig.add_trace(go.Scatter(x=[None], y=[None], mode="markers", name=f"z = {z}",
                                 legendgroup="teeth", hoverinfo="skip",
                                 marker={"color": color(ci[z]), "size": 11}))
    fig.update_layout(xaxis_title=TW_LABEL, yaxis_title=ETA_LABEL, template=TEMPLATE,
                      height=520, legend={"title": {"text": "circuit / tooth count"}})
    return fig


def bound_table(frame):
    """Per operating point, circuit, tip-width bound TW and tooth count: the simulated η_v and
    flow-ripple RMS (the mean when several designs share a problem, ``designs`` of them) and
    the tip width; empty unless the rows hold more than one bound (a tip-width sweep)."""
    ok = _ok(frame, "tip_width_min")
    if ok.empty or ok["tip_width_min"].nunique() < 2:
        return pd.DataFrame()
    keys = [k for k in OP_KEYS if k in ok.columns] + ["circuit", "tip_width_min", "teeth"]
    agg = {"volumetric_efficiency": ("volumetric_efficiency", "mean"),
           "designs": ("volumetric_efficiency", "size")}
    for c in ("flow_ripple_rms_lpm", "tip_width"):
        if c in ok.columns:
            agg[c] = (c, "mean")
    out = ok.assign(teeth=ok["teeth"].astype(int)).groupby(keys).agg(**agg).reset_index()
    return out.sort_values(keys).reset_index(drop=True)


def bound_table_html(table):
    """The :func:`bound_table` as one row per operating point, circuit and TW, with η_v and
    the flow-ripple RMS per tooth count."""
    index = [k for k in OP_KEYS if k in table.columns] + ["circuit", "tip_width_min"]
    wide = table.pivot_table(index=index, columns="teeth",
                             values=[c for c in ("volumetric_efficiency", "flow_ripple_rms_lpm")
                                     if c in table.columns])
    names = {"volumetric_efficiency": "η_v [-]", "flow_ripple_rms_lpm": "RMS [L/min]"}
    cols = [(q, z) for z in sorted(table["teeth"].unique()) for q in names if (q, z) in wide]
    wide = wide[cols]
    wide.columns = [f"{names[q]} z = {z}" for q, z in cols]
    wide = wide.reset_index().rename(columns={"speed_rpm": "speed [rpm]", "delta_p_bar": "Δp [bar]",
                                              "tip_width_min": "TW [-]"})
    return wide.to_html(index=False, float_format=lambda v: f"{v:.4g}", classes="summary",
                        border=0, na_rep="")


def fig_verified_bound(table, teeth):
    """η_v (top) and the flow-ripple RMS (bottom) against the tip-width bound TW, one line
    per tooth count and circuit (and operating point)."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    if table.empty:
        return None
    has_rms = "flow_ripple_rms_lpm" in table.columns
    fig = make_subplots(rows=2 if has_rms else 1, cols=1, shared_xaxes=True,
                        vertical_spacing=0.08)
    ci = _colour_index(teeth, table["teeth"])
    for circuit, tail, sub in _op_groups(table):
        for z in sorted(sub["teeth"].unique()):
            line = sub[sub["teeth"] == z].sort_values("tip_width_min")
            name = f"z = {z}, {circuit}{tail}"
            custom = list(zip([int(z)] * len(line), line["designs"],
                              _col(line, "tip_width", np.nan)))
            style = {"line": {"color": color(ci[int(z)]), "dash": DASHES.get(circuit, "dot")},
                     "marker": {"symbol": SYMBOLS.get(circuit, "square"), "size": 8},
                     "mode": "lines+markers", "legendgroup": name, "customdata": custom}
            hover = ("TW = %{x:g}, z = %{customdata[0]} (%{customdata[1]} design(s), "
                     "w_tip / m = %{customdata[2]:.4f})<br>")
            fig.add_trace(go.Scatter(x=line["tip_width_min"], y=line["volumetric_efficiency"],
                                     name=name, hovertemplate=hover + "η_v = %{y:.5f}"
                                     f"<extra>{name}</extra>", **style), row=1, col=1)
            if has_rms:
                fig.add_trace(go.Scatter(x=line["tip_width_min"], y=line["flow_ripple_rms_lpm"],
                                         name=name, showlegend=False,
                                         hovertemplate=hover + "RMS = %{y:.4g} L/min"
                                         f"<extra>{name}</extra>", **style), row=2, col=1)
    fig.update_yaxes(title_text=ETA_LABEL, row=1, col=1)
    if has_rms:
        fig.update_yaxes(title_text=RMS_LABEL, row=2, col=1)
    fig.update_xaxes(title_text=BOUND_LABEL, row=2 if has_rms else 1, col=1)
    fig.update_layout(template=TEMPLATE, height=720 if has_rms else 480)
    return fig
