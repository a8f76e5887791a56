"""Shared checks of the command-line tests: a bad input is refused with one line and leaves
its folder as it was."""

from __future__ import annotations

import time
from pathlib import Path

import pytest


def folder_tree(folder):
    """Every path under ``folder`` with its bytes (``None`` for a folder)."""
    return {str(p.relative_to(folder)): (p.read_bytes() if p.is_file() else None)
            for p in sorted(Path(folder).rglob("*"))}


@pytest.fixture(scope="session")
def tree():
    """:func:`folder_tree`, for the modules that compare a folder before and after."""
    return folder_tree


@pytest.fixture
def refused(gearopt_cli, request):
    """``refused(folder, *argv, parts=(), seconds=None)``: run ``gearopt *argv`` and check
    status 2, one ``gearopt: error:`` line holding every part, nothing on stdout, nothing
    written into ``folder`` and the refusal within ``seconds`` (default: the test module's
    ``REFUSAL_SECONDS``, else 5 s); returns the line."""
    default = getattr(request.module, "REFUSAL_SECONDS", 5.0)

    def check(folder, *argv, parts=(), seconds=None):
        seconds = default if seconds is None else seconds
        before = folder_tree(folder)
        t0 = time.perf_counter()
        code, out, err = gearopt_cli(*argv)
        elapsed = time.perf_counter() - t0
        assert "Traceback" not in err, err
        assert code == 2, (code, err)
        lines = err.splitlines()
        assert len(lines) == 1 and lines[0].startswith("gearopt: error: "), err
        for part in parts:
            assert part in lines[0], (part, lines[0])
        assert out == ""
        assert folder_tree(folder) == before, "something was written or changed"
        assert elapsed < seconds, f"refused only after {elapsed:.1f} s"
        return lines[0]

    return check
