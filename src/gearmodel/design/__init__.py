"""The design model of Section 8.1: gear pairs, the 13 constraints and 2 objectives, and
vectorized evaluation of whole populations."""

from typing import TYPE_CHECKING

from gearmodel._exports import lazy_exports

if TYPE_CHECKING:  # the face's names, imported on first use (gearmodel._exports)
    from gearmodel.design.constraints import (
        DESCRIPTIONS,
        EXPLICIT,
        IMPLICIT,
        ConstraintSettings,
        explicit_margins,
        implicit_margins,
    )
    from gearmodel.design.evaluation import (
        VARIABLES,
        InvoluteEvaluation,
        as_design_matrix,
        evaluate,
        reason_lists,
    )
    from gearmodel.design.objectives import (
        OBJECTIVE_CAP,
        of1_non_uniformity,
        of2_volume_per_displacement,
        pump_volume,
    )
    from gearmodel.design.pair import DUAL_FLANK_BACKLASH, GearPair, evaluate_pairs

__getattr__, __dir__, __all__ = lazy_exports(__name__, __file__)
