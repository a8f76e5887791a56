"""User-facing errors of :mod:`gearopt`: the typed errors of :mod:`gearmodel.errors`.

:class:`InputError` is one line that names the field and the allowed values.
"""

from gearmodel.errors import GearModelError, GeometryError, InputError, SolverError

__all__ = ["GearModelError", "GeometryError", "InputError", "SolverError"]
