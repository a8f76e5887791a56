"""Hydraulic connections (Sections 5.2-5.6): orifices with sonic choking (Eqs 177-179, 187-190),
laminar gaps (Eq 180), the radial tip gap from the tooth outline and the opening geometry (Eqs 192-198, Figure 109)."""

from typing import TYPE_CHECKING

from gearmodel._exports import lazy_exports

if TYPE_CHECKING:  # the face's names, imported on first use (gearmodel._exports)
    from gearmodel.hydraulics.gap import (
        conductance_flow,
        couette_flow,
        gap_conductance,
        gap_flow,
    )
    from gearmodel.hydraulics.openings import (
        helical_opening_area,
        helical_opening_perimeter,
        hydraulic_diameter,
        radial_tip_gap,
        section_phase,
        tip_helix_angle,
        tip_leakage_area,
        tip_leakage_area_profile,
    )
    from gearmodel.hydraulics.orifice import (
        CHOKE_SHARPNESS,
        choked_orifice_flow,
        discharge_coefficient,
        orifice_conductance_laminar,
        orifice_flow,
        smooth_min,
        sound_speed,
    )
    from gearmodel.hydraulics.tip_gap import (
        TipGapLaw,
        gap_integrals,
        outline_recession,
        tip_gap_flow,
    )

__getattr__, __dir__, __all__ = lazy_exports(__name__, __file__)
