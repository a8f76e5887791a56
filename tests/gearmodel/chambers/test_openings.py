"""Fluid-dynamic openings of the chamber model (Figure 57, Tables 5 and 7) and the geometry
table, against independent numbers: the shortest-line segment lengths, the addendum-arc
length, the face partition of the CCHGP sealing surfaces, the zero VL area at the pitch
centre distance (Section 5.5), the involute tooth thickness and Bonacini's displacement."""


import numpy as np
import pytest

from gearmodel.chambers import cchgp as cc
from gearmodel.chambers.helical import axial_average, helical_result
from gearmodel.chambers.revolution import chamber_areas
from gearmodel.chambers.table import (
    GeometryTable,
    involute_table_from_chambers,
    tip_sealing,
    tooth_dimensions,
)
from gearmodel.data.design_files import load_design
from gearmodel.profiles.involute import tooth_thickness_angle

RC_REF2 = 19.36 / 2.89          # Ref 2 casing radius [module units]


@pytest.fixture(scope="module", params=[None, 32.01 / 2.89], ids=["dual-31.79", "single-32.01"])
def ref2(request):
    p = load_design("ref2-spur")
    return p, chamber_areas(p, n_steps=220, casing_radius=RC_REF2, center_distance=request.param)


def test_fg_and_cl_are_the_shared_segments(ref2):
    """Where both DCs of a pair are deformed they share the whole mid segment (FG, the
    backlash) and DC1_k / DC2_(k-1) the whole top segment (CL): the boundary classification
    must give the shapely shortest-line lengths (round-off only)."""
    _, r = ref2
    both = r.deformed1 & r.deformed2
    assert both.sum() > 20
    np.testing.assert_allclose(r.fg[both], r.mid[both], atol=1e-12)
    cl_pair = r.deformed1 & np.roll(r.deformed2, 1, axis=1)
    np.testing.assert_allclose(r.cl[cl_pair], r.top[cl_pair], atol=1e-12)


def test_port_openings_of_undeformed_spaces(ref2):
    """Away from the mesh an undeformed space is open over its addendum arc inside the port
    sector: the largest opening is the arc between the tip corners, r_a (2 pi/N - tip land)
    (edge split 0.01 module units), and a space on the sealed arc is closed."""
    _, r = ref2
    g = r.geometry
    half, _ = tooth_dimensions(g.ring, g.teeth, 0.5 * g.center_distance)
    arc = g.outer_radius * (2.0 * np.pi / g.teeth - 2.0 * half)
    for x in (r.hv1, r.lv1, r.hv2, r.lv2):
        assert x.max() == pytest.approx(arc, abs=0.02)
        assert x.min() == 0.0
    # a space centred on the far side (psi = pi) faces the casing: no port opening
    psi = r.phi[:, None] + 2.0 * np.pi * np.arange(g.teeth) / g.teeth
    far = np.abs(((psi + np.pi) % (2.0 * np.pi)) - np.pi) > np.pi - 0.5
    assert np.all(r.hv1[far] + r.lv1[far] == 0.0)
    # the outlet side is psi < 0 for gear 1 (spaces travel through the mesh to the inlet)
    side = ((psi + np.pi) % (2.0 * np.pi)) - np.pi
    assert np.all(r.hv1[side > 0.3] == 0.0) and np.all(r.lv1[side < -0.3] == 0.0)


def test_openings_are_periodic_per_pitch(ref2):
    """With N | n the openings of pair k + 1 are those of pair k one pitch earlier."""
    _, r = ref2
    z = r.geometry.teeth
    s = len(r.phi) // z
    for x in (r.hv1, r.lv2, r.fg, r.cl):
        np.testing.assert_allclose(np.roll(x[:, 1], s), x[:, 0], atol=1e-12)


def test_helical_openings_are_face_means():
    """Table 5 for a helical pair: the face mean of a constant opening is that constant, and the
    integral over one revolution is unchanged by the axial averaging (Eq 72)."""
    p = load_design("ref2-spur")
    r = chamber_areas(p, n_steps=220, casing_radius=RC_REF2)
    h = helical_result(r, 0.5)
    for a, b in ((r.hv1, h.hv1), (r.fg, h.fg), (r.cl, h.cl)):
        np.testing.assert_allclose(a.mean(axis=0), b.mean(axis=0), rtol=1e-12, atol=1e-14)
    const = np.full_like(r.phi, 0.7)
    np.testing.assert_allclose(axial_average(const, r.phi, 0.5), 0.7, rtol=1e-12)


@pytest.fixture(scope="module")
def ref3(design_data):
    data = design_data("ref3")
    z, m = data["teeth"], data["transverse_module_mm"]
    alpha = np.radians(data["transverse_pressure_angle_deg"])
    tc = cc.transverse_chambers(z, alpha, n_steps=480, casing_radius=data["casing_radius_mm"] / m)
    return data, tc


def test_cchgp_openings_partition_the_face(ref3):
    """Table 7: the upper and lower parts of HV/LV, and FG1 + FG2 + FG3, CL1 + CL2 + CL3, add
    up to the face mean of the 2-D length (the sealing surfaces split the face, they do not
    add or remove any of it); the parts are non-negative."""
    _, tc = ref3
    th = cc.helix_rotation_for_contact_ratio(1.0, tc.teeth)
    o = cc.opening_lengths(tc, th)
    r = tc.result
    for parts, name in (((o.hv1, o.hv3), "hv1"), ((o.lv1, o.lv3), "lv1"),
                        ((o.hv2, o.hv4), "hv2"), ((o.lv2, o.lv4), "lv2"),
                        ((o.fg1, o.fg2, o.fg3), "fg"), ((o.cl1, o.cl2, o.cl3), "cl")):
        total = axial_average(getattr(r, name), r.phi, th)
        np.testing.assert_allclose(sum(parts), total, atol=1e-12)
        assert min(x.min() for x in parts) >= -1e-15


def test_cchgp_vl_is_zero_at_the_pitch_centre_distance(ref3):
    """Section 5.5: at the minimum (pitch) centre distance both VL areas are zero. The minimum
    of the area curve is zero up to the outline discretisation (41/81 points per arc/involute:
    below 1e-3 of the undeformed space area)."""
    _, tc = ref3
    o = cc.opening_lengths(tc, cc.helix_rotation_for_contact_ratio(1.0, tc.teeth))
    assert np.all(o.vl1 <= 1e-3 * tc.result.undeformed1)
    assert np.all(o.vl2 <= 1e-3 * tc.result.undeformed2)


def test_tip_sealing_fraction():
    """Closed forms: a point tip is sealed outside the openings; a land straddling the opening
    edge is half sealed; symmetric in the angle."""
    oa = np.pi / 3
    assert tip_sealing(np.array([0.1, 1.2, np.pi, -1.2, -0.1]), 0.0, oa).tolist() == \
        [0.0, 1.0, 1.0, 1.0, 0.0]
    assert tip_sealing(oa, 0.05, oa) == pytest.approx(0.5)
    assert tip_sealing(-oa, 0.05, oa) == pytest.approx(0.5)
    assert tip_sealing(np.pi, 0.05, oa) == pytest.approx(1.0)


def test_tooth_thickness_from_the_outline():
    """The tooth thickness on the operating pitch circle taken from the outline equals the
    involute closed form (Eq 67 type, `profiles.involute.tooth_thickness_angle`) to the outline
    resolution (150 points per involute: 1e-5 module units)."""
    p = load_design("ref2-spur")
    r = chamber_areas(p, n_steps=110, casing_radius=RC_REF2)
    g = r.geometry
    rw = 0.5 * g.center_distance
    _, thick = tooth_dimensions(g.ring, g.teeth, rw)
    closed = float(tooth_thickness_angle(rw, p.teeth, p.profile_shift, p.alpha_d, p.alpha_c)) * rw
    assert thick == pytest.approx(closed, abs=1e-4)


def test_geometry_table_roundtrip_and_displacement(tmp_path):
    """The SI table reproduces Bonacini's Ref 2 displacement (22.2745 cc/rev, Eq 102 dual flank,
    within the 220-step sampling: 2e-3) and reloads bit-identically without recomputation."""
    p = load_design("ref2-spur")
    r = chamber_areas(p, n_steps=220, casing_radius=RC_REF2)
    t = involute_table_from_chambers(p, r)
    assert t.contact_mode == "dual-flank"
    assert t.displacement * 1e6 == pytest.approx(22.2745, rel=2e-3)
    path = tmp_path / "g.npz"
    t.save(path)
    u = GeometryTable.load(path)
    assert u.displacement == t.displacement
    for k in t.openings:
        np.testing.assert_array_equal(u.openings[k], t.openings[k])
    np.testing.assert_array_equal(u.extras["hvd"], r.hv1)
    polys = u.dc_polygons(1, r.phi[:3])
    np.testing.assert_allclose([q.area for q in polys], r.area1[:3, 0], rtol=1e-9)


def test_hydraulic_diameter_of_helical_openings():
    """Eqs 194-198: a spur opening is a rectangular slot, D_h = 2 s H / (s + H); a helical
    opening of constant length is the same slot; one that closes over part of the face
    (Figure 112) has a larger D_h than the slot of equal area (Figure 113: the rectangular
    approximation underestimates FG and CL)."""
    from gearmodel.chambers.helical import helical_hydraulic_diameters

    n, m, H = 120, 2.89e-3, 0.03
    phi = 2 * np.pi * np.arange(n) / n
    s = np.full((n, 2), 0.3)
    slot = 2 * 0.3 * m * H / (0.3 * m + H)
    np.testing.assert_allclose(helical_hydraulic_diameters(s, phi, 0.0, m, H), slot, rtol=1e-12)
    np.testing.assert_allclose(helical_hydraulic_diameters(s, phi, 0.5, m, H), slot, rtol=1e-12)
    pulse = np.where(np.abs(phi - np.pi) < 0.2, 0.3, 0.0)[:, None] * np.ones((1, 2))
    dh = helical_hydraulic_diameters(pulse, phi, 0.5, m, H)
    area = axial_average(pulse, phi, 0.5) * m * H         # face-mean length times H
    open_ = area > 0
    s_eq = area[open_] / H
    assert np.all(dh[open_] > 2 * s_eq * H / (s_eq + H) * (1 - 1e-9))


def test_relabel_rate_is_the_rule2_jump():
    """The Rule 2 switch part of the central-difference rate: its integral is the jump of the
    area curve, and what remains is the derivative of the smooth part (closed form,
    second-order accurate)."""
    from gearmodel.chambers.table import relabel_rates
    from gearmodel.kinematics.numerical import central_difference

    n = 400
    h = 2 * np.pi / n
    phi = h * np.arange(n)
    smooth = 1.0 + 0.3 * np.sin(phi)
    deformed = (phi > 1.0) & (phi < 4.0)
    area = smooth + np.where(deformed, 0.2, 0.0)         # +0.2 entering, -0.2 leaving
    r = relabel_rates(area[:, None], deformed[:, None], h)[:, 0]
    on = np.nonzero(deformed)[0]
    i_in, i_out = on[0] - 1, on[-1]
    assert r[i_in:i_in + 2].sum() * h == pytest.approx(0.2, rel=1e-3)
    assert r[i_out:i_out + 2].sum() * h == pytest.approx(-0.2, rel=1e-3)
    rest = central_difference(area, h) - r
    np.testing.assert_allclose(rest, 0.3 * np.cos(phi), atol=2e-3)


def test_upper_fraction_is_the_face_above_the_sealing_surface(ref3):
    """The upper DC's share of a CCHGP space is 1 - Z'/H where the sealing surface is inside
    the face (Figure 62), and 0 or 1 elsewhere."""
    _, tc = ref3
    th = cc.helix_rotation_for_contact_ratio(1.0, tc.teeth)
    up = cc.upper_fraction(tc.phi, tc.seal1, th)
    z = cc.sealing_positions(tc.phi, tc.seal1, th)
    inside = ~np.isnan(z)
    np.testing.assert_allclose(up[inside], 1.0 - z[inside], atol=1e-12)
    out = up[~inside]
    assert np.all((np.abs(out) < 1e-12) | (np.abs(out - 1.0) < 1e-12))     # round-off


def test_a_change_of_neighbour_inside_an_edge_is_located_on_it():
    """Closed form: a unit-square DC whose bottom edge borders the outlet's variable volume
    from x = 0 to 0.3037 (inside a 0.01 segment). The old whole-segment assignment gave 0.30
    or 0.31 (a staircase in the phase); the located change gives the length to the bisection
    precision (0.01 / 2^24). The wall of a gear over the rest of the bottom edge is a shared
    vertex-free change too."""
    from types import SimpleNamespace

    from shapely.geometry import Polygon, box

    from gearmodel.chambers.openings import classify_openings

    g = SimpleNamespace(center_distance=10.0, opening_angle=0.0, teeth=12)
    dc = box(0.0, 0.0, 1.0, 1.0)
    var_out = [box(-1.0, -1.0, 0.3037, 0.0)]
    G1 = Polygon([(0.71234, -0.5), (2.0, -0.5), (2.0, 0.0), (0.71234, 0.0)])
    G2 = Polygon()
    out = classify_openings(g, G1, G2, [dc], [(0, 1)], var_out, [])
    assert out[(0, 1)][0] == pytest.approx(0.3037, abs=1e-8)
    assert out[(0, 1)][1] == 0.0


def test_rule2_switch_phase_does_not_depend_on_the_grid(ref2):
    """The bisected Rule 2 switch phases lie between the last deformed and the first
    undeformed grid phase, and a grid of another size gives the same phases to the bisection
    precision (a 0.5 deg cell / 2^30)."""
    p, r = ref2
    other = chamber_areas(p, n_steps=110, casing_radius=RC_REF2,
                          center_distance=r.geometry.center_distance)
    for key in ("dc1", "dc2"):
        lo, hi = r.transitions[key + "_switch"]
        u_lo, u_hi = r.transitions[key]                  # first undeformed grid phases
        h = 2 * np.pi / len(r.phi)
        assert u_lo < lo < u_lo + h and u_hi - h < hi < u_hi
        np.testing.assert_allclose(other.transitions[key + "_switch"], (lo, hi), atol=1e-9)


def test_switch_fractions_closed_form():
    """The cell and the fraction of it at which a DC's flag changes, from the switch phases."""
    from gearmodel.chambers.table import switch_fractions

    n = 100
    h = 2 * np.pi / n
    psi = (h * np.arange(n) - np.pi)[:, None]
    lo, hi = psi[40, 0] + 0.3 * h, psi[70, 0] + 0.8 * h     # inside cells 40 and 70
    deformed = (psi > lo) & (psi < hi)
    w = switch_fractions(psi, deformed, (lo, hi), h)[:, 0]
    cells = np.nonzero(~np.isnan(w))[0]
    assert cells.tolist() == [40, 70]
    np.testing.assert_allclose(w[cells], [0.3, 0.8], atol=1e-9)
