"""The lumped-parameter simulator (Chapter 5): operating point, options, right-hand side of
Eq 176, the solver loop, the RT circuit control and the results."""

from typing import TYPE_CHECKING

from gearmodel._exports import lazy_exports

if TYPE_CHECKING:  # the face's names, imported on first use (gearmodel._exports)
    from gearmodel.simulation.inputs import Conditions, Physics, Pump
    from gearmodel.simulation.model import port_pressure_drop
    from gearmodel.simulation.options import OperatingPoint, SimulationOptions
    from gearmodel.simulation.results import (
        SimulationResult,
        deficit_budget,
        summary_metrics,
    )
    from gearmodel.simulation.solver import simulate

__getattr__, __dir__, __all__ = lazy_exports(__name__, __file__)
