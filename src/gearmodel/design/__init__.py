"""The design model of Section 8.1: gear pairs, the 13 constraints and 2 objectives, and
vectorized evaluation of whole populations."""

from gearmodel._exports import lazy_exports

#: public names of the sub-modules, imported on first use (no import cycles)
_EXPORTS = {
    "ConstraintSettings": "constraints",
    "DESCRIPTIONS": "constraints",
    "DUAL_FLANK_BACKLASH": "pair",
    "EXPLICIT": "constraints",
    "GearPair": "pair",
    "IMPLICIT": "constraints",
    "InvoluteEvaluation": "evaluation",
    "OBJECTIVE_CAP": "objectives",
    "VARIABLES": "evaluation",
    "as_design_matrix": "evaluation",
    "evaluate": "evaluation",
    "evaluate_pairs": "pair",
    "explicit_margins": "constraints",
    "implicit_margins": "constraints",
    "of1_non_uniformity": "objectives",
    "of2_volume_per_displacement": "objectives",
    "pump_volume": "objectives",
    "reason_lists": "evaluation",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
