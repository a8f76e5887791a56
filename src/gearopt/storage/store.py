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
    cases/<case>/island-KK/checkpoint.sha256.json
                                         the SHA-256 of checkpoint.pkl as it was written
    cases/<case>/island-KK/status.json   generation, front size and hypervolume (progress)

Every file is written to a temporary name and renamed, so a crash leaves whole files only;
the checkpoint is the truth on resume: parts it does not list are removed and recomputed.

A checkpoint is a pickle, and unpickling runs code named in the file, so a run folder is not
trusted blindly (issue 27): every checkpoint is written with the SHA-256 of its bytes in a JSON
file beside it, and :func:`load_checkpoint` refuses a checkpoint whose bytes do not match the
recorded hash (a file replaced, edited or copied from elsewhere) or that has no record, before
unpickling it; the unpickler then only builds the classes of pymoo, gearopt and gearmodel and
the numpy and builtin types a checkpoint holds (:class:`_CheckpointUnpickler`). The record is
beside the file, so it guards against a swapped or corrupted checkpoint, not against someone
who rewrites both files: resume only run folders you or your cluster wrote.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import pickle
from pathlib import Path

import pyarrow.parquet as pq
import yaml

from gearopt.errors import InputError
from gearopt.storage.atomic import atomic_path, new_run_dir, write_text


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


def _hash_path(path):
    path = Path(path)
    return path.with_name(path.stem + ".sha256.json")


def _recorded(path):
    """The SHA-256 values recorded for the checkpoint ``path`` (empty: no record)."""
    try:
        data = json.loads(_hash_path(path).read_text(encoding="utf-8"))
        return [str(h) for h in data.get("sha256", [])]
    except (OSError, ValueError, AttributeError, TypeError):
        return []


def save_checkpoint(path, state):
    """Pickle ``state`` atomically, with the SHA-256 of its bytes in the JSON beside it.

    The JSON lists the old and the new hash while the checkpoint is replaced, then only the
    new one: a kill at any moment leaves a checkpoint whose hash is recorded."""
    data = pickle.dumps(state, protocol=pickle.HIGHEST_PROTOCOL)
    digest = hashlib.sha256(data).hexdigest()
    old = _recorded(path) if Path(path).exists() else []
    write_text(_hash_path(path), json.dumps({"file": Path(path).name,
                                             "sha256": old[-1:] + [digest]}))
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
    write_text(_hash_path(path), json.dumps({"file": Path(path).name, "sha256": [digest]}))


#: the builtins and numpy globals a checkpoint holds (pymoo's algorithm, numpy arrays and
#: random generators); any class or function of pymoo, gearopt and gearmodel is allowed too
_SAFE_GLOBALS = {
    "builtins": {"set", "frozenset", "slice", "range", "complex", "dict", "list", "tuple",
                 "int", "float", "str", "bytes", "bytearray", "bool", "object"},
    "copyreg": {"_reconstructor"},
    "collections": {"OrderedDict"},
    "numpy": {"dtype", "ndarray", "sum"},
    "numpy._core.multiarray": {"_reconstruct", "scalar"},
    "numpy.core.multiarray": {"_reconstruct", "scalar"},
    "numpy._core.numeric": {"_frombuffer"},
    "numpy.core.numeric": {"_frombuffer"},
    "numpy.random._pickle": {"__generator_ctor", "__bit_generator_ctor",
                             "__randomstate_ctor"},
    "numpy.random.bit_generator": {"__pyx_unpickle_SeedSequence", "SeedSequence"},
    "numpy.random._pcg64": {"PCG64"},
    "numpy.random._mt19937": {"MT19937"},
}
_PACKAGES = ("pymoo", "gearopt", "gearmodel")


class _CheckpointUnpickler(pickle.Unpickler):
    """An unpickler that builds only what a checkpoint holds (:data:`_SAFE_GLOBALS`, and the
    classes and functions defined in pymoo, gearopt and gearmodel)."""

    def find_class(self, module, name):
        if name in _SAFE_GLOBALS.get(module, ()):
            return super().find_class(module, name)
        if module.split(".")[0] in _PACKAGES:
            obj = super().find_class(module, name)
            own = getattr(obj, "__module__", "") or ""
            if (isinstance(obj, type) or callable(obj)) and own.split(".")[0] in _PACKAGES:
                return obj
        raise pickle.UnpicklingError(f"a checkpoint does not hold {module}.{name}")


def load_checkpoint(path):
    """The state of a checkpoint written by :func:`save_checkpoint`; a checkpoint without a
    recorded hash, whose bytes do not match it, or that names anything a checkpoint does not
    hold is refused (:class:`gearopt.errors.InputError`) and never unpickled."""
    path = Path(path)
    data = path.read_bytes()
    recorded = _recorded(path)
    again = "delete its island folder to recompute that island, or start a new run"
    if not recorded:
        raise InputError(f"{path}: no recorded SHA-256 ({_hash_path(path).name} missing or "
                         f"unreadable: a run of an older gearopt, or a file not written by "
                         f"it); it is not unpickled; {again}")
    if hashlib.sha256(data).hexdigest() not in recorded:
        raise InputError(f"{path}: its SHA-256 does not match the one recorded when it was "
                         f"written (the file was changed or replaced); it is not unpickled; "
                         f"{again}")
    try:
        return _CheckpointUnpickler(io.BytesIO(data)).load()
    except (pickle.UnpicklingError, EOFError, AttributeError, ImportError) as exc:
        raise InputError(f"{path}: not a gearopt checkpoint ({exc}); {again}") from None


def sobol_parts(case_dir):
    return sorted((Path(case_dir) / "sobol").glob("chunk-*.parquet"))


def island_dirs(case_dir):
    return sorted(Path(case_dir).glob("island-*"))


def open_run_folder(resolved, parent, name, resume=None):
    """The run folder of a campaign whose resolved mapping is ``resolved``: a new
    ``parent/name-YYYYmmdd-HHMMSS`` with ``campaign.yaml`` and ``config.json`` (the mapping and
    its :func:`config_hash`), or the folder ``resume`` checked to hold the same campaign (a
    different one is an :class:`InputError` naming the keys that differ)."""
    digest = config_hash(resolved)
    if resume is None:
        run_dir = new_run_dir(parent, name)
        write_text(run_dir / "campaign.yaml", yaml.safe_dump(resolved, sort_keys=False))
        write_json(run_dir / "config.json", {"hash": digest, "resolved": resolved})
        return run_dir
    run_dir = Path(resume).absolute()
    cfg = run_dir / "config.json"
    if not cfg.is_file():
        raise InputError(f"--resume {run_dir}: not a run folder (config.json missing)")
    stored = read_json(cfg)
    if stored.get("hash") != digest:
        keep = {k: v for k, v in (stored.get("resolved") or {}).items()
                if k not in _NOT_RESULT_KEYS}
        new = {k: v for k, v in resolved.items() if k not in _NOT_RESULT_KEYS}
        diff = "; ".join(flat_diff(keep, new)) or "(the hash differs)"
        raise InputError(f"--resume {run_dir}: the folder holds another campaign (this one "
                         f"differs in {diff})")
    return run_dir
