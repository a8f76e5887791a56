"""The linearized ripple-source model (Chapter 7, gearmodel.ripple) against independent numbers.

References: numerical integration of the circuits' ODEs (scipy.integrate.solve_ivp, Eqs 275
and 280-281), numerical eigenvalues (numpy.linalg) against the closed forms of Eq 285, brute
force sums against the closed-form periodic sums, conservation of the pressurization flow
(Eq 270: C1 dp per space) and the phase delay printed for Ref 1 (9.338 deg).

Tolerances: ODE solutions at rtol 1e-10 / atol 1e-14 of the state agree with the closed forms
to 1e-7 of the peak flow; eigenvalues to 1e-12 relative (round-off of a 2x2 eigenproblem).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp

from gearmodel import ripple as rp

C1, C2, R1, R2 = 7.5e-16, 2.9e-14, 3.2e11, 1.9e8        # a tooth space and an outlet volume
DP = 2.0e7


# --- circuit elements (Eqs 272-279) -----------------------------------------------------------
def test_orifice_resistance_is_the_slope_of_eq273():
    rho, a, cq, q = 860.0, 3.0e-6, 0.7, 4.0e-4
    dp = lambda qq: rho / 2.0 * (qq / (cq * a)) ** 2          # Eq 273 solved for dp
    slope = (dp(q * (1 + 1e-6)) - dp(q * (1 - 1e-6))) / (2e-6 * q)
    assert float(rp.orifice_resistance(rho, q, a, cq)) == pytest.approx(slope, rel=1e-8)
    assert float(rp.capacitance(1e-6, 1.5e9)) == pytest.approx(1e-6 / 1.5e9)


def test_eq276_is_the_periodic_solution_of_eq275():
    C, R, w = 3e-14, 4e10, 2.0 * np.pi * 400.0
    sol = solve_ivp(lambda t, p: (np.cos(w * t) - p / R) / C, (0.0, 40 * C * R),
                    [0.0], rtol=1e-11, atol=1e-6, dense_output=True, method="DOP853")
    t = 40 * C * R - np.linspace(0.0, 2 * np.pi / w, 50)
    q_num = sol.sol(t)[0] / R
    np.testing.assert_allclose(q_num, rp.rc_response(t, w, C, R), atol=1e-7)
    z = rp.rc_impedance(w, C, R)
    assert abs(z) == pytest.approx(math.sqrt(1 + (C * R * w) ** 2), rel=1e-14)      # Eq 279
    assert np.angle(z) == pytest.approx(math.atan(C * R * w), rel=1e-14)


def test_chain_transfer_reduces_to_eq279_and_solves_two_nodes():
    C, R = 3e-14, 4e10
    w = np.array([100.0, 2.3e3, 5e4])
    np.testing.assert_allclose(rp.Chain((C,), (R,)).transfer(w, 0, 0),
                               1.0 / rp.rc_impedance(w, C, R), rtol=1e-13)
    # two nodes: the outlet volume, a port, a line and its restriction, by hand
    co, rpo, cl, rr = 3e-14, 2e6, 1.4e-13, 5.6e10
    h = rp.Chain((co, cl), (rpo, rr)).transfer(w, 0, 0)
    zl = rr / (1 + 1j * w * cl * rr)
    # the matrix spans four decades of conductance/capacitance: round-off of its solve ~1e-12
    np.testing.assert_allclose(h, 1.0 / (1.0 + 1j * w * co * (rpo + zl)), rtol=1e-9)


def test_bad_chain_is_refused():
    with pytest.raises(ValueError, match="finite and > 0"):
        rp.Chain((1e-14, 0.0), (1e9, 1e9))
    with pytest.raises(ValueError, match="as many"):
        rp.Chain((1e-14,), (1e9, 1e9))


# --- S1 through the load ---------------------------------------------------------------------
def test_delivered_flow_divides_each_harmonic_by_the_load_impedance():
    n, w = 512, 2.0 * np.pi * 33.3
    th = 2 * np.pi * np.arange(n) / n
    src = 5e-4 + 2e-5 * np.cos(11 * th + 0.3) + 7e-6 * np.cos(22 * th - 1.0)
    C, R = np.array([1e-14, 3e-14, 0.0]), np.array([5e10, 2e10, 1e10])
    out = rp.delivered_flow(np.broadcast_to(src, (3, n)), w, C, R)
    for j in range(3):
        expect = 5e-4
        for k, a, ph in ((11, 2e-5, 0.3), (22, 7e-6, -1.0)):
            z = rp.rc_impedance(k * w, C[j], R[j])
            expect = expect + a / abs(z) * np.cos(k * th + ph - np.angle(z))
        np.testing.assert_allclose(out[j], expect, atol=1e-18)
    p2p, rms = rp.delivered_ripple(np.broadcast_to(src, (3, n)), w, C, R)
    assert p2p.shape == (3,) and p2p[2] == pytest.approx(np.ptp(src), rel=1e-12)
    assert rms[2] > rms[0] > rms[1]                # C R = 0, 5e-4, 6e-4 s: the larger, the smaller


def test_cosine_series_and_synthesis_round_trip():
    n = 300
    th = 2 * np.pi * np.arange(n) / n
    x = 1.5 + 0.2 * np.cos(3 * th - 0.7) + 0.05 * np.cos(20 * th + 2.0)
    mean, amp, ph = rp.cosine_series(x, 25)
    assert mean == pytest.approx(1.5)
    assert amp[2] == pytest.approx(0.2) and ph[2] == pytest.approx(-0.7)
    assert amp[19] == pytest.approx(0.05) and ph[19] == pytest.approx(2.0)
    np.testing.assert_allclose(rp.synthesize(mean, amp, ph, th), x, atol=1e-12)


def test_groove_kinematic_flow_matches_the_analytic_mean():
    """The revolution of Eq 128 / Eq 147 at eta = 0 has the mean of Eq 125's flow."""
    from gearmodel.data.design_files import load_design
    from gearmodel.grooves.placement import section44_placement
    from gearmodel.kinematics.analytic import mean_flow
    from gearmodel.profiles.involute import addendum_radius

    p = load_design("ref2-spur")
    pl = section44_placement(p)
    ra = float(addendum_radius(p.teeth, p.profile_shift, p.addendum))
    _, q = rp.groove_kinematic_flow(pl, ra, p.teeth, p.alpha_d, p.alpha_c, p.module, p.width,
                                    100.0)
    scale = p.module ** 2 * p.width * 100.0
    assert np.mean(q) / scale == pytest.approx(
        float(mean_flow(ra, 0.5 * pl.center_distance, p.alpha_d, p.alpha_c)), rel=1e-5)
    shift, back = rp.align_to(q, np.roll(q, 37))
    per = len(q) // p.teeth                        # the flow repeats every pitch
    assert np.mod(shift + 37.0, per) == pytest.approx(0.0, abs=1e-6)
    np.testing.assert_allclose(back, q, atol=1e-12 * np.max(q))


# --- S2: the single-DC problem (Eqs 280-285) --------------------------------------------------
@pytest.mark.parametrize("cbar,rbar", [(0.1, 15.0), (0.1, 0.5), (0.01, 200.0), (2.0, 0.3),
                                        (0.026, 1700.0)])
def test_eq282_eigenvalues_are_eq285(cbar, rbar):
    lam = np.sort(np.linalg.eigvals(rp.normalized_matrix(cbar, rbar)).real)
    t1, t2 = rp.time_constants(cbar, rbar)
    np.testing.assert_allclose(lam, np.sort([-1.0 / t1, -1.0 / t2]), rtol=1e-12)
    assert t1 >= t2


def test_time_constant_limits():
    t1, _ = rp.time_constants(0.1, 1e9)          # stiff delivery (VT): tau1 -> R1 C1
    assert t1 == pytest.approx(1.0, rel=1e-6)
    t1, _ = rp.time_constants(1e-3, 1e-3)        # soft delivery (RT): tau1 -> R2 C2
    assert t1 == pytest.approx(1.0 / (1e-3 * 1e-3), rel=3e-3)


def test_single_dc_flow_solves_eqs_280_281():
    def rhs(t, p):
        q1 = (p[0] - p[1]) / R1
        q2 = p[1] / R2                          # pressures relative to p0 = p_high
        return [-q1 / C1, (q1 - q2) / C2]

    t_end = 12 * R1 * C1
    sol = solve_ivp(rhs, (0.0, t_end), [-DP, 0.0], method="Radau", rtol=1e-10, atol=1e-6,
                    dense_output=True)
    t = np.linspace(0.0, t_end, 400)
    q_num = sol.sol(t)[1] / R2
    q = rp.single_dc_flow(t, R1, C1, R2, C2, DP)
    assert np.max(np.abs(q - q_num)) < 1e-7 * np.max(np.abs(q))
    p1, _ = rp.single_dc_pressures(t, R1, C1, R2, C2)
    np.testing.assert_allclose(p1 * DP, sol.sol(t)[0], atol=1e-6 * DP)
    assert np.all(rp.single_dc_flow(-t[1:], R1, C1, R2, C2, DP) == 0.0)


def test_pressurization_lends_one_space_volume_v_dp_over_k():
    """The integral of Q2 over a pressurization is -C1 dp = -V_ts dp / K (Eq 270's share)."""
    total, _ = quad(lambda t: float(rp.single_dc_flow(t, R1, C1, R2, C2, DP)), 0.0,
                      200 * R1 * C1, limit=400, points=[R1 * C1, 5 * R1 * C1])
    assert total == pytest.approx(-C1 * DP, rel=1e-6)
    rates, amps = rp.single_dc_modes(R1, C1, R2, C2)
    assert float(np.sum(-amps / rates)) * DP == pytest.approx(-C1 * DP, rel=1e-12)


def test_chain_modes_reproduce_the_closed_form():
    rates, amps = rp.single_dc_modes(R1, C1, R2, C2)
    lam, a = rp.Chain((C1, C2), (R1, R2)).modes([-1.0, 0.0], 1)
    np.testing.assert_allclose(lam, rates, rtol=1e-10)
    np.testing.assert_allclose(a, amps, rtol=1e-8)


def test_periodic_flow_is_the_sum_of_all_earlier_pressurizations():
    rates, amps = rp.single_dc_modes(R1, C1, R2, C2)
    T = 3.0 * R1 * C1                           # pulses overlap: tau1 ~ R1 C1
    t = np.linspace(0.0, 2 * T, 77)
    brute = sum(rp.single_dc_flow(t - 0.2 * T - j * T, R1, C1, R2, C2, 1.0)
                for j in range(-200, 3))
    np.testing.assert_allclose(rp.periodic_flow(t, rates, amps, T, 0.2 * T), brute,
                               rtol=1e-9, atol=1e-12 * np.max(np.abs(brute)))
    # Eq 288: the mean over a pitch is -2 C1 dp per pitch (both gears)
    both = rp.pump_pressurization_flow(np.linspace(0, T, 20001)[:-1], rates, amps, 1,
                                       2 * np.pi / T, (0.0, 0.4 * T))
    assert np.mean(both) * T == pytest.approx(-2 * C1, rel=1e-4)


def test_effective_resistance_matches_the_orifice_pressurization():
    """A constant opening A: the orifice discharge (Eq 273) into a stiff delivery ends at
    t_f = C1 sqrt(2 rho dp) / (cq A); its charge has mean t_f / 3 and variance t_f^2 / 18.
    A ramp opening: the moments of a numerical solution of C1 dx/dt = -cq A(t) sqrt(2x/rho).
    Tolerance 1e-4: the trapezoidal quadrature of 16 sub-steps per sample."""
    rho, cq, a = 860.0, 0.7, 2.0e-6
    r, d = rp.effective_resistance(np.full(50, a), 1e-5, C1, DP, rho, cq)
    tf = C1 * math.sqrt(2 * rho * DP) / (cq * a)
    assert r * C1 == pytest.approx(tf / math.sqrt(18.0), rel=1e-4)
    assert d == pytest.approx(tf / 3.0 - tf / math.sqrt(18.0), rel=1e-3)
    slope, step = 4e-3, 2e-7                       # m^2/s, s
    area = slope * step * np.arange(4000)
    r, d = rp.effective_resistance(area, step, C1, DP, rho, cq)
    sol = solve_ivp(lambda t, x: [-cq * slope * t * np.sqrt(2 * max(x[0], 0.0) / rho) / C1],
                    (0.0, 4000 * step), [DP], rtol=1e-11, atol=1e-6, dense_output=True,
                    method="LSODA")
    m1, _ = quad(lambda t: float(sol.sol(t)[0]) / DP, 0.0, 4000 * step, limit=400)
    m2, _ = quad(lambda t: 2 * t * float(sol.sol(t)[0]) / DP, 0.0, 4000 * step, limit=400)
    sigma = math.sqrt(m2 - m1 * m1)
    assert r * C1 == pytest.approx(sigma, rel=1e-3)
    assert d == pytest.approx(m1 - sigma, rel=1e-3)
    with pytest.raises(ValueError, match="never opens"):
        rp.effective_resistance(np.zeros(5), 1e-5, C1, DP, rho, cq)


def test_opening_onsets_interpolate_a_ramp():
    phi = np.linspace(0, 2 * np.pi, 360, endpoint=False)
    h = phi[1]
    onset = 1.2345
    area = np.clip(phi - onset, 0.0, None) * (phi < 4.0)
    assert rp.opening_onsets(phi, area[:, None])[0] == pytest.approx(onset, abs=1e-12)
    assert np.isnan(rp.opening_onsets(phi, np.zeros((360, 1)))[0])
    assert h > 0


# --- phase delay (Eq 288) ------------------------------------------------------------------------
def test_phase_delay_of_ref1_is_the_printed_9338_deg():
    """Ref 1 (single flank at 33.36 mm, asymmetric teeth): [1] prints 9.338 deg."""
    from gearmodel.chambers.placement import ChamberGeometry
    from gearmodel.data.design_files import load_design

    g = ChamberGeometry.from_pair(load_design("ref1"))
    assert math.degrees(rp.phase_delay(g)) == pytest.approx(9.338, abs=5e-4)
    # a symmetric pair in dual flank: half a pitch
    g2 = ChamberGeometry.from_pair(load_design("ref2-spur"))
    assert math.degrees(rp.phase_delay(g2)) == pytest.approx(180.0 / 11, abs=1e-9)


# --- decomposition (Eqs 289-290) -----------------------------------------------------------------
def test_numerical_impedance_recovers_a_known_load():
    n, w = 1024, 200.0
    th = 2 * np.pi * np.arange(n) / n
    q = np.cos(11 * th) + 0.4 * np.cos(22 * th + 1.0) + 0.1 * np.cos(33 * th)
    C, R = 2e-14, 6e10
    q_rt = rp.delivered_flow(q, w, C, R)
    z = rp.numerical_impedance(q, q_rt, [11, 22, 33])
    np.testing.assert_allclose(z, rp.rc_impedance(np.array([11, 22, 33]) * w, C, R), rtol=1e-10)
    assert rp.superposition_error(q + 3.0, q) == pytest.approx(0.0, abs=1e-14)
    assert rp.superposition_error(1.1 * q, q) == pytest.approx(0.1, rel=1e-12)


def test_population_delivered_ripple_is_one_vectorized_call():
    """A population from the design evaluation: without load the p2p is Eq 127's d^2 m^2 b w;
    with a load every design equals its own single-design result."""
    from gearmodel import evaluate
    from gearmodel.kinematics.analytic import flow_peak_to_peak

    X = np.array([[0.0, 1.0, 1.25, math.radians(20), math.radians(20), 0.38, 0.38],
                  [0.1, 1.0, 1.25, math.radians(25), math.radians(18), 0.3, 0.3],
                  [-0.1, 1.05, 1.3, math.radians(22), math.radians(22), 0.35, 0.35]])
    ev = evaluate(11, X)
    m, b, w = 2.89e-3, 0.03, 2000 * np.pi / 30
    ad, ac = X[:, 3], X[:, 4]
    p2p, _ = rp.population_delivered_ripple(ev.outer_radius, ev.pitch_radius_dual_flank, ad, ac,
                                            11, m, b, w, 0.0, 1.0, n=2048)
    np.testing.assert_allclose(p2p, flow_peak_to_peak(ad, ac) * m * m * b * w, rtol=2e-3)
    C, R = np.array([1e-14, 3e-14, 5e-14]), np.array([4e10, 4e10, 1e10])
    p2p, rms = rp.population_delivered_ripple(ev.outer_radius, ev.pitch_radius_dual_flank, ad,
                                              ac, 11, m, b, w, C, R)
    for j in range(3):
        pj, rj = rp.population_delivered_ripple(ev.outer_radius[j:j + 1],
                                                ev.pitch_radius_dual_flank[j:j + 1], ad[j:j + 1],
                                                ac[j:j + 1], 11, m, b, w, C[j], R[j])
        assert p2p[j] == pytest.approx(pj[0], rel=1e-12) and rms[j] == pytest.approx(rj[0])


def test_sealed_arc_pressures_divide_like_equal_resistors():
    """Three sealed spaces joined by equal gaps, the suction volume before the first and the
    delivery volume after the last: the periodic state is the resistor divider
    p_low + dp k / 4; a Couette flow from the delivery towards the suction shifts it by
    q / G per gap towards the delivery."""
    from types import SimpleNamespace

    from gearmodel.ripple.prepressure import sealed_arc_pressures

    n, S = 16, 6                                      # IN, OUT, LINE, three spaces
    g = 1e-15                 # h^3 b / (12 L) [m^4]: C mu / g = 0.03 s, a revolution
    mu = 0.04
    ups, dns = np.array([0, 3, 4, 5]), np.array([3, 4, 5, 1])
    net = SimpleNamespace(volume=np.full((n, S), 1e-6), dc_slices={"V1": slice(3, 6)},
                          o_area=np.zeros((n, 1)), o_up=np.array([0]), o_dn=np.array([1]),
                          g_cond=np.full((n, 4), g), g_couette=np.zeros((n, 4)),
                          g_up=ups, g_dn=dns)
    lo, hi = 1e5, 2e7
    P = sealed_arc_pressures(net, lo, hi, 200.0, mu, 1.5e9, 860.0, revolutions=60)
    np.testing.assert_allclose(P[-1, 3:6], lo + (hi - lo) * np.arange(1, 4) / 4, rtol=1e-6)
    # a Couette flow q in every gap from its up node (suction side) to its down node
    q_per_omega = 2e-10
    net.g_couette = np.full((n, 4), q_per_omega)
    P = sealed_arc_pressures(net, lo, hi, 200.0, mu, 1.5e9, 860.0, revolutions=60)
    G, q = g / mu, q_per_omega * 200.0
    # each gap carries the same flow Q: G (p_k - p_k+1) + q = Q, summing over four gaps
    Q = (G * (lo - hi) + 4 * q) / 4
    expect = lo - (Q - q) / G * np.arange(1, 4)
    np.testing.assert_allclose(P[-1, 3:6], expect, rtol=1e-6)


def test_orifice_pressurization_of_a_constant_opening():
    """Constant opening A into a stiff delivery (Eq 273): the flow falls linearly,
    q(t) = -cq A sqrt(2 dp / rho) (1 - t / t_f), t_f = C1 sqrt(2 rho dp) / (cq A), and lends
    exactly C1 dp."""
    rho, cq, a = 860.0, 0.7, 2.0e-6
    tf = C1 * math.sqrt(2 * rho * DP) / (cq * a)
    t, q = rp.orifice_pressurization(np.full(40, a), tf / 20, C1, DP, rho, cq)
    expect = -cq * a * np.sqrt(2 * DP / rho) * np.clip(1 - t / tf, 0, None)
    np.testing.assert_allclose(q, expect, rtol=1e-9, atol=1e-12 * abs(expect[0]))
    assert np.trapezoid(q, t) == pytest.approx(-C1 * DP, rel=1e-6)


def test_pitch_periodic_keeps_each_pulse_integral():
    """Cell averages of a pulse far shorter than the grid spacing, one per period: the mean
    over a period is the pulse integral over the period, whatever the onset."""
    pulse_t = np.linspace(0.0, 1e-6, 50)
    pulse = -np.sin(np.pi * pulse_t / 1e-6)                  # integral -2e-6 / pi
    period = 1e-3
    t = np.arange(100) * period / 100
    for onset in (0.0, 3.3e-5, 7.77e-4):
        q = rp.pitch_periodic(t, pulse_t, pulse, period, onset)
        assert np.mean(q) * period == pytest.approx(np.trapezoid(pulse, pulse_t), rel=1e-9)
        assert np.count_nonzero(q) <= 2                      # lands in the onset's cells
