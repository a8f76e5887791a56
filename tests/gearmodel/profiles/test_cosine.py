"""Cosine-rack gears (Section 2.2.2, Eqs 42-57; Section 8.2, Eqs 307-308, Table 17;
ERRATA E21, E24-E26). Every check compares with a printed value, a closed form or a
limiting case computed here, not with the module's own formula for the same quantity."""

from __future__ import annotations

from importlib import resources

import numpy as np
import pytest
import yaml

from gearmodel.kinematics.analytic import flow_over_pitch as involute_flow_over_pitch
from gearmodel.profiles import cosine as cs

TABLE17 = {8: 5.233, 9: 4.588, 10: 4.074, 11: 3.655, 12: 3.308,
           13: 3.015, 14: 2.766, 15: 2.552, 16: 2.365, 17: 2.202}      # printed, per cent


def _circumradius(p0, p1, p2):
    """Radius of the circle through three points (independent curvature estimate)."""
    a, b, c = (np.linalg.norm(p1 - p0), np.linalg.norm(p2 - p1), np.linalg.norm(p2 - p0))
    cross = abs((p1 - p0)[0] * (p2 - p0)[1] - (p1 - p0)[1] * (p2 - p0)[0])
    return a * b * c / (2.0 * cross)


# ------------------------------------------------------------------------- Table 17 (Eq 308)

def test_table17_at_upper_beta_bound():
    z = np.array(sorted(TABLE17))
    beta = cs.beta_upper_bound(z)                # the optimum is at the Eq 49 bound (Sec 8.2)
    # the bound is the Eq 49 equality, checked here on the printed inequality itself
    assert np.allclose(4 * beta ** 3, z / 2 + beta, rtol=1e-14, atol=0)
    of = 100 * cs.non_uniformity(z, beta, n=720)
    printed = np.array([TABLE17[k] for k in z])
    # printed to 4 significant digits: rounding alone allows 0.0005/2.202 = 2.3e-4
    assert np.all(np.abs(of / printed - 1) < 1e-3), of


def test_grid_flow_matches_quadrature():
    # time-grid root finding (all contacts, nearest) against the hand-over closed form
    z = np.array([8, 11, 14, 17, 25])
    beta = np.array([1.08, 1.15, 1.2, 1.3, 1.4])
    mean_q, delta_q, of_q = cs.flow_statistics_quadrature(z, beta)
    _, q = cs.flow_over_pitch(z, beta, n=720)
    assert np.allclose(q.max(-1) - q.min(-1), delta_q, rtol=1e-12)   # extrema are grid nodes
    assert np.allclose(q.mean(-1), mean_q, rtol=1e-6)                # O(n^-2) trapezoid error
    assert np.allclose(cs.non_uniformity(z, beta), of_q, rtol=1e-6)


@pytest.mark.parametrize("z", [8, 12, 17])
def test_optimum_is_the_upper_bound(z):
    # Section 8.2: "maximum beta always gives the minimum flow non-uniformity"
    beta = np.linspace(cs.beta_lower_bound(), cs.beta_upper_bound(z), 9)
    of = cs.non_uniformity(z, beta, n=360)
    assert np.all(np.diff(of) < 0)


def test_flow_maximum_is_bonacini_at_pitch_point():
    # u = 0 when a contact is at the pitch point (angle 0): Q = r_a^2 - r_p^2 (Eq 307)
    z, beta = 13, 1.2
    ang, q = cs.flow_over_pitch(z, beta, n=400)
    ra, rp = z / 2 + beta, z / 2
    assert q[0] == pytest.approx(ra ** 2 - rp ** 2, rel=1e-15)
    assert q[200] == pytest.approx(ra ** 2 - rp ** 2, rel=1e-14)      # other flank, pi/N
    assert ang[200] == pytest.approx(np.pi / z)


# ------------------------------------------------------------------------- bounds of beta

def test_lower_bound_eq57_rounds_to_1_07277():
    b = cs.beta_lower_bound()
    assert round(b, 5) == 1.07277                      # E25; the printed 1.07278 is off by one
    assert abs(b - 1.0727696) < 5e-8


@pytest.mark.parametrize("z", [8, 13])
def test_lower_bound_is_figure30_contact_loss(z):
    # Figure 30: with the coast contact (theta = pi) at the pitch point (phase pi), a drive
    # contact on the branch through theta = 0 exists only for beta >= the Eq 57 bound
    b0 = cs.beta_lower_bound()
    for beta, exists in [(b0 - 1e-4, False), (b0 + 1e-4, True)]:
        theta = cs.contact_parameters(z, beta, np.array([np.pi / z]))[0]
        drive = theta[0]                                         # branch [-theta1*, theta1*]
        assert np.any(np.isfinite(drive)) == exists
        assert np.any(np.isclose(theta, np.pi, atol=1e-12))      # the coast contact itself


def test_no_admissible_design_below_eight_teeth():
    # Eq 49 bound below Eq 57 bound for z <= 7 (consistent with Table 17 starting at z = 8)
    assert cs.beta_upper_bound(7) < cs.beta_lower_bound() < cs.beta_upper_bound(8)


# ------------------------------------------------------------------------- curvature, cusp

@pytest.mark.parametrize("beta", [0.9, 1.1, 1.35])
def test_eq48_meshing_curve_tip_curvature(beta):
    h = 1e-4
    p = cs.meshing_curve(10, beta, np.pi / 2 + np.array([-h, 0.0, h]))
    r3 = _circumradius(*p)
    assert r3 == pytest.approx(4 * beta ** 3, rel=1e-6)               # Eq 48
    assert cs.meshing_curve_curvature_radius(beta, np.pi / 2) == pytest.approx(r3, rel=1e-6)
    # Eq 47 as printed (with E24's squared denominator) is the reciprocal, the curvature
    m1, m2 = 2 * beta ** 2 + 0j, -1j * beta
    printed = abs((np.conj(m1) * m2).imag) / abs(m1) ** 3
    assert printed == pytest.approx(1 / r3, rel=1e-6)


@pytest.mark.parametrize("z", [8, 10, 14, 17])
def test_cusp_at_eq49_limit(z):
    h = 1e-6

    def tip_speed(beta):     # finite-difference dw/dtheta at the tip, along the tip tangent
        w = cs.profile_complex(z, beta, np.pi / 2 + np.array([-h, h]))
        tangent = np.exp(-1j * np.pi / (2 * z))           # clockwise unit tangent at the tip
        return ((w[1] - w[0]) / (2 * h) * np.conj(tangent)).real

    bmax = cs.beta_upper_bound(z)
    # closed form derived from Eq 44 (E24): dw/dtheta at the tip = (N/2 + beta - 4 beta^3)/N
    for beta in [1.0, 0.5 * (1.0 + bmax), bmax, bmax + 0.05]:
        assert tip_speed(beta) == pytest.approx((z / 2 + beta - 4 * beta ** 3) / z, abs=1e-8)
    assert abs(tip_speed(bmax)) < 1e-8                              # cusp exactly at the limit
    assert abs(cs.profile_curvature_radius(z, bmax, np.pi / 2)) < 1e-9
    assert cs.profile_curvature_radius(z, bmax - 0.01, np.pi / 2) > 0          # rounded tip
    assert tip_speed(bmax + 0.01) < 0                        # tip runs backwards: swallowtail
    # below the bound the tip is the farthest point; beyond it the flanks cross before the tip
    assert cs.tip_parameter(z, bmax) == np.pi / 2
    assert cs.tip_parameter(z, bmax + 0.01) < np.pi / 2


# ------------------------------------------------------------------------- meshing condition

@pytest.mark.parametrize("z, beta", [(8, 1.08), (12, 1.2), (17, 1.35), (30, 1.5)])
def test_generated_profile_meshes_with_rack(z, beta):
    theta = np.linspace(0.0, 2 * np.pi, 241)[1:-1]
    theta = theta[np.abs(np.sin(theta)) > 1e-3]                 # skip P itself (u = 0)
    h = 1e-4
    phi = cs.gear_rotation(z, beta, theta)
    # gear turned to the rack position of each theta: the point must be on the rack ...
    w = cs.profile_complex(z, beta, theta) * np.exp(-1j * phi)
    s = cs.rack_position(beta, theta)
    rack = cs.rack_points(z, beta, theta, shift=s)
    assert np.allclose(w.real, rack[:, 0], atol=1e-12) and np.allclose(w.imag, rack[:, 1], atol=1e-12)
    # ... with the gear tangent (5-point finite difference of the points; near the tip of
    # designs close to Eq 49 |w'| is small) along the rack tangent ...
    def f(t):
        return cs.profile_complex(z, beta, t)

    tg = 8 * (f(theta + h) - f(theta - h)) - (f(theta + 2 * h) - f(theta - 2 * h))
    tg = tg * np.exp(-1j * phi) / np.abs(tg)
    rt = (1 + 2j * beta * np.cos(theta)) / np.abs(1 + 2j * beta * np.cos(theta))
    # (the stencil's round-off grows like eps/(h |w'|); (17, 1.35) is 3e-4 below the Eq 49
    # bound, where |w'| at the tip is ~2e-4, hence 1e-7 rather than machine precision)
    assert np.max(np.abs((tg * np.conj(rt)).imag)) < 1e-7
    # ... and the common normal through the pitch point: (C - P) . tangent = 0
    cp = w - 1j * z / 2
    assert np.max(np.abs((cp * np.conj(tg)).real) / np.abs(cp)) < 1e-7


@pytest.mark.parametrize("z, beta", [(10, 1.1), (16, 1.3)])
def test_generated_gear_never_penetrates_rack(z, beta):
    # envelope: at every rack shift the whole gear lies on the gear side of the rack curve
    pts = cs.gear_points(z, beta, n_per_tooth=400)
    w = pts[:, 0] + 1j * pts[:, 1]
    for s in np.linspace(-np.pi / 2, np.pi / 2, 37):
        g = w * np.exp(-1j * (2 * s / z + np.pi / (2 * z)))      # undo the drawing rotation
        gap = z / 2 + beta * np.sin(2 * (g.real - s)) - g.imag
        assert gap.min() > -1e-9


# ------------------------------------------------------------------------- pressure angle

@pytest.mark.parametrize("beta", [1.08, 1.2, 1.35])
def test_pressure_angles_eq50_eq51(beta):
    theta = np.array([0.05, 0.3, 0.6, 2.0, 2.9])
    p = cs.meshing_curve(10, beta, theta)
    # the line of action from P to the contact point, against the pitch-line tangent
    ang = np.arctan(np.abs((p[:, 1] - 5.0) / p[:, 0]))
    assert np.allclose(cs.pressure_angle(beta, theta), ang, rtol=1e-12)
    # Eq 50: the meshing-curve tangent at the pitch point
    d = np.diff(cs.meshing_curve(10, beta, np.array([-1e-6, 1e-6])), axis=0)[0]
    assert cs.equivalent_pressure_angle(beta) == pytest.approx(np.arctan(abs(d[1] / d[0])), rel=1e-9)


@pytest.mark.parametrize("z, beta", [(8, 1.08), (10, 1.15), (12, 1.2), (17, 1.35)])
def test_flow_close_to_equivalent_involute(z, beta):
    # Figure 206: involute dual-flank pair, same z, m, r_a, alpha = atan(1/(2 beta)), at the
    # same (standard) pitch radius z/2. Tolerance: 1 % of the peak-to-peak delta. Near P the
    # meshing curve is tangent to the involute line of action, so u agrees to first order in
    # the rotation; the pressure angle has changed by < 1 deg at the hand-over (Eq 51 at
    # theta*, Figure 28), which moves u^2 by ~0.5 % of delta at most for beta >= 1.07277.
    alpha = cs.equivalent_pressure_angle(beta)
    ang, q = cs.flow_over_pitch(z, beta, n=720)
    ang_i, q_i = involute_flow_over_pitch(z / 2 + beta, z / 2, alpha, alpha, z, True, n=720)
    assert np.allclose(ang, ang_i, atol=1e-14)
    delta_i = q_i.max() - q_i.min()
    assert delta_i == pytest.approx((np.pi * np.cos(alpha)) ** 2 / 16, rel=1e-12)   # gamma^2/16
    assert np.max(np.abs(q - q_i)) < 0.01 * delta_i
    assert np.degrees(cs.pressure_angle(beta, cs.handover_parameter(beta)) - alpha) < 1.0


# ------------------------------------------------------------------------- Figure 205 design

def test_figure205_design_builds():
    ref = resources.files("gearmodel") / "data" / "designs" / "cosine-z10.yaml"
    d = yaml.safe_load(ref.read_text(encoding="utf-8"))
    assert d == {"name": "cosine-z10", "source": "Figure 205", "family": "cosine",
                 "teeth": 10, "beta": 1.2, "module_mm": 1.0}
    z, beta = d["teeth"], d["beta"]
    # printed numbers in Eq 49: 4 beta^3 = 6.912 > N/2 + beta = 6.2, so Figure 205 is beyond
    # the singularity bound; it still builds, with the swallowtail cut away at the tip
    assert not cs.is_admissible(z, beta)
    assert cs.singularity_margin(z, beta) == pytest.approx(6.2 - 6.912, rel=1e-12)
    tooth = cs.tooth_points(z, beta, n=801)
    gear = cs.gear_points(z, beta, n_per_tooth=200) * d["module_mm"]
    assert tooth.shape == (801, 2) and gear.shape == (2000, 2) and np.all(np.isfinite(gear))
    # tooth symmetric about its centreline (+y), root N/2 - beta at both ends
    assert np.allclose(tooth[::-1] * [-1, 1], tooth, atol=1e-12)
    assert np.hypot(*tooth[0]) == pytest.approx(z / 2 - beta, rel=1e-14)
    r = np.hypot(gear[:, 0], gear[:, 1])
    rt = cs.tip_radius(z, beta)
    assert z / 2 - beta - 1e-12 <= r.min() and r.max() <= rt + 1e-12 and rt < z / 2 + beta
    # the trimmed tip is where the flanks cross on the centreline
    assert abs(tooth[400, 0]) < 1e-12 and tooth[400, 1] == pytest.approx(rt, rel=1e-12)
    _, q = cs.flow_over_pitch(z, beta)
    assert q.max() == pytest.approx(rt ** 2 - (z / 2) ** 2, rel=1e-14)
    assert 0 < cs.non_uniformity(z, beta) < cs.non_uniformity(z, cs.beta_upper_bound(z))


def test_gear_outline_closes_and_is_periodic():
    z, beta = 12, 1.2
    n = 150
    g = cs.gear_points(z, beta, n_per_tooth=n)
    w = g[:, 0] + 1j * g[:, 1]
    # tooth k+1 is tooth k turned by -2 pi/N; the outline closes on itself
    assert np.allclose(w[n:2 * n], w[:n] * np.exp(-2j * np.pi / z), atol=1e-12)
    step = np.abs(np.diff(np.r_[w, w[:1]]))
    assert step.max() < 5 * np.median(step)
