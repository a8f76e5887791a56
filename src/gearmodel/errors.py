"""Typed errors of the model: what went wrong decides how a caller reports it.

* :class:`InputError` -- bad user input (a design, campaign, simulation or operating point
  field outside its allowed range); ``str()`` is one line that names the field and the range.
* :class:`GeometryError` -- a design whose geometry cannot be built (the gears interpenetrate or
  do not mesh, a chamber the model cannot form).
* :class:`SolverError` -- a simulation that failed (the integrator stopped, a non-finite state).

Campaigns turn the last two into an infeasible design with a reason; the command line prints
the first as one line and exits with status 2.
"""


class GearModelError(Exception):
    """Base class of the errors raised by :mod:`gearmodel`."""


class InputError(GearModelError, ValueError):
    """Bad user input (campaign, design or operating point); ``str()`` is one line."""


class GeometryError(GearModelError, ValueError):
    """A design whose gears or chambers cannot be built; ``str()`` names the cause."""


class SolverError(GearModelError, RuntimeError):
    """A simulation that failed to integrate; ``str()`` names the cause and the time."""


class NoReliefGroovesWarning(UserWarning):
    """An involute pump simulated without relief grooves (``Pump(table)``): its tooth spaces
    are trapped at the mesh and their pressure runs to thousands of bar."""
