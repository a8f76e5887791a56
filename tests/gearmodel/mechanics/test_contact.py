"""Contact forces of involute spur and helical gears (Section 5.7.3, Eqs 223-239; ERRATA E34, E37)."""

from __future__ import annotations

import numpy as np
import pytest

from gearmodel.mechanics.contact import (
    DEFAULT_SINGLE_STIFFNESS,
    contact_force,
    contact_lines,
    correction_force,
    correction_loads,
    working_geometry,
)

N = 12
RB1 = 0.0105          # driver base radius [m]
RB2 = 0.0125          # driven (unequal on purpose)
A = (RB1 + RB2) / np.cos(np.radians(24.0))    # working transverse pressure angle 24 deg
H = 0.018
PB = 2 * np.pi * RB1 / N
DELTA = 0.137


def _lines(cr_p, cr_h, phi):
    theta = cr_h * 2 * np.pi / N                                   # Eq 61
    return contact_lines(phi, DELTA, theta, RB1, cr_p * PB, N, H), theta


def _brute_force_length(phi, cr_p, theta, nz=4000):
    """Direct geometric count: at each axial slice, the contact points inside |u| <= L/2."""
    half = 0.5 * cr_p * PB
    tan_b = theta * RB1 / H
    z = (np.arange(nz) + 0.5) * H / nz
    k = np.arange(-8, 9)                       # |k| p_b beyond the widest window (4 pitches)
    u = ((np.asarray(phi)[:, None, None] - DELTA) * RB1 + k[None, None, :] * PB
         + ((z - H / 2) * tan_b)[None, :, None])
    inside = (u >= -half) & (u < half)
    total = inside.sum(axis=(1, 2)) * (H / nz) / np.cos(np.arctan(tan_b))
    lines = np.any(inside, axis=1).sum(axis=-1)
    return total, lines


CASES = [  # (CR_p, CR_helix, expected set of simultaneous lines)
    (1.4, 0.0, {1, 2}),        # spur
    (1.3, 0.5, {1, 2}),        # helical, window 1.8 base pitches
    (1.2, 1.5, {2, 3}),        # window 2.7 pitches
    (2.4, 0.0, {2, 3}),        # high-contact-ratio spur
    (1.1, 2.5, {3, 4}),        # CR_helix > CR_p (the green line of Figure 120)
]


@pytest.mark.parametrize("cr_p, cr_h, expected", CASES)
def test_line_lengths_against_direct_geometric_count(cr_p, cr_h, expected):
    phi = np.linspace(0.0, 2 * np.pi / N, 97)             # one base pitch
    cl, theta = _lines(cr_p, cr_h, phi)
    total = cl.length.sum(axis=-1)
    brute, n_brute = _brute_force_length(phi, cr_p, theta)
    # midpoint slices: each line end is off by at most one slice
    tol = 2 * max(expected) * (H / 4000) / np.cos(cl.base_helix_angle)
    assert np.max(np.abs(total - brute)) <= tol
    n_lines = (cl.length > 0).sum(axis=-1)
    assert set(n_lines.tolist()) == expected
    assert set(n_brute.tolist()) == expected
    # time average over a base pitch: CR_p H / cos(beta_b) (every slice sees CR_p contacts)
    phi_f = np.linspace(0.0, 2 * np.pi / N, 4001)[:-1]
    mean = _lines(cr_p, cr_h, phi_f)[0].length.sum(axis=-1).mean()
    want = cr_p * H / np.cos(cl.base_helix_angle)
    assert mean == pytest.approx(want, rel=2e-3 if cr_h == 0 else 1e-6)


def test_ends_follow_eq231_and_length_eq229_and_centroid_e34():
    phi = np.linspace(-0.3, 0.6, 301)
    cl, theta = _lines(1.3, 0.8, phi)
    big_l = 1.3 * PB
    # the pair with u_mid = (phi - delta) r_b is Eq 231 literally
    k0 = np.argmin(np.abs(cl.u_mid - ((phi - DELTA) * RB1)[:, None]), axis=-1)
    pick = lambda arr: np.take_along_axis(arr, k0[:, None], -1)[:, 0]
    u1 = np.minimum(np.maximum((phi - DELTA - theta / 2) * RB1, -big_l / 2), big_l / 2)
    u2 = np.minimum(np.maximum((phi - DELTA + theta / 2) * RB1, -big_l / 2), big_l / 2)
    np.testing.assert_allclose(pick(cl.u1), u1, rtol=0, atol=1e-15)
    np.testing.assert_allclose(pick(cl.u2), u2, rtol=0, atol=1e-15)
    beta_b = np.arctan(theta * RB1 / H)                                 # Eq 224
    assert cl.base_helix_angle == pytest.approx(beta_b, rel=1e-15)
    np.testing.assert_allclose(cl.length, np.abs(cl.u1 - cl.u2) / np.sin(beta_b), rtol=1e-12,
                               atol=1e-15)
    # the centroid lies on the contact line through p_mid inclined at beta_b (E34)
    on = cl.length > 0
    assert on.sum() > 300
    np.testing.assert_allclose(cl.u_c[on], (cl.u_mid + (cl.z_c - H / 2) * np.tan(beta_b))[on],
                               rtol=0, atol=1e-15)
    assert np.all((cl.z1 >= 0) & (cl.z2 <= H) & (cl.z1 <= cl.z2))


def test_line_of_action_frame_touches_both_base_circles():
    alpha, rw1 = working_geometry(RB1, RB2, A)
    assert alpha == pytest.approx(np.radians(24.0), rel=1e-14)
    eu = np.array([np.sin(alpha), -np.cos(alpha)])
    p = np.array([rw1, 0.0])
    t1 = p - rw1 * np.sin(alpha) * eu             # tangency with the driver's base circle
    t2 = p + (A - rw1) * np.sin(alpha) * eu       # with the driven gear's
    assert np.hypot(*t1) == pytest.approx(RB1, rel=1e-14) and t1[1] > 0   # outlet side
    assert np.hypot(*(t2 - [A, 0.0])) == pytest.approx(RB2, rel=1e-14) and t2[1] < 0
    assert abs(np.dot(t1, eu)) < 1e-16 and abs(np.dot(t2 - [A, 0.0], eu)) < 1e-16


@pytest.mark.parametrize("cr_p, cr_h", [(1.4, 0.0), (1.3, 0.5), (1.2, 1.5), (1.1, 2.5)])
def test_torque_balance_and_action_reaction(cr_p, cr_h):
    rng = np.random.default_rng(5)
    phi = rng.uniform(-1, 1, 400)
    torque = rng.uniform(0.5, 80.0, 400)
    cl, _ = _lines(cr_p, cr_h, phi)
    cf = contact_force(torque, cl, RB1, RB2, A, H)
    # driven gear: contact moment balances the driven (load) torque exactly
    np.testing.assert_allclose(cf.moment_driven[2], torque, rtol=1e-13)
    # driver: reaction torque r_b1 / r_b2 of it, counter-clockwise (against its rotation)
    np.testing.assert_allclose(cf.moment_driver[2], torque * RB1 / RB2, rtol=1e-13)
    for f1, f2 in zip(cf.force_driver, cf.force_driven):
        np.testing.assert_array_equal(f1, -f2)
    # moments about one common point (the origin) are equal and opposite too
    f1 = np.stack(cf.force_driver, -1)
    f2 = np.stack(cf.force_driven, -1)
    m1 = np.stack(cf.moment_driver, -1) + np.cross([0.0, 0.0, H / 2], f1)
    m2 = np.stack(cf.moment_driven, -1) + np.cross([A, 0.0, H / 2], f2)
    scale = np.max(np.abs(m1))
    assert np.max(np.abs(m1 + m2)) < 1e-13 * scale
    # the line forces add up to F_c and share it in proportion to length (Eq 235)
    np.testing.assert_allclose(cf.line_force.sum(-1), cf.total, rtol=1e-13)
    np.testing.assert_allclose(cf.line_force * cl.length.sum(-1, keepdims=True),
                               cf.total[:, None] * cl.length, rtol=1e-12, atol=1e-12)


def test_axial_component_eq258_and_eq259():
    phi = np.linspace(0, 1, 50)
    torque = np.full(50, 20.0)
    for cr_h in (0.5, -0.5, 1.7):
        cl, theta = _lines(1.3, cr_h, phi)
        cf = contact_force(torque, cl, RB1, RB2, A, H)
        beta_b = np.arctan(theta * RB1 / H)
        f_u = torque / RB2                                                  # Eq 257
        np.testing.assert_allclose(cf.force_driver[2], f_u * np.tan(beta_b), rtol=1e-13)  # Eq 258
        # Eq 259 for the driven gear: F_z = T Theta_2 / H, Theta_2 = Theta r_b1 / r_b2
        np.testing.assert_allclose(-cf.force_driven[2], torque * theta * RB1 / RB2 / H,
                                   rtol=1e-13)
        # transverse part: magnitude F_u along the line of action
        np.testing.assert_allclose(np.hypot(cf.force_driven[0], cf.force_driven[1]), f_u,
                                   rtol=1e-13)


def test_single_full_helical_line_at_the_pitch_point_moment():
    # window wider than the line: one complete line centred on P at mid-face; its moment about
    # the driver's centre is (r_w1, 0, 0) x F = (0, -r_w1 F_z, r_w1 F_y)
    theta = 0.3 * 2 * np.pi / N
    cl = contact_lines(DELTA, DELTA, theta, RB1, 0.99 * PB, N, H)
    assert np.count_nonzero(cl.length) == 1
    cf = contact_force(10.0, cl, RB1, RB2, A, H)
    _, rw1 = working_geometry(RB1, RB2, A)
    assert cf.moment_driver[0] == pytest.approx(0.0, abs=1e-15)
    assert cf.moment_driver[1] == pytest.approx(-rw1 * cf.force_driver[2], rel=1e-13)
    assert cf.moment_driver[1] != 0.0


def test_spur_limit():
    phi = np.linspace(0, 2 * np.pi / N, 200)
    cl, _ = _lines(1.4, 0.0, phi)
    assert cl.base_helix_angle == 0.0
    on = cl.length > 0
    np.testing.assert_array_equal(cl.length[on], H)
    np.testing.assert_array_equal(cl.z_c[on], H / 2)
    cf = contact_force(np.full(200, 15.0), cl, RB1, RB2, A, H)
    np.testing.assert_array_equal(cf.force_driven[2], 0.0)
    for m in (cf.moment_driver, cf.moment_driven):
        assert np.max(np.abs(m[0])) < 1e-15 and np.max(np.abs(m[1])) < 1e-15
    # F_c = T / r_b2 for spur gears (Eq 226 with beta_b = 0)
    np.testing.assert_allclose(cf.total, 15.0 / RB2, rtol=1e-15)
    # a negative torque (coast-flank contact, not modelled) gives no drive-flank force
    assert contact_force(-1.0, _lines(1.4, 0.0, 0.0)[0], RB1, RB2, A, H).total == 0.0


def test_correction_force_zero_outside_penetration_and_linear_inside():
    i_df = 0.0300
    i = i_df + np.linspace(-20e-6, 20e-6, 41)
    top, bottom = correction_force(i, i_df + 5e-6, i_df, face_width=H)
    k_end = DEFAULT_SINGLE_STIFFNESS * H / 2
    assert DEFAULT_SINGLE_STIFFNESS == pytest.approx(14.0 / (1e-3 * 1e-6), rel=1e-15)  # N/(mm um)
    np.testing.assert_array_equal(top[i >= i_df], 0.0)
    np.testing.assert_allclose(top[i < i_df], k_end * (i_df - i[i < i_df]), rtol=1e-9)
    np.testing.assert_array_equal(bottom, 0.0)           # bottom end not penetrating
    # uniform penetration of both ends: the distributed-bed total c' H d
    t, b = correction_force(i_df - 2e-6, i_df - 2e-6, i_df, 1e10, H)
    assert t + b == pytest.approx(1e10 * H * 2e-6, rel=1e-9)
    with pytest.raises(TypeError):
        correction_force(i_df, i_df, i_df)


def test_correction_loads_push_apart_and_moment_from_end_points():
    n = np.array([np.cos(0.01), np.sin(0.01)])
    f1, m1, f2, m2 = correction_loads(300.0, 100.0, n[0], n[1], H)
    assert f2[0] == pytest.approx(400.0 * n[0]) and f1[0] == -f2[0] and f2[2] == 0.0
    want = (np.cross([0.0, 0.0, H / 2], [300.0 * n[0], 300.0 * n[1], 0.0])
            + np.cross([0.0, 0.0, -H / 2], [100.0 * n[0], 100.0 * n[1], 0.0]))
    np.testing.assert_allclose(m2, want, rtol=1e-14, atol=1e-18)
    np.testing.assert_allclose(m1, -want, rtol=1e-14, atol=1e-18)
