"""Shipped parameter sets as files (reference designs, groove layouts) and their loaders."""

from typing import TYPE_CHECKING

from gearmodel._exports import lazy_exports

if TYPE_CHECKING:  # the face's names, imported on first use (gearmodel._exports)
    from gearmodel.data.design_files import (
        DESIGN_KEYS,
        FAMILIES,
        DesignFile,
        load_design,
        parameter_set_names,
        read_design,
    )
    from gearmodel.data.families import FAMILY_MODELS, CchgpDesign, CosineDesign
    from gearmodel.data.groove_files import load_groove_layout, read_groove_layout
    from gearmodel.data.validation import (
        check_keys,
        check_values,
        format_validation_error,
        json_ready,
        read_yaml,
    )

__getattr__, __dir__, __all__ = lazy_exports(__name__, __file__)
