"""The simulation workflow shared by ``gearopt simulate`` and :func:`gearopt.api.simulate_design`:
reading a design or simulation file, command-line overrides, building (or reusing) the geometry
table, running the simulator and writing the run folder (every file atomically)."""


from __future__ import annotations

import copy
import json
import math
import time
from pathlib import Path

import numpy as np
from pydantic import ValidationError

from gearmodel.chambers import table as gt
from gearmodel.data.design_files import parameter_set_names
from gearmodel.data.validation import (
    check_keys,
    check_values,
    format_validation_error,
    json_ready,
    read_yaml,
    value_problem,
)
from gearmodel.errors import GearModelError
from gearmodel.grooves.openings import backflow_openings, lateral_openings
from gearmodel.lubrication.films import FACES
from gearmodel.mechanics.centre import centre_distances
from gearmodel.mechanics.gear_loads import gear_loads, mechanics_summary
from gearmodel.mechanics.micromotion import dual_flank_distance
from gearmodel.simulation.inputs import Conditions, Physics, Pump
from gearmodel.simulation.motion import motion_summary
from gearmodel.simulation.solver import fluid_table_limit, simulate
from gearmodel.units import BAR, MM
from gearmodel.units import LPM_PER_M3S as LPM
from gearopt.errors import InputError
from gearopt.inputs.simulation import SimulationFile, is_simulation_data, validate
from gearopt.inputs.simulation_si import first_line, load_table, prepare, to_si
from gearopt.inputs.table_record import check_table, stamp
from gearopt.reports.mechanics import casing_views
from gearopt.reports.simulation import build_report
from gearopt.storage.atomic import atomic_path, check_out, write_text
from gearopt.storage.execution import check_n_jobs, processes


def run_errors():
    """What a simulation of one design or operating point may raise that makes that run a
    failure with a reason (inside a map, a verification or a study), not a crash: input
    refused by the simulator, a failed integration, a chamber geometry shapely cannot build."""
    from shapely.errors import ShapelyError

    return (GearModelError, InputError, ValueError, FloatingPointError, np.linalg.LinAlgError,
            ShapelyError)


#: command-line option -> key path in the simulation file
OVERRIDES = {
    "speed_rpm": ("operating_point", "speed_rpm"),
    "delta_p_bar": ("operating_point", "delta_p_bar"),
    "inlet_bar": ("operating_point", "inlet_bar"),
    "circuit": ("circuit",),
    "center_distance_mm": ("geometry", "center_distance_mm"),
    "casing_radius_mm": ("geometry", "casing_radius_mm"),
    "steps": ("geometry", "steps"),
    "grooves": ("grooves",),
    "fluid": ("fluid",),
    "max_revolutions": ("solver", "max_revolutions"),
    "micromotion": ("mechanics", "micromotion"),
    "casing": ("mechanics", "casing", "profile"),
    "lateral": ("lateral", "model"),
}


# ----------------------------------------------------------------------------------------
# input
# ----------------------------------------------------------------------------------------
def read_input(target, command="simulate"):
    """``(data, where, base_dir)``: the simulation mapping of a design name, design YAML or
    simulation YAML (before validation); ``command`` names the command in the messages."""
    text = str(target)
    if text in parameter_set_names():
        return {"design": text}, text, None
    path = Path(text)
    if not path.exists() and not text.endswith((".yaml", ".yml")):
        raise InputError(f"{command}: '{text}' is neither a file nor a shipped design "
                         f"({', '.join(parameter_set_names())})")
    data = read_yaml(path, "design or simulation")
    if is_simulation_data(data):
        return data, text, path.resolve().parent
    return {"design": text}, text, None


def prepare_input(target, values=None, command="simulate"):
    """A :class:`Prepared` of a design name, design YAML or simulation YAML with the
    command-line ``values`` (as ``gearopt simulate``'s options) applied; a bad value set by an
    option names the option, ``command`` the command."""
    data, where, base = read_input(target, command)
    values = dict(values or {})
    data = apply_overrides(data, values)
    return prepare(validate_with_options(data, where, values), where, base)


def variant(data, where, base, **sections):
    """A :class:`Prepared` of the simulation mapping ``data`` with top-level keys or whole
    sections merged in (``operating_point={...}``, ``circuit="VT"``, ``leakage={...}``)."""
    d = copy.deepcopy(data)
    for key, value in sections.items():
        if isinstance(value, dict):
            d[key] = {**(d.get(key) or {}), **value}
        else:
            d[key] = value
    return prepare(validate(d, where), where, base)


def option_flag(opt):
    """The command-line flag of an override (``delta_p_bar`` -> ``--delta-p-bar``)."""
    return "--" + ("no-leakage" if opt == "no_leakage" else opt.replace("_", "-"))


def _option_where(where, values, loc):
    """``where`` with the command-line option that set the value at ``loc`` (if one did)."""
    loc = tuple(str(p) for p in loc)
    for opt, value in values.items():
        path = OVERRIDES.get(opt, ("leakage", "enabled") if opt == "no_leakage" else None)
        if value is not None and path == loc:
            return f"{where}: {option_flag(opt)} {value}"
    return where


def validate_with_options(data, where, values):
    """:class:`SimulationFile` of ``data``; a bad value set by an option names the option."""
    check_keys(data, where)
    found = value_problem(SimulationFile, data)
    if found:
        check_values(data, _option_where(where, values, found[0]), SimulationFile)
    try:
        return SimulationFile(**data)
    except ValidationError as err:
        where = _option_where(where, values, err.errors()[0].get("loc", ()))
        raise InputError(format_validation_error(err, where, SimulationFile)) from None


def prepare_with_options(target, values, geometry=None):
    """``(Prepared, table or None)`` of a design name, design YAML or simulation YAML with
    ``gearopt simulate``'s option ``values`` (option name -> value or None) applied; a saved
    ``geometry`` table (a ``geometry.npz`` path) is loaded and checked against the design."""
    data, where, base = read_input(target)
    values = dict(values)
    if values.get("casing"):
        values["casing"] = str(Path(values["casing"]).resolve())   # relative to the shell
    if values.pop("no_leakage", False):
        values["no_leakage"] = False
    data = apply_overrides(data, values)
    spec = validate_with_options(data, where, values)
    table = load_table(geometry, "--geometry") if geometry else None
    return prepare(spec, where, base, geometry_table=table), table


def apply_overrides(data, values):
    """Copy of ``data`` with the command-line ``values`` (option name -> value) set."""
    out = {k: (dict(v) if isinstance(v, dict) else v) for k, v in data.items()}
    for opt, value in values.items():
        if value is None:
            continue
        *parents, leaf = OVERRIDES.get(opt, ("leakage", "enabled"))
        node = out
        for p in parents:
            if not isinstance(node.get(p), dict):
                node[p] = {}
            node = node[p]
        node[leaf] = value
    # a revolution limit below the default minimum lowers the minimum too
    mx = values.get("max_revolutions")
    if mx is not None:
        solver = out.setdefault("solver", {})
        if isinstance(solver, dict) and "min_revolutions" not in solver and mx < 3:
            solver["min_revolutions"] = max(int(mx), 1)
    return out


# ----------------------------------------------------------------------------------------
# outputs
# ----------------------------------------------------------------------------------------
def frame_with_units(result):
    """``result.to_frame()`` plus ``phi_deg``, flows in L/min and port pressures in bar."""
    df = result.to_frame()
    df.insert(1, "phi_deg", np.degrees(df["phi_rad"].to_numpy()))
    for col in ("outlet_flow", "inlet_flow", "kinematic_flow"):
        df[f"{col}_lpm"] = df[f"{col}_m3s"] * LPM
    for key in ("inlet", "outlet", "line"):
        if f"p_{key}_pa" in df.columns:
            df[f"p_{key}_bar"] = df[f"p_{key}_pa"] / BAR
    return df


def history_frame(history):
    import pandas as pd

    df = pd.DataFrame(history)
    df["mean_outlet_flow_lpm"] = df["mean_outlet_flow"] * LPM
    if "restriction_area" in df.columns:
        df["restriction_area_mm2"] = df["restriction_area"] * 1e6
    return df


def summary_record(prep, table, result, resolved, geometry_seconds, seconds, reused):
    """The ``summary.json`` record: the design and inputs, every metric of the run."""
    head = {"design": prep.design_name, "family": prep.family, "circuit": prep.circuit,
            "fluid": prep.fluid, "grooves": resolved["grooves"], "teeth": int(table.teeth),
            "steps": int(table.n_steps), "displacement_cc_rev": table.displacement * 1e6,
            "center_distance_mm": table.center_distance * 1e3,
            "casing_radius_mm": table.casing_radius * 1e3,
            "leakage": bool(prep.leakage.enabled)}
    tail = {"geometry_reused": bool(reused),
            "geometry_file": None if not reused else str(reused),
            "geometry_seconds": geometry_seconds, "simulation_seconds": seconds}
    rec = json_ready({**head, **result.metrics, **tail})
    # the exact cycle means of the metrics come from the integrated port masses
    masses = getattr(result, "mass_per_revolution", None) or {}
    dens = getattr(result, "port_density", None) or {}
    if masses:
        rec["mass_per_revolution_kg"] = json_ready(masses)
    if dens:
        rec["port_density_kg_m3"] = json_ready(dens)
    rec["inputs"] = resolved
    return rec


def write_folder(out, prep, table, result, summary, resolved, loads=None):
    """Write every file of a simulation folder (atomically); ``forces.parquet`` with ``loads``."""
    import yaml

    frame = frame_with_units(result)
    hist = history_frame(result.history)
    forces = forces_frame(loads) if loads is not None else None
    casing = getattr(result, "casing", None)

    lateral = getattr(result, "lateral", None)
    films = films_arrays(lateral) if lateral is not None else None
    page = build_report(frame, summary, hist.to_dict("records"), forces,
                        casing_views(casing) if casing is not None else None, films)
    check_out(out)                      # nothing appeared while the simulation ran
    out.mkdir(parents=True, exist_ok=True)
    with atomic_path(out / "geometry.npz") as tmp:
        table.save(tmp)
    with atomic_path(out / "timeseries.parquet") as tmp:
        frame.to_parquet(tmp, index=False)
    with atomic_path(out / "history.csv") as tmp:
        hist.to_csv(tmp, index=False)
    if forces is not None:
        with atomic_path(out / "forces.parquet") as tmp:
            forces.to_parquet(tmp, index=False)
    if casing is not None:
        with atomic_path(out / "casing.npz") as tmp:
            casing.save(tmp)
    if films is not None:
        with atomic_path(out / "films.npz") as tmp:
            save_films(tmp, films)
    header = ("# gearopt simulate: the fully resolved input of this run (SI inside; rpm, bar,\n"
              "# mm, um, cm^3, mm^2, deg here). Repeat it with\n"
              "#   gearopt simulate simulation.yaml --out NEW_DIR"
              "   [--geometry geometry.npz]\n")
    write_text(out / "simulation.yaml", header + yaml.safe_dump(resolved, sort_keys=False))
    write_text(out / "summary.json", json.dumps(summary, indent=2))
    write_text(out / "report.html", page)


def simulate_prepared(prep, table=None, n_jobs=1, progress=None, initial_state=None):
    """Build (or reuse) the table and run (from ``initial_state``: :func:`execute`).

    Returns ``(result, table, geometry_s, sim_s, loads)``: ``loads`` are the
    :class:`gearmodel.mechanics.gear_loads.GearLoads` of the run (``None`` for a table without
    force groups); their summary is ``result.metrics["mechanics"]``. ``n_jobs`` (processes
    of the chamber model) is checked first, with a campaign's rule (-1 or 1 .. 256).
    """
    n_jobs = processes(check_n_jobs(n_jobs, "simulate: --n-jobs: "))
    geometry_seconds = 0.0
    if table is None:
        t0 = time.perf_counter()
        table = checked_table(prep, n_jobs)
        geometry_seconds = time.perf_counter() - t0
    result, seconds = execute(prep, table, progress=progress, initial_state=initial_state)
    loads = run_loads(prep, table, result)
    if loads is not None:
        block = mechanics_summary(loads, table, prep.operating_point.delta_p)
        if result.motion is not None:
            block.update(motion_summary(result.motion))
        result.metrics["mechanics"] = block
    return result, table, geometry_seconds, seconds, loads


def checked_table(prep, n_jobs=1):
    """:func:`build_table` of ``prep``; a chamber model that fails is an :class:`InputError`
    naming the input."""
    try:
        return build_table(prep, n_jobs=n_jobs)
    except ValueError as exc:
        raise InputError(f"{prep.where}: chamber model: {str(exc).splitlines()[0]}") from None


def films_arrays(lateral):
    """The arrays of ``films.npz`` from a result's ``lateral`` outputs
    (:func:`gearmodel.simulation.lateral.lateral_samples`): the face mesh [m] (``points``,
    ``triangles``, the ring nodes ``outer`` and ``inner``), the pressure fields [Pa] and gap
    fields [m] of the four films (``faces``) at a few phases of the last revolution
    (``field_t``, ``fields``, ``gaps``: (k, 4, N); ``frame_angles`` (k, 4) [rad] turn each
    mesh into the pump frame about its gear's centre, ``center_distance`` [m]), and the per-film-step and per-sample
    outputs."""
    arrays = {k: np.asarray(v) for k, v in lateral.items() if k != "fields"}
    snaps = lateral["fields"]
    arrays["field_t"] = np.array([s[0] for s in snaps])
    arrays["fields"] = np.array([np.stack(s[1]) for s in snaps])
    arrays["gaps"] = np.array([np.stack(s[2]) for s in snaps])
    arrays["frame_angles"] = np.array([s[3] for s in snaps])
    arrays["faces"] = np.array([f"{g}_{f}" for g, f, _ in FACES])
    return arrays


def save_films(path, arrays):
    """Write :func:`films_arrays` to ``path`` (an open temporary path of the folder)."""
    with open(path, "wb") as fh:
        np.savez_compressed(fh, **arrays)


def run_loads(prep, table, result):
    """Loads on the gears of a run (with the motion of a micro-motion run), or ``None`` for a
    table without force groups (a file written before they existed)."""
    if not table.forces:
        return None

    # the bearings of the mechanics section, with the gears fixed or moving
    length = (prep.mechanics.geometry(table, prep.leakage.shaft_radius)[1]
              if prep.mechanics is not None else None)
    pair = prep.pair if prep.family == "involute" else None
    loads = gear_loads(table, result.phi, result.pressures, pair, journal_length=length)
    loads.motion = result.motion
    return loads


def forces_frame(loads):
    """Per sample: both gears' force and moment components (pressure and contact parts) and
    the four bearing loads, as ``forces.parquet`` holds them (N, N m)."""
    import pandas as pd

    cols = {"phi_deg": np.degrees(loads.phi), "shaft_torque_Nm": loads.shaft_torque}
    for g, gear in enumerate(("driver", "driven")):
        for part, F, M in (("pressure", loads.pressure_force, loads.pressure_moment),
                           ("contact", loads.contact_force, loads.contact_moment)):
            for a, axis in enumerate("xyz"):
                cols[f"{gear}_F{axis}_{part}_N"] = F[:, g, a]
                cols[f"{gear}_M{axis}_{part}_Nm"] = M[:, g, a]
    motion = getattr(loads, "motion", None)
    for b, (name, f) in enumerate(loads.bearing_loads.items()):
        cols[f"bearing_{name}_Fx_N"] = f[:, 0]
        cols[f"bearing_{name}_Fy_N"] = f[:, 1]
        if motion is not None:
            # with moving gears the bearings also carry the mesh and casing contacts
            for c, axis in enumerate("xy"):
                cols[f"bearing_{name}_F{axis}_total_N"] = motion["bearing_load"][:, 2 * b + c]
                cols[f"bearing_{name}_e{axis}_um"] = motion["journals"][:, 2 * b + c] * 1e6
            cols[f"bearing_{name}_eccentricity_ratio"] = motion["eccentricity_ratio"][:, b]
            cols[f"bearing_{name}_min_film_um"] = motion["film"][:, b] * 1e6
    if motion is not None:
        for j, face in enumerate(("bottom", "top")):
            cols[f"center_distance_{face}_mm"] = motion["center_distance"][:, j] * 1e3
            cols[f"mesh_correction_{face}_N"] = motion["correction_force"][:, j]
        cols["contact_mode"] = np.where(motion["dual_flank"], "dual", "single")
        for g, gear in enumerate(("driver", "driven")):
            cols[f"{gear}_casing_force_N"] = motion["casing_force"][:, g]
            cols[f"{gear}_min_tip_gap_um"] = motion["tip_gap_min"][:, g] * 1e6
            # tooth 0 over the revolution: the gap around the casing (Figure 135b)
            cols[f"{gear}_tip0_theta_deg"] = np.degrees(np.mod(motion["tip_theta"][:, g, 0],
                                                               2.0 * np.pi))
            cols[f"{gear}_tip0_gap_um"] = motion["tip_gap"][:, g, 0] * 1e6
            cols[f"{gear}_tip0_sealed"] = motion["tip_seal"][:, g, 0]
    return pd.DataFrame(cols)


def grid_note(steps, teeth, family="involute"):
    """A note when ``steps`` per revolution is below the recommended (converged) grid of the
    simulator, :func:`gearmodel.chambers.table.simulation_steps`, else ``None``."""
    recommended = gt.simulation_steps(teeth, family)
    if steps is None or int(steps) >= recommended:
        return None
    return (f"{int(steps)} steps per revolution is below the recommended {recommended} (the "
            "converged grid of the ripple metrics; Ref 2 spur's flow ripple changes 6.8 % from "
            "726 to 1452 steps): a quick look, not an answer; leave --steps out for the default")


def run_warnings(prep, result):
    """Notes on a finished run: not periodic, or an RT line pressure off its target."""
    notes = []
    m = result.metrics
    if not m.get("periodic", True):
        h = result.history[-1]
        last = ", ".join(f"{e['pressure_change']:.3g}" for e in result.history[-3:])
        notes.append(f"not periodic after {h['revolution']} revolutions (pressure change "
                     f"{h['pressure_change']:.3g} > periodic_tol {prep.options.periodic_tol:g};"
                     f" the last ones {last}): raise --max-revolutions if it still falls")
    op = prep.operating_point
    top = m.get("max_chamber_pressure_bar")

    limit = fluid_table_limit(op) / BAR
    if top is not None and np.isfinite(top) and top > limit:
        notes.append(f"a chamber reached {top:.0f} bar, beyond the fluid properties' "
                     f"{limit:.0f} bar: a space is sealed while its volume changes (check "
                     "the relief grooves, or open the lateral gaps)")
    line = m.get("mean_delivery_pressure_bar")
    if prep.circuit == "RT" and line is not None and np.isfinite(line):
        target, rise = op.outlet_pressure / BAR, op.delta_p / BAR
        if abs(line - target) > 0.05 * rise:
            notes.append(f"RT circuit: the mean delivery-line pressure {line:.4g} bar abs misses "
                         f"the target {target:.4g} bar abs by {100 * (line - target) / rise:+.0f} "
                         "% of the pressure rise (the restriction is sized over "
                         f"{prep.options.restriction_iterations} revolutions; raise "
                         "solver.restriction_iterations)")
    return notes



# ----------------------------------------------------------------------------------------
# running
# ----------------------------------------------------------------------------------------
def build_table(prep, n_jobs=1):
    """The :class:`GeometryTable` of a prepared simulation (the chamber model, Chapter 3)."""
    if prep.family == "cchgp":
        d = prep.cchgp
        table = gt.cchgp_table(d.teeth, math.radians(d.transverse_pressure_angle_deg),
                               to_si(d.transverse_module_mm, MM), to_si(d.width_mm, MM),
                               math.radians(d.helix_angle_deg), n_steps=prep.steps,
                               casing_radius=prep.casing_radius,
                               opening_angle=prep.opening_angle, n_jobs=n_jobs)
    else:
        table = gt.involute_table(prep.pair, n_steps=prep.steps,
                                  center_distance=prep.center_distance,
                                  casing_radius=prep.casing_radius,
                                  opening_angle=prep.opening_angle, n_jobs=n_jobs)
    table.inputs.update({"design": prep.design_name, "steps": prep.steps})
    return stamp(table, prep.design_record)


def table_in(path, prep, n_jobs=1, what="geometry"):
    """The table saved at ``path`` (a run folder's: refused unless ``prep`` shaped it), or
    :func:`build_table` of ``prep`` saved there atomically; a chamber model that fails is an
    :class:`InputError`."""
    path = Path(path)
    if path.is_file():
        table = load_table(path, what)
        check_table(table, prep.design_record,
                    {"center_distance_m": prep.center_distance,
                     "casing_radius_m": prep.casing_radius,
                     "opening_angle_rad": prep.opening_angle, "steps": prep.steps},
                    f"{what} {path}")
        return table
    try:
        table = build_table(prep, n_jobs=n_jobs)
    except ValueError as exc:
        raise InputError(f"{prep.where}: chamber model: {str(exc).splitlines()[0]}") from None
    with atomic_path(path) as tmp:
        table.save(tmp)
    return table


def groove_openings(prep, table, layout=None):
    """Relief-groove openings ``HG1, LG1, HG2, LG2`` [m^2] on the table's grid (and ``HS1``,
    ``HS2`` of a layout with backflow grooves), or None; of ``prep``'s layout unless one is
    given."""
    layout = prep.layout if layout is None else layout
    if layout is None:
        return None
    out = lateral_openings(table, layout).as_dict(table.module)
    if not (layout.backflow_top.is_empty and layout.backflow_bottom.is_empty):
        hs = backflow_openings(table, layout)
        out.update({k: hs[k] * table.module ** 2 for k in ("HS1", "HS2")})
    return out


def center_tables(prep, table, n_jobs=1):
    """``[(table, grooves), ...]`` of the pump at the other centre distances its journals
    allow (``mechanics.center_distances``; :func:`gearmodel.mechanics.centre.centre_distances`),
    on the nominal table's grid; empty without micro-motion."""
    mech = prep.mechanics
    if mech is None or not mech.micromotion or mech.center_distances < 2:
        return []

    a0 = table.center_distance
    # the grooves are cut in the bushings: the same layout faces the moved gears
    layout = prep.layout
    out = []
    for a in centre_distances(a0, dual_flank_distance(prep.pair, table), mech.clearance,
                              mech.center_distances):
        if abs(a - a0) <= 1e-12:
            continue
        p = variant(prep.spec.model_dump(), prep.where, None,
                    geometry={"center_distance_mm": a * 1e3, "steps": table.n_steps,
                              "casing_radius_mm": table.casing_radius * 1e3, "file": None},
                    mechanics={"casing": {"wear": "none", "profile": None}})
        t = build_table(p, n_jobs=n_jobs)
        out.append((t, groove_openings(p, t, layout) if layout is not None else None))
    return out


def execute(prep, table, progress=None, initial_state=None):
    """Run the simulator (from ``initial_state``, a warm start: the ``final_state`` of an
    earlier run of the same pump, or the default start); returns ``(SimulationResult,
    seconds)``.

    The simulator's own input checks (:class:`gearmodel.errors.InputError`, naming the field)
    are prefixed with the input's name; any other exception (a
    :class:`gearmodel.errors.SolverError` of a failed integration) propagates unchanged.
    """
    grooves = groove_openings(prep, table)
    others = center_tables(prep, table)
    t0 = time.perf_counter()
    try:
        res = simulate(Pump(table, grooves=grooves, pair=prep.pair, center_tables=others,
                            vl_area=prep.vl_area),
                       Conditions(prep.operating_point, circuit=prep.circuit,
                                  fluid=prep.fluid, ports=prep.ports),
                       Physics(leakage=prep.leakage, mechanics=prep.mechanics,
                               lateral=prep.lateral),
                       prep.options, progress=progress, initial_state=initial_state)
    except InputError as exc:
        raise InputError(f"{prep.where}: {first_line(exc)}") from None
    return res, time.perf_counter() - t0
