"""Tooth, gear and pair outlines (gearmodel.profiles.outline).

Reference designs: Gear 1 of Table 18 (z = 14, m = 2.5 mm: h_a = 3.0 mm, h_b = 3.15 mm,
alpha = 20/20 deg, rho = 0.4 mm, ERRATA E16) and the asymmetric z = 12 row of Table 15. The
checks compare the polygons with independent quantities: the root and outer radii of Table 13
(E3), the tip width of Eq 28 (E9) from gearmodel.meshing.contact, the tooth thickness of Eq 67
(gearmodel.profiles.involute) and the dual-flank centre distance of Eq 68
(gearmodel.meshing.contact).
"""

import numpy as np
import pytest
from shapely.geometry import Polygon

from gearmodel.meshing.contact import dual_flank_pitch_radius, tip_width
from gearmodel.profiles.involute import addendum_radius, root_radius, tooth_thickness_angle
from gearmodel.profiles.outline import (
    gear_outline,
    mesh_phase,
    overlap_area,
    pair_outline,
    tooth_outline,
)

DEG = np.pi / 180.0
GEAR1 = dict(teeth=14, x=0.0, ha=3.0 / 2.5, hb=3.15 / 2.5, alpha_d=20 * DEG, alpha_c=20 * DEG,
             rho_d=0.4 / 2.5, rho_c=0.4 / 2.5)
T15_Z12 = dict(teeth=12, x=-0.2117, ha=1.3617, hb=1.5147, alpha_d=26.115 * DEG,
               alpha_c=22.411 * DEG, rho_d=0.0798, rho_c=0.0699)
DESIGNS = {"gear1": GEAR1, "table15_z12": T15_Z12}


def _radii(d):
    return (float(root_radius(d["teeth"], d["x"], d["hb"])),
            float(addendum_radius(d["teeth"], d["x"], d["ha"])))


def _polar(pts):
    return np.hypot(pts[:, 0], pts[:, 1]), np.arctan2(pts[:, 0], pts[:, 1])


@pytest.mark.parametrize("name", DESIGNS)
def test_tooth_radii_within_root_and_outer_circle(name):
    d = DESIGNS[name]
    rr, ra = _radii(d)
    r, psi = _polar(tooth_outline(**d))
    assert r.min() >= rr - 1e-9 and r.max() <= ra + 1e-9
    assert r.min() == pytest.approx(rr, abs=1e-9)        # the root circle is reached
    # from the left half-pitch line to the right one, tooth centred on +y
    half = np.pi / d["teeth"]
    assert psi[0] == pytest.approx(-half, abs=1e-12) and psi[-1] == pytest.approx(half, abs=1e-12)
    assert r[0] == pytest.approx(r[-1], abs=1e-12)       # copies join on the half-pitch line


@pytest.mark.parametrize("name", DESIGNS)
def test_gear_polygon_valid_with_area_between_circles(name):
    d = DESIGNS[name]
    rr, ra = _radii(d)
    pts = gear_outline(**d)
    assert np.allclose(pts[0], pts[-1])
    r, _ = _polar(pts)
    assert r.min() >= rr - 1e-9 and r.max() <= ra + 1e-9
    poly = Polygon(pts)
    assert poly.is_valid
    assert np.pi * rr ** 2 < poly.area < np.pi * ra ** 2


def test_tip_width_equals_eq28_gear1():
    d = GEAR1
    _, ra = _radii(d)
    r, psi = _polar(tooth_outline(**d))
    on_tip = np.abs(r - ra) < 1e-9
    assert on_tip.sum() >= 2
    polygon_tw = ra * (psi[on_tip].max() - psi[on_tip].min())
    tw = float(tip_width(ra, d["teeth"], d["x"], d["alpha_d"], d["alpha_c"]))
    assert tw == pytest.approx(0.9280 / 2.5, abs=5e-4)    # Section 8.3, 0.9280 mm (E9)
    assert polygon_tw == pytest.approx(tw, abs=1e-6)


def test_pointed_tooth_table15_z12():
    """TW of the z = 12 row is slightly negative (-7.6e-5): the flanks cross below r_a."""
    d = T15_Z12
    _, ra = _radii(d)
    tw = float(tip_width(ra, d["teeth"], d["x"], d["alpha_d"], d["alpha_c"]))
    assert -1e-3 < tw < 0.0
    r, psi = _polar(tooth_outline(**d))
    k = int(np.argmax(r))
    assert r[k] < ra and r[k] > ra - 0.01
    assert float(tooth_thickness_angle(r[k], d["teeth"], d["x"], d["alpha_d"], d["alpha_c"])) \
        == pytest.approx(0.0, abs=1e-12)
    assert Polygon(gear_outline(**d)).is_valid


@pytest.mark.parametrize("name", DESIGNS)
def test_tooth_thickness_follows_eq67(name):
    """Angular thickness of the polygon on circles between r_uc and r_a against Eq 67."""
    d = DESIGNS[name]
    rr, ra = _radii(d)
    r, psi = _polar(tooth_outline(**d, n_involute=400))
    top = int(np.argmax(r))
    for radius in np.linspace(ra - 0.6, ra - 0.01, 5):
        # coast side: increasing radius before the top; drive side: decreasing after it
        pc = np.interp(radius, r[:top + 1][r[:top + 1] > ra - 0.8], psi[:top + 1][r[:top + 1] > ra - 0.8])
        rd, pd = r[top:][::-1], psi[top:][::-1]
        sel = rd > ra - 0.8
        pdv = np.interp(radius, rd[sel], pd[sel])
        expected = float(tooth_thickness_angle(radius, d["teeth"], d["x"], d["alpha_d"], d["alpha_c"]))
        assert pdv - pc == pytest.approx(expected, abs=2e-6)


@pytest.mark.parametrize("name", DESIGNS)
def test_pair_meshes_at_dual_flank_distance(name):
    d = DESIGNS[name]
    rr, _ = _radii(d)
    z = d["teeth"]
    rw, exists, _ = dual_flank_pitch_radius(z, d["x"], d["alpha_d"], d["alpha_c"])
    assert bool(exists)
    a = 2.0 * float(rw)
    g1, g2 = pair_outline(**d, center_distance=a)
    tooth_area = (Polygon(g1).area - np.pi * rr ** 2) / z
    assert tooth_area > 0
    assert overlap_area(g1, g2) < 1e-6 * tooth_area
    # gear 2 sits at (a, 0) and is an identical gear
    assert np.allclose(Polygon(g2).centroid.coords[0], [a, 0.0], atol=1e-9)
    assert Polygon(g2).area == pytest.approx(Polygon(g1).area, rel=1e-12)
    # closer than the dual-flank distance the teeth cannot avoid each other
    phase, overlap = mesh_phase(**d, center_distance=0.99 * a)
    assert overlap > 0.0
    g1c, g2c = pair_outline(**d, center_distance=0.99 * a, phase=phase)
    assert overlap_area(g1c, g2c) > 0.0


def test_pair_phase_at_larger_distance_is_free_and_central():
    """With backlash the free interval has a width; its middle is overlap free."""
    d = T15_Z12
    rw = float(dual_flank_pitch_radius(12, d["x"], d["alpha_d"], d["alpha_c"])[0])
    g1, g2 = pair_outline(**d, center_distance=2.0 * rw * 1.01)
    assert overlap_area(g1, g2) == 0.0


def test_swapping_flanks_mirrors_the_tooth():
    """Drive and coast exchanged: the mirror image (covers the coast-fillet overflow case,
    where the coast fillet reaches the root circle beyond the half pitch)."""
    d = T15_Z12
    swapped = dict(d, alpha_d=d["alpha_c"], alpha_c=d["alpha_d"], rho_d=d["rho_c"], rho_c=d["rho_d"])
    a = tooth_outline(**d)
    b = tooth_outline(**swapped)
    mirrored = (b * [-1.0, 1.0])[::-1]
    assert a.shape == mirrored.shape
    assert np.allclose(a, mirrored, atol=1e-12)
    assert Polygon(gear_outline(**swapped)).is_valid
