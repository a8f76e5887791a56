"""Campaign files: a pydantic schema that rejects unknown keys and names bad ones.

Example (all keys but ``name`` and ``teeth`` have defaults)::

    name: quickstart
    family: involute-asymmetric        # or involute-symmetric (Table 16)
    teeth: [12, 14, 16]                # or {from: 12, to: 19}
    bounds:                            # Table 14 defaults; module units, degrees
      x: [-1.0, 2.0]
    constraints: {tip_width_min: 0.0, root_clearance_min: 0.0, eps: 1.0e-4, backlash_check: true}
    sobol: {n_designs: 131072}
    nsga2: {pop_size: 100, generations: 150, islands: 8}
    mcdm: {method: linear, weights: [0.5, 0.5]}
    seed: 1
    n_jobs: 2
    execution: {backend: loky}         # or dask with scheduler: local | tcp://HOST:PORT, workers
    output: runs
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import Field, field_validator, model_validator

from gearmodel import ConstraintSettings
from gearmodel.data.validation import (
    check_keys,
    read_yaml,
    validate_model,
)
from gearmodel.errors import InputError
from gearopt.inputs.bounds import Bounds, check_teeth, tooth_range
from gearopt.inputs.common import CampaignBase, Strict
from gearopt.inputs.grooves import GrooveCampaign
from gearopt.inputs.pump import PumpCampaign
from gearopt.problems.space import DesignSpace
from gearopt.search.mcdm import METHODS

__all__ = ["METHODS", "Campaign", "load_campaign"]


class Constraints(Strict):
    #: one value, or a list for a sweep (Figure 202): one problem per (value, tooth count)
    tip_width_min: float | list[float] = 0.0
    root_clearance_min: float = Field(default=0.0, ge=0.0, le=2.0)
    eps: float = Field(default=1e-4, gt=0.0, le=1e-1)
    backlash_check: bool = True
    contact_ratio_min: float = Field(default=1.0, ge=0.5, le=3.0)

    @field_validator("tip_width_min")
    @classmethod
    def _tw(cls, v):
        vals = v if isinstance(v, list) else [v]
        if not vals:
            raise ValueError("needs at least one value")
        if any(not 0.0 <= t <= 2.0 for t in vals):
            raise ValueError(f"values must lie within [0, 2] (module units), got {vals}")
        if len(set(vals)) != len(vals):
            raise ValueError("values must not repeat")
        return v

    @property
    def tip_widths(self):
        return list(self.tip_width_min) if isinstance(self.tip_width_min, list) else [self.tip_width_min]

    def settings(self, tip_width_min=None):
        d = self.model_dump()
        d["tip_width_min"] = self.tip_widths[0] if tip_width_min is None else tip_width_min
        return ConstraintSettings(**d)


class Sobol(Strict):
    n_designs: int = Field(default=1 << 17, ge=16, le=1 << 24)


class Nsga2(Strict):
    pop_size: int = Field(default=100, ge=4, le=10000)
    #: generations per island
    generations: int = Field(default=150, ge=0, le=100000)
    #: independent NSGA-II runs, one per k-means cluster of the feasible Sobol designs
    islands: int = Field(default=8, ge=1, le=64)
    crossover_eta: float = Field(default=10.0, gt=0.0, le=100.0)
    crossover_prob: float = Field(default=0.9, ge=0.0, le=1.0)
    mutation_eta: float = Field(default=10.0, gt=0.0, le=100.0)




class Robust(Strict):
    """Robustness to the centre-distance tolerance of the built pump: OF1 is the
    worst case over ``[a_dual_flank, a_dual_flank + tolerance]``
    (:func:`gearmodel.design.objectives.robust_of1`)."""

    center_distance_tolerance_um: float = Field(gt=0.0, le=1000.0)
    #: the module converts the tolerance (and Eq 90's backlash threshold) to module units;
    #: the design space is in module units, so the default reads them as millimetres
    module_mm: float = Field(default=1.0, gt=0.0, le=100.0)
    samples: int = Field(default=5, ge=2, le=65)


class Campaign(CampaignBase):
    """A kinematic campaign: one optimisation problem per tooth count."""

    family: Literal["involute-asymmetric", "involute-symmetric", "cosine"] = "involute-asymmetric"
    #: a list of tooth counts or a range ``{from: 12, to: 19}``
    teeth: list[int]
    bounds: Bounds = Bounds()
    constraints: Constraints = Constraints()
    sobol: Sobol = Sobol()
    nsga2: Nsga2 = Nsga2()
    robust: Robust | None = None

    @model_validator(mode="after")
    def _robust_family(self):
        if self.robust is not None and self.family == "cosine":
            raise ValueError("robust: the centre-distance tolerance is built for the involute "
                             "families (allowed: involute-asymmetric, involute-symmetric)")
        return self

    _tooth_range = field_validator("teeth", mode="before")(tooth_range)
    _teeth = field_validator("teeth")(check_teeth)

    @property
    def tooth_counts(self):
        return list(self.teeth)

    @property
    def cases(self):
        """``(tip_width_min, teeth)`` per problem, in the order seeds are spawned."""
        return [(tw, z) for tw in self.constraints.tip_widths for z in self.tooth_counts]

    def space(self, teeth=None):
        return DesignSpace.create(self.family, self.bounds.resolved(self.family),
                                  teeth if teeth is not None else self.tooth_counts[0])

    def resolved(self):
        """Plain dict of the campaign with every default filled in (saved with a run)."""
        d = self.model_dump(mode="json", by_alias=True)
        d["bounds"] = {k: list(v) for k, v in self.bounds.resolved(self.family).items()}
        if d.get("robust") is None:
            d.pop("robust", None)           # runs without it keep their configuration hash
        return d


def load_campaign(path):
    """Read and validate a campaign file; errors are one-line :class:`InputError`.

    ``problem: grooves`` gives a :class:`gearopt.inputs.grooves.GrooveCampaign` (relief
    grooves optimised by the simulator), ``problem: pump`` a
    :class:`gearopt.inputs.pump.PumpCampaign` (requirements to a pump); without ``problem`` (or ``problem: kinematic``) a
    kinematic :class:`Campaign`.
    """
    data = read_yaml(path, "campaign")
    where = str(Path(path))
    check_keys(data, where)
    problem = data.get("problem", "kinematic")
    if problem == "grooves":
        return validate_model(GrooveCampaign, data, where)
    if problem == "pump":
        return validate_model(PumpCampaign, data, where)
    if problem != "kinematic":
        raise InputError(f"{where}: problem = {problem!r}: allowed 'kinematic' (the default), "
                         "'grooves' or 'pump'")
    data = {k: v for k, v in data.items() if k != "problem"}
    return validate_model(Campaign, data, where)
