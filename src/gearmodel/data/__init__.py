"""Shipped parameter sets as files (reference designs, groove layouts) and their loaders."""

from gearmodel._exports import lazy_exports

#: public names of the sub-modules, imported on first use (no import cycles)
_EXPORTS = {
    "CchgpDesign": "families",
    "CosineDesign": "families",
    "DESIGN_KEYS": "design_files",
    "DesignFile": "design_files",
    "FAMILIES": "design_files",
    "FAMILY_MODELS": "families",
    "check_keys": "validation",
    "format_validation_error": "validation",
    "json_ready": "validation",
    "load_design": "design_files",
    "parameter_set_names": "design_files",
    "read_design": "design_files",
    "read_yaml": "validation",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
