"""The package layout: pipeline sub-packages in layers that only point down, no import cycle
between files, short functions and modules, package faces whose every name resolves, and a
test tree that mirrors both packages.

The layer order is the one the README's layout section states (its ``layers, bottom to top``
lines); the test reads it from there, so the README and the code cannot drift apart.
"""

from __future__ import annotations

import ast
import importlib
import re
from pathlib import Path

import pytest

from gearmodel._exports import face_names

ROOT = Path(__file__).resolve().parents[2]
SRC = ROOT / "src"
PACKAGES = ("gearmodel", "gearopt")
#: the longest function allowed (a table of data would be named here, with its reason)
MAX_FUNCTION_LINES = 100
LONG_FUNCTIONS_ALLOWED: dict[str, str] = {}
#: where a function may import a project module: the command modules, whose imports of the
#: services wait until a command runs so that ``gearopt --help`` starts without numpy
#: (``benchmarks/bench_startup.py`` prints the time)
LOCAL_IMPORTS_ALLOWED = ("gearopt.cli",)


def _module_name(path):
    parts = list(path.relative_to(SRC).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


MODULES = {_module_name(p): p for pkg in PACKAGES for p in (SRC / pkg).rglob("*.py")}


def _trees():
    return {m: ast.parse(p.read_text(encoding="utf-8")) for m, p in MODULES.items()}


TREES = _trees()


def _targets(module, node):
    """Project modules that an import node of ``module`` loads."""
    if isinstance(node, ast.Import):
        names = [a.name for a in node.names]
    else:
        base = node.module or ""
        if node.level:
            pkg = module if MODULES[module].name == "__init__.py" else module.rpartition(".")[0]
            for _ in range(node.level - 1):
                pkg = pkg.rpartition(".")[0]
            base = f"{pkg}.{base}" if base else pkg
        subs = [f"{base}.{a.name}" for a in node.names]
        # importing a sub-module runs its package's face, which imports nothing at run time
        names = subs if all(s in MODULES for s in subs) else [base, *subs]
    out = set()
    for name in names:
        if name.split(".")[0] not in PACKAGES:
            continue
        while name not in MODULES and "." in name:
            name = name.rpartition(".")[0]
        if name in MODULES and name != module:
            out.add(name)
    return out


def _imports():
    """``{module: {(target, local)}}``: every import of a project module, with whether it sits
    inside a function."""
    edges = {}
    for module, tree in TREES.items():
        local = {id(n) for f in ast.walk(tree) if isinstance(f, (ast.FunctionDef, ast.AsyncFunctionDef))
                 for n in ast.walk(f) if isinstance(n, (ast.Import, ast.ImportFrom))}
        for node in ast.walk(tree):
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                for t in _targets(module, node):
                    edges.setdefault(module, set()).add((t, id(node) in local))
    return edges


IMPORTS = _imports()


def _readme_layers():
    """``{package: [sub-package, ...]}`` bottom to top, from the README's layout section."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    layers = {}
    for pkg, order in re.findall(r"^(gearmodel|gearopt) layers, bottom to top: (.+)$", text, re.M):
        layers[pkg] = [s.strip().strip("`") for s in order.split("<")]
    return layers


LAYERS = _readme_layers()


def _layer(module):
    """``(package, rank)`` of a module: its sub-package's place in the README order (a
    top-level module such as ``errors`` below every sub-package, the package face and its
    ``__main__`` above)."""
    parts = module.split(".")
    order = LAYERS[parts[0]]
    if len(parts) == 1 or parts[1] == "__main__":     # the face and ``python -m``: the top
        return parts[0], len(order)
    name = parts[1]
    if name in order:
        return parts[0], order.index(name)
    return parts[0], -1


def test_the_readme_states_the_layers_of_both_packages():
    for pkg in PACKAGES:
        assert pkg in LAYERS, f"README.md: no '{pkg} layers, bottom to top:' line"
        subs = {p.parent.name for p in (SRC / pkg).glob("*/__init__.py")}
        modules = {p.stem for p in (SRC / pkg).glob("*.py") if p.stem not in ("__init__", "__main__")}
        named = set(LAYERS[pkg])
        assert subs <= named, f"{pkg}: sub-packages missing from the README order: {subs - named}"
        assert named <= subs | modules, f"{pkg}: README names unknown layers: {named - subs - modules}"


def test_no_import_cycle_between_files():
    graph = {m: {t for t, _ in IMPORTS.get(m, ())} for m in MODULES}
    index, low, stack, on, cycles, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                cycles.append(sorted(comp))

    for v in graph:
        if v not in index:
            visit(v)
    assert not cycles


def test_every_import_points_down_the_layers():
    """At module level and inside functions: a sub-package imports only itself and those
    below it in the README's order; gearmodel never imports gearopt."""
    bad = []
    for module, targets in IMPORTS.items():
        pkg, rank = _layer(module)
        for target, _ in targets:
            tpkg, trank = _layer(target)
            if pkg == "gearmodel" and tpkg == "gearopt":
                bad.append((module, target))
            elif tpkg == pkg and len(target.split(".")) > 1 and trank > rank and \
                    module.split(".")[:2] != target.split(".")[:2]:
                bad.append((module, target))
    assert not bad


def test_project_imports_inside_functions_only_where_they_save_start_up_time():
    bad = sorted({(m, t) for m, targets in IMPORTS.items() for t, local in targets
                  if local and not m.startswith(LOCAL_IMPORTS_ALLOWED)})
    assert not bad


def test_no_function_over_100_lines():
    long = {}
    for module, tree in TREES.items():
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                n = node.end_lineno - node.lineno + 1
                key = f"{module}.{node.name}"
                if n > MAX_FUNCTION_LINES and key not in LONG_FUNCTIONS_ALLOWED:
                    long[key] = n
    assert not long


@pytest.mark.parametrize("package", PACKAGES)
def test_at_most_six_top_level_modules_and_none_over_700_lines(package):
    top = [p for p in (SRC / package).glob("*.py")]
    assert len(top) <= 6, sorted(p.name for p in top)
    long = {str(p.relative_to(SRC)): n for p in (SRC / package).rglob("*.py")
            if (n := len(p.read_text(encoding="utf-8").splitlines())) > 700}
    assert not long


FACES = {m: face_names(m, p) for m, p in MODULES.items() if p.name == "__init__.py"
         and "lazy_exports" in p.read_text(encoding="utf-8")}


@pytest.mark.parametrize("face", sorted(FACES))
def test_every_name_of_a_package_face_resolves(face):
    """Each name of a face imports, is the object its module defines, is listed in that
    module's ``__all__``, and is in the face's ``__all__``."""
    package = importlib.import_module(face)
    for name, (module, attr) in FACES[face].items():
        value = getattr(package, name)
        mod = importlib.import_module(module)
        assert value is getattr(mod, attr), (face, name)
        assert attr in getattr(mod, "__all__", [attr]), f"{module}.__all__ lacks {attr}"
        assert name in package.__all__
        assert f"{face}.{name}" not in MODULES, f"{face}.{name} is both a face name and a module"


def test_every_gearmodel_sub_package_has_a_face():
    missing = [p.parent.name for p in (SRC / "gearmodel").glob("*/__init__.py")
               if f"gearmodel.{p.parent.name}" not in FACES]
    assert not missing


@pytest.mark.parametrize("package", PACKAGES)
def test_tests_mirror_the_packages(package):
    """Every test folder names a sub-package, and every sub-package has a test folder."""
    tests = ROOT / "tests" / package
    for f in tests.rglob("test_*.py"):
        sub = f.parent.relative_to(ROOT / "tests")
        assert (SRC / sub).is_dir(), f"{f.relative_to(ROOT)}: no package src/{sub}"
    for d in (SRC / package).glob("*/__init__.py"):
        sub = d.parent.name
        assert any((tests / sub).glob("test_*.py")), f"src/{package}/{sub}: no tests/{package}/{sub}"


def test_model_code_and_model_tests_do_not_import_gearopt():
    files = list((ROOT / "tests" / "gearmodel").rglob("*.py"))
    bad = {}
    for f in files:
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                     [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            bad.update({str(f.relative_to(ROOT)): n for n in names if n.split(".")[0] == "gearopt"})
    assert not bad


def test_api_services_and_reports_do_not_import_the_cli():
    bad = {m: t for m, targets in IMPORTS.items() for t, _ in targets
           if m.startswith(("gearopt.api", "gearopt.services", "gearopt.reports"))
           and t.startswith("gearopt.cli")}
    assert not bad
