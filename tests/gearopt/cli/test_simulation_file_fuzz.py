"""Hypothesis-mutated simulation files either run or fail with one line naming the key;
never a traceback or a hang. Slow: each example that validates runs a revolution."""

from __future__ import annotations

import copy
import os
import tempfile
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

pytestmark = pytest.mark.slow

BASE = {
    "name": "fuzz", "design": "ref2-spur",
    "operating_point": {"speed_rpm": 2000, "delta_p_bar": 100, "inlet_bar": 1.0},
    "circuit": "VT", "fluid": "iso-vg46-table11", "grooves": "section4.4",
    # 110 steps (5 per half pitch) keep a chamber-model run to seconds; mutations still build it
    "geometry": {"center_distance_mm": 31.79, "casing_radius_mm": 19.36, "steps": 110},
    "leakage": {"lateral_gap_um": 20, "eccentricity1_um": [0.0, 0.0]},
    "ports": {"outlet_volume_cm3": 50.0},
    # the evaluation budget (5x the base case's 2e4) bounds an expensive mutation to about
    # a minute: past it the run ends with one `gearopt: failed:` line, which is an answer
    "solver": {"max_revolutions": 1, "min_revolutions": 1, "max_evaluations": 100000},
}
#: key paths that are mutated; the cost knobs (revolutions, steps, tolerances) are not: their
#: ranges are validated, and a valid but expensive value is a long run, not a failure
PATHS = [
    ("operating_point", "speed_rpm"), ("operating_point", "delta_p_bar"),
    ("operating_point", "inlet_bar"), ("circuit",), ("fluid",), ("grooves",),
    ("geometry", "center_distance_mm"), ("geometry", "casing_radius_mm"),
    ("geometry", "opening_angle_deg"), ("leakage", "lateral_gap_um"),
    ("leakage", "radial_clearance_um"), ("leakage", "enabled"), ("leakage", "eccentricity1_um"),
    ("leakage", "shaft_radius_mm"), ("ports", "outlet_volume_cm3"), ("ports", "inlet_area_mm2"),
    ("solver", "method"), ("solver", "cq_max"), ("solver", "choking"), ("design",),
    ("unknown_key",), ("geometry", "bogus"),
]
VALUES = st.one_of(
    st.none(), st.booleans(), st.integers(-10**6, 10**6),
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(min_value=1e-3, max_value=1e3),
    st.sampled_from(["", "VT", "rt", "BDF", "none", "ref1", "gear1", "x" * 300, "section4.4"]),
    st.lists(st.floats(-50, 50), max_size=3), st.dictionaries(st.text(max_size=5), st.integers(), max_size=2),
)


@pytest.fixture(scope="module")
def table_file(tmp_path_factory):
    from gearmodel.chambers.table import involute_table
    from gearmodel.data.design_files import load_design
    from gearopt.inputs.table_record import involute_design_record, stamp

    path = tmp_path_factory.mktemp("fuzz") / "geometry.npz"
    pair = load_design("ref2-spur")
    # the record gearopt writes (issue 27: a table without it is refused)
    stamp(involute_table(pair, n_steps=110), involute_design_record(pair)).save(path)
    return path


# CI runs the same 120 examples every time (derandomized: a failure there reproduces here with
# CI=1). It ran 200 (650 s of the CI budget) until the groove campaigns' slow tests needed
# the time; 120 still draw each of the 22 mutated paths several times. A local run draws 40
# new ones
@settings(max_examples=120 if os.environ.get("CI") else 40, deadline=None,
          derandomize=bool(os.environ.get("CI")),
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(mutations=st.lists(st.tuples(st.sampled_from(PATHS), VALUES), min_size=1, max_size=3),
       reuse=st.booleans())
def test_mutated_simulation_file_runs_or_names_the_key(mutations, reuse, table_file, tmp_path,
                                                       gearopt_cli):
    data = copy.deepcopy(BASE)
    if reuse:
        data["geometry"] = {"file": str(table_file)}
    for path, value in mutations:
        node = data
        for key in path[:-1]:
            if not isinstance(node.get(key), dict):
                node[key] = {}
            node = node[key]
        node[path[-1]] = value
    folder = Path(tempfile.mkdtemp(dir=tmp_path))     # hypothesis replays examples: a new one
    f = folder / "sim.yaml"
    try:
        f.write_text(yaml.safe_dump(data))
    except (yaml.YAMLError, ValueError):
        return
    code, stdout, stderr = gearopt_cli("simulate", f, "--n-jobs", 1, "--out", folder / "out")
    assert "Traceback" not in stderr
    if code == 0:
        assert (folder / "out" / "summary.json").is_file()
        return
    line = stderr.strip()
    assert code in (1, 2), stderr
    assert line.startswith("gearopt: ") and line.count("\n") == 0, stderr
    if code == 2:                       # an input error names the key it is about
        keys = {k for path, _ in mutations for k in path} | {"design"}
        assert any(k in line for k in keys), (mutations, line)
