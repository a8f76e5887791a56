"""Groove campaign files (``problem: grooves``): relief grooves optimised by the
simulator (Section 8.3).

Example (every key but ``name``, ``problem`` and ``simulation`` has a default)::

    name: grooves_gear1
    problem: grooves
    simulation: simulations/gear1-grooves.yaml   # design, fluid, leakage; its grooves are the baseline
    operating_points:                            # default: the simulation file's point and circuit
      - {speed_rpm: 2000, delta_p_bar: 200, circuit: VT, weight: 1.0}
    variables: {symmetry: free, faces: same, backflow: false}
    objectives: [flow_ripple_rms_lpm, max_chamber_pressure_bar]
    constraints:
      - min_chamber_pressure_bar >= baseline - 0.05
      - volumetric_efficiency >= baseline - 0.01
    search: {initial: 12, pop_size: 8, generations: 3, steps: 364}
    final: {count: 1}
    mcdm: {method: linear, weights: [0.5, 0.5]}
    seed: 1
    n_jobs: 2

Objectives are minimised (``{key: volumetric_efficiency, sense: max}`` maximises), as the
weighted mean over the operating points. A constraint ``KEY >= RHS`` or ``KEY <= RHS`` holds at
every operating point; ``RHS`` is a number or ``baseline`` (the shipped layout's value at that
point) with an optional ``+ V``, ``- V`` or ``* V``. Keys are the summary keys of ``gearopt
simulate`` (:data:`SUMMARY_KEYS`) and the geometric ``short_circuit_mm2``
(:func:`gearmodel.grooves.space.short_circuit_area`, checked before any simulation; default
constraint ``short_circuit_mm2 <= 0.001``).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Literal

from pydantic import Field, field_validator, model_validator

from gearmodel.data.design_files import parameter_set_names
from gearopt.inputs.common import CampaignBase, Strict

__all__ = ["SUMMARY_KEYS", "GrooveCampaign", "parse_constraint"]

#: summary keys of ``gearopt simulate`` a groove campaign may optimise or constrain
SUMMARY_KEYS = ("volumetric_efficiency", "mean_outlet_flow_lpm", "flow_ripple_p2p_lpm",
                "flow_ripple_rms_lpm", "pressure_ripple_p2p_bar", "mean_delivery_pressure_bar",
                "max_chamber_pressure_bar", "min_chamber_pressure_bar",
                "max_gas_volume_fraction", "shaft_torque_Nm")
#: keys computed from the groove geometry alone (no simulation)
GEOMETRIC_KEYS = ("short_circuit_mm2",)

_CONSTRAINT = re.compile(
    r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*(>=|<=)\s*(?:(baseline)\s*(?:([+\-*])\s*([0-9.eE+\-]+))?"
    r"|([+\-]?[0-9.eE+\-]+))\s*$")


def parse_constraint(text):
    """``(key, op, relative_to_baseline, operator, value)`` of a constraint string.

    ``"volumetric_efficiency >= baseline - 0.01"`` -> ``("volumetric_efficiency", ">=", True,
    "-", 0.01)``; ``"min_chamber_pressure_bar >= 0.3"`` -> ``(..., ">=", False, None, 0.3)``.
    """
    m = _CONSTRAINT.match(str(text))
    allowed = SUMMARY_KEYS + GEOMETRIC_KEYS
    if m is None:
        raise ValueError(f"constraint {text!r}: allowed 'KEY >= NUMBER', 'KEY <= NUMBER' or "
                         "'KEY >= baseline [+|-|* NUMBER]'")
    key, op, base, sym, num, plain = m.groups()
    if key not in allowed:
        raise ValueError(f"constraint {text!r}: unknown key {key!r} (allowed: "
                         f"{', '.join(allowed)})")
    try:
        value = float(num if base else plain) if (num or plain) else None
    except ValueError:
        raise ValueError(f"constraint {text!r}: {num or plain!r} is not a number") from None
    if base and key in GEOMETRIC_KEYS:
        raise ValueError(f"constraint {text!r}: {key} has no baseline value; give a number")
    return key, op, bool(base), sym, value


def constraint_bound(parsed, baseline_value):
    """The bound of a parsed constraint given the baseline's value of its key."""
    _, _, rel, sym, value = parsed
    if not rel:
        return value
    if sym is None:
        return baseline_value
    return {"+": baseline_value + value, "-": baseline_value - value,
            "*": baseline_value * value}[sym]


class OperatingPoint(Strict):
    speed_rpm: float = Field(gt=0.0, le=20000.0)
    delta_p_bar: float = Field(ge=0.0, le=1000.0)
    circuit: Literal["VT", "RT"] | None = None
    inlet_bar: float | None = Field(default=None, gt=0.0, le=100.0)
    weight: float = Field(default=1.0, gt=0.0, le=1e6)


class Variables(Strict):
    symmetry: Literal["free", "mirror", "point"] = "free"
    faces: Literal["same", "separate"] = "same"
    backflow: bool = False
    #: pre-compression notches at the delivery-side casing edge (notch_length_deg, _width_mm)
    notch: bool = False


class Objective(Strict):
    key: str
    sense: Literal["min", "max"] = "min"

    @field_validator("key")
    @classmethod
    def _key(cls, v):
        if v not in SUMMARY_KEYS:
            raise ValueError(f"objective {v!r}: allowed {', '.join(SUMMARY_KEYS)}")
        return v


class Search(Strict):
    #: Sobol candidates with a buildable, short-circuit-free geometry simulated first
    initial: int = Field(default=12, ge=2, le=10000)
    #: Sobol points screened (geometry only) to find them
    screen: int = Field(default=1024, ge=2, le=1 << 20)
    #: Section 4.4 layouts at these delivery-reduction ratios join the first population
    #: (with the baseline): the kinematic theory's own family of timings
    seed_etas: list[float] = Field(default=[0.25, 0.5], max_length=20)
    pop_size: int = Field(default=8, ge=2, le=10000)
    generations: int = Field(default=3, ge=0, le=10000)
    #: geometry grid of the search (default: the simulation file's); the selected layouts
    #: are re-simulated on the simulation file's grid
    steps: int | None = Field(default=None, ge=60, le=20000)
    min_revolutions: int = Field(default=2, ge=1, le=100)
    #: cycle-to-cycle change that ends a candidate's run (the simulation file's applies to
    #: the baseline and the full-grid re-simulations)
    periodic_tol: float = Field(default=1e-2, gt=0.0, le=0.1)
    max_revolutions: int = Field(default=6, ge=1, le=200)
    #: candidates start from the baseline's periodic state at their operating point
    warm_start: bool = True
    crossover_eta: float = Field(default=10.0, gt=0.0, le=100.0)
    mutation_eta: float = Field(default=10.0, gt=0.0, le=100.0)

    @field_validator("seed_etas")
    @classmethod
    def _etas(cls, v):
        if any(not 0.0 <= e <= 1.0 for e in v):
            raise ValueError(f"delivery-reduction ratios must lie within [0, 1], got {v}")
        return v

    @model_validator(mode="after")
    def _revs(self):
        if self.min_revolutions > self.max_revolutions:
            raise ValueError(f"min_revolutions = {self.min_revolutions} exceeds max_revolutions "
                             f"= {self.max_revolutions} (allowed min <= max)")
        return self


class Final(Strict):
    #: selected layouts re-simulated at full resolution (the MCDM pick first, then the
    #: front's best of the first objective)
    count: int = Field(default=1, ge=1, le=20)


class GrooveCampaign(CampaignBase):
    """A groove campaign: one fixed design, the groove variables, simulated objectives."""

    problem: Literal["grooves"]
    #: a simulation YAML (relative to the campaign file) or a shipped design name
    simulation: str
    operating_points: list[OperatingPoint] = []
    variables: Variables = Variables()
    objectives: list[Objective] = Field(
        default=["flow_ripple_rms_lpm", "max_chamber_pressure_bar"], validate_default=True)
    #: the shipped Section 4.4 layouts reach 0.19 bar abs in the mesh at 2000 rpm / 200 bar,
    #: so the default bounds the lowest pressure by the baseline's, not by an absolute value
    constraints: list[str] = Field(default=["min_chamber_pressure_bar >= baseline - 0.05",
                                            "volumetric_efficiency >= baseline - 0.01"],
                                   validate_default=True)
    search: Search = Search()
    final: Final = Final()
    #: pymoo seeds NumPy's legacy generator, which takes 32 bits
    seed: int = Field(default=1, ge=0, le=2**32 - 1)

    @field_validator("objectives", mode="before")
    @classmethod
    def _objective_names(cls, v):
        if not isinstance(v, list):
            # pydantic reports a ValueError as a validation error (a TypeError would escape)
            raise ValueError("a list of summary keys or {key, sense} mappings")  # noqa: TRY004
        return [{"key": o} if isinstance(o, str) else o for o in v]

    @field_validator("objectives")
    @classmethod
    def _objectives(cls, out):
        if not 1 <= len(out) <= 3:
            raise ValueError(f"needs 1 to 3 objectives, got {len(out)}")
        keys = [o.key for o in out]
        if len(set(keys)) != len(keys):
            raise ValueError(f"objectives must not repeat, got {keys}")
        return out

    @field_validator("constraints")
    @classmethod
    def _constraints(cls, v):
        for c in v:
            parse_constraint(c)
        if not any(parse_constraint(c)[0] == "short_circuit_mm2" for c in v):
            v = list(v) + ["short_circuit_mm2 <= 0.001"]
        return v

    @model_validator(mode="after")
    def _mcdm(self):
        if len(self.objectives) != 2 and self.mcdm.weights != (0.5, 0.5):
            raise ValueError("mcdm.weights: two weights need two objectives")
        return self

    def resolved(self):
        """Plain dict with every default filled in (saved with the run)."""
        d = self.model_dump(mode="json")
        d["objectives"] = [o.model_dump() for o in self.objectives]
        return d


def simulation_path(campaign, campaign_path):
    """The simulation input of a campaign: a shipped design name, or a path resolved against
    the campaign file's folder."""
    s = campaign.simulation
    if s in parameter_set_names():
        return s
    p = Path(s)
    if not p.is_absolute() and campaign_path is not None:
        p = Path(campaign_path).resolve().parent / p
    if not p.is_file():
        raise ValueError(f"simulation: {s!r} is neither a shipped design nor a file "
                         f"(looked for {p})")
    return str(p)
