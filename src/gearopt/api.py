"""Python API: what the ``gearopt`` command does, from Python.

Designs: :func:`load_design`, :func:`evaluate_design`, :func:`evaluate_designs`,
:func:`parameter_set_names`. Campaigns: :func:`load_campaign`, :func:`run_campaign` (kinematic
and groove campaigns), :func:`build_report`, :func:`verify_campaign`. Simulation:
:func:`simulate_design`, :func:`ripple_design`, :func:`map_design`. Results:
:func:`load_run` reads any run folder back into a result object.

Every function takes what the command line takes (a shipped design name such as ``"gear1"``
or ``"ref3"``, a design, simulation or campaign YAML file) and raises the command line's
errors: :class:`gearopt.errors.InputError` for bad input (its ``str()`` is the line that
``gearopt`` prints after ``gearopt: error:``), :class:`gearopt.errors.GeometryError` and
:class:`gearopt.errors.SolverError` (``gearopt: failed:``) for a design or a simulation that
failed. ``n_jobs`` is ``None`` everywhere: a campaign file's own ``n_jobs``, otherwise
:data:`N_JOBS` processes (the command line's default).

>>> from gearopt import api
>>> pair = api.load_design("gear1")
>>> api.evaluate_design(pair)["displacement_cc_rev"]          # doctest: +ELLIPSIS
24.82...
>>> run = api.load_run(api.run_campaign("campaigns/quickstart.yaml"))  # doctest: +SKIP
>>> run.selected, run.front, run.X, run.F                     # doctest: +SKIP
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from pathlib import Path, PurePath
from types import SimpleNamespace
from typing import Any, Literal

import numpy as np
import numpy.typing as npt
import pandas as pd
import yaml

from gearmodel.chambers.table import GeometryTable
from gearmodel.data.design_files import load_design as _load_design
from gearmodel.data.design_files import parameter_set_names as _design_names
from gearmodel.data.design_files import read_design
from gearmodel.data.families import FAMILY_MODELS
from gearmodel.design.constraints import ConstraintSettings
from gearmodel.design.pair import GearPair
from gearmodel.simulation.results import SimulationResult
from gearopt.api_results import (
    CampaignResult,
    GrooveCampaignResult,
    MapResult,
    PumpCampaignResult,
    RippleResult,
    RunResult,
    SimulationFolderResult,
    load_run,
    run_kind,
    run_label,
)
from gearopt.campaign.grooves import run_groove_campaign
from gearopt.campaign.pump import run_pump_campaign
from gearopt.campaign.runner import run_campaign as _run_kinematic
from gearopt.errors import InputError
from gearopt.inputs.batch import evaluate_csv
from gearopt.inputs.campaign import Campaign
from gearopt.inputs.campaign import load_campaign as _load_campaign
from gearopt.inputs.design import evaluate_any as _evaluate_any
from gearopt.inputs.design import evaluate_design as _evaluate_pair
from gearopt.inputs.design import pair_mapping
from gearopt.inputs.grooves import GrooveCampaign
from gearopt.inputs.pump import PumpCampaign
from gearopt.inputs.simulation import SimulationFile, validate
from gearopt.inputs.simulation_si import load_table, prepare, resolved_dict
from gearopt.reports.campaign import build_report as _build
from gearopt.reports.pump import build_pump_report
from gearopt.services.curves import ensure_curves
from gearopt.services.opmap import run_map
from gearopt.services.ripple import run_ripple, write_ripple_folder
from gearopt.services.simulate import (
    apply_overrides,
    prepare_input,
    read_input,
    run_warnings,
    simulate_prepared,
    summary_record,
    write_folder,
)
from gearopt.services.verify import verify_run
from gearopt.storage.atomic import check_out, write_text

__all__ = [
    "N_JOBS",
    "CampaignResult",
    "GrooveCampaignResult",
    "MapResult",
    "PumpCampaignResult",
    "RippleResult",
    "RunResult",
    "SimulationFolderResult",
    "SimulationRun",
    "build_report",
    "evaluate_any",
    "evaluate_design",
    "evaluate_designs",
    "load_campaign",
    "load_design",
    "load_run",
    "map_design",
    "parameter_set_names",
    "ripple_design",
    "run_campaign",
    "run_grooves",
    "simulate_design",
    "verify_campaign",
]

#: processes of a call whose ``n_jobs`` is ``None`` and whose input names none (the command
#: line's ``--n-jobs`` default); a campaign's ``n_jobs`` key decides for a campaign
N_JOBS = 2
#: the files of a kinematic campaign's run folder that its report reads
RUN_FILES = ("campaign.yaml", "pareto.csv", "selected.csv", "evaluations.parquet")

#: a file argument: a path as a string or a path object
PathLike = str | os.PathLike[str]
#: a design: a :class:`GearPair`, a shipped design name or a design YAML file
DesignSource = GearPair | str | os.PathLike[str]
#: a campaign: a campaign YAML file, a mapping of its keys or a validated campaign
CampaignSource = (Campaign | GrooveCampaign | PumpCampaign | Mapping[str, Any] | str
                  | os.PathLike[str])
#: a validated campaign of any kind
AnyCampaign = Campaign | GrooveCampaign | PumpCampaign
#: an array of the simulation outputs
FloatArray = npt.NDArray[np.float64]


def _jobs(n_jobs: int | None) -> int:
    return N_JOBS if n_jobs is None else n_jobs


def _path_text(value: object, caller: str, what: str) -> str:
    """``str(value)`` of a name or path; anything else is refused as the command line would
    refuse a file it cannot read."""
    if isinstance(value, (str, os.PathLike)):
        return os.fspath(value)
    raise InputError(f"{caller}: expected {what}, got {type(value).__name__}")


# ----------------------------------------------------------------------------------------
# designs
# ----------------------------------------------------------------------------------------
def parameter_set_names() -> list[str]:
    """The shipped design names (what ``gearopt designs`` lists): ``gear1``, ``ref3``, ..."""
    names: list[str] = _design_names()
    return names


def load_design(design: PathLike) -> GearPair:
    """The :class:`gearmodel.GearPair` (SI units) of an involute design: a shipped name
    (:func:`parameter_set_names`) or a design YAML file.

    A cosine or CCHGP design (``cosine-z10``, ``ref3``) is no ``GearPair``: it is refused with
    an :class:`InputError` that names what takes it (:func:`evaluate_design` evaluates every
    family, :func:`simulate_design` simulates a CCHGP).
    """
    text = _path_text(design, "load_design", "a shipped design name or a design YAML file")
    data, where = read_design(text)
    family = data.get("family")
    if family in FAMILY_MODELS:
        also = f", api.simulate_design({where!r}) simulates it" if family == "cchgp" else ""
        raise InputError(f"{where}: family '{family}' is not an involute design (a GearPair): "
                         f"api.evaluate_design({where!r}) evaluates it{also}")
    pair: GearPair = _load_design(text)
    return pair


def evaluate_design(design: DesignSource,
                    settings: ConstraintSettings | None = None) -> dict[str, Any]:
    """The metrics of one design as a JSON-ready dict (what ``gearopt evaluate DESIGN
    --json`` prints).

    ``design`` is a :class:`gearmodel.GearPair`, a shipped design name or a design YAML of
    any family (involute: OF1, OF2, the 13 constraint margins, ``feasible`` and ``reasons``;
    ``cosine`` and ``cchgp`` their own metrics). ``settings`` (the constraint bounds, involute
    designs only) defaults to Section 8.1's.
    """
    if isinstance(design, GearPair):
        rec: dict[str, Any] = _evaluate_pair(design, settings)
        return rec
    text = _path_text(design, "evaluate_design",
                      "a GearPair, a shipped design name or a design YAML file")
    if text.lower().endswith(".csv"):
        raise InputError(f"evaluate_design: {text} is a batch of designs; "
                         "api.evaluate_designs(DESIGNS.csv, METRICS.csv) evaluates it")
    if settings is not None:
        rec = _evaluate_pair(load_design(text), settings)
    else:
        rec = _evaluate_any(text)
    return rec


def evaluate_any(design: PathLike) -> dict[str, Any]:
    """The metrics of a shipped design name or design YAML of any family (the same as
    :func:`evaluate_design` of a name or file)."""
    return evaluate_design(_path_text(design, "evaluate_any",
                                      "a shipped design name or a design YAML file"))


def evaluate_designs(designs: PathLike, out: PathLike,
                     settings: ConstraintSettings | None = None,
                     overwrite: bool = False) -> tuple[Path, int]:
    """Evaluate every row of a CSV of designs into the metrics CSV ``out`` (what ``gearopt
    evaluate DESIGNS.csv --out METRICS.csv`` runs); returns ``(out, number of designs)``.
    A row that cannot be evaluated has ``input: REASON`` in the ``reasons`` column and
    empty metrics. An existing ``out`` is refused unless ``overwrite``."""
    path, n, _ = evaluate_csv(designs, out, settings=settings, overwrite=overwrite)
    return Path(path), int(n)


# ----------------------------------------------------------------------------------------
# campaigns
# ----------------------------------------------------------------------------------------
def _plain(value: object) -> object:
    """``value`` as the plain data of a YAML file: tuples as lists, paths as strings, numpy
    scalars as numbers (anything else is left for the dumper to refuse)."""
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, PurePath):
        return os.fspath(value)
    if isinstance(value, np.generic):
        return value.item()
    return value


def _campaign_of(data: Mapping[str, Any], where: str) -> AnyCampaign:
    """The campaign of a mapping of a campaign file's keys, checked by the loader of the
    files themselves (the mapping goes through a temporary file of it), so that it is
    refused with the same message, ``where`` in place of the file's name."""
    try:
        text = yaml.safe_dump(_plain(data), sort_keys=False, allow_unicode=True)
    except yaml.YAMLError as exc:
        raise InputError(f"{where}: {exc.args[0] if exc.args else exc}: {exc.args[-1]!r} "
                         "(allowed: the plain data of a campaign file: strings, numbers, "
                         "lists and mappings)") from None
    with tempfile.TemporaryDirectory(prefix="gearopt-campaign-") as tmp:
        path = Path(tmp) / "campaign.yaml"
        path.write_text(text, encoding="utf-8")
        try:
            loaded: AnyCampaign = _load_campaign(path)
        except InputError as exc:
            msg = str(exc)
            raise InputError(where + msg.removeprefix(str(path)) if msg.startswith(str(path))
                             else msg) from None
    return loaded


def load_campaign(campaign: CampaignSource) -> AnyCampaign:
    """A validated campaign: a kinematic :class:`gearopt.inputs.campaign.Campaign`, a
    :class:`gearopt.inputs.grooves.GrooveCampaign` for ``problem: grooves`` or a
    :class:`gearopt.inputs.pump.PumpCampaign` for ``problem: pump``.

    ``campaign`` is a campaign YAML file, a mapping of its keys (``{"name": "mine", "teeth":
    [12, 14], ...}``, checked as the file would be; messages name it ``campaign``) or an
    already validated campaign (returned as it is).
    """
    if isinstance(campaign, (Campaign, GrooveCampaign, PumpCampaign)):
        return campaign
    if isinstance(campaign, Mapping):
        return _campaign_of(campaign, "campaign")
    text = _path_text(campaign, "load_campaign",
                      "a campaign YAML file, a mapping of its keys or a Campaign")
    loaded: AnyCampaign = _load_campaign(text)
    return loaded


def run_campaign(campaign: CampaignSource, out_dir: PathLike | None = None,
                 n_jobs: int | None = None, verbose: bool = True, report: bool = True,
                 resume: PathLike | None = None) -> Path:
    """Run a campaign into a new run folder and return the folder (what ``gearopt run``
    runs); :func:`load_run` reads it.

    Parameters
    ----------
    campaign : str, os.PathLike, mapping, Campaign, GrooveCampaign or PumpCampaign
        As :func:`load_campaign`. A groove campaign (``problem: grooves``) reads its
        ``simulation`` file relative to the campaign file (to the working folder when it is
        given as a mapping or a validated campaign). A pump campaign (``problem: pump``,
        :mod:`gearopt.campaign.pump`) runs its five stages and returns its folder.
    out_dir : path, optional
        Parent of the new run folder (default: the campaign's ``output``).
    n_jobs : int, optional
        Processes (default: the campaign's ``n_jobs``; -1 is every core).
    verbose : bool
        Progress on stderr.
    report : bool
        Write ``report.html`` (a groove campaign always writes its report).
    resume : path, optional
        Continue the interrupted run in this folder instead of starting a new one.

    Raises
    ------
    gearopt.errors.InputError
        A missing or bad campaign (``campaign file not found: missing.yaml``), a resume of a
        folder whose campaign differs.
    """
    c = load_campaign(campaign)
    where = os.fspath(campaign) if isinstance(campaign, (str, os.PathLike)) else None
    if isinstance(c, GrooveCampaign):
        folder = run_groove_campaign(c, where, out_dir=out_dir, n_jobs=n_jobs,
                                     verbose=verbose, resume=resume)
    elif isinstance(c, PumpCampaign):
        folder = run_pump_campaign(c, where, out_dir=out_dir, n_jobs=n_jobs, verbose=verbose,
                                   resume=resume)
    elif isinstance(c, Campaign):
        folder = _run_kinematic(c, out_dir=out_dir, n_jobs=n_jobs, verbose=verbose,
                                report=report, resume=resume)
    else:
        raise InputError(f"{where or 'campaign'}: problem = {getattr(c, 'problem', None)!r}: "
                         "run_campaign runs kinematic, groove and pump campaigns")
    return Path(folder)


def run_grooves(campaign: PathLike, *, out_dir: PathLike | None = None,
                n_jobs: int | None = None, verbose: bool = True,
                resume: PathLike | None = None) -> Path:
    """Run a groove campaign file (``problem: grooves``): the relief grooves of a fixed
    design optimised by the simulator (Section 8.3); :func:`run_campaign` runs it too. A
    kinematic campaign is refused. Returns the run folder (``selected.csv``,
    ``evaluations.parquet``, ``report.html``, ...)."""
    text = _path_text(campaign, "run_grooves", "a groove campaign YAML file")
    if not isinstance(load_campaign(text), GrooveCampaign):
        raise InputError(f"{text}: problem = kinematic: run_grooves needs "
                         "'problem: grooves' (run_campaign runs kinematic campaigns)")
    return run_campaign(text, out_dir=out_dir, n_jobs=n_jobs, verbose=verbose, resume=resume)


def build_report(run_dir: PathLike) -> Path:
    """Rebuild ``run_dir/report.html`` from the files of a finished kinematic campaign run (an
    older run without ``curves.parquet`` gets it first) or pump campaign run
    (:func:`gearopt.reports.pump.build_pump_report`) and return its path; a folder that is not
    such a run is refused and nothing in it is written."""
    folder = Path(_path_text(run_dir, "build_report", "a run folder"))
    if not folder.is_dir():
        raise InputError(f"{folder}: not a run folder (allowed: the folder of gearopt run or "
                         "api.run_campaign)")
    kind = run_kind(folder)          # a folder of another kind keeps its own report.html
    if kind == "pump":
        write_text(folder / "report.html", build_pump_report(folder))
        return folder / "report.html"
    if kind != "campaign":
        raise InputError(f"{folder}: a {run_label(kind)} folder, not a kinematic campaign run "
                         "(allowed: the folder of gearopt run or api.run_campaign; nothing "
                         "was written)")
    for name in RUN_FILES:
        if not (folder / name).is_file():
            raise InputError(f"{folder}: not a run folder ({name} missing)")
    ensure_curves(folder)
    return Path(_build(folder))


def verify_campaign(run_dir: PathLike,
                    operating_points: Sequence[tuple[float, float, str]] = (
                        (2000.0, 200.0, "VT"),),
                    *, front: bool = False, displacement_cc: float = 20.0,
                    width_modules: float = 10.0, module_mm: float | None = None,
                    width_mm: float | None = None, steps: int | None = None,
                    max_revolutions: int | None = None, n_jobs: int | None = None,
                    out: PathLike | None = None) -> pd.DataFrame:
    """Simulate the picks of a kinematic run (its global front with ``front``; what
    ``gearopt verify`` runs) at every operating point ``(rpm, bar, circuit)``; each design is
    sized to ``displacement_cc`` with a face width of ``width_modules`` modules, or to
    ``module_mm`` and ``width_mm``. Writes ``run_dir/verified.csv`` (or ``out``; never
    overwritten), rebuilds the report and returns the frame (one row per design and point)."""
    sizing = ({"module_mm": module_mm, "width_mm": width_mm} if module_mm is not None else
              {"displacement_cc": displacement_cc, "width_modules": width_modules})
    frame: pd.DataFrame = verify_run(run_dir, list(operating_points), front=front,
                                     sizing=sizing, steps=steps,
                                     max_revolutions=max_revolutions, n_jobs=_jobs(n_jobs),
                                     out=out)
    return frame


# ----------------------------------------------------------------------------------------
# simulation
# ----------------------------------------------------------------------------------------
class SimulationRun:
    """What :func:`simulate_design` returns: ``result`` (the
    :class:`gearmodel.simulation.results.SimulationResult`; ``result.metrics`` is the summary),
    ``table`` (the :class:`gearmodel.chambers.table.GeometryTable` used) and ``inputs`` (the
    fully resolved simulation file as plain data); ``warnings`` the notes that ``gearopt
    simulate`` prints. ``result, table = simulate_design(...)`` unpacks the first two."""

    __slots__ = ("inputs", "result", "table", "warnings")

    def __init__(self, result: SimulationResult, table: GeometryTable,
                 inputs: dict[str, Any], warnings: list[str] | None = None) -> None:
        self.result = result
        self.table = table
        self.inputs = inputs
        self.warnings = list(warnings or [])

    def __iter__(self) -> Iterator[Any]:
        return iter((self.result, self.table))

    def __getitem__(self, index: int) -> Any:
        return (self.result, self.table)[index]

    def __len__(self) -> int:
        return 2

    def __repr__(self) -> str:
        name = self.inputs.get("name") or (self.inputs.get("design") or {}).get("name")
        return f"SimulationRun({name!r}, {self.table.n_steps} steps)"


def _design_value(design: object) -> object:
    """A design name, path or mapping for a simulation file (a GearPair becomes a mapping)."""
    if not isinstance(design, GearPair):
        return design
    if design.module is None or design.width is None:
        raise InputError("simulate_design: the GearPair needs 'module' and 'width' [m] "
                         "(a design in module units has no size to simulate)")
    mapping: dict[str, Any] = pair_mapping(design)
    return mapping


def _merge_sections(data: dict[str, Any], sections: Mapping[str, object]) -> dict[str, Any]:
    """``data`` with the keyword sections merged into its own; a value that is no mapping
    goes in as it is, for the file's check to name (``solver: Input should be a valid
    dictionary``)."""
    for section, given in sections.items():
        if section == "leakage" and isinstance(given, bool):
            given = {"enabled": given}
        if isinstance(given, Mapping):
            old = data.get(section)
            data[section] = {**(old if isinstance(old, Mapping) else {}), **given}
        elif given is not None:
            data[section] = given
    return data


def _simulation_data(design: object) -> tuple[dict[str, Any], str, Path | None]:
    """``(data, where, base folder)`` of the simulation input ``design``."""
    if isinstance(design, SimulationFile):
        return design.model_dump(), "simulation", None
    if isinstance(design, (str, os.PathLike)):
        data, where, base = read_input(os.fspath(design))
        return data, where, base
    if isinstance(design, Mapping) and "design" in design:
        return dict(design), "simulate_design", None
    return {"design": _design_value(design)}, "simulate_design", None


def simulate_design(design: DesignSource | Mapping[str, Any] | SimulationFile,
                    speed_rpm: float | None = None, delta_p_bar: float | None = None,
                    circuit: Literal["VT", "RT"] | None = None, *,
                    inlet_bar: float | None = None, fluid: str | None = None,
                    grooves: str | None = None,
                    leakage: Mapping[str, Any] | bool | None = None,
                    ports: Mapping[str, Any] | None = None,
                    solver: Mapping[str, Any] | None = None,
                    mechanics: Mapping[str, Any] | None = None,
                    lateral: Mapping[str, Any] | None = None, steps: int | None = None,
                    max_revolutions: int | None = None,
                    center_distance_mm: float | None = None,
                    casing_radius_mm: float | None = None,
                    geometry: GeometryTable | PathLike | None = None,
                    out: PathLike | None = None, n_jobs: int | None = None,
                    progress: Callable[[dict[str, Any]], object] | None = None,
                    ) -> SimulationRun:
    """Simulate a pump to its periodic steady state (Chapter 5); what ``gearopt simulate``
    runs (its folder is written only with ``out``).

    Parameters
    ----------
    design : str, os.PathLike, mapping, GearPair or SimulationFile
        A shipped design name (``"ref2-spur"``, ``"ref3"``), a design YAML, a simulation YAML
        (top-level ``design:`` key), a mapping of a simulation file's keys (with ``design:``)
        or of a design's, a :class:`gearmodel.GearPair` (with module and width) or a
        validated :class:`gearopt.inputs.simulation.SimulationFile`.
    speed_rpm, delta_p_bar, circuit, inlet_bar, fluid, grooves
        Override the simulation file (defaults 2000 rpm, 200 bar, "VT", 1 bar abs,
        "iso-vg46-table11", Section 4.4 grooves for involute pumps / "none"; ``grooves``: a
        shipped layout name, "none" or a groove-layout YAML).
    leakage, ports, solver : mapping, optional
        Keys of the ``leakage`` (micrometres), ``ports`` (cm^3, mm^2) and ``solver`` sections
        of a simulation file (``leakage=False`` is ``{"enabled": False}``).
    mechanics : mapping, optional
        Keys of the ``mechanics`` section: ``{"micromotion": True, "journal":
        {"clearance_um": 50}, "casing": {"wear": "record"}}`` moves the gears on their
        journals; ``result.metrics["mechanics"]`` then carries the eccentricities, tip gaps
        and contact fractions, ``result.motion`` the per-sample state and, after a wear run,
        ``result.casing`` the worn bore (``CasingProfile.save`` writes a ``casing.npz``).
    lateral : mapping, optional
        Keys of the ``lateral`` section: ``{"model": "reynolds", "axial": "dynamic",
        "pistons_mm": [12, 6]}`` replaces the fixed lateral gaps by the four Reynolds films;
        ``result.metrics["lateral"]`` then carries the axial loads, the thinnest films, the
        torque loss and the film leakage, ``result.lateral`` the per-film-step outputs.
    steps, center_distance_mm, casing_radius_mm
        Geometry (``geometry`` section) when the table is built here.
    max_revolutions : int, optional
        The revolution limit (``--max-revolutions``; below 3 it lowers the minimum too).
    geometry : GeometryTable or path, optional
        Reuse a table (a ``geometry.npz``) instead of running the chamber model.
    out : path, optional
        A new (or empty) folder that receives the files of ``gearopt simulate --out``
        (``summary.json``, ``timeseries.parquet``, ``simulation.yaml``, ``report.html``, ...;
        :func:`load_run` reads it); nothing is written without it.
    n_jobs : int, optional
        Processes for the chamber model (default :data:`N_JOBS`).
    progress : callable, optional
        Called with a dict per revolution.

    Returns
    -------
    SimulationRun
        ``result, table = simulate_design(...)``; ``.inputs`` is the resolved simulation file,
        ``.warnings`` the notes ``gearopt simulate`` prints (a coarse grid, not periodic).

    Raises
    ------
    gearopt.errors.InputError
        Bad input, one line naming the key and the allowed values (``ref2-spur: solver:
        Input should be a valid dictionary ...``).
    gearopt.errors.SolverError
        A simulation that failed to integrate.
    """
    values = {"speed_rpm": speed_rpm, "delta_p_bar": delta_p_bar, "inlet_bar": inlet_bar,
              "circuit": circuit, "fluid": fluid, "grooves": grooves, "steps": steps,
              "max_revolutions": max_revolutions, "center_distance_mm": center_distance_mm,
              "casing_radius_mm": casing_radius_mm}
    sections = {"leakage": leakage, "ports": ports, "solver": solver, "mechanics": mechanics,
                "lateral": lateral}
    return _simulate(design, values, sections, geometry, out, _jobs(n_jobs), progress)


def _simulate(design: object, values: dict[str, Any], sections: Mapping[str, object],
              geometry: GeometryTable | PathLike | None, out: PathLike | None, n_jobs: int,
              progress: Callable[[dict[str, Any]], object] | None) -> SimulationRun:
    """:func:`simulate_design` once its keywords are gathered."""
    folder = check_out(out) if out is not None else None
    data, where, base = _simulation_data(design)
    spec = validate(_merge_sections(apply_overrides(data, values), sections), where)
    table: GeometryTable | None = None
    saved = None
    if isinstance(geometry, GeometryTable):
        table = geometry
    elif geometry is not None:
        saved = _path_text(geometry, "simulate_design: geometry",
                           "a GeometryTable or a geometry.npz file")
        table = load_table(saved, "geometry")
    prep = prepare(spec, where, base, geometry_table=table)
    result, used, gsec, ssec, loads = simulate_prepared(prep, table, n_jobs, progress=progress)
    resolved: dict[str, Any] = resolved_dict(prep, used)
    notes = [str(n) for n in [*prep.warnings, *run_warnings(prep, result)]]
    if folder is not None:
        summary = summary_record(prep, used, result, resolved, gsec, ssec, saved)
        summary["geometry_reused"] = table is not None
        write_folder(folder, prep, used, result, summary, resolved, loads)
    return SimulationRun(result, used, resolved, notes)


def ripple_design(design: PathLike, speed_rpm: float | None = None,
                  delta_p_bar: float | None = None,
                  circuit: Literal["VT", "RT"] | None = None, *, grooves: str | None = None,
                  steps: int | None = None, s2: Literal["orifice", "linear"] = "orifice",
                  validate: bool = False, impedance: bool = False,
                  out: PathLike | None = None, n_jobs: int | None = None,
                  ) -> tuple[dict[str, Any], dict[str, FloatArray], dict[str, FloatArray]]:
    """The ripple-source model of Chapter 7; what ``gearopt ripple`` runs.

    Parameters
    ----------
    design : str or os.PathLike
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
        and ``report.html`` (:func:`load_run` reads it); nothing is written without it.
    n_jobs : int, optional
        Processes (default :data:`N_JOBS`).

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
    target = _path_text(design, "ripple_design",
                        "a shipped design name, a design YAML or a simulation YAML")
    jobs = _jobs(n_jobs)
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise InputError(f"ripple: --n-jobs {jobs}: allowed >= 1")
    folder = check_out(out, "ripple") if out is not None else None
    values = {"speed_rpm": speed_rpm, "delta_p_bar": delta_p_bar, "circuit": circuit,
              "grooves": grooves, "steps": steps}
    prep = prepare_input(target, values)
    summary, series, harm, study = run_ripple(prep, validate=validate, impedance=impedance,
                                              s2_form=s2, out=folder, n_jobs=jobs)
    if folder is not None:
        write_ripple_folder(Path(folder), summary, series, harm, study)
    return summary, series, harm


def _grid(values: Iterable[float], name: str) -> list[float]:
    try:
        return [float(v) for v in values]
    except (TypeError, ValueError):
        raise InputError(f"map_design: {name} {values!r}: allowed a list of numbers") from None


def map_design(design: PathLike, speeds_rpm: Iterable[float], pressures_bar: Iterable[float],
               out: PathLike, *, circuit: Literal["VT", "RT"] | None = None,
               steps: int | None = None, grooves: str | None = None,
               max_revolutions: int | None = None, n_jobs: int | None = None,
               resume: bool = False, scheduler: str | None = None,
               max_points: int | None = None,
               ) -> tuple[pd.DataFrame, dict[str, Any]]:
    """An operating map (what ``gearopt map`` runs): the simulator over every speed [rpm] and
    pressure rise [bar] of the grid, one point per process (``n_jobs``, default
    :data:`N_JOBS`) or per Dask task (``scheduler``: ``"local"`` or ``"tcp://HOST:PORT"``),
    into the folder ``out`` (new, or with ``resume`` a map folder of the same grid). A grid
    of more than ``max_points`` points (default 400, ``gearopt map --max-points``) is
    refused. Returns ``(frame, info)``: ``map.csv`` and ``map.json`` (:func:`load_run`
    reads the folder)."""
    target = _path_text(design, "map_design",
                        "a shipped design name, a design YAML or a simulation YAML")
    speeds, pressures = _grid(speeds_rpm, "speeds_rpm"), _grid(pressures_bar, "pressures_bar")
    prep = prepare_input(target, {"circuit": circuit, "steps": steps, "grooves": grooves,
                                  "max_revolutions": max_revolutions})
    jobs = _jobs(n_jobs)
    execution = (SimpleNamespace(backend="dask", scheduler=scheduler, workers=jobs)
                 if scheduler else None)
    frame, info = run_map(prep, speeds, pressures, out, n_jobs=jobs, execution=execution,
                          resume=resume, max_points=max_points)
    return frame, info
