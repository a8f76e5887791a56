"""``report.html`` of a ``gearopt simulate`` folder: a self-contained plotly page.

Built from the files of the folder (``timeseries.parquet``, ``summary.json``,
``history.csv``), so :func:`rebuild_report` can redo it later:

* chamber pressure of one tooth space of each gear over one revolution (Figures 135, 141;
  for the CCHGP the upper and lower chambers of one space of each gear, Figure 147);
* outlet flow with the kinematic flow overlaid (Figures 139-140, 148), L/min;
* outlet (and RT delivery-line) pressure ripple about its mean, bar;
* amplitude spectra of the flow and pressure ripple against the harmonic order per revolution;
* a summary table and the convergence history (cycle-to-cycle change, mean outlet flow).
"""

from __future__ import annotations

import html
import json
import math
from pathlib import Path

import numpy as np

from gearmodel.kinematics.ripple import ripple
from gearmodel.mechanics.casing import CasingProfile
from gearmodel.units import BAR
from gearmodel.units import LPM_PER_M3S as LPM
from gearopt.reports.films import film_figures, film_rows, load_films
from gearopt.reports.html import CSS, answer_card, appendix, render, scroll
from gearopt.reports.mechanics import casing_views, mechanics_figures, motion_rows
from gearopt.storage.atomic import write_text

#: rows of the summary table: key, label, format
SUMMARY_ROWS = (
    ("design", "design", "{}"), ("family", "family", "{}"), ("circuit", "circuit", "{}"),
    ("fluid", "fluid", "{}"), ("grooves", "relief grooves", "{}"),
    ("contact_mode", "contact mode", "{}"), ("teeth", "teeth", "{}"),
    ("speed_rpm", "speed [rpm]", "{:.6g}"), ("delta_p_bar", "pressure rise [bar]", "{:.6g}"),
    ("displacement_cc_rev", "displacement [cc/rev]", "{:.6g}"),
    ("volumetric_efficiency", "volumetric efficiency", "{:.5f}"),
    ("mean_outlet_flow_lpm", "mean outlet flow [L/min]", "{:.6g}"),
    ("kinematic_mean_flow_lpm", "kinematic mean flow [L/min]", "{:.6g}"),
    ("flow_ripple_p2p_lpm", "flow ripple peak-to-peak [L/min]", "{:.6g}"),
    ("flow_ripple_rms_lpm", "flow ripple RMS [L/min]", "{:.6g}"),
    ("pressure_ripple_p2p_bar", "pressure ripple peak-to-peak [bar]", "{:.6g}"),
    ("mean_delivery_pressure_bar", "mean delivery pressure [bar abs]", "{:.6g}"),
    ("ripple_fundamental_order", "flow ripple fundamental (repeats per rev)", "{}"),
    ("ripple_dominant_order", "flow ripple largest harmonic [per rev]", "{}"),
    ("pressure_ripple_fundamental_order", "pressure ripple fundamental (repeats per rev)", "{}"),
    ("pressure_ripple_fundamental_per_rev", "pressure ripple largest harmonic [per rev]", "{}"),
    ("max_chamber_pressure_bar", "max chamber pressure [bar abs]", "{:.6g}"),
    ("min_chamber_pressure_bar", "min chamber pressure [bar abs]", "{:.6g}"),
    ("max_gas_volume_fraction", "max gas volume fraction", "{:.4g}"),
    ("drained_leakage_lpm", "drained leakage [L/min]", "{:.4g}"),
    ("mass_balance_error", "mass balance error", "{:.3g}"),
    ("revolutions", "revolutions", "{}"), ("periodic", "periodic", "{}"),
    ("seconds_per_revolution", "seconds per revolution", "{:.3g}"),
    ("steps", "geometry steps per revolution", "{}"),
    ("geometry_reused", "geometry table reused", "{}"),
)

#: rows of the mechanics block (loads on the gears at their nominal centres)
MECHANICS_ROWS = (
    ("shaft_torque_Nm", "shaft torque [N m]"),
    ("ideal_torque_Nm", "ideal torque Delta p V / 2 pi [N m] (Eq 260)"),
    ("axial_force_driver_N", "axial force, driver [N]"),
    ("axial_pressure_force_driver_N", "axial force, driver: pressure [N]"),
    ("axial_contact_force_driver_N", "axial force, driver: contact [N]"),
    ("axial_force_driven_N", "axial force, driven [N]"),
    ("eq262_axial_force_N", "axial force of Eq 262 [N]"),
    ("radial_force_driver_N", "radial force, driver (x, y) [N]"),
    ("radial_force_driven_N", "radial force, driven (x, y) [N]"),
)

#: rows of the delivered-flow deficit budget (fractions of the kinematic flow)
BUDGET_ROWS = (
    ("deficit", "deficit 1 - eta_v (simulated)"),
    ("compression", "deficit: compression to the outlet density (Eq 270)"),
    ("filling", "deficit: filling loss (gas, vapour, leakage into the filling spaces)"),
    ("carry_over", "deficit: carry-over of trapped fluid to the suction"),
    ("leakage", "deficit: drained leakage"),
    ("unsteady", "deficit: mass stored over the revolution (not periodic)"),
    ("sum", "deficit: sum of the parts"),
    ("backflow", "backflow from the outlet into the tooth spaces"),
)


def spectrum(x):
    """Amplitudes of the harmonics ``1 .. n/2`` of one revolution of uniform samples
    (:func:`gearmodel.kinematics.ripple.ripple`): returns ``(orders, A)``."""
    x = np.asarray(x, dtype=float)
    if x.size < 2:
        return np.zeros(0, dtype=int), np.zeros(0)
    h = ripple(x).harmonics
    return np.arange(1, h.size), h[1:]


def _chambers(frame, family):
    """``(label, column)`` of the chamber pressures to plot (pair 0)."""
    if family == "cchgp":
        cand = (("DC1 upper, gear 1 space 0", "p_V1_0_pa"), ("DC3 lower, gear 1 space 0", "p_V3_0_pa"),
                ("DC2 upper, gear 2 space 0", "p_V2_0_pa"), ("DC4 lower, gear 2 space 0", "p_V4_0_pa"))
    else:
        cand = (("DC1, gear 1 space 0", "p_V1_0_pa"), ("DC2, gear 2 space 0", "p_V2_0_pa"))
    return [(lab, col) for lab, col in cand if col in frame.columns]


def _finite_or_none(values):
    return [float(v) if v is not None and np.isfinite(v) and v > 0 else None for v in values]


def build_report(frame, summary, history, forces=None, casing=None, films=None):
    """The HTML page (one string) of a simulation.

    Parameters
    ----------
    frame : pandas.DataFrame
        ``timeseries.parquet`` (SI columns of :meth:`SimulationResult.to_frame`).
    summary : dict
        ``summary.json``.
    history : list of dict
        Per revolution (``revolution``, ``pressure_change``, ``mean_outlet_flow`` [m^3/s]).
    forces : pandas.DataFrame, optional
        ``forces.parquet``: adds the loads and, with moving gears, the motion views
        (:mod:`gearopt.reports.mechanics`).
    casing : dict, optional
        A wear run's casing profile (:func:`gearopt.reports.mechanics.casing_views`).
    films : dict, optional
        ``films.npz`` of a run with the Reynolds films: adds the film pressure and gap maps,
        the axial force components and the axial motion (:mod:`gearopt.reports.films`).
    """
    figs = _figures(frame, summary, history)
    if forces is not None:
        figs.extend(mechanics_figures(forces, summary, casing))
    if films is not None:
        figs.extend(film_figures(films, summary))
    body, first = [], True
    for f in figs:
        if isinstance(f, str):              # a view left out, with the reason
            body.append(f"<p class='note'>{html.escape(f)}</p>")
            continue
        f.update_layout(template="plotly_white")
        f.update_yaxes(exponentformat="power")
        body.append(f"<div class='figure'>{render(f, None, first)}</div>")
        first = False
    title = html.escape(f"{summary.get('design', 'design')}: {summary.get('circuit', '')} "
                        f"{_num(summary.get('speed_rpm'))} rpm, "
                        f"{_num(summary.get('delta_p_bar'))} bar")
    details = (f"<h3>Summary</h3>{scroll('<table class=summary>' + ''.join(_summary_rows(summary)) + '</table>')}"
               f"<h3>Inputs (simulation.yaml, resolved)</h3>{_inputs_table(summary.get('inputs') or {})}")
    return ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>GearOpt simulation"
            f"</title><style>{CSS}table.summary td:first-child{{text-align:left}}</style></head>"
            f"<body><h1>Lumped-parameter simulation (Chapter 5)</h1><p class='meta'>{title}</p>"
            f"{_answer(summary)}{''.join(body)}"
            f"{appendix('Appendix: every summary value and the inputs', details)}</body></html>")


def _answer(summary):
    """The card the report opens with: efficiency, flows, ripple, pressures, torque, loads."""
    def g(key, fmt, scale=1.0, src=summary):
        v = src.get(key)
        return fmt.format(scale * v) if isinstance(v, (int, float)) and math.isfinite(v) else ""

    mech = summary.get("mechanics") or {}
    items = [
        ("volumetric efficiency η_v", g("volumetric_efficiency", "{:.2f} %", 100.0)),
        ("mean outlet flow", g("mean_outlet_flow_lpm", "{:.4g} L/min")),
        ("mean inlet flow", g("mean_inlet_flow_lpm", "{:.4g} L/min")),
        ("kinematic mean flow", g("kinematic_mean_flow_lpm", "{:.4g} L/min")),
        ("flow ripple peak-to-peak / RMS", (g("flow_ripple_p2p_lpm", "{:.4g}") + " / "
                                            + g("flow_ripple_rms_lpm", "{:.4g} L/min"))
         if "flow_ripple_p2p_lpm" in summary else ""),
        ("pressure ripple peak-to-peak", g("pressure_ripple_p2p_bar", "{:.3g} bar")),
        ("peak / min chamber pressure", (g("max_chamber_pressure_bar", "{:.4g}") + " / "
                                         + g("min_chamber_pressure_bar", "{:.3g} bar abs"))
         if "max_chamber_pressure_bar" in summary else ""),
        ("shaft torque (ideal)", (g("shaft_torque_Nm", "{:.4g} N m", src=mech)
                                  + g("ideal_torque_Nm", " ({:.4g})", src=mech))),
    ]
    items += _bearing_items(mech)
    periodic = summary.get("periodic")
    extra = ""
    if periodic is not None:
        extra = ("<p>" + html.escape(
            f"{summary.get('revolutions')} revolutions, {summary.get('steps')} steps per "
            "revolution; " + ("periodic steady state reached." if periodic else
                              "the periodic steady state was not reached (the values are those "
                              "of the last revolution).")) + "</p>")
    return answer_card(items, "The answer", extra)


def _bearing_items(mech):
    """Card items of the peak bearing loads per gear (one value when top = bottom)."""
    loads = mech.get("bearing_load_max_N") or {}
    out = []
    for gear in ("driver", "driven"):
        mags = {face: math.hypot(*loads[f"{gear}_{face}"]) for face in ("top", "bottom")
                if f"{gear}_{face}" in loads}
        if not mags:
            continue
        if len(mags) == 2 and math.isclose(mags["top"], mags["bottom"], rel_tol=1e-9):
            text = f"{mags['top']:.4g} N (top = bottom)"
        else:
            text = " / ".join(f"{v:.4g}" for v in mags.values()) + " N (" + " / ".join(mags) + ")"
        out.append((f"peak bearing load, {gear}", text))
    return out


def _inputs_table(inputs, prefix=""):
    """The resolved inputs as a two-column table of dotted keys (instead of raw JSON)."""
    rows = []

    def walk(d, pre):
        for k, v in d.items():
            if isinstance(v, dict) and v:
                walk(v, f"{pre}{k}.")
            else:
                rows.append(_row(f"{pre}{k}", json.dumps(v) if not isinstance(v, str) else v))
    walk(inputs, prefix)
    return scroll(f"<table class='summary'>{''.join(rows)}</table>") if rows else "<p>none</p>"


def _figures(frame, summary, history):
    """The figures every simulation has: chamber pressures, outlet flow, pressure ripple,
    spectra and the convergence history."""
    deg = np.degrees(frame["phi_rad"].to_numpy())
    q = frame["outlet_flow_m3s"].to_numpy() * LPM
    ports = [("p_outlet_pa", "pump outlet volume")]
    if "p_line_pa" in frame.columns:
        ports.append(("p_line_pa", "delivery line (RT)"))
    return [_pressure_figure(frame, deg, summary.get("family", "involute")),
            _flow_figure(frame, deg, q), _ripple_figure(frame, deg, ports),
            _spectra_figure(frame, q, ports, int(summary.get("teeth") or 1)),
            _history_figure(history, summary)]


def _pressure_figure(frame, deg, family):
    """The chamber pressures of one tooth space of each gear over one revolution."""
    import plotly.graph_objects as go

    fig = go.Figure()
    for lab, col in _chambers(frame, family):
        fig.add_trace(go.Scatter(x=deg, y=frame[col] / BAR, name=lab, mode="lines"))
    for col, lab in (("p_outlet_pa", "outlet volume"), ("p_inlet_pa", "inlet volume")):
        fig.add_trace(go.Scatter(x=deg, y=frame[col] / BAR, name=lab, mode="lines",
                                 line={"dash": "dot", "width": 1}))
    fig.update_layout(title="Chamber pressure of one tooth space of each gear over one "
                            "revolution" + (" (upper and lower DCs, Figure 147)"
                                            if family == "cchgp" else " (Figures 135, 141)"),
                      xaxis_title="shaft angle of gear 1 [deg]",
                      yaxis_title="pressure [bar abs]")
    return fig


def _flow_figure(frame, deg, q):
    """The outlet flow ``q`` [L/min] with the kinematic flow and both means."""
    import plotly.graph_objects as go

    qk = frame["kinematic_flow_m3s"].to_numpy() * LPM
    fig = go.Figure()
    fig.add_trace(go.Scatter(x=deg, y=q, name="outlet flow (simulated)", mode="lines"))
    fig.add_trace(go.Scatter(x=deg, y=qk, name="kinematic flow", mode="lines",
                             line={"dash": "dash"}))
    for val, lab in ((float(np.mean(q)), "mean outlet flow"), (float(np.mean(qk)), "kinematic mean")):
        fig.add_trace(go.Scatter(x=[deg[0], deg[-1]], y=[val, val], name=lab, mode="lines",
                                 line={"dash": "dot", "width": 1}))
    fig.update_layout(title="Outlet flow with the kinematic flow (Figures 139-140, 148)",
                      xaxis_title="shaft angle of gear 1 [deg]", yaxis_title="flow [L/min]")
    return fig


def _ripple_figure(frame, deg, ports):
    """The pressure ripple about its mean of each ``(column, label)`` of ``ports``."""
    import plotly.graph_objects as go

    fig = go.Figure()
    for col, lab in ports:
        p = frame[col].to_numpy() / BAR
        fig.add_trace(go.Scatter(x=deg, y=p - p.mean(), mode="lines",
                                 name=f"{lab} (mean {p.mean():.4g} bar abs)"))
    fig.update_layout(title="Delivery pressure ripple about its mean",
                      xaxis_title="shaft angle of gear 1 [deg]", yaxis_title="ripple [bar]")
    return fig


def _spectra_figure(frame, q, ports, teeth):
    """The amplitude spectra of the flow and pressure ripple, up to order ``12 teeth``."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    kmax = 12 * teeth
    fig = make_subplots(rows=2, cols=1, vertical_spacing=0.15,
                        subplot_titles=("Outlet flow ripple", "Delivery pressure ripple"))
    k, a = spectrum(q)
    sel = k <= kmax
    fig.add_trace(go.Bar(x=k[sel], y=a[sel], name="flow [L/min]"), row=1, col=1)
    for col, lab in ports:
        k, a = spectrum(frame[col].to_numpy() / BAR)
        sel = k <= kmax
        fig.add_trace(go.Bar(x=k[sel], y=a[sel], name=f"{lab} [bar]"), row=2, col=1)
    fig.update_xaxes(title_text="harmonic order [per revolution]", row=2, col=1)
    fig.update_yaxes(title_text="amplitude [L/min]", exponentformat="power", row=1, col=1)
    fig.update_yaxes(title_text="amplitude [bar]", exponentformat="power", row=2, col=1)
    fig.update_layout(title="Amplitude spectra of the ripple (harmonic order per revolution)",
                      height=650, barmode="group")
    return fig


def _history_figure(history, summary):
    """The convergence history: the cycle-to-cycle change and the mean outlet flow."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    revs = [h["revolution"] for h in history]
    fig = make_subplots(rows=1, cols=2, subplot_titles=(
        "cycle-to-cycle change of the chamber pressures (relative)", "mean outlet flow [L/min]"))
    fig.add_trace(go.Scatter(x=revs, y=_finite_or_none([h["pressure_change"] for h in history]),
                             mode="lines+markers", name="pressure change"), row=1, col=1)
    tol = (summary.get("inputs") or {}).get("solver", {}).get("periodic_tol")
    if tol and revs:
        fig.add_trace(go.Scatter(x=[revs[0], revs[-1]], y=[tol, tol], mode="lines",
                                 name="periodic_tol", line={"dash": "dot"}), row=1, col=1)
    fig.add_trace(go.Scatter(x=revs, y=[h["mean_outlet_flow"] * LPM for h in history],
                             mode="lines+markers", name="mean outlet flow"), row=1, col=2)
    fig.update_yaxes(type="log", row=1, col=1)
    fig.update_xaxes(title_text="revolution", tickformat="d", dtick=1, tick0=1, row=1, col=1)
    fig.update_xaxes(title_text="revolution", tickformat="d", dtick=1, tick0=1, row=1, col=2)
    fig.update_layout(title="Convergence to the periodic steady state", height=420)
    return fig


def _row(label, text):
    return f"<tr><td>{html.escape(label)}</td><td>{html.escape(text)}</td></tr>"


def _summary_rows(summary):
    """The rows of the summary table: the summary keys, the deficit budget, the mechanics
    and the films."""
    rows = []
    for key, label, fmt in SUMMARY_ROWS:
        if key not in summary:
            continue
        v = summary[key]
        try:
            text = "-" if v is None else fmt.format(v)
        except (TypeError, ValueError):
            text = str(v)
        rows.append(_row(label, text))
    budget = summary.get("deficit_budget")
    if isinstance(budget, dict):
        # the per-revolution deficit budget (simulation.deficit_budget), % of kinematic flow
        for key, label in BUDGET_ROWS:
            if key in budget and budget[key] is not None:
                rows.append(f"<tr><td>{html.escape(label)}</td>"
                            f"<td>{100.0 * budget[key]:.4g} %</td></tr>")
    mech = summary.get("mechanics")
    if isinstance(mech, dict):
        rows.extend(_mechanics_rows(mech))
    lat = summary.get("lateral")
    if isinstance(lat, dict):
        rows.extend(_row(a, b) for a, b in film_rows(lat))
    return rows


def _mechanics_rows(mech):
    """The rows of the ``mechanics`` block: loads, peak bearing loads and the motion."""
    rows = []
    for key, label in MECHANICS_ROWS:
        v = mech.get(key)
        if v is not None:
            text = (", ".join(f"{x:.5g}" for x in v) if isinstance(v, list) else f"{v:.5g}")
            rows.append(_row(label, text))
    for name, f in (mech.get("bearing_load_max_N") or {}).items():
        label = f"peak bearing load {name} from pressure and contact (x, y) [N]"
        rows.append(f"<tr><td>{html.escape(label)}</td>"
                    f"<td>{f[0]:.5g}, {f[1]:.5g}</td></tr>")
    rows.extend(_row(a, b) for a, b in motion_rows(mech))
    return rows


def _num(v):
    return "?" if v is None or (isinstance(v, float) and not math.isfinite(v)) else f"{v:g}"


def rebuild_report(folder):
    """Rewrite ``folder/report.html`` from its ``timeseries.parquet``, ``summary.json`` and
    ``history.csv``; returns the path."""
    import pandas as pd

    folder = Path(folder).absolute()      # a colon in a relative name is no URI
    frame = pd.read_parquet(folder / "timeseries.parquet")
    summary = json.loads((folder / "summary.json").read_text(encoding="utf-8"))
    history = pd.read_csv(folder / "history.csv").to_dict("records")
    forces = casing = films = None
    if (folder / "films.npz").exists():
        films = load_films(folder / "films.npz")
    if (folder / "forces.parquet").exists():
        forces = pd.read_parquet(folder / "forces.parquet")
    if (folder / "casing.npz").exists():
        casing = casing_views(CasingProfile.load(folder / "casing.npz"))
    return write_text(folder / "report.html", build_report(frame, summary, history, forces,
                                                           casing, films))
