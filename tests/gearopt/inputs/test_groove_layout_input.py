"""The relief-groove layout of a simulation input: built once by ``prepare`` for the operating
pair and kept on the :class:`~gearopt.inputs.simulation_si.Prepared` input (the openings, the
centre-distance tables and the groove campaign reuse it), and a bad groove-layout file refused
by ``prepare`` in one line with the layout loader's reason, before any work."""

from __future__ import annotations

import pytest
import yaml

from gearmodel.grooves import placement
from gearmodel.grooves.layouts import layout_from_file
from gearopt.errors import InputError
from gearopt.services.simulate import build_table, groove_openings, prepare_input

S44 = {"kind": "section4.4"}
F212 = {"kind": "figure212"}
POLY = {"kind": "polygons"}
SQUARE = [[1.0, 1.0], [2.0, 1.0], [2.0, 2.0], [1.0, 2.0]]
BACKFLOW = {"lead_deg": 18, "lag_deg": 4, "inner": 4.9, "outer": 5.7}

# id -> the file's text (a mapping is dumped as YAML)
BAD = {
    "unknown-kind": {"kind": "spiral"},
    "no-kind": {"name": "x"},
    "not-a-mapping": "- a\n- b\n",
    "broken-yaml": "kind: [section4.4\n",
    "eta1-above-1": {**S44, "eta1": 1.5},
    "eta-below-0": {**S44, "eta": -0.1},
    "eta1-text": {**S44, "eta1": "half"},
    "overlap-beyond-a-pitch": {**S44, "overlap_deg": 90},
    "bad-align": {**S44, "align": "left"},
    "bad-contact": {**S44, "contact": "both"},
    "negative-width": {**S44, "width": -1.0},
    "width-twice": {**S44, "width": 1.0, "width_mm": 3.0},
    "f212-no-delivery": {**F212},
    "f212-zero-width": {**F212, "delivery": {"distance": 1.0, "width": 0}},
    "f212-outer-inside": {**F212, "delivery": {"distance": 2.0}, "outer": 1.0},
    "f212-bad-symmetry": {**F212, "delivery": {"distance": 1.0}, "symmetry": "diagonal"},
    "poly-bad-units": {**POLY, "units": "inch", "delivery": SQUARE},
    "poly-two-vertices": {**POLY, "delivery": [[0, 0], [1, 1]]},
    "backflow-not-a-mapping": {**S44, "backflow_sectors": "yes"},
    "backflow-unknown-key": {**S44, "backflow_sectors": {**BACKFLOW, "colour": 1}},
    "backflow-missing": {**S44, "backflow_sectors": {"lead_deg": 10}},
    "backflow-negative-lead": {**S44, "backflow_sectors": {**BACKFLOW, "lead_deg": -5}},
}


@pytest.fixture(scope="module")
def pair():
    return prepare_input("ref2-spur", {"grooves": "none"}).pair


def _file(tmp_path, content):
    f = tmp_path / "g.yaml"
    f.write_text(content if isinstance(content, str) else yaml.safe_dump(content))
    return str(f)


@pytest.mark.parametrize("case", list(BAD))
def test_prepare_refuses_a_bad_groove_file_in_one_line_with_the_loaders_reason(case, tmp_path,
                                                                               pair):
    path = _file(tmp_path, BAD[case])
    with pytest.raises((ValueError, TypeError)) as loader:
        layout_from_file(path, pair)
    with pytest.raises(InputError) as err:
        prepare_input("ref2-spur", {"grooves": path})
    text = str(err.value)
    assert "\n" not in text
    if case in READER:          # the shared input reader (issue 27) refuses the file itself
        assert f"ref2-spur: grooves: {path}: {READER[case]}" in text, text
    elif case in NAMED:         # a key the kind needs, or a part that is not a mapping, named
        assert f"grooves: '{path}': {NAMED[case]}" in text, text
    else:
        assert f"grooves: '{path}'" in text
        assert str(loader.value).splitlines()[0] in text


#: what the reader of every input file says (gearmodel.data.groove_files)
READER = {"no-kind": "kind: required (allowed: section4.4, figure212, polygons)",
          "not-a-mapping": "expected a mapping of keys at the top level",
          "broken-yaml": "not valid YAML at line 2"}
NAMED = {"f212-no-delivery": "delivery: required by kind figure212",
         "backflow-not-a-mapping": "backflow_sectors needs a mapping"}


def test_the_layout_is_placed_once_and_reused(tmp_path, monkeypatch):
    """One Section 4.4 placement for ``prepare`` and the openings on the chamber table
    together: the openings take the layout that ``prepare`` kept, the loader's layout of the
    file."""
    path = _file(tmp_path, {**S44, "eta1": 1.0, "eta2": 1.0, "overlap_deg": 1.0})
    calls = []
    real = placement.section44_placement

    def counted(*args, **kwargs):
        calls.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(placement, "section44_placement", counted)
    prep = prepare_input("ref2-spur", {"grooves": path, "steps": 110})
    openings = groove_openings(prep, build_table(prep))
    assert calls == [1] and set(openings) == {"HG1", "LG1", "HG2", "LG2"}
    fresh = layout_from_file(path, prep.pair)
    assert prep.layout.delivery_top.equals(fresh.delivery_top)
    assert prep.layout.suction_bottom.equals(fresh.suction_bottom)


def test_no_layout_without_grooves_and_for_a_cchgp():
    assert prepare_input("ref2-spur", {"grooves": "none"}).layout is None
    assert prepare_input("ref3").layout is None
