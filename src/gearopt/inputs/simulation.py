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
                                       # delivery); section4.4-overlap (with a 1 deg porting
                                       # overlap); none | a shipped layout (CCHGP: none only)
    geometry:
      steps: 1452                      # per revolution, a multiple of 2N; default simulation_steps(N)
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
      radial_law: outline              # tip gaps from the tooth outline; table6: the flat land
      tip_loss_coefficient: 1.5        # entrance + exit loss of the tip channel (outline law)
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
      states: mass                     # mass (conserves mass exactly) | pressure
      max_evaluations: 1000000         # ODE evaluations per revolution before the run fails
      kernel: compiled                 # compiled (fixed gears, no films) | numpy (reference)
    mechanics:                         # involute pumps (Sections 5.7-5.8.4)
      micromotion: false               # true: the four journals move with the loads (same ODE)
      journal: {radius_mm: null, length_mm: null, clearance_um: 50}
                                       # radius default 0.6 x root radius, below the root
                                       # radius; length default min(2 radius, face width),
                                       # at most the face width
      mesh_stiffness_N_per_mm_um: 14   # dual-flank correction (Eq 239), ISO 6336-1 c'
      casing_stiffness_N_per_mm_um: 14 # a tip on the rigid casing
      sections: 20                     # axial sections of the tip gaps and the wear
      casing: {wear: none, profile: null}
                                       # wear: record -> casing.npz; profile: a casing.npz
      center_distances: 2              # geometry tables over the centre distances the
                                       # journals allow, blended; 1: the nominal one only
                                       # (default 2; a CCHGP allows 1 only, its default)
      metal_contact: 0.999             # journal e/C that stops the run (metal contact)

:func:`load_simulation` reads and validates one (unknown keys and values out of range are
one-line :class:`InputError` messages naming the key and the allowed range);
:func:`gearopt.inputs.simulation_si.prepare` resolves it against its design into SI objects,
and :func:`gearopt.services.simulate.build_table`, ``groove_openings`` and ``execute`` run it.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    field_validator,
    model_validator,
)

from gearmodel.data.validation import (
    check_keys,
    read_yaml,
    validate_model,
)
from gearmodel.fluid.parameters import FLUIDS
from gearmodel.grooves.layouts import groove_layout_names
from gearmodel.lubrication.mesh import MAX_TRIANGLES, MIN_TRIANGLES
from gearopt.errors import InputError
from gearopt.inputs.limits import MAX_STEPS

__all__ = ["SimulationFile", "groove_choices", "is_simulation_data", "load_simulation", "validate"]

MIN_STEPS = 60
#: groove choices besides the shipped layouts
GROOVE_KEYWORDS = ("none", "section4.4", "section4.4-overlap")
#: the porting overlap of ``section4.4-overlap`` [deg of gear rotation] (Section 4.4.1)
PORTING_OVERLAP_DEG = 1.0
FLUID_NAMES = tuple(FLUIDS)


def groove_choices():
    """Allowed values of ``grooves``: ``none``, ``section4.4`` (eta = 0, the exact maximum-delivery
    placement), ``section4.4-overlap`` (the same with Section 4.4.1's 1 deg porting overlap, the
    practical layout the design checks use) and the shipped layouts."""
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

    steps: int | None = Field(default=None, ge=MIN_STEPS, le=MAX_STEPS)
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
    radial_law: Literal["outline", "table6"] = "outline"
    tip_loss_coefficient: float = Field(default=1.5, ge=0.0, le=10.0)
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
    """:class:`gearmodel.simulation.options.SimulationOptions` (``atol`` in bar)."""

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
    states: Literal["mass", "pressure"] = "mass"
    max_evaluations: int = Field(default=1_000_000, ge=100, le=10**9)
    kernel: Literal["compiled", "numpy"] = "compiled"

    @model_validator(mode="after")
    def _revolutions(self):
        if self.min_revolutions > self.max_revolutions:
            raise ValueError(f"solver.min_revolutions = {self.min_revolutions} must not exceed "
                             f"solver.max_revolutions = {self.max_revolutions} "
                             "(allowed: 1 <= min_revolutions <= max_revolutions)")
        return self


class JournalSpec(_Strict):
    """Journal bearings (mm, um): the same for all four."""

    radius_mm: float | None = Field(default=None, gt=0.0, le=1e4)
    length_mm: float | None = Field(default=None, gt=0.0, le=1e4)
    clearance_um: float = Field(default=50.0, gt=0.0, le=5000.0)


class CasingSpec(_Strict):
    """``wear: record`` (a break-in run that writes ``casing.npz``), or ``profile: FILE`` (a
    worn casing of an earlier wear run, relative to this file)."""

    wear: Literal["record", "none"] = "none"
    profile: str | None = None


class MechanicsSpec(_Strict):
    """Moving gears (:class:`gearmodel.mechanics.micromotion.MechanicsSettings`)."""

    micromotion: bool = False
    journal: JournalSpec = JournalSpec()
    mesh_stiffness_N_per_mm_um: float = Field(default=14.0, gt=0.0, le=1e4)
    casing_stiffness_N_per_mm_um: float = Field(default=14.0, gt=0.0, le=1e4)
    sections: int = Field(default=20, ge=1, le=200)
    casing: CasingSpec = CasingSpec()
    center_distances: int | None = Field(default=None, ge=1, le=9)
    metal_contact: float = Field(default=0.999, ge=0.5, lt=1.0)

    @model_validator(mode="after")
    def _needs_motion(self):
        if not self.micromotion and (self.casing.wear == "record" or self.casing.profile):
            raise ValueError("mechanics.casing: a wear run or a worn casing needs "
                             "mechanics.micromotion: true (allowed with micromotion only)")
        if self.casing.wear == "record" and self.sections < 20:
            raise ValueError(f"mechanics.sections = {self.sections}: a wear run records the "
                             "casing at >= 20 axial sections (allowed [20, 200])")
        return self


class LateralSpec(_Strict):
    """Lateral lubricating films (:class:`gearmodel.lubrication.films.LateralSettings`)."""

    model: Literal["fixed", "reynolds"] = "fixed"
    mesh: Literal["coarse", "medium", "fine"] | int = "medium"
    gap_um: float = Field(default=20.0, ge=0.5, le=500.0)
    axial: Literal["static", "dynamic"] = "static"
    pistons_mm: list[float] = Field(default_factory=lambda: [0.0, 0.0], min_length=2,
                                    max_length=2)
    steps: int = Field(default=90, ge=12, le=3600)
    min_film_um: float = Field(default=1.0, gt=0.0, le=100.0)
    wedge: bool = True

    @field_validator("pistons_mm")
    @classmethod
    def _pistons(cls, v):
        if any(not (0.0 <= d <= 200.0) for d in v):
            raise ValueError(f"lateral.pistons_mm = {v}: allowed two diameters in [0, 200] mm "
                             "(driver, driven)")
        return v

    @field_validator("mesh")
    @classmethod
    def _mesh(cls, v):
        if isinstance(v, int) and not MIN_TRIANGLES <= v <= MAX_TRIANGLES:
            raise ValueError(f"lateral.mesh = {v}: allowed coarse, medium, fine or a triangle "
                             f"count in [{MIN_TRIANGLES}, {MAX_TRIANGLES}]")
        return v

    @model_validator(mode="after")
    def _film(self):
        if self.min_film_um >= self.gap_um:
            raise ValueError(f"lateral.min_film_um = {self.min_film_um:g}: allowed below "
                             f"lateral.gap_um = {self.gap_um:g}")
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
    mechanics: MechanicsSpec = MechanicsSpec()
    lateral: LateralSpec = LateralSpec()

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
        if isinstance(v, str) and v.lower().endswith((".yaml", ".yml")):
            return v                    # a groove-layout file, read in prepare (relative to the file)
        if v not in groove_choices():
            raise ValueError(f"unknown groove layout '{v}' (allowed: "
                             f"{', '.join(groove_choices())}, or a groove-layout .yaml file)")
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
