"""Kinematic flow (Chapter 4): analytical flow (Bonacini, dual flank, helical), relief-groove
porting, numerical flow from the chamber model and ripple metrics."""

from typing import TYPE_CHECKING

from gearmodel._exports import lazy_exports

if TYPE_CHECKING:  # the face's names, imported on first use (gearmodel._exports)
    from gearmodel.kinematics.analytic import (
        bonacini_flow,
        contact_half_range,
        displacement,
        flow_over_pitch,
        flow_peak_to_peak,
        helical_flow_is_exact,
        helical_flow_offset,
        mean_flow,
        non_uniformity,
    )
    from gearmodel.kinematics.numerical import (
        FlowResult,
        central_difference,
        kinematic_flow,
        refined_extremum,
        ripple_harmonic,
    )
    from gearmodel.kinematics.porting import (
        delimiting_point_dual_flank,
        delimiting_point_single_flank,
        dual_flank_switch_parameters,
        groove_flow_over_pitch,
        mean_flow_single_flank,
        secondary_contact_ratio,
    )
    from gearmodel.kinematics.ripple import Ripple

__getattr__, __dir__, __all__ = lazy_exports(__name__, __file__)
