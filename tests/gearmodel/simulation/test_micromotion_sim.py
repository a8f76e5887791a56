"""The simulator on moving gears (the micro-motion model, Sections 5.7-5.8): the journals integrated
with the pressures, the metal-contact stop, and the direction of every effect on Ref 2 helical."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from gearmodel.chambers.revolution import chamber_areas
from gearmodel.chambers.table import involute_table_from_chambers
from gearmodel.data.design_files import load_design
from gearmodel.errors import InputError, SolverError
from gearmodel.mechanics.micromotion import MechanicsSettings
from gearmodel.network.settings import LeakageSettings
from gearmodel.simulation.inputs import Conditions, Physics, Pump
from gearmodel.simulation.motion import motion_summary
from gearmodel.simulation.options import OperatingPoint, SimulationOptions
from gearmodel.simulation.solver import simulate


def _table(name, steps, casing_radius=19.32e-3):
    pair = load_design(name)
    t = involute_table_from_chambers(
        pair, chamber_areas(pair, n_steps=steps, casing_radius=casing_radius / pair.module),
        outlines=False)
    return pair, t


def test_a_journal_on_its_wall_stops_the_run_with_the_time():
    pair, table = _table("ref2-spur", 220)
    op = OperatingPoint.from_delta_p(100.0, 250.0)
    with pytest.raises(SolverError, match=r"journal driven_\w+ reached its bearing wall "
                                          r"\(eccentricity ratio 0.90\d+ >= mechanics.metal_contact"
                                          r" = 0.9: metal contact\) at t = [0-9.e-]+ s "
                                          r"\(revolution 1, [0-9.]+ deg\)"):
        simulate(Pump(table, pair=pair), Conditions(op),
                 Physics(mechanics=MechanicsSettings(micromotion=True, metal_contact=0.9)),
                 SimulationOptions(max_revolutions=1, min_revolutions=1))


def test_micromotion_needs_the_pair_and_refuses_a_journal_outside_its_clearance():
    pair, table = _table("ref2-spur", 220)
    op = OperatingPoint.from_delta_p(2000.0, 100.0)
    mech = MechanicsSettings(micromotion=True)
    with pytest.raises(InputError, match="needs the gear pair"):
        simulate(Pump(table), Conditions(op), Physics(mechanics=mech))
    S = 3 + 2 * table.teeth
    warm = np.concatenate([np.full(S, 1e5), np.full(8, 60e-6)])
    with pytest.raises(InputError, match="outside the bearing clearance 50 um"):
        simulate(Pump(table, pair=pair), Conditions(op), Physics(mechanics=mech),
                 initial_state=warm)


@pytest.mark.slow
def test_ref2_helical_moves_towards_the_inlet_and_seals_better():
    """On a coarse grid (286 steps); the full-grid run is the closing note's."""
    pair, table = _table("ref2-helical", 286)
    op = OperatingPoint.from_delta_p(2000.0, 200.0)
    opt = SimulationOptions(max_revolutions=3, min_revolutions=3)
    lk = LeakageSettings(lateral_gap=20e-6)
    fixed = simulate(Pump(table), Conditions(op, circuit="RT"), Physics(leakage=lk), opt)
    moving = simulate(Pump(table, pair=pair), Conditions(op, circuit="RT"),
                      Physics(leakage=lk,
                              mechanics=MechanicsSettings(micromotion=True, clearance=50e-6)),
                      opt)
    s = motion_summary(moving.motion)
    ecc = s["bearing_eccentricity_mean_um"]
    # all four journals towards the inlet (-y) by most of the 50 um clearance
    assert all(v[1] < -30.0 for v in ecc.values())
    # a tilt: the driver's top and bottom journals differ (Figure 136)
    tilt = s["bearing_tilt_top_minus_bottom_um"]["driver"]
    assert np.hypot(*tilt) > 2.0
    # the suction-side tips close, the delivery side opens (nominal 25 um)
    gaps = s["tip_gap_mean_um"]
    for gear in ("driver", "driven"):
        assert gaps[f"{gear}_inlet"] < 10.0 < 40.0 < gaps[f"{gear}_outlet"]
    assert moving.metrics["volumetric_efficiency"] > fixed.metrics["volumetric_efficiency"] + 0.003
    assert 0.0 <= s["dual_flank_fraction"] <= 1.0
    # the correction springs hold the mesh: the penetration is their force over c' H
    m = moving.motion
    k = int(np.argmax(m["penetration"].max(axis=1)))
    end = int(np.argmax(m["penetration"][k]))
    spring = 0.5 * MechanicsSettings().mesh_stiffness * table.width
    assert m["correction_force"][k, end] == pytest.approx(spring * m["penetration"][k, end],
                                                          rel=1e-9)
    assert dataclasses.is_dataclass(opt)


@pytest.mark.slow
def test_geometry_follows_the_centre_distance_with_backlash():
    """Ref 2 spur with backlash (31.85 mm, 60 um above dual flank): the gears move inside the
    tables' range (31.79-31.95 mm), so the blended geometry and its dV/da da/dt term are
    active; the run stays mass-conservative and single flank."""
    pair = load_design("ref2-spur")
    tables = []
    for a in (31.79e-3, 31.85e-3, 31.95e-3):
        tables.append(involute_table_from_chambers(
            pair, chamber_areas(pair, n_steps=110, center_distance=a / pair.module,
                                casing_radius=19.32e-3 / pair.module), outlines=False))
    nominal = tables[1]
    op = OperatingPoint.from_delta_p(2000.0, 100.0)
    opt = SimulationOptions(max_revolutions=1, min_revolutions=1)
    res = simulate(Pump(nominal, pair=pair,
                        center_tables=[(tables[0], None), (tables[2], None)]),
                   Conditions(op),
                   Physics(leakage=LeakageSettings(),
                           mechanics=MechanicsSettings(micromotion=True)),
                   opt)
    cd = res.motion["center_distance"]
    assert 31.79e-3 < cd.min() < cd.max() < 31.95e-3
    assert not res.motion["dual_flank"].any()
    m = res.mass_per_revolution
    assert abs(m["storage_total"]) > 1e-3 * m["inlet"]          # a transient revolution
    assert abs(m["inlet"] - m["outlet"] - m["drain"] - m["storage_total"]) < 1e-6 * m["inlet"]
