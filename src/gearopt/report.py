"""Self-contained HTML report of a campaign run folder (plotly, opens offline).

:func:`build_report` reads the files the campaign runner leaves in a run folder and writes
``report.html`` beside them, atomically:

* ``campaign.yaml``: the resolved campaign (``name``, ``teeth``, ...);
* ``evaluations.parquet``: every evaluated design (``teeth``, ``stage``, ``generation``, the
  design variables with angles in degrees, ``of1`` as a fraction, ``of2``, ``cv``, ``feasible``);
* ``pareto.csv``: the per-tooth-count fronts (``front == "teeth"``) and the global front
  (``front == "global"``);
* ``selected.csv``: one selected design per tooth count;
* ``convergence.csv``: hypervolume per generation (``teeth, tip_width_min, island,
  generation, hv, front_size``; ``island == -1``: all islands pooled), normalised by each
  problem's reference point.

``pareto.csv`` may carry ``active_constraints`` (``;``-joined names) and, like
``selected.csv``, ``tip_width_min``; with more than one TW value (a tip-width sweep) the fronts
and curves are drawn per (TW, z).

Sections: (a) Pareto fronts OF2 vs OF1 per tooth count and the global front (Figure 202 of
the dissertation), (b) the feasible Sobol designs with the front, per tooth count (Figure 203),
(c) the selected designs, (d) each selected pair meshing at its dual-flank centre distance
(Figure 201), (e) its kinematic flow over one pitch (Eq 125, Figure 75), (f) the hypervolume
convergence, (g) the front designs in parallel coordinates, (h) the share of front designs on
which each constraint is active, (i) the MCDM pick as the OF1 weight sweeps 0..1 (see
:func:`mcdm_sweep`). Lengths are in module
units. Missing files or tooth counts without a feasible design are reported in the page; the
report is still written.
"""

from __future__ import annotations

import datetime as _dt
import html
import math
import os
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd

__all__ = ["build_report", "REPORT_NAME", "FIGURE_IDS", "mcdm_sweep", "active_fractions"]

REPORT_NAME = "report.html"
#: div ids of the figures, in page order
FIGURE_IDS = ("fig-pareto", "fig-cloud", "fig-selected", "fig-pairs", "fig-flow",
              "fig-convergence", "fig-parcoords", "fig-active", "fig-mcdm")

_DESIGN_COLS = ("x", "ha", "hb", "alpha_d_deg", "alpha_c_deg", "rho_d", "rho_c")
_PALETTE = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b",
            "#e377c2", "#7f7f7f", "#bcbd22")
_TEMPLATE = "plotly_white"


# --------------------------------------------------------------------------------------
# loading


def _read_campaign(run_dir, notes):
    path = run_dir / "campaign.yaml"
    if not path.exists():
        notes.append("campaign.yaml is missing.")
        return {}
    try:
        import yaml

        data = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
        if not isinstance(data, dict):
            raise ValueError("not a mapping")
        return data
    except Exception as exc:  # a broken campaign file must not stop the report
        notes.append(f"campaign.yaml could not be read ({exc}).")
        return {}


def _campaign_teeth(campaign):
    t = campaign.get("teeth")
    try:
        if isinstance(t, dict):
            lo, hi = t.get("from", t.get("from_")), t.get("to")
            return list(range(int(lo), int(hi) + 1))
        if isinstance(t, (list, tuple)):
            return [int(v) for v in t]
        if t is not None:
            return [int(t)]
    except (TypeError, ValueError):
        pass
    return []


def _read_table(path, notes, reader):
    if not path.exists():
        notes.append(f"{path.name} is missing.")
        return pd.DataFrame()
    try:
        return reader(path)
    except Exception as exc:
        notes.append(f"{path.name} could not be read ({exc}).")
        return pd.DataFrame()


def _numeric(df, cols):
    for c in cols:
        if c in df.columns:
            df[c] = pd.to_numeric(df[c], errors="coerce")
    return df


def _with_columns(df, cols):
    extra = [c for c in cols if c not in df.columns]
    return df.reindex(columns=list(df.columns) + extra) if extra else df


def _bool(series):
    if series.dtype == bool:
        return series
    return series.astype(str).str.strip().str.lower().isin(("true", "1", "yes"))


def _load(run_dir):
    notes = []
    campaign = _read_campaign(run_dir, notes)
    ev = _read_table(run_dir / "evaluations.parquet", notes, pd.read_parquet)
    pareto = _read_table(run_dir / "pareto.csv", notes, pd.read_csv)
    selected = _read_table(run_dir / "selected.csv", notes, pd.read_csv)
    conv = _read_table(run_dir / "convergence.csv", notes, pd.read_csv)
    num = ("teeth", "generation", "of1", "of2", "cv", "contact_ratio", "tip_width",
           "backlash_check", "tip_width_min") + _DESIGN_COLS
    # missing columns become empty ones, so that every section can filter on them
    ev = _with_columns(ev, ("teeth", "stage", "generation", "of1", "of2", "feasible") + _DESIGN_COLS)
    pareto = _with_columns(pareto, ("front", "teeth", "of1", "of2") + _DESIGN_COLS)
    selected = _with_columns(selected, ("teeth",) + _DESIGN_COLS + ("of1", "of2"))
    for df in (ev, pareto, selected):
        _numeric(df, num)
    ev = ev[np.isfinite(ev["teeth"].to_numpy(dtype=float))]
    pareto = pareto[np.isfinite(pareto["teeth"].to_numpy(dtype=float))]
    selected = selected[np.isfinite(selected["teeth"].to_numpy(dtype=float))]
    if "feasible" in ev.columns:
        ev["feasible"] = _bool(ev["feasible"])
    if "extreme" in selected.columns:
        selected["extreme"] = _bool(selected["extreme"])
    conv = _with_columns(conv, ("teeth", "generation", "hv"))
    _numeric(conv, ("teeth", "tip_width_min", "island", "generation", "hv", "front_size"))
    conv = conv[np.isfinite(conv["teeth"].to_numpy(dtype=float))]
    return campaign, ev, pareto, selected, conv, notes


def _valid_designs(selected):
    """Selected rows with a complete, finite design (others count as 'no design')."""
    design_cols = ("beta",) if "beta" in selected.columns else _DESIGN_COLS
    cols = [c for c in ("teeth",) + design_cols if c in selected.columns]
    if len(cols) < 1 + len(design_cols) or selected.empty:
        return selected.iloc[0:0]
    ok = np.all(np.isfinite(selected[cols].to_numpy(dtype=float)), axis=1)
    return selected[ok].sort_values("teeth")


def _color(i):
    return _PALETTE[i % len(_PALETTE)]


# --------------------------------------------------------------------------------------
# figures


_DASHES = ("solid", "dash", "dot", "dashdot", "longdash", "longdashdot")
_SYMBOLS = ("circle", "square", "triangle-up", "diamond", "cross", "x", "pentagon", "hexagon")


def _tip_widths(*frames):
    """Distinct finite ``tip_width_min`` values over ``frames`` (a TW sweep when more than one)."""
    vals = set()
    for df in frames:
        if "tip_width_min" in df.columns:
            v = pd.to_numeric(df["tip_width_min"], errors="coerce").to_numpy(dtype=float)
            vals.update(float(x) for x in v[np.isfinite(v)])
    return sorted(vals)


def _groups(df, teeth, tws):
    """``(label, rows, colour index, TW index)`` per tooth count, or per (TW, tooth count) when
    ``tws`` holds more than one value (a tip-width sweep); empty groups are skipped."""
    if df.empty or "teeth" not in df.columns:
        return []
    out = []
    if len(tws) > 1 and "tip_width_min" in df.columns:
        tw_col = pd.to_numeric(df["tip_width_min"], errors="coerce").to_numpy(dtype=float)
        for j, tw in enumerate(tws):
            on_tw = np.isclose(tw_col, tw, rtol=0.0, atol=1e-12)
            for i, z in enumerate(teeth):
                sub = df[on_tw & (df["teeth"] == z).to_numpy()]
                if not sub.empty:
                    out.append((f"TW = {tw:g}, z = {z}", sub, i, j))
        return out
    for i, z in enumerate(teeth):
        sub = df[df["teeth"] == z]
        if not sub.empty:
            out.append((f"z = {z}", sub, i, 0))
    return out


def _teeth_front(pareto):
    if not {"front", "teeth", "of1", "of2"}.issubset(pareto.columns):
        return pareto.iloc[0:0]
    return pareto[pareto["front"].astype(str) == "teeth"]


def _fig_pareto(pareto, selected, teeth):
    import plotly.graph_objects as go

    fig = go.Figure()
    have = {"teeth", "of1", "of2"}.issubset(pareto.columns)
    front = pareto[pareto["front"].astype(str) == "teeth"] if have and "front" in pareto else pareto.iloc[0:0]
    tws = _tip_widths(pareto, selected)
    sweep = len(tws) > 1
    for label, f, i, j in _groups(front, teeth, tws):
        f = f.sort_values("of1")
        fig.add_trace(go.Scatter(x=100.0 * f["of1"], y=f["of2"], mode="lines+markers",
                                 name=label, line=dict(color=_color(i), width=1.5,
                                                       dash=_DASHES[j % len(_DASHES)]),
                                 marker=dict(size=5, color=_color(i),
                                             symbol=_SYMBOLS[j % len(_SYMBOLS)]),
                                 hovertemplate=f"{label}<br>OF1 %{{x:.4f}} %<br>OF2 %{{y:.4f}}<extra></extra>"))
    glob = pareto[pareto["front"].astype(str) == "global"].sort_values("of1") if have and "front" in pareto else pareto.iloc[0:0]
    glob_sets = ([(f"global front, TW = {tw:g}", g) for tw, g in
                  ((tw, glob[np.isclose(glob["tip_width_min"].to_numpy(dtype=float), tw, rtol=0.0, atol=1e-12)])
                   for tw in tws) if not g.empty]
                 if sweep and "tip_width_min" in glob.columns else [("global front", glob)])
    for j, (gname, g) in enumerate(glob_sets):
        if g.empty:
            continue
        fig.add_trace(go.Scatter(
            x=100.0 * g["of1"], y=g["of2"], mode="lines+markers", name=gname,
            line=dict(color="black", width=2.5, dash="dot"),
            marker=dict(size=7, color="black", symbol=("diamond-open", "square-open", "circle-open",
                                                       "triangle-up-open")[j % 4]),
            text=[f"z = {int(z)}" for z in g["teeth"]] if "teeth" in g else None,
            hovertemplate=f"{gname}, %{{text}}<br>OF1 %{{x:.4f}} %<br>OF2 %{{y:.4f}}<extra></extra>"))
    if not selected.empty and {"of1", "of2"}.issubset(selected.columns):
        text = [f"z = {int(z)}" for z in selected["teeth"]]
        if sweep and "tip_width_min" in selected.columns:
            text = [f"TW = {tw:g}, {t}" if _finite(tw) else t
                    for tw, t in zip(selected["tip_width_min"], text)]
        fig.add_trace(go.Scatter(
            x=100.0 * selected["of1"], y=selected["of2"], mode="markers", name="selected (MCDM)",
            marker=dict(size=13, symbol="star", color="gold", line=dict(color="black", width=1)),
            text=text,
            hovertemplate="selected, %{text}<br>OF1 %{x:.4f} %<br>OF2 %{y:.4f}<extra></extra>"))
    if not fig.data:
        return None
    fig.update_layout(template=_TEMPLATE, height=560,
                      title="Pareto fronts per tooth count and global front"
                            + (" (tip-width sweep: line style = TW)" if sweep else ""),
                      xaxis_title="OF1: flow non-uniformity δ/Q_mean [%]",
                      yaxis_title="OF2: pump volume / displacement V̂_pump/Q̂_mean [-]",
                      legend=dict(orientation="v"))
    return fig


def _fig_cloud(ev, pareto, teeth, max_points=20000):
    import plotly.graph_objects as go

    fig = go.Figure()
    need = {"teeth", "of1", "of2", "feasible"}
    if not need.issubset(ev.columns):
        return None, []
    stage = ev["stage"].astype(str) if "stage" in ev.columns else pd.Series("sobol", index=ev.index)
    cloud = ev[(stage == "sobol") & ev["feasible"]]
    have_front = {"teeth", "of1", "of2", "front"}.issubset(pareto.columns)
    shown = []
    for i, z in enumerate(teeth):
        c = cloud[cloud["teeth"] == z]
        f = (pareto[(pareto["front"].astype(str) == "teeth") & (pareto["teeth"] == z)].sort_values("of1")
             if have_front else pareto.iloc[0:0])
        if c.empty and f.empty:
            continue
        if len(c) > max_points:
            c = c.sample(max_points, random_state=0)
        vis = len(shown) == 0
        fig.add_trace(go.Scatter(x=100.0 * c["of1"], y=c["of2"], mode="markers",
                                 name=f"z = {z}: feasible Sobol designs ({len(c)})", visible=vis,
                                 marker=dict(size=6, color=_color(i), opacity=0.45),
                                 hovertemplate="OF1 %{x:.4f} %<br>OF2 %{y:.4f}<extra>Sobol</extra>"))
        fx = 100.0 * f["of1"] if "of1" in f.columns else []
        fy = f["of2"] if "of2" in f.columns else []
        fig.add_trace(go.Scatter(x=fx, y=fy, mode="lines+markers",
                                 name=f"z = {z}: Pareto front", visible=vis,
                                 line=dict(color="black", width=2), marker=dict(size=6, color="black"),
                                 hovertemplate="OF1 %{x:.4f} %<br>OF2 %{y:.4f}<extra>front</extra>"))
        shown.append(z)
    if not shown:
        return None, []
    n = 2 * len(shown)
    buttons = []
    for k, z in enumerate(shown):
        vis = [False] * n
        vis[2 * k] = vis[2 * k + 1] = True
        buttons.append(dict(label=f"z = {z}", method="update",
                            args=[{"visible": vis}, {"title.text": f"Feasible Sobol designs and Pareto front, z = {z}"}]))
    buttons.append(dict(label="all", method="update",
                        args=[{"visible": [True] * n}, {"title.text": "Feasible Sobol designs and Pareto fronts, all tooth counts"}]))
    fig.update_layout(
        template=_TEMPLATE, height=560,
        title=f"Feasible Sobol designs and Pareto front, z = {shown[0]}",
        xaxis_title="OF1: flow non-uniformity [%]", yaxis_title="OF2: V̂_pump/Q̂_mean [-]",
        updatemenus=[dict(type="dropdown", buttons=buttons, x=1.0, xanchor="right", y=1.12,
                          yanchor="top", showactive=True, active=0)])
    return fig, shown


def _fmt(v, digits):
    try:
        f = float(v)
    except (TypeError, ValueError):
        return "" if v is None else str(v)
    if not math.isfinite(f):
        return "–"
    return f"{f:.{digits}f}"


def _fig_selected(selected):
    import plotly.graph_objects as go

    spec = [  # column, header, formatter
        ("teeth", "z", lambda v: _fmt(v, 0)),
        ("x", "x [m]", lambda v: _fmt(v, 4)),
        ("ha", "h_a [m]", lambda v: _fmt(v, 4)),
        ("hb", "h_b [m]", lambda v: _fmt(v, 4)),
        ("alpha_d_deg", "α_d [deg]", lambda v: _fmt(v, 3)),
        ("alpha_c_deg", "α_c [deg]", lambda v: _fmt(v, 3)),
        ("rho_d", "ρ_d [m]", lambda v: _fmt(v, 4)),
        ("rho_c", "ρ_c [m]", lambda v: _fmt(v, 4)),
        ("beta", "β = A/m [-]", lambda v: _fmt(v, 6)),
        ("beta_min", "β min (Eq 57)", lambda v: _fmt(v, 6)),
        ("beta_max", "β max (Eq 49)", lambda v: _fmt(v, 6)),
        ("tip_radius", "tip radius [m]", lambda v: _fmt(v, 4)),
        ("of1", "OF1 [%]", lambda v: _fmt(100.0 * float(v), 4) if _finite(v) else "–"),
        ("of2", "OF2 [-]", lambda v: _fmt(v, 4)),
        ("contact_ratio", "CR [-]", lambda v: _fmt(v, 4)),
        ("tip_width", "tip width [m]", lambda v: _fmt(v, 4)),
        ("backlash_check", "BC [-]", lambda v: _fmt(v, 4)),
        ("active_constraints", "active constraints", lambda v: "" if _missing(v) else str(v).replace(";", "; ")),
        ("mcdm_method", "MCDM", lambda v: "" if _missing(v) else str(v)),
        ("extreme", "extreme", lambda v: "" if _missing(v) else ("yes" if bool(v) else "no")),
    ]
    cols = [s for s in spec if s[0] in selected.columns
            and not selected[s[0]].map(_missing).all()]
    if not cols or selected.empty:
        return None
    values = [[fmt(v) for v in selected[c]] for c, _, fmt in cols]
    fig = go.Figure(go.Table(
        columnwidth=[28 if c in ("teeth",) else 110 if c == "active_constraints" else 52 for c, _, _ in cols],
        header=dict(values=[h for _, h, _ in cols], fill_color="#dde6f0", align="center",
                    font=dict(size=12)),
        cells=dict(values=values, align="center", font=dict(size=12), height=24)))
    fig.update_layout(template=_TEMPLATE, height=120 + 26 * len(selected),
                      margin=dict(l=10, r=10, t=40, b=10),
                      title="Selected designs (lengths in module units m, angles in degrees)")
    return fig


def _finite(v):
    try:
        return math.isfinite(float(v))
    except (TypeError, ValueError):
        return False


def _missing(v):
    return v is None or (isinstance(v, float) and math.isnan(v))


def _design_args(row):
    return (int(row["teeth"]), float(row["x"]), float(row["ha"]), float(row["hb"]),
            math.radians(float(row["alpha_d_deg"])), math.radians(float(row["alpha_c_deg"])),
            float(row["rho_d"]), float(row["rho_c"]))


def _circle(r, cx=0.0, n=181):
    t = np.linspace(0.0, 2.0 * np.pi, n)
    return cx + r * np.cos(t), r * np.sin(t)


def _fig_pairs(designs, notes):
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    from gearmodel.meshing import dual_flank_pitch_radius
    from gearmodel.outline import pair_outline

    drawn = []
    for _, row in designs.iterrows():
        args = _design_args(row)
        z, x, ha, hb, ad, ac, rd, rc = args
        try:
            rw, exists, _ = dual_flank_pitch_radius(z, x, ad, ac)
            rw = float(rw)
            g1, g2 = pair_outline(*args, center_distance=2.0 * rw)
        except Exception as exc:
            notes.append(f"z = {z}: the gear pair could not be drawn ({exc}).")
            continue
        drawn.append((z, rw, bool(exists), g1, g2, z / 2.0 + x + ha))
    if not drawn:
        return None
    ncol = min(2, len(drawn))
    nrow = int(math.ceil(len(drawn) / ncol))
    titles = [f"z = {z}, a/m = {2 * rw:.4f}" + ("" if ok else " (no dual-flank distance)")
              for z, rw, ok, *_ in drawn]
    fig = make_subplots(rows=nrow, cols=ncol, subplot_titles=titles,
                        horizontal_spacing=0.04, vertical_spacing=0.08 / max(nrow, 1))
    for k, (z, rw, ok, g1, g2, ra) in enumerate(drawn):
        r, c = divmod(k, ncol)
        for poly, name, col in ((g1, "gear 1 (drive)", "#4c78a8"), (g2, "gear 2", "#f58518")):
            fig.add_trace(go.Scatter(x=poly[:, 0], y=poly[:, 1], mode="lines", fill="toself",
                                     fillcolor=col, opacity=0.75, line=dict(color="black", width=0.8),
                                     name=name, showlegend=False, hoverinfo="skip"),
                          row=r + 1, col=c + 1)
        for cx in (0.0, 2.0 * rw):
            px, py = _circle(rw, cx)
            fig.add_trace(go.Scatter(x=px, y=py, mode="lines", name="dual-flank pitch circle",
                                     showlegend=False,
                                     line=dict(color="gray", width=0.8, dash="dash"),
                                     hoverinfo="skip"), row=r + 1, col=c + 1)
            fig.add_trace(go.Scatter(x=[cx], y=[0.0], mode="markers", showlegend=False,
                                     marker=dict(symbol="cross-thin", size=8, color="black",
                                                 line=dict(width=1)),
                                     hoverinfo="skip"), row=r + 1, col=c + 1)
        idx = "" if k == 0 else str(k + 1)
        fig.update_xaxes(range=[-ra * 1.05, 2 * rw + ra * 1.05], showgrid=False, zeroline=False,
                         title_text="x / m", row=r + 1, col=c + 1)
        fig.update_yaxes(scaleanchor=f"x{idx}", scaleratio=1.0, showgrid=False, zeroline=False,
                         title_text="y / m" if c == 0 else None, row=r + 1, col=c + 1)
    fig.update_layout(template=_TEMPLATE, height=120 + 400 * nrow,
                      title="Selected gear pairs at the dual-flank centre distance (module units)",
                      showlegend=False)
    return fig


def _fig_pairs_cosine(selected, notes):
    """Selected cosine-rack pairs meshing at the centre distance 2 r_p = N (module units)."""
    import plotly.graph_objects as go

    from gearmodel import cosine

    fig = go.Figure()
    n = 0
    x0 = 0.0
    for _, row in selected.sort_values("teeth").iterrows():
        z, beta = int(row["teeth"]), float(row["beta"])
        try:
            g = cosine.gear_points(z, beta)
        except Exception as exc:                      # drawing only: report and go on
            notes.append(f"z = {z}: the cosine gear could not be drawn ({exc}).")
            continue
        c, s_ = np.cos(np.pi + np.pi / z), np.sin(np.pi + np.pi / z)
        g2 = np.column_stack([c * g[:, 0] - s_ * g[:, 1] + z, s_ * g[:, 0] + c * g[:, 1]])
        for poly, col in ((g, "#4c78a8"), (g2, "#f58518")):
            fig.add_trace(go.Scatter(x=poly[:, 0] + x0, y=poly[:, 1], mode="lines", fill="toself",
                                     fillcolor=col, opacity=0.75, showlegend=False,
                                     line=dict(color="black", width=0.8), hoverinfo="skip"))
        fig.add_annotation(x=x0 + z / 2, y=z / 2 + beta + 1.0, showarrow=False,
                           text=f"z = {z}, β = {beta:.4f}")
        x0 += 2 * z + 4 * beta + 2
        n += 1
    if not n:
        return None
    fig.update_layout(template=_TEMPLATE, height=520, showlegend=False,
                      title="Selected cosine-rack gear pairs at a = 2 r_p (module units)")
    fig.update_yaxes(scaleanchor="x", scaleratio=1.0, showgrid=False, zeroline=False)
    fig.update_xaxes(showgrid=False, zeroline=False)
    return fig


def _fig_flow_cosine(selected, notes):
    """Kinematic flow of the selected cosine pairs over one pitch (Eq 307)."""
    import plotly.graph_objects as go

    from gearmodel import cosine

    fig = go.Figure()
    for i, (_, row) in enumerate(selected.sort_values("teeth").iterrows()):
        z, beta = int(row["teeth"]), float(row["beta"])
        ang, q = cosine.flow_over_pitch(z, beta)
        fig.add_trace(go.Scatter(x=np.degrees(np.ravel(ang)), y=np.ravel(q), mode="lines",
                                 name=f"z = {z}", line=dict(color=_color(i), width=2)))
    fig.update_layout(template=_TEMPLATE, height=480,
                      title="Kinematic flow over one angular pitch (Eq 307)",
                      xaxis_title="gear rotation angle [deg]", yaxis_title="Q / (m² b ω) [-]")
    return fig if len(fig.data) else None


def _fig_flow(designs, notes):
    import plotly.graph_objects as go

    from gearmodel.involute import addendum_radius
    from gearmodel.kinematic_flow import flow_over_pitch, mean_flow
    from gearmodel.meshing import dual_flank_pitch_radius

    fig = go.Figure()
    n = 0
    for i, (_, row) in enumerate(designs.iterrows()):
        z, x, ha, hb, ad, ac, rd, rc = _design_args(row)
        try:
            rw = float(dual_flank_pitch_radius(z, x, ad, ac)[0])
            ra = float(addendum_radius(z, x, ha))
            ang, q = flow_over_pitch(ra, rw, ad, ac, z)
            qm = float(mean_flow(ra, rw, ad, ac))
        except Exception as exc:
            notes.append(f"z = {z}: the kinematic flow could not be computed ({exc}).")
            continue
        deg = np.degrees(np.append(ang, 2.0 * np.pi / z))
        q = np.append(q, q[0])
        fig.add_trace(go.Scatter(x=deg, y=q, mode="lines", name=f"z = {z}", legendgroup=str(z),
                                 line=dict(color=_color(i), width=2),
                                 hovertemplate=f"z = {z}<br>%{{x:.2f}} deg<br>Q/(m²bω) %{{y:.4f}}<extra></extra>"))
        fig.add_trace(go.Scatter(x=[deg[0], deg[-1]], y=[qm, qm], mode="lines",
                                 name=f"z = {z}: mean", legendgroup=str(z), showlegend=False,
                                 line=dict(color=_color(i), width=1, dash="dot"), hoverinfo="skip"))
        n += 1
    if not n:
        return None
    fig.update_layout(template=_TEMPLATE, height=480,
                      title="Kinematic flow over one angular pitch (dual flank, Eq 125); dotted: mean (Eq 126)",
                      xaxis_title="gear rotation angle [deg]",
                      yaxis_title="Q / (m² b ω) [-]")
    return fig


def _fig_convergence(conv, teeth, tws, notes):
    import plotly.graph_objects as go

    if conv.empty:
        return None
    if not np.isfinite(conv["hv"].to_numpy(dtype=float)).any():
        notes.append("convergence.csv has no finite hypervolume (column hv).")
        return None
    conv = conv[np.isfinite(conv["generation"].to_numpy(dtype=float))
                & np.isfinite(conv["hv"].to_numpy(dtype=float))]
    island = (conv["island"].to_numpy(dtype=float) if "island" in conv.columns
              else np.full(len(conv), -1.0))
    conv = conv.assign(_island=np.where(np.isfinite(island), island, -1.0))
    fig = go.Figure()
    for label, g, i, j in _groups(conv, teeth, tws):
        pooled = g[g["_island"] < 0].sort_values("generation")
        isl = g[g["_island"] >= 0]
        has_pooled = not pooled.empty
        if has_pooled:
            if pooled["generation"].duplicated().any():      # resumed runs may repeat rows
                pooled = pooled.drop_duplicates("generation", keep="last")
            fig.add_trace(go.Scatter(
                x=pooled["generation"], y=pooled["hv"], mode="lines", name=label,
                legendgroup=label, line=dict(color=_color(i), width=2.5, dash=_DASHES[j % len(_DASHES)]),
                customdata=pooled["front_size"] if "front_size" in pooled.columns else None,
                hovertemplate=(f"{label}, all islands<br>generation %{{x}}<br>HV %{{y:.5f}}"
                               + ("<br>front size %{customdata}" if "front_size" in pooled.columns else "")
                               + "<extra></extra>")))
        ids = sorted(int(k) for k in isl["_island"].unique())
        for n, k in enumerate(ids):
            c = isl[isl["_island"] == k].sort_values("generation").drop_duplicates("generation", keep="last")
            fig.add_trace(go.Scatter(
                x=c["generation"], y=c["hv"], mode="lines",
                name=f"{label}: islands ({len(ids)})", legendgroup=f"{label} islands",
                showlegend=n == 0, visible="legendonly" if has_pooled else True,
                opacity=0.45, line=dict(color=_color(i), width=1, dash=_DASHES[j % len(_DASHES)]),
                hovertemplate=f"{label}, island {k}<br>generation %{{x}}<br>HV %{{y:.5f}}<extra></extra>"))
    if not fig.data:
        return None
    fig.update_layout(template=_TEMPLATE, height=500,
                      title="Hypervolume per generation (thick: all islands pooled; "
                            "click the 'islands' legend entries to show single islands)",
                      xaxis_title="generation",
                      yaxis_title="normalised hypervolume [-] (objectives / reference point)",
                      legend=dict(groupclick="togglegroup"))
    return fig


def _fig_parcoords(pareto, teeth, tws):
    import plotly.graph_objects as go

    front = _teeth_front(pareto)
    if front.empty:
        return None
    front = front.assign(of1_pct=100.0 * front["of1"])
    spec = [("teeth", "z"), ("x", "x [m]"), ("ha", "h_a [m]"), ("hb", "h_b [m]"),
            ("alpha_d_deg", "α_d [deg]"), ("alpha_c_deg", "α_c [deg]"), ("rho_d", "ρ_d [m]"),
            ("rho_c", "ρ_c [m]"), ("of1_pct", "OF1 [%]"), ("of2", "OF2 [-]")]
    if len(tws) > 1 and "tip_width_min" in front.columns:
        spec.insert(1, ("tip_width_min", "TW [m]"))
    spec = [(c, h) for c, h in spec if c in front.columns
            and np.isfinite(front[c].to_numpy(dtype=float)).any()]
    if len(spec) < 2 or spec[0][0] != "teeth":
        return None
    cols = [c for c, _ in spec]
    data = front[np.all(np.isfinite(front[cols].to_numpy(dtype=float)), axis=1)]
    if data.empty:
        return None
    zs = [z for z in teeth if (data["teeth"] == z).any()]
    k = data["teeth"].map({z: n for n, z in enumerate(zs)}).to_numpy(dtype=float)
    m = max(len(zs), 1)
    scale = []
    for n, z in enumerate(zs):   # stepwise colour scale: one palette colour per tooth count
        scale += [[n / m, _color(teeth.index(z))], [(n + 1) / m, _color(teeth.index(z))]]
    if len(zs) == 1:
        scale = [[0.0, scale[0][1]], [1.0, scale[0][1]]]
    dims = []
    for c, h in spec:
        v = data[c].to_numpy(dtype=float)
        d = dict(label=h, values=v)
        if c == "teeth":
            d.update(tickvals=zs, ticktext=[str(z) for z in zs])
            if len(zs) == 1:
                d["range"] = [zs[0] - 1, zs[0] + 1]
        dims.append(d)
    fig = go.Figure(go.Parcoords(
        line=dict(color=k + 0.5, colorscale=scale, cmin=0.0, cmax=float(m), showscale=False),
        dimensions=dims, labelangle=0, labelside="top"))
    fig.update_layout(template=_TEMPLATE, height=520, margin=dict(l=60, r=60, t=110, b=40),
                      title=f"Front designs in parallel coordinates ({len(data)} designs; colour: z = "
                            + ", ".join(f"{z}" for z in zs) + " as in the other figures)")
    return fig


#: short labels of the constraints for the axis of the binding-constraint chart
_SHORT = {
    "eq291": "fillet fits (drive)", "eq292": "fillet fits (coast)", "eq293": "cutter tooth closes",
    "eq294": "cutter space closes", "eq295": "flat cutter tip", "eq296": "involute exists",
    "eq297": "α_d ≥ α_c", "eq68": "dual-flank distance", "eq298": "tip width TW",
    "eq299": "contact ratio CR", "eq300": "no interference", "eq301": "r'_p < r_a",
    "eq302_drive": "fillet meets involute (drive)", "eq302_coast": "fillet meets involute (coast)",
    "bc": "backlash check BC",
}


def _split_active(v):
    if _missing(v):
        return []
    return [t.strip() for t in str(v).split(";") if t.strip() and t.strip().lower() != "nan"]


def active_fractions(pareto, teeth=None, tws=None):
    """Share of each group's front designs on which each constraint is active.

    Parameters
    ----------
    pareto : pandas.DataFrame
        ``pareto.csv`` rows; only ``front == "teeth"`` rows are counted. ``active_constraints``
        holds ``;``-joined constraint names (empty or NaN: none active).
    teeth, tws : list, optional
        Tooth counts (default: those in the frame) and ``tip_width_min`` values (a sweep when
        more than one: one group per (TW, z)).

    Returns
    -------
    (pandas.DataFrame, pandas.DataFrame, pandas.Series)
        Fractions and counts (index: group label, columns: constraint names in the order of
        :mod:`gearmodel.constraints`, then unknown names) and the front size per group.
    """
    from gearmodel.constraints import EXPLICIT, IMPLICIT

    front = _teeth_front(pareto)
    if "active_constraints" not in front.columns:
        raise KeyError("active_constraints")
    if teeth is None:
        teeth = sorted(int(z) for z in front["teeth"].dropna().unique())
    tws = _tip_widths(front) if tws is None else tws
    rows, sizes = {}, {}
    for label, g, _, _ in _groups(front, teeth, tws):
        cnt = {}
        for v in g["active_constraints"]:
            for name in set(_split_active(v)):
                cnt[name] = cnt.get(name, 0) + 1
        rows[label], sizes[label] = cnt, len(g)
    names = {n for c in rows.values() for n in c}
    order = [n for n in EXPLICIT + IMPLICIT if n in names] + sorted(names - set(EXPLICIT + IMPLICIT))
    counts = pd.DataFrame([[rows[g].get(n, 0) for n in order] for g in rows],
                          index=list(rows), columns=order, dtype=int)
    size = pd.Series(sizes, dtype=int)
    frac = counts.div(size.where(size > 0, 1), axis=0) if len(order) else counts.astype(float)
    return frac, counts, size


def _fig_active(pareto, teeth, tws, notes):
    import plotly.graph_objects as go

    from gearmodel.constraints import DESCRIPTIONS

    front = _teeth_front(pareto)
    if front.empty:
        return None
    if "active_constraints" not in front.columns:
        notes.append("pareto.csv has no active_constraints column (written by newer runs).")
        return None
    frac, counts, size = active_fractions(pareto, teeth, tws)
    if frac.empty or frac.shape[1] == 0:
        notes.append("No constraint is active on any front design.")
        return None
    names = list(frac.columns)
    groups = list(frac.index)
    xt = [f"{n}<br>{_SHORT.get(n, '')}" for n in names]
    hover = [[f"{g}: {n}<br>{DESCRIPTIONS.get(n, 'unknown constraint')}<br>"
              f"active on {counts.loc[g, n]} of {size[g]} front designs ({100 * frac.loc[g, n]:.0f} %)"
              for n in names] for g in groups]
    text = [[f"{100 * frac.loc[g, n]:.0f}%<br>{counts.loc[g, n]}/{size[g]}" for n in names]
            for g in groups]
    fig = go.Figure(go.Heatmap(
        z=frac.to_numpy(dtype=float), x=xt, y=[f"{g} (n = {size[g]})" for g in groups],
        zmin=0.0, zmax=1.0, colorscale="Blues", text=text, texttemplate="%{text}",
        customdata=hover, hovertemplate="%{customdata}<extra></extra>",
        colorbar=dict(title="fraction", tickformat=".0%"), xgap=2, ygap=2))
    fig.update_layout(template=_TEMPLATE, height=max(260, 160 + 48 * len(groups)),
                      title="Fraction of the front designs on which each constraint is active "
                            "(hover for the constraint)",
                      xaxis=dict(side="bottom", tickangle=0), yaxis=dict(autorange="reversed"))
    return fig


def mcdm_sweep(F, method="linear", n=21):
    """MCDM picks on the front ``F`` (m, 2) as the OF1 weight ``w`` goes from 0 to 1.

    Returns ``(w, index)``: ``n`` weights and the row of ``F`` that
    :func:`gearopt.mcdm.select` picks with weights ``(w, 1 - w)``.
    """
    from gearopt.mcdm import select

    F = np.atleast_2d(np.asarray(F, dtype=float))
    w = np.linspace(0.0, 1.0, int(n))
    idx = np.array([select(F, method, (wi, 1.0 - wi)).index for wi in w], dtype=int)
    return w, idx


def _campaign_mcdm(campaign, notes):
    from gearopt.mcdm import METHODS

    m = campaign.get("mcdm") if isinstance(campaign.get("mcdm"), dict) else {}
    method = str(m.get("method") or "linear")
    if method not in METHODS:
        notes.append(f"campaign.yaml: unknown mcdm.method {method!r}; the weight sweep uses 'linear'.")
        method = "linear"
    weights = m.get("weights", (0.5, 0.5))
    try:
        weights = tuple(float(v) for v in weights)
        if len(weights) != 2 or min(weights) < 0 or not sum(weights) > 0 or not all(map(math.isfinite, weights)):
            raise ValueError
    except (TypeError, ValueError):
        notes.append(f"campaign.yaml: mcdm.weights {weights!r} are not two weights >= 0; "
                     "the sweep marks (0.5, 0.5).")
        weights = (0.5, 0.5)
    return method, weights


def _fig_mcdm(pareto, teeth, tws, method, weights):
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    from gearopt.mcdm import select

    front = _teeth_front(pareto)
    if front.empty:
        return None
    w0 = weights[0] / (weights[0] + weights[1])
    fig = make_subplots(rows=2, cols=1, shared_xaxes=True, vertical_spacing=0.08,
                        subplot_titles=("picked OF1 [%]", "picked OF2 [-]"))
    star_legend = True
    owner = []          # group label of each trace, for the dropdown
    for label, g, i, j in _groups(front, teeth, tws):
        g = g[np.isfinite(g[["of1", "of2"]].to_numpy(dtype=float)).all(axis=1)]
        if g.empty:
            continue
        owner += [label] * 4
        F = g[["of1", "of2"]].to_numpy(dtype=float)
        w, idx = mcdm_sweep(F, method)
        own = select(F, method, weights).index
        for r, (col, scale, fmt) in enumerate(((0, 100.0, ".4f"), (1, 1.0, ".4f"))):
            fig.add_trace(go.Scatter(
                x=w, y=scale * F[idx, col], mode="lines+markers", name=label, legendgroup=label,
                showlegend=r == 0, line=dict(color=_color(i), width=2, dash=_DASHES[j % len(_DASHES)],
                                             shape="hv"),
                marker=dict(size=5, color=_color(i)),
                customdata=np.stack([idx, 100.0 * F[idx, 0], F[idx, 1]], axis=1),
                hovertemplate=(f"{label}<br>w(OF1) = %{{x:.2f}}<br>pick #%{{customdata[0]}}: "
                               "OF1 %{customdata[1]:.4f} %, OF2 %{customdata[2]:.4f}<extra></extra>")),
                row=r + 1, col=1)
            fig.add_trace(go.Scatter(
                x=[w0], y=[scale * F[own, col]], mode="markers", name="campaign weights",
                legendgroup="campaign", showlegend=star_legend,
                marker=dict(size=13, symbol="star", color="gold", line=dict(color="black", width=1)),
                hovertemplate=(f"{label}, campaign weights {weights}<br>%{{y:{fmt}}}<extra></extra>")),
                row=r + 1, col=1)
            star_legend = False
    if not fig.data:
        return None
    fig.add_vline(x=w0, line=dict(color="gray", dash="dash", width=1))
    shown = list(dict.fromkeys(owner))
    if len(shown) > 1:   # fronts of different z lie far apart: one at a time shows the steps
        buttons = [dict(label="all", method="restyle", args=[{"visible": [True] * len(owner)}])]
        buttons += [dict(label=g, method="restyle", args=[{"visible": [o == g for o in owner]}])
                     for g in shown]
        fig.update_layout(updatemenus=[dict(type="dropdown", buttons=buttons, x=1.0,
                                            xanchor="right", y=1.1, yanchor="top", active=0)])
    fig.update_xaxes(range=[-0.02, 1.02], row=1, col=1)
    fig.update_xaxes(title_text="weight of OF1, w (weights (w, 1 − w))", range=[-0.02, 1.02],
                     row=2, col=1)
    fig.update_yaxes(title_text="OF1 [%]", row=1, col=1)
    fig.update_yaxes(title_text="OF2 [-]", row=2, col=1)
    fig.update_layout(template=_TEMPLATE, height=700,
                      title=f"MCDM pick ('{method}') against the OF1 weight; dashed line and stars: "
                            f"the campaign's weights ({weights[0]:g}, {weights[1]:g})")
    return fig


# --------------------------------------------------------------------------------------
# page


_CSS = """
body { font-family: -apple-system, 'Segoe UI', Roboto, Helvetica, Arial, sans-serif; margin: 1.5em auto;
       max-width: 1250px; color: #222; padding: 0 1em; }
h1 { margin-bottom: 0.2em; } h2 { margin-top: 1.6em; border-bottom: 1px solid #ccc; }
p.meta { color: #555; margin-top: 0; } .note { background: #fff4e0; border-left: 4px solid #f0a030;
       padding: 0.4em 0.8em; margin: 0.6em 0; } .figure { margin: 0.5em 0 1em 0; }
table.summary { border-collapse: collapse; } table.summary td, table.summary th { border: 1px solid #ccc;
       padding: 2px 8px; text-align: right; }
"""


def _esc(s):
    return html.escape(str(s), quote=True)


def _summary_table(ev, selected, teeth):
    if ev.empty or "teeth" not in ev.columns:
        return ""
    rows = []
    stage = ev["stage"].astype(str) if "stage" in ev.columns else pd.Series("", index=ev.index)
    feas = ev["feasible"] if "feasible" in ev.columns else pd.Series(False, index=ev.index)
    sel = set(int(z) for z in selected["teeth"]) if "teeth" in selected.columns else set()
    for z in teeth:
        m = ev["teeth"] == z
        rows.append("<tr>" + "".join(f"<td>{_esc(v)}</td>" for v in (
            z, int((m & (stage == "sobol")).sum()), int((m & (stage == "sobol") & feas).sum()),
            int((m & (stage == "nsga2")).sum()), int((m & feas).sum()),
            "yes" if z in sel else "no")) + "</tr>")
    head = ("<tr><th>z</th><th>Sobol designs</th><th>feasible Sobol</th><th>NSGA-II evaluations</th>"
            "<th>feasible in total</th><th>selected design</th></tr>")
    return f"<table class='summary'>{head}{''.join(rows)}</table>"


def _render(fig, div_id, first):
    import plotly.io as pio

    return pio.to_html(fig, include_plotlyjs=bool(first), full_html=False, div_id=div_id,
                       default_width="100%", default_height=f"{int(fig.layout.height or 500)}px",
                       config={"displaylogo": False, "responsive": True})


_FAMILY_TEXT = {
    "involute-asymmetric": "Asymmetric involute external gear pump designs of identical gears in "
                           "dual-flank contact, optimised for flow non-uniformity (OF1) and pump "
                           "size (OF2), after Section 8.1 of the reference dissertation.",
    "involute-symmetric": "Symmetric involute external gear pump designs of identical gears in "
                          "dual-flank contact, optimised for flow non-uniformity (OF1) and pump "
                          "size (OF2), after Section 8.1 (Table 16) of the reference dissertation.",
    "cosine": "Cosine-rack gear pairs (one variable beta = A/m per tooth count, between the "
              "bounds of Eqs 57 and 49), optimised for flow non-uniformity (OF1, Eq 308) and "
              "pump size (OF2), after Section 8.2 of the reference dissertation.",
}


def _page(run_dir):
    campaign, ev, pareto, selected, conv, notes = _load(run_dir)
    family = str(campaign.get("family") or "involute-asymmetric")
    name = str(campaign.get("name") or run_dir.name)
    teeth = _campaign_teeth(campaign)
    for df in (ev, pareto, selected):
        if "teeth" in df.columns:
            teeth += [int(z) for z in df["teeth"].dropna().unique()]
    teeth = sorted(set(teeth))
    designs = _valid_designs(selected)
    feasible_teeth = set()
    if {"teeth", "feasible"}.issubset(ev.columns):
        feasible_teeth = set(int(z) for z in ev.loc[ev["feasible"], "teeth"].unique())
    chosen = set(int(v) for v in designs["teeth"]) if "teeth" in designs.columns else set()
    missing = [z for z in teeth if z not in chosen]
    missing_msgs = []
    for z in missing:
        why = ("no feasible design was found" if (ev.empty or z not in feasible_teeth)
               else "no design was selected")
        missing_msgs.append(f"z = {z}: {why}.")

    sections = []  # (title, text, figure or None, div id, empty message)
    sections.append((
        "(a) Pareto fronts",
        "Non-dominated designs of each tooth count in the objective plane, flow non-uniformity "
        "OF1 = δ/Q_mean (Eq 303, in %) against pump volume per displacement OF2 (Eq 306), with "
        "the global front over all tooth counts (dashed) and the designs chosen by the MCDM "
        "(stars); compare Figure 202 of the dissertation.",
        _safe(_fig_pareto, notes, pareto, selected, teeth), FIGURE_IDS[0],
        "No Pareto front is available."))
    cloud = _safe(_fig_cloud, notes, ev, pareto, teeth)
    cloud_fig = cloud[0] if cloud else None
    sections.append((
        "(b) Feasible Sobol designs",
        "The feasible designs of the Sobol start sample and the Pareto front of the same tooth "
        "count (choose the tooth count in the menu at the top right); compare Figure 203.",
        cloud_fig, FIGURE_IDS[1], "No feasible Sobol design is available."))
    sections.append((
        "(c) Selected designs",
        "One design per tooth count, chosen on its Pareto front by the MCDM method named in the "
        "table. Lengths are in module units (multiply by the module), pressure angles in "
        "degrees, OF1 in %. CR is the profile contact ratio (Eq 19), BC the backlash check "
        "(Eq 25); 'active constraints' are those at their bound.",
        _safe(_fig_selected, notes, designs), FIGURE_IDS[2], "No selected design is available."))
    if campaign.get("family") == "cosine" and "beta" in selected.columns:
        sections.append((
            "(d) Gear pairs",
            "Each selected cosine-rack gear (Eqs 42-47) meshing with its identical mate; the "
            "tooth count and beta = A/m are given above each pair; lengths in module units.",
            _safe(_fig_pairs_cosine, notes, designs, notes), FIGURE_IDS[3],
            "No selected design to draw."))
        sections.append((
            "(e) Kinematic flow",
            "Instantaneous kinematic flow of each selected pair over one angular pitch, "
            "Q/(m² b ω) = r_a² − r_p² − u² (Eq 307) with u the distance from the pitch point "
            "to the nearest contact point on the meshing curve.",
            _safe(_fig_flow_cosine, notes, designs, notes), FIGURE_IDS[4],
            "No selected design to evaluate."))
    else:
        sections.append((
            "(d) Gear pairs",
            "Each selected gear meshing with its identical mate at the dual-flank (zero-backlash) "
            "centre distance a = 2 r'_p (Eqs 68-70), drawn from the generated profile: rack-cut "
            "root fillets, involutes from the undercut radius r_uc to the tip; compare Figure 201. "
            "Blue: gear 1 (driving), orange: gear 2; dashed: the dual-flank pitch circles; lengths "
            "in module units. Zoom in on the mesh to see the contact on both flanks.",
            _safe(_fig_pairs, notes, designs, notes), FIGURE_IDS[3], "No selected design to draw."))
        sections.append((
            "(e) Kinematic flow",
            "Instantaneous kinematic flow of each selected pair over one angular pitch, "
            "Q/(m² b ω) = r_a² − r'_p² − u² (Eq 125), with the contact point u alternating between "
            "the coast and the drive flank in dual-flank operation; compare Figure 75.",
            _safe(_fig_flow, notes, designs, notes), FIGURE_IDS[4], "No selected design to evaluate."))

    tws = _tip_widths(pareto, selected)
    sweep_note = (" In this tip-width sweep each (TW, z) problem has its own curve." if len(tws) > 1 else "")
    sections.append((
        "(f) Convergence",
        "Hypervolume of the feasible non-dominated set per NSGA-II generation, with the "
        "objectives divided by each problem's reference point so that all tooth counts share "
        "one axis. Thick lines: all islands of a problem pooled; the single islands are thin "
        "and hidden (click their legend entries)." + sweep_note,
        _safe(_fig_convergence, notes, conv, teeth, tws, notes), FIGURE_IDS[5],
        "No convergence history is available (convergence.csv)."))
    sections.append((
        "(g) Front designs in parallel coordinates",
        "Every design on the per-tooth-count Pareto fronts as one line through its tooth count, "
        "design variables (module units, degrees) and objectives, coloured by tooth count; drag "
        "along an axis to filter.",
        _safe(_fig_parcoords, notes, pareto, teeth, tws), FIGURE_IDS[6],
        "No Pareto front is available."))
    sections.append((
        "(h) Binding constraints on the front",
        "For each tooth count, the share of its front designs on which each constraint is at "
        "its bound (Section 8.1.3 observes that the optima sit on the contact-ratio bound "
        "Eq 299 and the tip-width bound Eq 298). Hover over a cell for the constraint.",
        _safe(_fig_active, notes, pareto, teeth, tws, notes), FIGURE_IDS[7],
        "No binding-constraint information is available."))
    method, weights = _campaign_mcdm(campaign, notes)
    sections.append((
        "(i) MCDM pick against the weights",
        f"The design the MCDM method '{method}' picks on each tooth count's front as the weight "
        "of OF1 goes from 0 to 1 in 21 steps (weights (w, 1 − w); w = 1 picks the OF1 minimum, "
        "w = 0 the OF2 minimum); the stars mark the pick with the campaign's weights. Choose "
        "one tooth count in the menu to zoom in on its front.",
        _safe(_fig_mcdm, notes, pareto, teeth, tws, method, weights), FIGURE_IDS[8],
        "No Pareto front is available."))

    parts = []
    first = True
    for title, text, fig, div_id, empty in sections:
        parts.append(f"<h2>{_esc(title)}</h2>\n<p>{_esc(text)}</p>")
        if title.startswith("(b)") or title.startswith("(c)") or title.startswith("(d)"):
            parts.extend(f"<p class='note'>{_esc(m)}</p>" for m in missing_msgs)
        if fig is None:
            parts.append(f"<p class='note'>{_esc(empty)}</p>")
            continue
        parts.append(f"<div class='figure'>{_render(fig, div_id, first)}</div>")
        first = False

    stamp = _dt.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    summary = _summary_table(ev, selected, teeth)
    note_html = "".join(f"<p class='note'>{_esc(n)}</p>" for n in notes)
    desc = campaign.get("description")
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>GearOpt report: {_esc(name)}</title>
<style>{_CSS}</style>
</head>
<body>
<h1>GearOpt report: {_esc(name)}</h1>
<p class="meta">Campaign <b>{_esc(name)}</b>, run folder <code>{_esc(run_dir.name)}</code>, report written {_esc(stamp)}.
Tooth counts: {_esc(", ".join(str(z) for z in teeth) or "none")}.</p>
{f"<p>{_esc(desc)}</p>" if desc else ""}
<p>{_esc(_FAMILY_TEXT.get(family, _FAMILY_TEXT["involute-asymmetric"]))}</p>
{summary}
{note_html}
{''.join(parts)}
</body>
</html>
"""


def _safe(fn, notes, *args):
    try:
        return fn(*args)
    except Exception as exc:  # one broken section must not lose the rest of the report
        notes.append(f"A section could not be built ({fn.__name__.lstrip('_')}: "
                     f"{type(exc).__name__}: {exc}).")
        return None


def build_report(run_dir):
    """Write ``run_dir/report.html`` and return its path.

    Parameters
    ----------
    run_dir : str or os.PathLike
        A campaign run folder (``campaign.yaml``, ``evaluations.parquet``, ``pareto.csv``,
        ``selected.csv``; missing files are reported in the page).

    Returns
    -------
    pathlib.Path
        The report, one self-contained HTML page with plotly.js inline (opens offline). It is
        written to a temporary file in ``run_dir`` and moved into place with ``os.replace``,
        so readers never see a partial report.
    """
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise FileNotFoundError(f"run folder {run_dir} does not exist")
    text = _page(run_dir)
    target = run_dir / REPORT_NAME
    fd, tmp = tempfile.mkstemp(prefix=f".{REPORT_NAME}.", suffix=".tmp", dir=run_dir)
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)      # mkstemp creates 0600; a report is for reading
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return target
