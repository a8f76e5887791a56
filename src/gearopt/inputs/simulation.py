"""Simulation files: the lumped simulator (Chapter 5) at the unit edge.

A *simulation file* is a YAML mapping with a top-level ``design:`` key (design files never
have one); everything else has a default. Units: rpm, bar, mm, um, cm^3, mm^2 and degrees here;
SI inside (:mod:`gearmodel.simulation.solver`)::

    name: ref2-spur-vt                 # free text label
    description: ""
    design: ref2-spur                  # shipped name, a design YAML (relative to this file),
                                       # or an inline design mapping (design-file keys)
    operating_point:
      speed_rpm: 2000                  # (0, 1e5]
      delta_p_bar: 200                 # [0, 5000]; outlet = inlet + delta_p
      inlet_bar: 1.0                   # absolute, (0, 1000]
    circuit: VT                        # VT (volume termination) | RT (restriction termination)
    fluid: iso-vg46-table11            # iso-vg46-table11 | iso-vg46-50c | stiff
    grooves: section4.4                # involute default: Section 4.4 at eta = 0 (maximum
                                       # delivery); none | a shipped layout (CCHGP: none only)
    geometry:
      steps: 726                       # per revolution, a multiple of 2N; default default_steps(N)
      center_distance_mm: 31.79        # involute only; default the design's
      casing_radius_mm: 19.36          # default: the design's (CCHGP) or r_a + Ref 2's gap
      opening_angle_deg: 60            # port opening; default 60 (CCHGP: casing_opening_start_deg)
      file: null                       # a saved geometry.npz to reuse (relative to this file)
    leakage:
      enabled: true                    # false removes RL, LL, DL
      radial_clearance_um: null        # default casing radius minus tip radius
      lateral_gap_um: 20               # each side; default 20 (CCHGP: axial_gap_each_side_mm)
      shaft_radius_mm: null            # default 0.6 x root radius
      eccentricity1_um: [0, 0]         # gear 1 (dx, dy) in the casing
      eccentricity2_um: [0, 0]
      journal_drain: true
      couette: true
      axial_leakage_area_mm2: null     # CCHGP VL1/VL2 override: one value or [VL1, VL2]
    ports:                             # null: the gearmodel defaults (from the displacement)
      inlet_volume_cm3: null
      outlet_volume_cm3: null
      line_volume_cm3: null            # RT delivery line
      inlet_area_mm2: null
      outlet_area_mm2: null
    solver:
      method: BDF                      # BDF | LSODA | Radau
      rtol: 1.0e-4
      atol_bar: 0.002
      max_revolutions: 40
      min_revolutions: 3
      periodic_tol: 2.0e-3
      samples_per_revolution: null     # default: the geometry steps
      restriction_iterations: 20
      cq_max: 0.7
      lambda_crit: 1000
      choking: true

:func:`load_simulation` reads and validates one (unknown keys and values out of range are
one-line :class:`InputError` messages naming the key and the allowed range);
:func:`prepare` resolves it against its design into SI objects (:class:`Prepared`), and
:func:`build_table`, :func:`groove_openings` and :func:`execute` run it.
"""

from __future__ import annotations

import dataclasses
import math
import time
import zipfile
from pathlib import Path
from typing import Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    field_validator,
    model_validator,
)

from gearmodel.data.design_files import read_design
from gearmodel.data.validation import (
    check_keys,
    read_yaml,
    validate_model,
)
from gearmodel.design.pair import check_operating_geometry
from gearmodel.fluid.parameters import FLUIDS
from gearmodel.units import BAR, MM, UM
from gearopt.errors import InputError

__all__ = ["Prepared", "SimulationFile", "build_table", "execute", "groove_choices", "groove_layout", "groove_openings", "is_simulation_data", "load_simulation", "load_table", "prepare", "resolved_dict", "validate"]

MIN_STEPS = 60
#: groove choices besides the shipped layouts
GROOVE_KEYWORDS = ("none", "section4.4")
FLUID_NAMES = tuple(FLUIDS)


def groove_choices():
    """Allowed values of ``grooves``: ``none``, ``section4.4`` and the shipped layouts."""
    from gearmodel.grooves.layouts import groove_layout_names

    return GROOVE_KEYWORDS + tuple(groove_layout_names())


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class OperatingPointSpec(_Strict):
    """Shaft speed and pressures (rpm, bar)."""

    speed_rpm: float = Field(default=2000.0, gt=0.0, le=1e5)
    delta_p_bar: float = Field(default=200.0, ge=0.0, le=5000.0)
    inlet_bar: float = Field(default=1.0, gt=0.0, le=1000.0)


class GeometrySpec(_Strict):
    """Chamber-model inputs (mm, degrees) or a saved table to reuse."""

    steps: int | None = Field(default=None, ge=MIN_STEPS, le=100000)
    center_distance_mm: float | None = Field(default=None, gt=0.0, le=1e5)
    casing_radius_mm: float | None = Field(default=None, gt=0.0, le=1e5)
    opening_angle_deg: float | None = Field(default=None, gt=0.0, lt=90.0)
    file: str | None = None


def _pair_um(v, what):
    if v is None:
        return v
    if len(v) != 2 or not all(math.isfinite(x) and -1000.0 <= x <= 1000.0 for x in v):
        raise ValueError(f"{what} needs two numbers (dx, dy) within [-1000, 1000] um, got {list(v)}")
    return v


class LeakageSpec(_Strict):
    """Leakage gaps (Tables 6 and 8): micrometres, the shaft radius in mm."""

    enabled: bool = True
    radial_clearance_um: float | None = Field(default=None, gt=0.0, le=5000.0)
    lateral_gap_um: float | None = Field(default=None, ge=0.0, le=1000.0)
    shaft_radius_mm: float | None = Field(default=None, gt=0.0, le=1e4)
    eccentricity1_um: list[float] = [0.0, 0.0]
    eccentricity2_um: list[float] = [0.0, 0.0]
    journal_drain: bool = True
    couette: bool = True
    axial_leakage_area_mm2: float | list[float] | None = None

    @field_validator("eccentricity1_um", "eccentricity2_um")
    @classmethod
    def _ecc(cls, v, info):
        return _pair_um(v, info.field_name)

    @field_validator("axial_leakage_area_mm2")
    @classmethod
    def _vl(cls, v):
        vals = v if isinstance(v, list) else [v] if v is not None else []
        if isinstance(v, list) and len(v) not in (1, 2):
            raise ValueError("one area or two [VL1, VL2] (mm^2, within [0, 1000])")
        if any(not (math.isfinite(a) and 0.0 <= a <= 1000.0) for a in vals):
            raise ValueError(f"areas must lie within [0, 1000] mm^2, got {v}")
        return v


class PortSpec(_Strict):
    """Port and circuit volumes [cm^3] and port areas [mm^2]; null: the gearmodel default."""

    inlet_volume_cm3: float | None = Field(default=None, gt=0.0, le=1e6)
    outlet_volume_cm3: float | None = Field(default=None, gt=0.0, le=1e6)
    line_volume_cm3: float | None = Field(default=None, gt=0.0, le=1e6)
    inlet_area_mm2: float | None = Field(default=None, gt=0.0, le=1e6)
    outlet_area_mm2: float | None = Field(default=None, gt=0.0, le=1e6)


class SolverSpec(_Strict):
    """:class:`gearmodel.simulation.solver.SimulationOptions` (``atol`` in bar)."""

    method: Literal["BDF", "LSODA", "Radau"] = "BDF"
    rtol: float = Field(default=1e-4, ge=1e-10, le=0.1)
    atol_bar: float = Field(default=0.002, ge=1e-9, le=10.0)
    max_revolutions: int = Field(default=40, ge=1, le=1000)
    min_revolutions: int = Field(default=3, ge=1, le=1000)
    periodic_tol: float = Field(default=2e-3, gt=0.0, lt=1.0)
    samples_per_revolution: int | None = Field(default=None, ge=8, le=1000000)
    restriction_iterations: int = Field(default=20, ge=0, le=1000)
    cq_max: float = Field(default=0.7, gt=0.0, le=1.0)
    lambda_crit: float = Field(default=1000.0, gt=0.0, le=1e7)
    choking: bool = True

    @model_validator(mode="after")
    def _revolutions(self):
        if self.min_revolutions > self.max_revolutions:
            raise ValueError(f"solver.min_revolutions = {self.min_revolutions} must not exceed "
                             f"solver.max_revolutions = {self.max_revolutions} "
                             "(allowed: 1 <= min_revolutions <= max_revolutions)")
        return self


class SimulationFile(_Strict):
    """A simulation: design, operating point, circuit, fluid, grooves, leakage, ports, solver."""

    name: str = ""
    description: str = ""
    design: str | dict
    operating_point: OperatingPointSpec = OperatingPointSpec()
    circuit: Literal["VT", "RT"] = "VT"
    fluid: Literal[FLUID_NAMES] = "iso-vg46-table11"
    grooves: str | None = None
    geometry: GeometrySpec = GeometrySpec()
    leakage: LeakageSpec = LeakageSpec()
    ports: PortSpec = PortSpec()
    solver: SolverSpec = SolverSpec()

    @field_validator("circuit", mode="before")
    @classmethod
    def _upper(cls, v):
        return v.upper() if isinstance(v, str) else v

    @field_validator("grooves", mode="before")
    @classmethod
    def _grooves(cls, v):
        if v is False:
            return "none"
        if v is None:
            return v
        if v not in groove_choices():
            raise ValueError(f"unknown groove layout '{v}' (allowed: "
                             f"{', '.join(groove_choices())})")
        return v

    @field_validator("design")
    @classmethod
    def _design(cls, v):
        if isinstance(v, str) and not v.strip():
            raise ValueError("a shipped design name, a design YAML path or a design mapping")
        return v

    @model_validator(mode="after")
    def _rt(self):
        if self.circuit == "RT" and self.operating_point.delta_p_bar <= 0.0:
            raise ValueError(
                f"operating_point.delta_p_bar = {self.operating_point.delta_p_bar:g} with "
                "circuit RT: the outlet pressure must be above the inlet pressure, the "
                "restriction needs a pressure drop (allowed: delta_p_bar > 0 bar, or circuit VT)")
        return self


def is_simulation_data(data):
    """Whether a parsed YAML mapping is a simulation file (it has a ``design`` key)."""
    return isinstance(data, dict) and "design" in data


def validate(data, where):
    """:class:`SimulationFile` of a mapping; errors are one-line :class:`InputError`."""
    check_keys(data, where)
    return validate_model(SimulationFile, data, where)


def load_simulation(path):
    """Read and validate a simulation YAML; returns ``(spec, folder of the file)``."""
    data = read_yaml(path, "simulation")
    where = str(Path(path))
    if not is_simulation_data(data):
        raise InputError(f"{where}: not a simulation file (a simulation file has a top-level "
                         "'design' key)")
    return validate(data, where), Path(path).resolve().parent


# ----------------------------------------------------------------------------------------
# resolution into SI objects
# ----------------------------------------------------------------------------------------
@dataclasses.dataclass
class Prepared:
    """A validated simulation resolved against its design, ready to run (SI units).

    ``spec`` is the :class:`SimulationFile` with every default filled in and the design
    inline (what ``simulation.yaml`` holds); ``pair`` the involute :class:`gearmodel.GearPair`
    (at the operating centre distance) or ``cchgp`` the :class:`gearmodel.data.families.CchgpDesign`.
    """

    spec: SimulationFile
    where: str
    family: str                      # "involute" | "cchgp"
    design_name: str
    teeth: int
    pair: object = None
    cchgp: object = None
    steps: int = 0
    center_distance: float | None = None     # [m]
    casing_radius: float | None = None       # [m]
    opening_angle: float = math.pi / 3       # [rad]
    geometry_file: Path | None = None
    operating_point: object = None
    options: object = None
    leakage: object = None
    ports: object = None
    vl_area: object = None
    #: notes for the user (e.g. a shipped groove layout rebuilt for another design)
    warnings: list = dataclasses.field(default_factory=list)

    @property
    def grooves(self):
        return self.spec.grooves

    @property
    def circuit(self):
        return self.spec.circuit

    @property
    def fluid(self):
        return self.spec.fluid


def _design_mapping(design, base_dir, where):
    """``(mapping, where)`` of the ``design`` value: a name, a path or an inline mapping."""
    if isinstance(design, dict):
        data = dict(design)
        check_keys(data, f"{where}: design")
        return data, f"{where}: design"
    from gearmodel.data.design_files import parameter_set_names

    text = str(design)
    if text not in parameter_set_names() and base_dir is not None and not Path(text).is_absolute():
        cand = Path(base_dir) / text
        if cand.exists():
            text = str(cand)
    return read_design(text)


def _involute_pair(data, where):
    from gearmodel.data.design_files import DesignFile

    if data.get("family") in ("cosine",):
        raise InputError(f"{where}: family 'cosine' has no chamber model for the simulator "
                         "(allowed families: involute-asymmetric, involute-symmetric, cchgp)")
    return validate_model(DesignFile, data, where).to_pair(where)


def _cchgp_design(data, where):
    from gearmodel.data.families import CchgpDesign

    return validate_model(CchgpDesign, data, where)


def prepare(spec, where="simulation", base_dir=None, geometry_table=None):
    """Resolve ``spec`` against its design: SI objects and the fully resolved spec.

    ``geometry_table`` (a :class:`gearmodel.chambers.table.GeometryTable`) or
    ``spec.geometry.file`` give a saved table; its steps, centre distance, casing radius and
    opening angle are then used (explicit different values are an error).
    """
    from gearmodel.chambers.table import default_steps
    from gearmodel.network.builder import LeakageSettings, PortSettings
    from gearmodel.simulation.solver import OperatingPoint, SimulationOptions

    data, dwhere = _design_mapping(spec.design, base_dir, where)
    cchgp = data.get("family") == "cchgp"
    g = spec.geometry
    prep = Prepared(spec=spec, where=where, family="cchgp" if cchgp else "involute",
                    design_name="", teeth=0)
    if cchgp:
        d = _cchgp_design(data, dwhere)
        prep.cchgp, prep.teeth, prep.design_name = d, d.teeth, d.name or str(spec.design)
        if g.center_distance_mm is not None:
            raise InputError(f"{where}: geometry.center_distance_mm: not available for family "
                             "cchgp (the pitch centre distance m_t N is used; open the axial "
                             "leakage with leakage.axial_leakage_area_mm2)")
        if spec.grooves not in (None, "none"):
            raise InputError(f"{where}: grooves: '{spec.grooves}': the cchgp family takes no "
                             "relief grooves (allowed: none)")
        grooves = "none"
        module_mm = d.transverse_module_mm
        cd = _si(d.transverse_module_mm * d.teeth, MM)
        rc = (g.casing_radius_mm if g.casing_radius_mm is not None else d.casing_radius_mm)
        oa = (g.opening_angle_deg if g.opening_angle_deg is not None
              else d.casing_opening_start_deg if d.casing_opening_start_deg is not None else 60.0)
        gap_default = (d.axial_gap_each_side_mm * 1e3 if d.axial_gap_each_side_mm is not None
                       else 20.0)
        ra_mm = d.addendum_radius_mm
        if ra_mm is None:
            from gearmodel.profiles import cchgp as cchgp_profile

            ra_mm = float(cchgp_profile.tip_radius(module_mm * d.teeth / 2.0, d.teeth,
                                                   math.radians(d.transverse_pressure_angle_deg)))
        if rc is not None and not rc > ra_mm:
            raise InputError(f"{where}: geometry.casing_radius_mm = {rc:g}: allowed above the "
                             f"tip radius {ra_mm:g} mm")
    else:
        pair = _involute_pair(data, dwhere)
        if pair.module is None or pair.width is None:
            raise InputError(f"{dwhere}: the simulator needs 'module_mm' and 'width_mm'")
        module_mm = pair.module * 1e3
        if g.center_distance_mm is not None:
            pair = dataclasses.replace(pair, center_distance=_si(g.center_distance_mm, MM))
        prep.pair, prep.teeth = pair, pair.teeth
        prep.design_name = pair.name or str(spec.design)
        grooves = spec.grooves or "section4.4"
        cd = pair.center_distance
        rc, oa = g.casing_radius_mm, (g.opening_angle_deg if g.opening_angle_deg is not None
                                      else 60.0)
        gap_default = 20.0
        # refuse a centre distance or casing the gears cannot run in before any work
        check_operating_geometry(pair, pair.center_distance, _si(rc, MM), where=f"{where}: geometry")
    z = prep.teeth
    steps = g.steps
    if steps is not None and steps % (2 * z):
        raise InputError(f"{where}: geometry.steps = {steps}: must be a multiple of 2N = {2 * z} "
                         f"(allowed: {MIN_STEPS} .. 100000 in multiples of {2 * z}, e.g. "
                         f"{default_steps(z)})")
    prep.steps = default_steps(z) if steps is None else int(steps)
    prep.center_distance = cd
    prep.casing_radius = _si(rc, MM)
    prep.opening_angle = math.radians(oa)
    # a saved table fixes the geometry
    gfile = g.file
    if geometry_table is None and gfile is not None:
        p = Path(gfile)
        if base_dir is not None and not p.is_absolute():
            p = Path(base_dir) / p
        prep.geometry_file = p
        geometry_table = load_table(p, "geometry.file")
    if geometry_table is not None:
        _adopt_table(prep, geometry_table, g, module_mm)
    # leakage, ports, solver, operating point
    lk = spec.leakage
    gap_um = lk.lateral_gap_um if lk.lateral_gap_um is not None else gap_default
    try:
        prep.operating_point = OperatingPoint.from_delta_p(
            spec.operating_point.speed_rpm, spec.operating_point.delta_p_bar,
            spec.operating_point.inlet_bar)
        prep.leakage = LeakageSettings(
            enabled=lk.enabled, radial_clearance=_si(lk.radial_clearance_um, UM),
            lateral_gap=_si(gap_um, UM), shaft_radius=_si(lk.shaft_radius_mm, MM),
            eccentricity1=tuple(_si(x, UM) for x in lk.eccentricity1_um),
            eccentricity2=tuple(_si(x, UM) for x in lk.eccentricity2_um),
            journal_drain=lk.journal_drain, couette=lk.couette)
        pt = spec.ports
        cc = mm2 = 1e-6
        prep.ports = PortSettings(
            inlet_volume=_si(pt.inlet_volume_cm3, cc), outlet_volume=_si(pt.outlet_volume_cm3, cc),
            inlet_area=_si(pt.inlet_area_mm2, mm2), outlet_area=_si(pt.outlet_area_mm2, mm2),
            line_volume=_si(pt.line_volume_cm3, cc))
        s = spec.solver
        prep.options = SimulationOptions(
            cq_max=s.cq_max, lambda_crit=s.lambda_crit, choking=s.choking, method=s.method,
            rtol=s.rtol, atol=_si(s.atol_bar, BAR), max_revolutions=s.max_revolutions,
            min_revolutions=s.min_revolutions, periodic_tol=s.periodic_tol,
            samples_per_revolution=s.samples_per_revolution,
            restriction_iterations=s.restriction_iterations)
    except ValueError as exc:
        raise InputError(f"{where}: {_first_line(exc)}") from None
    if lk.axial_leakage_area_mm2 is not None:
        if not cchgp:
            raise InputError(f"{where}: leakage.axial_leakage_area_mm2: only for family cchgp "
                             "(allowed: null for involute pumps)")
        v = lk.axial_leakage_area_mm2
        vals = v if isinstance(v, list) else [v]
        prep.vl_area = (tuple(_si(a, 1e-6) for a in vals) if len(vals) > 1
                        else _si(vals[0], 1e-6))
    # the fully resolved spec (what simulation.yaml holds)
    geo = {"steps": prep.steps,
           "center_distance_mm": None if cchgp else _round(prep.center_distance / MM),
           "casing_radius_mm": None if prep.casing_radius is None else _round(prep.casing_radius / MM),
           "opening_angle_deg": _round(math.degrees(prep.opening_angle)), "file": None}
    inline = {k: v for k, v in data.items()}
    prep.spec = spec.model_copy(update={
        "design": inline, "grooves": grooves,
        "name": spec.name or prep.design_name,
        "geometry": GeometrySpec(**geo),
        "leakage": lk.model_copy(update={"lateral_gap_um": gap_um})})
    return prep


def _si(value, factor):
    """``value * factor`` rounded to 15 significant digits: edge units to SI without the
    representation noise of the product (``20 um`` is ``2e-05 m``, not ``1.9999999999999998e-05``)."""
    return None if value is None else float(f"{value * factor:.15g}")


def _round(x, digits=12):
    return float(f"{x:.{digits}g}")


def _first_line(exc):
    return str(exc).splitlines()[0] if str(exc) else type(exc).__name__


def load_table(path, what="--geometry"):
    """A saved :class:`GeometryTable`; a missing or unreadable file is an :class:`InputError`."""
    from gearmodel.chambers.table import GeometryTable

    p = Path(path)
    if not p.is_file():
        raise InputError(f"{what} {p}: geometry file not found (a geometry.npz written by "
                         "gearopt simulate or gearopt geometry)")
    if not zipfile.is_zipfile(p):
        raise InputError(f"{what} {p}: not a GearOpt geometry table (not an NPZ file; expected "
                         "a geometry.npz written by gearopt simulate or gearopt geometry)")
    try:
        return GeometryTable.load(p)
    except (OSError, EOFError, ValueError, KeyError, TypeError, zipfile.BadZipFile) as exc:
        raise InputError(f"{what} {p}: not a readable GearOpt geometry table "
                         f"({type(exc).__name__}: {_first_line(exc)})") from None


def _close(a, b, rel=1e-6):
    return abs(a - b) <= rel * max(abs(a), abs(b), 1e-30)


def _adopt_table(prep, table, g, module_mm):
    """Check a saved table against the design and take its geometry inputs."""
    where = f"{prep.where}: geometry table"
    if table.family != prep.family:
        raise InputError(f"{where}: family '{table.family}' does not match the design "
                         f"({prep.family})")
    if table.teeth != prep.teeth:
        raise InputError(f"{where}: {table.teeth} teeth, the design has {prep.teeth}")
    width = prep.pair.width if prep.pair is not None else _si(prep.cchgp.width_mm, MM)
    helix = (prep.pair.helix_angle if prep.pair is not None
             else math.radians(prep.cchgp.helix_angle_deg))
    if not _close(table.module, module_mm * MM) or not _close(table.width, width):
        raise InputError(f"{where}: module {table.module / MM:g} mm and width "
                         f"{table.width / MM:g} mm do not match the design "
                         f"({module_mm:g} mm, {width / MM:g} mm)")
    t_helix = float(table.inputs.get("helix_angle_rad", helix))
    if abs(t_helix - helix) > 1e-9:
        raise InputError(f"{where}: helix angle {math.degrees(t_helix):g} deg does not match "
                         f"the design ({math.degrees(helix):g} deg)")
    checks = (("steps", g.steps, table.n_steps, 1),
              ("center_distance_mm", g.center_distance_mm, table.center_distance / MM, 1e-6),
              ("casing_radius_mm", g.casing_radius_mm, table.casing_radius / MM, 1e-6),
              ("opening_angle_deg", g.opening_angle_deg, math.degrees(table.opening_angle), 1e-6))
    for key, given, have, _ in checks:
        if given is not None and not _close(float(given), float(have)):
            raise InputError(f"{where}: geometry.{key} = {given:g} differs from the saved "
                             f"table's {have:g} (leave it out to use the table)")
    prep.steps = table.n_steps
    prep.casing_radius = table.casing_radius
    prep.opening_angle = table.opening_angle
    if prep.pair is not None:
        prep.center_distance = table.center_distance
        prep.pair = dataclasses.replace(prep.pair, center_distance=table.center_distance)


# ----------------------------------------------------------------------------------------
# running
# ----------------------------------------------------------------------------------------
def build_table(prep, n_jobs=1):
    """The :class:`GeometryTable` of a prepared simulation (the chamber model, Chapter 3)."""
    from gearmodel.chambers import table as gt

    if prep.family == "cchgp":
        d = prep.cchgp
        table = gt.cchgp_table(d.teeth, math.radians(d.transverse_pressure_angle_deg),
                               _si(d.transverse_module_mm, MM), _si(d.width_mm, MM),
                               math.radians(d.helix_angle_deg), n_steps=prep.steps,
                               casing_radius=prep.casing_radius,
                               opening_angle=prep.opening_angle, n_jobs=n_jobs)
    else:
        table = gt.involute_table(prep.pair, n_steps=prep.steps,
                                  center_distance=prep.center_distance,
                                  casing_radius=prep.casing_radius,
                                  opening_angle=prep.opening_angle, n_jobs=n_jobs)
    table.inputs.update({"design": prep.design_name, "steps": prep.steps})
    return table


def groove_layout(prep):
    """The :class:`gearmodel.grooves.shapes.GrooveLayout` of ``prep.grooves`` (None for ``none``)."""
    from gearmodel import grooves as gv

    name = prep.grooves
    if prep.family == "cchgp" or name in (None, "none"):
        return None
    try:
        if name == "section4.4":
            if prep.pair.helix_angle:
                # helical faces need different plates (Figure 102): see the layout docstring
                from gearmodel.meshing.helical import helix_rotation

                rot = float(helix_rotation(prep.pair.width, prep.pair.helix_angle,
                                           prep.pair.teeth, prep.pair.module))
                return gv.helical_section44_layout(prep.pair, rot, eta=0.0, name="section4.4")
            return gv.section44_layout(prep.pair, eta=0.0, name="section4.4")
        layout = gv.get_groove_layout(name, prep.pair)
    except ValueError as exc:
        raise InputError(f"{prep.where}: grooves: '{name}': {_first_line(exc)}") from None
    made_for = layout.parameters.get("design")
    if made_for and made_for != prep.pair.name:
        note = (f"groove layout '{name}' was made for '{made_for}'; it is rebuilt by the same "
                f"rule for '{prep.design_name}'")
        if note not in prep.warnings:
            prep.warnings.append(note)
    return layout


def groove_openings(prep, table):
    """Relief-groove openings ``HG1, LG1, HG2, LG2`` [m^2] on the table's grid, or None."""
    from gearmodel.grooves.openings import lateral_openings

    layout = groove_layout(prep)
    if layout is None:
        return None
    return lateral_openings(table, layout).as_dict(table.module)


def execute(prep, table, progress=None):
    """Run the simulator; returns ``(SimulationResult, seconds)``.

    The simulator's own input checks (:class:`gearmodel.errors.InputError`, naming the field)
    are prefixed with the input's name; any other exception (a
    :class:`gearmodel.errors.SolverError` of a failed integration) propagates unchanged.
    """
    from gearmodel.simulation.solver import simulate

    grooves = groove_openings(prep, table)
    t0 = time.perf_counter()
    try:
        res = simulate(table, prep.operating_point, fluid=prep.fluid, circuit=prep.circuit,
                       leakage=prep.leakage, ports=prep.ports, grooves=grooves,
                       options=prep.options, vl_area=prep.vl_area, progress=progress)
    except InputError as exc:
        raise InputError(f"{prep.where}: {_first_line(exc)}") from None
    return res, time.perf_counter() - t0


def resolved_dict(prep, table=None):
    """The fully resolved simulation (plain data) as written to ``simulation.yaml``.

    With the ``table`` used, the geometry values are the table's (the defaults the chamber
    model picked filled in), so the file reproduces the run without the table.
    """
    d = prep.spec.model_dump(mode="json")
    if table is not None:
        d["geometry"].update({
            "steps": int(table.n_steps),
            "center_distance_mm": (None if prep.family == "cchgp"
                                   else _round(table.center_distance / MM)),
            "casing_radius_mm": _round(table.casing_radius / MM),
            "opening_angle_deg": _round(math.degrees(table.opening_angle)), "file": None})
    return d
