"""The compiled inner loops of the simulator (gearmodel.simulation.kernels) against the numpy
relations they are the loops of: the fluid table, the orifice and gap laws, the network's
angle tables, the right-hand side and its Jacobian, and the compiled BDF against scipy's BDF
(the same method and error control) on the same network; then whole simulations with the
compiled and the numpy kernel (the same answers)."""

import dataclasses

import numpy as np
import pytest

from gearmodel import fluid as fl
from gearmodel import grooves as gr
from gearmodel.chambers.table import involute_table
from gearmodel.data.design_files import load_design
from gearmodel.errors import InputError
from gearmodel.fluid.table import TabulatedFluid
from gearmodel.hydraulics.gap import conductance_flow
from gearmodel.hydraulics.orifice import choked_orifice_flow, orifice_flow
from gearmodel.simulation import solver as sim
from gearmodel.simulation.inputs import Conditions, Pump
from gearmodel.simulation.kernels import CompiledModel, supported
from gearmodel.simulation.kernels import connections as cn
from gearmodel.simulation.kernels import fluid as fk
from gearmodel.simulation.kernels import network as nk
from gearmodel.simulation.options import OperatingPoint, SimulationOptions

CASING_REF2 = 19.36e-3
OP = OperatingPoint.from_delta_p(2000.0, 200.0)


@pytest.fixture(scope="module")
def table11():
    return TabulatedFluid(fl.get_fluid("iso-vg46-table11"), p_max=2e9)


def test_fluid_lookups_are_the_tables_methods(table11):
    """state() and pressure() of the compiled lookups equal TabulatedFluid.state and
    .pressure to round-off, inside the table, below it and above it, with and without a
    (right or wrong) cell guess."""
    T = table11
    rng = np.random.default_rng(3)
    p = np.concatenate([rng.uniform(1.0, 5e5, 300), np.geomspace(5e5, 4e9, 300), [0.0, 1e-3,
                        T.p[0], T.p[-1], T.p[17]]])
    rho, K, nu = T.state(p)
    for j, pj in enumerate(p):
        for guess in (-1, 0, 17, len(T.p) - 2):
            r, k, n, i = fk.state(pj, T.p, T.L, T.dL, T.nu, guess)
            assert r == pytest.approx(rho[j], rel=1e-14)
            assert k == pytest.approx(K[j], rel=1e-12)
            assert n == pytest.approx(nu[j], rel=1e-14)
    dens = np.concatenate([np.asarray(T.density(p[:-5])), [1e-3, 10.0, 2000.0]])
    back = T.pressure(dens)
    for j, dj in enumerate(dens):
        for guess in (-1, 5, 900):
            assert fk.pressure(dj, T.p, T.L, T.dL, guess) == pytest.approx(back[j], rel=1e-12)


def test_flow_laws_are_the_numpy_laws():
    """The scalar orifice, choked orifice and gap laws equal the numpy forms (Eqs 177-180,
    187-190) on random connections, closed ones and a vanishing pressure difference
    included."""
    rng = np.random.default_rng(7)
    n = 400
    pu, pd = rng.uniform(0.0, 3e7, n), rng.uniform(0.0, 3e7, n)
    pd[:20] = pu[:20]
    area = rng.uniform(-1e-7, 5e-6, n)
    area[20:40] = 0.0
    rho, dh, nu = rng.uniform(800, 900, n), rng.uniform(0.0, 2e-3, n), rng.uniform(1e-5, 1e-4, n)
    cu, cd = rng.uniform(1.0, 1500.0, n), rng.uniform(1.0, 1500.0, n)
    cu[40:60] = 0.0
    q1 = orifice_flow(pu, pd, area, rho, dh, nu)
    q2 = choked_orifice_flow(pu, pd, area, rho, dh, nu, cu, cd)
    G, cou, X = rng.uniform(0, 1e-15, n), rng.uniform(-1e-6, 1e-6, n), rng.uniform(0, 1e-9, n)
    X[:100] = 0.0
    mu = rho * nu
    q3 = conductance_flow(pu, pd, G, cou, mu, X, rho)
    for i in range(n):
        assert cn.orifice_flow(pu[i], pd[i], area[i], rho[i], dh[i], nu[i], 0.7, 1000.0) == \
            pytest.approx(q1[i], rel=1e-14, abs=1e-300)
        assert cn.choked_orifice_flow(pu[i], pd[i], area[i], rho[i], dh[i], nu[i], cu[i], cd[i],
                                      0.7, 1000.0, 16.0) == pytest.approx(q2[i], rel=1e-13,
                                                                           abs=1e-300)
        assert cn.conductance_flow(pu[i], pd[i], G[i], cou[i], mu[i], X[i], rho[i]) == \
            pytest.approx(q3[i], rel=1e-14, abs=1e-300)
    # the hard minimum of Eq 190 at an infinite sharpness
    assert cn.smooth_min(3.0, 2.0, 5.0, np.inf) == 2.0


def _ref2_spur(steps=220, center_distance=31.79e-3):
    p = dataclasses.replace(load_design("ref2-spur"), center_distance=center_distance)
    t = involute_table(p, n_steps=steps, casing_radius=CASING_REF2, n_jobs=2)
    g = gr.lateral_openings(t, gr.section44_layout(p, eta=0.0)).as_dict(p.module)
    return t, g


@pytest.fixture(scope="module")
def spur():
    return _ref2_spur()


def _run(table, grooves, circuit="VT", **options):
    return sim._set_up(Pump(table, grooves=grooves), Conditions(OP, circuit=circuit), None,
                       SimulationOptions(**options), None)


def test_network_tables_are_network_at(spur, ref3):
    """The compiled angle tables equal Network.at at random angles and on every cell's ends
    and Rule 2 switch: the Ref 2 spur network (orifice onsets and switch steps) and the Ref 3
    CCHGP network (whole-space relabels, the volume floor)."""
    rng = np.random.default_rng(11)
    for table, g in (spur, (ref3, None)):
        net = _run(table, g).model.net
        tabs = nk.pack_network(net)
        n = len(net.phi)
        phi = np.concatenate([rng.uniform(0.0, 4.0 * np.pi, 300),
                              2.0 * np.pi * (np.arange(n) + 0.5) / n,
                              2.0 * np.pi * (np.arange(n) + 1e-9) / n])
        ref = net.at(phi)
        S, co, cg = net.n_states, net.o_area.shape[1], net.g_cond.shape[1]
        out = [np.zeros(S), np.zeros(S), np.zeros(co), np.zeros(co), np.zeros(cg),
               np.zeros(cg), np.zeros(cg), np.zeros(S), np.zeros(S, dtype=np.int64)]
        for k, ph in enumerate(phi):
            nk.geometry(ph, tabs, *out)
            # Network.at's order: vol, rate, area, dh, G, Cou, R, Rport, X
            for got, want in zip(out[:6] + [out[7], out[8], out[6]], ref):
                if want is None:
                    assert not np.any(got)
                    continue
                np.testing.assert_allclose(got, want[k], rtol=1e-12,
                                           atol=1e-12 * (np.max(np.abs(want)) + 1e-300))


@pytest.mark.parametrize("case", ["spur-mass", "spur-pressure", "spur-rt-held", "ref3-density"])
def test_rhs_and_jacobian_are_the_numpy_models(case, spur, ref3):
    """The compiled right-hand side equals _Model.__call__ to round-off at random states and
    times, and its sparse forward difference equals _Model.jacobian's dense one (the same
    steps) to 1e-7 of the largest entry (the round-off of the dense difference): the mass, pressure and density forms, the RT circuit
    with its line held."""
    if case == "ref3-density":
        run = _run(ref3, None)
        assert run.model.density_form
    else:
        run = _run(*spur, circuit="RT" if "rt" in case else "VT",
                   states="pressure" if "pressure" in case else "mass")
    m = run.model
    assert supported(m) and isinstance(m.rhs, CompiledModel)
    c = m.rhs
    m.hold_line = "held" in case
    rng = np.random.default_rng(5)
    S = m.S
    for _ in range(8):
        t = rng.uniform(0.0, run.T)
        y = run.y0.copy()
        if m.mass_form:
            y[:S] += 1e-3 * np.abs(y[:S]).max() * rng.standard_normal(S)
        else:
            y[:S] *= 1.0 + 0.05 * rng.standard_normal(S)
        f0, f1 = m(t, y), c(t, y)
        np.testing.assert_allclose(f1, f0, rtol=1e-10, atol=1e-12 * np.abs(f0).max())
        J0, J1 = m.jacobian(t, y), c.jacobian(t, y)
        np.testing.assert_allclose(J1, J0, rtol=0, atol=1e-7 * np.abs(J0).max())
        # columns of the vectorized call
        Y = np.stack([y, run.y0], axis=1)
        np.testing.assert_allclose(c(t, Y), m(t, Y), rtol=1e-10, atol=1e-12 * np.abs(f0).max())


def test_compiled_bdf_takes_scipys_steps(spur):
    """The compiled BDF is scipy's BDF method and error control: over a quarter revolution of
    Ref 2 spur from the initial state, the same right-hand side integrated by both ends in the
    same state (to the integration tolerance) with step counts within a few per cent."""
    from scipy.integrate import solve_ivp

    run = _run(*spur)
    c = run.model.rhs
    T = 0.25 * run.T
    te = np.linspace(0.0, T, 51)
    run.model.evaluations_left = 10 ** 6
    a = c.integrate(0.0, T, run.y0, te, run.ivp["rtol"], run.ivp["atol"])
    b = solve_ivp(c, (0.0, T), run.y0, t_eval=te, **run.ivp)
    assert a.success and b.success
    S = run.model.S
    scale = run.ivp["atol"][:S] * 1e3
    assert np.max(np.abs(a.y[:S] - b.y[:S]) / scale[:, None]) < 1.0
    assert a.nfev == pytest.approx(b.nfev, rel=0.1)


def test_kernel_option_is_checked():
    with pytest.raises(InputError, match=r"options.kernel = 'fast': allowed 'compiled' or"):
        SimulationOptions(kernel="fast")


@pytest.mark.slow
@pytest.mark.parametrize("circuit", ["VT", "RT"])
def test_compiled_and_numpy_simulations_agree(circuit):
    """The same periodic state by both kernels (Ref 2 spur, 2000 rpm / 200 bar, 440 steps):
    eta_v within 1e-4 and every ripple, peak and mean metric within 0.5 %."""
    t, g = _ref2_spur(440)
    res = {k: sim.simulate(Pump(t, grooves=g), Conditions(OP, circuit=circuit),
                           options=SimulationOptions(kernel=k)).metrics
           for k in ("compiled", "numpy")}
    a, b = res["compiled"], res["numpy"]
    assert a["volumetric_efficiency"] == pytest.approx(b["volumetric_efficiency"], abs=1e-4)
    for k in ("flow_ripple_p2p_lpm", "flow_ripple_rms_lpm", "pressure_ripple_p2p_bar",
              "max_chamber_pressure_bar", "min_chamber_pressure_bar", "mean_outlet_flow_lpm"):
        assert a[k] == pytest.approx(b[k], rel=5e-3), k


def _moving_pump(steps, clearance=50e-6, metal_contact=0.999):
    """Ref 2 helical at 31.79 mm in the 19.32 mm casing with Section 4.4 helical grooves and
    micro-motion on 50 um journals: the tables at the nominal and the other centre distance
    the journals allow (as ``ref2-helical-rt-micromotion`` builds them)."""
    from gearmodel.mechanics.centre import centre_distances
    from gearmodel.mechanics.micromotion import MechanicsSettings, dual_flank_distance

    p = dataclasses.replace(load_design("ref2-helical"), center_distance=31.79e-3)
    mech = MechanicsSettings(micromotion=True, clearance=clearance, metal_contact=metal_contact)

    def build(pair):
        t = involute_table(pair, n_steps=steps, casing_radius=19.32e-3, n_jobs=2)
        layout = gr.helical_section44_layout(pair, t.rotation, eta=0.0)
        return t, gr.lateral_openings(t, layout).as_dict(pair.module)

    table, g = build(p)
    others = [build(dataclasses.replace(p, center_distance=a))
              for a in centre_distances(table.center_distance, dual_flank_distance(p, table),
                                        clearance, mech.center_distances)
              if abs(a - table.center_distance) > 1e-12]
    return p, table, g, others, mech


@pytest.fixture(scope="module")
def moving():
    """The moving-gear pump on 440 steps."""
    return _moving_pump(440)


@pytest.mark.parametrize("blend", [True, False])
def test_moving_gear_rhs_and_jacobian_are_the_numpy_models(moving, blend):
    """With micro-motion the compiled right-hand side (node states, the eight journal
    velocities, the mass rates) equals the numpy model's to round-off at random journal
    positions, and the Jacobian (the journal rows from the loads, the journal columns, the
    centre distance's volume rates) its dense forward difference: with the tables at two
    centre distances blended and with the nominal table alone."""
    from gearmodel.simulation.inputs import Physics

    p, table, g, others, mech = moving
    run = sim._set_up(Pump(table, grooves=g, pair=p, center_tables=others if blend else ()),
                      Conditions(OP, circuit="RT"), Physics(mechanics=mech),
                      SimulationOptions(), None)
    m = run.model
    assert (m.mech.blend is not None) == blend and isinstance(m.rhs, CompiledModel)
    c, S = m.rhs, m.S
    rng = np.random.default_rng(4)
    for _ in range(5):
        t = rng.uniform(0.0, run.T)
        y = run.y0.copy()
        y[:S] += 1e-3 * np.abs(y[:S]).max() * rng.standard_normal(S)
        y[S:S + 8] = 0.3 * m.mech.C * rng.standard_normal(8)
        f0, f1 = m(t, y), c(t, y)
        np.testing.assert_allclose(f1, f0, rtol=1e-10, atol=1e-12 * np.abs(f0).max())
        np.testing.assert_allclose(f1[S:S + 8], f0[S:S + 8], rtol=1e-10,
                                   atol=1e-12 * np.abs(f0[S:S + 8]).max())
        J0, J1 = m.jacobian(t, y), c.jacobian(t, y)
        np.testing.assert_allclose(J1, J0, rtol=0, atol=1e-7 * np.abs(J0).max())


def test_metal_contact_stops_the_compiled_run_with_its_journal():
    """The compiled BDF's terminal event: a journal reaching mechanics.metal_contact ends the
    run with the same one-line error as the numpy model (which journal, when)."""
    import re

    from gearmodel.errors import SolverError
    from gearmodel.simulation.inputs import Physics

    p, table, g, others, mech = _moving_pump(110, clearance=8e-6, metal_contact=0.6)
    op = OperatingPoint.from_delta_p(2000.0, 250.0)
    msgs = {}
    for kernel in ("compiled", "numpy"):
        with pytest.raises(SolverError, match=r"reached its bearing wall") as err:
            sim.simulate(Pump(table, grooves=g, pair=p, center_tables=others),
                         Conditions(op, circuit="RT"), Physics(mechanics=mech),
                         SimulationOptions(kernel=kernel))
        msgs[kernel] = str(err.value)
    # the same journal, within a degree of shaft angle
    a, b = (re.search(r"journal (\S+) .*\(revolution (\d+), ([-\d.]+) deg\)", msgs[k]).groups()
            for k in ("compiled", "numpy"))
    assert a[:2] == b[:2] and abs(float(a[2]) - float(b[2])) < 1.0, msgs


@pytest.mark.slow
def test_compiled_and_numpy_moving_gears_agree(moving):
    """Micro-motion by both kernels (Ref 2 helical RT, 440 steps, two revolutions): eta_v
    within 1e-4, ripple, peaks and the largest eccentricity within 0.5 %."""
    from gearmodel.simulation.inputs import Physics

    p, table, g, others, mech = moving
    res = {k: sim.simulate(Pump(table, grooves=g, pair=p, center_tables=others),
                           Conditions(OP, circuit="RT"), Physics(mechanics=mech),
                           SimulationOptions(kernel=k, max_revolutions=2, min_revolutions=2))
           for k in ("compiled", "numpy")}
    a, b = res["compiled"].metrics, res["numpy"].metrics
    assert a["volumetric_efficiency"] == pytest.approx(b["volumetric_efficiency"], abs=1e-4)
    for k in ("flow_ripple_p2p_lpm", "pressure_ripple_p2p_bar", "max_chamber_pressure_bar"):
        assert a[k] == pytest.approx(b[k], rel=5e-3), k
    ea = res["compiled"].history[-1]["eccentricity_ratio_max"]
    eb = res["numpy"].history[-1]["eccentricity_ratio_max"]
    assert ea == pytest.approx(eb, rel=5e-3)
