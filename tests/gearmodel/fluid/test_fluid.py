"""Fluid properties with aeration and cavitation (Section 5.3, Table 11, Eq 269 of [1]).

Every number is checked against a source independent of :mod:`gearmodel.fluid`: hand values of
Eq 269 and its closed-form integral, a numerical integration of drho/dp = rho/K, finite
differences of the density, Boyle's law with mass conservation and Wood's equation, textbook
values for bubbly liquids, and the printed constants of Eq 186 and Table 11.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from gearmodel import fluid as F
from gearmodel.fluid.cavitation import (
    EQ186,
    CavitationConstants,
    cavitation_rates,
    equilibrium_fractions,
    equilibrium_gas_fraction,
    mixture_bulk_modulus_dynamic,
    mixture_density_dynamic,
    speed_of_sound_dynamic,
)
from gearmodel.fluid.parameters import FLUIDS, Fluid, get_fluid
from gearmodel.fluid.static import (
    bulk_modulus,
    density,
    dynamic_viscosity,
    effective_pressure,
    gas_volume_fraction,
    kinematic_viscosity,
    liquid_bulk_modulus,
    liquid_density,
    properties,
    released_gas_share,
    speed_of_sound,
    total_gas_mass_fraction,
)

T11 = get_fluid("iso-vg46-table11")
F50 = get_fluid("iso-vg46-50c")
OILS = [T11, F50]
BAR = 1e5
P0 = 1.013e5
R_AIR = 8.314462618 / 0.0289647          # J/(kg K), dry air


def k_eq269(p):
    """Eq 269 with the Table 11 numbers (K0 = 1.3704e9 Pa, K1 = 5.6, p0 = 1.013 bar)."""
    return 1.3704e9 + 5.6 * (p - P0)


def rho_liquid_closed_form(p):
    return 850.0 * (k_eq269(p) / 1.3704e9) ** (1.0 / 5.6)


def boyle_mixture(p, released, fl=T11):
    """Mixture of 1 m^3 of liquid at p0 with its gas content, from first principles.

    The total gas would fill X0 of the volume if free at p0 and T: X0/(1-X0) m^3 at (p0, T),
    of mass X0/(1-X0) p0/(R T). A share ``released`` of it is free at pressure p (Boyle's law,
    isothermal), the rest is dissolved in the liquid without volume of its own. Returns the
    free-gas volume fraction, the mixture density and the liquid volume fraction.
    """
    x0, t = fl.dissolved_gas_fraction, fl.temperature
    v_g0 = x0 / (1 - x0)
    m_g = v_g0 * fl.reference_pressure / (R_AIR * t)
    m_l = fl.liquid_density + (1 - released) * m_g
    v_l = m_l / rho_liquid_closed_form(p)
    v_g = released * v_g0 * fl.reference_pressure / p
    a_g = v_g / (v_l + v_g)
    return a_g, (fl.liquid_density + m_g) / (v_l + v_g), 1 - a_g


def fd_log_derivative(fun, p, rel):
    """4th-order central difference of ``fun`` divided by ``fun`` (d ln f / dp)."""
    h = rel * p
    d = (-fun(p + 2 * h) + 8 * fun(p + h) - 8 * fun(p - h) + fun(p - 2 * h)) / (12 * h)
    return d / fun(p)


# ------------------------------------------------------------------------------ fluids

def test_table11_fluid_is_table11():
    f = T11
    assert (f.liquid_density, f.reference_pressure, f.bulk_modulus, f.bulk_modulus_slope) == (
        850.0, 1.013e5, 1.3704e9, 5.6)
    assert f.kinematic_viscosity == 46e-6                     # 46 mm^2/s
    assert (f.vapour_pressure, f.gas_saturation_pressure) == (0.4e5, 1.015e5)
    assert (f.vapour_density, f.dissolved_gas_fraction, f.temperature) == (0.0245, 0.09, 300.0)
    # Figure 96 caption: 50 degC, 9 % gas, p_v = 0.3 bar; Eq 186: p0 = 1.013 bar
    assert (F50.temperature, F50.dissolved_gas_fraction, F50.vapour_pressure) == (
        323.15, 0.09, 0.3e5)
    assert F50.gas_saturation_pressure == 1.013e5


def test_table11_bulk_modulus_erratum():
    # "1.3704 bar" literally: rejected (K(p) < 0 below 0.77 bar with K1 = 5.6, and < 1e6 Pa)
    with pytest.raises(ValueError, match="bulk_modulus"):
        replace(T11, bulk_modulus=1.3704e5)
    # 1.3704e9 Pa: liquid sound speed sqrt(K0/rho0) = 1269.7 m/s, inside the 1250-1450 m/s
    # measured for ISO VG 46 mineral oils at 20-60 degC (1.3-1.8 GPa)
    c0 = speed_of_sound(T11, 2 * BAR)
    assert 1250.0 < c0 < 1450.0
    assert math.sqrt(1.3704e9 / 850.0) == pytest.approx(1269.74, abs=0.01)


def test_get_fluid_unknown_name_lists_names():
    with pytest.raises(ValueError) as e:
        get_fluid("iso-vg32")
    for name in FLUIDS:
        assert name in str(e.value)
    assert get_fluid("stiff") is FLUIDS["stiff"]


def test_stiff_fluid():
    k = 2e11
    f = Fluid.stiff(bulk_modulus=k)
    p = np.array([-1e6, 0.0, 1e3, 1e5, 4e7])
    pe = np.maximum(p, F.MIN_PRESSURE)                    # the clip (exact off (0, 200) Pa)
    rho = 850.0 * np.exp((pe - 101300.0) / k)             # drho/rho = dp/K, K constant
    np.testing.assert_allclose(density(f, p), rho, rtol=1e-14)   # 1 ulp arithmetic
    np.testing.assert_allclose(bulk_modulus(f, p), k, rtol=1e-14)
    np.testing.assert_allclose(speed_of_sound(f, p), np.sqrt(k / rho), rtol=1e-14)
    assert np.all(gas_volume_fraction(f, p) == 0.0)       # no gas release, no cavitation
    dv, dg = cavitation_rates(f, p, 0.0, 0.0)
    assert np.all(dv == 0.0) and np.all(dg == 0.0)
    assert FLUIDS["stiff"].bulk_modulus == 1e11


BAD = [
    ("liquid_density", 0.0), ("liquid_density", -850.0), ("liquid_density", float("nan")),
    ("reference_pressure", 0.0), ("bulk_modulus", 1.3704e5), ("bulk_modulus", float("inf")),
    ("bulk_modulus_slope", -1.0), ("bulk_modulus_slope", 200.0),
    ("kinematic_viscosity", 0.0), ("kinematic_viscosity", "46"),
    ("vapour_pressure", -1.0), ("vapour_pressure", 2e5),        # above gas saturation
    ("gas_saturation_pressure", 0.0), ("gas_saturation_pressure", 1e9),
    ("vapour_density", 0.0), ("vapour_density", 900.0),         # above the liquid density
    ("dissolved_gas_fraction", 1.0), ("dissolved_gas_fraction", -0.01),
    ("temperature", 0.0), ("temperature", True),
    ("pressure_viscosity_coefficient", -1e-8), ("pressure_viscosity_coefficient", 1e-3),
    ("polytropic_index", 0.9), ("polytropic_index", 2.0),
    ("gas_constant", 0.0), ("smoothing", 0.0), ("smoothing", 0.3),
    ("vapour_band", 0.0), ("vapour_band", -1.0),
]


@pytest.mark.parametrize("field,value", BAD)
def test_bad_parameters_name_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        replace(T11, **{field: value})


def test_bad_cavitation_constants_name_the_field():
    for field in ["k11", "k12", "k21", "k22", "tau", "pressure_unit", "switch_width",
                  "sqrt_regularisation"]:
        with pytest.raises(ValueError, match=field):
            CavitationConstants(**{field: 0.0})
    assert (EQ186.k11, EQ186.k12, EQ186.k21, EQ186.k22, EQ186.tau) == (
        0.0004, 0.2, 0.8, 0.2, 0.04)                            # Eq 186


# ------------------------------------------------------------------------ static model

def test_liquid_density_closed_form_at_200_bar():
    p = 200 * BAR
    # hand value of Eq 269: 1.3704e9 + 5.6 (2e7 - 1.013e5) = 1.48183272e9 Pa
    assert liquid_bulk_modulus(T11, p) == pytest.approx(1.48183272e9, rel=1e-15)
    # 850 (1.48183272/1.3704)^(1/5.6) = 861.9494 kg/m^3 (hand value, 4 decimals)
    assert liquid_density(T11, p) == pytest.approx(861.9494, abs=5e-5)
    # independent: integrate drho/dp = rho/K(p) from p0 (rtol of the integrator 1e-12)
    sol = solve_ivp(lambda q, r: r / k_eq269(q), (P0, p), [850.0], rtol=1e-12, atol=1e-12)
    assert liquid_density(T11, p) == pytest.approx(sol.y[0, -1], rel=1e-10)
    # above the gas saturation pressure the mixture is the liquid
    assert density(T11, p) == pytest.approx(rho_liquid_closed_form(p), rel=1e-14)


def test_liquid_properties_without_slope_are_exponential():
    f = replace(T11, bulk_modulus_slope=0.0)               # K1 -> 0 limit of Eq 269
    p = np.array([1e3, 1e5, 1e7, 4e7])
    np.testing.assert_allclose(liquid_density(f, p), 850 * np.exp((p - P0) / 1.3704e9),
                               rtol=1e-14)
    # and K1 = 1e-9 is continuous with it (log1p form; difference O(K1 x^2))
    g = replace(T11, bulk_modulus_slope=1e-9)
    np.testing.assert_allclose(liquid_density(g, p), liquid_density(f, p), rtol=1e-12)


@pytest.mark.parametrize("fl", OILS, ids=lambda f: f.name)
def test_bulk_modulus_is_rho_dp_drho(fl):
    # 0.01-400 bar, log grid plus dense grids over the release and vapour corners.
    p = np.concatenate([np.geomspace(1e3, 4e7, 4000),
                        np.linspace(0.5 * fl.vapour_pressure, 1.03 * fl.gas_saturation_pressure,
                                    4000),
                        fl.gas_saturation_pressure - np.geomspace(1e-1, 1e3, 100),
                        fl.vapour_pressure + np.linspace(-500.0, 500.0, 101)])
    k_fd = 1.0 / fd_log_derivative(lambda q: density(fl, q), p, rel=1e-5)
    # Tolerance 5e-5: truncation of the 4th-order difference within a few steps of the
    # rounded corners, where the density is only C2 (measured max 1.3e-5), plus round-off
    # eps K / h <= 2e-7.
    np.testing.assert_allclose(bulk_modulus(fl, p), k_fd, rtol=5e-5)


@pytest.mark.parametrize("fl", OILS, ids=lambda f: f.name)
def test_gas_free_above_gas_saturation(fl):
    p = np.concatenate([fl.gas_saturation_pressure + np.array([0.0, 1e-6, 1.0, 1e3]),
                        np.geomspace(1.1e5, 1e9, 50)])
    # rho = 1/(1/rho_l) and K = 1/(1/K_l): 2 ulp
    np.testing.assert_allclose(density(fl, p), liquid_density(fl, p), rtol=1e-15)
    np.testing.assert_allclose(bulk_modulus(fl, p), liquid_bulk_modulus(fl, p), rtol=1e-15)
    assert np.all(gas_volume_fraction(fl, p) == 0.0)
    # a fluid with no gas and no vapour is the liquid at every pressure
    g = replace(fl, dissolved_gas_fraction=0.0, vapour_pressure=0.0)
    q = np.geomspace(300.0, 1e9, 200)
    np.testing.assert_allclose(density(g, q), liquid_density(g, q), rtol=1e-15)
    np.testing.assert_allclose(bulk_modulus(g, q), liquid_bulk_modulus(g, q), rtol=1e-15)


def test_speed_of_sound_of_the_liquid():
    # Eq 189 with the 200 bar hand values: sqrt(1.48183272e9 / 861.9494) = 1311.169 m/s
    assert speed_of_sound(T11, 200 * BAR) == pytest.approx(1311.169, abs=1e-3)
    # 100 bar: K = 1.3704e9 + 5.6 (1e7 - 1.013e5) = 1.42583272e9, rho from Eq 269
    p = 100 * BAR
    assert speed_of_sound(T11, p) == pytest.approx(
        math.sqrt(k_eq269(p) / rho_liquid_closed_form(p)), rel=1e-14)


def test_speed_of_sound_collapses_below_gas_saturation():
    """Figure 100: the speed of sound drops to close to zero at the saturation pressure."""
    fl = T11
    p = np.geomspace(1e3, 4e7, 20001)
    c = speed_of_sound(fl, p)
    c_liq = np.sqrt(liquid_bulk_modulus(fl, p) / liquid_density(fl, p))
    above = p >= fl.gas_saturation_pressure
    np.testing.assert_allclose(c[above], c_liq[above], rtol=1e-14)
    assert c_liq.min() > 1269.0
    # once the release is under way (below the rounded corner) c < 2 % of the liquid value
    span = fl.gas_saturation_pressure - fl.vapour_pressure
    low = p <= fl.gas_saturation_pressure - 2 * fl.smoothing * span
    assert c[low].max() < 25.0
    # the minimum between the saturation pressures: below the rounded release corners
    mid = (p > fl.vapour_pressure) & (p < fl.gas_saturation_pressure)
    assert 13.0 < c[mid].min() < 16.0
    # the global minimum lies in the vapour band (equilibrium vaporisation is softer still)
    assert p[np.argmin(c)] < fl.vapour_pressure
    # the CFD study quotes "even lower than 10 m/s" downstream of the backlash (Section 6.4.7)
    assert c.min() < 10.0


def test_wood_equation_at_the_vapour_pressure():
    # at p_v all gas is free (r = 1, dr/dp = 0) and no vapour has formed (beta = 0): the
    # equilibrium mixture is the frozen bubbly mixture of Wood's equation
    # 1/K = alpha_g/p + alpha_l/K_l (isothermal gas), rho from mass conservation.
    p = T11.vapour_pressure
    a_g, rho, a_l = boyle_mixture(p, released=1.0)
    k = 1.0 / (a_g / p + a_l / k_eq269(p))
    pr = properties(T11, p)
    # rtol 1e-12: same physics, different arithmetic (total gas fraction vs basis of 1 m^3)
    assert pr.free_gas_volume_fraction == pytest.approx(a_g, rel=1e-12)
    assert pr.vapour_volume_fraction == 0.0
    assert pr.density == pytest.approx(rho, rel=1e-12)
    assert pr.bulk_modulus == pytest.approx(k, rel=1e-12)
    assert pr.speed_of_sound == pytest.approx(math.sqrt(k / rho), rel=1e-12)
    assert pr.speed_of_sound == pytest.approx(17.139, abs=1e-3)      # 0.4 bar key number


def test_gas_volume_fraction_and_henry_law():
    fl = T11
    p_mid = 0.5 * (fl.gas_saturation_pressure + fl.vapour_pressure)
    # middle of Eq 183's interval: exactly half the gas is free (rounding is symmetric)
    assert released_gas_share(fl, p_mid) == pytest.approx(0.5, abs=1e-15)
    a_g, rho, _ = boyle_mixture(p_mid, released=0.5)
    assert gas_volume_fraction(fl, p_mid) == pytest.approx(a_g, rel=1e-12)
    assert density(fl, p_mid) == pytest.approx(rho, rel=1e-12)
    # released share: 0 above p_gs, 1 below p_v, within smoothing/(1 - 2 smoothing) of the
    # straight line of Eq 183 and monotone
    p = np.linspace(0.2 * BAR, 1.2 * BAR, 5001)
    r = released_gas_share(fl, p)
    lin = np.clip((fl.gas_saturation_pressure - p) / (fl.gas_saturation_pressure
                                                      - fl.vapour_pressure), 0, 1)
    assert np.all(r[p >= fl.gas_saturation_pressure] == 0.0)
    assert np.all(r[p <= fl.vapour_pressure] == 1.0)
    assert np.abs(r - lin).max() <= fl.smoothing / (1 - 2 * fl.smoothing) + 1e-12
    assert np.all(np.diff(r) <= 0.0)
    # volume fractions add up and stay in [0, 1]
    pr = properties(fl, p)
    assert np.all((pr.gas_volume_fraction >= 0) & (pr.gas_volume_fraction <= 1))
    np.testing.assert_allclose(pr.gas_volume_fraction,
                               pr.free_gas_volume_fraction + pr.vapour_volume_fraction,
                               rtol=1e-15)
    assert released_gas_share(replace(fl, dissolved_gas_fraction=0.0), p_mid) == 0.0


def test_vapour_band_speed_of_sound():
    # gas-free oil in the linear part of the vapour ramp: 1/K = (d rho_lv/dp)/rho_lv with
    # d rho_lv/dp ~ rho_l / ((1 - 2 h) band) gives c^2 = (1 - 2 h) band / rho_l whatever the
    # vapour share (neglected: rho_v/rho_l ~ 3e-5 and the vapour compressibility ~ 1e-5).
    fl = replace(T11, dissolved_gas_fraction=0.0)
    band = fl.vapour_pressure
    p = fl.vapour_pressure - band * np.linspace(0.15, 0.85, 8)
    expected = np.sqrt((1 - 2 * fl.smoothing) * band / rho_liquid_closed_form(p))
    np.testing.assert_allclose(speed_of_sound(fl, p), expected, rtol=2e-4)
    # the vapour volume share is linear there: beta = (x - h)/(1 - 2h) of the oil phase
    x = (fl.vapour_pressure - p) / band
    np.testing.assert_allclose(gas_volume_fraction(fl, p),
                               (x - fl.smoothing) / (1 - 2 * fl.smoothing), rtol=1e-4)
    # a narrower band is stiffer in proportion to its width: c ~ sqrt(band)
    g = replace(fl, vapour_band=0.1 * band)
    q = fl.vapour_pressure - 0.05 * band
    assert speed_of_sound(g, q) == pytest.approx(
        math.sqrt(0.9 * 0.1 * band / rho_liquid_closed_form(q)), rel=2e-4)


def test_viscosities():
    p = np.array([-1e5, 0.5 * BAR, 1 * BAR, 200 * BAR])
    assert np.all(kinematic_viscosity(T11, p) == 46e-6)            # Table 11, constant
    # mu = rho nu: 861.9494 kg/m^3 * 46e-6 m^2/s = 0.0396497 Pa s at 200 bar (gas-free)
    assert dynamic_viscosity(T11, 200 * BAR) == pytest.approx(861.9494 * 46e-6, rel=1e-7)
    np.testing.assert_allclose(dynamic_viscosity(T11, p), density(T11, p) * 46e-6, rtol=1e-15)
    # Barus: nu0 exp(a (p - p0)), a = 2e-8 1/Pa (typical mineral oil)
    g = replace(T11, pressure_viscosity_coefficient=2e-8)
    assert kinematic_viscosity(g, 200 * BAR) == pytest.approx(
        46e-6 * math.exp(2e-8 * (2e7 - P0)), rel=1e-14)
    assert kinematic_viscosity(g, P0) == pytest.approx(46e-6, rel=1e-15)


def test_properties_match_the_functions_and_keep_shapes():
    p = np.geomspace(1e3, 4e7, 60).reshape(3, 4, 5)
    pr = properties(T11, p)
    for field, fun in [("density", density), ("bulk_modulus", bulk_modulus),
                       ("speed_of_sound", speed_of_sound),
                       ("dynamic_viscosity", dynamic_viscosity),
                       ("kinematic_viscosity", kinematic_viscosity),
                       ("gas_volume_fraction", gas_volume_fraction)]:
        assert getattr(pr, field).shape == p.shape
        np.testing.assert_array_equal(getattr(pr, field), fun(T11, p))
    np.testing.assert_array_equal(pr.effective_pressure, p)        # all above 200 Pa
    assert np.ndim(density(T11, 1e5)) == 0
    assert isinstance(float(speed_of_sound(T11, 1e5)), float)


def test_effective_pressure_is_a_c1_clip():
    pm = F.MIN_PRESSURE
    p = np.array([-1e300, -1.0, 0.0, pm, 2 * pm, 1e5, 1e10, 1e300])
    np.testing.assert_array_equal(effective_pressure(p),
                                  [pm, pm, pm, 1.25 * pm, 2 * pm, 1e5, 1e10, 1e10])
    e = 1e-6
    for pc in [0.0, 2 * pm]:                                        # slopes 0 and 1
        s_left = (effective_pressure(pc) - effective_pressure(pc - e)) / e
        s_right = (effective_pressure(pc + e) - effective_pressure(pc)) / e
        assert s_left == pytest.approx(s_right, abs=1e-5)


def test_properties_are_continuous_and_c1_at_the_corners():
    fl = T11
    h = fl.smoothing
    span = fl.gas_saturation_pressure - fl.vapour_pressure
    corners = [fl.gas_saturation_pressure - 2 * h * span, fl.vapour_pressure + 2 * h * span,
               fl.vapour_pressure, fl.vapour_pressure - 2 * h * fl.vapour_pressure]
    e = 1e-3
    for fun in [density, bulk_modulus, speed_of_sound]:
        for pc in corners:
            a, b, c = fun(fl, np.array([pc - e, pc, pc + e]))
            assert abs(c - a) / b < 1e-6                           # no jump
            # one-sided slopes agree: their difference (O(e) times the curvature) is below
            # 1e-6 of the value per Pa, whereas the slopes themselves reach 1e-4 of it per
            # Pa here, and a kink over these ~1 kPa wide corners would show ~1e-3 per Pa
            assert abs((c - b) / e - (b - a) / e) < 1e-6 * b
    # at p_gs the release starts as t^2: K drops by 3 decades over ~6 kPa, yet the slope
    # from below tends to the liquid slope K1 = 5.6 linearly in the distance to p_gs
    pc = fl.gas_saturation_pressure

    def k(q):
        return bulk_modulus(fl, q)

    assert abs(k(pc + e) - k(pc - e)) / k(pc) < 1e-9
    s = [(k(pc) - k(pc - d)) / d - 5.6 for d in (1e-2, 1e-3)]
    assert s[0] / s[1] == pytest.approx(10.0, rel=0.05)


def test_key_numbers_table11():
    # values reported to the lead engineer (regression, 5 significant digits)
    expected = {  # p [Pa]: (rho [kg/m^3], K [Pa], c [m/s])
        1.0e5: (849.88, 3.6736e6, 65.746),
        0.7e5: (791.84, 2.9542e5, 19.315),
        0.4e5: (679.81, 1.9969e5, 17.139),
        100e5: (856.04, 1.4258e9, 1290.6),
        200e5: (861.95, 1.4818e9, 1311.2),
    }
    for p, (rho, k, c) in expected.items():
        pr = properties(T11, p)
        assert pr.density == pytest.approx(rho, rel=1e-4)
        assert pr.bulk_modulus == pytest.approx(k, rel=1e-4)
        assert pr.speed_of_sound == pytest.approx(c, rel=1e-4)


ALL_STATIC = [density, bulk_modulus, dynamic_viscosity, kinematic_viscosity,
              gas_volume_fraction, speed_of_sound, liquid_density, liquid_bulk_modulus,
              released_gas_share, equilibrium_gas_fraction]
EXTREMES = np.array([-1e308, -1e6, -1.0, -0.0, 0.0, 5e-324, 1e-300, 1.0, 199.999, 200.0,
                     3e4, 4e4, 1.015e5, 1e9, 1e10, 1e12, 1e308])


def _assert_finite(fl, p, f_v, f_g):
    for fun in ALL_STATIC:
        v = np.asarray(fun(fl, p))
        assert np.all(np.isfinite(v)), fun.__name__
    pr = properties(fl, p)
    assert np.all(pr.density > 0) and np.all(pr.bulk_modulus > 0)
    assert np.all(pr.speed_of_sound > 0) and np.all(pr.dynamic_viscosity > 0)
    for v in (*cavitation_rates(fl, p, f_v, f_g), *equilibrium_fractions(fl, p),
              mixture_density_dynamic(fl, p, f_v, f_g),
              mixture_bulk_modulus_dynamic(fl, p, f_v, f_g),
              speed_of_sound_dynamic(fl, p, f_v, f_g)):
        assert np.all(np.isfinite(v))


def test_no_nan_inf_or_warning_at_extreme_pressures():
    # RuntimeWarning is an error in this project's pytest configuration
    for fl in [*FLUIDS.values(), replace(T11, pressure_viscosity_coefficient=1e-7,
                                         polytropic_index=1.4, bulk_modulus_slope=0.0,
                                         bulk_modulus=1e6)]:
        _assert_finite(fl, EXTREMES, 0.5, 0.5)
        _assert_finite(fl, EXTREMES, np.array(-0.5), np.array(1.5))


@settings(max_examples=150, deadline=None)
@given(p=st.lists(st.floats(-1e6, 1e9), min_size=1, max_size=8),
       f_v=st.floats(-0.5, 1.5), f_g=st.floats(-0.5, 1.5),
       name=st.sampled_from(sorted(FLUIDS)))
def test_no_nan_inf_or_warning_property(p, f_v, f_g, name):
    _assert_finite(FLUIDS[name], np.array(p), f_v, f_g)


def test_pressure_ode_of_a_closed_chamber_conserves_mass():
    # what the simulator does: dp/dt = -K/V dV/dt for a closed chamber whose volume grows by
    # 30 % (into gas release and the vapour band) and returns. Mass rho(p) V must stay
    # constant: the integrator's error (rtol 1e-8 over ~2000 steps) allows ~1e-6; a K that
    # is not rho dp/drho would drift by the percent.
    v0, w = 1e-6, 2 * np.pi * 50

    def vol(t):
        return v0 * (1 + 0.15 * (1 - np.cos(w * t)))

    def rhs(t, y):
        return -bulk_modulus(T11, y[0]) / vol(t) * v0 * 0.15 * w * np.sin(w * t)

    sol = solve_ivp(rhs, (0, 0.02), [1.2e5], method="LSODA", rtol=1e-8, atol=1e-3)
    assert sol.status == 0
    assert sol.y[0].min() < T11.vapour_pressure                      # into the vapour band
    m = density(T11, sol.y[0]) * vol(sol.t)
    assert np.abs(m / m[0] - 1).max() < 1e-5


# ----------------------------------------------------------------------- dynamic model

def test_total_gas_mass_fraction():
    # 9 % of the volume at 1.013 bar, 300 K: X0/(1-X0) p0/(R T) kg of air per 850 kg of oil
    m_g = 0.09 / 0.91 * 1.013e5 / (R_AIR * 300.0)
    assert total_gas_mass_fraction(T11) == pytest.approx(m_g / (850.0 + m_g), rel=1e-12)
    assert total_gas_mass_fraction(T11) == pytest.approx(1.3685e-4, rel=1e-4)


def test_dynamic_density_and_bulk_modulus_are_eq184():
    p = np.geomspace(1e3, 4e7, 500)
    f_v, f_g = 2e-6, 0.6 * total_gas_mass_fraction(T11)
    rho = mixture_density_dynamic(T11, p, f_v, f_g)
    rho_g = p / (R_AIR * 300.0)                                 # ideal gas, isothermal
    rho_v = 0.0245 * p / 0.4e5                                  # vapour at p_v = 0.4 bar
    rho_l = rho_liquid_closed_form(p)
    expected = 1.0 / (f_v / rho_v + f_g / rho_g + (1 - f_v - f_g) / rho_l)
    np.testing.assert_allclose(rho, expected, rtol=1e-12)
    # K is rho dp/drho at frozen mass fractions (4th-order difference, rel step 1e-4: smooth)
    k_fd = 1.0 / fd_log_derivative(lambda q: mixture_density_dynamic(T11, q, f_v, f_g), p, 1e-4)
    np.testing.assert_allclose(mixture_bulk_modulus_dynamic(T11, p, f_v, f_g), k_fd, rtol=1e-7)


def test_wood_equation_dynamic():
    # Wood (1930): 1/(rho c^2) = sum alpha_i/(rho_i c_i^2), c_l = sqrt(K_l/rho_l),
    # c_g = sqrt(lambda p/rho_g) = sqrt(R T) for the isothermal gas
    p = 1e5
    rho_l, rho_g = rho_liquid_closed_form(p), p / (R_AIR * 300.0)
    for a_g in [1e-4, 0.01, 0.1, 0.5, 0.9]:
        f_g = a_g * rho_g / (a_g * rho_g + (1 - a_g) * rho_l)   # mass fraction of that volume
        rho = a_g * rho_g + (1 - a_g) * rho_l
        inv = a_g / (rho_g * R_AIR * 300.0) + (1 - a_g) / (rho_l * k_eq269(p) / rho_l)
        c = 1.0 / math.sqrt(rho * inv)
        assert speed_of_sound_dynamic(T11, p, 0.0, f_g) == pytest.approx(c, rel=1e-12)
        assert mixture_density_dynamic(T11, p, 0.0, f_g) == pytest.approx(rho, rel=1e-12)
    # textbook minimum at alpha = 1/2: c ~ sqrt(4 p / rho_l) = 21.69 m/s at 1 bar (neglects
    # rho_g/rho_l = 1.4e-3 and p/K_l = 7e-5, so within 1e-3)
    f_g = rho_g / (rho_g + rho_l)
    assert speed_of_sound_dynamic(T11, p, 0.0, f_g) == pytest.approx(
        math.sqrt(4 * p / 850.0), rel=1e-3)
    # air-water at 1 atm, isothermal: about 20 m/s (Brennen, Fundamentals of Multiphase Flow)
    water = Fluid(liquid_density=998.0, reference_pressure=101325.0, bulk_modulus=2.2e9,
                  bulk_modulus_slope=0.0, kinematic_viscosity=1e-6, vapour_pressure=2339.0,
                  gas_saturation_pressure=101325.0, vapour_density=0.0173,
                  dissolved_gas_fraction=0.02, temperature=293.15)
    rg = 101325.0 / (R_AIR * 293.15)
    assert speed_of_sound_dynamic(water, 101325.0, 0.0, rg / (rg + 998.0)) == pytest.approx(
        20.1, abs=0.1)


@pytest.mark.parametrize("fl", OILS, ids=lambda f: f.name)
def test_dynamic_equilibrium_matches_the_static_model(fl):
    # f_v = 0 and f_g = f_gH(p) (Eq 183) above p_v: the static mixture, and the frozen
    # (Eq 184) bulk modulus is never below the equilibrium one (mass transfer softens)
    p = np.concatenate([np.geomspace(fl.vapour_pressure, 4e7, 400), [fl.vapour_pressure]])
    f_v, f_g = equilibrium_fractions(fl, p)
    assert np.all(f_v == 0.0)
    np.testing.assert_allclose(mixture_density_dynamic(fl, p, f_v, f_g), density(fl, p),
                               rtol=1e-13)
    k_dyn = mixture_bulk_modulus_dynamic(fl, p, f_v, f_g)
    assert np.all(k_dyn >= bulk_modulus(fl, p) * (1 - 1e-13))
    # where no mass transfer happens (gas-free, or at p_v) they are equal
    same = (p >= fl.gas_saturation_pressure) | (p == fl.vapour_pressure)
    np.testing.assert_allclose(k_dyn[same], bulk_modulus(fl, p[same]), rtol=1e-13)


def test_eq183_branches():
    fl = F50                                                    # p0 = 1.013, p_v = 0.3 bar
    f_g0 = total_gas_mass_fraction(fl)
    assert equilibrium_gas_fraction(fl, 0.2 * BAR) == f_g0     # p <= p_v: all gas free
    assert equilibrium_gas_fraction(fl, 0.3 * BAR) == f_g0
    assert equilibrium_gas_fraction(fl, 1.013e5) == 0.0        # p >= p0: all dissolved
    assert equilibrium_gas_fraction(fl, 5 * BAR) == 0.0
    # p_v < p < p0: f_g0 (1 - (p - p_v)/(p0 - p_v)) = f_g0/2 at the middle
    assert equilibrium_gas_fraction(fl, 0.6565 * BAR) == pytest.approx(0.5 * f_g0, rel=1e-12)


def test_cavitation_rates_eq181_eq182_numbers():
    fl = F50
    f_g0 = total_gas_mass_fraction(fl)
    p_mid = 0.6565 * BAR                                        # f_gH = f_g0 / 2
    # release from f_g = 0: k21/tau (f_gH - f_g) sqrt(p0 - p) = 20 * f_g0/2 * sqrt(35650 Pa);
    # rtol 1e-6 covers the sqrt regularisation (0.75 delta^2/x^2 = 6e-8)
    dv, dg = cavitation_rates(fl, p_mid, 0.0, 0.0)
    assert dg == pytest.approx(0.8 / 0.04 * 0.5 * f_g0 * math.sqrt(101300 - 65650), rel=1e-6)
    assert dv == 0.0
    # absorption at 100 bar of f_g = f_g0: -k22/tau f_g sqrt(p - p0)
    _, dg = cavitation_rates(fl, 100 * BAR, 0.0, f_g0)
    assert dg == pytest.approx(-0.2 / 0.04 * f_g0 * math.sqrt(1e7 - 101300), rel=1e-6)
    # condensation at 1 bar: -k12/tau f_v sqrt(p - p_v)
    dv, _ = cavitation_rates(fl, 1 * BAR, 0.01, 0.0)
    assert dv == pytest.approx(-0.2 / 0.04 * 0.01 * math.sqrt(1e5 - 3e4), rel=1e-6)
    # evaporation at 0.1 bar: k11/tau (1 - f_g0 - f_v)
    dv, _ = cavitation_rates(fl, 0.1 * BAR, 0.2, 0.0)
    assert dv == pytest.approx(0.0004 / 0.04 * (1 - f_g0 - 0.2), rel=1e-14)
    # in bar under the square roots instead of Pa: sqrt(1e5) times slower
    c_bar = CavitationConstants(pressure_unit=1e5)
    _, dg_bar = cavitation_rates(fl, p_mid, 0.0, 0.0, constants=c_bar)
    assert dg_bar == pytest.approx(cavitation_rates(fl, p_mid, 0.0, 0.0)[1] / math.sqrt(1e5),
                                   rel=1e-12)


@pytest.mark.parametrize("fl", OILS, ids=lambda f: f.name)
def test_cavitation_rates_equilibrium_and_signs(fl):
    p = np.concatenate([np.geomspace(500.0, 50 * BAR, 400),
                        fl.vapour_pressure - np.linspace(0, 1500, 31)])
    f_v, f_g = equilibrium_fractions(fl, p)
    dv, dg = cavitation_rates(fl, p, f_v, f_g)
    assert np.all(np.abs(dv) < 1e-15) and np.all(dg == 0.0)   # f_g: exact zero by form
    f_g0 = total_gas_mass_fraction(fl)
    away = np.abs(p - fl.gas_saturation_pressure) > 100.0      # sqrt(|p - p0|) > 0 there
    d = 1e-3 * f_g0
    assert np.all(cavitation_rates(fl, p, f_v, f_g - d)[1][away] > 0)    # release
    assert np.all(cavitation_rates(fl, p, f_v, f_g + d)[1][away] < 0)    # absorption
    # vapour: condenses above p_v, evaporates below p_v - switch_width
    hi, lo = p > fl.vapour_pressure + 100.0, p < fl.vapour_pressure - EQ186.switch_width
    assert np.all(cavitation_rates(fl, p[hi], 0.01, 0.0)[0] < 0)
    assert np.all(cavitation_rates(fl, p[hi], -0.01, 0.0)[0] > 0)        # overshoot restored
    assert np.all(cavitation_rates(fl, p[lo], 0.5, 0.0)[0] > 0)
    assert np.all(cavitation_rates(fl, p[lo], 1.0, 0.0)[0] < 0)
    # rates are continuous in f_g across f_gH and in p across p_v, p_gs
    e = 1e-9 * f_g0
    for q in [0.5 * (fl.vapour_pressure + fl.gas_saturation_pressure), 5 * BAR]:
        fq = equilibrium_gas_fraction(fl, q)
        lo_, hi_ = cavitation_rates(fl, q, 0.0, np.array([fq - e, fq + e]))[1]
        assert abs(hi_ - lo_) < 3e-6 * abs(cavitation_rates(fl, q, 0.0, fq - 1e-3 * f_g0)[1])
    for pc in [fl.vapour_pressure, fl.gas_saturation_pressure]:
        a, b = cavitation_rates(fl, np.array([pc - 1e-4, pc + 1e-4]), 0.01, 0.5 * f_g0)
        assert abs(a[1] - a[0]) < 1e-6 and abs(b[1] - b[0]) < 1e-6


def test_cavitation_rates_broadcast():
    p = np.linspace(0.1 * BAR, 2 * BAR, 7)
    dv, dg = cavitation_rates(T11, p, 0.0, np.zeros((3, 1)))
    assert dv.shape == dg.shape == (3, 7)
    dv, dg = cavitation_rates(T11, 0.5 * BAR, 0.0, 0.0)
    assert np.ndim(dv) == 0 and np.ndim(dg) == 0
