"""The compiled right-hand side with the lateral films (gears held axially): the film step's
affine flow maps in the node balances and their columns in the sparse Jacobian, against the
numpy model; whole runs by both kernels (which also differ in the film assembly: scikit-fem's
against the direct P1 one)."""

import dataclasses

import numpy as np
import pytest

from gearmodel import grooves as gr
from gearmodel.chambers.table import involute_table
from gearmodel.data.design_files import load_design
from gearmodel.lubrication.films import LateralSettings
from gearmodel.simulation import solver as sim
from gearmodel.simulation.inputs import Conditions, Physics, Pump
from gearmodel.simulation.kernels import CompiledModel, supported
from gearmodel.simulation.options import OperatingPoint, SimulationOptions

OP = OperatingPoint.from_delta_p(2000.0, 200.0)


@pytest.fixture(scope="module")
def spur_films():
    p = dataclasses.replace(load_design("ref2-spur"), center_distance=31.79e-3)
    t = involute_table(p, n_steps=220, casing_radius=19.36e-3, n_jobs=2)
    g = gr.lateral_openings(t, gr.section44_layout(p, eta=0.0)).as_dict(p.module)
    return p, t, g


def _set_up(spur_films, axial="static", **options):
    p, t, g = spur_films
    lat = LateralSettings(model="reynolds", mesh="coarse", steps=24, axial=axial)
    return sim._set_up(Pump(t, grooves=g, pair=p), Conditions(OP, circuit="VT"),
                       Physics(lateral=lat), SimulationOptions(**options), None)


def test_film_flows_in_the_compiled_rhs_and_jacobian(spur_films):
    """With a film step's maps loaded, the compiled right-hand side equals the numpy model's
    (films included) to round-off at random states, and its sparse forward difference the
    dense one to 1e-7 of the largest entry; the film flows are a large part of the balance."""
    run = _set_up(spur_films)
    m = run.model
    assert supported(m) and isinstance(m.rhs, CompiledModel)
    c = m.rhs
    rng = np.random.default_rng(7)
    S = m.S
    p0 = m.pressures(0.0, run.y0[:, None])[:, 0]
    m.films.update(0.0, p0)
    c.load_films()
    m.evaluations_left = np.inf
    for _ in range(6):
        t = rng.uniform(0.0, run.T / 24)
        y = run.y0.copy()
        y[:S] += 1e-3 * np.abs(y[:S]).max() * rng.standard_normal(S)
        f0, f1 = m(t, y), c(t, y)
        np.testing.assert_allclose(f1, f0, rtol=1e-10, atol=1e-12 * np.abs(f0).max())
        J0, J1 = m.jacobian(t, y), c.jacobian(t, y)
        np.testing.assert_allclose(J1, J0, rtol=0, atol=1e-7 * np.abs(J0).max())
    # the films matter: their flows against the same balance without them
    q, _ = m.films.flows(p0[:, None])
    assert np.max(np.abs(q)) > 1e-4 * np.max(np.abs(m.films.L)) * 1e5


def test_floating_gears_stay_on_the_numpy_model(spur_films):
    run = _set_up(spur_films, axial="dynamic")
    assert not supported(run.model) and run.model.rhs is run.model


@pytest.mark.slow
def test_compiled_and_numpy_films_agree(spur_films):
    """One revolution with the films by both kernels (Ref 2 spur, 220 steps, coarse face mesh,
    24 film steps): eta_v within 1e-6 and the film outputs within 1e-5 (relative: the two
    integrators' paths differ within their tolerance)."""
    p, t, g = spur_films
    lat = LateralSettings(model="reynolds", mesh="coarse", steps=24)
    res = {k: sim.simulate(Pump(t, grooves=g, pair=p), Conditions(OP, circuit="VT"),
                           Physics(lateral=lat),
                           SimulationOptions(kernel=k, max_revolutions=1, min_revolutions=1))
           for k in ("compiled", "numpy")}
    a, b = res["compiled"].metrics, res["numpy"].metrics
    assert a["volumetric_efficiency"] == pytest.approx(b["volumetric_efficiency"], abs=1e-6)
    la, lb = a["lateral"], b["lateral"]
    for k in ("axial_film_force_driver_N", "film_torque_loss_Nm", "film_leakage_lpm",
              "film_drain_lpm"):
        assert la[k] == pytest.approx(lb[k], rel=1e-5), k
    assert res["compiled"].history[-1]["ode_rhs_calls"] == pytest.approx(
        res["numpy"].history[-1]["ode_rhs_calls"], rel=0.05)
