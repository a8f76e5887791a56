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
:func:`mcdm_sweep`), (j) per ``verified*.csv`` of ``gearopt verify``: the simulated picks
beside their tip widths and tip-width bounds, η_v against the tip width and, in a tip-width
sweep, η_v and the flow-ripple RMS against the bound. Lengths are in module
units. Missing files or tooth counts without a feasible design are reported in the page; the
report is still written.
"""

from __future__ import annotations

import datetime as _dt
from pathlib import Path

import pandas as pd

from gearopt.reports.campaign_data import (
    campaign_teeth,
    load_curves,
    load_run,
    ranking,
    valid_designs,
)
from gearopt.reports.campaign_designs import (
    fig_flow,
    fig_flow_cosine,
    fig_pairs,
    fig_pairs_cosine,
)
from gearopt.reports.campaign_fronts import (
    campaign_mcdm,
    fig_active,
    fig_cloud,
    fig_convergence,
    fig_mcdm,
    fig_parcoords,
    fig_pareto,
    fig_selected,
    teeth_front,
    tip_widths,
)
from gearopt.reports.campaign_verified import (
    bound_table,
    bound_table_html,
    fig_verified_bound,
    fig_verified_tip_width,
    with_tip_widths,
)
from gearopt.reports.html import CSS, TEMPLATE, answer_card, color, esc, is_finite, render, scroll
from gearopt.storage.atomic import write_text

__all__ = ["build_report", "REPORT_NAME", "FIGURE_IDS"]

REPORT_NAME = "report.html"
#: div ids of the figures, in page order
FIGURE_IDS = ("fig-pareto", "fig-cloud", "fig-selected", "fig-pairs", "fig-flow",
              "fig-convergence", "fig-parcoords", "fig-active", "fig-mcdm")


def _summary_table(ev, selected, teeth):
    if ev.empty or "teeth" not in ev.columns:
        return ""
    rows = []
    stage = ev["stage"].astype(str) if "stage" in ev.columns else pd.Series("", index=ev.index)
    feas = ev["feasible"] if "feasible" in ev.columns else pd.Series(False, index=ev.index)
    sel = set(int(z) for z in selected["teeth"]) if "teeth" in selected.columns else set()
    for z in teeth:
        m = ev["teeth"] == z
        rows.append("<tr>" + "".join(f"<td>{esc(v)}</td>" for v in (
            z, int((m & (stage == "sobol")).sum()), int((m & (stage == "sobol") & feas).sum()),
            int((m & (stage == "nsga2")).sum()), int((m & feas).sum()),
            "yes" if z in sel else "no")) + "</tr>")
    head = ("<tr><th>z</th><th>Sobol designs</th><th>feasible Sobol</th><th>NSGA-II evaluations</th>"
            "<th>feasible in total</th><th>selected design</th></tr>")
    return scroll(f"<table class='summary'>{head}{''.join(rows)}</table>")


def _answer(ev, pareto, selected, teeth):
    """The card the report opens with: the pick of each tooth count with its objectives and
    the global front."""
    front = pareto["front"].astype(str) if "front" in pareto.columns else pd.Series(dtype=str)
    glob = pareto[front == "global"]
    on_glob = (", ".join(f"z = {int(z)}: {n}" for z, n in glob["teeth"].value_counts().sort_index().items())
               if len(glob) else "")
    items = [("tooth counts", ", ".join(str(z) for z in teeth) or "none"),
             ("evaluated designs", f"{len(ev)} ({int(ev['feasible'].sum())} feasible)"
              if "feasible" in ev.columns and len(ev) else ""),
             ("global front (all tooth counts)",
              f"{len(glob)} designs" + (f" ({on_glob})" if on_glob else "") if len(pareto) else "")]
    picks = ""
    if not selected.empty and {"teeth", "of1", "of2"}.issubset(selected.columns):
        rows = []
        sweep = len(tip_widths(selected)) > 1
        for i, r in selected.sort_values("teeth").iterrows():
            of1 = f"{100.0 * float(r['of1']):.4f}" if is_finite(r["of1"]) else "–"
            of2 = f"{float(r['of2']):.4f}" if is_finite(r["of2"]) else "–"
            tw = ([f"{float(r['tip_width_min']):g}" if is_finite(r["tip_width_min"]) else ""]
                  if sweep else [])
            method = r.get("mcdm_method", "")
            rows.append("<tr>" + "".join(f"<td>{esc(v)}</td>" for v in (
                int(r["teeth"]), *tw, of1, of2, "" if pd.isna(method) else method, i)) + "</tr>")
        head = ("<tr><th>z</th>" + ("<th>TW bound [module]</th>" if sweep else "")
                + "<th>OF1 [%]</th><th>OF2 [-]</th><th>MCDM</th><th>selected.csv row</th></tr>")
        picks = ("<p>The design picked on each tooth count's Pareto front (variables in (c), "
                 "the gear pairs in (d)):</p>"
                 + scroll(f"<table class='summary'>{head}{''.join(rows)}</table>"))
    else:
        picks = "<p class='note'>No design was selected.</p>"
    return answer_card(items, "The answer", picks)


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
    campaign, ev, pareto, selected, conv, notes = load_run(run_dir)
    family = str(campaign.get("family") or "involute-asymmetric")
    name = str(campaign.get("name") or run_dir.name)
    teeth = _all_teeth(campaign, (ev, pareto, selected))
    designs = valid_designs(selected)
    curves = load_curves(run_dir, notes)
    missing_msgs = _missing_messages(ev, designs, teeth)
    sections = (_front_sections(ev, pareto, selected, designs, teeth, notes)
                + _design_sections(campaign, selected, curves, notes)
                + _search_sections(campaign, pareto, selected, conv, teeth, notes))
    parts, first = _section_parts(sections, missing_msgs)
    robust = _robust_section(pareto, teeth, notes, first)
    parts.extend(robust)
    parts.extend(_verified_sections(run_dir, notes, campaign, selected, teeth,
                                    first and not robust))
    stamp = _dt.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    summary = _summary_table(ev, selected, teeth)
    note_html = "".join(f"<p class='note'>{esc(n)}</p>" for n in notes)
    desc = campaign.get("description")
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>GearOpt report: {esc(name)}</title>
<style>{CSS}</style>
</head>
<body>
<h1>GearOpt report: {esc(name)}</h1>
<p class="meta">Campaign <b>{esc(name)}</b>, run folder <code>{esc(run_dir.name)}</code>, report written {esc(stamp)}.
Tooth counts: {esc(", ".join(str(z) for z in teeth) or "none")}.</p>
{_answer(ev, pareto, selected, teeth)}
{f"<p>{esc(desc)}</p>" if desc else ""}
<p>{esc(_FAMILY_TEXT.get(family, _FAMILY_TEXT["involute-asymmetric"]))}</p>
{summary}
{note_html}
{''.join(parts)}
</body>
</html>
"""


def _all_teeth(campaign, frames):
    """The sorted tooth counts of the campaign and of the ``frames`` (evaluations, fronts,
    selected designs)."""
    teeth = campaign_teeth(campaign)
    for df in frames:
        if "teeth" in df.columns:
            teeth += [int(z) for z in df["teeth"].dropna().unique()]
    return sorted(set(teeth))


def _missing_messages(ev, designs, teeth):
    """A note per tooth count without a selected design, saying why."""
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
    return missing_msgs


# a section of the page: (title, text, figure or None, div id, empty message)
def _front_sections(ev, pareto, selected, designs, teeth, notes):
    """Sections (a) to (c): the Pareto fronts, the feasible Sobol designs and the selected
    designs."""
    sections = [(
        "(a) Pareto fronts",
        "Non-dominated designs of each tooth count in the objective plane, flow non-uniformity "
        "OF1 = δ/Q_mean (Eq 303, in %) against pump volume per displacement OF2 (Eq 306), with "
        "the global front over all tooth counts (thin black, drawn over the others) and the designs "
        "chosen by the MCDM (stars); hover over a point for its design variables and its row in "
        "pareto.csv; click a legend entry to hide a front, or zoom on one front with the menu at the top right. Compare Figure 202 of the dissertation.",
        _safe(fig_pareto, notes, pareto, selected, teeth), FIGURE_IDS[0],
        "No Pareto front is available.")]
    cloud = _safe(fig_cloud, notes, ev, pareto, teeth)
    cloud_fig = cloud[0] if cloud else None
    sections.append((
        "(b) Feasible Sobol designs",
        "The feasible designs of the Sobol start sample and the Pareto front of the same tooth "
        "count (choose the tooth count in the menu at the top right); compare Figure 203.",
        cloud_fig, FIGURE_IDS[1], "No feasible Sobol design is available."))
    sections.append((
        "(c) Selected designs",
        "One design per tooth count, chosen on its Pareto front by the MCDM method named in the "
        "table. Lengths are in module units ([module]: multiply by the module), pressure angles in "
        "degrees, OF1 in %. CR is the profile contact ratio (Eq 19), BC the backlash check "
        "(Eq 25); 'active constraints' are those at their bound.",
        _safe(fig_selected, notes, designs), FIGURE_IDS[2], "No selected design is available."))
    return sections


def _design_sections(campaign, selected, curves, notes):
    """Sections (d) and (e): the selected gear pairs and their kinematic flow (cosine-rack or
    involute)."""
    if campaign.get("family") == "cosine" and "beta" in selected.columns:
        return [(
            "(d) Gear pairs",
            "Each selected cosine-rack gear (Eqs 42-47) meshing with its identical mate; the "
            "tooth count and beta = A/m are given above each pair; lengths in module units.",
            _safe(fig_pairs_cosine, notes, curves, notes), FIGURE_IDS[3],
            "No selected design to draw."), (
            "(e) Kinematic flow",
            "Instantaneous kinematic flow of each selected pair over one angular pitch, "
            "Q/(m² b ω) = r_a² − r_p² − u² (Eq 307) with u the distance from the pitch point "
            "to the nearest contact point on the meshing curve.",
            _safe(fig_flow_cosine, notes, curves, notes), FIGURE_IDS[4],
            "No selected design to evaluate.")]
    return [(
        "(d) Gear pairs",
        "Each selected gear meshing with its identical mate at the dual-flank (zero-backlash) "
        "centre distance a = 2 r'_p (Eqs 68-70), drawn from the generated profile: rack-cut "
        "root fillets, involutes from the undercut radius r_uc to the tip; compare Figure 201. "
        "Blue: gear 1 (driving), orange: gear 2; dashed: the dual-flank pitch circles; lengths "
        "in module units. Zoom in on the mesh to see the contact on both flanks.",
        _safe(fig_pairs, notes, curves, notes), FIGURE_IDS[3], "No selected design to draw."), (
        "(e) Kinematic flow",
        "Instantaneous kinematic flow of each selected pair over one angular pitch, "
        "Q/(m² b ω) = r_a² − r'_p² − u² (Eq 125), with the contact point u alternating between "
        "the coast and the drive flank in dual-flank operation; compare Figure 75.",
        _safe(fig_flow, notes, curves, notes), FIGURE_IDS[4], "No selected design to evaluate.")]


def _search_sections(campaign, pareto, selected, conv, teeth, notes):
    """Sections (f) to (i): the convergence, the front designs in parallel coordinates, the
    binding constraints and the MCDM pick against the weights."""
    tws = tip_widths(pareto, selected)
    sweep_note = (" In this tip-width sweep each (TW, z) problem has its own curve." if len(tws) > 1 else "")
    sections = [(
        "(f) Convergence",
        "Hypervolume of the feasible non-dominated set per NSGA-II generation, with the "
        "objectives divided by each problem's reference point so that all tooth counts share "
        "one axis. Thick lines: all islands of a problem pooled; the single islands are thin "
        "and hidden (click their legend entries)." + sweep_note,
        _safe(fig_convergence, notes, conv, teeth, tws, notes), FIGURE_IDS[5],
        "No convergence history is available (convergence.csv).")]
    sections.append((
        "(g) Front designs in parallel coordinates",
        "Every design on the per-tooth-count Pareto fronts as one line through its tooth count, "
        "design variables (module units, degrees) and objectives, coloured by tooth count; drag "
        "along an axis to filter.",
        _safe(fig_parcoords, notes, pareto, teeth, tws), FIGURE_IDS[6],
        "No Pareto front is available."))
    sections.append((
        "(h) Binding constraints on the front",
        "For each tooth count, the share of its front designs on which each constraint is at "
        "its bound (Section 8.1.3 observes that the optima sit on the contact-ratio bound "
        "Eq 299 and the tip-width bound Eq 298). Hover over a cell for the constraint.",
        _safe(fig_active, notes, pareto, teeth, tws, notes), FIGURE_IDS[7],
        "No binding-constraint information is available."))
    method, weights = campaign_mcdm(campaign, notes)
    sections.append((
        "(i) MCDM pick against the weights",
        f"The design the MCDM method '{method}' picks on each tooth count's front as the weight "
        "of OF1 goes from 0 to 1 in 21 steps (weights (w, 1 − w); w = 1 picks the OF1 minimum, "
        "w = 0 the OF2 minimum); the stars mark the pick with the campaign's weights. The fronts "
        "of different tooth counts lie far apart, so one is shown at a time: choose the tooth "
        "count (or all) in the menu.",
        _safe(fig_mcdm, notes, pareto, teeth, tws, method, weights), FIGURE_IDS[8],
        "No Pareto front is available." if teeth_front(pareto).empty else
        "The MCDM pick is the same design for every weight on every front: the weight sweep "
        "has nothing to show, so the panel is left out."))
    return sections


def _section_parts(sections, missing_msgs):
    """The HTML of the sections (the notes on missing tooth counts under (b) to (d)) and
    whether the page still needs plotly.js (no figure drawn yet)."""
    parts = []
    first = True
    for title, text, fig, div_id, empty in sections:
        parts.append(f"<h2>{esc(title)}</h2>\n<p>{esc(text)}</p>")
        if title.startswith("(b)") or title.startswith("(c)") or title.startswith("(d)"):
            parts.extend(f"<p class='note'>{esc(m)}</p>" for m in missing_msgs)
        if fig is None:
            parts.append(f"<p class='note'>{esc(empty)}</p>")
            continue
        parts.append(f"<div class='figure'>{render(fig, div_id, first)}</div>")
        first = False
    return parts, first


def _robust_section(pareto, teeth, notes, first):
    """With a robust OF1 (the worst case over the centre-distance tolerance band): the robust
    front of each tooth count beside the nominal front of the same evaluations, and how many
    front designs change contact mode."""
    import plotly.graph_objects as go

    if "front" not in pareto.columns or not (pareto["front"].astype(str) == "nominal").any():
        return []
    fig = go.Figure()
    lines = []
    for i, z in enumerate(teeth):
        rob = pareto[(pareto["front"].astype(str) == "teeth") & (pareto["teeth"] == z)]
        nom = pareto[(pareto["front"].astype(str) == "nominal") & (pareto["teeth"] == z)]
        if rob.empty:
            continue
        rob, nom = rob.sort_values("of1"), nom.sort_values("of1_nominal")
        fig.add_trace(go.Scatter(x=100 * rob["of1"], y=rob["of2"], name=f"z = {z} robust",
                                 mode="lines+markers", line={"color": color(i)}))
        fig.add_trace(go.Scatter(x=100 * nom["of1_nominal"], y=nom["of2"],
                                 name=f"z = {z} nominal", mode="lines+markers",
                                 marker={"symbol": "x", "size": 7},
                                 line={"color": color(i), "dash": "dash"}))
        changed = int(rob["mode_change"].astype(bool).sum()) if "mode_change" in rob else 0
        lines.append(f"z = {z}: {changed} of {len(rob)} front designs change contact mode "
                     "(dual to single flank) within the band")
    fig.update_layout(xaxis_title="OF1 [%]", yaxis_title="OF2", template=TEMPLATE, height=520)
    text = ("OF1 as the worst case over the centre distances from dual flank to dual flank plus "
            "the tolerance (solid, what the campaign optimised) against the nominal OF1 at the "
            "dual-flank distance (dashed, the front of the same evaluations). " + "; ".join(lines)
            + ".")
    return [f"<h2>{esc('(k) Robust and nominal fronts (centre-distance tolerance)')}</h2>\n"
            f"<p>{esc(text)}</p><div class='figure'>{render(fig, 'fig-robust', first)}</div>"]


#: the table columns of a verified*.csv section, in order
#: (the answers first; the pick's row, problem and the rest are in the file)
VERIFIED_COLUMNS = ("speed_rpm", "delta_p_bar", "circuit", "teeth", "tip_width_min",
                    "tip_width", "tip_width_mm", "volumetric_efficiency", "flow_ripple_rms_lpm",
                    "flow_ripple_p2p_lpm", "simulated_rank", "kinematic_rank",
                    "max_chamber_pressure_bar", "module_mm", "status", "reason")


def _verified_sections(run_dir, notes, campaign=None, selected=None, teeth=(), first=False):
    """A section per ``verified*.csv`` of ``gearopt verify``: the kinematic picks ranked by
    their simulated flow-ripple RMS at each operating point, beside their tip widths and
    tip-width bounds; the simulated η_v against the tip width and, with several bounds (a
    tip-width sweep), η_v and the ripple RMS against the bound (figure and table)."""
    out = []
    selected = selected if selected is not None else pd.DataFrame()
    for k, path in enumerate(sorted(run_dir.glob("verified*.csv"))):
        try:
            frame = with_tip_widths(ranking(pd.read_csv(path)), selected, campaign or {})
        except (OSError, ValueError, KeyError) as exc:
            notes.append(f"{path.name} could not be read: {exc}")
            continue
        cols = [c for c in VERIFIED_COLUMNS if c in frame.columns]
        table = ("<div style='overflow-x:auto'>"
                 + frame[cols].to_html(index=False, float_format=lambda v: f"{v:.4g}",
                                       classes="summary", border=0, na_rep="") + "</div>")
        grooves = (", ".join(sorted(frame["grooves"].dropna().astype(str).unique()))
                   if "grooves" in frame.columns else "section4.4")
        html = [f"<h2>{esc('(j) Simulated check of the picks: ' + path.name)}</h2>\n<p>"
                + esc("gearopt verify: each design sized to a common displacement, at its "
                      "dual-flank centre distance with the Section 4.4 grooves made for it "
                      f"({grooves}), simulated to its periodic state (Chapter 5). Ranked by "
                      "the simulated "
                      "flow-ripple RMS at each operating point (1 best), beside the "
                      "kinematic rank by OF1. tip_width is the tip-land width w_tip/m in module "
                      "units, tip_width_mm the same after sizing, tip_width_min the tip-width "
                      f"bound TW of the design's problem ({path.name} also holds case_id, "
                      "pick_row and the design variables).") + f"</p>{table}"]
        suffix = "" if k == 0 else f"-{k}"
        fig = _safe(fig_verified_tip_width, notes, frame, list(teeth))
        if fig is not None:
            html.append("<p>" + esc("Simulated volumetric efficiency of each pick against its "
                                    "tip width w_tip/m: one marker series per circuit (circles "
                                    "VT, diamonds RT), coloured by tooth count; hover for the "
                                    "design's row, problem and tooth count.") + "</p>"
                        + f"<div class='figure'>"
                        f"{render(fig, 'fig-verified-tip-width' + suffix, first)}</div>")
            first = False
        elif "tip_width" not in frame.columns:
            html.append("<p class='note'>" + esc(f"{path.name} has no tip widths (written by an "
                                                 "older gearopt verify): no η_v against "
                                                 "tip-width figure.") + "</p>")
        sweep = _safe(bound_table, notes, frame)
        sweep_fig = (_safe(fig_verified_bound, notes, sweep, list(teeth))
                     if sweep is not None else None)
        if sweep_fig is not None:
            shared = bool((sweep["designs"] > 1).any())
            html.append("<p>" + esc("Tip-width sweep: the simulated volumetric efficiency (top) "
                                    "and flow-ripple RMS (bottom) of the picks against the "
                                    "tip-width bound TW of their problem, one line per tooth "
                                    "count and circuit (solid VT, dashed RT)"
                                    + ("; the mean where several designs share a problem."
                                       if shared else ".")) + "</p>"
                        + f"<div class='figure'>"
                        f"{render(sweep_fig, 'fig-verified-bound' + suffix, first)}</div>"
                        + (_safe(bound_table_html, notes, sweep) or ""))
            first = False
        out.append("".join(html))
    return out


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
    return write_text(run_dir / REPORT_NAME, _page(run_dir))
