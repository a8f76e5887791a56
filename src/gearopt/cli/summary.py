"""What the commands print: a short human summary of each answer (at most
:data:`MAX_LINES` lines, the numbers a designer reads first, with their units), or with
``--json`` the JSON record instead. The full record is always in the run folder
(``summary.json``, ``map.json``); the summaries only choose and format.

Nothing here imports numpy or the services: the command modules call these after the work.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

#: the longest summary a command prints
MAX_LINES = 25
#: the label column of the summaries
_WIDTH = 23


def num(value, digits=4):
    """``value`` with ``digits`` significant digits (``-`` for none, ``nan`` kept)."""
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return str(value)
    try:
        v = float(value)
    except (TypeError, ValueError):
        return str(value)
    if not math.isfinite(v):
        return str(v)
    return f"{v:.{digits}g}"


def pct(fraction, digits=2):
    """A fraction as a percentage (``0.8386`` -> ``83.86 %``)."""
    if fraction is None or not isinstance(fraction, (int, float)) or not math.isfinite(fraction):
        return "-"
    value = 100.0 * fraction
    if value and abs(value) < 10.0 ** -digits:            # 4.6e-05 %, not 0.000 %
        return f"{value:.2g} %"
    return f"{value:.{digits}f} %"


def row(label, text):
    """One ``label   text`` line of a summary."""
    return f"  {label:<{_WIDTH}}{text}"


def emit(lines, record, as_json):
    """Print the summary ``lines`` (cut to :data:`MAX_LINES`), or ``record`` as JSON."""
    if as_json:
        print(json.dumps(record, indent=2))
        return
    lines = [ln for ln in lines if ln is not None]
    if len(lines) > MAX_LINES:
        lines = lines[:MAX_LINES - 1] + [f"  ... ({len(lines) - MAX_LINES + 1} more lines "
                                         "in the JSON: --json)"]
    print("\n".join(lines))


def warn(text, kind="warning"):
    """A one-line warning (or ``kind`` note) on stderr: not an error, the command goes on,
    also when nobody reads stderr any more (a closed pipe)."""
    try:
        print(f"gearopt: {kind}: {text}", file=sys.stderr, flush=True)
    except (OSError, ValueError):
        pass


def _files(out, names, present=False):
    """The last line: the folder and its files (with ``present``, only those written)."""
    if present:
        names = [n for n in names if (Path(out) / n.split(" ")[0]).exists()]
    return f"-> {out}: " + ", ".join(names)


# ---- simulate ---------------------------------------------------------------------------

def _bearings(mech):
    """The peak bearing loads, per gear (top / bottom when they differ), in kN."""
    total = mech.get("bearing_load_total_max_N")         # moving gears: contacts included
    peak = mech.get("bearing_load_max_N") or {}
    mags = dict(total) if total else {k: math.hypot(*v) for k, v in peak.items()}
    if not mags:
        return None
    parts = []
    for gear in ("driver", "driven"):
        top, bottom = mags.get(f"{gear}_top"), mags.get(f"{gear}_bottom")
        if top is None or bottom is None:
            continue
        if abs(top - bottom) <= 1e-6 * max(abs(top), 1.0):
            parts.append(f"{gear} {num(top / 1e3)} kN")
        else:
            parts.append(f"{gear} {num(top / 1e3)} / {num(bottom / 1e3)} kN")
    what = "peak per bearing, top / bottom where they differ" + (
        ", contacts included" if total else "")
    return row("bearing loads", ", ".join(parts) + f" ({what})")


def _mechanics_rows(s):
    mech = s.get("mechanics") or {}
    out = []
    if "shaft_torque_Nm" in mech:
        out.append(row("shaft torque", f"{num(mech['shaft_torque_Nm'])} N m (ideal "
                                       f"{num(mech.get('ideal_torque_Nm'))} N m)"))
    axial = tuple(round(a, 3) if isinstance(a, (int, float)) else a       # 1e-13 N: 0
                  for a in (mech.get("axial_force_driver_N"), mech.get("axial_force_driven_N")))
    if any(a for a in axial if a):
        out.append(row("axial force", f"driver {num(axial[0])} N, driven {num(axial[1])} N "
                                      f"(Eq 262: {num(mech.get('eq262_axial_force_N'))} N)"))
    out.append(_bearings(mech))
    if "eccentricity_ratio_max" in mech:
        out.append(row("journals", f"eccentricity ratio up to "
                                   f"{num(mech['eccentricity_ratio_max'], 3)}, min film "
                                   f"{num(mech.get('min_film_thickness_um'), 3)} um, min tip "
                                   f"gap {num(mech.get('min_tip_gap_um'), 3)} um, casing "
                                   f"contact {pct(mech.get('casing_contact_fraction'), 1)}"))
    lat = s.get("lateral") or {}
    if lat:
        films = lat.get("min_film_um") or {}
        low = min(films.values()) if films else None
        out.append(row("lateral films", f"axial load driver "
                                        f"{num(lat.get('axial_total_driver_N'))} N, driven "
                                        f"{num(lat.get('axial_total_driven_N'))} N, min film "
                                        f"{num(low, 3)} um"
                                        f"{'' if lat.get('film_ok', True) else ' (BELOW LIMIT)'}"
                                        f", torque loss {num(lat.get('film_torque_loss_Nm'))} N m"))
    return out


def _deficit(s):
    budget = s.get("deficit_budget") or {}
    if "deficit" not in budget:
        return None
    parts = [f"{k.replace('_', '-')} {100.0 * budget[k]:.2f}"
             for k in ("carry_over", "compression", "leakage", "filling", "unsteady")
             if isinstance(budget.get(k), (int, float)) and abs(budget[k]) >= 5e-5]
    return row("flow deficit", f"{pct(budget['deficit'])} of the kinematic flow: "
                               + ", ".join(parts) + " %")


def simulate_lines(s, out):
    """The summary of ``gearopt simulate``'s ``summary.json`` record ``s``."""
    inputs = s.get("inputs") or {}
    name = inputs.get("name")
    head = s["design"] + (f" ({name})" if name and name != s["design"] else "")
    periodic = s.get("periodic", True)
    lines = [
        f"gearopt simulate: {head}, {s.get('family')}, {s.get('teeth')} teeth, "
        f"{s.get('circuit')}, {num(s.get('speed_rpm'))} rpm, {num(s.get('delta_p_bar'))} bar "
        f"rise, {s.get('fluid')}, grooves {s.get('grooves')}",
        row("geometry", f"{s.get('steps')} steps/rev, displacement "
                        f"{num(s.get('displacement_cc_rev'))} cm^3/rev, centre distance "
                        f"{num(s.get('center_distance_mm'))} mm, casing radius "
                        f"{num(s.get('casing_radius_mm'))} mm, leakage "
                        f"{'on' if s.get('leakage') else 'off'}"),
        row("volumetric efficiency", pct(s.get("volumetric_efficiency"))),
        row("mean flow", f"{num(s.get('mean_outlet_flow_lpm'))} L/min delivered, "
                         f"{num(s.get('mean_inlet_flow_lpm'))} L/min inlet, "
                         f"{num(s.get('kinematic_mean_flow_lpm'))} L/min kinematic"),
        row("flow ripple", f"{num(s.get('flow_ripple_p2p_lpm'))} L/min p-p, "
                           f"{num(s.get('flow_ripple_rms_lpm'))} L/min RMS (period "
                           f"{s.get('ripple_fundamental_order')}/rev, largest harmonic "
                           f"{s.get('ripple_dominant_order')}/rev)"),
        row("pressure ripple", f"{num(s.get('pressure_ripple_p2p_bar'))} bar p-p, delivery "
                               f"mean {num(s.get('mean_delivery_pressure_bar'))} bar abs"),
        row("chamber pressure", f"peak {num(s.get('max_chamber_pressure_bar'))} bar, min "
                                f"{num(s.get('min_chamber_pressure_bar'))} bar abs, gas "
                                f"fraction up to {pct(s.get('max_gas_volume_fraction'), 1)}"),
        *_mechanics_rows(s),
        _deficit(s),
        row("revolutions", f"{s.get('revolutions')}, "
                           f"{'periodic' if periodic else 'NOT PERIODIC (see the warning)'}, "
                           f"{num(s.get('seconds_per_revolution'), 3)} s each, mass balance "
                           f"{num(s.get('mass_balance_error'), 2)}"),
        row("time", ("geometry reused" if s.get("geometry_reused") else
                     f"chamber model {num(s.get('geometry_seconds'), 3)} s")
            + f", simulation {num(s.get('simulation_seconds'), 3)} s"),
        _files(out, ["summary.json (every number)", "timeseries.parquet", "history.csv",
                     "report.html", "simulation.yaml"]),
    ]
    return [ln for ln in lines if ln is not None]


# ---- ripple -----------------------------------------------------------------------------

def _harmonics(harm, n=3):
    """The ``n`` largest harmonics of the total ripple: ``order 22: 0.48 L/min``."""
    orders, amps = harm.get("order_per_rev") or [], harm.get("total_amp_lpm") or []
    if not orders or not amps:
        return None
    top = max(amps)
    big = sorted(((a, o) for o, a in zip(orders, amps) if a > 1e-6 * top), reverse=True)[:n]
    return row("largest harmonics", ", ".join(f"{o}/rev {num(a, 3)} L/min" for a, o in big)
               + " (total)")


def _validation_rows(v):
    if not v:
        return []
    if v.get("validation_failed"):
        return [row("validation", f"failed: {v['validation_failed']}")]
    return [row("validation", f"simulated {num(v.get('simulated_p2p_lpm'))} L/min p-p, "
                              f"{num(v.get('simulated_rms_lpm'))} L/min RMS; superposition "
                              f"RMS error {pct(v.get('superposition_rms_error'), 1)}"),
            row("", f"fitted R1 {num(v.get('r1_fitted_pa_s_m3'))} Pa s/m^3, shift "
                    f"{num(v.get('r1_fitted_shift_deg'), 3)} deg")]


def _impedance_rows(imp):
    if not imp:
        return []
    out = [row("impedance study", f"{imp.get('simulations')} simulations, "
                                  f"{num(imp.get('study_seconds'), 3)} s")]
    for label, rec in (imp.get("configurations") or {}).items():
        if rec.get("failed"):
            out.append(row(f"  {label}", f"failed: {rec['failed']}"))
            continue
        mags = rec.get("impedance_mag") or []
        out.append(row(f"  {label}", f"S2 RMS VT {num(rec.get('s2_vt_rms_lpm'))}, RT "
                                     f"{num(rec.get('s2_rt_rms_lpm'))} L/min"
                       + (f", |Z| first order {num(mags[0], 3)}" if mags else "")))
    return out


def ripple_lines(s, out):
    """The summary of ``gearopt ripple``'s ``summary.json`` record ``s``."""
    el = s.get("circuit_elements") or {}
    onsets = ", ".join(num(v) for v in s.get("pressurization_onsets_deg") or [])
    pre = ", ".join(num(v) for v in s.get("prepressure_bar") or [])
    lines = [
        f"gearopt ripple: {s.get('design')}, {s.get('teeth')} teeth, {s.get('circuit')}, "
        f"{num(s.get('speed_rpm'))} rpm, {num(s.get('delta_p_bar'))} bar rise, grooves "
        f"{s.get('grooves')}, S2 {s.get('s2_form')}",
        row("S1 kinematic", f"{num(s.get('s1_p2p_lpm'))} L/min p-p, "
                            f"{num(s.get('s1_rms_lpm'))} L/min RMS ({s.get('s1_source')})"),
        row("S2 pressurization", f"{num(s.get('s2_p2p_lpm'))} L/min p-p, "
                                 f"{num(s.get('s2_rms_lpm'))} L/min RMS, mean "
                                 f"{num(s.get('s2_mean_lpm'))} L/min (Eq 270: "
                                 f"{num(s.get('eq270_mean_lpm'))})"),
        row("total S1 + S2", f"{num(s.get('total_p2p_lpm'))} L/min p-p, "
                             f"{num(s.get('total_rms_lpm'))} L/min RMS"),
        _harmonics(s.get("harmonics") or {}),
        row("time constants", f"tau1 {num(_us(s.get('tau1_s')))} us, tau2 "
                              f"{num(_us(s.get('tau2_s')))} us; R1 "
                              f"{num(s.get('r1_pa_s_m3'))} Pa s/m^3"),
        row("pressurization", f"onsets {onsets} deg, phase delay "
                              f"{num(s.get('phase_delay_deg'))} deg, prepressure {pre} bar"),
        row("circuit", f"pump capacitance {num(_mm3_bar(el.get('pump_capacitance_m3_per_pa')))} "
                       "mm^3/bar, "
                       f"port resistance {num(el.get('port_resistance_pa_s_m3'))} Pa s/m^3, "
                       f"space {num(el.get('space_volume_cm3'))} cm^3"),
        *_validation_rows(s.get("validation")),
        *_impedance_rows(s.get("impedance")),
        row("time", f"{num(s.get('seconds'), 3)} s"),
        _files(out, ["summary.json (every number)", "harmonics.csv", "series.parquet",
                     "report.html"]),
    ]
    return [ln for ln in lines if ln is not None]


def _us(seconds):
    return None if seconds is None else seconds * 1e6


def _mm3_bar(m3_per_pa):
    return None if m3_per_pa is None else m3_per_pa * 1e9 * 1e5


# ---- geometry, map ----------------------------------------------------------------------

def geometry_lines(s, out):
    """The summary of ``gearopt geometry``'s ``summary.json`` record ``s`` (cc/rev)."""
    head = (f"gearopt geometry: {s.get('design')}, {s.get('teeth')} teeth, "
            f"{s.get('contact_mode')} at {num(s.get('center_distance_mm'))} mm, "
            f"{s.get('steps')} steps/rev")
    lines = [head,
             row("mean flow", f"{num(s.get('mean_flow_numerical'))} cm^3/rev numerical, "
                              f"{num(s.get('mean_flow_analytical'))} analytical"),
             row("flow peak-to-peak", f"{num(s.get('peak_to_peak_numerical'))} cm^3/rev "
                                      f"numerical, {num(s.get('peak_to_peak_analytical'))} "
                                      "analytical"),
             row("non-uniformity", f"{pct(s.get('non_uniformity_numerical'), 3)} numerical, "
                                   f"{pct(s.get('non_uniformity_analytical'), 3)} analytical"),
             row("ripple", f"RMS {num(s.get('ripple_rms_numerical'))} cm^3/rev, period "
                           f"{s.get('ripple_fundamental_order')}/rev, largest harmonic "
                           f"{s.get('ripple_dominant_order')}/rev"),
             row("area conservation", f"error {num(s.get('area_conservation_error'), 2)}")]
    if "helix_contact_ratio" in s:
        lines.append(row("helix contact ratio", num(s["helix_contact_ratio"])))
    lines += [row("time", f"{num(s.get('seconds'), 3)} s"),
              _files(out, ["summary.json", "geometry.npz", "flow.csv", "geometry.html"],
                           present=True)]
    return lines


#: the grids of the map summary: key, title, scale
MAP_GRIDS = (("volumetric_efficiency", "eta_v [%]", 100.0),
             ("flow_ripple_p2p_lpm", "Q p-p [L/min]", 1.0),
             ("max_chamber_pressure_bar", "p max [bar]", 1.0))


def _grid(rows, key, title, scale, speeds, rises):
    cell = {(r["speed_rpm"], r["delta_p_bar"]): r for r in rows}
    lines = [f"  {title:>14} | " + " ".join(f"{p:>8g}" for p in rises) + "  (bar rise)"]
    for sp in speeds:
        vals = []
        for p in rises:
            r = cell.get((sp, p), {})
            v = r.get(key)
            ok = r.get("status") == "ok" and isinstance(v, (int, float)) and math.isfinite(v)
            vals.append(f"{scale * v:>8.4g}" if ok else f"{'x':>8}")
        lines.append(f"  {sp:>10g} rpm | " + " ".join(vals))
    return lines


def map_lines(rows, info, out):
    """The summary of ``gearopt map``: the counts, then as many of :data:`MAP_GRIDS` as fit
    in :data:`MAX_LINES` (a row per speed, a column per pressure rise; failed points ``x``)."""
    speeds = sorted({r["speed_rpm"] for r in rows})
    rises = sorted({r["delta_p_bar"] for r in rows})
    lines = [f"gearopt map: {info.get('points')} points ({info.get('simulated')} simulated, "
             f"{info.get('reused')} reused, {info.get('failed')} failed) in "
             f"{num(info.get('total_seconds'), 3)} s"]
    room = MAX_LINES - 2
    shown = speeds[:room - 2]
    for key, title, scale in MAP_GRIDS:
        grid = _grid(rows, key, title, scale, shown, rises)
        if len(grid) > room:
            break
        lines += grid
        room -= len(grid)
    if len(shown) < len(speeds):
        lines.append(f"  ... {len(speeds) - len(shown)} more speeds in map.csv")
    lines.append(_files(out, ["map.csv (every point)", "map.json", "report.html"]))
    return lines


# ---- evaluate ---------------------------------------------------------------------------

def _is_margin(key):
    return key == "bc" or (key.startswith("eq") and key[2:3].isdigit())


def _constraints(rec):
    margins = {k: v for k, v in rec.items() if _is_margin(k) and isinstance(v, (int, float))}
    if not margins:
        return None
    broken = {k: v for k, v in margins.items() if v > 0}
    if broken:
        return row("constraints", f"{len(broken)} of {len(margins)} violated: "
                   + ", ".join(f"{k} {num(v)}" for k, v in broken.items()))
    close = sorted(margins.items(), key=lambda kv: -kv[1])[:3]
    return row("constraints", f"all {len(margins)} met (margin <= 0); closest "
               + ", ".join(f"{k} {num(v)}" for k, v in close))


def evaluate_lines(rec):
    """The summary of ``gearopt evaluate DESIGN``: an involute pair's headline numbers, the
    constraint margins in one line; the other families' few metrics as they are."""
    state = "feasible" if rec.get("feasible") else "NOT feasible"
    lines = [f"gearopt evaluate: {rec.get('name')}, {rec.get('family', 'involute')}, "
             f"{rec.get('teeth')} teeth: {state}"]
    for reason in rec.get("reasons") or []:
        lines.append(f"  - {reason}")
    if "of2" not in rec or "contact_ratio" not in rec:          # cchgp, cosine: few keys
        skip = {"name", "family", "teeth", "feasible", "reasons"}
        keys = [k for k in rec if k not in skip]
        width = max((len(k) for k in keys), default=0) + 2
        lines += [f"  {k:<{width}}{num(rec[k], 6)}" for k in keys]
        return lines
    r = rec.get
    lines += [
        row("OF1 non-uniformity", f"{num(r('of1'))} ({pct(r('of1'), 3)} of the mean flow)"),
        row("OF2 volume ratio", num(r("of2"))),
        row("displacement", f"{num(r('displacement_cc_rev'), 6)} cm^3/rev"),
        row("contact ratio", f"{num(r('contact_ratio'))} (operating "
                             f"{num(r('contact_ratio_operating'))}, helix "
                             f"{num(r('helix_contact_ratio'))}, total "
                             f"{num(r('total_contact_ratio'))})"),
        row("tip width", f"{num(r('tip_width'))} module, {num(r('tip_width_mm'))} mm"),
        row("backlash", f"check BC {num(r('backlash_check'))}, {num(r('backlash_mm'), 3)} mm"),
        row("centre distance", f"{num(r('center_distance_mm'), 6)} mm, "
                               f"{r('contact_mode')} (dual flank at "
                               f"{num(r('center_distance_dual_flank_mm'), 6)} mm)"),
        row("OF1 at operating a", num(r("non_uniformity_operating"))),
        row("radii [module]", f"outer {num(r('outer_radius'))}, root {num(r('root_radius'))}, "
                              f"undercut drive {num(r('r_uc_drive'))} / coast "
                              f"{num(r('r_uc_coast'))}, root clearance "
                              f"{num(r('root_clearance'))}"),
        row("helix rotation", f"{num(r('helix_rotation_deg'))} deg"),
        _constraints(rec),
    ]
    return [ln for ln in lines if ln is not None]
