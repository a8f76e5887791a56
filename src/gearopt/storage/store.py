"""The run folder as a store: streamed Parquet parts, checkpoints, markers and the config hash.

Layout of a run folder ``RUN/``::

    campaign.yaml, config.json           resolved campaign and its hash (checked on resume)
    cases/<case>/sobol/chunk-NNNNNN.parquet
                                         kept Sobol designs of chunk N, in sequence order
    cases/<case>/sobol/done.json         the Sobol search of the case is complete
    cases/<case>/island-KK/gens-AAAAAA-BBBBBB.parquet
                                         NSGA-II offspring of generations A..B (one file per
                                         generation until the next checkpoint merges them)
    cases/<case>/island-KK/checkpoint.pkl
                                         pymoo algorithm state and the list of committed parts
    cases/<case>/island-KK/status.json   generation, front size and hypervolume (progress)

Every file is written to a temporary name and renamed, so a crash leaves whole files only;
the checkpoint is the truth on resume: parts it does not list are removed and recomputed.
"""

from __future__ import annotations

import hashlib
import json
import os
import pickle
from pathlib import Path

import pyarrow.parquet as pq

from gearopt.storage.atomic import atomic_path, write_text


def case_id(teeth, tip_width_min):
    """Folder name of one problem: ``z12-tw0`` (tip width in 1e-4 module units)."""
    return f"z{int(teeth)}-tw{int(round(float(tip_width_min) * 1e4))}"


def config_hash(resolved):
    """SHA-256 of the result-relevant part of a resolved campaign (JSON, sorted keys)."""
    relevant = {k: v for k, v in resolved.items() if k not in _NOT_RESULT_KEYS}
    text = json.dumps(relevant, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


#: keys that change how a run is executed or described, not its results
_NOT_RESULT_KEYS = ("n_jobs", "execution", "output", "description")


def flat_diff(a, b, prefix=""):
    """Dotted key paths whose values differ between two nested mappings."""
    out = []
    for k in sorted(set(a) | set(b), key=str):
        p = f"{prefix}{k}"
        va, vb = a.get(k, "<absent>"), b.get(k, "<absent>")
        if isinstance(va, dict) and isinstance(vb, dict):
            out.extend(flat_diff(va, vb, p + "."))
        elif va != vb:
            out.append(f"{p}: {va!r} -> {vb!r}")
    return out


def write_table(path, table, fast=False):
    """Write a pyarrow table to Parquet atomically.

    ``fast`` (per-generation parts, merged at the next checkpoint): no compression,
    dictionary or statistics, which cuts Parquet's fixed cost per file severalfold.
    """
    with atomic_path(path) as tmp:
        if fast:
            pq.write_table(table, tmp, compression="none", use_dictionary=False,
                           write_statistics=False)
        else:
            pq.write_table(table, tmp, compression="zstd")
    return Path(path)


def write_json(path, data):
    write_text(path, json.dumps(data, indent=1, default=float))


def read_json(path):
    return json.loads(Path(path).read_text())


def save_checkpoint(path, state):
    """Pickle ``state`` atomically."""
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:
            pickle.dump(state, f, protocol=pickle.HIGHEST_PROTOCOL)
            f.flush()
            os.fsync(f.fileno())


def load_checkpoint(path):
    with open(path, "rb") as f:
        return pickle.load(f)


def sobol_parts(case_dir):
    return sorted((Path(case_dir) / "sobol").glob("chunk-*.parquet"))


def island_dirs(case_dir):
    return sorted(Path(case_dir).glob("island-*"))
