"""Design files (YAML), shipped parameter sets and batch CSV evaluation (the unit edge).

Design keys (YAML or CSV columns): ``family``, ``teeth``, ``module_mm`` (optional; absent =
module units), ``profile_shift``, ``addendum``, ``dedendum``, ``pressure_angle_drive_deg``,
``pressure_angle_coast_deg``, ``fillet_radius_drive``, ``fillet_radius_coast`` (module units;
``addendum_mm``, ``dedendum_mm``, ``fillet_radius_drive_mm``, ``fillet_radius_coast_mm``
accepted instead), ``width_mm``, ``center_distance_mm`` (optional; default dual flank),
``helix_angle_deg`` (optional; ``module_mm`` is then the transverse module). ``name`` and
``source`` are free text.
"""

from __future__ import annotations

import math
from importlib import resources
from pathlib import Path
from typing import Literal

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from gearmodel import ConstraintSettings, GearPair, evaluate_pairs

from .errors import InputError

FAMILIES = ("involute-asymmetric", "involute-symmetric")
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
    addendum: float | None = None
    dedendum: float | None = None
    fillet_radius_drive: float | None = None
    fillet_radius_coast: float | None = None
    addendum_mm: float | None = None
    dedendum_mm: float | None = None
    fillet_radius_drive_mm: float | None = None
    fillet_radius_coast_mm: float | None = None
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


def _one_line(text):
    return str(text).replace("\r", "\\r").replace("\n", "\\n")


def _field_at(model, loc):
    """(model class owning the last key of ``loc``, its FieldInfo or None)."""
    owner, info = model, None
    for i, key in enumerate(loc):
        fields = getattr(owner, "model_fields", None)
        if not fields or key not in fields:
            return (owner if i == len(loc) - 1 else None), None
        info = fields[key]
        if i < len(loc) - 1:
            ann = info.annotation
            if isinstance(ann, type) and issubclass(ann, BaseModel):
                owner = ann
            else:
                return None, info
    return owner, info


def _allowed(info):
    """'allowed ...' text from a field's bounds and literal choices."""
    if info is None:
        return ""
    lo = hi = None
    for m in info.metadata:
        lo = getattr(m, "ge", getattr(m, "gt", lo))
        hi = getattr(m, "le", getattr(m, "lt", hi))
    choices = getattr(info.annotation, "__args__", None)
    if lo is not None or hi is not None:
        return f" (allowed: {'' if lo is None else lo} .. {'' if hi is None else hi})"
    if choices and all(isinstance(c, str) for c in choices):
        return f" (allowed: {', '.join(choices)})"
    return ""


def format_validation_error(err, where, model=None):
    """One line from a pydantic ``ValidationError``: the key path and what is allowed.

    With ``model`` (the validated class) an unknown key lists the keys allowed there and a
    bad value the field's allowed range or choices.
    """
    first = err.errors()[0]
    loc_parts = tuple(p for p in first.get("loc", ()) if p != "__root__")
    loc = _one_line(".".join(str(p) for p in loc_parts))
    msg = _one_line(first.get("msg", "invalid value").removeprefix("Value error, "))
    if model is not None and loc_parts:
        owner, info = _field_at(model, loc_parts)
        if first.get("type") == "extra_forbidden":
            keys = ", ".join(getattr(owner, "model_fields", {})) if owner else ""
            msg = "unknown key" + (f" (allowed keys: {keys})" if keys else "")
        elif first.get("type", "").endswith(("_parsing", "_type")) or "Input should" in msg:
            msg += _allowed(info)
    elif first.get("type") == "extra_forbidden":
        msg = "unknown key"
    more = len(err.errors()) - 1
    tail = f" (+{more} more error{'s' if more > 1 else ''})" if more else ""
    return f"{_one_line(where)}: {loc + ': ' if loc else ''}{msg}{tail}"


def json_ready(record):
    """A dict with numpy scalars turned into Python ones and non-finite floats into None."""
    out = {}
    for k, v in record.items():
        if isinstance(v, (np.floating, float)):
            v = float(v) if np.isfinite(v) else None
        elif isinstance(v, (np.bool_, bool)):
            v = bool(v)
        elif isinstance(v, np.integer):
            v = int(v)
        out[k] = v
    return out


def check_keys(data, where, path=()):
    """Raise :class:`InputError` for a mapping key that is not a string (YAML ``on:``, ``3:``)."""
    if isinstance(data, dict):
        for k, v in data.items():
            if not isinstance(k, str):
                at = ".".join(path + (repr(k),))
                raise InputError(f"{_one_line(where)}: key {_one_line(at)} is not a name "
                                 f"(YAML reads it as {type(k).__name__}; quote it)")
            check_keys(v, where, path + (k,))
    elif isinstance(data, list):
        for v in data:
            check_keys(v, where, path)


def parameter_set_names():
    """Names of the shipped reference designs (``gear1``, ``gear2``, ``ref1``, ...)."""
    folder = resources.files("gearmodel") / "parameter_sets"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".yaml"))


def read_yaml(path, what):
    """Parsed YAML mapping of ``path``; missing files and bad YAML raise :class:`InputError`."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{what} file not found: {path}")
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise InputError(f"{path}: not valid YAML{where}: {getattr(exc, 'problem', exc)}") from None
    if not isinstance(data, dict):
        raise InputError(f"{path}: expected a mapping of keys at the top level")
    return data


def read_design(name_or_path):
    """``(mapping, where)`` of a design YAML path or a shipped parameter-set name."""
    text = str(name_or_path)
    if text in parameter_set_names():
        ref = resources.files("gearmodel") / "parameter_sets" / f"{text}.yaml"
        with resources.as_file(ref) as p:
            data, where = read_yaml(p, "design"), text
    else:
        if not Path(text).exists() and not text.endswith((".yaml", ".yml")):
            raise InputError(f"design '{text}' is neither a file nor a shipped design "
                             f"({', '.join(parameter_set_names())})")
        data, where = read_yaml(text, "design"), text
    check_keys(data, where)
    return data, where


def load_design(name_or_path):
    """Load an involute design from a YAML path or a shipped name; returns a GearPair."""
    data, where = read_design(name_or_path)
    if data.get("family") in ("cosine", "cchgp"):
        raise InputError(f"{where}: family '{data['family']}' is not an involute design "
                         "(gearopt evaluate handles it)")
    try:
        return DesignFile(**data).to_pair(where)
    except ValidationError as err:
        raise InputError(format_validation_error(err, where, DesignFile)) from None


def evaluate_any(name_or_path):
    """Metrics of a design of any family (involute, cosine, cchgp) as a JSON-ready dict."""
    from .families import FAMILY_MODELS

    data, where = read_design(name_or_path)
    model = FAMILY_MODELS.get(data.get("family"))
    if model is None:
        return evaluate_design(load_design(name_or_path))
    try:
        return model(**data).metrics()
    except ValidationError as err:
        raise InputError(format_validation_error(err, where, model)) from None


def output_record(res, module, settings=None):
    """Map :func:`gearmodel.evaluate_pairs` output (arrays) to the user-facing columns.

    ``module`` [m] per design, NaN where the design is in module units only.
    """
    settings = settings or ConstraintSettings()
    mm = 1e3
    out = {
        "teeth": res["teeth"],
        "of1": res["of1"], "of2": res["of2"],
        "contact_ratio": res["contact_ratio"],
        "tip_width": res["tip_width_mu"], "tip_width_mm": res["tip_width_mu"] * module * mm,
        "backlash_check": res["backlash_check"],
        "backlash_mm": res["backlash"] * mm,
        "pitch_radius_dual_flank": res["pitch_radius_dual_flank_mu"],
        "center_distance_dual_flank_mm": res["center_distance_dual_flank"] * mm,
        "center_distance_mm": res["center_distance"] * mm,
        "contact_mode": np.where(res["single_flank"], "single-flank", "dual-flank"),
        "contact_ratio_operating": res["contact_ratio_operating"],
        "non_uniformity_operating": res["non_uniformity_operating"],
        "r_uc_drive": res["r_uc_drive_mu"], "r_uc_coast": res["r_uc_coast_mu"],
        "outer_radius": res["outer_radius_mu"], "root_radius": res["root_radius_mu"],
        "root_clearance": res["root_clearance_operating_mu"],
        "helix_rotation_deg": np.degrees(res["helix_rotation"]),
        "helix_contact_ratio": res["helix_contact_ratio"],
        "total_contact_ratio": res["total_contact_ratio"],
        "displacement_cc_rev": res["displacement"] * 1e6,
    }
    for name in settings.names():
        out[name] = res[name]
    out["feasible"] = res["feasible"]
    out["reasons"] = np.array([";".join(r) for r in res["reasons"]], dtype=object)
    return out


def evaluate_design(pair, settings=None):
    """User-facing metrics of one :class:`gearmodel.GearPair` as a JSON-ready dict.

    Quantities that need the module (``*_mm``, ``displacement_cc_rev``) are ``None`` when the
    design is in module units only.
    """
    module = np.array([np.nan if pair.module is None else pair.module])
    res = evaluate_pairs(
        np.array([pair.teeth]), pair.variables()[None, :], module=module,
        width=[np.nan if pair.width is None else pair.width],
        center_distance=[np.nan if pair.center_distance is None else pair.center_distance],
        helix_angle=[pair.helix_angle], settings=settings)
    rec = output_record(res, module, settings)
    out = json_ready({k: v[0] for k, v in rec.items()})
    out["reasons"] = out["reasons"].split(";") if out["reasons"] else []
    out["name"] = pair.name
    return out
