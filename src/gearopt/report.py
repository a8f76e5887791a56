"""Self-contained HTML report of a campaign run folder (plotly, opens offline).

:func:`build_report` reads the files the campaign runner leaves in a run folder and writes
``report.html`` beside them, atomically:

* ``campaign.yaml``: the resolved campaign (``name``, ``teeth``, ...);
* ``evaluations.parquet``: every evaluated design (``teeth``, ``stage``, ``generation``, the
  design variables with angles in degrees, ``of1`` as a fraction, ``of2``, ``cv``, ``feasible``);
* ``pareto.csv``: the per-tooth-count fronts (``front == "teeth"``) and the global front
  (``front == "global"``);
* ``selected.csv``: one selected design per tooth count.

Sections: (a) Pareto fronts OF2 vs OF1 per tooth count and the global front (Figure 202 of
the dissertation), (b) the feasible Sobol designs with the front, per tooth count (Figure 203),
(c) the selected designs, (d) each selected pair meshing at its dual-flank centre distance
(Figure 201), (e) its kinematic flow over one pitch (Eq 125, Figure 75). Lengths are in module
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

__all__ = ["build_report", "REPORT_NAME", "FIGURE_IDS"]

REPORT_NAME = "report.html"
#: div ids of the figures, in page order
FIGURE_IDS = ("fig-pareto", "fig-cloud", "fig-selected", "fig-pairs", "fig-flow")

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
    num = ("teeth", "generation", "of1", "of2", "cv", "contact_ratio", "tip_width",
           "backlash_check") + _DESIGN_COLS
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
    return campaign, ev, pareto, selected, notes


def _valid_designs(selected):
    """Selected rows with a complete, finite design (others count as 'no design')."""
    cols = [c for c in ("teeth",) + _DESIGN_COLS if c in selected.columns]
    if len(cols) < 1 + len(_DESIGN_COLS) or selected.empty:
        return selected.iloc[0:0]
    ok = np.all(np.isfinite(selected[cols].to_numpy(dtype=float)), axis=1)
    return selected[ok].sort_values("teeth")


def _color(i):
    return _PALETTE[i % len(_PALETTE)]


# --------------------------------------------------------------------------------------
# figures


def _fig_pareto(pareto, selected, teeth):
    import plotly.graph_objects as go

    fig = go.Figure()
    have = {"teeth", "of1", "of2"}.issubset(pareto.columns)
    front = pareto[pareto["front"].astype(str) == "teeth"] if have and "front" in pareto else pareto.iloc[0:0]
    for i, z in enumerate(teeth):
        f = front[front["teeth"] == z].sort_values("of1")
        if f.empty:
            continue
        fig.add_trace(go.Scatter(x=100.0 * f["of1"], y=f["of2"], mode="lines+markers",
                                 name=f"z = {z}", line=dict(color=_color(i), width=1.5),
                                 marker=dict(size=5, color=_color(i)),
                                 hovertemplate=f"z = {z}<br>OF1 %{{x:.4f}} %<br>OF2 %{{y:.4f}}<extra></extra>"))
    glob = pareto[pareto["front"].astype(str) == "global"].sort_values("of1") if have and "front" in pareto else pareto.iloc[0:0]
    if not glob.empty:
        fig.add_trace(go.Scatter(
            x=100.0 * glob["of1"], y=glob["of2"], mode="lines+markers", name="global front",
            line=dict(color="black", width=2.5, dash="dot"), marker=dict(size=7, color="black", symbol="diamond-open"),
            text=[f"z = {int(z)}" for z in glob["teeth"]] if "teeth" in glob else None,
            hovertemplate="global, %{text}<br>OF1 %{x:.4f} %<br>OF2 %{y:.4f}<extra></extra>"))
    if not selected.empty and {"of1", "of2"}.issubset(selected.columns):
        fig.add_trace(go.Scatter(
            x=100.0 * selected["of1"], y=selected["of2"], mode="markers", name="selected (MCDM)",
            marker=dict(size=13, symbol="star", color="gold", line=dict(color="black", width=1)),
            text=[f"z = {int(z)}" for z in selected["teeth"]],
            hovertemplate="selected, %{text}<br>OF1 %{x:.4f} %<br>OF2 %{y:.4f}<extra></extra>"))
    if not fig.data:
        return None
    fig.update_layout(template=_TEMPLATE, height=560,
                      title="Pareto fronts per tooth count and global front",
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
        ("of1", "OF1 [%]", lambda v: _fmt(100.0 * float(v), 4) if _finite(v) else "–"),
        ("of2", "OF2 [-]", lambda v: _fmt(v, 4)),
        ("contact_ratio", "CR [-]", lambda v: _fmt(v, 4)),
        ("tip_width", "tip width [m]", lambda v: _fmt(v, 4)),
        ("backlash_check", "BC [-]", lambda v: _fmt(v, 4)),
        ("active_constraints", "active constraints", lambda v: "" if _missing(v) else str(v).replace(";", "; ")),
        ("mcdm_method", "MCDM", lambda v: "" if _missing(v) else str(v)),
        ("extreme", "extreme", lambda v: "" if _missing(v) else ("yes" if bool(v) else "no")),
    ]
    cols = [s for s in spec if s[0] in selected.columns]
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


def _page(run_dir):
    campaign, ev, pareto, selected, notes = _load(run_dir)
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
<p>Asymmetric involute external gear pump designs of identical gears in dual-flank contact,
optimised for flow non-uniformity (OF1) and pump size (OF2), after Section 8.1 of the reference
dissertation.</p>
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
