"""Relief grooves on the lateral bushings: groove shapes, the Section 4.4 placement, the Eq 191
lateral openings, the shipped layouts and the Section 8.3 groove design space."""

from gearmodel._exports import lazy_exports

#: public names of the sub-modules, imported on first use (no import cycles)
_EXPORTS = {
    "GrooveLayout": "shapes",
    "GrooveSpace": "space",
    "GroovePlacement": "placement",
    "LateralOpenings": "openings",
    "annular_sector": "shapes",
    "backflow_sectors": "shapes",
    "backflow_openings": "openings",
    "delivery_notch": "space",
    "figure212_groove": "shapes",
    "figure212_layout": "shapes",
    "get_groove_layout": "layouts",
    "groove_layout_names": "layouts",
    "helical_section44_layout": "placement",
    "lateral_openings": "openings",
    "layout_from_file": "layouts",
    "layout_from_mapping": "layouts",
    "overlap_areas": "openings",
    "polygon_groove": "shapes",
    "rectangular_groove": "shapes",
    "section44_layout": "placement",
    "section44_placement": "placement",
    "short_circuit_area": "space",
    "symmetry_indices": "space",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
