"""Relief grooves on the lateral bushings: groove shapes, the Section 4.4 placement, the Eq 191
lateral openings, the shipped layouts and the Section 8.3 groove design space."""

from typing import TYPE_CHECKING

from gearmodel._exports import lazy_exports

if TYPE_CHECKING:  # the face's names, imported on first use (gearmodel._exports)
    from gearmodel.grooves.layouts import (
        get_groove_layout,
        groove_layout_names,
        layout_from_file,
        layout_from_mapping,
    )
    from gearmodel.grooves.openings import (
        LateralOpenings,
        backflow_openings,
        lateral_openings,
        overlap_areas,
    )
    from gearmodel.grooves.placement import (
        GroovePlacement,
        helical_section44_layout,
        section44_layout,
        section44_placement,
    )
    from gearmodel.grooves.shapes import (
        GrooveLayout,
        annular_sector,
        backflow_sectors,
        figure212_groove,
        figure212_layout,
        polygon_groove,
        rectangular_groove,
    )
    from gearmodel.grooves.space import (
        GrooveSpace,
        delivery_notch,
        short_circuit_area,
        symmetry_indices,
    )

__getattr__, __dir__, __all__ = lazy_exports(__name__, __file__)
