"""Meshing of a gear pair (Section 2.4): dual-flank pitch radius, contact ratio, backlash, tip
width, and the helical conversions."""

from typing import TYPE_CHECKING

from gearmodel._exports import lazy_exports

if TYPE_CHECKING:  # the face's names, imported on first use (gearmodel._exports)
    from gearmodel.meshing.contact import (
        action_to_mate_tip,
        action_to_working_start,
        backlash,
        backlash_check,
        backlash_interval_half,
        base_pitch,
        contact_ratio,
        dual_flank_pitch_radius,
        tip_width,
        working_pressure_angle,
    )
    from gearmodel.meshing.helical import (
        helix_angle_for_rotation,
        helix_contact_ratio,
        normal_module,
        normal_pressure_angle,
        transverse_module,
        transverse_pressure_angle,
        transverse_profile_shift,
    )

__getattr__, __dir__, __all__ = lazy_exports(__name__, __file__)
