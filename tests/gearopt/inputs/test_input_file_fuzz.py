"""Hypothesis fuzz of every kind of input file, as raw text (issue 27, "must show" 2): design
(involute, CCHGP, cosine), simulation, campaign and groove-layout files, mutated line by line
(a value replaced by a YAML boolean, NaN, infinity, null, a list, a mapping, a word, a huge or
hexadecimal number; a line given twice so that its key repeats; a line dropped or indented;
bytes that are not UTF-8 or a NUL; another encoding). Every example is read as the commands
read it, without running a simulation or a campaign: it loads, or it is an
:class:`InputError` of one line; never another exception.

200 examples per family (derandomized under ``CI=1``, so a failure there reproduces here).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from gearopt import api
from gearopt.errors import InputError
from gearopt.inputs.campaign import load_campaign
from gearopt.services.simulate import prepare_input

ROOT = Path(__file__).resolve().parents[3]
DESIGNS = ROOT / "src" / "gearmodel" / "data" / "designs"
BASES = {
    "design": [(DESIGNS / f"{n}.yaml").read_text() for n in ("ref2-spur", "gear2", "ref3",
                                                             "cosine-z10")],
    "simulation": [yaml.safe_dump({
        "design": "ref2-spur", "operating_point": {"speed_rpm": 2000, "delta_p_bar": 100},
        "circuit": "VT", "grooves": "section4.4",
        "geometry": {"center_distance_mm": 31.79, "casing_radius_mm": 19.36, "steps": 110},
        "leakage": {"lateral_gap_um": 20, "eccentricity1_um": [0.0, 0.0]},
        "solver": {"max_revolutions": 1, "min_revolutions": 1},
        "mechanics": {"micromotion": False}}, sort_keys=False)],
    "campaign": [(ROOT / "campaigns" / "quickstart.yaml").read_text()],
    "grooves": [(ROOT / "src" / "gearmodel" / "data" / "grooves" / f"{n}.yaml").read_text()
                for n in ("gear1-section8.3", "gear2-section8.3")],
}
TOKENS = ["true", "false", "no", "on", ".nan", ".inf", "-.inf", "'nan'", "'inf'", "~", "''",
          "[]", "{}", "[1, 2]", "{a: 1}", "1e3", "1.0e3", "0x1F", "1_000", "-0", "3",
          "99999999999999999999", "-1", "0", "0.5", "fast", "'12'", "!!binary aGVsbG8=",
          "&a 1", "*a", "2000-01-01", "'\\u0000'"]
EXAMPLES = 200


@st.composite
def mutated_text(draw, family):
    lines = draw(st.sampled_from(BASES[family])).splitlines()
    for _ in range(draw(st.integers(1, 3))):
        i = draw(st.integers(0, len(lines) - 1))
        line = lines[i]
        op = draw(st.sampled_from(["value", "value", "twice", "drop", "indent", "junk"]))
        if op == "value" and ":" in line and not line.lstrip().startswith("#"):
            key = line.split(":", 1)[0]
            lines[i] = f"{key}: {draw(st.sampled_from(TOKENS))}"
        elif op == "twice":
            lines.insert(i, line)
        elif op == "drop":
            del lines[i]
        elif op == "indent":
            lines[i] = "  " + line
        elif op == "junk":
            lines[i] = line + draw(st.sampled_from(["\x00", "\t", " #", "\x1b", "\u00e9"]))
        if not lines:
            lines = ["{}"]
    text = "\n".join(lines) + "\n"
    data = text.encode("utf-8")
    enc = draw(st.sampled_from(["utf-8"] * 8 + ["utf-16", "latin-1-bytes"]))
    if enc == "utf-16":
        data = text.encode("utf-16")
    elif enc == "latin-1-bytes":
        data = data + b"\xe9\xff"
    return data


def _one_line(exc):
    msg = str(exc)
    assert msg and "\n" not in msg and "\r" not in msg, msg
    return msg


def _check(read, data, name):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / name
        path.write_bytes(data)
        try:
            read(path)
        except InputError as exc:
            _one_line(exc)


_SETTINGS = settings(max_examples=EXAMPLES, deadline=None,
                     derandomize=bool(os.environ.get("CI")),
                     suppress_health_check=[HealthCheck.too_slow])


@_SETTINGS
@given(mutated_text("design"))
def test_a_mutated_design_file_evaluates_or_is_one_line(data):
    _check(api.evaluate_design, data, "design.yaml")


@_SETTINGS
@given(mutated_text("simulation"))
def test_a_mutated_simulation_file_prepares_or_is_one_line(data):
    _check(lambda p: prepare_input(str(p)), data, "sim.yaml")


@_SETTINGS
@given(mutated_text("campaign"))
def test_a_mutated_campaign_file_loads_or_is_one_line(data):
    _check(load_campaign, data, "campaign.yaml")


@_SETTINGS
@given(mutated_text("grooves"))
def test_a_mutated_groove_layout_builds_or_is_one_line(data):
    _check(lambda p: prepare_input("gear1", {"grooves": str(p)}), data, "g.yaml")


def test_the_fuzz_reaches_the_reader_refusals(tmp_path):
    """Not vacuous: a key given twice, a boolean, NaN and a binary file are refused."""
    base = BASES["design"][0]
    cases = {"twice": base + "teeth: 12\n", "boolean": base.replace("teeth: 11", "teeth: true"),
             "nan": base.replace("profile_shift: 0.0", "profile_shift: .nan")}
    for name, text in cases.items():
        f = tmp_path / f"{name}.yaml"
        f.write_text(text)
        with pytest.raises(InputError) as err:
            api.evaluate_design(f)
        assert "teeth" in str(err.value) or "profile_shift" in str(err.value)
    f = tmp_path / "utf16.yaml"
    f.write_bytes(base.encode("utf-16"))
    with pytest.raises(InputError, match="not a text YAML file"):
        api.evaluate_design(f)
