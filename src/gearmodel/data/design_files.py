"""Design files of the involute families (YAML) and the shipped reference designs.

Keys: ``family``, ``teeth``, ``module_mm`` (optional; absent = module units), ``profile_shift``,
``addendum``, ``dedendum``, ``pressure_angle_drive_deg``, ``pressure_angle_coast_deg``,
``fillet_radius_drive``, ``fillet_radius_coast`` (module units; ``*_mm`` accepted instead),
``width_mm``, ``center_distance_mm`` (optional; default dual flank), ``helix_angle_deg``."""

from __future__ import annotations

import math
from importlib import resources
from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from gearmodel.data.validation import (
    check_keys,
    read_yaml,
    validate_model,
)
from gearmodel.design.pair import GearPair
from gearmodel.errors import InputError

FAMILIES = ("involute-asymmetric", "involute-symmetric")
#: the largest addendum, dedendum or fillet radius of a design file [modules]
MAX_LENGTH_MODULES = 10.0
_LENGTHS = ("addendum", "dedendum", "fillet_radius_drive", "fillet_radius_coast")
DESIGN_KEYS = ("name", "source", "family", "teeth", "module_mm", "profile_shift",
               "pressure_angle_drive_deg", "pressure_angle_coast_deg", "width_mm",
               "center_distance_mm", "helix_angle_deg") + _LENGTHS + tuple(f"{k}_mm" for k in _LENGTHS)


class DesignFile(BaseModel):
    """Schema of one design; lengths in module units or millimetres, angles in degrees."""

    model_config = ConfigDict(extra="forbid")
    name: str = ""
    source: str = ""
    family: Literal["involute-asymmetric", "involute-symmetric"] = "involute-asymmetric"
    teeth: int = Field(ge=3, le=1000)
    module_mm: float | None = Field(default=None, gt=0.0, le=1000.0)
    profile_shift: float = Field(ge=-10.0, le=10.0)
    pressure_angle_drive_deg: float = Field(ge=0.0, lt=90.0)
    pressure_angle_coast_deg: float | None = Field(default=None, ge=0.0, lt=90.0)
    # a tooth has a positive addendum and dedendum, a fillet a radius >= 0 (module units: the
    # largest value is ten modules, far beyond any rack of [1])
    addendum: float | None = Field(default=None, gt=0.0, le=MAX_LENGTH_MODULES)
    dedendum: float | None = Field(default=None, gt=0.0, le=MAX_LENGTH_MODULES)
    fillet_radius_drive: float | None = Field(default=None, ge=0.0, le=MAX_LENGTH_MODULES)
    fillet_radius_coast: float | None = Field(default=None, ge=0.0, le=MAX_LENGTH_MODULES)
    addendum_mm: float | None = Field(default=None, gt=0.0, le=1e4)
    dedendum_mm: float | None = Field(default=None, gt=0.0, le=1e4)
    fillet_radius_drive_mm: float | None = Field(default=None, ge=0.0, le=1e4)
    fillet_radius_coast_mm: float | None = Field(default=None, ge=0.0, le=1e4)
    width_mm: float | None = Field(default=None, gt=0.0, le=1e4)
    center_distance_mm: float | None = Field(default=None, gt=0.0, le=1e5)
    helix_angle_deg: float = Field(default=0.0, ge=-60.0, le=60.0)

    @model_validator(mode="after")
    def _lengths(self):
        symmetric = self.family == "involute-symmetric"
        for key in _LENGTHS:
            mu, mm = getattr(self, key), getattr(self, f"{key}_mm")
            if symmetric and key.endswith("coast") and mu is None and mm is None:
                continue
            if (mu is None) == (mm is None):
                raise ValueError(f"give exactly one of '{key}' (module units) and '{key}_mm'")
            if mm is not None and self.module_mm is None:
                raise ValueError(f"'{key}_mm' needs 'module_mm'")
        if symmetric:
            if self.pressure_angle_coast_deg not in (None, self.pressure_angle_drive_deg):
                raise ValueError("involute-symmetric: pressure_angle_coast_deg must equal "
                                 "pressure_angle_drive_deg (or be omitted)")
        elif self.pressure_angle_coast_deg is None:
            raise ValueError("'pressure_angle_coast_deg' is required for involute-asymmetric")
        if self.center_distance_mm is not None and self.module_mm is None:
            raise ValueError("'center_distance_mm' needs 'module_mm'")
        return self

    def _mu(self, key):
        mu, mm = getattr(self, key), getattr(self, f"{key}_mm")
        return mu if mu is not None else mm / self.module_mm

    def to_pair(self, where="design"):
        """The :class:`gearmodel.GearPair` (module units, radians, metres)."""
        rho_d = self._mu("fillet_radius_drive")
        coast_given = not (self.fillet_radius_coast is None and self.fillet_radius_coast_mm is None)
        rho_c = self._mu("fillet_radius_coast") if coast_given else rho_d
        a_d = math.radians(self.pressure_angle_drive_deg)
        a_c = math.radians(self.pressure_angle_coast_deg
                           if self.pressure_angle_coast_deg is not None
                           else self.pressure_angle_drive_deg)
        if self.family == "involute-symmetric" and coast_given and not math.isclose(rho_c, rho_d):
            raise InputError(f"{where}: involute-symmetric needs fillet_radius_coast == "
                             "fillet_radius_drive (or omit the coast value)")
        mm = 1e-3
        return GearPair(
            teeth=self.teeth, profile_shift=self.profile_shift, addendum=self._mu("addendum"),
            dedendum=self._mu("dedendum"), alpha_d=a_d, alpha_c=a_c, rho_d=rho_d, rho_c=rho_c,
            module=None if self.module_mm is None else self.module_mm * mm,
            width=None if self.width_mm is None else self.width_mm * mm,
            center_distance=None if self.center_distance_mm is None else self.center_distance_mm * mm,
            helix_angle=math.radians(self.helix_angle_deg), name=self.name)


def parameter_set_names():
    """Names of the shipped reference designs (``gear1``, ``gear2``, ``ref1``, ...)."""
    folder = resources.files("gearmodel") / "data" / "designs"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".yaml"))


def read_design(name_or_path):
    """``(mapping, where)`` of a design YAML path or a shipped parameter-set name."""
    text = str(name_or_path)
    if text in parameter_set_names():
        ref = resources.files("gearmodel") / "data" / "designs" / f"{text}.yaml"
        with resources.as_file(ref) as p:
            data, where = read_yaml(p, "design"), text
    else:
        if not Path(text).exists() and not text.endswith((".yaml", ".yml")):
            raise InputError(f"design '{text}' is neither a file nor a shipped design "
                             f"({', '.join(parameter_set_names())})")
        data, where = read_yaml(text, "design"), text
    check_keys(data, where)
    family = data.get("family")
    if family is not None and not isinstance(family, str):       # a list, a mapping, a number
        raise InputError(f"{where}: family: {family!r} is not a name (allowed: "
                         f"{', '.join(FAMILIES)}, cosine, cchgp)")
    return data, where


def load_design(name_or_path):
    """Load an involute design from a YAML path or a shipped name; returns a GearPair."""
    data, where = read_design(name_or_path)
    if data.get("family") in ("cosine", "cchgp"):
        raise InputError(f"{where}: family '{data['family']}' is not an involute design "
                         "(gearopt evaluate handles it)")
    return validate_model(DesignFile, data, where).to_pair(where)
