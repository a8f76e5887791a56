"""Lazy re-export of a sub-package's public names from its modules (PEP 562).

``gearmodel.fluid.density`` and ``from gearmodel.chambers import chamber_areas`` work without
the package importing all of its modules up front, so the sub-packages never import each
other in a cycle.
"""

import importlib


def lazy_exports(package, exports):
    """``(__getattr__, __dir__)`` for ``package`` whose name ``n`` lives in ``exports[n]``."""

    def __getattr__(name):
        if name in exports:
            return getattr(importlib.import_module(f"{package}.{exports[name]}"), name)
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def __dir__():
        return sorted(set(exports) | set(vars(importlib.import_module(package))))

    return __getattr__, __dir__
