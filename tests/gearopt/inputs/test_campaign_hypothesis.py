"""Fuzzing ``load_campaign`` with mutations of the shipped quickstart campaign.

Each example drops keys, adds unknown keys, replaces values by random types (None, bools,
integers, floats incl. NaN/inf, strings, lists, mappings) or nests them, at the top level or
inside a section, writes the YAML and loads it. The outcome must be a :class:`Campaign` or an
:class:`InputError` whose message is one line ``PATH: KEY...: ...`` where KEY is one of the
top-level keys the mutations touched (the shipped file is valid, so any error is theirs).
Campaigns are never run. Keys are drawn from printable characters without line breaks; keys
with line breaks and non-string keys are covered by tests in test_cli_errors.py.
"""

from __future__ import annotations

import copy
import tempfile
from pathlib import Path

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from gearopt.errors import InputError
from gearopt.inputs.campaign import Campaign, load_campaign

ROOT = Path(__file__).resolve().parents[3]
BASE = yaml.safe_load((ROOT / "campaigns" / "quickstart.yaml").read_text())
SCHEMA_KEYS = sorted(Campaign.model_fields) + ["bounds", "from", "to", "x", "pop_size",
                                                "weights", "method", "tip_width_min", "n_designs"]

keys = st.one_of(
    st.sampled_from(SCHEMA_KEYS),
    st.text(alphabet=st.characters(whitelist_categories=("Lu", "Ll", "Nd"),
                                   whitelist_characters="_-. "), min_size=1, max_size=12)
    .filter(lambda k: k.strip() == k))
scalars = st.one_of(
    st.none(), st.booleans(), st.integers(-5, 300), st.integers(),
    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=12),
    st.sampled_from(["linear", "asf", "involute-symmetric", "12", "1e-4", "", "[1, 2]"]))
values = st.recursive(
    scalars,
    lambda inner: st.one_of(st.lists(inner, max_size=4),
                            st.dictionaries(keys, inner, max_size=3)),
    max_leaves=8)


@st.composite
def mutated(draw):
    doc = copy.deepcopy(BASE)
    doc.setdefault("bounds", {"x": [-1.0, 2.0]})
    touched = set()
    for _ in range(draw(st.integers(1, 3))):
        op = draw(st.sampled_from(["drop", "add", "replace", "nest", "nested"]))
        if op == "add":
            key = draw(keys)
            doc[key] = draw(values)
            touched.add(key)
            continue
        if not doc:
            continue
        key = draw(st.sampled_from(sorted(doc)))
        touched.add(key)
        if op == "drop":
            del doc[key]
        elif op == "replace":
            doc[key] = draw(values)
        elif op == "nest":
            doc[key] = draw(st.sampled_from([[doc[key]], {"value": doc[key]}, {key: doc[key]}]))
        else:                                   # mutate inside a section (or make it one)
            section = doc[key] if isinstance(doc[key], dict) else {}
            sub_op = draw(st.sampled_from(["drop", "add", "replace"]))
            if sub_op == "drop" and section:
                del section[draw(st.sampled_from(sorted(section)))]
            elif sub_op == "replace" and section:
                section[draw(st.sampled_from(sorted(section)))] = draw(values)
            else:
                section[draw(keys)] = draw(values)
            doc[key] = section
    return doc, touched


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated())
def test_mutated_campaign_loads_or_names_the_key(case):
    doc, touched = case
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "campaign.yaml"
        path.write_text(yaml.safe_dump(doc, sort_keys=False), encoding="utf-8")
        try:
            result = load_campaign(path)
        except InputError as exc:
            msg = str(exc)
            assert "\n" not in msg and "\r" not in msg, msg
            prefix = f"{path}: "
            assert msg.startswith(prefix), msg
            rest = msg[len(prefix):]
            assert any(rest.startswith(k + ".") or rest.startswith(k + ":") for k in touched), \
                (sorted(touched), msg)
        else:
            assert isinstance(result, Campaign)
            assert result.tooth_counts and all(3 <= z <= 200 for z in result.tooth_counts)
            assert len(result.cases) == len(result.tooth_counts) * len(result.constraints.tip_widths)


def test_fuzzer_mutations_reach_errors_and_successes():
    """The property above is not vacuous: one known mutation of each kind."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "c.yaml"
        good = dict(BASE, seed=7)
        path.write_text(yaml.safe_dump(good))
        assert load_campaign(path).seed == 7
        bad = {k: v for k, v in BASE.items() if k != "teeth"}
        path.write_text(yaml.safe_dump(bad))
        try:
            load_campaign(path)
        except InputError as exc:
            assert str(exc) == f"{path}: teeth: Field required"
        else:
            raise AssertionError("a campaign without teeth loaded")
