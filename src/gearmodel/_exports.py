"""Package faces that import their modules on first use (PEP 562).

A package's ``__init__.py`` lists its public names once, as the imports of an
``if TYPE_CHECKING:`` block, which IDEs and type checkers read as ordinary imports::

    from typing import TYPE_CHECKING

    from gearmodel._exports import lazy_exports

    if TYPE_CHECKING:
        from gearmodel.fluid.static import bulk_modulus, density

    __getattr__, __dir__, __all__ = lazy_exports(__name__, __file__)

At run time :func:`lazy_exports` reads the same block from the file, so ``gearmodel.fluid.density``
and ``from gearmodel.fluid import density`` work without the package importing all of its
modules up front: importing one sub-package never loads the others, and ``gearopt --help``
starts without numpy.
"""

from __future__ import annotations

import ast
import importlib
import sys
from pathlib import Path

__all__ = ["face_names", "lazy_exports"]


def _is_type_checking(test):
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def face_names(package, init_file):
    """``{name: (module, attribute)}`` of the ``if TYPE_CHECKING:`` imports of a package face.

    Parameters
    ----------
    package : str
        The package's dotted name (its ``__name__``).
    init_file : str or path
        Its ``__init__.py``.
    """
    tree = ast.parse(Path(init_file).read_text(encoding="utf-8"))
    names = {}
    for node in tree.body:
        if not (isinstance(node, ast.If) and _is_type_checking(node.test)):
            continue
        for imp in node.body:
            if not isinstance(imp, ast.ImportFrom):
                raise TypeError(f"{init_file}: the TYPE_CHECKING block of a face holds only "
                                f"'from MODULE import NAME' lines (line {imp.lineno})")
            module = imp.module or ""
            if imp.level:
                base = package.rsplit(".", imp.level - 1)[0] if imp.level > 1 else package
                module = f"{base}.{module}" if module else base
            for alias in imp.names:
                names[alias.asname or alias.name] = (module, alias.name)
    return names


def lazy_exports(package, init_file):
    """``(__getattr__, __dir__, __all__)`` of the face of ``package``.

    Each name of the face's ``if TYPE_CHECKING:`` block is imported from its module on first
    use and then kept in the package's namespace.
    """
    exports = face_names(package, init_file)

    def __getattr__(name):
        try:
            module, attr = exports[name]
        except KeyError:
            raise AttributeError(f"module {package!r} has no attribute {name!r}") from None
        mod = importlib.import_module(module)
        try:
            value = getattr(mod, attr)
        except AttributeError:                   # a sub-module named in the face
            value = importlib.import_module(f"{module}.{attr}")
        setattr(sys.modules[package], name, value)
        return value

    def __dir__():
        return sorted(set(exports) | set(vars(sys.modules[package])))

    return __getattr__, __dir__, sorted(exports)
