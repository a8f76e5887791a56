"""The HTML report of a pump campaign's run folder (``problem: pump``, issue 30).

:func:`build_pump_report` reads the files :mod:`gearopt.campaign.pump` leaves (``campaign.yaml``,
``stages.json``, ``meta.json``, ``sized.csv``, ``evaluations.csv``, ``selected.csv``, the
kinematic sub-run's ``pareto.csv`` and ``selected.csv``, and per pick ``picks/pick-K/``:
``requirements.json``, ``loads.json``, ``map/map.csv`` and its groove campaign's
``drawing.json`` and ``selected.csv``) and returns one self-contained page; nothing is
recomputed. In order:

1. the answer: the requirements against each pick (met or not and by how much), or which
   limit no design meets;
2. the picks: geometry, the four simulated objectives, η_v per duty point, grooves, loads, map;
3. the cost of each stage (table and bars);
4. kinematic against simulated: the stage-1 fronts with the judged designs, stage 2's sizing,
   the simulated objectives of every judged design, the rank correlation of OF1 with the
   simulated ripple, and why the kinematic picks changed;
5. each pick: its gear pair and grooves drawn, its files, its grooves against the baseline,
   its loads on moving journals and its operating map;
6. the stage-4 search progress; an appendix with the resolved campaign.
"""

from __future__ import annotations

import datetime as _dt
import json

from gearopt.inputs.pump import OBJECTIVES
from gearopt.reports.grooves import drawing_figure
from gearopt.reports.html import CSS, esc, render
from gearopt.reports.mechanics import motion_rows
from gearopt.reports.pump_data import STAGES, finite, load_pump_run
from gearopt.reports.pump_figures import (
    clock,
    duty_label,
    fig_kinematic,
    fig_map,
    fig_search,
    fig_simulated,
    fig_stage_cost,
    map_columns,
)
from gearopt.reports.pump_tables import (
    PICK_ROWS,
    answer_rows,
    comparison_rows,
    front_rows,
    num,
    pick_rows,
    status_rows,
    table,
    unmet_everywhere,
)

__all__ = ["build_pump_report", "PICK_ROWS", "SECTION_IDS"]

#: the ids of the page's sections, in order (``stage-NAME``: the section of a stage)
SECTION_IDS = ("answer", "picks", "stage-cost", "stage-kinematic", "stage-sizing",
               "stage-rerank", "picks-changed", "stage-picks", "stage-search", "appendix")

PUMP_CSS = """
.wide { overflow-x: auto; max-width: 100%; margin: 0.4em 0 0.8em 0; }
table.summary td { white-space: nowrap; }
.card h2 { margin-top: 0.5em; } .key { color: #777; font-size: 85%; }
table.summary td.l, table.summary th.l { text-align: left; }
table.summary th { background: #eef2f7; }
table.summary td.text { text-align: left; white-space: normal; min-width: 14em; }
.met { color: #1a7f37; font-weight: bold; } .unmet { color: #b42318; font-weight: bold; }
.card { border: 2px solid #1f77b4; border-radius: 6px; padding: 0.3em 1em 0.6em 1em;
        background: #f7fbff; }
.card.fail { border-color: #b42318; background: #fff7f6; }
.card.pending { border-color: #999; background: #fafafa; }
details pre { background: #f6f6f6; padding: 0.6em; overflow-x: auto; }
h3 { margin-top: 1.3em; }
"""

_STAGE_TEXT = {
    "kinematic": "the kinematic campaign of every tooth count (Sobol, NSGA-II, MCDM)",
    "sizing": "each front design and kinematic pick sized to the displacement",
    "rerank": "a spread of each front and the kinematic picks simulated at every duty point",
    "search": "NSGA-II on the four simulated objectives, every limit a constraint",
    "picks": "the picks, each with its groove campaign, loads and operating map",
}


class Figures:
    """Renders the page's figures; the first carries plotly.js."""

    def __init__(self):
        self.count = 0

    def __call__(self, fig, div_id):
        out = f"<div class='figure'>{render(fig, div_id, self.count == 0)}</div>"
        self.count += 1
        return out


def _p(text):
    return f"<p>{esc(text)}</p>"


def _note(text):
    return f"<p class='note'>{esc(text)}</p>"


def _section(sid, title, body, level=2):
    return f"<h{level} id='{sid}'>{esc(title)}</h{level}>{body}"


# ----------------------------------------------------------------------------------------
# 1. the answer
# ----------------------------------------------------------------------------------------
def _answer(run):
    res = run.result("picks")
    picks = run.picks
    req = run.campaign.get("requirements") or {}
    if not picks:
        done = [s for s in STAGES if s in run.stages]
        head = _note("The run has no picks yet (stages done: "
                     f"{', '.join(done) or 'none'}); the requirements are shown without values.")
        ok = None
    elif res.get("meet_requirements", True) and all(p.row.get("meets_requirements")
                                                     for p in picks):
        ok = True
        head = _p(f"{len(picks)} pick{'s meet' if len(picks) > 1 else ' meets'} every "
                  "requirement: "
                  + "; ".join(_pick_line(p.row) for p in picks) + ".")
    else:
        ok = False
        head = _unmet_head(run)
    heads, rows = answer_rows(run, req)
    body = (head + table(heads, rows, "requirements-table", left=(0, 1), wrap=(0,))
            + _p("Values at the duty points are the worst over them (η_v the lowest, chamber "
                 "pressures and bearing load the highest); 'by' is the margin left (+) or the "
                 "shortfall (−) in the limit's unit, η_v in percentage points. The envelope "
                 "(module, face width, tip circle) holds the displacement; the kinematic "
                 "constraints are those of the stage-1 campaign."))
    if picks and not ok:
        body += _unmet_tail(run)
    notes = "".join(_note(n) for n in run.notes)
    cls = {True: "card", False: "card fail", None: "card pending"}[ok]
    return (f"<div class='{cls}'>" + _section("answer", "Answer: the requirements and the "
                                               "picks", body) + notes + "</div>")


def _pick_line(r, label=True):
    return ((f"{r.get('label')} with " if label else "")
            + f"z = {r.get('teeth')}, module {num(r.get('module_mm'))} mm, "
            f"face width {num(r.get('width_mm'))} mm, tip circle "
            f"{num(r.get('outer_diameter_mm'))} mm")


def _unmet_head(run):
    parts = [_p("No judged design meets every limit: the picks are the designs that violate "
                "the limits least.")]
    for p in run.picks:
        unmet = p.row.get("unmet")
        if isinstance(unmet, str) and unmet:
            parts.append(_p(f"{p.label} (z = {p.row.get('teeth')}) misses: {unmet}."))
    return "<div class='note'>" + "".join(parts) + "</div>"


def _unmet_tail(run):
    heads, rows = unmet_everywhere(run)
    if not rows:
        return _p("Every limit is met by some judged design, but no design meets them all.")
    return (_p("Limits that no judged design of stages 3 and 4 meets, with the design that "
               "comes closest:") + table(heads, rows, "unmet-table", left=(0, 3)))


# ----------------------------------------------------------------------------------------
# 2. the picks; 3. the cost of the stages
# ----------------------------------------------------------------------------------------
def _picks(run):
    if not run.picks:
        return _section("picks", "The picks", _note("No pick: stage 5 has not run."))
    m = run.campaign.get("mcdm") or {}
    w = ", ".join(f"{v:g}" for v in m.get("weights") or [])
    heads, rows = pick_rows(run)
    met = run.result("picks").get("meet_requirements", True)
    how = (f"The simulated front is the non-dominated set of the judged designs that meet "
           f"every limit; the first pick minimises the MCDM score ({m.get('method', '?')}, "
           f"weights {w} on {', '.join(OBJECTIVES)}, each normalised over the designs that "
           "meet the limits); further picks follow in score order, a new tooth count first. "
           if met else "No judged design meets every limit, so the picks are the simulated "
           "designs with the smallest sum of the limits' relative shortfalls, a new tooth "
           "count first. ")
    text = _p(how + "The leakage is the duty-point-weighted mean of 1 − η_v, the flow ripple "
              "the weighted mean of its RMS; the peak chamber pressure and bearing load are "
              "the largest over the duty points.")
    return _section("picks", "The picks", text + table(heads, rows, "picks-table", left=(0,)))


def _cost(run, figs):
    rows, total = [], sum(run.seconds(s) or 0.0 for s in STAGES)
    counts = (run.evaluations["stage"].value_counts().to_dict()
              if "stage" in run.evaluations.columns else {})
    for i, s in enumerate(STAGES, 1):
        sec = run.seconds(s)
        res = run.result(s)
        rows.append([esc(f"{i} {s}"), esc(_STAGE_TEXT[s]), esc(_stage_counts(s, res, counts)),
                     esc(clock(sec)) if sec is not None else "not done",
                     f"{100 * sec / total:.0f} %" if sec is not None and total > 0 else "–"])
    judged = run.meta.get("judged")
    text = _p(f"Wall time and work of each stage (stages.json); {judged} designs judged by the "
              f"simulator in all ({run.meta.get('simulated_now', 0)} simulated in the last "
              "session, the others read from the judgement cache)." if judged is not None else
              "Wall time and work of each stage (stages.json).")
    fig = fig_stage_cost(run)
    body = text + table(["stage", "what it does", "what it did", "wall time", "share"], rows,
                        "stage-table", left=(0, 1, 2))
    body += figs(fig, "fig-stage-cost") if fig is not None else _note(
        "No stage has finished: no bars to draw.")
    return _section("stage-cost", "The cost of each stage", body)


def _stage_counts(stage, res, counts):
    if not res:
        return "–"
    if stage == "kinematic":
        return f"{res.get('front_designs')} designs on the per-tooth-count fronts"
    if stage == "sizing":
        return f"{res.get('designs')} designs sized, {res.get('fit')} fit the envelope"
    if stage in ("rerank", "search"):
        n = res.get("generations")
        gens = f" in {n} generation{'' if n == 1 else 's'}" if stage == "search" else ""
        return (f"{res.get('designs')} designs judged{gens} ({counts.get(stage, 0)} new), "
                f"{res.get('simulated')} simulated, {res.get('feasible')} meet every limit")
    return (f"{len(res.get('picks') or [])} picks from a simulated front of "
            f"{res.get('front')} designs")


# ----------------------------------------------------------------------------------------
# 4. kinematic against simulated
# ----------------------------------------------------------------------------------------
def _kinematic(run, figs):
    fig = fig_kinematic(run)
    text = _p("Stage 1 optimises the kinematic objectives only: the flow non-uniformity OF1 "
              "= δ/Q_mean (Eq 303) against the pump volume per displacement OF2 (Eq 306), per "
              "tooth count. Circles: the front designs stage 3 judged by the simulator; "
              "crosses: stage 4's designs at their kinematic objectives; stars: the "
              "kinematic picks; diamonds: the final picks.")
    body = text + (figs(fig, "fig-kinematic") if fig is not None else _note(
        "No kinematic front to draw (the kinematic sub-run's pareto.csv is missing or empty)."))
    return _section("stage-kinematic", "Kinematic against simulated: the stage 1 fronts",
                    body)


def _sizing(run):
    sized = run.sized
    if sized.empty or "teeth" not in sized.columns:
        return _section("stage-sizing", "Stage 2: sizing", _note("sized.csv is missing."), 3)
    rows = []
    for z, g in sized.groupby("teeth"):
        fits = g["fits"] if "fits" in g else g["teeth"] == z
        rows.append([esc(z), esc(len(g)), esc(int(fits.sum())),
                     *(esc(_span(g, c)) for c in ("module_mm", "width_mm",
                                                  "outer_diameter_mm", "tip_land_mm")),
                     esc("; ".join(sorted({str(r)[:90] for r in g.get("reason", [])
                                           if isinstance(r, str) and r})) or "–")])
    heads = ["z", "designs", "fit the envelope", "module [mm]", "face width [mm]",
             "tip circle [mm]", "tip land [mm]", "why not"]
    text = _p("Each front design and kinematic pick scaled to the displacement "
              f"({(run.campaign.get('requirements') or {}).get('displacement_cc')} cm³/rev) "
              "within the module, face-width and tip-circle limits (sized.csv): ranges over "
              "the designs of each tooth count.")
    return _section("stage-sizing", "Stage 2: sizing", text + table(heads, rows, "sizing-table",
                                                                    left=(7,)), 3)


def _span(g, col):
    if col not in g.columns or g[col].dropna().empty:
        return "–"
    lo, hi = g[col].min(), g[col].max()
    return num(lo) if num(lo) == num(hi) else f"{num(lo)} … {num(hi)}"


def _rerank(run, figs):
    fig = fig_simulated(run)
    text = _p("Every design judged by the simulator (stage 3: spread along each tooth count's "
              "kinematic front plus the kinematic picks; stage 4: the NSGA-II search) at "
              "every duty point. Filled circles: the simulated front; open circles: designs "
              "meeting every limit; crosses: designs missing a limit (hover for the reason). "
              "Designs the simulator could not judge (infeasible before simulation, failed "
              "runs) are counted in the stage table but not drawn.")
    body = text + (figs(fig, "fig-simulated") if fig is not None else _note(
        "No judged design was simulated: nothing to draw."))
    heads, rows = status_rows(run)
    if rows:
        body += _p("What the judgement found (evaluations.csv; 'rejected before simulation': "
                   "kinematic constraints, envelope or tip land; the reasons are in the "
                   "file):") + table(heads, rows, "status-table")
    heads, rows = front_rows(run)
    body += (_p("The simulated front (the non-dominated designs meeting every limit), best "
                "MCDM score first:") + table(heads, rows, "front-table", left=(0,))
             if rows else _note("No judged design meets every limit: no simulated front."))
    corr = run.result("rerank").get("rank_correlation_of1_ripple") or {}
    ev = run.evaluations
    rows = []
    for z, rho in sorted(corr.items(), key=lambda kv: int(kv[0])):
        n = (int(((ev["stage"] == "rerank") & (ev["status"] == "ok")
                  & (ev["teeth"] == int(z))).sum()) if {"stage", "status"} <= set(ev) else 0)
        rho = finite(rho)
        rows.append([esc(z), esc(n), num(rho, 3), esc(_reading(rho))])
    if rows:
        body += _p("Spearman rank correlation of the kinematic OF1 with the simulated flow "
                   "ripple RMS over the stage-3 designs of each tooth count "
                   "(rank_correlation_of1_ripple):")
        body += table(["z", "stage-3 designs simulated", "ρ(OF1, ripple RMS)", "reading"],
                      rows, "correlation-table", left=(3,))
    return _section("stage-rerank", "Stage 3: the simulated objectives of every judged design",
                    body, 3)


def _reading(rho):
    """What a rank correlation of OF1 with the simulated ripple says."""
    if rho is None:
        return "fewer than 3 simulated designs: no correlation"
    if rho >= 0.7:
        return "OF1 orders the simulated ripple well"
    if rho >= 0.3:
        return "OF1 orders the simulated ripple loosely"
    if rho > -0.3:
        return "OF1 does not predict the simulated ripple"
    return "reversed: a lower OF1 comes with a higher simulated ripple"


def _changed(run):
    res = run.result("picks")
    if not res:
        return _section("picks-changed", "From the kinematic picks to the final picks",
                        _note("Stage 5 has not run."), 3)
    kin, final = res.get("kinematic_picks") or [], res.get("picks") or []
    n = res.get("picks_changed")
    tw_k = ", ".join(num(v, 3) for v in res.get("tip_width_kinematic_picks") or []) or "–"
    tw_p = ", ".join(num(v, 3) for v in res.get("tip_width_picks") or []) or "–"
    bound = (run.kin_selected["tip_width_min"].dropna().unique()
             if "tip_width_min" in run.kin_selected.columns else [])
    text = _p(f"{n} of the {len(final)} final pick{'s' if len(final) != 1 else ''} "
              f"{'is' if n == 1 else 'are'} not among the {len(kin)} kinematic picks. Tip width "
              f"w_tip/m of the kinematic picks: {tw_k}; of the final picks: {tw_p}"
              + (f" (stage 1's tip-width bound: {', '.join(num(b, 3) for b in bound)})"
                 if len(bound) else "") + "." + _score_sentence(res) + " The table sets each "
              "kinematic pick beside the final picks: what the simulator found under the load "
              "and why a kinematic pick was or was not kept (w_tip/m the tip width, CR the "
              "contact ratio, the lowest η_v over the duty points, the leakage the weighted "
              "1 − η_v, the ripple the weighted flow-ripple RMS, the score the MCDM score).")
    heads, rows = comparison_rows(run)
    return _section("picks-changed", "From the kinematic picks to the final picks",
                    text + table(heads, rows, "changed-table", left=(0, len(heads) - 1),
                                 wrap=(len(heads) - 1,)), 3)


def _score_sentence(res):
    """The final picks against the kinematic picks on the MCDM score of the simulated
    objectives (one normalisation for all, lower is better; all at the displacement)."""
    final = [v for v in res.get("score_picks") or [] if v is not None]
    kin = [v for v in res.get("score_kinematic_picks") or [] if v is not None]
    if not final or not kin:
        return ""
    worse = sum(v > max(final) for v in kin)
    return (" On the weighted simulated objectives (the MCDM score, lower is better, every "
            "design at the displacement) the final picks score "
            f"{', '.join(num(v, 3) for v in final)} and the kinematic picks "
            f"{num(min(kin), 3)} to {num(max(kin), 3)}: {worse} of {len(kin)} kinematic picks "
            "score worse than every final pick.")


# ----------------------------------------------------------------------------------------
# 5. each pick
# ----------------------------------------------------------------------------------------
_FILES = (("gear.dxf", "gear outline (DXF, mm)"), ("grooves.dxf", "groove layout (DXF, mm)"),
          ("grooves.yaml", "groove layout (polygons)"), ("simulation.yaml", "simulation file"),
          ("loads.json", "loads"), ("requirements.json", "requirement checks"),
          ("map/report.html", "operating map report"), ("map/map.csv", "operating map points"))


def _pick(run, pf, figs, k):
    r = pf.row
    links = [f"<a href='{esc(f'picks/{pf.label}/{name}')}'>{esc(name)}</a> ({esc(what)})"
             for name, what in _FILES if (pf.folder / name).is_file()]
    if pf.groove_dir is not None and (pf.groove_dir / "report.html").is_file():
        links.append(f"<a href='{esc(f'picks/{pf.label}/{pf.groove_dir.name}/report.html')}'>"
                     f"{esc(pf.groove_dir.name)}/report.html</a> (groove campaign report)")
    body = "<p>Files: " + ", ".join(links) + ".</p>" if links else _note(
        f"picks/{pf.label}/ holds none of the pick's files.")
    body += _drawing(pf, figs, k) + _grooves_table(run, pf)
    body += _loads(run, pf) + _map(run, pf, figs, k)
    return _section(f"pick-{k}", f"{pf.label}: {_pick_line(r, label=False)}", body, 3)


def _drawing(pf, figs, k):
    d = pf.drawing
    if not d or not d.get("layouts") or not d.get("gear1"):
        return _note(f"{pf.label}: no drawing.json in its groove campaign folder: no drawing.")
    fig = drawing_figure(d)
    fig.update_layout(title=f"{pf.label}: gear pair and relief grooves on the top bushing [mm]")
    names = list(d["layouts"])
    text = _p("The gear pair at its mesh with the relief grooves on the top bushing (outlet "
              "y > 0; red: delivery groove, blue: suction groove; dotted: the tip circles): "
              + ("baseline, the Section 4.4 overlap grooves; selected-0, the groove "
                 "campaign's layout" + (" (adopted)." if pf.row.get("grooves") == "selected"
                                        else " (not adopted: the pick keeps the baseline).")
                 if "selected-0" in names else
                 "the Section 4.4 overlap grooves only (the groove campaign kept no other "
                 "layout)."))
    return text + figs(fig, f"fig-drawing-{k}")


def _grooves_table(run, pf):
    used = pf.row.get("grooves")
    why = pf.row.get("grooves_reason")
    change = finite(pf.row.get("grooves_rms_change_pct"))
    text = (f"Grooves used by the loads and the map: {used}"
            + (f" ({why})" if isinstance(why, str) and why else "")
            + (f"; weighted flow ripple RMS {change:+.1f} % against the baseline" if change
               is not None else "") + ".")
    out = _p(text + " The requirement checks and the picks table hold the stage 3/4 "
             "judgement (Section 4.4 grooves); the loads and the operating map below use the "
             "grooves named here.")
    if change is not None and change > 0 and used == "selected":
        out += _note(f"The selected layout raises the weighted flow ripple RMS by {change:.1f} % "
                     "over the Section 4.4 baseline, yet the pick uses it (the groove campaign "
                     "confirmed it against its constraints only).")
    g = pf.grooves
    if not g:
        return out
    rows = []
    for i, d in enumerate(run.duty_points):
        for key, label, f in (("flow_ripple_rms_lpm", "flow ripple RMS [L/min]", 1.0),
                              ("flow_ripple_p2p_lpm", "flow ripple p2p [L/min]", 1.0),
                              ("volumetric_efficiency", "η_v [%]", 100.0),
                              ("max_chamber_pressure_bar", "peak chamber pressure [bar]", 1.0)):
            base, sel = finite(g.get(f"baseline_{key}@{i}")), finite(g.get(f"{key}@{i}"))
            if base is None and sel is None:
                continue
            rows.append([esc(duty_label(d)), esc(label), num(base, scale=f),
                         num(sel, scale=f), num(None if not base or sel is None
                                                else 100 * (sel - base) / abs(base), 3)])
    if rows:
        out += table(["duty point", "quantity", "baseline", "selected-0", "change [%]"], rows,
                     f"grooves-table-{pf.label}", left=(0, 1))
    return out


def _loads(run, pf):
    ld = pf.loads
    if not ld:
        return _note(f"{pf.label}: loads.json is missing: no loads.")
    d = run.duty_points[0] if run.duty_points else {}
    rows = [("status", str(ld.get("status")) + (f": {ld.get('reason')}" if ld.get("reason")
                                                 else ""))]
    for key, label, f in (("volumetric_efficiency", "volumetric efficiency η_v [%]", 100.0),
                          ("flow_ripple_rms_lpm", "flow ripple RMS [L/min]", 1.0),
                          ("max_chamber_pressure_bar", "peak chamber pressure [bar]", 1.0),
                          ("revolutions", "revolutions simulated", 1.0)):
        if ld.get(key) is not None:
            rows.append((label, num(ld[key], scale=f)))
    mech = ld.get("mechanics") or {}
    for key, label in (("shaft_torque_Nm", "shaft torque [N m]"),
                       ("ideal_torque_Nm", "ideal torque Δp V / 2π [N m]")):
        if mech.get(key) is not None:
            rows.append((label, num(mech[key])))
    for name, v in (mech.get("bearing_load_max_N") or {}).items():
        rows.append((f"peak bearing load {name.replace('_', ' ')} from pressure and contact "
                     "[N]", num((v[0] ** 2 + v[1] ** 2) ** 0.5)))
    rows += [(a.replace("[um]", "[µm]"), b) for a, b in motion_rows(mech)]
    text = _p(f"Loads on moving journals (micro-motion) at the first duty point "
              f"({duty_label(d)}) with the grooves used (loads.json; {clock(ld.get('seconds'))}"
              "):")
    return text + table(["quantity", "value"], [[esc(a), esc(b)] for a, b in rows],
                        f"loads-table-{pf.label}", left=(0,))


def _map(run, pf, figs, k):
    frame = pf.map
    if frame is None:
        return _note(f"{pf.label}: map/map.csv is missing: no operating map.")
    fig = fig_map(frame, run.duty_points, pf.label)
    cols = [("speed_rpm", "speed [rpm]"), ("delta_p_bar", "pressure rise [bar]"),
            *map_columns(frame)]
    reasons = [r if isinstance(r, str) else "" for r in frame.get("reason", [""] * len(frame))]
    extra = ["status"] + (["reason"] if any(reasons) else [])
    rows = [[num(r.get(c)) for c, _ in cols] + [esc(r.get("status", ""))]
            + ([esc(why)] if any(reasons) else []) for (_, r), why in zip(frame.iterrows(),
                                                                         reasons)]
    tab = table([t for _, t in cols] + extra, rows, f"map-table-{pf.label}",
                left=(len(cols) + 1,))
    if fig is None:
        why = ("one point" if len(frame) == 1 else f"fewer than two simulated points "
               f"({len(frame)} run)")
        return _p(f"Operating map (map/map.csv): {why}, so no map to draw; its values:") + tab
    return (_p("Operating map (map/map.csv): each quantity over speed and pressure rise, "
               "the value written in each cell; the quantities the map run did not compute "
               "or that are zero everywhere are left out.") + figs(fig, f"fig-map-{k}") + tab)


# ----------------------------------------------------------------------------------------
# 6. the search; the appendix; the page
# ----------------------------------------------------------------------------------------
def _search(run, figs):
    res = run.result("search")
    fig = fig_search(run)
    if fig is not None:
        body = _p("The simulated objectives of the designs of each NSGA-II generation of stage "
                  "4 (generation 0: the stage-3 designs that seed it; evaluations.csv), with the "
                  "best design meeting every limit so far (black steps).") + figs(
            fig, "fig-search")
    elif not res:
        body = _note("Stage 4 has not run.")
    elif not res.get("generations"):
        body = _note("Stage 4 ran no generation (search.simulated.generations = 0): no "
                     "progress to draw.")
    else:
        body = _note(f"Stage 4 judged {res.get('designs')} designs, none simulated: no progress "
                     "to draw (their reasons are in evaluations.csv).")
    return _section("stage-search", "Stage 4: the search progress", body)


def _appendix(run):
    text = run.campaign.get("_text") or "(campaign.yaml is missing)"
    book = json.dumps(run.stages, indent=1, default=str)
    return _section("appendix", "Appendix", (
        "<details><summary>The resolved campaign (campaign.yaml)</summary>"
        f"<pre>{esc(text)}</pre></details>"
        "<details><summary>The stage book (stages.json)</summary>"
        f"<pre>{esc(book)}</pre></details>"))


def build_pump_report(run_dir):
    """The report (one self-contained HTML string, plotly.js inline) of the pump campaign
    run folder ``run_dir``; the caller writes it to ``run_dir/report.html``.

    Missing files (a run stopped before its last stage) are named in the page; the sections
    they feed say so instead of drawing.
    """
    run = load_pump_run(run_dir)
    figs = Figures()
    name = run.campaign.get("name") or run.run_dir.name
    req = run.campaign.get("requirements") or {}
    stamp = _dt.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    body = [_answer(run), _picks(run), _cost(run, figs),
            _kinematic(run, figs), _sizing(run), _rerank(run, figs), _changed(run),
            _section("stage-picks", "Stage 5: the picks one by one", "".join(
                _pick(run, pf, figs, k) for k, pf in enumerate(run.picks)) or _note(
                "No pick: stage 5 has not run.")),
            _search(run, figs), _appendix(run)]
    desc = run.campaign.get("description")
    return ("<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
            f"<title>GearOpt pump campaign: {esc(name)}</title>"
            f"<style>{CSS}{PUMP_CSS}</style></head><body>"
            f"<h1>GearOpt pump campaign: {esc(name)}</h1>"
            f"<p class='meta'>Run folder <code>{esc(run.run_dir.name)}</code>, report written "
            f"{esc(stamp)}. A pump of {esc(req.get('displacement_cc'))} cm³/rev at "
            f"{esc('; '.join(duty_label(d) for d in run.duty_points))}, "
            f"{esc(req.get('circuit'))} load, {esc(req.get('fluid'))}.</p>"
            + (_p(desc) if desc else "") + "".join(body) + "</body></html>")
