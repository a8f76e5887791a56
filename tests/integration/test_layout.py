"""The package layout of issue 9: pipeline sub-packages, short modules, one direction of use."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SRC = ROOT / "src"


def _imports(path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            yield from (a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            yield node.module


@pytest.mark.parametrize("package", ["gearmodel", "gearopt"])
def test_at_most_six_top_level_modules_and_none_over_700_lines(package):
    top = [p for p in (SRC / package).glob("*.py")]
    assert len(top) <= 6, sorted(p.name for p in top)
    long = {str(p.relative_to(SRC)): n for p in (SRC / package).rglob("*.py")
            if (n := len(p.read_text(encoding="utf-8").splitlines())) > 700}
    assert not long


def test_model_code_and_model_tests_do_not_import_gearopt():
    files = list((SRC / "gearmodel").rglob("*.py")) + list((ROOT / "tests" / "gearmodel").rglob("*.py"))
    bad = {str(f.relative_to(ROOT)): m for f in files for m in _imports(f)
           if m == "gearopt" or m.startswith("gearopt.")}
    assert not bad


def test_api_services_and_reports_do_not_import_the_cli():
    files = [SRC / "gearopt" / "api.py", *(SRC / "gearopt" / "services").rglob("*.py"),
             *(SRC / "gearopt" / "reports").rglob("*.py")]
    bad = {str(f.relative_to(ROOT)): m for f in files for m in _imports(f)
           if m.startswith("gearopt.cli")}
    assert not bad


def test_tests_mirror_the_packages():
    for f in (ROOT / "tests" / "gearmodel").rglob("test_*.py"):
        package = f.parent.relative_to(ROOT / "tests")
        assert (SRC / package).is_dir(), f"{f.relative_to(ROOT)}: no package src/{package}"
