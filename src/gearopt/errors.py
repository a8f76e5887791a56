"""User-facing errors of :mod:`gearopt`: the typed errors of :mod:`gearmodel.errors`.

:class:`InputError` is one line that names the field and the allowed values. The command line
and :mod:`gearopt.api` raise the same errors with the same messages: ``gearopt`` prints
``gearopt: error: <message>`` for an :class:`InputError` (status 2) and ``gearopt: failed:
<first line>`` for the other :class:`GearModelError` (a geometry or a simulation that failed,
status 1); :func:`cli_message` gives that line for an exception the API raised.
"""

from gearmodel.errors import GearModelError, GeometryError, InputError, SolverError

__all__ = ["GearModelError", "GeometryError", "InputError", "SolverError", "cli_message"]


def cli_message(exc: GearModelError) -> str:
    """The line ``gearopt`` prints for ``exc``: ``gearopt: error: ...`` for bad input,
    ``gearopt: failed: ...`` (the first line) for a failed geometry or simulation."""
    if isinstance(exc, InputError):
        return f"gearopt: error: {exc}"
    lines = str(exc).splitlines()
    return f"gearopt: failed: {lines[0] if lines else type(exc).__name__}"
