"""Numerical gear generator (gearmodel.profiles.cutting, Sections 2.3-2.4) against the analytic model.

Acceptance: Gear 1 of Table 18 (z = 14, m = 2.5 mm, x = 0, h_a = 3.0 mm,
h_b = 3.15 mm, alpha = 20/20 deg, rho = 0.4 mm, ERRATA E16) cut with 400 steps matches the
analytic involute + fillet profile within 1 um (0.0004 module units at m = 2.5 mm) on the
working flank, and its r_uc is within 2 um (0.0008) of gearmodel.profiles.undercut.undercut_radius.

Discretisation tolerances (module units):
* step: a cutter edge leaves scallops of height ~ R dphi^2 / 8 on a generated curve of
  curvature radius R. Gear 1: phi_max = pi/14 + arccos(r_r/r_a) = 1.020 rad, so
  dphi = 2 phi_max / 399 = 5.11e-3 rad, and on the involute (R <= sqrt(r_a^2 - r_b^2) = 4.89)
  the scallops are <= 1.6e-5 (0.04 um). On the fillet the cutter tip arc slides over the
  gear; its scallops (measured 2e-4 at 400 steps, 0.5 um) set the r_uc error: the corner
  where the last flank position meets the cut fillet lies below the exact crossing by
  (fillet scallop) / (slope of the deviation), measured 4.8e-4 (1.2 um).
* cutter arc: the tip arc of radius rho drawn with n_arc = 64 points is short of the arc by
  rho ((pi/2 - alpha)/63)^2 / 8 = 7.5e-6 (0.02 um) for Gear 1.
* a sharp cutter corner (rho = 0) traces the trochoid point by point: the cusps between two
  positions grow linearly with dphi (2.9e-3 at 400 steps, halving when the steps double).
* blank circle: 4096 sides, within r_a (pi/4096)^2 / 2 = 2.4e-6 of r_a.

Every check compares with an independent number: the involute of Eq 2 (gearmodel.profiles.involute),
the analytic outline (gearmodel.profiles.outline), r_uc of Eq 18 (gearmodel.profiles.undercut), the tooth
thickness of Eq 67 (gearmodel.profiles.involute), the radii of Table 13 (E3) and the printed helix
rotation of Ref 2 helical (28.976 deg over 30 mm, Table 3 / E18).
"""


import numpy as np
import pytest
from shapely.geometry import Polygon

from gearmodel.data.design_files import load_design
from gearmodel.profiles.cutting import (
    cut_gear,
    cut_involute_gear,
    flank_points,
    helical_sections,
    involute_deviation,
    profile_deviation,
    thickness_angle,
    undercut_radius_from_cut,
)
from gearmodel.profiles.involute import (
    addendum_radius,
    base_radius,
    root_radius,
    tooth_thickness_angle,
)
from gearmodel.profiles.outline import gear_outline, tooth_outline
from gearmodel.profiles.undercut import undercut_radius

DEG = np.pi / 180.0
M1 = 2.5                                     # Gear 1 module [mm]
UM = 1e-3 / M1                               # 1 um in module units at m = 2.5 mm
GEAR1 = dict(teeth=14, x=0.0, ha=3.0 / M1, hb=3.15 / M1, alpha_d=20 * DEG, alpha_c=20 * DEG,
             rho_d=0.4 / M1, rho_c=0.4 / M1)
T15_Z12 = dict(teeth=12, x=-0.2117, ha=1.3617, hb=1.5147, alpha_d=26.115 * DEG,
               alpha_c=22.411 * DEG, rho_d=0.0798, rho_c=0.0699)
STEPS = 400


def _cut(d, steps=STEPS):
    return cut_involute_gear(d["teeth"], d["x"], d["ha"], d["hb"], d["alpha_d"], d["alpha_c"],
                             d["rho_d"], d["rho_c"], steps=steps)


@pytest.fixture(scope="module")
def gear1_cut():
    # (tests never assert wall-clock times; the cutting time, ~0.1 s, is a benchmark figure)
    return _cut(GEAR1)


@pytest.fixture(scope="module")
def z12_cut():
    return _cut(T15_Z12)


def _ra(d):
    return float(addendum_radius(d["teeth"], d["x"], d["ha"]))


def _r_uc(d, side):
    a, rho = (d["alpha_d"], d["rho_d"]) if side == "drive" else (d["alpha_c"], d["rho_c"])
    r, _, _ = undercut_radius(d["teeth"], d["x"], d["hb"], a, rho, _ra(d))
    return float(r[0]), a


@pytest.mark.parametrize("side", ["drive", "coast"])
def test_gear1_working_flank_within_1um_of_involute(gear1_cut, side):
    d = GEAR1
    r_uc, alpha = _r_uc(d, side)
    pts = flank_points(gear1_cut, side)
    r = np.hypot(pts[:, 0], pts[:, 1])
    work = pts[r >= r_uc]
    assert len(work) > 50                                # the flank is resolved
    # exact normal distance to the involute of Eq 2 (parallel involutes)
    dev = involute_deviation(work, d["teeth"], d["x"], alpha)
    assert np.abs(dev).max() < 1.0 * UM
    # ... and it is the scallop of the step, R dphi^2 / 8 with R <= sqrt(r_a^2 - r_b^2)
    rb = float(base_radius(d["teeth"], alpha))
    scallop = np.sqrt(_ra(d) ** 2 - rb ** 2) * gear1_cut.step ** 2 / 8.0
    assert np.abs(dev).max() <= 1.05 * scallop
    assert dev.min() > -1e-9                             # cusps stand out, never cut in
    # distance to the analytic outline (dense polyline) of gearmodel.profiles.outline
    ref = tooth_outline(**d, n_involute=2000, n_fillet=2000)
    if side == "coast":
        ref = ref * np.array([-1.0, 1.0])
    assert np.abs(profile_deviation(work, ref)).max() < 1.0 * UM


@pytest.mark.parametrize("side", ["drive", "coast"])
def test_gear1_undercut_radius_within_2um(gear1_cut, side):
    r_uc, alpha = _r_uc(GEAR1, side)
    r_cut = undercut_radius_from_cut(gear1_cut, alpha, side)
    assert abs(r_cut - r_uc) < 2.0 * UM                 # measured 1.2 um (fillet scallop)
    # Gear 1 is undercut (Eq 17 crossing above the base circle)
    assert r_uc > float(base_radius(14, alpha))


def test_gear1_whole_tooth_and_gear_polygon(gear1_cut):
    d = GEAR1
    ref = tooth_outline(**d, n_involute=2000, n_fillet=2000)
    dev = profile_deviation(gear1_cut.tooth, ref)
    # fillet and root too: 0.47 um, of which 0.42 um is the analytic outline's own root arc
    # (outline._arc draws it with 0.02 rad chords: sag up to r_r 0.02^2 / 8 = 2.9e-4)
    assert np.abs(dev).max() < 1.0 * UM
    gear = gear1_cut.gear
    assert gear.is_valid
    r = np.hypot(*np.asarray(gear.exterior.coords).T)
    # Table 18: r_a = 20.5 mm, root r_r = z/2 + x - h_b = 14.35 mm (E3)
    # (the root circle is cut by the tip land: scallops up to r_r dphi^2 / 8 = 0.05 um)
    assert r.max() * M1 == pytest.approx(20.5, abs=1e-9)
    root_scallop = 14.35 * gear1_cut.step ** 2 / 8.0
    assert 0.0 <= r.min() * M1 - 14.35 <= root_scallop
    analytic = Polygon(gear_outline(**d, n_involute=400, n_fillet=400))
    # scallops leave material: + (28 flanks x ~3 long x ~2e-5 on average) ~ 1.5e-5 relative
    assert 0.0 < gear.area - analytic.area < 3e-5 * analytic.area
    assert gear.symmetric_difference(analytic).area < 1e-4 * analytic.area


def test_table15_z12_tooth_thickness_matches_eq67(z12_cut):
    d = T15_Z12
    assert z12_cut.gear.is_valid
    r_uc = max(_r_uc(d, "drive")[0], _r_uc(d, "coast")[0])
    radii = np.linspace(r_uc + 0.02, _ra(d) - 0.005, 7)
    cut = thickness_angle(z12_cut, radii)
    exact = tooth_thickness_angle(radii, d["teeth"], d["x"], d["alpha_d"], d["alpha_c"])
    assert np.all(exact > 0.0)
    # arc length of the thickness within 1e-4 module units (scallops ~2e-5 each flank)
    assert np.abs((cut - exact) * radii).max() < 1e-4


@pytest.mark.parametrize("side", ["drive", "coast"])
def test_table15_z12_flanks_and_undercut(z12_cut, side):
    d = T15_Z12
    r_uc, alpha = _r_uc(d, side)
    pts = flank_points(z12_cut, side)
    r = np.hypot(pts[:, 0], pts[:, 1])
    dev = involute_deviation(pts[r >= r_uc], d["teeth"], d["x"], alpha)
    assert np.abs(dev).max() < 1e-4
    # the drive fillet crosses the half-pitch line (outline.py docstring); r_uc still agrees
    assert abs(undercut_radius_from_cut(z12_cut, alpha, side) - r_uc) < 1.5e-3
    # root circle r_r = z/2 + x - h_b (E3), within the tip-land scallop r_r dphi^2 / 8
    rr = float(root_radius(d["teeth"], d["x"], d["hb"]))
    r_tooth = np.hypot(*z12_cut.tooth.T)
    assert 0.0 <= r_tooth.min() - rr <= rr * z12_cut.step ** 2 / 8.0
    assert r.min() >= rr


def _straight_rack(ha, hb, alpha, top_margin=0.5):
    """Closed straight-sided cutter body (one rack tooth), the space of tooth 0 at v = 0."""
    t = np.tan(alpha)
    top = ha + top_margin
    body = np.array([[np.pi / 4 - top * t, top], [np.pi / 4 + hb * t, -hb],
                     [3 * np.pi / 4 - hb * t, -hb], [3 * np.pi / 4 + top * t, top]])
    return np.vstack([body, body[:1]])


@pytest.mark.parametrize("x", [0.0, 0.3])
def test_user_straight_rack_equals_rho0_analytic_gear(x):
    z, ha, hb, a = 14, 1.0, 1.25, 20 * DEG
    ra = z / 2 + x + ha
    ref = tooth_outline(z, x, ha, hb, a, a, 0.0, 0.0, n_involute=1000, n_fillet=1000)
    devs = []
    for steps in (STEPS, 2 * STEPS):
        cut = cut_gear(_straight_rack(ha, hb, a), z, x, steps, ra)
        devs.append(profile_deviation(cut.tooth, ref))
    # working involute: the same 1 um as Gear 1
    r_uc = float(undercut_radius(z, x, hb, a, 0.0, ra)[0][0])
    pts = flank_points(cut, "drive")
    work = pts[np.hypot(pts[:, 0], pts[:, 1]) >= r_uc]
    assert np.abs(involute_deviation(work, z, x, a)).max() < 0.0004
    # the sharp corner traces the trochoid point by point: cusps linear in dphi
    m400, m800 = np.abs(devs[0]).max(), np.abs(devs[1]).max()
    assert m400 < 4e-3
    assert m800 / m400 == pytest.approx(0.5, abs=0.1)
    assert devs[1].min() > -1e-5                        # never cut deeper than the analytic
    analytic = Polygon(gear_outline(z, x, ha, hb, a, a, 0.0, 0.0, n_involute=400, n_fillet=400))
    assert cut.gear.symmetric_difference(analytic).area < 2e-4 * analytic.area


def test_open_rack_edge_and_closed_body_cut_the_same_gear():
    # cutter_outline (open edge, rho -> 0 limit) vs the hand-made closed body
    from gearmodel.profiles.rack import cutter_outline

    z, x, ha, hb, a = 14, 0.0, 1.0, 1.25, 20 * DEG
    edge = cutter_outline(hb, ha, a, a, 0.0, 0.0, n_arc=2)
    c1 = cut_gear(edge, z, x, 200, z / 2 + x + ha)
    c2 = cut_gear(_straight_rack(ha, hb, a), z, x, 200, z / 2 + x + ha)
    assert c1.gear.symmetric_difference(c2.gear).area < 1e-9


def test_bad_arguments():
    with pytest.raises(ValueError):
        cut_gear(_straight_rack(1.0, 1.25, 0.3), 14, 0.0, 1, 8.0)
    with pytest.raises(ValueError):
        cut_gear(np.zeros((2, 2)), 14, 0.0, 100, 8.0)


def test_helical_sections_rotate_by_eq60_ref2():
    pair = load_design("ref2-helical")
    m_mm, width_mm = pair.module * 1e3, pair.width * 1e3
    assert (m_mm, width_mm) == pytest.approx((2.89, 30.0))
    outline = gear_outline(pair.teeth, pair.profile_shift, pair.addendum, pair.dedendum,
                           pair.alpha_d, pair.alpha_c, pair.rho_d, pair.rho_c) * m_mm
    s, rot, sections = helical_sections(outline, width_mm, pair.helix_angle, pair.teeth, m_mm, 7)
    assert s[0] == 0.0 and s[-1] == pytest.approx(30.0)
    # Ref 2 helical: helix rotation 28.976 deg over the 30 mm face (Table 3, E18)
    assert np.degrees(rot[-1]) == pytest.approx(28.976, abs=1e-3)
    # measured on the outlines: every point of section k turned by the same angle
    a0 = np.arctan2(outline[:, 1], outline[:, 0])
    for k in range(7):
        ak = np.arctan2(sections[k][:, 1], sections[k][:, 0])
        turn = np.angle(np.exp(1j * (ak - a0)))
        assert np.ptp(turn) < 1e-12
        assert np.degrees(turn.mean()) == pytest.approx(28.976 * k / 6, abs=1e-3)
        assert np.allclose(np.hypot(*sections[k].T), np.hypot(*outline.T))
    # with the transverse profile of the numerical generator too (0.2 of a pitch apart)
    cut = cut_involute_gear(pair.teeth, pair.profile_shift, pair.addendum, pair.dedendum,
                            pair.alpha_d, pair.alpha_c, pair.rho_d, pair.rho_c, steps=100)
    tooth = cut.tooth * m_mm
    _, rot2, sec2 = helical_sections(tooth, width_mm, pair.helix_angle, pair.teeth, m_mm, 2)
    top = sec2[1] @ np.array([[np.cos(rot2[1]), -np.sin(rot2[1])],
                              [np.sin(rot2[1]), np.cos(rot2[1])]])     # rotate back
    assert np.allclose(top, tooth, atol=1e-12)


@pytest.mark.parametrize("name", ["gear1", "gear2", "ref1", "ref2-spur"])
def test_shipped_designs_flank_1um_and_r_uc_2um(name):
    """The acceptance check for every shipped design, in um of its own module."""
    p = load_design(name)
    um = 1e-6 / p.module
    cut = cut_involute_gear(p.teeth, p.profile_shift, p.addendum, p.dedendum, p.alpha_d,
                            p.alpha_c, p.rho_d, p.rho_c, steps=STEPS)
    ra = p.teeth / 2 + p.profile_shift + p.addendum
    for side, a, rho in (("drive", p.alpha_d, p.rho_d), ("coast", p.alpha_c, p.rho_c)):
        r_uc = float(undercut_radius(p.teeth, p.profile_shift, p.dedendum, a, rho, ra)[0][0])
        pts = flank_points(cut, side)
        work = pts[np.hypot(pts[:, 0], pts[:, 1]) >= r_uc]
        assert np.abs(involute_deviation(work, p.teeth, p.profile_shift, a)).max() < 1.0 * um
        assert abs(undercut_radius_from_cut(cut, a, side) - r_uc) < 2.0 * um
