"""Short journal bearing by Booker's mobility method (Section 5.8.1, Eqs 240-242; ERRATA E35).

The independent reference is Ocvirk's short-bearing (pi-film) steady solution.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from gearmodel.mechanics.bearings import (
    journal_velocity,
    mean_film_speed,
    ocvirk_equilibrium,
    ocvirk_load,
    short_bearing_mobility,
)

# a pump-sized bushing: D = 20 mm, L = 12 mm, C = 20 um, 1500 rpm, 30 mPa s
R, L, C, MU = 0.010, 0.012, 20e-6, 0.03
OMEGA = 2 * np.pi * 25.0
EPS_TARGETS = np.array([0.2, 0.35, 0.5, 0.65, 0.8])
# measured Booker-vs-Ocvirk steady errors (docstring of short_bearing_mobility): |d eps| <= 0.0027,
# |d phi| <= 0.62 deg on 0.05..0.95; the bounds below add 0.001 / 0.1 deg for the end of the
# integration (settled to |v| < 1e-9 C per second) and nothing else
EPS_BOUND = 0.0037
ATT_BOUND = np.radians(0.72)


def _bank_rhs(n, fx, fy, omega_j):
    """Right-hand side for a bank of ``n`` independent bearings, state (ex..., ey...)."""

    def rhs(t, y):
        vx, vy = journal_velocity(y[:n], y[n:], fx(t), fy(t), omega_j, 0.0, MU, R, L, C)
        return np.concatenate([vx, vy])

    return rhs


def test_mobility_limits():
    # eps -> 0: pure squeeze mobility 1/(pi (L/D)^2), and the exact short-bearing squeeze
    # integral M_xi = 1/(2 (L/D)^2 I(eps)), I = int_{-pi/2}^{pi/2} cos^2/(1 - eps cos)^3
    lam = L / (2 * R)
    m_xi, m_eta = short_bearing_mobility(0.0, 0.0, lam)
    assert m_xi == pytest.approx(1 / (np.pi * lam ** 2), rel=1e-15)
    assert m_eta == 0.0
    th = np.linspace(-np.pi / 2, np.pi / 2, 20001)
    for eps in (0.05, 0.5, 0.9):
        integral = np.trapezoid(np.cos(th) ** 2 / (1 - eps * np.cos(th)) ** 3, th)
        exact = 1 / (2 * lam ** 2 * integral)
        approx, _ = short_bearing_mobility(eps, 0.0, lam)
        # Booker's fit of the pure-squeeze mobility is high by 0.23 %, 2.6 %, 5.2 % (measured;
        # 6.0 % at eps = 0.99)
        assert abs(approx / exact - 1) < 0.06
    # overshoot past xi = 1 gives zero mobility, not NaN
    m_xi, m_eta = short_bearing_mobility(1.2, 0.1, lam)
    assert m_xi == 0.0 and m_eta == 0.0


def test_zero_load_zero_velocity_at_centre_and_pure_whirl_elsewhere():
    vx, vy = journal_velocity(0.0, 0.0, 0.0, 0.0, OMEGA, 0.0, MU, R, L, C)
    assert vx == 0.0 and vy == 0.0
    ex, ey = 3e-6, -7e-6
    vx, vy = journal_velocity(ex, ey, 0.0, 0.0, OMEGA, 10.0, MU, R, L, C)
    wbar = (OMEGA + 10.0) / 2
    assert vx == pytest.approx(-wbar * ey, rel=1e-14)
    assert vy == pytest.approx(wbar * ex, rel=1e-14)
    assert mean_film_speed(OMEGA) == OMEGA / 2


def test_frame_invariance():
    rng = np.random.default_rng(3)
    n = 200
    r = rng.uniform(0, 0.95, n) * C
    th = rng.uniform(-np.pi, np.pi, n)
    ex, ey = r * np.cos(th), r * np.sin(th)
    f = rng.uniform(0, 2000, n)
    ph = rng.uniform(-np.pi, np.pi, n)
    fx, fy = f * np.cos(ph), f * np.sin(ph)
    om = rng.uniform(-300, 300, n)
    vx, vy = journal_velocity(ex, ey, fx, fy, om, 0.0, MU, R, L, C)
    a = rng.uniform(-np.pi, np.pi, n)
    ca, sa = np.cos(a), np.sin(a)
    rot = lambda x, y: (ca * x - sa * y, sa * x + ca * y)
    wx, wy = journal_velocity(*rot(ex, ey), *rot(fx, fy), om, 0.0, MU, R, L, C)
    ux, uy = rot(vx, vy)
    scale = np.max(np.hypot(vx, vy))
    assert np.max(np.hypot(wx - ux, wy - uy)) < 1e-13 * scale
    # and mirror symmetry: reflecting y and reversing the rotation mirrors the velocity
    mx, my = journal_velocity(ex, -ey, fx, -fy, -om, 0.0, MU, R, L, C)
    assert np.max(np.hypot(mx - vx, my + vy)) < 1e-13 * scale


def test_ocvirk_equilibrium_inverts_load_number():
    eps = np.linspace(0.0, 0.99, 100)
    w = ocvirk_load(eps, MU, OMEGA, R, L, C)
    e, phi = ocvirk_equilibrium(w, MU, OMEGA, R, L, C)
    np.testing.assert_allclose(e, eps, atol=1e-12)
    # the load components along / across the line of centres (Hamrock Eq 12.44) give both the
    # load magnitude and the attitude angle
    u = OMEGA * R
    w_r = MU * u * L ** 3 * eps ** 2 / (C ** 2 * (1 - eps ** 2) ** 2)
    w_t = np.pi * MU * u * L ** 3 * eps / (4 * C ** 2 * (1 - eps ** 2) ** 1.5)
    np.testing.assert_allclose(w, np.hypot(w_r, w_t), rtol=1e-13)
    np.testing.assert_allclose(phi[1:], np.arctan2(w_t, w_r)[1:], rtol=1e-9)
    # small-eps limit: W = pi mu U L^3 eps / (4 C^2), attitude -> pi/2 (Ocvirk)
    w0 = np.pi * MU * OMEGA * R * L ** 3 * 1e-4 / (4 * C ** 2)
    e0, p0 = ocvirk_equilibrium(w0, MU, OMEGA, R, L, C)
    assert e0 == pytest.approx(1e-4, rel=1e-6)
    assert p0 == pytest.approx(np.pi / 2, abs=1e-3)
    assert ocvirk_equilibrium(0.0, MU, OMEGA, R, L, C)[0] == 0.0


@pytest.mark.parametrize("omega_j", [OMEGA, -OMEGA])
def test_steady_load_settles_at_ocvirk_equilibrium(omega_j):
    """Must-show 4: Booker's orbit from the centre settles at Ocvirk's eccentricity and attitude."""
    w = ocvirk_load(EPS_TARGETS, MU, OMEGA, R, L, C)
    load_dir = np.linspace(-2.5, 2.5, w.size)  # arbitrary load directions
    fx, fy = w * np.cos(load_dir), w * np.sin(load_dir)
    rhs = _bank_rhs(w.size, lambda t: fx, lambda t: fy, omega_j)
    sol = solve_ivp(rhs, (0.0, 1.0), np.zeros(2 * w.size), method="Radau", rtol=1e-8,
                    atol=1e-15)
    assert sol.success
    n = w.size
    ex, ey = sol.y[:n, -1], sol.y[n:, -1]
    vx, vy = rhs(0.0, sol.y[:, -1])[:n], rhs(0.0, sol.y[:, -1])[n:]
    assert np.max(np.hypot(vx, vy)) < 1e-9 * C            # settled
    eps = np.hypot(ex, ey) / C
    # attitude from the load line to the line of centres, positive in the rotation direction
    att = np.sign(omega_j) * np.angle(np.exp(1j * (np.arctan2(ey, ex) - load_dir)))
    eps_o, att_o = ocvirk_equilibrium(w, MU, OMEGA, R, L, C)
    np.testing.assert_allclose(eps_o, EPS_TARGETS, atol=1e-12)
    assert np.max(np.abs(eps - eps_o)) <= EPS_BOUND
    assert np.max(np.abs(att - att_o)) <= ATT_BOUND
    # the error is systematic (Booker's eps low, attitude high) and not zero: a test that can fail
    assert np.all(eps < eps_o) and np.all(att > att_o)


@pytest.mark.parametrize("ratio", [0.3, 2.0])
def test_rotating_load_gives_bounded_periodic_orbit(ratio):
    """A load of constant magnitude rotating at ratio x shaft speed: a closed, bounded orbit.

    In the frame turning with the load the problem is a steady load on a journal whose film
    speed is omega-bar - Omega, i.e. a steady bearing at relative speed 2 |omega-bar - Omega|:
    the orbit is a circle whose radius is that steady eccentricity (Ocvirk, within Booker's
    accuracy). Omega = omega-bar (half shaft speed) is the degenerate whirl case.
    """
    w = ocvirk_load(0.5, MU, OMEGA, R, L, C)
    om_load = ratio * OMEGA
    period = 2 * np.pi / om_load
    rhs = _bank_rhs(1, lambda t: np.atleast_1d(w * np.cos(om_load * t)),
                    lambda t: np.atleast_1d(w * np.sin(om_load * t)), OMEGA)
    n_per = 12 if ratio > 1 else 6     # transients decay within 10 / 3 load periods
    t_eval = np.linspace((n_per - 2) * period, n_per * period, 801)
    sol = solve_ivp(rhs, (0.0, n_per * period), [0.0, 0.0], method="LSODA", rtol=1e-8,
                    atol=1e-14, t_eval=t_eval)
    assert sol.success
    ex, ey = sol.y
    eps = np.hypot(ex, ey) / C
    assert np.max(eps) < 1.0
    # the last period repeats the one before
    half = (t_eval.size - 1) // 2
    repeat = np.max(np.hypot(ex[half:] - ex[:half + 1], ey[half:] - ey[:half + 1])) / C
    assert repeat < 1e-6          # measured 2.4e-8 (0.3x) and 6e-11 (2x)
    # and it is the circle of the equivalent steady bearing
    eps_eq, _ = ocvirk_equilibrium(w, MU, 2 * abs(OMEGA / 2 - om_load), R, L, C)
    assert np.ptp(eps) < 1e-6     # a circle: measured 2.3e-8 and 6e-11
    assert abs(np.mean(eps) - eps_eq) <= EPS_BOUND


def test_radial_velocity_points_inward_on_the_clearance_circle():
    # docstring identity: on eps = 1 the squeeze part of d|e|^2/dt is
    # 2 C^2 W' (1 - xi)^2.5 (pi xi - 4 (1 + xi)) / (pi^2 (L/D)^2) <= 0 (the whirl part is 0)
    rng = np.random.default_rng(4)
    th = rng.uniform(-np.pi, np.pi, 500)
    ex, ey = C * np.cos(th), C * np.sin(th)
    f = rng.uniform(1, 5000, 500)
    ph = rng.uniform(-np.pi, np.pi, 500)
    vx, vy = journal_velocity(ex, ey, f * np.cos(ph), f * np.sin(ph), OMEGA, 0.0, MU, R, L, C)
    xi = np.cos(th - ph)
    w = f * (C / R) ** 2 / (MU * L * 2 * R)
    want = (2 * C ** 2 * w * np.maximum(1 - xi, 0) ** 2.5 * (np.pi * xi - 4 * (1 + xi))
            / (np.pi ** 2 * (L / (2 * R)) ** 2))
    got = 2 * (ex * vx + ey * vy)
    np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-12 * np.max(np.abs(want)))
    assert np.all(got <= 1e-12 * np.max(np.abs(want)))


def test_unit_disc_is_invariant_under_heavy_load():
    # a load 100x the eps = 0.8 load from the centre: eps approaches 1 but stays below it
    w = 100 * ocvirk_load(0.8, MU, OMEGA, R, L, C)
    rhs = _bank_rhs(1, lambda t: np.atleast_1d(0.0), lambda t: np.atleast_1d(-w), OMEGA)
    sol = solve_ivp(rhs, (0.0, 0.2), [0.0, 0.0], method="Radau", rtol=1e-8, atol=1e-15)
    assert sol.success
    eps = np.hypot(*sol.y) / C
    e_o, _ = ocvirk_equilibrium(w, MU, OMEGA, R, L, C)
    assert 0.975 < eps[-1] < 1.0 and np.max(eps) < 1.0
    assert abs(eps[-1] - e_o) < 0.003
