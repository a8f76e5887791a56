"""Python API: everything the CLI does, without the CLI.

>>> from gearopt import api
>>> pair = api.load_design("gear1")
>>> api.evaluate_design(pair)["displacement_cc_rev"]          # doctest: +ELLIPSIS
24.82...
>>> campaign = api.load_campaign("campaigns/quickstart.yaml")  # doctest: +SKIP
>>> run_dir = api.run_campaign(campaign)                       # doctest: +SKIP
"""

from __future__ import annotations

from pathlib import Path

from gearmodel import GearPair
from gearmodel.data.design_files import load_design, parameter_set_names
from gearopt.campaign.grooves import run_groove_campaign
from gearopt.campaign.runner import run_campaign
from gearopt.errors import InputError
from gearopt.inputs.batch import evaluate_csv as evaluate_designs
from gearopt.inputs.campaign import Campaign, load_campaign
from gearopt.inputs.design import evaluate_any, evaluate_design, pair_mapping
from gearopt.inputs.simulation import SimulationFile, validate
from gearopt.inputs.simulation_si import load_table, prepare, resolved_dict
from gearopt.reports.campaign import build_report as _build
from gearopt.services.curves import ensure_curves
from gearopt.services.opmap import run_map
from gearopt.services.ripple import run_ripple, write_ripple_folder
from gearopt.services.simulate import (
    apply_overrides,
    check_out,
    prepare_input,
    read_input,
    simulate_prepared,
)
from gearopt.services.verify import verify_run

#: the files of a kinematic campaign's run folder that its report reads
RUN_FILES = ("campaign.yaml", "pareto.csv", "selected.csv", "evaluations.parquet")


def build_report(run_dir):
    """Rebuild ``run_dir/report.html`` from the files of a finished kinematic campaign run (an
    older run without ``curves.parquet`` gets it first); a folder that is not such a run is
    refused and nothing in it is written."""
    run_dir = Path(run_dir)
    for name in RUN_FILES:
        if not (run_dir / name).is_file():
            raise InputError(f"{run_dir}: not a run folder ({name} missing)")
    ensure_curves(run_dir)
    return _build(run_dir)


class SimulationRun(tuple):
    """``(result, table)`` of :func:`simulate_design`, also as ``.result``, ``.table`` and
    ``.inputs`` (the fully resolved simulation file as plain data)."""

    def __new__(cls, result, table, inputs):
        obj = super().__new__(cls, (result, table))
        obj.inputs = inputs
        return obj

    @property
    def result(self):
        return self[0]

    @property
    def table(self):
        return self[1]


def _design_value(design):
    """A design name, path or mapping for a simulation file (a GearPair becomes a mapping)."""
    if not isinstance(design, GearPair):
        return design
    if design.module is None or design.width is None:
        raise ValueError("simulate_design: the GearPair needs 'module' and 'width' [m]")
    return pair_mapping(design)


def simulate_design(design, speed_rpm=None, delta_p_bar=None, circuit=None, *, inlet_bar=None,
                    fluid=None, grooves=None, leakage=None, ports=None, solver=None,
                    mechanics=None, lateral=None, steps=None, center_distance_mm=None,
                    casing_radius_mm=None, geometry=None, n_jobs=1, progress=None):
    """Simulate a pump to its periodic steady state (Chapter 5); what ``gearopt simulate`` runs.

    Parameters
    ----------
    design : str, dict, GearPair or SimulationFile
        A shipped design name, a design YAML, a simulation YAML (top-level ``design:`` key),
        an inline design mapping, a :class:`gearmodel.GearPair` (with module and width) or a
        validated :class:`gearopt.inputs.simulation.SimulationFile`.
    speed_rpm, delta_p_bar, circuit, inlet_bar, fluid, grooves
        Override the simulation file (defaults 2000 rpm, 200 bar, "VT", 1 bar abs,
        "iso-vg46-table11", Section 4.4 grooves for involute pumps / "none").
    leakage, ports, solver : dict, optional
        Keys of the ``leakage`` (micrometres), ``ports`` (cm^3, mm^2) and ``solver`` sections
        of a simulation file (``leakage=False`` is ``{"enabled": False}``).
    mechanics : dict, optional
        Keys of the ``mechanics`` section: ``{"micromotion": True, "journal":
        {"clearance_um": 50}, "casing": {"wear": "record"}}`` moves the gears on their
        journals; ``result.metrics["mechanics"]`` then carries the eccentricities, tip gaps
        and contact fractions, ``result.motion`` the per-sample state and, after a wear run,
        ``result.casing`` the worn bore (``CasingProfile.save`` writes a ``casing.npz``).
    lateral : dict, optional
        Keys of the ``lateral`` section: ``{"model": "reynolds", "axial":
        "dynamic", "pistons_mm": [12, 6]}`` replaces the fixed lateral gaps by the four
        Reynolds films; ``result.metrics["lateral"]`` then carries the axial loads, the
        thinnest films, the torque loss and the film leakage, ``result.lateral`` the
        per-film-step outputs and pressure fields.
    steps, center_distance_mm, casing_radius_mm
        Geometry (``geometry`` section) when the table is built here.
    geometry : GeometryTable or path, optional
        Reuse a saved table (``geometry.npz``) instead of running the chamber model.
    n_jobs : int
        Processes for the chamber model.
    progress : callable, optional
        Called with a dict per revolution.

    Returns
    -------
    SimulationRun
        ``result, table = simulate_design(...)``: the
        :class:`gearmodel.simulation.results.SimulationResult` (``metrics`` holds the summary) and
        the :class:`gearmodel.chambers.table.GeometryTable`; ``.inputs`` is the resolved
        simulation file.

    Raises
    ------
    gearopt.errors.InputError
        For bad input (one line naming the key and the allowed range).
    """
    base = None
    if isinstance(design, SimulationFile):
        data, where = design.model_dump(), "simulation"
    elif isinstance(design, (str, Path)):
        data, where, base = read_input(design)
    else:
        data, where = {"design": _design_value(design)}, "simulate_design"
    values = {"speed_rpm": speed_rpm, "delta_p_bar": delta_p_bar, "inlet_bar": inlet_bar,
              "circuit": circuit, "fluid": fluid, "grooves": grooves, "steps": steps,
              "center_distance_mm": center_distance_mm, "casing_radius_mm": casing_radius_mm}
    data = apply_overrides(data, values)
    for section, given in (("leakage", leakage), ("ports", ports), ("solver", solver),
                           ("mechanics", mechanics), ("lateral", lateral)):
        if given is False and section == "leakage":
            given = {"enabled": False}
        if given:
            data[section] = {**(data.get(section) or {}), **dict(given)}
    spec = validate(data, where)
    table = None
    if geometry is not None:
        table = geometry if hasattr(geometry, "phi") else load_table(geometry, "geometry")
    prep = prepare(spec, where, base, geometry_table=table)
    result, table, _, _, _ = simulate_prepared(prep, table, n_jobs, progress=progress)
    return SimulationRun(result, table, resolved_dict(prep, table))


def ripple_design(design, speed_rpm=None, delta_p_bar=None, circuit=None, *, grooves=None,
                  steps=None, s2="orifice", validate=False, impedance=False, out=None,
                  n_jobs=1):
    """The ripple-source model of Chapter 7; what ``gearopt ripple`` runs.

    Parameters
    ----------
    design : str
        A shipped design name, a design YAML or a simulation YAML.
    speed_rpm, delta_p_bar, circuit, grooves, steps
        Override the simulation file (as :func:`simulate_design`).
    s2 : {"orifice", "linear"}
        The pressurization source of the total (see :func:`gearopt.services.ripple.estimate`).
    validate : bool
        Run the full simulation and its ``dp = 0`` kinematic solution beside the model.
    impedance : bool
        The numerical impedance study of Section 7.3.3 (twelve simulations; needs ``out``).
    out : path, optional
        A new (or empty) folder for ``summary.json``, ``harmonics.csv``, ``series.parquet``
        and ``report.html``; nothing is written without it.
    n_jobs : int

    Returns
    -------
    summary : dict
        The ``summary.json`` record (``tau1_s``, ``tau2_s``, ``phase_delay_deg``, ...).
    series : dict of ndarray
        One revolution on uniform angles (SI): ``s1_source_m3s``, ``s1_m3s``, ``s2_m3s``,
        ``total_m3s`` (and the simulated ones with ``validate``).
    harmonics : dict of ndarray
        Per harmonic of the pitch frequency: amplitudes [L/min], phases [deg], load impedance.
    """
    folder = check_out(out, "ripple") if out is not None else None
    values = {"speed_rpm": speed_rpm, "delta_p_bar": delta_p_bar, "circuit": circuit,
              "grooves": grooves, "steps": steps}
    prep = prepare_input(design, values)
    summary, series, harm, study = run_ripple(prep, validate=validate, impedance=impedance,
                                              s2_form=s2, out=folder, n_jobs=n_jobs)
    if folder is not None:
        write_ripple_folder(Path(folder), summary, series, harm, study)
    return summary, series, harm


def map_design(design, speeds_rpm, pressures_bar, out, *, circuit=None, steps=None,
               grooves=None, n_jobs=2, resume=False, scheduler=None):
    """An operating map (what ``gearopt map`` runs): the simulator over every speed [rpm] and
    pressure rise [bar] of the grid, into the folder ``out`` (new, or with ``resume`` a map
    folder of the same grid). Returns ``(frame, info)``: ``map.csv`` and ``map.json``."""
    from types import SimpleNamespace

    prep = prepare_input(design, {"circuit": circuit, "steps": steps, "grooves": grooves})
    execution = (SimpleNamespace(backend="dask", scheduler=scheduler, workers=n_jobs)
                 if scheduler else None)
    return run_map(prep, [float(v) for v in speeds_rpm], [float(v) for v in pressures_bar],
                   out, n_jobs=n_jobs, execution=execution, resume=resume)


def verify_campaign(run_dir, operating_points=((2000.0, 200.0, "VT"),), *, front=False,
                    displacement_cc=20.0, width_modules=10.0, module_mm=None, width_mm=None,
                    steps=None, n_jobs=2, out=None):
    """Simulate the picks of a kinematic run (what ``gearopt verify`` runs); returns the
    ``verified.csv`` frame (one row per design and operating point ``(rpm, bar, circuit)``)."""
    sizing = ({"module_mm": module_mm, "width_mm": width_mm} if module_mm is not None else
              {"displacement_cc": displacement_cc, "width_modules": width_modules})
    return verify_run(run_dir, list(operating_points), front=front, sizing=sizing, steps=steps,
                      n_jobs=n_jobs, out=out)


def run_grooves(campaign, *, out_dir=None, n_jobs=None, verbose=True, resume=None):
    """Run a groove campaign (``problem: grooves``; what ``gearopt run`` runs for one): the
    relief grooves of a fixed design optimised by the simulator (Section 8.3). ``campaign``
    is the campaign file's path (its ``simulation`` is read relative to it). Returns the run
    folder (``selected.csv``, ``evaluations.parquet``, ``report.html``, ...)."""
    c = load_campaign(campaign)
    if getattr(c, "problem", None) != "grooves":
        raise InputError(f"{campaign}: problem = kinematic: run_grooves needs "
                         "'problem: grooves' (run_campaign runs kinematic campaigns)")
    return run_groove_campaign(c, campaign, out_dir=out_dir, n_jobs=n_jobs, verbose=verbose,
                               resume=resume)


__all__ = [
    "Campaign",
    "SimulationRun",
    "build_report",
    "evaluate_any",
    "evaluate_design",
    "evaluate_designs",
    "load_campaign",
    "load_design",
    "map_design",
    "parameter_set_names",
    "ripple_design",
    "run_campaign",
    "run_grooves",
    "simulate_design",
    "verify_campaign",
]
