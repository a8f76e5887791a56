"""Circular-arc profile families: Roots blower (Eqs 29-34, Table 1) and the involute/circular-arc
CCHGP (Eqs 35-41, Table 4 Ref 3, Section 4.6 Eqs 162-175).

Each test compares with a number obtained independently of the code under test: a printed value
(Table 1 per ERRATA E27, Table 4 per E19), a closed form derived in the test, a numerical
quadrature of the integral form, or a geometric check with shapely.
"""

from __future__ import annotations

from importlib import resources

import numpy as np
import pytest
import yaml
from shapely.geometry import LineString, Polygon, box
from shapely.ops import nearest_points

from gearmodel.profiles import cchgp, roots

REF3 = yaml.safe_load((resources.files("gearmodel") / "data" / "designs" / "ref3.yaml").read_text())
N3 = REF3["teeth"]
M3 = REF3["transverse_module_mm"]
A3 = np.radians(REF3["transverse_pressure_angle_deg"])
H3 = REF3["width_mm"]
R3 = M3 * N3 / 2.0


def _rot(p, a):
    c, s = np.cos(a), np.sin(a)
    return np.column_stack([c * p[:, 0] - s * p[:, 1], s * p[:, 0] + c * p[:, 1]])


# ---------------------------------------------------------------- Roots blower, Table 1

@pytest.mark.parametrize("lobes, printed", [(2, 0.92882), (3, 0.96693)])
def test_table1_upper_bound_is_cusp_onset(lobes, printed):
    lo, hi = roots.admissible_ratio_range(lobes)
    assert lo == 0.5
    assert abs(hi - printed) < 1e-4                       # E27 (Table 1 prints 0.9288 / 0.9670)
    # closed form derived independently: double root of the tangent speed at theta = pi/2,
    # rho = 2 sqrt(r^2 - a^2) with Eq 29 -> 5 k^2 - 2 k c - 3 = 0
    c = np.cos(np.pi / (2 * lobes))
    assert hi == pytest.approx((c + np.sqrt(c * c + 15.0)) / 5.0, abs=1e-9)


def test_upper_bound_above_099_for_more_than_five_lobes():
    """Text after Table 1: with more than 5 teeth the upper limit is higher than 0.99."""
    assert roots.cusp_onset_ratio(5) < 0.99 < roots.cusp_onset_ratio(6)


@pytest.mark.parametrize("lobes", [2, 3, 4])
def test_outline_self_intersects_beyond_cusp_onset(lobes):
    kc = roots.cusp_onset_ratio(lobes)
    assert Polygon(roots.gear_outline(lobes, kc - 0.005, 1.0, 2001)).is_valid
    assert not Polygon(roots.gear_outline(lobes, kc + 0.005, 1.0, 2001)).is_valid


def test_dedendum_speed_matches_finite_difference():
    n, k = 3, 0.9
    te = roots.arc_end_parameter(n, k)
    th = np.linspace(-0.95 * te, 0.95 * te, 41)
    h = 1e-6
    d = (roots.dedendum_mesh_frame(th + h, n, k) - roots.dedendum_mesh_frame(th - h, n, k)) / (2 * h)
    speed = np.hypot(d[:, 0], d[:, 1])
    assert np.allclose(np.abs(roots.dedendum_speed(th, n, k)), speed, atol=1e-7)


def test_root_curvature_changes_sign_at_half():
    """Lower bound 0.5: the dedendum at the root is convex below a/r = 0.5 and concave above."""
    def turn(k):                      # tangent turning of the dedendum in the rotor frame
        p = roots.dedendum_points(4, k, theta=np.array([-1e-3, 0.0, 1e-3]))
        t1, t2 = p[1] - p[0], p[2] - p[1]
        return t1[0] * t2[1] - t1[1] * t2[0]      # > 0: counter-clockwise turn
    assert np.sign(turn(0.45)) == -np.sign(turn(0.55))


@pytest.mark.parametrize("lobes, k", [(2, 0.9), (3, 0.95), (6, 0.8), (8, 0.99)])
def test_roots_dedendum_conjugate_common_normal_through_pitch_point(lobes, k):
    """Eq 31 carried by rotor 2 meets the rotated arc point, with the normal through P."""
    r = 10.0
    te = roots.arc_end_parameter(lobes, k)
    th = np.linspace(-0.98 * te, 0.98 * te, 61)
    phi = roots.rotation_angle(th, k)
    rho = roots.arc_radius(lobes, k, r)
    a = k * r
    arc = np.column_stack([rho * np.sin(th), a + rho * np.cos(th)])
    p1 = np.array([_rot(arc[i:i + 1], phi[i])[0] for i in range(len(th))])   # rotor 1 at phi
    h = 1e-6
    g = roots.dedendum_points(lobes, k, r, theta=th)
    gp = roots.dedendum_points(lobes, k, r, theta=th + h)
    gm = roots.dedendum_points(lobes, k, r, theta=th - h)
    beta = roots.mesh_transform(lobes)
    pitch = np.array([0.0, r])
    place = lambda q: np.array([_rot(q[i:i + 1], beta - phi[i])[0] for i in range(len(th))]) + [0.0, 2.0 * r]
    x2 = place(g)
    tangent = place(gp) - place(gm)
    assert np.allclose(x2, p1, atol=1e-9 * r)                           # same point
    w = pitch - x2
    far = np.hypot(w[:, 0], w[:, 1]) > 1e-6 * r                         # normal through P
    cosang = np.sum(tangent * w, axis=1) / (np.hypot(*tangent.T) * np.hypot(*w.T))
    assert np.all(np.abs(cosang[far]) < 1e-6) and far.sum() >= len(th) - 1
    # Eq 34 is the contact path
    loa = roots.line_of_action(lobes, k, r, 61)[:61]
    th_full = np.linspace(-te, te, 61)
    ph_full = roots.rotation_angle(th_full, k)
    arc_full = roots.addendum_points(lobes, k, r, theta=th_full)
    exp = np.array([_rot(arc_full[i:i + 1], ph_full[i])[0] for i in range(61)])
    assert np.allclose(loa, exp, atol=1e-12 * r)
    assert np.allclose(loa[[0, -1]], [[0.0, r], [0.0, r]], atol=1e-9 * r)   # starts/ends at P


@pytest.mark.parametrize("lobes, k", [(2, 0.75), (3, 0.95), (6, 0.6), (8, 0.99)])
def test_roots_outline_valid_and_radii(lobes, k):
    r = 3.0
    g = roots.gear_outline(lobes, k, r, 401)
    poly = Polygon(g)
    assert poly.is_valid
    rad = np.hypot(g[:, 0], g[:, 1])
    rho = np.sqrt(r * r + (k * r) ** 2 - 2 * k * r * r * np.cos(np.pi / (2 * lobes)))   # Eq 29
    tip, root = k * r + rho, 2 * r - k * r - rho
    assert rad.max() == pytest.approx(tip, rel=1e-12) and rad.min() == pytest.approx(root, rel=1e-12)
    assert np.all((rad >= root - 1e-12) & (rad <= tip + 1e-12))
    t = roots.tooth_outline(lobes, k, r, 201)
    psi = np.arctan2(t[:, 0], t[:, 1])
    assert np.all(np.diff(psi) > 0)
    assert psi[0] == pytest.approx(-np.pi / lobes) and psi[-1] == pytest.approx(np.pi / lobes)


def _mesh_check(outline, r_pitch, beta, teeth, loa, phis, tol):
    area = Polygon(outline).area
    tip = np.hypot(outline[:, 0], outline[:, 1]).max()
    # both gears lie in their tip circles: only the lens of the two circles can overlap
    half_w, half_h = np.sqrt(tip ** 2 - r_pitch ** 2), tip - r_pitch
    lens = box(-half_w, r_pitch - half_h, half_w, r_pitch + half_h)
    for phi in phis:
        g1 = Polygon(_rot(outline, phi)).intersection(lens)
        g2 = Polygon(_rot(outline, beta - phi) + [0.0, 2.0 * r_pitch]).intersection(lens)
        assert g1.intersection(g2).area < 1e-8 * area            # no interference
        assert g1.distance(g2) < tol * r_pitch                  # and touching
        inter = g1.boundary.intersection(g2.boundary)
        p1, _ = nearest_points(g1.boundary, g2.boundary)
        where = inter if not inter.is_empty else p1
        # contact on the line of action; where two polylines touch tangentially the crossing
        # is located along the tangent only to ~sqrt(chord sag), hence the looser tolerance
        assert loa.distance(where) < 1e-3 * r_pitch


@pytest.mark.parametrize("lobes, k", [(2, 0.9), (3, 0.95), (6, 0.8)])
def test_roots_pair_meshes_without_interference(lobes, k):
    g = roots.gear_outline(lobes, k, 1.0, 801)
    loa = LineString(roots.line_of_action(lobes, k, 1.0, 801))
    _mesh_check(g, 1.0, roots.mesh_transform(lobes), lobes, loa,
                np.linspace(-np.pi / lobes, np.pi / lobes, 11), 1e-5)


# ---------------------------------------------------------------- CCHGP, Ref 3 (Table 4)

def test_ref3_parameter_set():
    assert REF3["source"] == "Table 4" and REF3["family"] == "cchgp" and N3 == 8
    assert REF3["journal_bearing_center_distance_mm"] == pytest.approx(2 * R3)   # pitch centre distance
    assert REF3["addendum_radius_mm"] < REF3["casing_radius_mm"]


def test_ref3_tip_radius_untruncated():
    r = cchgp.arc_radius(R3, N3, A3)
    assert r == pytest.approx(np.pi * M3 * np.cos(A3) / 4.0, rel=1e-14)   # gamma / 4
    assert abs(cchgp.tip_radius(R3, N3, A3) - 18.774) < 5e-4              # E19
    assert cchgp.tip_radius(R3, N3, A3) > REF3["addendum_radius_mm"]


def test_ref3_displacement():
    v = cchgp.displacement(N3, M3, A3, H3) / 1e3                          # cm^3/rev
    assert v == pytest.approx(18.875, rel=1e-3)     # Table 4 ideal displacement (E19)
    trunc = cchgp.displacement(N3, M3, A3, H3, REF3["addendum_radius_mm"]) / 1e3
    assert abs(trunc / 18.875 - 1) > 5e-3                                 # printed tip does not


def test_ref3_displacement_equals_tooth_space_volume():
    """Eq 169: with full conjugacy every tooth space is emptied, V = 2 N H A_space."""
    g = cchgp.gear_outline(R3, N3, A3, 801, 1601)
    ra = cchgp.tip_radius(R3, N3, A3)
    a_space = (np.pi * ra ** 2 - Polygon(g).area) / N3
    assert cchgp.displacement(N3, M3, A3, H3) == pytest.approx(2 * N3 * H3 * a_space, rel=1e-6)


def test_ref3_helix_for_unit_helix_contact_ratio():
    beta = np.degrees(cchgp.helix_angle_for_contact_ratio(1.0, H3, M3))
    assert abs(beta - 21.4399) < 5e-5                                      # E19
    assert cchgp.helix_contact_ratio(H3, np.radians(21.4399), M3) == pytest.approx(1.0, abs=3e-6)
    assert abs(beta - REF3["helix_angle_deg"]) < 5e-3                      # Table 4: 21.44
    # Eq 40 / Eq 39 against the helical module's Eq 60 / 61 (same definition)
    th = cchgp.helix_rotation(H3, np.radians(beta), N3, M3)
    assert np.degrees(th) == pytest.approx(360.0 / N3, rel=1e-12)          # 45 deg (Section 6.3.1)
    assert np.degrees(cchgp.minimum_helix_angle(H3, M3)) == pytest.approx(
        np.degrees(np.arctan(0.5 * np.pi * M3 / H3)), rel=1e-14)


def test_profile_contact_ratio_is_half():
    assert cchgp.profile_contact_ratio(N3, A3) == pytest.approx(0.5, abs=1e-15)
    tb, tc = cchgp.involute_roll_limits(N3, A3)
    # the tangent points are at distance r from the arc centres O1 = (0, R), O2 at psi = pi/N
    r = cchgp.arc_radius(R3, N3, A3)
    b, c = cchgp.involute_points([tb, tc], R3, N3, A3)
    o2 = R3 * np.array([np.sin(np.pi / N3), np.cos(np.pi / N3)])
    assert np.hypot(*(b - [0.0, R3])) == pytest.approx(r, rel=1e-12)
    assert np.hypot(*(c - o2)) == pytest.approx(r, rel=1e-12)
    # the flank crosses the pitch circle at half the half pitch
    p = cchgp.involute_points([np.tan(A3)], R3, N3, A3)[0]
    assert np.hypot(*p) == pytest.approx(R3) and np.arctan2(p[0], p[1]) == pytest.approx(np.pi / (2 * N3))


@pytest.mark.parametrize("teeth, alpha_deg", [(8, 28.0), (6, 25.0), (12, 20.0)])
def test_cchgp_outline_valid_and_radii(teeth, alpha_deg):
    a = np.radians(alpha_deg)
    R = 2.0 * teeth
    g = cchgp.gear_outline(R, teeth, a, 101, 201)
    assert Polygon(g).is_valid
    rad = np.hypot(g[:, 0], g[:, 1])
    r = R * np.cos(a) * np.pi / (2 * teeth)                                 # Eq 35
    assert rad.max() == pytest.approx(R + r, rel=1e-12) and rad.min() == pytest.approx(R - r, rel=1e-12)
    assert np.all((rad >= R - r - 1e-9) & (rad <= R + r + 1e-9))
    # tangent continuity at B and C (smooth transition arcs - involute)
    f = cchgp.flank_points(R, teeth, a, 401, 801)
    d = np.diff(f, axis=0)
    ang = np.arctan2(d[:, 1], d[:, 0])
    jump = np.abs((np.diff(ang) + np.pi) % (2 * np.pi) - np.pi)
    assert jump.max() < 0.02


def test_ref3_pair_meshes_without_interference():
    g = cchgp.gear_outline(R3, N3, A3, 401, 801)
    loa = LineString(cchgp.line_of_action(R3, N3, A3, 201, 401))
    _mesh_check(g, R3, np.pi + np.pi / N3, N3, loa, np.linspace(-np.pi / N3, np.pi / N3, 13), 1e-6)


# ---------------------------------------------------------------- CCHGP kinematic flow

def _quadrature_flow(phases, cr, nz=4001):
    """Eqs 170-172 integrated numerically over z (midpoint rule), independent of the module."""
    ra = R3 + np.pi * M3 * np.cos(A3) / 4.0
    d = np.pi * M3 * np.cos(A3) / 4.0                      # u range [-gamma/4, gamma/4] (E23)
    rb = R3 * np.cos(A3)
    beta = np.arctan(cr * np.pi * M3 / H3)
    z = (np.arange(nz) + 0.5) / nz * H3 - H3 / 2
    u = rb * phases[:, None] + np.tan(beta) * np.cos(A3) * z[None, :]
    u = (u + d) % (2 * d) - d
    return (ra ** 2 - R3 ** 2 - u ** 2).mean(axis=1) * H3


@pytest.mark.parametrize("cr", [0.25, 0.75])
def test_flow_extrema_closed_forms(cr):
    phases = np.linspace(0.0, np.pi / N3, 2001)            # one period pi/N (E23)
    q = _quadrature_flow(phases, cr)
    q1, q2 = cchgp.flow_extrema(cr, N3, M3, A3, H3)
    hi, lo = max(q1, q2), min(q1, q2)
    base = H3 * ((R3 + np.pi * M3 * np.cos(A3) / 4.0) ** 2 - R3 ** 2)
    assert (base - q.max()) == pytest.approx(base - hi, rel=1e-2)          # u^2 deficits
    assert (base - q.min()) == pytest.approx(base - lo, rel=1e-2)
    delta = cchgp.flow_fluctuation(cr, N3, M3, A3, H3)
    assert q.max() - q.min() == pytest.approx(delta, rel=1e-2)            # Eq 175
    # the module's closed-form integral agrees with the quadrature
    beta = cchgp.helix_angle_for_contact_ratio(cr, H3, M3)
    qm = cchgp.kinematic_flow(phases, N3, M3, A3, H3, beta)
    assert np.allclose(qm, q, rtol=1e-7)


def test_ref3_flow_fluctuation_at_unit_helix_ratio():
    phases = np.linspace(0.0, 2 * np.pi / N3, 4001)
    beta = np.radians(REF3["helix_angle_deg"])             # printed 21.44 deg
    q = cchgp.kinematic_flow(phases, N3, M3, A3, H3, beta)
    mean = cchgp.mean_flow(N3, M3, A3, H3)
    assert (q.max() - q.min()) / mean <= 5e-3
    assert q.mean() == pytest.approx(mean, rel=1e-6)
    # Eq 169 at CR_helix = 1 exactly: Q = (N omega / pi) V_undef with the tooth-space volume
    g = cchgp.gear_outline(R3, N3, A3, 801, 1601)
    v_undef = H3 * (np.pi * cchgp.tip_radius(R3, N3, A3) ** 2 - Polygon(g).area) / N3
    q1 = cchgp.kinematic_flow(phases, N3, M3, A3, H3, cchgp.helix_angle_for_contact_ratio(1.0, H3, M3))
    assert np.allclose(q1, N3 / np.pi * v_undef, rtol=1e-6)


def test_fluctuation_zeros_and_spur_limit():
    cr = np.array([0.5, 1.0, 1.5])
    assert np.allclose(cchgp.flow_fluctuation(cr, N3, M3, A3, H3), 0.0, atol=1e-9)
    phases = np.linspace(0.0, np.pi / N3, 1001)
    for c in cr:
        q = _quadrature_flow(phases, c)
        assert (q.max() - q.min()) / q.mean() < 1e-6
    # CR -> 0 (spur): dual-flank Bonacini, delta = H (gamma/4)^2 (Eqs 103-104, 127)
    gamma = np.pi * M3 * np.cos(A3)
    assert cchgp.flow_fluctuation(0.0, N3, M3, A3, H3) == pytest.approx(H3 * gamma ** 2 / 16, rel=1e-14)
    q0 = cchgp.kinematic_flow(phases, N3, M3, A3, H3, 0.0)
    assert q0.max() - q0.min() == pytest.approx(H3 * gamma ** 2 / 16, rel=1e-5)


def test_closed_forms_continuous_across_branches():
    """Eq 173 at CR = 1 and Eq 174 at CR = 0.5 join their two branches (and Eq 173 at 2)."""
    e = 1e-9
    for c, which in [(1.0, 0), (0.5, 1)]:
        lo = cchgp.flow_extrema(c - e, N3, M3, A3, H3)[which]
        hi = cchgp.flow_extrema(c + e, N3, M3, A3, H3)[which]
        assert lo == pytest.approx(hi, rel=1e-8)
    assert np.isnan(cchgp.flow_extrema(1.6, N3, M3, A3, H3)[1])
    # CR = 2 (two helix pitches): window centred on the jump covers 4 periods -> mean u^2
    q1, _ = cchgp.flow_extrema(2.0, N3, M3, A3, H3)
    assert q1 == pytest.approx(cchgp.mean_flow(N3, M3, A3, H3), rel=1e-12)
