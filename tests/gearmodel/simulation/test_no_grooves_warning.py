"""An involute pump simulated without relief grooves warns (its trapped spaces run to
thousands of bar); ``grooves={}`` asks for that on purpose and does not."""

import dataclasses
import warnings

import pytest

from gearmodel.chambers.table import involute_table
from gearmodel.data.design_files import load_design
from gearmodel.errors import NoReliefGroovesWarning
from gearmodel.simulation import solver as sim
from gearmodel.simulation.inputs import Conditions, Pump
from gearmodel.simulation.options import OperatingPoint, SimulationOptions


def test_no_grooves_warns_unless_asked_for():
    p = dataclasses.replace(load_design("ref2-spur"), center_distance=31.79e-3)
    t = involute_table(p, n_steps=110, casing_radius=19.36e-3, n_jobs=1)
    cond = Conditions(OperatingPoint.from_delta_p(2000.0, 200.0))
    opt = SimulationOptions(max_revolutions=1, min_revolutions=1)
    with pytest.warns(NoReliefGroovesWarning, match=r"grooves=\{\} for none on purpose"):
        loud = sim.simulate(Pump(t), cond, options=opt)
    with warnings.catch_warnings():
        warnings.simplefilter("error", NoReliefGroovesWarning)
        quiet = sim.simulate(Pump(t, grooves={}), cond, options=opt)
    # the same pump either way, and the trapped spaces reach far above the outlet pressure
    assert quiet.metrics["max_chamber_pressure_bar"] == loud.metrics["max_chamber_pressure_bar"]
    assert loud.metrics["max_chamber_pressure_bar"] > 1000.0
