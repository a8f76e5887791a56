"""The simulator with the Reynolds films (issue 11): mass conservation with the films in the
network, the axial static loads against Eq 259, and a floating driver without a piston that
reaches its bottom bushing as a failed balance with its time (must show 4's second case)."""

from __future__ import annotations

import numpy as np
import pytest

from gearmodel.chambers.revolution import chamber_areas
from gearmodel.chambers.table import involute_table_from_chambers
from gearmodel.data.design_files import load_design
from gearmodel.lubrication.films import LateralSettings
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
    res = simulate(table, OP, pair=pair, lateral=lat,
                   options=SimulationOptions(max_revolutions=2, min_revolutions=2))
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
        simulate(table, OP, pair=pair, lateral=lat,
                 options=SimulationOptions(max_revolutions=3, min_revolutions=1))
