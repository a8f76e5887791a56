"""``gearopt.storage.store``: the config hash (result-relevant keys only, order-free), the
difference listing of a refused resume, case folder names and the atomic Parquet, JSON and
checkpoint files of a run folder."""

from __future__ import annotations

import copy
import hashlib
import json

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from gearopt.inputs.campaign import load_campaign
from gearopt.storage import store


@pytest.fixture(scope="module")
def resolved(repo_root):
    """The resolved shipped quickstart campaign (what a run stores in config.json)."""
    return load_campaign(repo_root / "campaigns" / "quickstart.yaml").resolved()


def test_hash_is_sha256_of_the_sorted_result_keys(resolved):
    relevant = {k: v for k, v in resolved.items()
                if k not in ("n_jobs", "execution", "output", "description")}
    text = json.dumps(relevant, sort_keys=True, separators=(",", ":"))
    assert store.config_hash(resolved) == hashlib.sha256(text.encode()).hexdigest()


def test_hash_ignores_how_a_run_is_executed(resolved):
    h = store.config_hash(resolved)
    d = copy.deepcopy(resolved)
    d.update(n_jobs=7, output="elsewhere", description="another text",
             execution={"backend": "dask", "scheduler": "tcp://h:8786", "workers": 9,
                        "checkpoint_every": 3})
    assert store.config_hash(d) == h
    reordered = dict(reversed(list(resolved.items())))
    reordered["nsga2"] = dict(reversed(list(resolved["nsga2"].items())))
    assert list(reordered) != list(resolved)
    assert store.config_hash(reordered) == h


@pytest.mark.parametrize("path, value", [
    (("seed",), 2), (("teeth",), [12, 14]), (("nsga2", "pop_size"), 61),
    (("constraints", "tip_width_min"), 0.1), (("bounds", "x"), [-1.0, 1.5]),
    (("family",), "involute-symmetric"), (("sobol", "n_designs"), 1024),
])
def test_hash_changes_with_a_result_key(resolved, path, value):
    d = copy.deepcopy(resolved)
    node = d
    for p in path[:-1]:
        node = node[p]
    node[path[-1]] = value
    assert store.config_hash(d) != store.config_hash(resolved)
    assert store.flat_diff(resolved, d) == [
        f"{'.'.join(path)}: {_get(resolved, path)!r} -> {value!r}"]


def _get(d, path):
    for p in path:
        d = d[p]
    return d


def test_flat_diff_names_absent_keys():
    assert store.flat_diff({"a": {"b": 1}}, {"a": {}, "c": 2}) == [
        "a.b: 1 -> '<absent>'", "c: '<absent>' -> 2"]
    assert store.flat_diff({"a": 1}, {"a": 1}) == []


def test_case_id_counts_tip_width_in_1e4_modules():
    assert store.case_id(12, 0.0) == "z12-tw0"
    assert store.case_id(14.0, 0.1) == "z14-tw1000"
    assert store.case_id(19, 0.00026) == "z19-tw3"       # rounded, not truncated


@pytest.mark.parametrize("fast", [False, True])
def test_parquet_json_and_checkpoint_round_trip(tmp_path, fast):
    t = pa.table({"a": np.arange(5, dtype=np.int16), "b": np.linspace(0, 1, 5),
                  "s": pa.array(list("vwxyz"))})
    path = store.write_table(tmp_path / "sobol" / "chunk-000001.parquet", t, fast=fast)
    back = pq.read_table(path)
    assert back.equals(t)
    meta = pq.ParquetFile(path).metadata.row_group(0).column(1)
    assert meta.compression == ("UNCOMPRESSED" if fast else "ZSTD")
    store.write_table(tmp_path / "sobol" / "chunk-000000.parquet", t)
    assert [p.name for p in store.sobol_parts(tmp_path)] == ["chunk-000000.parquet",
                                                             "chunk-000001.parquet"]
    store.write_json(tmp_path / "s.json", {"hv": np.float64(0.25), "front": 3})
    assert store.read_json(tmp_path / "s.json") == {"hv": 0.25, "front": 3}
    state = {"gen": 4, "X": np.arange(6.0).reshape(3, 2)}
    store.save_checkpoint(tmp_path / "island-01" / "checkpoint.pkl", state)
    got = store.load_checkpoint(tmp_path / "island-01" / "checkpoint.pkl")
    assert got["gen"] == 4 and np.array_equal(got["X"], state["X"])
    (tmp_path / "island-00").mkdir()
    assert [p.name for p in store.island_dirs(tmp_path)] == ["island-00", "island-01"]
    assert not [p for p in tmp_path.rglob(".*.tmp")]
