"""Pump campaign files (``problem: pump``): requirements in, a pump out.

The file states what a pump maker asks (a displacement, duty points, the circuit, the fluid
and the limits a designer knows) and then how hard to search. Example (every key but
``name``, ``problem``, ``requirements.displacement_cc``, ``requirements.duty_points`` and
``search.teeth`` has a default)::

    name: pump_20cc
    problem: pump
    requirements:
      displacement_cc: 20
      duty_points:                     # the weights weigh the simulated objectives
        - {speed_rpm: 1500, delta_p_bar: 200, weight: 0.5}
        - {speed_rpm: 2500, delta_p_bar: 100, weight: 0.25}
        - {speed_rpm: 800, delta_p_bar: 250, weight: 0.25}
      circuit: VT                      # the load: VT (volume termination) or RT
      fluid: iso-vg46-table11
      limits:
        min_volumetric_efficiency: 0.80   # at every duty point
        max_chamber_pressure_bar: 450
        min_chamber_pressure_bar: 0.2
        max_bearing_load_N: 40000
        max_outer_diameter_mm: 60         # the gears' tip circle
        face_width_mm: [10, 40]
        min_tip_land_mm: 0.1
        module_mm: [2.0, 4.0]
    search:
      family: involute-asymmetric
      teeth: {from: 10, to: 16}
      kinematic: {sobol_designs: 16384, pop_size: 40, generations: 60, islands: 2}
      rerank: {per_teeth: 4}
      simulated: {pop_size: 12, generations: 3}
      steps: 440                       # the search grid (rounded up to a multiple of 2N)
      picks: 2
      grooves: {initial: 6, pop_size: 6, generations: 2}
      map: {speeds_rpm: [800, 1500, 2500], pressures_bar: [100, 200, 250]}
    mcdm: {method: linear, weights: [0.4, 0.3, 0.15, 0.15]}
    seed: 1

The simulated objectives (all minimised, :data:`OBJECTIVES`): the weighted mean of
``1 - eta_v`` over the duty points, the weighted mean of the delivered flow-ripple RMS, the
largest chamber pressure and the largest bearing load over the duty points. The MCDM weights
are in that order.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, field_validator, model_validator

from gearopt.inputs.bounds import Bounds, check_teeth, tooth_range
from gearopt.inputs.common import CampaignBase, Strict

__all__ = ["OBJECTIVES", "STAGES", "PumpCampaign"]

#: the stages of a pump campaign in order (:mod:`gearopt.campaign.pump`; ``stages.json``)
STAGES = ("kinematic", "sizing", "rerank", "search", "picks")

#: the simulated objectives of a pump campaign, in the order of ``mcdm.weights``
OBJECTIVES = ("leakage", "flow_ripple_rms_lpm", "max_chamber_pressure_bar",
              "bearing_load_max_N")


def _pair(v, name, lo, hi):
    if v is None:
        return v
    if len(v) != 2 or not (lo <= v[0] < v[1] <= hi):
        raise ValueError(f"{name}: two values [low, high] with {lo} <= low < high <= {hi}, "
                         f"got {list(v)}")
    return v


class DutyPoint(Strict):
    speed_rpm: float = Field(gt=0.0, le=20000.0)
    delta_p_bar: float = Field(ge=1.0, le=1000.0)
    weight: float = Field(default=1.0, gt=0.0, le=1e6)
    inlet_bar: float = Field(default=1.0, gt=0.0, le=100.0)


class Limits(Strict):
    """What a designer knows the pump must meet; ``None``: no limit."""

    min_volumetric_efficiency: float = Field(default=0.0, ge=0.0, lt=1.0)
    max_chamber_pressure_bar: float | None = Field(default=None, gt=0.0, le=10000.0)
    min_chamber_pressure_bar: float | None = Field(default=None, ge=0.0, le=100.0)
    max_bearing_load_N: float | None = Field(default=None, gt=0.0, le=1e8)
    #: the gears' tip circle (2 r_a)
    max_outer_diameter_mm: float | None = Field(default=None, gt=0.0, le=2000.0)
    face_width_mm: tuple[float, float] = (1.0, 500.0)
    min_tip_land_mm: float = Field(default=0.0, ge=0.0, le=20.0)
    module_mm: tuple[float, float] = (0.2, 50.0)

    @field_validator("face_width_mm")
    @classmethod
    def _width(cls, v):
        return _pair(v, "face_width_mm", 0.1, 2000.0)

    @field_validator("module_mm")
    @classmethod
    def _module(cls, v):
        return _pair(v, "module_mm", 0.05, 100.0)


class Requirements(Strict):
    displacement_cc: float = Field(gt=0.0, le=5000.0)
    duty_points: list[DutyPoint] = Field(min_length=1, max_length=10)
    circuit: Literal["VT", "RT"] = "VT"
    fluid: str = "iso-vg46-table11"
    limits: Limits = Limits()


class Kinematic(Strict):
    """Stage 1: the kinematic campaign of every tooth count (Sobol, NSGA-II islands)."""

    sobol_designs: int = Field(default=16384, ge=64, le=1 << 24)
    pop_size: int = Field(default=40, ge=4, le=10000)
    generations: int = Field(default=60, ge=1, le=100000)
    islands: int = Field(default=2, ge=1, le=64)


class Rerank(Strict):
    """Stage 3: designs of each tooth count's kinematic front simulated (spread along it)."""

    per_teeth: int = Field(default=4, ge=1, le=100)


class Simulated(Strict):
    """Stage 4: NSGA-II on the simulated objectives, seeded with stage 3."""

    pop_size: int = Field(default=12, ge=4, le=1000)
    generations: int = Field(default=3, ge=0, le=1000)


class Grooves(Strict):
    """Stage 5: the groove campaign of each pick at its duty points (``problem: grooves``)."""

    initial: int = Field(default=6, ge=2, le=1000)
    pop_size: int = Field(default=6, ge=2, le=1000)
    generations: int = Field(default=2, ge=0, le=1000)


class MapGrid(Strict):
    """Stage 5: the operating map of each pick (default: the duty points' speeds and
    pressures)."""

    speeds_rpm: list[float] | None = Field(default=None, min_length=1, max_length=20)
    pressures_bar: list[float] | None = Field(default=None, min_length=1, max_length=20)

    @field_validator("speeds_rpm", "pressures_bar")
    @classmethod
    def _positive(cls, v):
        if v is not None and not all(math.isfinite(x) and 0.0 < x <= 20000.0 for x in v):
            raise ValueError(f"values in (0, 20000], got {v}")
        return v


class Search(Strict):
    family: Literal["involute-asymmetric", "involute-symmetric"] = "involute-asymmetric"
    teeth: list[int]
    bounds: Bounds = Bounds()
    kinematic: Kinematic = Kinematic()
    rerank: Rerank = Rerank()
    simulated: Simulated = Simulated()
    #: the face width in modules a design is sized with before the limits move it
    width_modules: float = Field(default=10.0, gt=0.5, le=100.0)
    #: the search grid (rounded up to a multiple of 2N per tooth count)
    steps: int = Field(default=440, ge=60, le=20000)
    min_revolutions: int = Field(default=2, ge=1, le=100)
    max_revolutions: int = Field(default=6, ge=1, le=200)
    picks: int = Field(default=2, ge=1, le=20)
    grooves: Grooves = Grooves()
    map: MapGrid = MapGrid()

    _tooth_range = field_validator("teeth", mode="before")(tooth_range)
    _teeth = field_validator("teeth")(check_teeth)

    @model_validator(mode="after")
    def _revs(self):
        if self.min_revolutions > self.max_revolutions:
            raise ValueError(f"min_revolutions = {self.min_revolutions} exceeds "
                             f"max_revolutions = {self.max_revolutions} (allowed min <= max)")
        return self


class Mcdm4(Strict):
    method: Literal["linear", "pseudo-weights", "asf"] = "linear"
    weights: tuple[float, float, float, float] = (0.4, 0.3, 0.15, 0.15)

    @field_validator("weights")
    @classmethod
    def _weights(cls, w):
        if not all(math.isfinite(x) for x in w) or min(w) < 0 or sum(w) <= 0:
            raise ValueError("weights must be four finite numbers >= 0 with a positive sum "
                             f"(in the order {', '.join(OBJECTIVES)}), got {list(w)}")
        return w


class PumpCampaign(CampaignBase):
    """A pump campaign: requirements in, picks that meet them out (:mod:`gearopt.campaign.pump`)."""

    problem: Literal["pump"]
    requirements: Requirements
    search: Search
    mcdm: Mcdm4 = Mcdm4()
    #: pymoo seeds NumPy's legacy generator, which takes 32 bits
    seed: int = Field(default=1, ge=0, le=2**32 - 1)

    def resolved(self):
        """Plain dict with every default filled in (saved with the run)."""
        d = self.model_dump(mode="json")
        d["search"]["bounds"] = {k: list(v) for k, v in
                                 self.search.bounds.resolved(self.search.family).items()}
        return d
