"""Hydraulic connections (Sections 5.2-5.6): orifices with sonic choking (Eqs 177-179, 187-190),
laminar gaps (Eq 180) and the opening geometry (Eqs 192-198, Figure 109)."""

from gearmodel._exports import lazy_exports

#: public names of the sub-modules, imported on first use (no import cycles)
_EXPORTS = {
    "CHOKE_SHARPNESS": "orifice",
    "choked_orifice_flow": "orifice",
    "discharge_coefficient": "orifice",
    "conductance_flow": "gap",
    "couette_flow": "gap",
    "gap_conductance": "gap",
    "gap_flow": "gap",
    "helical_opening_area": "openings",
    "helical_opening_perimeter": "openings",
    "hydraulic_diameter": "openings",
    "orifice_conductance_laminar": "orifice",
    "orifice_flow": "orifice",
    "radial_tip_gap": "openings",
    "section_phase": "openings",
    "smooth_min": "orifice",
    "sound_speed": "orifice",
    "tip_helix_angle": "openings",
    "tip_leakage_area": "openings",
    "tip_leakage_area_profile": "openings",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
