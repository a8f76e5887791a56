"""Tables of the pump campaign report (:mod:`gearopt.reports.pump`): the requirements against
the picks, the picks, the limits no design meets and the kinematic picks beside the final
ones. Numbers are formatted here (:func:`num`); every table sits in a horizontally scrolling
wrapper so that none is wider than the page."""

from __future__ import annotations

import math

from gearopt.reports.html import esc
from gearopt.reports.pump_data import finite, point_columns
from gearopt.reports.pump_figures import duty_label

__all__ = ["PICK_ROWS", "answer_rows", "comparison_rows", "front_rows", "num", "pick_rows",
           "status_rows", "table", "unmet_everywhere"]

_SUPER = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")

#: the rows of the picks table: (selected.csv column, label, factor); ``@`` columns expand
#: to one row per duty point
PICK_ROWS = (("teeth", "teeth z", 1.0), ("module_mm", "module m [mm]", 1.0),
             ("width_mm", "face width b [mm]", 1.0),
             ("outer_diameter_mm", "tip circle diameter d_a [mm]", 1.0),
             ("tip_land_mm", "tip land [mm]", 1.0),
             ("tip_width", "tip width w_tip/m [module units]", 1.0),
             ("contact_ratio", "contact ratio [-]", 1.0),
             ("of1", "kinematic OF1 = δ/Q_mean [%]", 100.0),
             ("leakage", "leakage: weighted 1 − η_v [%]", 100.0),
             ("flow_ripple_rms_lpm", "flow ripple RMS, weighted [L/min]", 1.0),
             ("max_chamber_pressure_bar", "peak chamber pressure [bar]", 1.0),
             ("bearing_load_max_N", "peak bearing load [N]", 1.0),
             ("volumetric_efficiency@", "η_v at {duty} [%]", 100.0),
             ("score", "MCDM score (lower is better)", 1.0),
             ("grooves", "relief grooves", 1.0),
             ("grooves_rms_change_pct", "grooves: flow ripple RMS change against the "
                                        "Section 4.4 baseline [%]", 1.0),
             ("loads_status", "loads on moving journals", 1.0),
             ("eccentricity_ratio_max", "largest journal eccentricity ratio e/C [-]", 1.0),
             ("min_tip_gap_um", "smallest tip gap [µm]", 1.0),
             ("map_ok", "operating map: points simulated / run", 1.0),
             ("meets_requirements", "meets every requirement", 1.0))


def num(v, digits=4, scale=1.0):
    """A number for a table: ``digits`` significant digits, thousands grouped by thin spaces
    from 10^digits on, values below 10⁻⁴ as ``1.5×10⁻⁷``; ``–`` when missing; booleans as
    yes/no."""
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, str):
        return esc(v)
    f = finite(v)
    if f is None:
        return "–"
    f *= scale
    a = abs(f)
    if a >= 10.0 ** digits:
        return f"{f:,.0f}".replace(",", "\u202f")
    if 0.0 < a < 1e-4:
        e = math.floor(math.log10(a))
        return f"{f / 10.0 ** e:.{max(digits - 2, 1)}f}×10{str(e).translate(_SUPER)}"
    return f"{f:.{digits}g}"


def table(heads, rows, tid=None, left=(), wrap=()):
    """An HTML table (cells already HTML) in a scrolling wrapper; columns ``left`` are
    left-aligned, columns ``wrap`` (and long left-aligned cells) wrap."""
    def cell(tag, j, v):
        cls = " class='l'" if j in left else ""
        if tag == "td" and (j in wrap or (j in left and len(str(v)) > 60)):
            cls = " class='text'"
        return f"<{tag}{cls}>{v}</{tag}>"

    tid = f" id='{esc(tid)}'" if tid else ""
    head = "".join(cell("th", j, esc(h)) for j, h in enumerate(heads))
    body = "".join("<tr>" + "".join(cell("td", j, v) for j, v in enumerate(r)) + "</tr>"
                   for r in rows)
    return (f"<div class='wide'><table class='summary'{tid}><thead><tr>{head}</tr></thead>"
            f"<tbody>{body}</tbody></table></div>")


def _met(met, by=None, unit="", scale=1.0):
    if met is None:
        return "–"
    word = "<span class='met'>met</span>" if met else "<span class='unmet'>not met</span>"
    b = finite(by)
    if b is None:
        return word
    return f"{word} (by {'+' if b >= 0 else '−'}{num(abs(b), 3, scale)}{unit})"


# ----------------------------------------------------------------------------------------
# the requirements against the picks
# ----------------------------------------------------------------------------------------
#: the limit rows: (campaign key, label, kind, unit, the value's selected.csv column or the
#: requirements.json entry)
LIMIT_ROWS = (
    ("min_volumetric_efficiency", "volumetric efficiency η_v, at every duty point", "min",
     "%", "json"),
    ("max_chamber_pressure_bar", "peak chamber pressure", "max", "bar", "json"),
    ("min_chamber_pressure_bar", "lowest chamber pressure", "min", "bar", "json"),
    ("max_bearing_load_N", "peak bearing load", "max", "N", "json"),
    ("max_outer_diameter_mm", "tip circle diameter d_a", "max", "mm", "outer_diameter_mm"),
    ("face_width_mm", "face width b", "range", "mm", "width_mm"),
    ("min_tip_land_mm", "tip land", "min", "mm", "json"),
    ("module_mm", "module m", "range", "mm", "module_mm"),
)


def _limit_text(kind, limit, unit):
    if kind == "range":
        return f"{num(limit[0])} … {num(limit[1])} {unit}" if limit else "no limit"
    if limit in (None, 0.0):
        return "no limit"
    f = 100.0 if unit == "%" else 1.0
    return f"{'≥' if kind == 'min' else '≤'} {num(limit, scale=f)} {unit}"


def _limit_cells(pick, key, kind, unit, source, limit):
    """``[value, met]`` cells of one pick and one limit."""
    checks = {c.get("requirement"): c for c in pick.requirements}
    f = 100.0 if unit == "%" else 1.0
    by_unit = " pt" if unit == "%" else f" {unit}"
    if source == "json":
        c = checks.get(key)
        if c is None:
            return ["–", "–"]
        met = c.get("met") if c.get("limit") is not None else None
        value = f"{num(c.get('value'), scale=f)} {unit}" if finite(c.get("value")) is not None \
            else "–"
        return [value, _met(met, c.get("by"), by_unit, f) if met is not None
                else "– (no limit)"]
    v = finite(pick.row.get(source))
    if v is None:
        return ["–", "–"]
    if kind == "range":
        if not limit:
            return [f"{num(v)} {unit}", "– (no limit)"]
        by = min(v - limit[0], limit[1] - v)
    elif limit in (None, 0.0):
        return [f"{num(v)} {unit}", "– (no limit)"]
    else:
        by = limit - v
    return [f"{num(v)} {unit}", _met(by >= -1e-9 * max(1.0, abs(v)), by, by_unit)]


def answer_rows(run, req):
    """``(headers, rows)`` of the requirements table: the displacement, the duty points, the
    circuit and fluid and every limit, with each pick's value and whether it meets it."""
    picks = run.picks
    heads = ["requirement", "required"] + [f"{p.label} (z = {p.row.get('teeth')})"
                                           for p in picks]
    rows = []
    env = [{c.get("requirement", ""): c for c in p.requirements} for p in picks]
    cells = []
    for p, e in zip(picks, env):
        c = next((v for k, v in e.items() if k.startswith("displacement")), None)
        cells += [f"sized: m {num(p.row.get('module_mm'))} mm, b {num(p.row.get('width_mm'))} "
                  "mm", _met(c.get("met")) if c else "–"]
    rows.append(["displacement (within the envelope)",
                 f"{num(req.get('displacement_cc'))} cm³/rev", *_pairs(cells)])
    for i, d in enumerate(run.duty_points):
        cells = []
        for p in picks:
            eta = finite(p.row.get(f"volumetric_efficiency@{i}"))
            rms = finite(p.row.get(f"flow_ripple_rms_lpm@{i}"))
            cells += [f"η_v {num(eta, scale=100.0)} %, ripple RMS {num(rms)} L/min",
                      "simulated" if eta is not None else "not simulated"]
        rows.append([f"duty point {i + 1}",
                     esc(f"{duty_label(d)}, inlet {d.get('inlet_bar', 1.0):g} bar, weight "
                         f"{d.get('weight', 1.0):g}"), *_pairs(cells)])
    rows.append(["circuit and fluid", esc(f"{req.get('circuit')} load, {req.get('fluid')}"),
                 *(["simulated with them"] * len(picks))])
    limits = run.limits
    for key, label, kind, unit, source in LIMIT_ROWS:
        limit = limits.get(key)
        cells = []
        for p in picks:
            cells += _limit_cells(p, key, kind, unit, source, limit)
        rows.append([f"{esc(label)} <span class='key'>{esc(key)}</span>",
                     esc(_limit_text(kind, limit, unit)), *_pairs(cells)])
    cells = []
    for e in env:
        c = e.get("the kinematic constraints")
        cells += ["", _met(c.get("met")) if c else "–"]
    rows.append(["the kinematic constraints (stage 1)", "all met", *_pairs(cells)])
    return heads, rows


def _pairs(cells):
    """``[value, met, value, met, ...]`` as one cell per pick: the value over the verdict."""
    return [f"{v}<br>{m}" if v and m not in ("–", "") else (v or m)
            for v, m in zip(cells[::2], cells[1::2])]


#: the limits no design may meet: (margin, campaign key, record column, reduce, factor, unit)
UNMET_VALUES = (("volumetric_efficiency", "min_volumetric_efficiency", "volumetric_efficiency",
                 "min", 100.0, "%"),
                ("max_chamber_pressure", "max_chamber_pressure_bar", "max_chamber_pressure_bar",
                 "max", 1.0, "bar"),
                ("min_chamber_pressure", "min_chamber_pressure_bar", "min_chamber_pressure_bar",
                 "min", 1.0, "bar"),
                ("bearing_load", "max_bearing_load_N", "bearing_load_max_N", "max", 1.0, "N"),
                ("tip_land", "min_tip_land_mm", "tip_land_mm", None, 1.0, "mm"),
                ("envelope", "displacement within the envelope", None, None, 1.0, ""),
                ("kinematic", "the kinematic constraints", None, None, 1.0, ""),
                ("simulated", "a periodic simulation", None, None, 1.0, ""))


def _worst(frame, col, how):
    """Per design, the worst of its duty points' ``col@i`` (``how``: min or max)."""
    cols = [c for _, c in point_columns(frame, col)]
    if not cols:
        return None
    sub = frame[cols]
    return sub.min(axis=1) if how == "min" else sub.max(axis=1)


def unmet_everywhere(run):
    """``(headers, rows)``: each limit that no judged design meets, the closest design's value
    and its shortfall (``evaluations.csv`` margins: <= 0 met, 1000 not judged)."""
    ev = run.evaluations
    rows = []
    for margin, key, col, how, f, unit in UNMET_VALUES:
        mc = f"margin_{margin}"
        if mc not in ev.columns:
            continue
        m = ev[mc].astype(float)
        judged = m < 1e3 - 1e-9
        if not judged.any() or (m[judged] <= 0.0).any():
            continue
        best = m[judged].idxmin()
        limit = run.limits.get(key)
        value = by = "–"
        if col is not None:
            vals = ev[col] if how is None else _worst(ev, col, how)
            if vals is not None and finite(vals[best]) is not None and finite(limit):
                v = float(vals[best])
                value = f"{num(v, scale=f)} {unit}"
                short = (limit - v) if how in ("min", None) else (v - limit)
                by = f"{num(short, 3, f)} {'pt' if unit == '%' else unit}"
        rows.append([esc(key), esc(_limit_text("min" if how in ("min", None) else "max",
                                               limit, unit)) if finite(limit) else "–",
                     value, esc(f"{by} ({100 * m[best]:.3g} % of the limit); design "
                                f"{ev.at[best, 'key']} (z = {ev.at[best, 'teeth']})")])
    return ["limit", "required", "closest design", "short by"], rows


# ----------------------------------------------------------------------------------------
# the picks and the kinematic picks
# ----------------------------------------------------------------------------------------
def pick_rows(run):
    """``(headers, rows)`` of the picks table: one row per quantity, one column per pick."""
    picks = run.picks
    heads = ["quantity"] + [f"{p.label} (z = {p.row.get('teeth')})" for p in picks]
    rows = []
    for col, label, f in PICK_ROWS:
        if col.endswith("@"):
            for i, d in enumerate(run.duty_points):
                rows.append([esc(label.format(duty=duty_label(d)))]
                            + [num(p.row.get(f"{col}{i}"), scale=f) for p in picks])
            continue
        if col == "map_ok":
            rows.append([esc(label)] + [f"{num(p.row.get('map_ok'))} / "
                                        f"{num(p.row.get('map_points'))}" for p in picks])
            continue
        if all(p.row.get(col) is None for p in picks):
            continue
        digits = 0 if col == "teeth" else 4
        rows.append([esc(label)] + [_cell(p.row.get(col), f, digits) for p in picks])
    return heads, rows


def _cell(v, f, digits):
    if isinstance(v, (bool, str)) or finite(v) is None:
        return num(v) if not (isinstance(v, float) and math.isnan(v)) else "–"
    return str(int(v)) if digits == 0 else num(v, scale=f)


def _miss(r, margin, limits):
    """``min_volumetric_efficiency: 23 % against ≥ 75 %`` for a limit a record misses."""
    spec = next((u for u in UNMET_VALUES if u[0] == margin), None)
    if spec is None:
        return f"{margin} (by {100 * r[f'margin_{margin}']:.3g} % of the limit)"
    _, key, col, how, f, unit = spec
    limit = limits.get(key)
    vals = [r.get(col)] if how is None else [v for k, v in r.items()
                                             if str(k).startswith(f"{col}@")]
    vals = [v for v in map(finite, vals) if v is not None]
    if col is None or not vals or finite(limit) is None:
        return key
    v = min(vals) if how in ("min", None) else max(vals)
    return (f"{key}: {num(v, 3, f)} {unit} against "
            f"{_limit_text('min' if how in ('min', None) else 'max', limit, unit)}")


def _why(r, picks, ev, limits):
    """Why the kinematic pick ``r`` (an evaluations.csv row) was or was not kept."""
    key = r.get("key")
    if key in picks:
        return f"kept as {picks[key]}"
    if r.get("status") != "ok":
        return f"{r.get('status')}: {r.get('reason')}"
    if not r.get("feasible"):
        missed = [k[len("margin_"):] for k, v in r.items()
                  if str(k).startswith("margin_") and finite(v) is not None and v > 0]
        return "misses " + "; ".join(_miss(r, m, limits) for m in missed)
    if not r.get("on_front"):
        return "meets every limit but another simulated design dominates it"
    best = ev[ev["key"].isin(list(picks))]["score"].min() if "score" in ev else None
    return (f"on the simulated front; MCDM score {num(r.get('score'), 3)} against "
            f"{num(best, 3)} of the picks")


def front_rows(run):
    """``(headers, rows)``: the designs of the simulated front by MCDM score, the picks named."""
    ev = run.evaluations
    heads = ["design", "z", "stage", "leakage [%]", "flow ripple RMS [L/min]",
             "peak chamber pressure [bar]", "peak bearing load [N]", "MCDM score", "pick"]
    if ev.empty or "on_front" not in ev.columns:
        return heads, []
    picks = {k: p.label for k, p in zip(run.result("picks").get("picks") or [], run.picks)}
    front = ev[ev["on_front"]]
    if "score" in front.columns:
        front = front.sort_values("score", kind="stable")
    rows = []
    for _, r in front.iterrows():
        stage = f"{r.get('stage')} g{r.get('generation')}" if r.get("stage") == "search" \
            else str(r.get("stage"))
        rows.append([esc(r["key"]), esc(r.get("teeth")), esc(stage),
                     num(r.get("leakage"), scale=100.0), num(r.get("flow_ripple_rms_lpm")),
                     num(r.get("max_chamber_pressure_bar")), num(r.get("bearing_load_max_N")),
                     num(r.get("score"), 3), esc(picks.get(r["key"], ""))])
    return heads, rows


def status_rows(run):
    """``(headers, rows)``: the judged designs of stages 3 and 4 by what the judgement found."""
    ev = run.evaluations
    heads = ["stage", "judged", "meet every limit", "simulated, miss a limit",
             "rejected before simulation", "simulation failed"]
    if ev.empty or not {"stage", "status", "feasible"} <= set(ev.columns):
        return heads, []
    rows = []
    for stage in ("rerank", "search"):
        g = ev[ev["stage"] == stage]
        if g.empty:
            continue
        ok = g["status"] == "ok"
        rows.append([esc(stage), esc(len(g)), esc(int((ok & g["feasible"]).sum())),
                     esc(int((ok & ~g["feasible"]).sum())),
                     esc(int((g["status"] == "infeasible").sum())),
                     esc(int((~ok & (g["status"] != "infeasible")).sum()))])
    return heads, rows


def comparison_rows(run):
    """``(headers, rows)``: each kinematic pick beside the final picks on tip width, tip land,
    contact ratio, OF1, the simulated η_v, leakage and ripple and the MCDM score of the
    simulated objectives (the same normalisation for all: a kinematic pick's higher score is
    what it loses against the final picks at equal displacement), with why it was (not)
    kept."""
    ev = run.evaluations
    picks = {k: p.label for k, p in zip(run.result("picks").get("picks") or [], run.picks)}
    heads = ["design", "z", "w_tip/m", "tip land [mm]", "CR", "OF1 [%]", "lowest η_v [%]",
             "leakage [%]", "ripple RMS [L/min]", "score", "status", "outcome"]
    if ev.empty or "key" not in ev.columns:
        return heads, []
    eta = _worst(ev, "volumetric_efficiency", "min")
    rows = []
    kin = ev[ev["kinematic_pick"]] if "kinematic_pick" in ev.columns else ev.iloc[0:0]
    fin = ev[ev["key"].isin(list(picks)) & ~ev["key"].isin(list(kin["key"]))]
    for role, frame in (("kinematic pick", kin), ("final pick", fin)):
        for idx, r in frame.iterrows():
            r = r.to_dict()
            name = (f"{role} {r['key']}" if role == "kinematic pick"
                    else f"{picks[r['key']]} ({r['key']})")
            outcome = (_why(r, picks, ev, run.limits) if role == "kinematic pick"
                       else "chosen in stage 5 (not a kinematic pick)")
            rows.append([esc(name), esc(r.get("teeth")), num(r.get("tip_width"), 3),
                         num(r.get("tip_land_mm"), 3), num(r.get("contact_ratio"), 3),
                         num(r.get("of1"), 3, 100.0),
                         num(eta[idx] if eta is not None else None, 3, 100.0),
                         num(r.get("leakage"), 3, 100.0), num(r.get("flow_ripple_rms_lpm"), 3),
                         num(r.get("score"), 3), esc(r.get("status")), esc(outcome)])
    return heads, rows
