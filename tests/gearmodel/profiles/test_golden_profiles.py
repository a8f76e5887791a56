"""Regression fixtures of the profile generators (FreeCAD-style golden files).

The fixtures in ``tests/gearmodel/fixtures`` were written by the code before the split into one
sub-package per pipeline stage; a change of any profile shows here first. Regenerate them
deliberately with
``GEAROPT_UPDATE_GOLDEN=1 python -m pytest tests/gearmodel/profiles/test_golden_profiles.py``
and say why in the commit.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from gearmodel.data.design_files import load_design
from gearmodel.profiles import cchgp, cosine
from gearmodel.profiles.outline import tooth_outline

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures"
#: closed forms evaluated to machine precision (bisection to the last bit): the points move
#: by round-off of libm's transcendental functions only, ~1e-15 relative on radii ~10
TOL = 1e-11


def _check(name, pts):
    path = FIXTURES / name
    if os.environ.get("GEAROPT_UPDATE_GOLDEN"):
        np.savetxt(path, pts, fmt="%.15g", delimiter=",", header="x,y (module units)")
    ref = np.loadtxt(path, delimiter=",")
    assert pts.shape == ref.shape
    np.testing.assert_allclose(pts, ref, rtol=0, atol=TOL)


@pytest.mark.parametrize("name", ["gear1", "gear2", "ref1", "ref2-spur"])
def test_involute_tooth_outline(name):
    p = load_design(name)
    _check(f"tooth-{name}.csv", tooth_outline(p.teeth, p.profile_shift, p.addendum, p.dedendum,
                                              p.alpha_d, p.alpha_c, p.rho_d, p.rho_c))


def test_cosine_gear_outline():
    _check("gear-cosine-z10.csv", cosine.gear_points(10, 1.3, n_per_tooth=40))


def test_cchgp_gear_outline():
    _check("gear-cchgp-ref3.csv",
           cchgp.gear_outline(4.0, 8, np.radians(28.0), n_arc=21, n_involute=41))
