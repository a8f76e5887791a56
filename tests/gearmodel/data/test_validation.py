"""Input helpers of gearmodel.data.validation and the design-file schema refuse bad input with
one line that names the field (and what is allowed); json_ready makes records JSON-ready.

The expected messages follow the contracts in the docstrings of validation.py and
gearmodel.errors.InputError ("str() is one line that names the field and the range"); the
expected ranges are the physical limits written into DesignFile (teeth >= 3, angles below
90 deg, helix within +-60 deg, positive lengths).
"""

from __future__ import annotations

import json
import math
from typing import Literal

import numpy as np
import pytest
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from gearmodel.data import (
    DESIGN_KEYS,
    DesignFile,
    check_keys,
    format_validation_error,
    json_ready,
    load_design,
    parameter_set_names,
    read_design,
    read_yaml,
)
from gearmodel.data.validation import validate_model
from gearmodel.errors import InputError


class Inner(BaseModel):
    model_config = ConfigDict(extra="forbid")
    speed_rpm: float = Field(gt=0.0, le=1e5)
    mode: Literal["fixed", "free"] = "fixed"


class Outer(BaseModel):
    model_config = ConfigDict(extra="forbid")
    name: str = ""
    inner: Inner


def _one_line_error(fn, *args):
    with pytest.raises(InputError) as exc:
        fn(*args)
    msg = str(exc.value)
    assert "\n" not in msg and "\r" not in msg, msg
    return msg


def _write(folder, data, name="design.yaml"):
    path = folder / name
    path.write_text(yaml.safe_dump(data, sort_keys=False) if isinstance(data, dict) else data,
                    encoding="utf-8")
    return path


@pytest.fixture
def gear1_mapping(design_data):
    return design_data("gear1")


# --- read_yaml ----------------------------------------------------------------------------------
def test_read_yaml_reads_a_mapping(tmp_path):
    path = _write(tmp_path, "teeth: 14\nname: x\n")
    assert read_yaml(path, "design") == {"teeth": 14, "name": "x"}


def test_read_yaml_missing_file_names_the_path(tmp_path):
    missing = tmp_path / "nope.yaml"
    msg = _one_line_error(read_yaml, missing, "design")
    assert msg == f"design file not found: {missing}"


def test_read_yaml_bad_yaml_names_line_and_column(tmp_path):
    path = _write(tmp_path, "name: x\nteeth: [14, 15\nwidth_mm: 3\n")
    msg = _one_line_error(read_yaml, path, "design")
    assert msg.startswith(f"{path}: not valid YAML at line ")
    line = int(msg.split("at line ")[1].split(",")[0])
    assert 2 <= line <= 4                       # the open bracket of line 2 is reported later


@pytest.mark.parametrize("text", ["- 1\n- 2\n", "just a string\n", ""])
def test_read_yaml_refuses_a_non_mapping(tmp_path, text):
    msg = _one_line_error(read_yaml, _write(tmp_path, text), "design")
    assert "expected a mapping" in msg


# --- check_keys ---------------------------------------------------------------------------------
@pytest.mark.parametrize("text, at, typename", [
    ("teeth: 14\non: 3\n", "True", "bool"),                  # YAML 1.1: on -> True
    ("inner:\n  3: x\n", "inner.3", "int"),
    ("items:\n  - {no: 1}\n", "items.False", "bool"),
])
def test_check_keys_refuses_non_string_keys(text, at, typename):
    data = yaml.safe_load(text)
    msg = _one_line_error(check_keys, data, "case.yaml")
    assert msg.startswith("case.yaml: key ")
    assert f"key {at} is not a name" in msg and typename in msg and "quote it" in msg


def test_check_keys_accepts_string_keys(gear1_mapping):
    assert check_keys({"a": {"b": [{"c": 1}]}, **gear1_mapping}, "ok.yaml") is None


# --- validate_model / format_validation_error ---------------------------------------------------
def test_unknown_key_lists_the_allowed_keys():
    msg = _one_line_error(validate_model, Outer, {"inner": {"speed_rpm": 1.0, "spede": 3}},
                          "case.yaml")
    assert msg == "case.yaml: inner.spede: unknown key (allowed keys: speed_rpm, mode)"
    msg = _one_line_error(validate_model, Outer, {"inner": {"speed_rpm": 1.0}, "nmae": "x"},
                          "case.yaml")
    assert msg == "case.yaml: nmae: unknown key (allowed keys: name, inner)"


def test_wrong_type_names_the_field_and_its_range():
    msg = _one_line_error(validate_model, Outer, {"inner": {"speed_rpm": "fast"}}, "case.yaml")
    assert msg.startswith("case.yaml: inner.speed_rpm: ")
    assert msg.endswith("(allowed: above 0.0 .. 100000.0)")      # gt 0: the end is excluded
    msg = _one_line_error(validate_model, Outer, {"inner": {"speed_rpm": 5, "mode": "loose"}},
                          "case.yaml")
    assert msg.startswith("case.yaml: inner.mode: ") and msg.endswith("(allowed: fixed, free)")


def test_missing_field_is_named():
    msg = _one_line_error(validate_model, Outer, {"inner": {}}, "case.yaml")
    assert msg.startswith("case.yaml: inner.speed_rpm: ") and "required" in msg.lower()


def test_format_validation_error_counts_the_other_errors_and_stays_one_line():
    with pytest.raises(ValidationError) as exc:
        Outer(inner={"speed_rpm": -1.0, "mode": "x", "extra": 1})
    msg = format_validation_error(exc.value, "two\nlines.yaml", Outer)
    assert "\n" not in msg and msg.startswith("two\\nlines.yaml: inner.speed_rpm: ")
    assert msg.endswith("(+2 more errors)")
    with pytest.raises(ValidationError) as exc:
        Outer(inner={"speed_rpm": -1.0, "mode": "x"})
    assert format_validation_error(exc.value, "w", Outer).endswith("(+1 more error)")
    # without the model class an unknown key is still named, without the list
    with pytest.raises(ValidationError) as exc:
        Outer(inner={"speed_rpm": 1.0}, bad=2)
    assert format_validation_error(exc.value, "w") == "w: bad: unknown key"


def test_valid_input_comes_back_as_the_model():
    got = validate_model(Outer, {"inner": {"speed_rpm": 1500}}, "case.yaml")
    assert isinstance(got, Outer) and got.inner.speed_rpm == 1500.0 and got.inner.mode == "fixed"


# --- design files -------------------------------------------------------------------------------
def test_design_keys_are_the_schema_fields():
    """The module docstring's key list (DESIGN_KEYS) is exactly what the schema accepts."""
    assert set(DESIGN_KEYS) == set(DesignFile.model_fields)


def test_design_unknown_key_is_refused_with_the_allowed_keys(tmp_path, gear1_mapping):
    path = _write(tmp_path, {**gear1_mapping, "teethh": 14})
    msg = _one_line_error(load_design, path)
    assert msg.startswith(f"{path}: teethh: unknown key (allowed keys: ")
    listed = msg.split("allowed keys: ")[1].rstrip(")").split(", ")
    assert set(listed) == set(DESIGN_KEYS)


@pytest.mark.parametrize("field, value, lo, hi", [
    ("teeth", 2, 3, 1000),                    # a gear needs at least 3 teeth
    ("teeth", 1001, 3, 1000),
    ("pressure_angle_drive_deg", 90.0, 0, 90),
    ("pressure_angle_coast_deg", -1.0, 0, 90),
    ("helix_angle_deg", 75.0, -60, 60),
    ("helix_angle_deg", -61.0, -60, 60),
    ("width_mm", 0.0, 0, 1e4),
    ("module_mm", -2.5, 0, 1000),
    ("profile_shift", 11.0, -10, 10),
])
def test_design_field_out_of_range_is_refused_naming_it(tmp_path, gear1_mapping, field, value,
                                                        lo, hi):
    path = _write(tmp_path, {**gear1_mapping, field: value})
    msg = _one_line_error(load_design, path)
    assert msg.startswith(f"{path}: {field}: "), msg
    got_lo, got_hi = msg.split("(allowed: ")[1].rstrip(")").split(" .. ")
    # an excluded end says so: 'above 0.0 .. 1000.0', '0.0 .. below 90.0'
    assert (float(got_lo.removeprefix("above ")), float(got_hi.removeprefix("below "))) == (lo, hi)
    assert got_hi.startswith("below ") == (field in ("pressure_angle_drive_deg",
                                                     "pressure_angle_coast_deg"))
    assert got_lo.startswith("above ") == (field in ("width_mm", "module_mm"))
    assert not lo < value < hi


@pytest.mark.parametrize("field, value", [("teeth", "fourteen"), ("teeth", 14.5),
                                          ("width_mm", "wide"), ("family", "cycloid")])
def test_design_wrong_type_is_refused_naming_it(tmp_path, gear1_mapping, field, value):
    path = _write(tmp_path, {**gear1_mapping, field: value})
    msg = _one_line_error(load_design, path)
    assert msg.startswith(f"{path}: {field}: "), msg
    if field == "family":
        assert msg.endswith("(allowed: involute-asymmetric, involute-symmetric)")


def test_design_length_given_twice_or_without_module_is_refused(tmp_path, gear1_mapping):
    msg = _one_line_error(load_design, _write(tmp_path, {**gear1_mapping, "addendum": 1.2}))
    assert "'addendum'" in msg and "'addendum_mm'" in msg
    no_module = {k: v for k, v in gear1_mapping.items()
                 if k not in ("module_mm", "center_distance_mm")}
    msg = _one_line_error(load_design, _write(tmp_path, no_module, "nomod.yaml"))
    assert "needs 'module_mm'" in msg


def test_design_in_module_units_equals_the_mm_file(tmp_path, gear1_mapping):
    """Gear 1 (Table 18) written with lengths in module units (mm / 2.5) is the same pair."""
    data = dict(gear1_mapping)
    for key in ("addendum", "dedendum", "fillet_radius_drive", "fillet_radius_coast"):
        data[key] = data.pop(f"{key}_mm") / data["module_mm"]
    a = load_design(_write(tmp_path, data)).metrics()
    b = load_design("gear1").metrics()
    for key in ("contact_ratio", "tip_width_mu", "displacement", "outer_radius_mu"):
        assert a[key] == pytest.approx(b[key], rel=1e-12)


def test_design_file_with_non_string_key_is_refused(tmp_path, gear1_mapping):
    text = yaml.safe_dump(gear1_mapping, sort_keys=False) + "on: 1\n"
    msg = _one_line_error(load_design, _write(tmp_path, text))
    assert "key True is not a name" in msg


def test_design_missing_file_and_unknown_name(tmp_path):
    missing = tmp_path / "gone.yaml"
    assert _one_line_error(load_design, missing) == f"design file not found: {missing}"
    msg = _one_line_error(read_design, "gear9")
    assert "gear9" in msg and all(n in msg for n in parameter_set_names())


# --- json_ready ---------------------------------------------------------------------------------
def test_json_ready_round_trips_numpy_scalars():
    rec = {"f64": np.float64(1.25), "f32": np.float32(0.5), "i64": np.int64(7),
           "i32": np.int32(-3), "b": np.bool_(True), "nan": np.float64("nan"),
           "inf": float("inf"), "py": 2.5, "s": "text", "lst": ["a", "b"], "none": None}
    out = json_ready(rec)
    assert list(out) == list(rec)
    assert type(out["f64"]) is float and type(out["f32"]) is float
    assert type(out["i64"]) is int and type(out["i32"]) is int and type(out["b"]) is bool
    back = json.loads(json.dumps(out, allow_nan=False))
    assert back == {"f64": 1.25, "f32": 0.5, "i64": 7, "i32": -3, "b": True, "nan": None,
                    "inf": None, "py": 2.5, "s": "text", "lst": ["a", "b"], "none": None}


def test_json_ready_makes_family_metrics_serialisable(design_data):
    """The cosine metrics (numpy floats inside, Figure 205's design) survive strict JSON."""
    from gearmodel.data import FAMILY_MODELS

    out = FAMILY_MODELS["cosine"](**design_data("cosine-z10")).metrics()
    back = json.loads(json.dumps(out, allow_nan=False))
    assert back["beta"] == 1.2 and back["displacement_cc_rev"] is None
    assert math.isclose(back["beta_max"], out["beta_max"])
