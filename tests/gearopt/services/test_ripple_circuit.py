"""``gearopt.services.ripple_circuit``: the linearized pump outlet and load of a prepared
simulation (Ref 2 spur at 31.79 mm, a 110-step chamber table built once).

Independent references: ``C = V / K`` (Eq 272) with the port volumes' documented defaults
(outlet 2 V_d, line 10 V_d) and the fluid model's bulk modulus at the outlet pressure; the
orifice resistance ``rho Q / (c_q^2 A^2)`` (Eq 274) with the default port area
``4 (r_a - r_r) b``; the restriction sized to pass ``Q`` at ``dp``, ``R_r = 2 dp / Q`` (Eq 273);
the secant capacitance of the sealed space (``C1 dp rho_hi = V (rho_hi - rho_lo)``, the mass
carried) and its small-dp limit ``V / K``; the closed-form transfer of one and two RC nodes.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearmodel.fluid.parameters import get_fluid
from gearmodel.fluid.static import bulk_modulus, density
from gearopt.services.ripple_circuit import (
    circuit_elements,
    kinematic_prep,
    kinematic_solution,
    load_chain,
    pressurization_chain,
)
from gearopt.services.simulate import build_table, prepare_input

CASE = {"steps": 110, "center_distance_mm": 31.79}


@pytest.fixture(scope="module")
def case():
    rt = prepare_input("ref2-spur", {**CASE, "circuit": "RT"})
    vt = prepare_input("ref2-spur", {**CASE, "circuit": "VT"})
    return rt, vt, build_table(rt)


def test_rt_elements_are_the_closed_forms(case):
    rt, _, table = case
    el = circuit_elements(rt, table)
    op = rt.operating_point
    assert op.delta_p == pytest.approx(200e5) and op.speed_rpm == 2000.0   # the file defaults
    f = get_fluid(rt.fluid)
    K = float(bulk_modulus(f, op.outlet_pressure))
    rho = float(density(f, op.outlet_pressure))
    q = table.displacement * 2000.0 / 60.0
    assert el["mean_flow"] == pytest.approx(q, rel=1e-14)
    assert el["bulk_modulus"] == pytest.approx(K, rel=1e-14)
    v_out = 2.0 * table.displacement + table.fixed_out + np.mean(table.var_out)
    assert el["C_o"] == pytest.approx(v_out / K, rel=1e-12)
    assert el["C_l"] == pytest.approx(10.0 * table.displacement / K, rel=1e-12)
    area = 4.0 * (table.outer_radius - table.root_radius) * table.width
    assert el["R_p"] == pytest.approx(rho * q / (el["cq"] ** 2 * area ** 2), rel=1e-12)
    assert el["R_r"] == pytest.approx(2.0 * 200e5 / q, rel=1e-12)
    # the restriction passes the mean flow at dp: Q = A c_q sqrt(2 dp / rho) (Eq 273) gives
    # the linear resistance rho Q / (c_q A)^2 = 2 dp / Q
    a_r = q / (el["cq"] * math.sqrt(2 * 200e5 / rho))
    assert rho * q / (el["cq"] * a_r) ** 2 == pytest.approx(el["R_r"], rel=1e-12)


def test_vt_has_no_line(case):
    rt, vt, table = case
    el, er = circuit_elements(vt, table), circuit_elements(rt, table)
    assert "C_l" not in el and "R_r" not in el
    for k in ("C_o", "R_p", "C1", "V_ts", "mean_flow"):
        assert el[k] == er[k]


def test_space_capacitance_is_the_secant_of_the_fluid_model(case):
    rt, _, table = case
    el = circuit_elements(rt, table)
    op = rt.operating_point
    f = get_fluid(rt.fluid)
    rho_hi, rho_lo = float(density(f, op.outlet_pressure)), float(density(f, op.inlet_pressure))
    assert el["C1"] * op.delta_p * rho_hi == pytest.approx(el["V_ts"] * (rho_hi - rho_lo),
                                                           rel=1e-12)
    v_max = max(float(np.max(v)) for k, v in table.volumes.items() if k.startswith("V"))
    assert el["V_ts"] == v_max
    # a tooth space holds less than 1/z of the annulus between root and tip circles
    annulus = math.pi * (table.outer_radius ** 2 - table.root_radius ** 2) * table.width
    assert 0.3 * annulus / table.teeth < el["V_ts"] < annulus / table.teeth


def test_space_capacitance_tends_to_v_over_k(case):
    _, _, table = case
    small = prepare_input("ref2-spur", {**CASE, "circuit": "VT", "inlet_bar": 100.0,
                                        "delta_p_bar": 0.01})
    el = circuit_elements(small, table)
    assert el["C1"] == pytest.approx(el["V_ts"] / el["bulk_modulus"], rel=1e-4)
    zero = circuit_elements(kinematic_prep(small), table)          # dp = 0: V / K exactly
    assert zero["C1"] == pytest.approx(zero["V_ts"] / zero["bulk_modulus"], rel=1e-14)


def test_kinematic_prep_is_vt_at_zero_dp(case):
    rt, _, _ = case
    k = kinematic_prep(rt)
    assert k.circuit == "VT" and k.operating_point.delta_p == 0.0
    assert k.operating_point.speed_rpm == rt.operating_point.speed_rpm
    assert k.steps == rt.steps


def test_load_chains_have_the_closed_form_transfer(case):
    rt, vt, table = case
    w = np.array([1.0, 2 * math.pi * 11 * 2000 / 60, 1e4, 1e6])
    e = circuit_elements(vt, table)
    h = load_chain(e).transfer(w, 0, 0)
    assert np.allclose(h, 1.0 / (1.0 + 1j * w * e["R_p"] * e["C_o"]), rtol=1e-10, atol=0)
    e = circuit_elements(rt, table)
    h = load_chain(e).transfer(w, 0, 0)
    z_line = e["R_r"] / (1.0 + 1j * w * e["R_r"] * e["C_l"])
    assert np.allclose(h, 1.0 / (1.0 + 1j * w * e["C_o"] * (e["R_p"] + z_line)), rtol=1e-10, atol=0)
    assert abs(load_chain(e).transfer(1e-9, 0, 0) - 1.0) < 1e-9     # DC: all flow passes
    c = pressurization_chain(e, 1e9)
    assert c.capacitances == (e["C1"], e["C_o"], e["C_l"])
    assert c.resistances == (1e9, e["R_p"], e["R_r"])
    assert pressurization_chain(circuit_elements(vt, table), 1e9).size == 2


def test_kinematic_solution_filters_by_rt_over_vt(case):
    rt, vt, table = case
    assert kinematic_solution(None, rt, vt, table) is None
    q0 = np.cos(np.arange(64) * 2 * math.pi * 11 / 64)
    assert kinematic_solution(q0, vt, vt, table) is q0                # VT: unchanged
    p0 = kinematic_prep(rt)
    out = kinematic_solution(q0 + 2.0, rt, p0, table)
    w = 11 * rt.operating_point.omega
    gain = (load_chain(circuit_elements(rt, table)).transfer(w, 0, 0)
            / load_chain(circuit_elements(p0, table)).transfer(w, 0, 0))
    n = np.arange(64) * 2 * math.pi * 11 / 64
    assert np.allclose(out, 2.0 + abs(gain) * np.cos(n + np.angle(gain)), atol=1e-12)
