"""``--resume`` does not run code from a run folder (issue 27): every pymoo checkpoint is written
with the SHA-256 of its bytes in ``checkpoint.sha256.json`` beside it, and a checkpoint whose
bytes do not match (replaced, edited, copied in), or that has no record, is refused before it
is unpickled; the unpickler builds only what a checkpoint holds (pymoo, gearopt, gearmodel,
numpy arrays and generators), so a payload is refused even with a forged record.
"""

from __future__ import annotations

import hashlib
import json
import os
import pickle

import numpy as np
import pytest

from gearopt.errors import InputError
from gearopt.storage import store


class _Payload:
    """Unpickling this runs ``os.system`` (what a tampered checkpoint would do)."""

    def __init__(self, marker):
        self.marker = marker

    def __reduce__(self):
        return (os.system, (f"touch {self.marker}",))


def _state():
    rng = np.random.default_rng(5)
    return {"algorithm": {"rng": rng, "X": rng.random((4, 7))}, "generation": 4,
            "parts": ["gens-000001-000004.parquet"], "history": [(0, 0.1, 3, 0)],
            "done": False, "summary": None}


def test_a_checkpoint_is_written_with_its_sha256_and_read_back(tmp_path):
    path = tmp_path / "checkpoint.pkl"
    store.save_checkpoint(path, _state())
    record = json.loads((tmp_path / "checkpoint.sha256.json").read_text())
    assert record == {"file": "checkpoint.pkl",
                      "sha256": [hashlib.sha256(path.read_bytes()).hexdigest()]}
    got = store.load_checkpoint(path)
    assert got["generation"] == 4 and got["algorithm"]["X"].shape == (4, 7)
    # the generator comes back in the same state (the resume is bit-identical)
    assert got["algorithm"]["rng"].random() == _state()["algorithm"]["rng"].random()
    store.save_checkpoint(path, {**_state(), "generation": 8})      # replaced: one hash left
    assert len(json.loads((tmp_path / "checkpoint.sha256.json").read_text())["sha256"]) == 1
    assert store.load_checkpoint(path)["generation"] == 8


def test_a_replaced_checkpoint_is_refused_before_it_is_unpickled(tmp_path):
    path = tmp_path / "checkpoint.pkl"
    marker = tmp_path / "ran"
    store.save_checkpoint(path, _state())
    path.write_bytes(pickle.dumps(_Payload(marker)))
    with pytest.raises(InputError, match="SHA-256 does not match the one recorded") as err:
        store.load_checkpoint(path)
    assert "not unpickled" in str(err.value) and "\n" not in str(err.value)
    assert not marker.exists()


def test_a_checkpoint_without_its_record_is_refused(tmp_path):
    path = tmp_path / "checkpoint.pkl"
    marker = tmp_path / "ran"
    path.write_bytes(pickle.dumps(_Payload(marker)))        # a folder of an older gearopt
    with pytest.raises(InputError, match="no recorded SHA-256"):
        store.load_checkpoint(path)
    assert not marker.exists()


def test_a_payload_with_a_forged_record_is_still_not_run(tmp_path):
    path = tmp_path / "checkpoint.pkl"
    marker = tmp_path / "ran"
    data = pickle.dumps({"algorithm": _Payload(marker)})
    path.write_bytes(data)
    (tmp_path / "checkpoint.sha256.json").write_text(json.dumps(
        {"file": path.name, "sha256": [hashlib.sha256(data).hexdigest()]}))
    with pytest.raises(InputError, match="does not hold posix.system|does not hold os.system"):
        store.load_checkpoint(path)
    assert not marker.exists()


def test_a_kill_while_a_checkpoint_is_replaced_leaves_it_readable(tmp_path):
    """The record lists the old and the new hash while the file is replaced."""
    path = tmp_path / "checkpoint.pkl"
    store.save_checkpoint(path, _state())
    old = hashlib.sha256(path.read_bytes()).hexdigest()
    new_bytes = pickle.dumps({**_state(), "generation": 8}, protocol=pickle.HIGHEST_PROTOCOL)
    new = hashlib.sha256(new_bytes).hexdigest()
    record = tmp_path / "checkpoint.sha256.json"
    record.write_text(json.dumps({"file": path.name, "sha256": [old, new]}))   # killed here
    assert store.load_checkpoint(path)["generation"] == 4
    path.write_bytes(new_bytes)                                                 # or here
    assert store.load_checkpoint(path)["generation"] == 8
