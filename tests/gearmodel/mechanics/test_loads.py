"""Radial load allocation and rigid-body micro-motion (Section 5.8.2, Eqs 243-247; ERRATA E36)."""

from __future__ import annotations

import numpy as np
import pytest

from gearmodel.mechanics.loads import (
    bearing_loads,
    bearing_span,
    eccentric_position,
    rigid_body_motion,
)

H, LB, LT = 0.020, 0.006, 0.009   # unequal on purpose: Eq 247 as printed assumes nothing else


def _moment_of_bearing_loads(bottom, top, h, lb, lt):
    """sum r_j x F_j about the gear centre, with np.cross in 3-D (independent of the solution)."""
    rb = np.array([0.0, 0.0, -(h / 2 + lb)])
    rt = np.array([0.0, 0.0, h / 2 + lt])
    fb = np.stack([bottom[0], bottom[1], np.zeros_like(bottom[0])], axis=-1)
    ft = np.stack([top[0], top[1], np.zeros_like(top[0])], axis=-1)
    return np.cross(rb, fb) + np.cross(rt, ft)


def test_pure_moment_gives_equal_and_opposite_loads_with_the_right_sign():
    # M_x > 0 turns the +z end of the axis toward -y (right-hand rule): the gear pushes the top
    # bearing to -y and the bottom one to +y
    bottom, top = bearing_loads((0.0, 0.0, 0.0), (10.0, 0.0, 0.0), H, LB, LT)
    span = H + LB + LT
    assert bottom[1] == pytest.approx(10.0 / span, rel=1e-15) and top[1] == -bottom[1]
    assert bottom[0] == 0.0 and top[0] == 0.0
    # M_y > 0 turns the +z end toward +x
    bottom, top = bearing_loads((0.0, 0.0, 0.0), (0.0, 10.0, 0.0), H, LB, LT)
    assert top[0] == pytest.approx(10.0 / span, rel=1e-15) and bottom[0] == -top[0]
    assert bottom[1] == 0.0 and top[1] == 0.0


def test_force_at_mid_face_splits_equally_and_at_a_face_by_the_lever_rule():
    bottom, top = bearing_loads((3.0, -4.0, 7.0), (0.0, 0.0, 5.0), H, LB, LB)
    assert bottom == pytest.approx((1.5, -2.0), rel=1e-15)
    assert top == pytest.approx((1.5, -2.0), rel=1e-15)
    # a force (fx, fy) applied on the top face axis point (z' = +H/2): M = r x F
    f = np.array([3.0, -4.0, 0.0])
    m = np.cross([0.0, 0.0, H / 2], f)
    bottom, top = bearing_loads(f, m, H, LB, LT)
    span = H + LB + LT
    # lever rule: the share of the top bearing is (distance load-bottom bearing) / span
    share_top = (H + LB) / span
    assert top == pytest.approx(tuple(f[:2] * share_top), rel=1e-14)
    assert bottom == pytest.approx(tuple(f[:2] * (1 - share_top)), rel=1e-14)


def test_random_loads_satisfy_static_equilibrium_vectorized():
    rng = np.random.default_rng(7)
    n = 1000
    F = rng.normal(0, 1e3, (3, n))
    M = rng.normal(0, 10.0, (3, n))
    bottom, top = bearing_loads(F, M, H, LB, LT)
    assert bottom[0].shape == (n,)
    np.testing.assert_allclose(bottom[0] + top[0], F[0], rtol=0, atol=1e-10)
    np.testing.assert_allclose(bottom[1] + top[1], F[1], rtol=0, atol=1e-10)
    mom = _moment_of_bearing_loads(bottom, top, H, LB, LT)
    np.testing.assert_allclose(mom[:, 0], M[0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(mom[:, 1], M[1], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(mom[:, 2], 0.0)


def test_eq245_printed_rows_hold_with_bearing_1_at_the_bottom():
    rng = np.random.default_rng(8)
    F, M = rng.normal(0, 1e3, 3), rng.normal(0, 10.0, 3)
    (f1x, f1y), (f2x, f2y) = bearing_loads(F, M, H, LB, LT)
    assert -f1x * (H / 2 + LB) + f2x * (H / 2 + LT) == pytest.approx(M[1], rel=1e-12)
    assert f1y * (H / 2 + LB) - f2y * (H / 2 + LT) == pytest.approx(M[0], rel=1e-12)


def test_rigid_body_round_trip_translation_and_tilt():
    rng = np.random.default_rng(11)
    n = 500
    d = rng.normal(0, 5e-6, (2, n))
    th = rng.normal(0, 1e-4, (2, n))                # dtheta_x, dtheta_y
    rate_d = rng.normal(0, 1e-3, (2, n))
    rate_th = rng.normal(0, 1e-2, (2, n))

    def axis_point(zp, dd, tt):
        # small rotation (tx, ty, 0) x (0, 0, z') plus translation
        rot = np.cross(np.stack([tt[0], tt[1], np.zeros(n)], -1), [0.0, 0.0, zp])
        return dd[0] + rot[:, 0], dd[1] + rot[:, 1]

    zb, zt = -(H / 2 + LB), H / 2 + LT
    eb, et = axis_point(zb, d, th), axis_point(zt, d, th)
    vb, vt = axis_point(zb, rate_d, rate_th), axis_point(zt, rate_d, rate_th)
    pos, rate = rigid_body_motion(eb, et, vb, vt, H, LB, LT)
    for got, want in zip(pos, (d[0], d[1], th[0], th[1])):
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-20)
    for got, want in zip(rate, (rate_d[0], rate_d[1], rate_th[0], rate_th[1])):
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-16)
    # Eq 247 as printed (divide by H) would overstate the tilt by the span ratio
    assert bearing_span(H, LB, LT) / H == pytest.approx(1.75)
    # the axis offset at each section: centre at mid-face, journals at the load centres
    z = np.array([-LB, 0.0, H / 2, H, H + LT])[:, None]
    x, y = eccentric_position(z, eb, et, H, LB, LT)
    np.testing.assert_allclose(x[2], d[0], rtol=1e-12, atol=1e-20)
    np.testing.assert_allclose(x[0], eb[0], rtol=1e-12, atol=1e-20)
    np.testing.assert_allclose(y[4], et[1], rtol=1e-12, atol=1e-20)
    for k, zz in enumerate(z[:, 0]):
        want = axis_point(zz - H / 2, d, th)
        np.testing.assert_allclose(x[k], want[0], rtol=1e-10, atol=1e-18)
        np.testing.assert_allclose(y[k], want[1], rtol=1e-10, atol=1e-18)


def test_tilt_sign_matches_eq218_gap_on_the_top_face():
    # Eq 218, top surface (delta = -1): h = h0 - (dtheta_x y - dtheta_y x). A top-face point at
    # (0, y0, H/2) rises by (dtheta x r)_z = dtheta_x y0 and closes the top gap.
    eb, et = (0.0, 1e-6), (0.0, -1e-6)            # top journal to -y: dtheta_x > 0
    (dx, dy, tx, ty), _ = rigid_body_motion(eb, et, (0, 0), (0, 0), H, LB, LT)
    assert tx > 0 and ty == 0.0 and dx == 0.0
    assert dy == pytest.approx(1e-6 * (1 - 2 * (H / 2 + LB) / (H + LB + LT)), rel=1e-12)
    y0 = 5e-3
    rise = np.cross([tx, ty, 0.0], [0.0, y0, H / 2])[2]
    assert rise == pytest.approx(tx * y0, rel=1e-15) and rise > 0


def test_contact_force_feeds_bearing_loads():
    # the interfaces chain: a spur contact force on the driven gear (line at mid-face) splits
    # equally between equal bearings, and the reactions plus the load sum to zero
    from gearmodel.mechanics.contact import contact_force, contact_lines

    rb, n_teeth = 0.01, 12
    cl = contact_lines(np.linspace(0, 0.5, 7), 0.0, 0.0, rb, 1.4 * 2 * np.pi * rb / n_teeth,
                       n_teeth, H)
    cf = contact_force(np.full(7, 12.0), cl, rb, rb, 2.2 * rb, H)
    bottom, top = bearing_loads(cf.force_driven, cf.moment_driven, H, LB, LB)
    np.testing.assert_allclose(bottom[0], 0.5 * cf.force_driven[0], rtol=1e-14)
    np.testing.assert_allclose(top[1], 0.5 * cf.force_driven[1], rtol=1e-14)
