"""Displacement-chamber geometric model (Chapter 3): placement of the gears, the revolution
driver, opening lengths, port areas, helical and CCHGP chambers, and the SI geometry table that
feeds the simulator."""

from typing import TYPE_CHECKING

from gearmodel._exports import lazy_exports

if TYPE_CHECKING:  # the face's names, imported on first use (gearmodel._exports)
    from gearmodel.chambers.cchgp import (
        CchgpOpenings,
        HelicalVolumes,
        TransverseChambers,
        helical_volumes,
        helix_rotation_for_contact_ratio,
        kinematic_flow,
        opening_lengths,
        pair_geometry,
        sealing_phases,
        sealing_positions,
        transverse_chambers,
        upper_fraction,
    )
    from gearmodel.chambers.helical import axial_average, helical_result
    from gearmodel.chambers.placement import (
        ChamberGeometry,
        default_casing_radius,
        working_profile_indices,
    )
    from gearmodel.chambers.results import ChamberResult
    from gearmodel.chambers.revolution import chamber_areas
    from gearmodel.chambers.helical import helical_hydraulic_diameters
    from gearmodel.chambers.table import (
        GeometryTable,
        cchgp_table,
        cchgp_table_from_chambers,
        default_steps,
        involute_table,
        involute_table_from_chambers,
        relabel_rates,
        simulation_steps,
        tip_sealing,
        tooth_dimensions,
    )

__getattr__, __dir__, __all__ = lazy_exports(__name__, __file__)
