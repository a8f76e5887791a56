"""``gearopt.services.profile``: outlines in mm between the root and tip circles, the z-fold
symmetry of a gear, the pitch span of one tooth, the cosine and CCHGP outlines, refusals.

Independent references: Table 19 (Gear 2: r_a = 20.50 mm, r_r = 14.20 mm, ERRATA E3); the cosine
root N/2 - beta and the trimmed tip 6.19604 of cosine-z10 (beyond Eq 49, see its design file);
Ref 3's untruncated tip R + r = 18.774 mm with R = m_t N/2 = 16 mm (ERRATA E19).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from shapely import affinity
from shapely.geometry import Polygon

from gearmodel.data.design_files import load_design, read_design
from gearopt.errors import InputError
from gearopt.services.profile import family_outline_mm, outline_mm

R_A, R_R = 20.50, 14.20          # Gear 2, Table 19 [mm]


@pytest.fixture(scope="module")
def gear2():
    return load_design("gear2")


@pytest.mark.parametrize("generator", ["analytic", "cutting"])
def test_gear_outline_lies_between_root_and_tip(gear2, generator):
    pts, closed = outline_mm(gear2, generator, steps=60, part="gear")
    assert closed and np.array_equal(pts[0], pts[-1])
    r = np.hypot(pts[:, 0], pts[:, 1])
    assert np.all(r >= R_R - 1e-9) and np.all(r <= R_A + 1e-9)
    assert r.max() == pytest.approx(R_A, abs=1e-9)
    assert r.min() == pytest.approx(R_R, abs=1e-4)
    poly = Polygon(pts)
    assert poly.is_valid
    assert math.pi * R_R ** 2 < poly.area < math.pi * R_A ** 2
    # a gear of 14 teeth is unchanged by a turn of one pitch
    turned = affinity.rotate(poly, 360 / 14, origin=(0, 0))
    assert turned.symmetric_difference(poly).area < 1e-4 * poly.area


@pytest.mark.parametrize("generator", ["analytic", "cutting"])
def test_tooth_outline_spans_one_pitch(gear2, generator):
    pts, closed = outline_mm(gear2, generator, steps=60, part="tooth")
    assert not closed
    r = np.hypot(pts[:, 0], pts[:, 1])
    assert np.all(r >= R_R - 1e-9) and np.all(r <= R_A + 1e-9)
    a0, a1 = math.atan2(pts[0, 1], pts[0, 0]), math.atan2(pts[-1, 1], pts[-1, 0])
    assert a0 - a1 == pytest.approx(2 * math.pi / 14, abs=1e-9)
    assert pts[0, 0] == pytest.approx(-pts[-1, 0], abs=1e-6)      # symmetric about +y


def test_outline_scales_with_the_module(gear2):
    a, _ = outline_mm(gear2)
    b, _ = outline_mm(replace(gear2, module=2 * gear2.module))
    assert np.allclose(b, 2 * a, rtol=1e-14, atol=0)


def test_cosine_and_cchgp_outlines():
    d, where = read_design("cosine-z10")
    pts, closed = family_outline_mm(d, where)
    r = np.hypot(pts[:, 0], pts[:, 1])
    assert closed and np.allclose(pts[0], pts[-1])
    assert r.min() == pytest.approx(10 / 2 - 1.2, abs=1e-9)
    assert r.max() == pytest.approx(6.19604, abs=5e-6)
    d, where = read_design("ref3")
    pts, closed = family_outline_mm(d, where)
    r = np.hypot(pts[:, 0], pts[:, 1])
    assert closed and np.allclose(pts[0], pts[-1])
    assert r.max() == pytest.approx(18.774, abs=5e-4)
    assert r.min() + r.max() == pytest.approx(2 * 16.0, abs=1e-6)    # R - r and R + r


def test_refusals(gear2):
    with pytest.raises(InputError, match="no 'module_mm'"):
        outline_mm(replace(gear2, module=None))
    with pytest.raises(InputError, match="unknown generator 'hob'.*analytic, cutting"):
        outline_mm(gear2, generator="hob")
    with pytest.raises(InputError, match="unknown part 'rack'.*gear, tooth"):
        outline_mm(gear2, part="rack")
    with pytest.raises(InputError, match=r"--steps 9 is too small \(allowed: >= 10\)"):
        outline_mm(gear2, generator="cutting", steps=9)
    d, where = read_design("cosine-z10")
    with pytest.raises(InputError, match="no 'module_mm'"):
        family_outline_mm({k: v for k, v in d.items() if k != "module_mm"}, where)
