"""Atomic file writes and never-overwriting run folders."""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

from gearopt.errors import InputError


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path``; on success it replaces ``path`` atomically.

    The temporary path is absolute: a relative folder whose name holds a colon
    (``--out tcp:/host``) would otherwise read as a URI to pyarrow's Parquet writer."""
    path = Path(path).absolute()
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)          # mkstemp's 0600 would hide results from others
    try:
        yield Path(tmp)
        with open(tmp, "rb") as fh:        # on disk before it replaces the old file
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def write_text(path, text):
    """Write ``text`` to ``path`` atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def check_writable(path, what, folder=False):
    """Refuse with an :class:`InputError` an output ``path`` that cannot be written, before any
    work starts: ``what`` names the option or field (``"simulate: --out"``, ``"output"``).

    ``path`` is a file (``folder=False``: not an existing folder) or a folder (``folder=True``:
    not an existing file); the nearest existing folder on its way must take a new entry, which
    is tried with a temporary folder that is removed at once, so nothing is left behind (a
    read-only or virtual file system such as ``/sys`` or ``/proc`` refuses it even to root).
    Returns ``Path(path)``.
    """
    path = Path(path)
    allowed = "a folder that can be written" if folder else "a file in a folder that can be written"
    if folder and path.exists() and not path.is_dir():
        raise InputError(f"{what} '{path}' is a file, not a folder (allowed: {allowed})")
    if not folder and path.is_dir():
        raise InputError(f"{what} '{path}' is a folder (allowed: {allowed})")
    anchor = path if folder and path.is_dir() else path.parent
    while not anchor.exists() and anchor != anchor.parent:
        anchor = anchor.parent
    if not anchor.is_dir():
        raise InputError(f"{what} '{path}': '{anchor}' is a file, not a folder (allowed: "
                         f"{allowed})")
    try:
        os.rmdir(tempfile.mkdtemp(prefix=".gearopt-write-check-", dir=anchor))
    except OSError as exc:
        raise InputError(f"{what} '{path}': cannot write in '{anchor}' "
                         f"({exc.strerror or exc}; allowed: {allowed})") from None
    return path


def check_out(out, command="simulate"):
    """``Path(out)``, absolute: a new (or empty) output folder that can be written, checked
    before any work so that a long run never ends unable to keep its results; ``command``
    names the command in the message (``simulate``, ``map``, ``ripple``, ``geometry``)."""
    out = Path(out)
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise InputError(f"{command}: --out '{out}' exists and is not empty (earlier results are "
                         "never overwritten)")
    return check_writable(out, f"{command}: --out", folder=True).absolute()


def new_run_dir(parent, name):
    """Create and return a fresh folder ``parent/name-YYYYmmdd-HHMMSS[-k]``; never reuses one."""
    import time

    parent = Path(parent).absolute()     # a name with a colon is no URI to pyarrow
    parent.mkdir(parents=True, exist_ok=True)
    stamp = time.strftime("%Y%m%d-%H%M%S")
    for k in range(1000):
        cand = parent / (f"{name}-{stamp}" + (f"-{k}" if k else ""))
        try:
            cand.mkdir()
            return cand
        except FileExistsError:
            continue
    raise RuntimeError(f"could not create a new run folder in {parent}")
