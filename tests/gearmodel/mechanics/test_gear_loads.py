"""Loads on the gears from chamber pressures: force groups + contact + bearings
(Sections 5.7.1-5.7.3, 6.1)."""

from __future__ import annotations

import numpy as np
import pytest

from gearmodel.chambers.revolution import chamber_areas
from gearmodel.chambers.table import involute_table_from_chambers
from gearmodel.data.design_files import load_design
from gearmodel.mechanics.gear_loads import gear_loads, mechanics_summary

DP = 200e5


def _port_field(transverse, p_in=1e5, p_out=1e5 + DP):
    """p_out on the outlet volume and the spaces open to it (port flag +1 of the mid-section),
    p_in elsewhere: the ideal pump of Eq 260 (no compression, no trapped volume)."""
    n = transverse.phi.size
    return {"V1": np.where(transverse.port1 > 0, p_out, p_in),
            "V2": np.where(transverse.port2 > 0, p_out, p_in),
            "inlet": np.full(n, p_in), "outlet": np.full(n, p_out)}


@pytest.fixture(scope="module", params=["ref2-spur", "ref2-helical"])
def case(request):
    pair = load_design(request.param)
    transverse = chamber_areas(pair, n_steps=220)
    table = involute_table_from_chambers(pair, transverse, outlines=False)
    p = _port_field(transverse)
    return pair, table, gear_loads(table, table.phi, p, pair)


def test_the_contact_carries_the_driven_gears_torque(case):
    pair, table, loads = case
    mz_driven = loads.moment[:, 1, 2]
    scale = np.abs(loads.pressure_moment[:, 1, 2]).max()
    # pressure torque resisting gear 2 is positive on the drive flanks: the contact cancels it
    resisting = -loads.pressure_moment[:, 1, 2] > 0
    assert np.abs(mz_driven[resisting]).max() < 1e-12 * scale


def test_shaft_torque_and_the_bearings_balance(case):
    pair, table, loads = case
    s = mechanics_summary(loads, table, DP)
    # Eq 260 for the ideal port field (helper check of the groups: 0.02 %)
    assert s["shaft_torque_Nm"] == pytest.approx(s["ideal_torque_Nm"], rel=5e-3)
    for g, gear in enumerate(("driver", "driven")):
        fb, ft = loads.bearing_loads[f"{gear}_bottom"], loads.bearing_loads[f"{gear}_top"]
        np.testing.assert_allclose(fb + ft, loads.force[:, g, :2], rtol=0,
                                   atol=1e-9 * np.abs(loads.force).max())
    # both gears are pushed towards the inlet (y < 0), away from each other in x
    assert s["radial_force_driver_N"][1] < 0 and s["radial_force_driven_N"][1] < 0
    assert s["radial_force_driver_N"][0] < 0 < s["radial_force_driven_N"][0]


def test_axial_loads_eq259_and_eq262(case):
    pair, table, loads = case
    s = mechanics_summary(loads, table, DP)
    if not table.rotation:
        assert s["axial_force_driver_N"] == 0.0 and s["axial_force_driven_N"] == 0.0
        return
    # Eq 259: on the driven gear the contact's axial component cancels the pressure's
    assert s["axial_contact_force_driven_N"] == pytest.approx(
        -s["axial_pressure_force_driven_N"], rel=1e-6)
    # Eq 262: the driver carries both, Delta p V Theta / (2 pi H)
    assert abs(s["axial_force_driver_N"]) == pytest.approx(s["eq262_axial_force_N"], rel=0.05)
    assert np.sign(s["axial_pressure_force_driver_N"]) == np.sign(s["axial_contact_force_driver_N"])
