"""The HTML report of ``gearopt ripple`` (Chapter 7): Figures 186/196 (S1, S2, their sum and
the simulation), 191 (the kinematic source under its load), 195 (single-DC pressurization),
197-198 (S2 of the four configurations) and 199 (numerical impedance), from the files the
command writes; nothing is recomputed here."""

from __future__ import annotations

import json

import numpy as np

from gearopt.reports.html import CSS, TEMPLATE, answer_card, appendix, color, esc, render, scroll


def _fmt(v):
    if isinstance(v, float):
        return f"{v:.4g}"
    return esc(v)


def _rows(summary):
    keys = (("s1_source", "S1 source"), ("s2_form", "S2 form"),
            ("phase_delay_deg", "phase delay of Eq 288 [deg]"),
            ("phase_delay_geometry_deg", "phase delay from the meshing geometry [deg]"),
            ("r1_pa_s_m3", "effective R1 [Pa s/m^3]"), ("tau1_s", "tau1 [s]"),
            ("tau2_s", "tau2 [s]"), ("s1_p2p_lpm", "S1 delivered p2p [L/min]"),
            ("s2_p2p_lpm", "S2 p2p [L/min]"), ("s2_mean_lpm", "S2 mean [L/min]"),
            ("eq270_mean_lpm", "Eq 270 mean [L/min]"), ("total_p2p_lpm", "S1 + S2 p2p [L/min]"),
            ("total_rms_lpm", "S1 + S2 RMS [L/min]"), ("model_seconds", "model time [s]"))
    out = [f"<tr><th>{esc(lab)}</th><td>{_fmt(summary[k])}</td></tr>"
           for k, lab in keys if k in summary]
    pre = summary.get("prepressure_bar")
    if pre:
        out.append("<tr><th>pre-pressure at the onset, gear 1 / gear 2 [bar] ("
                   f"{esc(summary.get('prepressure_model', ''))})</th><td>"
                   f"{pre[0]:.4g} / {pre[1]:.4g}</td></tr>")
    val = summary.get("validation") or {}
    for k, lab in (("superposition_rms_error",
                    "superposition RMS error (of the simulated ripple RMS)"),
                   ("decomposition_rms_error", "simulated S1 + model S2 RMS error"),
                   ("simulated_p2p_lpm", "simulated p2p [L/min]"),
                   ("simulated_rms_lpm", "simulated RMS [L/min]"),
                   ("r1_fitted_pa_s_m3", "R1 fitted to the simulated S2 [Pa s/m^3]")):
        if k in val:
            out.append(f"<tr><th>{esc(lab)}</th><td>{_fmt(val[k])}</td></tr>")
    for k, v in (val.get("superposition_rms_error_by_s2") or {}).items():
        out.append(f"<tr><th>{esc('superposition RMS error, S2 ' + k)}</th><td>{_fmt(v)}</td></tr>")
    return "".join(out)


def build_ripple_report(frame, harmonics, summary, study_series=None):
    """The page (one string).

    Parameters
    ----------
    frame : pandas.DataFrame
        ``series.parquet`` (one revolution: ``phi_deg`` and ``*_lpm`` columns).
    harmonics : pandas.DataFrame
        ``harmonics.csv``.
    summary : dict
        ``summary.json``.
    study_series : dict, optional
        Per configuration ``{"s2_vt": array, "s2_rt": array}`` [m^3/s] of the impedance study.
    """
    z = int(summary.get("teeth", 1))
    deg = frame["phi_deg"].to_numpy()
    window = deg < 2.0 * 360.0 / z                      # two pitches
    figs = [("Superposition", _superposition_figure(frame, window)),
            ("Kinematic source", _source_figure(frame, window, summary))]
    if "s2_linear_lpm" in frame.columns:
        figs.append(("Pressurization", _pressurization_figure(frame, window)))
    curves = summary.get("figure195")
    if curves:
        figs.append(("Single DC", _single_dc_figure(curves)))
    figs.append(("Harmonics", _harmonics_figure(harmonics)))
    imp = summary.get("impedance")
    if imp and study_series:
        figs.append(("C1-C4", _configurations_figure(study_series, deg, window)))
        figs.append(("Impedance", _impedance_figure(imp)))
    return _page(figs, harmonics, summary)


def _line(fig, frame, window, col, name, dash=None, width=2, i=0):
    """The ripple (mean removed) of column ``col`` over the ``window`` (two pitches), if the
    frame has it."""
    import plotly.graph_objects as go

    if col not in frame.columns:
        return
    deg = frame["phi_deg"].to_numpy()
    y = frame[col].to_numpy()
    fig.add_trace(go.Scatter(x=deg[window], y=(y - y.mean())[window], name=name,
                             mode="lines", line={"dash": dash, "width": width,
                                                 "color": color(i)}))


def _superposition_figure(frame, window):
    """S1 + S2 against the simulation (Figures 186, 196)."""
    import plotly.graph_objects as go

    fig = go.Figure()
    simulated = "simulated_lpm" in frame.columns
    _line(fig, frame, window, "simulated_lpm", "full simulation", width=3, i=3)
    _line(fig, frame, window, "total_lpm", "S1 + S2 (model)", i=0)
    _line(fig, frame, window, "s1_lpm", "S1 kinematic, delivered", "dash", i=2)
    _line(fig, frame, window, "s2_lpm", "S2 pressurization", "dash", i=1)
    _line(fig, frame, window, "simulated_s1_lpm", "S1 simulated (dp = 0)", "dot", i=4)
    _line(fig, frame, window, "simulated_s2_lpm", "S2 simulated (full - S1)", "dot", i=5)
    fig.update_layout(title=("Delivered flow ripple: S1 + S2 against the simulation "
                             if simulated else "Delivered flow ripple: S1 + S2 (model) ")
                            + "(Figures 186, 196), means removed",
                      xaxis_title="shaft angle of gear 1 [deg]",
                      yaxis_title="flow ripple [L/min]", template=TEMPLATE, height=480)
    return fig


def _source_figure(frame, window, summary):
    """The kinematic source and what its load delivers (Figure 191, Eq 279)."""
    import plotly.graph_objects as go

    fig = go.Figure()
    _line(fig, frame, window, "s1_source_lpm", "kinematic source (no load)", "dash", i=0)
    _line(fig, frame, window, "s1_lpm", f"delivered through the {summary.get('circuit')} load",
          i=1)
    fig.update_layout(title="The kinematic source and its load (Figure 191, Eq 279)",
                      xaxis_title="shaft angle of gear 1 [deg]",
                      yaxis_title="flow ripple [L/min]", template=TEMPLATE, height=420)
    return fig


def _pressurization_figure(frame, window):
    """The pressurization ripple S2 of both gears by each model (Eqs 287-288)."""
    import plotly.graph_objects as go

    fig = go.Figure()
    _line(fig, frame, window, "s2_orifice_lpm", "orifice pressurization through the opening",
          i=1)
    _line(fig, frame, window, "s2_linear_lpm",
          "linear single DC (Eqs 282-285, R1 from the opening)", "dash", i=0)
    _line(fig, frame, window, "s2_fitted_lpm", "linear single DC, R1 fitted", "dot", i=2)
    _line(fig, frame, window, "simulated_s2_lpm", "simulated S2", width=3, i=3)
    fig.update_layout(title="Pressurization ripple S2 of both gears (Eqs 287-288)",
                      xaxis_title="shaft angle of gear 1 [deg]",
                      yaxis_title="flow ripple [L/min]", template=TEMPLATE, height=420)
    return fig


def _single_dc_figure(curves):
    """The single-DC pressurization curves of Figure 195a and of this pump (Eqs 282-285)."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    fig = make_subplots(rows=1, cols=2, subplot_titles=(
        "Q2 R2 / dp, C = 0.1 (Figure 195a)", "this pump's single DC"))
    t = np.asarray(curves["t"])
    for i, (lab, q) in enumerate(curves["q2"].items()):
        fig.add_trace(go.Scatter(x=t, y=q, name=f"R = {lab}", mode="lines",
                                 line={"color": color(i)}), row=1, col=1)
    own = curves.get("own")
    if own:
        fig.add_trace(go.Scatter(x=own["t"], y=own["p1"], name="p1*", mode="lines",
                                 line={"color": color(5)}), row=1, col=2)
        fig.add_trace(go.Scatter(x=own["t"], y=own["p2"], name="p2*", mode="lines",
                                 line={"color": color(6)}), row=1, col=2)
    fig.update_xaxes(title_text="t / (R1 C1)")
    fig.update_layout(title="Single-DC pressurization (Eqs 282-285)", template=TEMPLATE,
                      height=420)
    return fig


def _harmonics_figure(harmonics):
    """The harmonic amplitudes of S1, S2, their sum and the simulation."""
    import plotly.graph_objects as go

    fig = go.Figure()
    orders = harmonics["order_per_rev"].to_numpy()
    for i, (col, lab) in enumerate((("s1_amp_lpm", "S1"), ("s2_amp_lpm", "S2"),
                                    ("total_amp_lpm", "S1 + S2"),
                                    ("simulated_amp_lpm", "simulated"))):
        if col in harmonics.columns:
            fig.add_trace(go.Bar(x=orders, y=harmonics[col], name=lab,
                                 marker_color=color(i)))
    fig.update_layout(title="Harmonic amplitudes (orders per revolution)", barmode="group",
                      xaxis_title="order per revolution", yaxis_title="amplitude [L/min]",
                      template=TEMPLATE, height=420)
    return fig


def _configurations_figure(study_series, deg, window):
    """S2 of the configurations C1-C4 of the impedance study, VT over RT (Section 7.3.2)."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    fig = make_subplots(rows=2, cols=1, shared_xaxes=True,
                        subplot_titles=("VT (Figure 197)", "RT (Figure 198)"))
    for i, (lab, d) in enumerate(study_series.items()):
        for r, key in ((1, "s2_vt"), (2, "s2_rt")):
            if key in d:
                y = np.asarray(d[key]) * 6e4
                fig.add_trace(go.Scatter(x=deg[window], y=(y - y.mean())[window],
                                         name=f"{lab} {key[-2:].upper()}", mode="lines",
                                         line={"color": color(i)}, showlegend=(r == 1)),
                              row=r, col=1)
    fig.update_yaxes(title_text="S2 [L/min]")
    fig.update_xaxes(title_text="shaft angle of gear 1 [deg]", row=2, col=1)
    fig.update_layout(title="Pressurization ripple of C1-C4 (Section 7.3.2)",
                      template=TEMPLATE, height=640)
    return fig


def _impedance_figure(imp):
    """The numerical impedance of S2 of each configuration (Figure 199, Eq 290)."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    fig = make_subplots(rows=1, cols=2, subplot_titles=("|Z|", "arg Z [deg]"))
    ords = imp["orders_per_rev"]
    for i, (lab, rec) in enumerate(imp["configurations"].items()):
        if "impedance_mag" not in rec:
            continue
        fig.add_trace(go.Scatter(x=ords, y=rec["impedance_mag"], name=lab, mode="lines+markers",
                                 line={"color": color(i)}), row=1, col=1)
        fig.add_trace(go.Scatter(x=ords, y=rec["impedance_phase_deg"], name=lab,
                                 mode="lines+markers", line={"color": color(i)},
                                 showlegend=False), row=1, col=2)
    if imp.get("s1_impedance_mag"):
        fig.add_trace(go.Scatter(x=ords, y=imp["s1_impedance_mag"], name="S1",
                                 mode="lines", line={"dash": "dash", "color": "#000"}),
                      row=1, col=1)
        fig.add_trace(go.Scatter(x=ords, y=imp["s1_impedance_phase_deg"], name="S1",
                                 mode="lines", line={"dash": "dash", "color": "#000"},
                                 showlegend=False), row=1, col=2)
    fig.update_xaxes(title_text="order per revolution")
    fig.update_layout(title="Numerical impedance Z = Q_VT / Q_RT of S2 (Figure 199, Eq 290)",
                      template=TEMPLATE, height=440)
    return fig


#: harmonic amplitudes below this share of the largest one are round-off: shown as 0
NOISE_FLOOR = 1e-9


def clean_harmonics(harmonics):
    """``harmonics.csv`` for the page: the amplitude columns below :data:`NOISE_FLOOR` of
    their largest value set to 0 (and their phases, then meaningless, left empty)."""
    out = harmonics.copy()
    for col in [c for c in out.columns if c.endswith("_amp_lpm")]:
        a = out[col].to_numpy(dtype=float)
        top = float(np.nanmax(np.abs(a))) if a.size else 0.0
        small = np.abs(a) < NOISE_FLOOR * top
        out[col] = np.where(small, 0.0, a)
        phase = col.replace("_amp_lpm", "_phase_deg")
        if phase in out.columns:
            out[phase] = np.where(small, np.nan, out[phase].to_numpy(dtype=float))
    return out


def _answer(harmonics, summary):
    """The card the report opens with: S1, S2 and total ripple, the largest harmonics."""
    def g(key, fmt="{:.4g}"):
        v = summary.get(key)
        return fmt.format(v) if isinstance(v, (int, float)) else ""

    items = [("S1 kinematic ripple p2p / RMS", f"{g('s1_p2p_lpm')} / {g('s1_rms_lpm')} L/min"),
             ("S2 pressurization ripple p2p / RMS",
              f"{g('s2_p2p_lpm')} / {g('s2_rms_lpm')} L/min"),
             ("S1 + S2 ripple p2p / RMS", f"{g('total_p2p_lpm')} / {g('total_rms_lpm')} L/min"),
             ("S2 mean (Eq 270: " + g("eq270_mean_lpm") + ")", g("s2_mean_lpm", "{:.4g} L/min")),
             ("phase delay of Eq 288", g("phase_delay_deg", "{:.4g} deg"))]
    val = summary.get("validation") or {}
    if "simulated_p2p_lpm" in val:
        items.append(("simulated ripple p2p / RMS", f"{val['simulated_p2p_lpm']:.4g} / "
                                                    f"{val.get('simulated_rms_lpm', float('nan')):.4g} L/min"))
    h = clean_harmonics(harmonics)
    extra = ""
    if "total_amp_lpm" in h.columns and len(h):
        top = h.sort_values("total_amp_lpm", ascending=False).head(3)
        extra = "<p>" + esc("Largest harmonics of S1 + S2: " + ", ".join(
            f"order {int(o)} per rev {a:.3g} L/min"
            for o, a in zip(top["order_per_rev"], top["total_amp_lpm"]) if a > 0) + ".") + "</p>"
    return answer_card(items, extra=extra)


def _page(figs, harmonics, summary):
    """The HTML page: the answer card, the ``(section name, figure)`` list, the harmonics
    table and, collapsed, the summary table and ``summary.json``."""
    body = []
    simulated = bool(summary.get("validation"))
    for k, (name, fig) in enumerate(figs):
        body.append(f"<h2>{esc(name)}</h2>")
        if k == 0 and not simulated:
            body.append("<p class='note'>No full simulation in this run (gearopt ripple "
                        "--validate adds it): the model's S1 + S2 only.</p>")
        body.append(f"<div class='figure'>{render(fig, f'fig{k}', k == 0)}</div>")
    title = esc(f"{summary.get('design')}: {summary.get('circuit')} "
                f"{summary.get('speed_rpm', 0):g} rpm, {summary.get('delta_p_bar', 0):g} bar")
    hsum = clean_harmonics(harmonics).to_html(
        index=False, float_format=lambda v: "0" if v == 0 else f"{v:.4g}", na_rep="",
        classes="summary", border=0)
    dump = esc(json.dumps({k: v for k, v in summary.items() if k != "figure195"}, indent=2,
                          default=str))
    details = (f"<h3>Model values</h3>{scroll(f'<table class=summary>{_rows(summary)}</table>')}"
               f"<h3>summary.json</h3><pre>{dump}</pre>")
    return ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>GearOpt ripple</title>"
            f"<style>{CSS}</style></head><body><h1>Ripple-source model (Chapter 7)</h1>"
            f"<p class='meta'>{title}</p>{_answer(harmonics, summary)}"
            f"{''.join(body)}<h2>Harmonics table</h2><p>Amplitudes below {NOISE_FLOOR:g} of the "
            f"largest of their column are round-off and shown as 0.</p>{scroll(hsum)}"
            f"{appendix('Appendix: model values and summary.json', details)}</body></html>")
