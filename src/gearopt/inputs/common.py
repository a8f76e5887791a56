"""The parts every campaign file shares: strict models, the MCDM choice, how tasks run, and
the base model with the fields every campaign kind has (name, description, MCDM, seed,
processes, execution and output folder)."""

from __future__ import annotations

import math
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator

from gearopt.storage.execution import MAX_JOBS, SCHEDULER_PATTERN

__all__ = ["CampaignBase", "Execution", "Mcdm", "Strict", "check_jobs"]


class Strict(BaseModel):
    """A pydantic model that refuses unknown keys."""

    model_config = ConfigDict(extra="forbid")


def check_jobs(v, info=None):
    """``n_jobs``: a positive number of processes, or -1 for all cores."""
    if v == 0:
        raise ValueError("must be a positive number of processes, or -1 for all cores")
    return v


class Mcdm(Strict):
    method: Literal["linear", "pseudo-weights", "asf"] = "linear"
    weights: tuple[float, float] = (0.5, 0.5)

    @field_validator("weights")
    @classmethod
    def _weights(cls, w):
        if not all(math.isfinite(x) for x in w) or min(w) < 0 or sum(w) <= 0:
            raise ValueError(f"weights must be two finite numbers >= 0 with a positive sum, got {list(w)}")
        return w


class Execution(Strict):
    """How tasks run; does not change results (not part of the config hash)."""

    backend: Literal["loky", "dask"] = "loky"
    #: "local" starts a Dask LocalCluster; otherwise the address of a running scheduler
    scheduler: str = Field(default="local", pattern=SCHEDULER_PATTERN)
    workers: int = Field(default=2, ge=1, le=1024)
    #: pymoo state of every island is saved every this many generations
    checkpoint_every: int = Field(default=25, ge=1, le=100000)


class CampaignBase(Strict):
    """The fields of every campaign kind. ``n_jobs``, ``execution`` and ``output`` change how
    a run is executed, never its results."""

    name: str = Field(min_length=1, max_length=100, pattern=r"^[A-Za-z0-9_.-]+$")
    description: str = ""
    mcdm: Mcdm = Mcdm()
    seed: int = Field(default=1, ge=0, le=2**63 - 1)
    n_jobs: int = Field(default=2, ge=-1, le=MAX_JOBS)
    execution: Execution = Execution()
    output: str = "runs"

    _n_jobs = field_validator("n_jobs")(check_jobs)
