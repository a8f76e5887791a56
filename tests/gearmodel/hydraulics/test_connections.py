"""Fluid-dynamic connections of Sections 5.2-5.6 (gearmodel.hydraulics).

Every check compares with a number obtained independently of the implementation: a closed form
derived here, a quadrature of a velocity profile, a root find of the circle geometry, or the
helical-gear relation ``tan(beta_a) = tan(beta_p) r_a / r_p``. Tolerances are stated with the
reason. Properties: ISO VG 46-like oil, rho = 850 kg/m^3, nu = 4.6e-5 m^2/s.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from gearmodel.hydraulics import (
    choked_orifice_flow,
    discharge_coefficient,
    gap_flow,
    helical_opening_area,
    helical_opening_perimeter,
    hydraulic_diameter,
    orifice_conductance_laminar,
    orifice_flow,
    radial_tip_gap,
    section_phase,
    smooth_min,
    sound_speed,
    tip_helix_angle,
    tip_leakage_area,
    tip_leakage_area_profile,
)
from gearmodel.meshing.helical import helix_contact_ratio
from gearmodel.profiles.helical import helix_rotation

RHO, NU = 850.0, 4.6e-5
A, DH = 2.0e-6, 1.0e-3          # a 2 mm^2 opening with a 1 mm hydraulic diameter
K = 2.0 * DH / (NU * 1000.0)    # tanh argument per unit jet speed, 2 D_h / (nu lambda_crit)
FP = {"divide": "raise", "over": "raise", "invalid": "raise"}  # FP errors -> exceptions


# --- modified orifice, Eqs 177-179 -------------------------------------------------------------

def test_turbulent_limit():
    # D_h = 5 mm: 2 lambda / lambda_crit = 2 D_h sqrt(2 dp / rho) / (nu lambda_crit) >= 57 for
    # dp >= 300 bar, so 1 - tanh < 2 exp(-114): only rounding (~1e-16) separates Q from
    # cq_max A sqrt(2 dp / rho), and rel 1e-9 is safe. (At D_h = 1 mm, 100 bar the argument is
    # only 6.7 and c_q is still 3e-6 below cq_max.)
    dh = 5e-3
    dp = np.array([3e7, 1e8, 5e8])
    x = 2 * dh * np.sqrt(2 * dp / RHO) / (NU * 1000.0)
    assert x.min() > 50
    q = orifice_flow(1e5 + dp, 1e5, A, RHO, dh, NU)
    assert np.allclose(q, 0.7 * A * np.sqrt(2.0 * dp / RHO), rtol=1e-9, atol=0.0)
    assert np.allclose(orifice_flow(1e5, 1e5 + dp, A, RHO, dh, NU), -q, rtol=1e-9, atol=0.0)
    assert np.allclose(discharge_coefficient(dp, RHO, dh, NU), 0.7, rtol=1e-9, atol=0.0)


def test_laminar_limit_is_linear_with_tanh_slope():
    # tanh(x) = x - x^3/3 + 2x^5/15 with x = K u, u^2 = 2|dp|/rho gives
    # Q = G dp (1 - (2/3) K^2 |dp| / rho + O(x^4)),  G = 2 K cq_max A / rho = 4 cq A D_h/(nu lc rho)
    g = 2.0 * K * 0.7 * A / RHO
    assert orifice_conductance_laminar(A, RHO, DH, NU) == pytest.approx(g, rel=1e-14)
    dp = np.array([1e-6, 1e-4, 1e-2, 0.1])
    x = K * np.sqrt(2.0 * dp / RHO)
    assert x.max() < 1e-3
    q = orifice_flow(dp, 0.0, A, RHO, DH, NU)
    # the x^4 remainder, (2/15) x^4 < 1.4e-13, plus rounding bounds the relative error: 1e-12
    assert np.allclose(q, g * dp * (1.0 - 2.0 / 3.0 * K * K * dp / RHO), rtol=1e-12, atol=0.0)
    # at the smallest dp, Q/dp is G up to the x^2/3 term, 1.5e-12 relative: 1e-10
    assert q[0] / dp[0] == pytest.approx(g, rel=1e-10)
    assert q[-1] / dp[-1] < g


def test_derivative_finite_and_continuous_at_zero():
    # dQ/d(dp) = (cq A K / rho) (tanh(x)/x + sech^2 x), decreasing from G at x = 0 to 0:
    # central differences with h = 1e-4 |dp| must match it (truncation ~ (h/dp)^2 = 1e-8,
    # rounding ~ eps dp/h = 1e-12 relative: rtol 1e-6) and never exceed G.
    g = orifice_conductance_laminar(A, RHO, DH, NU)
    dp = np.concatenate([-np.logspace(5, -6, 60), [0.0], np.logspace(-6, 5, 60)])
    h = 1e-4 * np.maximum(np.abs(dp), 1e-3)
    fd = (orifice_flow(dp + h, 0.0, A, RHO, DH, NU) - orifice_flow(dp - h, 0.0, A, RHO, DH, NU)) / (2 * h)
    x = K * np.sqrt(2.0 * np.abs(dp) / RHO)
    tx = np.divide(np.tanh(x), x, out=np.ones_like(x), where=x > 0)
    exact = 0.7 * A * K / RHO * (tx + 1.0 / np.cosh(x) ** 2)
    assert np.allclose(fd, exact, rtol=1e-6, atol=0.0)
    assert np.all(fd <= g * (1 + 1e-9)) and np.all(fd > 0)
    assert fd[60] == pytest.approx(g, rel=1e-9)
    # one-sided slopes at dp = 0 agree: no kink, no infinite slope
    e = 1e-9
    right = orifice_flow(e, 0.0, A, RHO, DH, NU) / e
    left = orifice_flow(-e, 0.0, A, RHO, DH, NU) / -e
    assert right == left == pytest.approx(g, rel=1e-9)


@settings(max_examples=200, deadline=None)
@given(p1=st.floats(-1e9, 1e9), p2=st.floats(-1e9, 1e9), area=st.floats(0.0, 1e-3),
       dh=st.floats(0.0, 1e-2), rho=st.floats(1.0, 2000.0), nu=st.floats(1e-7, 1e-2))
def test_orifice_antisymmetric(p1, p2, area, dh, rho, nu):
    # dp -> -dp is exact in IEEE arithmetic, so the antisymmetry is bitwise
    q = orifice_flow(p1, p2, area, rho, dh, nu)
    assert q == -orifice_flow(p2, p1, area, rho, dh, nu)
    assert np.sign(q) in (0.0, np.sign(p1 - p2))
    assert abs(q) <= 0.7 * area * np.sqrt(2 * abs(p1 - p2) / rho) * (1 + 1e-15)


def test_closed_connections_are_zero():
    dp = np.array([-1e7, -1.0, 0.0, 1.0, 1e7])
    assert np.all(orifice_flow(dp, 0.0, 0.0, RHO, DH, NU) == 0.0)
    assert np.all(orifice_flow(dp, 0.0, A, RHO, 0.0, NU) == 0.0)
    assert orifice_flow(5e5, 5e5, A, RHO, DH, NU) == 0.0
    q = choked_orifice_flow(dp, 0.0, A, RHO, DH, NU, 1300.0, 0.0)  # saturated chamber: blocked
    assert np.all(q == 0.0)


def test_broadcasting_over_connections():
    area = np.linspace(0.0, 1e-5, 5)[:, None]
    dp = np.linspace(-1e6, 1e6, 7)[None, :]
    q = orifice_flow(dp, 0.0, area, RHO, 2e-3, NU)
    assert q.shape == (5, 7)
    assert q[3, 2] == orifice_flow(dp[0, 2], 0.0, area[3, 0], RHO, 2e-3, NU)


# --- sonic choking, Eqs 187-190 ----------------------------------------------------------------

def test_sound_speed():
    # C = sqrt(K/rho): 1.5 GPa oil at 850 kg/m^3 -> 1328.4 m/s
    assert sound_speed(1.5e9, 850.0) == pytest.approx(1328.4,  abs=0.05)
    assert sound_speed(0.0, 850.0) == 0.0


def test_choked_hard_min_is_eq190():
    # with sharpness = inf the flow is sign(dp) rho A min(v, C_up, C_dn) / rho exactly
    dp = np.array([1e3, 1e5, 1e6, 1e7, 2.5e7])
    c_up, c_dn = 1300.0, 40.0
    q_orif = orifice_flow(dp, 0.0, A, RHO, DH, NU)
    q = choked_orifice_flow(dp, 0.0, A, RHO, DH, NU, c_up, c_dn, sharpness=np.inf)
    v = np.abs(q_orif) / A                 # Bernoulli jet speed times c_q
    sonic = v > min(c_up, c_dn)
    assert sonic.any() and (~sonic).any()
    # Eq 190 compares mass flows: dp = 1e3 has a Bernoulli speed above C_min (1.53 > 1.5 m/s)
    # but c_q u below it, and is not choked
    c_lo = 1.5
    assert np.sqrt(2e3 / RHO) > c_lo > abs(q_orif[0]) / A
    assert choked_orifice_flow(1e3, 0.0, A, RHO, DH, NU, c_lo, c_up, sharpness=np.inf) == q_orif[0]
    assert np.allclose(q[sonic], RHO * A * min(c_up, c_dn) / RHO, rtol=1e-15, atol=0.0)
    assert np.array_equal(q[~sonic], q_orif[~sonic])
    # the limit uses the smaller speed whichever side is upstream (Figure 99)
    q_rev = choked_orifice_flow(0.0, dp, A, RHO, DH, NU, c_dn, c_up, sharpness=np.inf)
    assert np.array_equal(q_rev, -q)


@settings(max_examples=150, deadline=None)
@given(dp=st.floats(-1e8, 1e8), c1=st.floats(0.0, 2000.0), c2=st.floats(0.0, 2000.0),
       area=st.floats(0.0, 1e-4))
def test_choked_smooth_min_bounds(dp, c1, c2, area):
    # generalised mean of order -n: 3^(-1/n) hard <= smooth <= hard (closed-form bounds)
    n = 16.0
    hard = choked_orifice_flow(dp, 0.0, area, RHO, DH, NU, c1, c2, sharpness=np.inf)
    soft = choked_orifice_flow(dp, 0.0, area, RHO, DH, NU, c1, c2)
    assert abs(soft) <= abs(hard) * (1 + 1e-14)
    assert abs(soft) >= abs(hard) * 3.0 ** (-1 / n) * (1 - 1e-14)
    assert np.sign(soft) == np.sign(hard)
    # swapping the chambers is exact (the smooth minimum is symmetric in the two sound speeds)
    assert choked_orifice_flow(0.0, dp, area, RHO, DH, NU, c2, c1) == -soft


def test_choked_smooth_min_far_from_transition():
    # v <= r C_min -> |Q/Q_orif - 1| <= 2 r^n / n (Bernoulli's inequality), r = 0.5: 1.5e-6
    dp = np.logspace(-3, 4, 30)
    q_orif = orifice_flow(dp, 0.0, A, RHO, DH, NU)
    cmin = 2.0 * np.abs(q_orif).max() / A
    q = choked_orifice_flow(dp, 0.0, A, RHO, DH, NU, cmin, 3 * cmin)
    assert np.all(np.abs(q / q_orif - 1.0) <= 2 * 0.5 ** 16 / 16)
    # deep in the sonic regime (v >= C_min / r) the flow is A C_min within 2 r^n / n
    q = choked_orifice_flow(1e7, 0.0, A, RHO, DH, NU, 5.0, 50.0)
    assert q == pytest.approx(A * 5.0, rel=2 * (5.0 / 50.0) ** 16 / 16 + 1e-9)
    # smooth_min itself: equal arguments give min * 3^(-1/n)
    assert smooth_min(2.0, 2.0, 2.0, 16.0) == pytest.approx(2.0 * 3 ** (-1 / 16), rel=1e-15)


def test_choked_flow_smooth_in_dp_across_choking():
    # derivative of the smooth version is continuous through the sonic transition: finite
    # differences on a fine grid change by a small step between neighbours (the hard min jumps)
    c = 20.0
    dp = np.linspace(1e5, 6e5, 2001)
    q = choked_orifice_flow(dp, 0.0, A, RHO, DH, NU, c, 1300.0)
    d = np.diff(q) / np.diff(dp)
    assert np.max(np.abs(np.diff(d))) < 0.01 * np.max(np.abs(d))
    qh = choked_orifice_flow(dp, 0.0, A, RHO, DH, NU, c, 1300.0, sharpness=np.inf)
    dh = np.diff(qh) / np.diff(dp)
    assert np.max(np.abs(np.diff(dh))) > 0.3 * np.max(np.abs(dh))


# --- laminar gap, Eq 180 -----------------------------------------------------------------------

def _profile_flow(dp, h, length, width, u_wall, mu):
    # Simpson's rule over the plane Couette-Poiseuille profile u(y) = dp y (h - y)/(2 mu L) + U y/h,
    # exact (to rounding) because the profile is quadratic in y
    y = np.array([0.0, 0.5 * h, h])
    vel = dp * y * (h - y) / (2 * mu * length) + u_wall * y / h
    return width * h / 6.0 * (vel[0] + 4 * vel[1] + vel[2])


@pytest.mark.parametrize("dp,u_wall", [(1e7, 0.0), (0.0, 12.0), (2e6, 12.0), (-3e6, -5.0)])
def test_gap_flow_matches_velocity_profile(dp, u_wall):
    h, length, width, mu = 20e-6, 2e-3, 0.02, 0.04
    q = gap_flow(1e5 + dp, 1e5, h, length, width, u_wall, mu)
    assert q == pytest.approx(_profile_flow(dp, h, length, width, u_wall, mu), rel=1e-12)


def test_gap_flow_closed_forms():
    h, length, width, mu = 20e-6, 2e-3, 0.02, 0.04
    # pure Poiseuille b h^3 dp / (12 mu L) and pure Couette u h b / 2 (not u b / 2: Eq 180 erratum)
    assert gap_flow(1e7, 0.0, h, length, width, 0.0, mu) == pytest.approx(
        width * h ** 3 * 1e7 / (12 * mu * length), rel=1e-14)
    assert gap_flow(0.0, 0.0, h, length, width, 12.0, mu) == pytest.approx(12.0 * h * width / 2,
                                                                         rel=1e-14)
    assert gap_flow(0.0, 0.0, 2 * h, length, width, 12.0, mu) == pytest.approx(
        2 * gap_flow(0.0, 0.0, h, length, width, 12.0, mu), rel=1e-14)
    # zero and negative gaps are closed; sign conventions
    assert gap_flow(1e7, 0.0, 0.0, length, width, 12.0, mu) == 0.0
    assert gap_flow(1e7, 0.0, -1e-9, length, width, 12.0, mu) == 0.0
    assert gap_flow(1e5, 3e5, h, length, width, 7.0, mu) == -gap_flow(3e5, 1e5, h, length, width,
                                                                    -7.0, mu)


# --- hydraulic diameter and helical openings, Eqs 194-198 -------------------------------------

def test_hydraulic_diameter():
    s, hh = 1.5e-3, 20e-3
    assert hydraulic_diameter(s * hh, 2 * (s + hh)) == pytest.approx(2 * s * hh / (s + hh),
                                                                     rel=1e-15)
    r = 2e-3
    assert hydraulic_diameter(np.pi * r * r, 2 * np.pi * r) == pytest.approx(2 * r, rel=1e-15)
    assert np.all(hydraulic_diameter([0.0, 0.0, 1e-6, -1e-20], [0.0, 1e-2, 0.0, 1e-3]) == 0.0)
    # inconsistent data (perimeter below the isoperimetric minimum) is capped at the circle
    assert hydraulic_diameter(1e-6, 1e-300) == pytest.approx(2 * np.sqrt(1e-6 / np.pi), rel=1e-15)


def _grid(nz, height):
    return np.linspace(0.0, height, nz)


def test_spur_opening_is_rectangle():
    # Theta = 0: the segment is the same in every section: D_h = 2 s H / (s + H)
    s, height, nz = 1.2e-3, 18e-3, 11
    z = _grid(nz, height)
    p0 = np.zeros((nz, 2))
    p1 = np.tile([s * 0.6, s * 0.8], (nz, 1))
    area = helical_opening_area(z, np.full(nz, s))
    per = helical_opening_perimeter(z, p0, p1)
    assert area == pytest.approx(s * height, rel=1e-14)
    assert per == pytest.approx(2 * (s + height), rel=1e-14)
    assert hydraulic_diameter(area, per) == pytest.approx(2 * s * height / (s + height), rel=1e-14)


@pytest.mark.parametrize("direction", [(1.0, 0.0), (0.0, 1.0), (0.6, -0.8)])
def test_sheared_opening_is_parallelogram(direction):
    # the segment translates by t per unit z: the sides are straight, length H sqrt(1 + t^2);
    # along the segment (direction (1, 0)) the opening is a plane parallelogram of area s H:
    # D_h = 2 s H / (s + H sqrt(1 + t^2)). The polyline is exact for straight sides.
    s, height, t, nz = 1.2e-3, 18e-3, 0.35, 7
    z = _grid(nz, height)
    shift = t * z[:, None] * np.asarray(direction)
    p0 = shift
    p1 = shift + [s, 0.0]
    per = helical_opening_perimeter(z, p0, p1)
    assert per == pytest.approx(2 * s + 2 * height * np.sqrt(1 + t * t), rel=1e-14)
    dh = hydraulic_diameter(helical_opening_area(z, np.full(nz, s)), per)
    assert dh == pytest.approx(2 * s * height / (s + height * np.sqrt(1 + t * t)), rel=1e-14)


def test_helical_side_curves_converge():
    # end points on helices of radius R over a rotation w H: each side has length
    # H sqrt(1 + (R w)^2); the chord of a step is short by at most (w dz)^2 / 24 (relative)
    height, radius, w, nz = 20e-3, 10e-3, 30.0, 401
    z = _grid(nz, height)
    ang = w * z
    p0 = radius * np.stack([np.cos(ang), np.sin(ang)], axis=-1)
    p1 = (radius + 1e-3) * np.stack([np.cos(ang), np.sin(ang)], axis=-1)
    per = helical_opening_perimeter(z, p0, p1)
    exact = 2e-3 + height * (np.sqrt(1 + (radius * w) ** 2) + np.sqrt(1 + ((radius + 1e-3) * w) ** 2))
    dz = z[1] - z[0]
    assert per == pytest.approx(exact, rel=(w * dz) ** 2 / 24)
    assert per < exact
    # Eq 198 with a scalar r(z) = a z: L = H sqrt(1 + a^2)
    r = 0.4 * z[:, None]
    assert helical_opening_perimeter(z, r, r + 1e-3) == pytest.approx(
        2e-3 + 2 * height * np.sqrt(1 + 0.16), rel=1e-13)


def test_fully_sealed_part_is_excluded():
    # Figure 112: the opening closes at z_c and is sealed above; the sealed line (both end points
    # together) keeps moving. The open part is a right triangle with legs s0, z_c:
    # P = s0 + z_c + sqrt(s0^2 + z_c^2), A = s0 z_c / 2 (z_c on the grid: exact).
    s0, height, nz = 2e-3, 20e-3, 21
    z = _grid(nz, height)
    zc = z[8]
    s = np.clip(s0 * (1 - z / zc), 0.0, None)
    p0 = np.stack([np.where(z < zc, 0.0, 0.3 * (z - zc)), np.zeros(nz)], axis=-1)
    p1 = p0 + np.stack([s, np.zeros(nz)], axis=-1)
    per = helical_opening_perimeter(z, p0, p1)
    assert per == pytest.approx(s0 + zc + np.hypot(s0, zc), rel=1e-14)
    assert helical_opening_area(z, s) == pytest.approx(s0 * zc / 2, rel=1e-14)
    # fully sealed: zero perimeter and zero D_h, batch of openings broadcast over (..., nz)
    batch_p1 = np.stack([p1, p0])
    per2 = helical_opening_perimeter(z, p0, batch_p1)
    assert per2.shape == (2,) and per2[1] == 0.0 and per2[0] == per
    assert hydraulic_diameter(0.0, per2[1]) == 0.0


def test_section_phase_eq197():
    theta, height = 0.4, 0.02
    assert section_phase(1.0, 0.0, height, theta) == pytest.approx(1.0 + theta / 2)
    assert section_phase(1.0, height, height, theta) == pytest.approx(1.0 - theta / 2)
    assert section_phase(1.0, height / 2, height, theta) == 1.0


# --- tip leakage area, Eqs 192-193 -------------------------------------------------------------

def test_tip_area_spur_and_helical():
    h, height, ra, n = 25e-6, 20e-3, 18.755e-3, 12
    assert tip_leakage_area(h, height, ra, n, 0.0) == h * height
    cr = 1.0
    beta_a = np.arctan(2 * np.pi * ra * cr / (n * height))        # Eq 193 as printed
    assert tip_leakage_area(h, height, ra, n, cr) == pytest.approx(h * height / np.cos(beta_a),
                                                                   rel=1e-14)
    assert tip_helix_angle(ra, n, cr, height) == pytest.approx(beta_a, rel=1e-14)


def test_tip_helix_angle_matches_gear_geometry():
    # independent: tan(beta_a) = tan(beta_p) r_a / r_p for a helix of constant lead,
    # with Theta from Eq 60 (gearmodel.profiles.helical) and CR_helix from Eq 61
    # (gearmodel.meshing.helical)
    n, mt, beta_p, height = 12, 2.89e-3, np.radians(21.44), 20e-3
    rp, ra = n * mt / 2, n * mt / 2 + 1.1 * mt
    cr = helix_contact_ratio(helix_rotation(height, beta_p, n, mt), n)
    assert np.tan(tip_helix_angle(ra, n, cr, height)) == pytest.approx(np.tan(beta_p) * ra / rp,
                                                                       rel=1e-13)


def test_tip_area_profile():
    # a linear gap h0 + g z integrates exactly with the trapezoidal rule:
    # A = (h0 H + g H^2 / 2) / cos(beta_a)
    h0, g, height, ra, n, cr = 20e-6, 5e-4, 20e-3, 18e-3, 12, 0.7
    z = _grid(9, height)
    sec = 1 / np.cos(tip_helix_angle(ra, n, cr, height))
    hz = np.stack([h0 + g * z, np.full(9, h0), np.zeros(9)])
    a = tip_leakage_area_profile(z, hz, height, ra, n, cr)
    assert a[0] == pytest.approx((h0 * height + g * height ** 2 / 2) * sec, rel=1e-13)
    assert a[1] == pytest.approx(tip_leakage_area(h0, height, ra, n, cr), rel=1e-13)
    assert a[2] == 0.0
    assert tip_leakage_area_profile(z, h0 + 0 * z, height, ra, n, 0.0) == pytest.approx(
        h0 * height, rel=1e-14)


# --- radial gap of an eccentric gear (Figure 109) ---------------------------------------------

RT, CLEAR = 18.755e-3, 25e-6
RC = RT + CLEAR


def test_radial_gap_concentric():
    theta = np.linspace(0, 2 * np.pi, 37)
    for ref in ("casing", "gear"):
        assert np.allclose(radial_tip_gap(theta, RC, RT, 0.0, 0.0, reference=ref), CLEAR,
                           rtol=1e-12, atol=0.0)  # only the rounding of RC - RT


@pytest.mark.parametrize("theta0", [0.0, 1.0, -np.pi / 2, 2.5])
@pytest.mark.parametrize("ref", ["casing", "gear"])
def test_radial_gap_eccentric(theta0, ref):
    e = 15e-6
    ex, ey = e * np.cos(theta0), e * np.sin(theta0)
    gap = radial_tip_gap(np.array([theta0, theta0 + np.pi]), RC, RT, ex, ey, reference=ref)
    # exact along the eccentricity: only rounding (|e| ~ 1e-5 of R: absolute 1e-17 m) remains
    assert np.allclose(gap, [CLEAR - e, CLEAR + e], rtol=0.0, atol=1e-16)
    # elsewhere the first-order form c - e cos(theta - theta0) is within e^2 / (2 R) [1 + O(e^2/R^2)]
    # (the next term, e^4 / (8 R^3), is 6e-7 of the first at e / R = 8e-4: allow 1e-6)
    theta = np.linspace(0, 2 * np.pi, 73)
    gap = radial_tip_gap(theta, RC, RT, ex, ey, reference=ref)
    err = np.abs(gap - (CLEAR - e * np.cos(theta - theta0)))
    assert np.all(err <= e * e / (2 * RT) * (1 + 1e-6))
    assert err.max() > 0.99 * e * e / (2 * RC)   # and the second-order term is really there


@pytest.mark.parametrize("ref", ["casing", "gear"])
def test_radial_gap_exact_geometry(ref):
    # root find of the ray/circle intersection, independent of the closed form
    ex, ey = 9e-6, -17e-6
    centre = np.array([ex, ey])
    for theta in np.linspace(0.1, 6.2, 9):
        nvec = np.array([np.cos(theta), np.sin(theta)])
        if ref == "casing":  # from the casing centre, out to the tip circle, then the casing
            s = brentq(lambda s, n=nvec: np.linalg.norm(s * n - centre) - RT, RT / 2, 2 * RT,
                       xtol=1e-18, rtol=1e-15)
            expected = RC - s
        else:               # from the gear centre, out to the casing circle, minus the tip radius
            s = brentq(lambda s, n=nvec: np.linalg.norm(centre + s * n) - RC, RC / 2, 2 * RC,
                       xtol=1e-18, rtol=1e-15)
            expected = s - RT
        # brentq resolves s to ~1e-17 m (rtol 1e-15 of R); allow 1e-15 m on a 25 um gap
        assert radial_tip_gap(theta, RC, RT, ex, ey, reference=ref) == pytest.approx(expected,
                                                                                   abs=1e-15)


def test_radial_gap_contact_clips_to_zero():
    gap = radial_tip_gap(np.array([0.0, np.pi]), RC, RT, 40e-6, 0.0)
    assert gap[0] == 0.0 and gap[1] == pytest.approx(CLEAR + 40e-6, abs=1e-16)
    with pytest.raises(ValueError):
        radial_tip_gap(0.0, RC, RT, 0.0, 0.0, reference="bore")


# --- robustness: no NaN/inf and no floating-point error for closed and extreme connections ----

extreme = st.one_of(st.just(0.0), st.floats(-1e300, 1e300), st.floats(-1.0, 1.0))
nonneg = st.one_of(st.just(0.0), st.floats(0.0, 1.0), st.floats(0.0, 1e-12))


@settings(max_examples=300, deadline=None)
@given(p1=extreme, p2=st.one_of(st.just(0.0), st.floats(-1e300, 1e300)), area=nonneg, dh=nonneg,
       rho=st.floats(1e-3, 2000.0), nu=st.floats(1e-7, 1e-2), c1=st.floats(0.0, 2000.0),
       c2=st.floats(0.0, 2000.0), h=st.floats(-1e-3, 1e-3), u=st.floats(-100.0, 100.0))
def test_no_nan_no_warnings(p1, p2, area, dh, rho, nu, c1, c2, h, u):
    with np.errstate(**FP):
        out = [
            orifice_flow(p1, p2, area, rho, dh, nu),
            discharge_coefficient(p1 - p2, rho, dh, nu),
            choked_orifice_flow(p1, p2, area, rho, dh, nu, c1, c2),
            choked_orifice_flow(p1, p2, area, rho, dh, nu, c1, c2, sharpness=np.inf),
            # |dp| <= 2e10 Pa: physical pressures (h^3 dp / mu would overflow near 1e300)
            gap_flow(p1 * 1e-290, p2 * 1e-290, h, 1e-3, area, u, nu * rho),
            hydraulic_diameter(area, dh),
            orifice_conductance_laminar(area, rho, dh, nu),
            tip_leakage_area(h, 0.02, 0.018, 12, area),
            radial_tip_gap(p1, RC, RT, h * 1e-2, u * 1e-7),
            radial_tip_gap(p1, RC, RT, h * 1e-2, u * 1e-7, reference="gear"),
        ]
    assert all(np.all(np.isfinite(x)) for x in out)


def test_zero_openings_on_a_grid_no_warnings():
    z = _grid(5, 0.02)
    zeros = np.zeros((3, 5, 2))
    with np.errstate(**FP):
        per = helical_opening_perimeter(z, zeros, zeros)
        area = helical_opening_area(z, np.zeros((3, 5)))
        dh = hydraulic_diameter(area, per)
        q = orifice_flow(np.array([0.0, 1e7, -1e300]), 0.0, area, RHO, dh, NU)
        tip = tip_leakage_area_profile(z, np.zeros((3, 5)), 0.02, 0.018, 12, 1.0)
    assert np.all(per == 0) and np.all(dh == 0) and np.all(q == 0) and np.all(tip == 0)
