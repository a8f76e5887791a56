"""Lumped-parameter simulator (Sections 5.1-5.6) against independent numbers: the kinematic
flow of the geometry model in the stiff, pressure-free limit (Figure 189), mass conservation
over a periodic cycle, the compressibility deficit of Eq 270, the ripple orders of dual and
single flank (2N, N), the VT/RT contrast of Figure 181, the CCHGP chamber pressures of
Figure 147 and the VL ripple of Figure 149, and the efficiency trends with pressure and speed.

The simulations are slow (seconds per revolution): every physical case is computed once per
module and shared by the tests that read it.
"""

import dataclasses

import numpy as np
import pytest

from gearmodel import fluid as fl
from gearmodel import grooves as gr
from gearmodel.chambers.table import involute_table
from gearmodel.data.design_files import load_design
from gearmodel.network.settings import LeakageSettings
from gearmodel.simulation.inputs import Conditions, Physics, Pump
from gearmodel.simulation.options import OperatingPoint, SimulationOptions
from gearmodel.simulation.solver import simulate

CASING_REF2 = 19.36e-3            # Ref 2 casing radius [m]
NO_LEAK = LeakageSettings(enabled=False)


def _ref2(center_distance, steps=440):
    p = dataclasses.replace(load_design("ref2-spur"), center_distance=center_distance)
    t = involute_table(p, n_steps=steps, casing_radius=CASING_REF2, n_jobs=2)
    g = gr.lateral_openings(t, gr.section44_layout(p, eta=0.0)).as_dict(p.module)
    return p, t, g


@pytest.fixture(scope="module")
def dual():
    return _ref2(31.79e-3)


@pytest.fixture(scope="module")
def single():
    return _ref2(32.01e-3)


@pytest.fixture(scope="module")
def kinematic_runs(dual, single):
    """Delta p = 0, no leakage, a fluid 700 times stiffer than oil (K = 1e12 Pa)."""
    stiff = fl.Fluid.stiff(bulk_modulus=1e12)
    op = OperatingPoint.from_delta_p(2000.0, 0.0)
    return {name: simulate(Pump(t, grooves=g), Conditions(op, fluid=stiff),
                           Physics(leakage=NO_LEAK))
            for name, (_, t, g) in (("dual", dual), ("single", single))}


@pytest.mark.slow
@pytest.mark.parametrize("case", ["dual", "single"])
@pytest.mark.xdist_group("simulation-kinematic")
def test_stiff_pressure_free_flow_is_the_kinematic_flow(kinematic_runs, case):
    """The logic of Figure 189: with no pressure difference, no leakage and a
    stiff fluid the outlet flow is the numerical kinematic flow of the chamber model: RMS
    difference <= 1 % of its peak-to-peak, means within 0.1 %. The residual is the
    compression of the trapped volumes at the groove switches (2.1 % at K = 1e11, 0.37 % at
    1e12 for the dual-flank pair)."""
    r = kinematic_runs[case]
    assert r.metrics["periodic"]
    d = r.outlet_flow - r.kinematic_flow
    assert np.sqrt(np.mean((d - d.mean()) ** 2)) <= 0.01 * np.ptp(r.kinematic_flow)
    assert abs(np.mean(d)) <= 1e-3 * np.mean(r.kinematic_flow)


@pytest.mark.slow
@pytest.mark.xdist_group("simulation-kinematic")
def test_ripple_order_dual_and_single_flank(kinematic_runs):
    """Dual flank: fundamental 2N per revolution; single flank: N (Ref 2, N = 11)."""
    assert kinematic_runs["dual"].metrics["ripple_fundamental_per_rev"] == 22
    assert kinematic_runs["single"].metrics["ripple_fundamental_per_rev"] == 11


#: the mass balance is limited by the integrator tolerance: 1e-3 of the throughput at the
#: default rtol 1e-4, 2e-4 at 1e-5 (Ref 2, 5 bar inlet, no leakage)
TIGHT = SimulationOptions(rtol=1e-5, atol=20.0)


#: a gas-free liquid of constant bulk modulus, the setting of Eq 270
LIQUID = fl.Fluid.stiff(bulk_modulus=1.5e9)


@pytest.fixture(scope="module")
def loaded(dual):
    """Ref 2 dual flank at 2000 rpm: ISO VG 46 at 200 bar with leakage; the gas-free liquid at
    100 and 200 bar without leakage."""
    _, t, g = dual
    out = {}
    for key, dp, leak, f in (("200", 200.0, None, "iso-vg46-table11"),
                             ("100-liquid", 100.0, NO_LEAK, LIQUID),
                             ("200-liquid", 200.0, NO_LEAK, LIQUID)):
        out[key] = simulate(Pump(t, grooves=g),
                            Conditions(OperatingPoint.from_delta_p(2000.0, dp), fluid=f),
                            Physics(leakage=leak), TIGHT)
    return out


@pytest.fixture(scope="module")
def coarse():
    """Ref 2 dual flank on a 220-step grid for the trend tests (default tolerances)."""
    return _ref2(31.79e-3, steps=220)


@pytest.mark.slow
@pytest.mark.xdist_group("simulation-loaded")
def test_mass_balance_over_a_periodic_cycle(loaded):
    """Mean inlet mass flow = mean outlet + drained mass flow within 0.1 %
    (Eq 176 in its mass-conserving form; the tabulated fluid keeps K = rho dp/drho)."""
    for r in loaded.values():
        assert r.metrics["periodic"]
        assert abs(r.metrics["mass_balance_error"]) <= 1e-3
    assert loaded["200"].metrics["drained_leakage_lpm"] > 0.0


@pytest.mark.slow
@pytest.mark.xdist_group("simulation-loaded")
def test_delivery_deficit_is_the_compression_flow(loaded, dual):
    """Eq 270: with the leakage off the delivery deficit grows with the pressure
    as the flow that compresses the tooth spaces, Q = n V dp / K.

    Measured (gas-free liquid, K = 1.5e9 Pa): deficit 0.784 % at 100 bar and 1.484 % at
    200 bar of the kinematic flow; Eq 270 with V the displacement gives 0.667 % and 1.333 %.
    The part that grows with dp, 0.700 % per 100 bar, is the compression of every whole tooth
    space arriving at the outlet, 2 N V_ts = 1.060 V (Ref 2), within 1 %: Eq 270 with that
    V (within 2 %), and 1.05 times Eq 270 with the displacement (within 6 %). The remaining
    0.08 %, independent of dp, is the over-compression of the trapped volume at the groove
    switch, which Eq 270 leaves out (checked below as an offset under 0.15 %).
    """
    _, t, _ = dual
    n = 2000.0 / 60.0
    kin = t.displacement * n
    d = {dp: 1.0 - loaded[f"{dp}-liquid"].metrics["mean_outlet_flow_lpm"] / 60e3 / kin
         for dp in (100, 200)}
    K = LIQUID.bulk_modulus
    v_ts = 2 * t.teeth * float(t.volumes["V1"].max())
    slope = (d[200] - d[100]) * kin / 100e5                  # deficit flow per Pa
    assert slope == pytest.approx(n * v_ts / K, rel=0.02)
    assert slope == pytest.approx(n * t.displacement / K, rel=0.06)
    for dp in (100, 200):
        eq270 = n * t.displacement * dp * 1e5 / K / kin
        assert 0.0 < d[dp] - v_ts / t.displacement * eq270 < 1.5e-3


@pytest.mark.slow
def test_efficiency_falls_with_pressure_and_rises_with_speed(coarse):
    """At fixed gaps the volumetric efficiency is lower at 200 bar than at 100 bar
    (2000 rpm), and lower at 1000 rpm than at 2000 rpm (200 bar): the same gaps leak about the
    same flow over a smaller delivery."""
    _, t, g = coarse
    eta = {(n, dp): simulate(Pump(t, grooves=g), Conditions(OperatingPoint.from_delta_p(n, dp)))
           .metrics["volumetric_efficiency"] for n, dp in ((2000.0, 100.0), (2000.0, 200.0),
                                                           (1000.0, 200.0))}
    assert eta[2000.0, 100.0] > eta[2000.0, 200.0] > eta[1000.0, 200.0]


@pytest.mark.slow
def test_restriction_termination_against_volume_termination(coarse):
    """Figure 181: in RT the line volume and restriction make the pressure ripple
    larger and the flow ripple smaller than in VT, at the same mean pressure."""
    _, t, g = coarse
    op = OperatingPoint.from_delta_p(2000.0, 200.0)
    vt = simulate(Pump(t, grooves=g), Conditions(op))
    rt = simulate(Pump(t, grooves=g), Conditions(op, circuit="RT"))
    assert rt.metrics["mean_delivery_pressure_bar"] == pytest.approx(201.0, rel=0.01)
    assert rt.metrics["pressure_ripple_p2p_bar"] > vt.metrics["pressure_ripple_p2p_bar"]
    assert rt.metrics["flow_ripple_p2p_lpm"] < vt.metrics["flow_ripple_p2p_lpm"]


@pytest.mark.slow
def test_cchgp_pressure_peak_upper_minimum_lower(ref3):
    """Figure 147: at 2000 rpm / 200 bar the chamber-pressure peak (above the
    delivery pressure) occurs only in the upper DCs and the dip below the inlet pressure only
    in the lower DCs."""
    op = OperatingPoint.from_delta_p(2000.0, 200.0)
    # the emptied chamber parts converge slowly; the pressure pattern is there after a few
    # revolutions (6 on the 160-step grid)
    r = simulate(Pump(ref3), Conditions(op), options=SimulationOptions(max_revolutions=6))
    up = np.concatenate([r.pressures["V1"], r.pressures["V2"]], axis=1)
    lo = np.concatenate([r.pressures["V3"], r.pressures["V4"]], axis=1)
    assert up.max() > lo.max()
    assert lo.min() < up.min()
    assert up.max() > op.outlet_pressure and lo.min() < op.inlet_pressure


@pytest.mark.slow
def test_cchgp_vl_ripple_at_zero_pressure(ref3):
    """Figure 149: at zero pressure difference a zero VL area gives the nearly
    constant kinematic flow of CR_helix = 1 and a positive VL area (1 mm^2) a flow ripple."""
    op = OperatingPoint.from_delta_p(2000.0, 0.0)
    stiff = fl.Fluid.stiff(bulk_modulus=1e11)
    closed = simulate(Pump(ref3, vl_area=0.0), Conditions(op, fluid=stiff),
                      Physics(leakage=NO_LEAK))
    # measured 0.016 L/min p2p closed, 1.63 L/min open (of 37.76 L/min); the open case settles
    # slowly (the sealed parts exchange fluid only through VL), its ripple is there by rev 6
    open_ = simulate(Pump(ref3, vl_area=1e-6), Conditions(op, fluid=stiff),
                     Physics(leakage=NO_LEAK), SimulationOptions(max_revolutions=6))
    mean = closed.metrics["mean_outlet_flow_lpm"]
    assert closed.metrics["flow_ripple_p2p_lpm"] < 0.01 * mean
    assert open_.metrics["flow_ripple_p2p_lpm"] > 5.0 * closed.metrics["flow_ripple_p2p_lpm"]


def test_bad_operating_points_are_named():
    """Negative speed, RT without a pressure rise and a missing geometry table
    are refused with the field and the allowed range."""
    with pytest.raises(ValueError, match=r"operating_point\.speed_rpm = -5.*allowed > 0"):
        OperatingPoint(-5.0, 2e7)
    with pytest.raises(ValueError, match="delta_p_bar"):
        OperatingPoint.from_delta_p(2000.0, -1.0)
    with pytest.raises(ValueError, match="no geometry table"):
        simulate(None, Conditions(OperatingPoint.from_delta_p(2000.0, 10.0)))
    with pytest.raises(ValueError, match=r"options\.method = 'Euler'"):
        SimulationOptions(method="Euler")


@pytest.mark.slow
def test_rt_needs_a_pressure_rise(coarse):
    """The RT circuit with the outlet not above the inlet has no restriction."""
    _, t, g = coarse
    with pytest.raises(ValueError, match=r"outlet_pressure.*allowed: outlet > inlet"):
        simulate(Pump(t, grooves=g), Conditions(OperatingPoint.from_delta_p(2000.0, 0.0),
                                                circuit="RT"))


@pytest.mark.slow
def test_dynamic_cavitation_matches_static_away_from_suction(coarse):
    """Section 5.3 / Figure 97: with the dynamic gas and vapour model (Eqs 181-186) the chamber
    pressures above the saturation range are nearly those of the static model, and so is the
    delivery. Measured (Ref 2, 2000 rpm / 100 bar): volumetric efficiency 0.8946 against 0.8966,
    chamber-pressure RMS difference 2.1 bar where the static pressure exceeds 20 bar; the
    mass balance holds in both (9e-4 at the default tolerances)."""
    _, t, g = coarse
    op = OperatingPoint.from_delta_p(2000.0, 100.0)
    res = {cav: simulate(Pump(t, grooves=g), Conditions(op),
                         options=SimulationOptions(cavitation=cav, max_revolutions=8))
           for cav in ("static", "dynamic")}
    a, b = res["static"], res["dynamic"]
    assert b.metrics["volumetric_efficiency"] == pytest.approx(
        a.metrics["volumetric_efficiency"], rel=0.01)
    hi = a.pressures["V1"] > 20e5
    assert np.sqrt(np.mean((a.pressures["V1"][hi] - b.pressures["V1"][hi]) ** 2)) < 0.03 * op.delta_p
    assert abs(b.metrics["mass_balance_error"]) < 2e-3
    assert 0.0 < b.metrics["max_gas_volume_fraction"] <= 1.0


def test_deficit_budget_of_an_ideal_pump_adds_up():
    """The budget of an ideal pump by hand (no gas, no leakage): every space fills with
    ``V_max - V_min`` of inlet-density fluid, is pressurised to the outlet density and delivers
    down to ``V_min``, whose fluid expands back into the suction. Then the outlet mass is
    ``rho_i V_max - rho_o V_min`` and the deficit ``V_max (rho_o - rho_i) / (rho_o V_k)``: the
    compression of the displacement (Eq 270) plus that of the dead volume, carried over."""
    from gearmodel.simulation import deficit_budget

    rho_i, rho_o, vmax, vmin = 850.0, 862.0, 1.2e-5, 0.2e-5
    vk = vmax - vmin
    mass = {"outlet": rho_i * vmax - rho_o * vmin, "drain": 0.0, "suction": rho_i * vk,
            "carry_over": vmin * (rho_o - rho_i), "relabel_in": 0.0,
            "backflow": vmax * (rho_o - rho_i), "storage_total": 0.0, "storage_inlet": 0.0}
    b = deficit_budget(mass, vk, rho_i, rho_o)
    assert b["deficit"] == pytest.approx(vmax * (rho_o - rho_i) / (rho_o * vk), rel=1e-12)
    assert b["sum"] == pytest.approx(b["deficit"], rel=1e-12)
    assert b["compression"] == pytest.approx(1.0 - rho_i / rho_o, rel=1e-12)
    assert b["carry_over"] == pytest.approx(vmin * (rho_o - rho_i) / (rho_o * vk), rel=1e-12)
    assert b["filling"] == pytest.approx(0.0, abs=1e-15)


def test_port_pressure_drop_carries_the_kinematic_flow():
    """The port pressure drop of the tolerance rule is the one at which Eq 177 (fully
    turbulent, c_q = cq_max) passes the mean kinematic flow."""
    from types import SimpleNamespace

    from gearmodel.hydraulics.orifice import orifice_flow
    from gearmodel.simulation import port_pressure_drop

    area = np.full((4, 2), 3.0e-4)
    net = SimpleNamespace(o_area=area, outlet_port=1, inlet_port=0)
    table = SimpleNamespace(displacement=2.0e-5)
    props = SimpleNamespace(density=lambda p: 850.0 + 0.0 * np.asarray(p))
    op = OperatingPoint.from_delta_p(1500.0, 0.0)
    opt = SimulationOptions()
    dp = port_pressure_drop(net, table, op, opt, props)
    q = orifice_flow(1e5 + dp, 1e5, 3.0e-4, 850.0, 1.0, 1e-9)     # Re -> infinity
    assert float(q) == pytest.approx(2.0e-5 * 1500.0 / 60.0, rel=1e-9)


@pytest.fixture(scope="module")
def step_count_pair():
    """Grid convergence: Ref 2 spur dual flank (default casing), Section 4.4 maximum-delivery
    grooves, Table 11 fluid, no leakage, 1000 rpm / 0 bar at N and 2N steps: the 726/1452 pair
    (at 440/880 the trapped-space peak of the switch, 178 / 190 bar, is not yet
    resolved on the coarser grid)."""
    p = load_design("ref2-spur")
    out = {}
    for n in (726, 1452):
        t = involute_table(p, n_steps=n, n_jobs=2)
        g = gr.lateral_openings(t, gr.section44_layout(p, eta=0.0)).as_dict(p.module)
        out[n] = simulate(Pump(t, grooves=g),
                          Conditions(OperatingPoint.from_delta_p(1000.0, 0.0)),
                          Physics(leakage=NO_LEAK))
    return out


@pytest.mark.slow
def test_summary_metrics_converge_with_the_step_count(step_count_pair):
    """The summary metrics at N and 2N steps within 5 % (eta_v within
    0.2 %), periodic within 10 revolutions with the mass balance within 0.1 %. Before the
    tolerance fix (a 200 Pa pressure tolerance against the 1 kPa port pressure drop of 0 bar)
    the 726/1452-step pair gave flow ripple 31.5 / 54.7 L/min and eta_v 0.9891 / 0.9776."""
    a, b = (step_count_pair[n].metrics for n in (726, 1452))
    assert b["volumetric_efficiency"] == pytest.approx(a["volumetric_efficiency"], rel=2e-3)
    for k in ("flow_ripple_p2p_lpm", "flow_ripple_rms_lpm", "pressure_ripple_p2p_bar",
              "max_chamber_pressure_bar", "min_chamber_pressure_bar"):
        assert b[k] == pytest.approx(a[k], rel=0.05), k
    for m in (a, b):
        assert m["periodic"] and m["revolutions"] <= 10
        assert abs(m["mass_balance_error"]) <= 1e-3
        budget = m["deficit_budget"]
        assert budget["sum"] == pytest.approx(budget["deficit"], abs=1e-3)


@pytest.fixture(scope="module")
def shipped_like():
    """Ref 2 helical VT, Ref 2 spur single flank (32.01 mm) VT and Ref 2 spur dual flank RT at
    2000 rpm / 200 bar with leakage, 440 steps; the single-flank case also in the pressure
    form of the equations."""
    out = {}
    p = load_design("ref2-helical")
    t = involute_table(p, n_steps=440, casing_radius=CASING_REF2, n_jobs=2)
    from gearmodel.profiles.helical import helix_rotation
    rot = float(helix_rotation(p.width, p.helix_angle, p.teeth, p.module))
    g = gr.lateral_openings(t, gr.helical_section44_layout(p, rot, eta=0.0)).as_dict(p.module)
    op = OperatingPoint.from_delta_p(2000.0, 200.0)
    out["helical-vt"] = simulate(Pump(t, grooves=g), Conditions(op))
    _, t, g = _ref2(32.01e-3)
    out["single"] = simulate(Pump(t, grooves=g), Conditions(op))
    out["single-pressure-form"] = simulate(Pump(t, grooves=g), Conditions(op),
                                           options=SimulationOptions(states="pressure"))
    _, t, g = _ref2(31.79e-3)
    out["dual-rt"] = simulate(Pump(t, grooves=g), Conditions(op, circuit="RT"))
    return out


@pytest.mark.slow
@pytest.mark.parametrize("case", ["helical-vt", "single", "dual-rt"])
@pytest.mark.xdist_group("simulation-shipped")
def test_periodic_state_and_mass_balance_helical_and_single_flank(shipped_like, case):
    """A periodic state within 10 revolutions with the mass balance
    within 0.1 % (was 4.6 % for Ref 2 helical VT, 1.3 % single flank, 5.8 % helical RT in 27
    revolutions). The excess node masses as states conserve the mass in the pump to the
    integration error of rho_ref V(t): measured 1e-8 to 2e-5 (RT), so the bound here is 1e-4
    (the pressure form gave -1.0e-3 for the single-flank case). The RT circuit sizes its
    restriction with the line held at the target, then releases it on the linearised
    line's periodic orbit: 5 revolutions, mean line pressure on target within 0.01 %."""
    m = shipped_like[case].metrics
    assert m["periodic"] and m["revolutions"] <= 10
    assert abs(m["mass_balance_error"]) <= 1e-4
    if case == "dual-rt":
        assert m["revolutions"] <= 6
        assert m["mean_delivery_pressure_bar"] == pytest.approx(201.0, rel=2e-4)


@pytest.mark.slow
@pytest.mark.xdist_group("simulation-shipped")
def test_mass_and_pressure_forms_agree(shipped_like):
    """The two forms of the same equations (excess node masses or pressures as states) give
    the same periodic state: every summary metric within the integration tolerance (0.5 %),
    and the pressure form's mass error is the only real difference (1e-3 against 1e-7)."""
    a, b = shipped_like["single"].metrics, shipped_like["single-pressure-form"].metrics
    for k in ("volumetric_efficiency", "flow_ripple_rms_lpm", "max_chamber_pressure_bar",
              "min_chamber_pressure_bar", "mean_outlet_flow_lpm"):
        assert a[k] == pytest.approx(b[k], rel=5e-3), k
    assert abs(b["mass_balance_error"]) > 10.0 * abs(a["mass_balance_error"])


def test_line_release_on_the_linearised_orbit_closed_form():
    """The RT line's release state (solver._line_ripple_start) against the closed form of
    C dp/dt = m_in(t) - m_r (1 + p / (2 dp)) for a sinusoidal inflow m_in = m_r + a sin(k w t):
    the periodic solution is p(t) = Im(a e^{i k w t} / (i k w C + m_r / (2 dp))), so at t = 0
    p = Im(a / (i k w C + g)) = -a k w C / ((k w C)^2 + g^2)."""
    from gearmodel.simulation.solver import _line_ripple_start

    class Props:
        def density_and_bulk_modulus(self, p):
            return 850.0, 1.5e9

    op = OperatingPoint.from_delta_p(2000.0, 200.0)
    V, m_r, a, k, n = 1e-3, 0.45, 0.02, 22, 3960
    t = np.arange(n) / n * 2.0 * np.pi / op.omega
    m_in = m_r + a * np.sin(k * op.omega * t)
    C, g = V * 850.0 / 1.5e9, m_r / (2.0 * op.delta_p)
    expected = -a * k * op.omega * C / ((k * op.omega * C) ** 2 + g ** 2)
    got = _line_ripple_start(m_in, m_r, V, Props(), op, op.inlet_pressure)
    assert got == pytest.approx(expected, rel=1e-9)


def test_a_revolution_over_its_evaluation_budget_fails_with_the_key():
    """A revolution that needs more ODE evaluations than ``max_evaluations`` ends the run with
    a one-line SolverError naming the key rather than running on; the budget is a count, so the same inputs fail on every machine."""
    from gearmodel.errors import SolverError

    t = involute_table(load_design("ref2-spur"), n_steps=48, n_jobs=1)
    with pytest.raises(SolverError, match=r"revolution 1 took more than "
                                          r"solver\.max_evaluations = 300 ODE evaluations"):
        simulate(Pump(t), Conditions(OperatingPoint.from_delta_p(2000.0, 50.0)),
                 options=SimulationOptions(max_evaluations=300))
    with pytest.raises(ValueError, match=r"options\.max_evaluations = 5: allowed an integer >= 100"):
        SimulationOptions(max_evaluations=5)


def test_simulate_names_the_object_it_expected():
    """The old call form (a table and an operating point) is refused before any work, naming
    the object the argument should be."""
    op = OperatingPoint.from_delta_p(2000.0, 10.0)
    with pytest.raises(TypeError, match=r"pump got object, expected Pump\(table"):
        simulate(object(), Conditions(op))
    with pytest.raises(TypeError, match=r"conditions got OperatingPoint, expected Conditions"):
        simulate(Pump(object()), op)
    with pytest.raises(TypeError, match=r"physics got dict, expected Physics"):
        simulate(Pump(object()), Conditions(op), {"leakage": None})
