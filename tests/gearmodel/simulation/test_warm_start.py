"""A warm start (``initial_state``): the solver restarted from a run's
``final_state`` continues that run. The geometry is periodic in the revolution, so one
revolution from the state after the first equals the second revolution of a two-revolution
run, to the integration tolerance."""

import dataclasses

import numpy as np
import pytest

from gearmodel import grooves as gr
from gearmodel.chambers.table import involute_table
from gearmodel.data.design_files import load_design
from gearmodel.errors import InputError
from gearmodel.simulation.inputs import Conditions, Pump
from gearmodel.simulation.options import OperatingPoint, SimulationOptions
from gearmodel.simulation.solver import simulate


@pytest.fixture(scope="module")
def case():
    """Ref 2 spur, 110 steps, 3000 rpm / 50 bar: four revolutions, about two minutes."""
    p = dataclasses.replace(load_design("ref2-spur"), center_distance=33.36e-3)
    t = involute_table(p, n_steps=110, casing_radius=19.36e-3)
    g = gr.lateral_openings(t, gr.section44_layout(p, eta=0.0)).as_dict(p.module)
    return t, g, OperatingPoint(speed_rpm=3000.0, outlet_pressure=51e5)


def _run(case, revs, initial_state=None):
    t, g, op = case
    opt = SimulationOptions(max_revolutions=revs, min_revolutions=revs)
    return simulate(Pump(t, grooves=g), Conditions(op), options=opt,
                    initial_state=initial_state)


@pytest.mark.slow
def test_restart_from_final_state_continues_the_run(case):
    one = _run(case, 1)
    two = _run(case, 2)
    warm = _run(case, 1, initial_state=one.final_state)
    assert one.final_state.shape == (len(one.final_state),) and np.all(one.final_state > 0)
    # the restart converts the carried states to pressures and back (round-off) and the
    # integrator starts afresh at t = 0 instead of T, so the two agree to the solver's
    # tolerance: measured 32 Pa on the node pressures (atol 200 Pa), an RMS of 1.3e-3 and a
    # largest sample difference of 4.4e-2 of the flow swing (the numpy kernel: 214 Pa,
    # 1.1e-3 and 2.8e-2), at one sample of a pressurization edge, where an adaptive step
    # moves the sample
    swing = np.ptp(two.outlet_flow)
    d = warm.outlet_flow - two.outlet_flow
    assert np.sqrt(np.mean(d ** 2)) < 3e-3 * swing
    assert np.max(np.abs(d)) < 6e-2 * swing
    assert np.max(np.abs(warm.final_state - two.final_state)) < 2e3
    # and it is not the cold run's first revolution, which starts from the guessed field
    # (measured 0.20 of the swing away)
    assert np.max(np.abs(one.outlet_flow - two.outlet_flow)) > 0.1 * swing


def test_bad_initial_state_is_named(case):
    with pytest.raises(InputError, match="initial_state needs"):
        _run(case, 1, initial_state=np.ones(3))
