"""Fixtures shared by the simulator's tests."""

import numpy as np
import pytest

from gearmodel.chambers.table import cchgp_table


@pytest.fixture(scope="module")
def ref3(design_data):
    """The Ref 3 CCHGP geometry table on 160 steps (Table 4's casing and opening)."""
    d = design_data("ref3")
    return cchgp_table(d["teeth"], np.radians(d["transverse_pressure_angle_deg"]),
                       d["transverse_module_mm"] * 1e-3, d["width_mm"] * 1e-3,
                       np.radians(d["helix_angle_deg"]), n_steps=160,
                       casing_radius=d["casing_radius_mm"] * 1e-3,
                       opening_angle=np.radians(d["casing_opening_start_deg"]), n_jobs=2)
