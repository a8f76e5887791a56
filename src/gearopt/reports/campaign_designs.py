"""Figures of the campaign report about the selected designs: meshing drawings and kinematic
flow, drawn from the run's ``curves.parquet`` (:mod:`gearopt.services.curves`)."""

from __future__ import annotations

import math

import numpy as np

from gearopt.reports.html import TEMPLATE, color


def _circle(r, cx=0.0, n=181):
    t = np.linspace(0.0, 2.0 * np.pi, n)
    return cx + r * np.cos(t), r * np.sin(t)


def _by_design(curves, notes):
    """``[(teeth, {curve: (x, y)}, info row)]`` per design in tooth order; errors become notes."""
    out = []
    if curves is None or curves.empty:
        return out
    for z, df in curves.groupby("teeth", sort=True):
        err = df[df["curve"] == "error"]
        if len(err):
            notes.append(f"z = {int(z)}: the curves could not be built ({err['error'].iloc[0]}).")
            continue
        parts = {name: (g["x"].to_numpy(), g["y"].to_numpy()) for name, g in df.groupby("curve")}
        out.append((int(z), parts, df.iloc[0]))
    return out


def fig_pairs(curves, notes):
    """Selected involute pairs meshing at the dual-flank centre distance (module units)."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    drawn = [d for d in _by_design(curves, notes) if {"gear1", "gear2"} <= set(d[1])]
    if not drawn:
        return None
    ncol = min(2, len(drawn))
    nrow = int(math.ceil(len(drawn) / ncol))
    titles = [f"z = {z}, a/m = {info['center_distance']:.4f}"
              + ("" if bool(info["dual_flank_exists"]) else " (no dual-flank distance)")
              for z, _, info in drawn]
    fig = make_subplots(rows=nrow, cols=ncol, subplot_titles=titles,
                        horizontal_spacing=0.04, vertical_spacing=0.08 / max(nrow, 1))
    for k, (z, parts, info) in enumerate(drawn):
        r, c = divmod(k, ncol)
        rw, ra = float(info["pitch_radius"]), float(info["outer_radius"])
        for key, col in (("gear1", "#4c78a8"), ("gear2", "#f58518")):
            x, y = parts[key]
            fig.add_trace(go.Scatter(x=x, y=y, mode="lines", fill="toself", fillcolor=col,
                                     opacity=0.75, line=dict(color="black", width=0.8),
                                     showlegend=False, hoverinfo="skip"), row=r + 1, col=c + 1)
        for cx in (0.0, 2.0 * rw):
            px, py = _circle(rw, cx)
            fig.add_trace(go.Scatter(x=px, y=py, mode="lines", showlegend=False,
                                     line=dict(color="gray", width=0.8, dash="dash"),
                                     hoverinfo="skip"), row=r + 1, col=c + 1)
            fig.add_trace(go.Scatter(x=[cx], y=[0.0], mode="markers", showlegend=False,
                                     marker=dict(symbol="cross-thin", size=8, color="black",
                                                 line=dict(width=1)),
                                     hoverinfo="skip"), row=r + 1, col=c + 1)
        idx = "" if k == 0 else str(k + 1)
        fig.update_xaxes(range=[-ra * 1.05, 2 * rw + ra * 1.05], showgrid=False, zeroline=False,
                         title_text="x [module]", row=r + 1, col=c + 1)
        fig.update_yaxes(scaleanchor=f"x{idx}", scaleratio=1.0, showgrid=False, zeroline=False,
                         title_text="y [module]" if c == 0 else None, row=r + 1, col=c + 1)
    fig.update_layout(template=TEMPLATE, height=120 + 400 * nrow,
                      title="Selected gear pairs at the dual-flank centre distance (module units)",
                      showlegend=False)
    return fig


def fig_pairs_cosine(curves, notes):
    """Selected cosine-rack pairs meshing at the centre distance 2 r_p = N (module units)."""
    import plotly.graph_objects as go

    fig = go.Figure()
    x0 = 0.0
    for z, parts, info in _by_design(curves, notes):
        if not {"gear1", "gear2"} <= set(parts):
            continue
        beta = float(info["outer_radius"]) - z / 2.0
        for key, col in (("gear1", "#4c78a8"), ("gear2", "#f58518")):
            x, y = parts[key]
            fig.add_trace(go.Scatter(x=x + x0, y=y, mode="lines", fill="toself", fillcolor=col,
                                     opacity=0.75, showlegend=False,
                                     line=dict(color="black", width=0.8), hoverinfo="skip"))
        fig.add_annotation(x=x0 + z / 2, y=z / 2 + beta + 1.0, showarrow=False,
                           text=f"z = {z}, β = {beta:.4f}")
        x0 += 2 * z + 4 * beta + 2
    if not len(fig.data):
        return None
    fig.update_layout(template=TEMPLATE, height=520, showlegend=False,
                      title="Selected cosine-rack gear pairs at a = 2 r_p (module units)")
    fig.update_yaxes(scaleanchor="x", scaleratio=1.0, showgrid=False, zeroline=False)
    fig.update_xaxes(showgrid=False, zeroline=False)
    return fig


def fig_flow(curves, notes, title="Kinematic flow over one angular pitch (dual flank, Eq 125); "
                                  "dotted: mean (Eq 126)"):
    """The kinematic flow of each selected design over one pitch, with its mean."""
    import plotly.graph_objects as go

    fig = go.Figure()
    for i, (z, parts, info) in enumerate(_by_design(curves, notes)):
        if "flow" not in parts:
            continue
        ang, q = parts["flow"]
        deg = np.degrees(np.append(ang, 2.0 * np.pi / z))
        q = np.append(q, q[0])
        qm = float(info["mean_flow"])
        fig.add_trace(go.Scatter(x=deg, y=q, mode="lines", name=f"z = {z}", legendgroup=str(z),
                                 line=dict(color=color(i), width=2),
                                 hovertemplate=f"z = {z}<br>%{{x:.2f}} deg<br>Q/(m²bω) %{{y:.4f}}<extra></extra>"))
        fig.add_trace(go.Scatter(x=[deg[0], deg[-1]], y=[qm, qm], mode="lines",
                                 name=f"z = {z}: mean", legendgroup=str(z), showlegend=False,
                                 line=dict(color=color(i), width=1, dash="dot"), hoverinfo="skip"))
    if not len(fig.data):
        return None
    fig.update_layout(template=TEMPLATE, height=480, title=title,
                      xaxis_title="gear rotation angle [deg]",
                      yaxis_title="Q / (m² b ω) [-]")
    return fig


def fig_flow_cosine(curves, notes):
    """Kinematic flow of the selected cosine pairs over one pitch (Eq 307)."""
    return fig_flow(curves, notes, title="Kinematic flow over one angular pitch (Eq 307); "
                                         "dotted: mean")
