"""Displacement-chamber geometric model (Chapter 3): placement of the gears, the revolution
driver, opening lengths, port areas, helical and CCHGP chambers, and the SI geometry table that
feeds the simulator."""

from gearmodel._exports import lazy_exports

#: public names of the sub-modules, imported on first use (no import cycles)
_EXPORTS = {
    "CchgpOpenings": "cchgp",
    "ChamberGeometry": "placement",
    "ChamberResult": "results",
    "DUAL_FLANK_EPS": "placement",
    "GeometryTable": "table",
    "HelicalVolumes": "cchgp",
    "TransverseChambers": "cchgp",
    "axial_average": "helical",
    "cchgp_table": "table",
    "cchgp_table_from_chambers": "table",
    "chamber_areas": "revolution",
    "default_casing_radius": "placement",
    "default_steps": "table",
    "simulation_steps": "table",
    "helical_hydraulic_diameters": "table",
    "helical_result": "helical",
    "helical_volumes": "cchgp",
    "helix_rotation_for_contact_ratio": "cchgp",
    "involute_table": "table",
    "involute_table_from_chambers": "table",
    "kinematic_flow": "cchgp",
    "opening_lengths": "cchgp",
    "pair_geometry": "cchgp",
    "relabel_rates": "table",
    "sealing_phases": "cchgp",
    "sealing_positions": "cchgp",
    "tip_sealing": "table",
    "tooth_dimensions": "table",
    "transverse_chambers": "cchgp",
    "upper_fraction": "cchgp",
    "working_profile_indices": "placement",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
