"""Meshing of a gear pair (Section 2.4): dual-flank pitch radius, contact ratio, backlash, tip
width, and the helical conversions."""

from gearmodel._exports import lazy_exports

#: public names of the sub-modules, imported on first use (no import cycles)
_EXPORTS = {
    "action_to_mate_tip": "contact",
    "action_to_working_start": "contact",
    "backlash": "contact",
    "backlash_check": "contact",
    "backlash_interval_half": "contact",
    "base_pitch": "contact",
    "contact_ratio": "contact",
    "dual_flank_pitch_radius": "contact",
    "helix_angle_for_rotation": "helical",
    "helix_contact_ratio": "helical",
    "helix_rotation": "helical",
    "normal_module": "helical",
    "normal_pressure_angle": "helical",
    "tip_width": "contact",
    "tooth_thickness_angle": "contact",
    "transverse_module": "helical",
    "transverse_pressure_angle": "helical",
    "transverse_profile_shift": "helical",
    "working_pressure_angle": "contact",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
