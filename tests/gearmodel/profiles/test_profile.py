"""Profile generation (Section 2.1.2, Eqs 1-18; ERRATA E1, E2, E4).

Every check compares the package with an independent construction: the literal printed
equations (Eqs 10-16), the envelope of the straight cutter flank (Eq 9), a root find written
here, or a brute-force virtual cutting of the rack with shapely. Lengths in module units.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from scipy.optimize import brentq
from shapely.geometry import Point, Polygon

from gearmodel import evaluate
from gearmodel.profiles.fillet import fillet_points, fillet_polar, generated_point_polar
from gearmodel.profiles.involute import (
    base_radius,
    involute_points,
    involute_polar_angle,
)
from gearmodel.profiles.rack import fillet_center
from gearmodel.profiles.undercut import _angle_gap, undercut_radius

D = np.radians

# (z, x, h_a, h_b, alpha_d, alpha_c, rho_d, rho_c) in module units
GEAR1 = (14, 0.0, 3.0 / 2.5, 3.15 / 2.5, D(20.0), D(20.0), 0.4 / 2.5, 0.4 / 2.5)  # Table 18
T15_Z12 = (12, -0.2117, 1.3617, 1.5147, D(26.115), D(22.411), 0.0798, 0.0699)   # Table 15
NO_UNDERCUT = (30, 0.5, 1.0, 1.25, D(25.0), D(25.0), 0.3, 0.3)                 # h_t > -r_p sin^2


def _random_flanks(n, seed):
    """Random single-flank cutter data (z, x, h_b, alpha, rho) inside a physical box."""
    rng = np.random.default_rng(seed)
    z = rng.integers(6, 40, n).astype(float)
    x = rng.uniform(-0.8, 1.5, n)
    hb = rng.uniform(0.8, 2.0, n)
    a = rng.uniform(D(8.0), D(35.0), n)
    rho = rng.uniform(0.02, 0.45, n)
    return z, x, hb, a, rho


# ----------------------------------------------------------------------------------------
# (a) fillet.py == literal Eq 15/16 with the nu-parametrisation of Eqs 10-14
# ----------------------------------------------------------------------------------------
def _literal_eq15(z, x, hb, a, rho, nu):
    """Eqs 10-16 as printed (m = 1, e = x m, Eq 12 with (h_b - rho)/tan(pi/2 - alpha))."""
    x0 = (hb - rho) / np.tan(np.pi / 2 - a) + np.pi / 4 + rho / np.cos(a)          # Eq 12
    y0 = -hb + rho                                                                 # Eq 13
    root = np.sqrt(rho ** 2 - (nu - x0) ** 2)
    zeta = y0 - root                                                               # Eq 10
    dzeta = (nu - x0) / root                                                       # Eq 11
    e = x
    beta = ((zeta + e) * dzeta + nu) / (z / 2.0)                                   # Eq 16
    fx = -(zeta + e) * dzeta * np.cos(beta) + (zeta + z / 2.0 + e) * np.sin(beta)  # Eq 15
    fy = (zeta + e) * dzeta * np.sin(beta) + (zeta + z / 2.0 + e) * np.cos(beta)
    return np.column_stack([fx, fy]), x0


@pytest.mark.parametrize("seed", range(5))
def test_fillet_equals_literal_eq15(seed):
    for z, x, hb, a, rho in zip(*_random_flanks(20, seed)):
        x0 = (hb - rho) * np.tan(a) + np.pi / 4 + rho / np.cos(a)
        # Eq 14 range [x0 - rho cos(alpha), x0]; Eq 11 is singular nowhere inside it
        nu = np.linspace(x0 - rho * np.cos(a), x0, 101)
        lit, x0_lit = _literal_eq15(z, x, hb, a, rho, nu)
        lam = np.arccos(np.clip((x0_lit - nu) / rho, -1.0, 1.0))   # normal angle of the arc point
        pkg = fillet_points(z, x, hb, a, rho, lam)
        # 1e-12: both are a handful of flops on O(10) numbers (rounding ~1e-14)
        np.testing.assert_allclose(pkg, lit, rtol=0, atol=1e-12)
        assert fillet_center(hb, a, rho)[0] == pytest.approx(x0_lit, abs=1e-14)


def test_undercut_inner_loop_is_the_same_fillet():
    """undercut._angle_gap (inlined Eq 9) gives the fillet radius and the angle gap to the
    involute that fillet_polar/involute_polar_angle give."""
    z, x, hb, a, rho = _random_flanks(50, 11)
    x0, y0 = fillet_center(hb, a, rho)
    const = (x0, y0 + x, z / 2.0, rho, involute_polar_angle(base_radius(z, a), z, x, a),
             base_radius(z, a) ** 2, base_radius(z, a))
    lam = np.linspace(0.0, 1.0, 17)[:, None] * (np.pi / 2 - a) + a
    gap, r = _angle_gap([c[None, :] for c in const], 1.0 / np.tan(lam))
    r_ref, psi_ref = fillet_polar(z, x, hb, a, rho, lam)
    gap_ref = psi_ref - involute_polar_angle(r_ref, z, x, a)
    np.testing.assert_allclose(r, r_ref, rtol=0, atol=1e-12)       # same flops reordered
    np.testing.assert_allclose(gap, gap_ref, rtol=0, atol=1e-12)


# ----------------------------------------------------------------------------------------
# (b) envelope of the straight cutter flank is the involute of involute.py (E1 handedness)
# ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("seed", range(5))
def test_straight_flank_envelope_is_the_involute(seed):
    for z, x, hb, a, rho in zip(*_random_flanks(20, seed)):
        rp = z / 2.0
        ha = 1.5
        # right cutter flank v = pi/4 - zeta tan(alpha), slope d zeta/d v = -cot(alpha);
        # only points above the interference level (zeta + x > -r_p sin^2 alpha) generate
        # the working involute branch; stay 1e-3 away so sqrt(r^2 - r_b^2) is well conditioned
        lo = max(-hb + rho * (1 - np.sin(a)), -rp * np.sin(a) ** 2 - x + 1e-3)
        zeta = np.linspace(lo, ha, 200)
        v = np.pi / 4 - zeta * np.tan(a)
        r, psi = generated_point_polar(z, x, v, zeta, -1.0 / np.tan(a))
        assert np.all(r >= base_radius(z, a))
        # arc-length deviation; 1e-12 = a few ulps of r (~20) times the angle
        dev = r * (psi - involute_polar_angle(r, z, x, a))
        assert np.max(np.abs(dev)) < 1e-12
        # handedness (E1): the envelope lies on the x > 0 involute of involute_points, the
        # side of the Eq 15 fillet; Eq 1 as printed (mirrored, x -> -x) misses it by 2 x
        pts = involute_points(z, x, a, r)
        np.testing.assert_allclose(pts[:, 0], r * np.sin(psi), rtol=0, atol=1e-12)
        np.testing.assert_allclose(pts[:, 1], r * np.cos(psi), rtol=0, atol=1e-12)
        assert np.max(np.abs(2 * pts[:, 0])) > 1e-2


# ----------------------------------------------------------------------------------------
# (c) r_uc against a brute-force virtual cutting (Eq 6) with shapely
# ----------------------------------------------------------------------------------------
DPHI = 2e-3            # rolling step of the virtual cutting [rad]
N_ARC = 64             # polygon vertices per cutter tip fillet
#: tolerance for "the cut boundary lies on the involute": the scallops left between two
#: successive straight-flank positions are R dphi^2/8 <= 5 * 4e-6 / 8 = 2.5e-6 (R =
#: sqrt(r^2 - r_b^2) <= 5; measured 3.0e-6, 7.5e-7 at dphi/2), the fillet chords sag
#: rho (dlam)^2/8 < 1e-5 but lie below r_uc, the disc (2048 segments per quadrant) sags
#: 2.4e-6 only at the tip, which is excluded. 1e-5 is 3x the scallop height.
ON_INVOLUTE = 1e-5


def _rack_polygon(ha, hb, ad, ac, rd, rc, periods):
    """Cutter body (the side zeta > edge) written here from Eqs 10-14 (E2), not rack.py."""
    def x0(a, rho):
        return (hb - rho) * np.tan(a) + np.pi / 4 + rho / np.cos(a)

    pts = []
    for k in range(-periods, periods + 1):
        o = np.pi * k                                    # gear tooth k centred at v = o
        pts.append((o + np.pi / 4 - ha * np.tan(ad), ha))
        lam = np.linspace(ad, np.pi / 2, N_ARC)
        pts += list(zip(o + x0(ad, rd) - rd * np.cos(lam), -hb + rd - rd * np.sin(lam)))
        lam = np.linspace(np.pi / 2, ac, N_ARC)
        pts += list(zip(o + np.pi - x0(ac, rc) + rc * np.cos(lam), -hb + rc - rc * np.sin(lam)))
        pts.append((o + 3 * np.pi / 4 + ha * np.tan(ac), ha))
    pts = np.asarray(pts)
    top = ha + 2.0
    return np.vstack([pts, [[pts[-1, 0], top], [pts[0, 0], top]]])


def _virtual_cut(z, x, ha, hb, ad, ac, rd, rc):
    """Disc of radius r_a minus the union of the rack placed by Eq 6 at many phi."""
    rp = z / 2.0
    ra = rp + x + ha
    rack = _rack_polygon(ha, hb, ad, ac, rd, rc, periods=int(np.ceil((1.2 * rp + 3) / np.pi)))
    polys = []
    for phi in np.arange(-1.0, 1.0 + DPHI / 2, DPHI):
        # Eq 6 with e = x m: w = [v + (r - e) phi + i (zeta + r)] exp(i phi), r = r_p + e
        w = (rack[:, 0] + rp * phi + 1j * (rack[:, 1] + rp + x)) * np.exp(1j * phi)
        polys.append(Polygon(np.column_stack([w.real, w.imag])))
    gear = Point(0.0, 0.0).buffer(ra, quad_segs=2048).difference(shapely.union_all(polys))
    if gear.geom_type == "MultiPolygon":
        gear = next(g for g in gear.geoms if g.contains(Point(0.0, rp)))
    return np.asarray(gear.exterior.coords)


def _flank_deviation(xy, z, x, a, sign, ra):
    """Boundary vertices of one flank (sign +1 drive, -1 coast) and their distance from the
    analytic involute, sorted from the tip down."""
    r = np.hypot(xy[:, 0], xy[:, 1])
    psi = np.arctan2(sign * xy[:, 0], xy[:, 1])
    # (the last 0.1 below r_a is left out: the Table 15 teeth are pointed, TW ~ 0, and the
    # apex vertex where the two flanks meet is on neither involute)
    sel = (psi > 0) & (psi < 1.2 * np.pi / z) & (r >= base_radius(z, a)) & (r < ra - 0.1)
    r, psi = r[sel], psi[sel]
    dev = r * (psi - involute_polar_angle(r, z, x, a))
    o = np.argsort(-r)
    return r[o], dev[o]


def _bruteforce_ruc(r, dev):
    """Smallest radius reached walking down from the tip while still on the involute."""
    off = np.abs(dev) >= ON_INVOLUTE
    assert not off[0], "the tip end of the flank must lie on the involute"
    k = np.argmax(off) if off.any() else r.size
    return r[k - 1]


CUT_CASES = {
    # name: (design, flanks to check, tolerance on r_uc [module units])
    # Undercut: the fillet crosses the involute transversally, the boundary leaves the
    # involute by > 1e-5 within a few vertices; observed |error| 5e-5 (Gear 1), 2.4e-4
    # (z=12, vertex spacing near the base circle) -> 5e-4.
    "gear1": (GEAR1, ("drive",), 5e-4),
    "table15_z12": (T15_Z12, ("drive", "coast"), 5e-4),
    # No undercut: fillet and involute are tangent, the boundary departs from the involute
    # quadratically, so the 1e-5 band reaches ~1e-3 below r_uc (observed -3.8e-4 at dphi =
    # 2e-3, -1.6e-3 at 1e-3) -> one-sided 3e-3 below, 5e-4 above.
    "no_undercut": (NO_UNDERCUT, ("drive",), 3e-3),
}


@pytest.mark.parametrize("name", list(CUT_CASES))
def test_undercut_radius_matches_virtual_cutting(name):
    design, flanks, tol = CUT_CASES[name]
    z, x, ha, hb, ad, ac, rd, rc = design
    ev = evaluate(z, [[x, ha, hb, ad, ac, rd, rc]])
    xy = _virtual_cut(*design)
    ra = z / 2 + x + ha
    for flank in flanks:
        a = ad if flank == "drive" else ac
        r_uc = (ev.r_uc_drive if flank == "drive" else ev.r_uc_coast)[0]
        undercut = (ev.undercut_drive if flank == "drive" else ev.undercut_coast)[0]
        assert undercut == (name != "no_undercut")
        r, dev = _flank_deviation(xy, z, x, a, +1 if flank == "drive" else -1, ra)
        r_bf = _bruteforce_ruc(r, dev)
        if undercut:
            assert abs(r_bf - r_uc) < tol, (flank, r_bf, r_uc)
            # below r_uc the cutter has removed material: boundary inside the involute
            below = r < r_uc - 2e-3
            assert below.any() and np.all(dev[below] < -ON_INVOLUTE)
        else:
            assert r_uc - tol < r_bf < r_uc + 5e-4, (flank, r_bf, r_uc)
            # below the tangent point the fillet lies outside the involute extension
            below = r < r_uc - 1e-2
            assert below.any() and np.all(dev[below] > ON_INVOLUTE)
        # above r_uc the cut boundary is the involute everywhere
        above = r > r_uc + 1e-3
        assert np.max(np.abs(dev[above])) < ON_INVOLUTE


# ----------------------------------------------------------------------------------------
# (d) undercut flag, g and the tangent-point construction
# ----------------------------------------------------------------------------------------
def test_no_undercut_ruc_is_the_tangent_point_image():
    z, x, hb, a, rho = _random_flanks(400, 3)
    x = x + 1.0                                        # bias towards no undercut
    ra = z / 2 + x + 1.5
    r_uc, g, uc = undercut_radius(z, x, hb, a, rho, ra)
    nu = ~uc & (r_uc < ra)          # (r_uc > r_a: g is the distance beyond the tip)
    assert nu.sum() > 50
    # involute point generated by the cutter's flank/fillet tangent point (Eq 9 with the
    # straight-flank slope), computed here from the cutter geometry
    zt = -hb + rho * (1 - np.sin(a))
    vt = np.pi / 4 - zt * np.tan(a)
    r_t, psi_t = generated_point_polar(z, x, vt, zt, -1.0 / np.tan(a))
    assert np.all(g[nu] == 0.0)
    np.testing.assert_allclose(r_uc[nu], r_t[nu], rtol=1e-12)
    # that point is the start of the fillet (lam = alpha) and lies on the involute
    r_f, psi_f = fillet_polar(z, x, hb, a, rho, a)
    np.testing.assert_allclose(r_f[nu], r_t[nu], rtol=1e-12)
    dev = r_t * (psi_t - involute_polar_angle(r_t, z, x, a))
    assert np.max(np.abs(dev[nu])) < 1e-12
    # the flag is the interference criterion: tangent point above -r_p sin^2(alpha)
    np.testing.assert_array_equal(uc, zt + x < -(z / 2) * np.sin(a) ** 2)


def test_undercut_ruc_is_the_fillet_involute_crossing():
    """Undercut designs: r_uc is where fillet and involute cross (E4), found here with
    brentq on the polar-angle gap in the arc-normal angle."""
    z, x, hb, a, rho = _random_flanks(200, 4)
    x = x - 0.8                                        # bias towards undercut
    ra = z / 2 + x + 1.5
    r_uc, g, uc = undercut_radius(z, x, hb, a, rho, ra)
    checked = 0
    for i in np.nonzero(uc & (r_uc < ra))[0]:
        def gap(lam):
            r, psi = fillet_polar(z[i], x[i], hb[i], a[i], rho[i], lam)
            rb = base_radius(z[i], a[i])
            return psi - involute_polar_angle(max(r, rb), z[i], x[i], a[i])
        lams = a[i] + (np.pi / 2 - a[i]) * np.linspace(0, 1, 400) ** 3
        vals = np.array([gap(l) for l in lams])
        k = np.argmax(vals <= 0)
        if vals[k] > 0:
            continue
        lam_star = brentq(gap, lams[k - 1], lams[k], xtol=1e-15)
        r_star, _ = fillet_polar(z[i], x[i], hb[i], a[i], rho[i], lam_star)
        # 1e-9: Illinois regula falsi stops on |gap| ~ 1e-12 rad; dr/dlam is O(1)
        assert r_uc[i] == pytest.approx(float(r_star), abs=1e-9)
        assert g[i] < 1e-9
        checked += 1
    assert checked > 30


def test_undercut_onset_is_continuous():
    """Limiting case: at the interference threshold the tangent point generates the base
    point, and both branches of undercut_radius give r_uc -> r_b."""
    z, hb, a, rho = 14.0, 1.25, D(20.0), 0.2
    x_star = -z / 2 * np.sin(a) ** 2 + hb - rho * (1 - np.sin(a))
    eps = 1e-7
    r_uc, g, uc = undercut_radius(z, np.array([x_star + eps, x_star - eps]), hb, a, rho, 10.0)
    assert list(uc) == [False, True]
    rb = base_radius(z, a)
    # sqrt(r^2 - r_b^2) ~ eps / sin(alpha) on the no-undercut side -> r - r_b ~ 1e-13
    np.testing.assert_allclose(r_uc, rb, atol=1e-6)
