"""Regression fixture of the chamber model: the Ref 2 spur geometry table at 110 steps.

Written by the code before the split into one sub-package per pipeline stage
(``tests/gearmodel/fixtures``);
regenerate deliberately with ``GEAROPT_UPDATE_GOLDEN=1`` and say why in the commit.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from gearmodel.chambers.table import involute_table
from gearmodel.data.design_files import load_design

FIXTURE = Path(__file__).resolve().parents[1] / "fixtures" / "table-ref2-spur-110.npz"
#: the volumes and openings come from shapely (GEOS) overlays of polygons snapped to no grid;
#: GEOS releases move overlay vertices by ~1e-12 of the gear size, so 1e-9 of each array's
#: largest value leaves three orders of margin and still catches any change of the model
RTOL = 1e-9


def _arrays(t):
    out = {"phi": t.phi, "var_in": t.var_in, "var_out": t.var_out,
           "kinematic_flow": t.kinematic_flow, "displacement": np.array(t.displacement)}
    out.update({f"volume_{k}": v for k, v in t.volumes.items()})
    out.update({f"opening_{k}": v for k, v in t.openings.items()})
    return out


def test_ref2_spur_geometry_table_is_unchanged():
    got = _arrays(involute_table(load_design("ref2-spur"), n_steps=110))
    if os.environ.get("GEAROPT_UPDATE_GOLDEN"):
        np.savez_compressed(FIXTURE, **got)
    ref = np.load(FIXTURE)
    assert sorted(ref.files) == sorted(got)
    for key in ref.files:
        scale = max(float(np.max(np.abs(ref[key]))), 1e-300)
        np.testing.assert_allclose(got[key], ref[key], rtol=0, atol=RTOL * scale, err_msg=key)
