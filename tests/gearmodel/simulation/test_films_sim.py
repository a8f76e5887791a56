"""The simulator with the Reynolds films (Section 5.9): mass conservation with the films in the
network, the axial static loads against Eq 259, and a floating driver without a piston that
reaches its bottom bushing as a failed balance with its time."""

from __future__ import annotations

import numpy as np
import pytest

from gearmodel.chambers.revolution import chamber_areas
from gearmodel.chambers.table import involute_table_from_chambers
from gearmodel.data.design_files import load_design
from gearmodel.lubrication.films import LateralSettings
from gearmodel.simulation.inputs import Conditions, Physics, Pump
from gearmodel.simulation.lateral import BalanceFailed
from gearmodel.simulation.options import OperatingPoint, SimulationOptions
from gearmodel.simulation.solver import simulate

OP = OperatingPoint(speed_rpm=2000, inlet_pressure=1e5, outlet_pressure=201e5)


@pytest.fixture(scope="module")
def helical():
    pair = load_design("ref2-helical")
    table = involute_table_from_chambers(
        pair, chamber_areas(pair, n_steps=132, casing_radius=19.32e-3 / pair.module),
        outlines=False)
    return pair, table


def test_static_films_conserve_mass_and_carry_no_net_thrust(helical):
    pair, table = helical
    lat = LateralSettings(model="reynolds", mesh="coarse", steps=24)
    res = simulate(Pump(table, pair=pair), Conditions(OP), Physics(lateral=lat),
                   SimulationOptions(max_revolutions=2, min_revolutions=2))
    m = res.mass_per_revolution
    # the films' drain leaves the pump like DL's: inlet = outlet + drain + storage
    assert m["drain"] > 0.0
    assert abs(m["inlet"] - m["outlet"] - m["drain"] - m["storage_total"]) < 1e-6 * m["inlet"]
    # the sampled drain flow (each sample with its film step's map) integrates to the drained
    # mass of the revolution
    T = 2.0 * np.pi / OP.omega
    assert np.mean(res.mass_flows["drain"]) * T == pytest.approx(m["drain"], rel=1e-3)
    s = res.metrics["lateral"]
    # centred, untilted films see the same space pressures on both faces: no net thrust
    assert abs(s["axial_film_force_driver_N"]) < 1e-9 * abs(s["axial_external_driver_N"])
    # Eq 259: the driven gear's pressure and contact thrusts cancel, the driver's add
    assert abs(s["axial_total_driven_N"]) < 0.01 * abs(s["axial_total_driver_N"])
    assert s["balance_thrust_driver_N"] == pytest.approx(-s["axial_total_driver_N"])
    # the piston that supplies it: pi d^2 / 4 times the mean delivery pressure above the inlet
    # (the run's own mean delivery pressure, sampled on the same output grid)
    dp = (res.metrics["mean_delivery_pressure_bar"] * 1e5 - OP.inlet_pressure)
    d = s["balance_piston_mm_driver"] * 1e-3
    assert np.pi * d ** 2 / 4.0 * dp == pytest.approx(s["balance_thrust_driver_N"], rel=1e-3)
    lat_out = res.lateral
    assert lat_out["h_min"].shape == (24, 4) and np.allclose(lat_out["h_min"], 20e-6)
    assert len(lat_out["fields"]) == 4


def test_a_floating_driver_without_piston_reaches_its_bottom_bushing(helical):
    pair, table = helical
    # the driver's thrust (about -1.3 kN here) pushes it down; at a 10 um limit the squeeze
    # film holds it for about half a revolution
    lat = LateralSettings(model="reynolds", mesh="coarse", steps=24, axial="dynamic",
                          min_film=10e-6)
    with pytest.raises(BalanceFailed, match=r"driver gear reached its bottom bushing .* at t = "
                                            r"[0-9.e-]+ s \(revolution \d+, [0-9.]+ deg\)"):
        simulate(Pump(table, pair=pair), Conditions(OP), Physics(lateral=lat),
                 SimulationOptions(max_revolutions=3, min_revolutions=1))


@pytest.fixture(scope="module")
def ref3():
    from gearmodel.chambers.table import cchgp_table

    return cchgp_table(8, np.radians(28.0), 4e-3, 32e-3, np.radians(21.44), n_steps=160,
                       casing_radius=18.78e-3, opening_angle=np.radians(70.0), outlines=False)


@pytest.mark.slow
def test_cchgp_static_films_push_both_gears_down_by_eq262_apart(ref3):
    """Figure 155 on a coarse grid: the upper DCs (high pressure) meet
    the top faces, so both gears' films push them down; the totals differ by about Eq 262;
    the gear loads' Eq 259 on the simulated pressures; mass conservation with the split faces."""
    from gearmodel.mechanics.gear_loads import gear_loads, mechanics_summary

    lat = LateralSettings(model="reynolds", mesh="coarse", steps=72)
    res = simulate(Pump(ref3), Conditions(OP), Physics(lateral=lat),
                   SimulationOptions(max_revolutions=2, min_revolutions=2))
    m = res.mass_per_revolution
    # the vanishing upper DCs take the top faces' film flow until their volume is zero: their
    # pressure peaks (800 bar) leave 2e-4 of the inlet mass unaccounted on this 160-step grid
    # (the fixed-gap run 2e-5), against 1e-6 for the involute pump above
    assert abs(m["inlet"] - m["outlet"] - m["drain"] - m["storage_total"]) < 1e-3 * m["inlet"]
    s = res.metrics["lateral"]
    mech = mechanics_summary(gear_loads(ref3, res.phi, res.pressures, None), ref3, OP.delta_p)
    eq262 = mech["eq262_axial_force_N"]                                   # 1475 N
    # the axial force of Ref 3: Eq 262 within 5 %, the driven gear's parts cancel
    assert abs(mech["axial_force_driver_N"]) == pytest.approx(eq262, rel=0.05)
    assert abs(mech["axial_force_driven_N"]) < 0.1 * abs(mech["axial_force_driver_N"])
    assert s["axial_external_driver_N"] == pytest.approx(mech["axial_force_driver_N"], rel=1e-6)
    # both films push down (-z), by a similar amount (Section 6.3.2)
    fd, fs = s["axial_film_force_driver_N"], s["axial_film_force_driven_N"]
    assert fd < -0.3 * eq262 and fs < -0.3 * eq262
    assert fd == pytest.approx(fs, rel=0.2)
    diff = abs(s["axial_total_driver_N"]) - abs(s["axial_total_driven_N"])
    assert diff == pytest.approx(eq262, rel=0.15)
