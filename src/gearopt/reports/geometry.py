"""The ``geometry.html`` page of ``gearopt geometry``: chambers at three mesh phases, openings, flow."""

from __future__ import annotations

import numpy as np


def chamber_snapshots(geometry, phases=(-0.5, 0.0, 0.5)):
    """Gear outlines and the pair-0 chambers DC1/DC2 at pair phases given in pitches
    (Figures 47, 55), as plain coordinate arrays for plotting."""
    import shapely

    pitch = 2.0 * np.pi / geometry.teeth
    psi = np.asarray(phases, dtype=float) * pitch * 0.5
    X1, X2 = geometry.gear1(psi), geometry.gear2(psi)
    e = geometry.evaluate_pair(psi)
    out = []
    for i, ph in enumerate(psi):
        chambers = []
        for key in ("dc1", "dc2"):
            poly = e[key][i]
            if poly is not None and not poly.is_empty and hasattr(poly, "exterior"):
                chambers.append((key.upper(), shapely.get_coordinates(poly.exterior)))
        out.append((float(ph), X1[i], X2[i], chambers))
    return out


def geometry_page(pair, result, flow, summary, snapshots=()):
    import plotly.graph_objects as go
    import plotly.io as pio
    from plotly.subplots import make_subplots

    deg = np.degrees(result.phi)
    fig = make_subplots(rows=4, cols=1, shared_xaxes=True, vertical_spacing=0.05,
                        subplot_titles=("Chamber areas A_1, A_2 of one tooth space (Figure 56)",
                                        "Segment lengths of pair 0, Figure 57 notation (Figure 58)",
                                        "Inlet and outlet variable areas (Section 3.2.3)",
                                        "Outlet kinematic flow: numerical, with the analytical "
                                        "and numerical means (Figure 67)"))
    fig.add_trace(go.Scatter(x=deg, y=result.area1[:, 0], name="A_1"), row=1, col=1)
    fig.add_trace(go.Scatter(x=deg, y=result.area2[:, 0], name="A_2"), row=1, col=1)
    for attr, name in (("hv1", "hvd"), ("hv2", "hvs"), ("lv1", "lvd"), ("lv2", "lvs"),
                       ("fg", "fg"), ("cl", "cl")):
        val = getattr(result, attr)
        if val is not None:
            fig.add_trace(go.Scatter(x=deg, y=val[:, 0], name=name), row=2, col=1)
    fig.add_trace(go.Scatter(x=deg, y=result.var_in, name="V_var,in"), row=3, col=1)
    fig.add_trace(go.Scatter(x=deg, y=result.var_out, name="V_var,out"), row=3, col=1)
    fig.add_trace(go.Scatter(x=deg, y=flow.q_out, name="Q_out / (m² b ω), numerical"), row=4, col=1)
    scale = 2.0 * np.pi * pair.module ** 2 * pair.width * 1e6
    for key, dash in (("mean_flow_analytical", "dash"), ("mean_flow_numerical", "dot")):
        q = summary[key] / scale
        fig.add_trace(go.Scatter(x=[deg[0], deg[-1]], y=[q, q], mode="lines",
                                 name=key.replace("_", " "), line=dict(dash=dash)), row=4, col=1)
    fig.update_layout(height=1300, template="plotly_white",
                      title=f"{pair.name or 'design'}: {summary['contact_mode']}, "
                            f"{summary['steps']} steps")
    fig.update_xaxes(title_text="gear 1 rotation [deg]", row=4, col=1)
    body = pio.to_html(fig, include_plotlyjs=True, full_html=False)
    if snapshots:
        snap = make_subplots(rows=1, cols=len(snapshots),
                             subplot_titles=[f"pair phase {np.degrees(ph):.2f} deg"
                                             for ph, *_ in snapshots])
        colors = {"DC1": "#4c78a8", "DC2": "#f58518"}
        for j, (ph, x1, x2, chambers) in enumerate(snapshots):
            for x in (x1, x2):
                snap.add_trace(go.Scatter(x=x[:, 0], y=x[:, 1], mode="lines", showlegend=False,
                                          line=dict(color="black", width=0.8),
                                          hoverinfo="skip"), row=1, col=j + 1)
            for name, c in chambers:
                snap.add_trace(go.Scatter(x=c[:, 0], y=c[:, 1], mode="lines", fill="toself",
                                          name=name, showlegend=j == 0,
                                          line=dict(color=colors[name], width=1)),
                               row=1, col=j + 1)
            a = result.geometry.center_distance
            snap.update_xaxes(range=[0.25 * a, 0.75 * a], row=1, col=j + 1)
            snap.update_yaxes(range=[-0.3 * a, 0.3 * a], scaleanchor=f"x{'' if j == 0 else j + 1}",
                              row=1, col=j + 1)
        snap.update_layout(height=520, template="plotly_white",
                           title="Deformed chambers of one tooth-space pair in the mesh "
                                 "(Figures 47, 55; module units)")
        body += pio.to_html(snap, include_plotlyjs=False, full_html=False)
    rows = "".join(f"<tr><td>{k}</td><td>{v:.6g}</td></tr>" if isinstance(v, float)
                   else f"<tr><td>{k}</td><td>{v}</td></tr>" for k, v in summary.items())
    return (f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>GearOpt geometry</title>"
            f"</head><body><h1>Displacement-chamber geometry</h1><table>{rows}</table>{body}"
            f"</body></html>")
