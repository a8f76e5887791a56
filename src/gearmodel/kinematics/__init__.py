"""Kinematic flow (Chapter 4): analytical flow (Bonacini, dual flank, helical), relief-groove
porting, numerical flow from the chamber model and ripple metrics."""

from gearmodel._exports import lazy_exports

#: public names of the sub-modules, imported on first use (no import cycles)
_EXPORTS = {
    "FlowResult": "numerical",
    "Ripple": "ripple",
    "bonacini_flow": "analytic",
    "central_difference": "numerical",
    "contact_half_range": "analytic",
    "delimiting_point_dual_flank": "porting",
    "delimiting_point_single_flank": "porting",
    "displacement": "analytic",
    "dual_flank_switch_parameters": "porting",
    "flow_over_pitch": "analytic",
    "flow_peak_to_peak": "analytic",
    "groove_flow_over_pitch": "porting",
    "helical_flow_is_exact": "analytic",
    "helical_flow_offset": "analytic",
    "kinematic_flow": "numerical",
    "mean_flow": "analytic",
    "mean_flow_single_flank": "porting",
    "non_uniformity": "analytic",
    "refined_extremum": "numerical",
    "ripple": "ripple",
    "ripple_harmonic": "numerical",
    "secondary_contact_ratio": "porting",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
