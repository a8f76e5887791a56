"""The lumped-parameter simulator (Chapter 5): operating point, options, right-hand side of
Eq 176, the solver loop, the RT circuit control and the results."""

from gearmodel._exports import lazy_exports

#: public names of the sub-modules, imported on first use (no import cycles)
_EXPORTS = {
    "OperatingPoint": "options",
    "SimulationOptions": "options",
    "SimulationResult": "results",
    "deficit_budget": "results",
    "port_pressure_drop": "model",
    "simulate": "solver",
    "summary_metrics": "results",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
