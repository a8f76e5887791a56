"""Shared checks of the command-line tests: a bad input is refused with one line and leaves
its folder as it was. How long a refusal takes a user (under 2 s) is measured in fresh
processes by ``benchmarks/bench_refusals.py``, not asserted here."""

from __future__ import annotations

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
def refused(gearopt_cli):
    """``refused(folder, *argv, parts=())``: run ``gearopt *argv`` and check status 2, one
    ``gearopt: error:`` line holding every part, nothing on stdout and nothing written into
    ``folder``; returns the line."""

    def check(folder, *argv, parts=()):
        before = folder_tree(folder)
        code, out, err = gearopt_cli(*argv)
        assert "Traceback" not in err, err
        assert code == 2, (code, err)
        lines = err.splitlines()
        assert len(lines) == 1 and lines[0].startswith("gearopt: error: "), err
        for part in parts:
            assert part in lines[0], (part, lines[0])
        assert out == ""
        assert folder_tree(folder) == before, "something was written or changed"
        return lines[0]

    return check
