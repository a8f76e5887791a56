"""Lumped-parameter pressure and flow simulation of gear pumps (Sections 5.1-5.6, Chapter 7).

Model, parameters and solver are kept apart: the geometry comes from a
:class:`gearmodel.chambers.table.GeometryTable`, the network of nodes and connections from
:func:`gearmodel.network.builder.build_network`, the fluid from :mod:`gearmodel.fluid`, and this
module integrates the pressure build-up equations to a periodic steady state.

Governing equation (Eq 176), written for mass conservation: every connection carries the mass
flow ``rho_bar Q`` (``Q`` from Eq 177 or Eq 180 with the density at the mean pressure), and a
node of volume ``V`` and pressure ``p`` obeys ``d(rho V)/dt = sum(mdot)``, i.e.

    dp/dt = K(p) / V [ sum(mdot) / rho(p) - dV/dt ],

which is Eq 176 with each inflow ``Q_i = mdot_i / rho(p)`` expressed at the node's density. By
default (``SimulationOptions.states = "mass"``) the integrated states are not the pressures but
the excess node masses ``z = rho V - rho_ref V(t)`` with ``dz/dt = sum(mdot) - rho_ref dV/dt``,
and ``p = p(z / V + rho_ref)`` from the tabulated fluid's inverse: the flows cancel exactly
between nodes, so the mass in the pump is conserved to the integration error of the known
``rho_ref V(t)`` (1e-7 of the inlet mass per revolution, against 1e-3 when the pressures are
integrated: the Table 11 fluid's bulk modulus drops to 3.7 MPa at 1 bar, where a pressure
tolerance is a large mass tolerance). Over a periodic cycle the mean inlet mass flow then equals
the mean outlet plus drained mass flows.

RT circuit: the restriction is sized with the delivery line held at its target pressure (the
area scaled to the mean flow the line takes, revolution by revolution, exact because an orifice
flow at a given pressure difference is proportional to its area), then the line is released on
the periodic orbit of its linearised compliance-restriction equation. Sizing it by iterating on
the free line's pressure excited the line's slow mode (its capacitance charging through the
restriction, 1.6 revolutions for Ref 2 at 2000 rpm) and took 15-24 revolutions.

Solver: a stiff BDF (or LSODA/Radau) integrator of :func:`scipy.integrate.solve_ivp` on a
right-hand side vectorized over the connections and over the columns of the finite-difference
Jacobian, revolution by revolution until the chamber pressures and the outlet flow repeat
(cycle-to-cycle change below ``periodic_tol``).
"""

from __future__ import annotations

import dataclasses
import time
import warnings

import numpy as np
from scipy.integrate import solve_ivp

from gearmodel import fluid as fl
from gearmodel.errors import InputError, NoReliefGroovesWarning, SolverError
from gearmodel.fluid.table import TabulatedFluid
from gearmodel.lubrication.films import LateralFilms
from gearmodel.mechanics.micromotion import MicroMotion
from gearmodel.network.builder import build_network
from gearmodel.network.settings import LeakageSettings, PortSettings
from gearmodel.simulation import kernels
from gearmodel.simulation.inputs import Conditions, Physics, Pump
from gearmodel.simulation.lateral import (
    CCHGP_FILMS_ON_JOURNALS,
    balance_failed_error,
    film_drain_samples,
    film_event,
    integrate_with_films,
    lateral_samples,
    lateral_summary,
)
from gearmodel.simulation.model import (
    EvaluationBudgetExceeded,
    _initial_pressures,
    _Model,
    _node_masses,
    _tolerances,
    integrator_rtol,
    output_samples,
)
from gearmodel.simulation.motion import (
    metal_contact_error,
    metal_contact_event,
    motion_samples,
)
from gearmodel.simulation.options import SimulationOptions
from gearmodel.simulation.results import SimulationResult, summary_metrics
from gearmodel.units import BAR

__all__ = ["fluid_table_limit", "simulate"]


#: largest mass stored in the pump over a revolution, relative to the inlet mass, of a
#: periodic state
MASS_TOL = 1e-3


def fluid_table_limit(op):
    """Highest pressure [Pa] of the fluid-property table a simulation at ``op`` uses: 2e9 Pa
    (20000 bar), or 20 times the outlet pressure if that is more."""
    return max(2e9, 20.0 * op.outlet_pressure)


def simulate(pump, conditions, physics=None, options=None, *, initial_state=None,
             progress=None):
    """Periodic steady state of a pump at an operating point (Sections 5.1-5.6).

    The run is built by :func:`_set_up`, then integrated revolution by revolution
    (:func:`_revolution`, Eq 176), each revolution measured (:func:`_record_revolution`) and
    tested for periodicity (:func:`_periodic`, which also sizes an RT restriction,
    :func:`_resize_restriction`), and the last one collected (:func:`_build_result`).

    Parameters
    ----------
    pump : Pump
        The geometry table with its groove openings, design, centre-distance tables and
        CCHGP axial leakage areas (:class:`gearmodel.simulation.inputs.Pump`). An involute
        pump without grooves (``grooves=None``, the default) runs with a
        :class:`gearmodel.errors.NoReliefGroovesWarning`: its trapped spaces reach thousands
        of bar; ``grooves={}`` asks for no grooves on purpose.
    conditions : Conditions
        Operating point, circuit, fluid and ports
        (:class:`gearmodel.simulation.inputs.Conditions`).
    physics : Physics, optional
        Leakage, micro-motion and lateral-film settings
        (:class:`gearmodel.simulation.inputs.Physics`); default ``Physics()``.
    options : SimulationOptions, optional
        Solver options; default ``SimulationOptions()``.
    initial_state : ndarray (S,), optional
        Node pressures [Pa] at ``phi = 0`` to start from: the ``final_state`` of an earlier
        run of the same table and circuit (a warm start, e.g. a groove candidate from the
        baseline's periodic state). Default: inlet pressure on the inlet side, outlet
        pressure on the outlet side and a linear rise along the sealed arc. An RT run still
        sizes its restriction from the kinematic flow. With micro-motion it may carry the
        8 journal positions [m] after the pressures (a ``final_state`` of such a run).
    progress : callable, optional
        Called with the history entry after every revolution.

    Returns
    -------
    SimulationResult
        With ``final_state``, the node pressures (then the journal positions, with
        micro-motion) at the end of the last revolution, and with micro-motion ``motion``
        (:func:`gearmodel.simulation.motion.motion_samples`) and, after a wear run,
        ``casing`` (the worn :class:`gearmodel.mechanics.casing.CasingProfile`).
    """
    if (isinstance(pump, Pump) and pump.grooves is None
            and getattr(pump.table, "family", "") != "cchgp"):
        warnings.warn("simulate: an involute pump without relief grooves (Pump(table), "
                      "grooves=None): its tooth spaces are trapped at the mesh and their "
                      "pressure runs to thousands of bar; give the openings of a layout, "
                      "grooves=lateral_openings(table, section44_layout(pair)).as_dict("
                      "table.module), or grooves={} for none on purpose",
                      NoReliefGroovesWarning, stacklevel=2)
    run = _set_up(pump, conditions, physics, options, initial_state)
    t0 = time.perf_counter()
    for rev in range(1, run.opt.max_revolutions + 1):
        rv = _revolution(run, rev)
        entry = _record_revolution(run, rev, rv)
        if progress is not None:
            progress(entry)
        if _periodic(run, rev, rv):
            break
        run.prev = rv.samples
        run.prev_j = rv.journals
        if run.model.n_axial:
            run.prev_z = rv.sol.y[run.model.a0:run.model.a0 + 2, :-1]
    seconds = time.perf_counter() - t0
    return _build_result(run, rv, rev, seconds)


@dataclasses.dataclass
class _Run:
    """One simulation in progress: the model, the revolution's time grid and integrator
    settings, and the state carried from one revolution to the next."""

    model: _Model
    table: object
    op: object
    opt: SimulationOptions
    props: TabulatedFluid
    circuit: str
    lateral: object
    T: float                   # the revolution [s]
    ts: np.ndarray             # output times over a revolution, both ends
    ivp: dict                  # solve_ivp's method, tolerances and Jacobian
    events: list | None
    nk: int                    # states carried over: pressures, fractions, journals, axial
    vmax: float                # largest chamber volume (the periodicity test's live chambers)
    y0: np.ndarray             # the state at the start of the next revolution
    sizing: bool               # RT: the line is held at its target while the area is sized
    released: int = 0          # the revolution at whose end the line was released
    history: list = dataclasses.field(default_factory=list)
    prev: np.ndarray | None = None       # the previous revolution's pressure samples
    prev_j: np.ndarray | None = None     # ... its journal positions
    prev_z: np.ndarray | None = None     # ... its axial positions


@dataclasses.dataclass
class _Revolution:
    """One integrated revolution: its solution, samples and measures."""

    start: float
    end: float
    sol: object
    samples: np.ndarray        # node pressures on the output grid
    fractions: np.ndarray
    journals: np.ndarray
    masses: np.ndarray         # port masses of the revolution (_Model.MASS_NAMES)
    storage: np.ndarray        # mass stored in each node over the revolution
    V_s: np.ndarray
    P: np.ndarray
    m_o: np.ndarray
    m_g: np.ndarray
    q_out: np.ndarray
    change: float = np.inf     # cycle-to-cycle change (:func:`_cycle_change`)
    qm: float = 0.0            # mean outlet flow
    stored: float = 0.0        # stored mass relative to the inlet mass
    growth: float = 0.0        # wear growth [m]


def _set_up(pump, conditions, physics, options, initial_state):
    """The checked inputs, the model (:func:`_build_model`), its state at ``phi = 0``
    (:func:`_initial_state`), an RT restriction sized for the kinematic flow
    (:func:`_kinematic_restriction`) and the integrator's settings."""
    _check_inputs(pump, conditions, physics)
    table, op = pump.table, conditions.operating_point
    opt = options or SimulationOptions()
    circuit = str(conditions.circuit).upper()
    if circuit not in ("VT", "RT"):
        raise InputError(f"circuit = {circuit!r}: allowed 'VT' or 'RT'")
    if circuit == "RT" and op.outlet_pressure <= op.inlet_pressure:
        raise InputError(f"operating_point.outlet_pressure = {op.outlet_pressure / BAR:g} bar "
                         f"is not above the inlet pressure {op.inlet_pressure / BAR:g} bar: the "
                         "RT circuit needs a restriction pressure drop (allowed: outlet > inlet)")
    fluid = conditions.fluid
    f = fl.get_fluid(fluid) if isinstance(fluid, str) else fluid
    props = TabulatedFluid(f, p_max=fluid_table_limit(op))
    physics = physics or Physics()
    model = _build_model(pump, conditions, physics, opt, circuit, f, props)
    net, lateral = model.net, physics.lateral
    T = 2.0 * np.pi / op.omega
    ns = opt.samples_per_revolution or output_samples(table.n_steps)
    ts = T * np.arange(ns + 1) / ns
    y0 = _initial_state(model, table, op, lateral, initial_state)
    # states carried over between revolutions: pressures, fractions, journals, axial positions
    nk = net.n_states + model.n_fractions + model.n_journal + model.n_axial
    sizing = _kinematic_restriction(model, table, op, opt, props)
    ivp, events = _integrator_settings(model, table, op, opt, props, lateral)
    vmax = float(np.max(net.volume[:, 3:])) if net.n_states > 3 else 1.0
    return _Run(model, table, op, opt, props, circuit, lateral, T, ts, ivp, events, nk, vmax,
                y0, sizing)


def _check_inputs(pump, conditions, physics):
    """A missing geometry table is an :class:`InputError`, an object of the wrong kind (e.g. a
    table for ``pump``, an operating point for ``conditions``) a :class:`TypeError`."""
    if pump is None or (isinstance(pump, Pump) and pump.table is None):
        raise InputError("simulate: no geometry table (build one with gearmodel.chambers.table "
                         "or `gearopt geometry`)")
    for name, value, kind, form in (
            ("pump", pump, Pump, "Pump(table, grooves=...)"),
            ("conditions", conditions, Conditions, "Conditions(operating_point, circuit=...)"),
            ("physics", physics, (Physics, type(None)), "Physics(leakage=...) or None")):
        if not isinstance(value, kind):
            raise TypeError(f"simulate: {name} got {type(value).__name__}, expected {form} "
                            "(gearmodel.simulation.inputs)")


def _build_model(pump, conditions, physics, opt, circuit, f, props):
    """The right-hand side of Eq 176 for ``pump``: the network of nodes and connections
    (:func:`gearmodel.network.builder.build_network`), with the moving journals of
    micro-motion and the Reynolds films in place of the fixed lateral gaps if ``physics``
    asks for them."""
    table, op, lateral, mechanics = (pump.table, conditions.operating_point, physics.lateral,
                                     physics.mechanics)
    leakage = physics.leakage or LeakageSettings()
    # every table's network gets the port volumes and areas of the nominal table
    ports = PortSettings(**(conditions.ports or PortSettings()).resolved(table))
    films_on = lateral is not None and lateral.on
    if films_on and pump.pair is None and table.family != "cchgp":
        raise InputError("simulate: lateral.model = reynolds needs the gear pair (pair=)")
    if films_on and opt.cavitation == "dynamic":
        raise InputError("simulate: lateral.model = reynolds runs with options.cavitation = "
                         "'static' (the films carry no gas fractions)")
    # the films replace the fixed lateral gaps LL and DL
    leak_net = dataclasses.replace(leakage, lateral_gap=0.0) if films_on else leakage
    net = build_network(table, circuit, leak_net, ports, pump.grooves, pump.vl_area)
    tank = op.inlet_pressure
    boundary = (op.inlet_pressure, op.outlet_pressure if circuit == "VT" else tank)
    mech = None
    if mechanics is not None and mechanics.micromotion:
        if films_on and table.family == "cchgp":
            raise InputError(CCHGP_FILMS_ON_JOURNALS.format(where="simulate"))
        if pump.pair is None and table.family != "cchgp":
            raise InputError("simulate: mechanics.micromotion needs the gear pair (pair=)")
        rho, _, nu = props.state(np.array([[op.inlet_pressure]]))
        mu = float(rho[0, 0] * nu[0, 0])             # the drain's film, inlet pressure
        others = [(t, build_network(t, circuit, leak_net, ports, g, pump.vl_area))
                  for t, g in pump.center_tables]
        mech = MicroMotion(table, net, mechanics, pump.pair, op.omega, mu, leakage, others)
    films = None
    if films_on:
        # kernel numpy: scikit-fem's assembly of the film forms (the reference path)
        films = LateralFilms(table, net, lateral, pump.pair, op, props,
                             leakage.shaft(table.root_radius),
                             assembly="skfem" if opt.kernel == "numpy" else "direct")
    return _Model(net, props, op, opt, boundary, raw=f, mechanics=mech, films=films)


def _initial_state(model, table, op, lateral, initial_state):
    """The integrated state at ``phi = 0``: the node states of the initial pressures
    (:func:`gearmodel.simulation.model._initial_pressures`, or the checked warm start
    ``initial_state``), the equilibrium gas fractions of the dynamic cavitation model, the
    journal and axial positions and the zero port masses."""
    net, mech = model.net, model.mech
    p_init = _initial_pressures(table, net, op)
    j_init = np.zeros(model.n_journal)
    z_init = np.zeros(model.n_axial)
    if initial_state is not None:
        warm = np.asarray(initial_state, dtype=float)
        if model.n_axial and warm.shape == (p_init.size + model.n_journal + 2,):
            warm, z_init = warm[:-2], warm[-2:]
            if not np.all(np.abs(z_init) < lateral.gap - lateral.min_film):
                raise InputError("simulate: initial_state's axial positions leave less than "
                                 f"lateral.min_film_um = {lateral.min_film * 1e6:g} um of film")
        if mech is not None and warm.shape == (p_init.size + 8,):
            warm, j_init = warm[:p_init.size], warm[p_init.size:]
            if not np.all(np.hypot(j_init[0::2], j_init[1::2]) < mech.C):
                raise InputError("simulate: initial_state's journal positions are outside "
                                 f"the bearing clearance {mech.C * 1e6:g} um")
        if warm.shape != p_init.shape or not np.all(np.isfinite(warm)) or np.any(warm <= 0.0):
            raise InputError(f"simulate: initial_state needs {p_init.size} finite positive node "
                             f"pressures [Pa] (the final_state of a run of this table and "
                             f"circuit), got shape {warm.shape}")
        p_init = warm
    frac0 = (np.concatenate([np.asarray(x, dtype=float)
                             for x in fl.equilibrium_fractions(model.raw, p_init)])
             if model.dynamic else np.zeros(0))
    return np.concatenate([model.states_from_pressures(0.0, p_init, j_init), frac0, j_init,
                           z_init, np.zeros(_Model.N_MASS)])


def _kinematic_restriction(model, table, op, opt, props):
    """RT: the restriction sized for the kinematic flow at the target pressure drop (Eq 177),
    the line held at the target while it is re-sized for the delivered flow
    (:func:`_resize_restriction`); returns whether that sizing runs."""
    net = model.net
    sizing = net.restriction is not None and opt.restriction_iterations > 0
    if net.restriction is not None:
        dp = op.outlet_pressure - op.inlet_pressure
        rho = float(props.density(op.outlet_pressure))
        q = table.displacement * op.speed_rpm / 60.0
        model.area_scale[net.restriction] = q / (opt.cq_max * np.sqrt(2.0 * dp / rho)) / 1e-6
        model.hold_line = sizing
    return sizing


def _integrator_settings(model, table, op, opt, props, lateral):
    """``(ivp, events)``: the keywords of :func:`scipy.integrate.solve_ivp` (method,
    tolerances, the vectorized finite-difference Jacobian) and its stop events (metal
    contact with micro-motion, a film at its limit with floating gears)."""
    net, mech = model.net, model.mech
    form = "mass" if model.mass_form else "density" if model.density_form else "pressure"
    atol = _tolerances(net, table, op, opt, props, model.n_fractions, form,
                       mech.C if mech is not None else None,
                       lateral.gap if model.n_axial else None)
    events = [e for e in (metal_contact_event(model) if mech is not None else None,
                          film_event(model) if model.n_axial else None) if e is not None]
    rtol = integrator_rtol(model, opt)
    rhs = compiled_rhs(model, opt)
    if rhs is not None:
        ivp = dict(method=opt.method, rtol=rtol, atol=atol,
                   **({} if opt.method == "LSODA" else {"jac": rhs.jacobian}))
    else:
        ivp = dict(method=opt.method, rtol=rtol, atol=atol, vectorized=True,
                   **({} if opt.method == "LSODA" else {"jac": model.jacobian}))
    model.rhs = rhs if rhs is not None else model
    return ivp, events or None


def compiled_rhs(model, opt):
    """The compiled right-hand side of ``model``
    (:class:`gearmodel.simulation.kernels.CompiledModel`) if ``opt.kernel`` asks for it and the
    model's sub-models allow it, else None (the numpy model)."""
    if opt.kernel != "compiled":
        return None
    return kernels.CompiledModel(model) if kernels.supported(model) else None


def _integrate(run, rev, start, end):
    """The solution of Eq 176 over revolution ``rev`` from ``run.y0`` (with the films, their
    step by step integration, :func:`gearmodel.simulation.lateral.integrate_with_films`);
    an exhausted evaluation budget, a stop event or a failure is raised as a
    :class:`SolverError`."""
    model, opt = run.model, run.opt
    model.evaluations_left = opt.max_evaluations
    try:
        if model.films is not None:
            sol = integrate_with_films(model, start, end, run.y0, run.ts, run.events, **run.ivp)
        else:
            t_eval = np.clip(start + run.ts, start, end)
            if model.rhs is not model and opt.method == "BDF":
                # the compiled model with the compiled BDF (scipy's method and error control;
                # the compiled model has no films, so its one event is the metal contact)
                sol = model.rhs.integrate(start, end, run.y0, t_eval, run.ivp["rtol"],
                                          run.ivp["atol"])
            else:
                sol = solve_ivp(model.rhs, (start, end), run.y0, t_eval=t_eval,
                                events=run.events, **run.ivp)
    except EvaluationBudgetExceeded as exc:
        deg = np.degrees((exc.args[0] - start) * run.op.omega)
        raise SolverError(f"simulate: revolution {rev} took more than solver.max_evaluations "
                          f"= {opt.max_evaluations} ODE evaluations (stopped at {deg:.3g} "
                          "deg of the revolution); raise it, or coarsen the tolerances"
                          ) from None
    if sol.status == 1:
        if model.mech is not None and len(sol.t_events[0]):
            raise metal_contact_error(model, sol, start, rev)
        raise balance_failed_error(model, sol, start, rev)
    if not sol.success:
        raise SolverError(f"simulate: the integrator failed in revolution {rev}: "
                           f"{sol.message}")
    return sol


def _revolution(run, rev):
    """Revolution ``rev`` integrated (:func:`_integrate`) and sampled on the output grid: node
    pressures, fractions, journals, port masses, the mass stored in the nodes and the flows;
    ``run.y0`` moves on to its end (port masses reset)."""
    model, net, ts, y0, nk = run.model, run.model.net, run.ts, run.y0, run.nk
    mech = model.mech
    start = (rev - 1) * run.T
    end = start + run.T
    sol = _integrate(run, rev, start, end)
    S = net.n_states
    journals = sol.y[model.j0:model.j0 + model.n_journal, :-1]
    geo_s = model.geometry(start + ts[:-1], len(ts) - 1, journals if mech else None)
    samples = model.pressures(start + ts[:-1], sol.y[:S, :-1], geo_s)
    fractions = sol.y[S:S + model.n_fractions, :-1]
    masses = sol.y[nk:, -1] - y0[nk:]
    jn = model.j0 + model.n_journal
    j_end, j_start = (sol.y[model.j0:jn, -1], y0[model.j0:jn]) if mech else (None, None)
    storage = (_node_masses(model, end, sol.y[:S, -1], j_end)
               - _node_masses(model, start, y0[:S], j_start))
    run.y0 = np.concatenate([sol.y[:nk, -1], np.zeros(_Model.N_MASS)])
    V_s, _, P, _, m_o, _, m_g = model.flows(start + ts[:-1], samples, geo_s)
    q_out = m_o[net.outlet_port] / run.props.density(P[1])
    return _Revolution(start, end, sol, samples, fractions, journals, masses, storage, V_s, P,
                       m_o, m_g, q_out)


def _cycle_change(run, rv):
    """The periodicity test's cycle-to-cycle change of revolution ``rv`` (``inf`` for the
    first): the RMS over the revolution of each node's pressure change, worst node."""
    if run.prev is None:
        return np.inf
    model, S = run.model, run.model.net.n_states
    # an RMS: a sharp pressurisation spike that moves by one solver step would dominate a
    # maximum
    # chambers count only while they hold fluid: an emptied CCHGP part (its sealing
    # surface has left the face) keeps a dead volume whose pressure drifts with no effect
    live = (rv.V_s.T > 0.01 * run.vmax) | (np.arange(S) < 3)[:, None]
    sq = np.where(live, (rv.samples - run.prev) ** 2, 0.0).sum(axis=1)
    rms = np.sqrt(sq / np.maximum(live.sum(axis=1), 1))
    # per node relative to its own swing over the cycle (a trapped chamber of a stiff
    # fluid swings by thousands of bar), at least the pressure rise plus 1 bar
    swing = np.maximum(np.ptp(rv.samples, axis=1), run.op.delta_p + BAR)
    change = float(np.max(rms / swing))
    if model.mech is not None:
        # and every journal's RMS change relative to the clearance
        jrms = np.sqrt(np.mean((rv.journals - run.prev_j) ** 2, axis=1)) / model.mech.C
        change = max(change, float(np.max(jrms)))
    if model.n_axial:
        # and every gear's axial position relative to the mean gap
        za = rv.sol.y[model.a0:model.a0 + 2, :-1]
        zrms = np.sqrt(np.mean((za - run.prev_z) ** 2, axis=1)) / run.lateral.gap
        change = max(change, float(np.max(zrms)))
    return change


def _mass_balance(model, masses, storage):
    """``(imbalance, stored)`` of a revolution relative to its inlet mass.

    ``(m_in - m_out - m_drain) / m_in`` is the mass stored in the pump over the revolution
    (zero at a periodic state) plus the integration error of the mass conservation; the
    periodicity test takes the stored mass itself (sum of ``rho V`` of the nodes).
    """
    m_in = abs(masses[0]) if masses[0] else 1.0
    imbalance = abs(masses[0] - masses[1] - masses[2]) / m_in
    stored = abs(float(np.sum(storage))) / m_in if not model.dynamic else imbalance
    return imbalance, stored


def _record_revolution(run, rev, rv):
    """The history entry of revolution ``rv``, appended to ``run.history``: cycle-to-cycle
    change (:func:`_cycle_change`), mean outlet flow, mass balance (:func:`_mass_balance`),
    journals and wear, films, RT restriction and line; the measures are kept on ``rv``."""
    model, net, mech, films = run.model, run.model.net, run.model.mech, run.model.films
    rv.change = _cycle_change(run, rv)
    rv.qm = float(np.mean(rv.q_out))
    imbalance, rv.stored = _mass_balance(model, rv.masses, rv.storage)
    entry = {"revolution": rev, "pressure_change": rv.change, "mean_outlet_flow": rv.qm,
             "mass_imbalance": float(imbalance), "mass_stored": float(rv.stored)}
    # the integrator's work: right-hand sides, Jacobians, LU factorizations (and steps, where
    # the integrator counts them)
    for key, name in (("nfev", "ode_rhs_calls"), ("njev", "ode_jacobians"),
                      ("nlu", "ode_factorizations"), ("n_steps", "ode_steps")):
        value = getattr(rv.sol, key, None)
        if value is not None:
            entry[name] = int(value)
    if mech is not None:
        entry["eccentricity_ratio_max"] = float(np.max(mech.eccentricity_ratio(rv.journals)))
        if not mech.rigid:
            rv.growth = mech.record_wear(run.op.omega * (rv.start + run.ts[:-1]), rv.journals)
            entry["wear_growth_um"] = rv.growth * 1e6
    if films is not None:
        entry["film_min_um"] = float(min(r["h_min"].min() for r in films.record) * 1e6)
        if model.n_axial:
            za = rv.sol.y[model.a0:model.a0 + 2, -1] * 1e6
            entry["axial_position_driver_um"] = float(za[0])
            entry["axial_position_driven_um"] = float(za[1])
    if net.restriction is not None:
        entry["restriction_area"] = float(model.area_scale[net.restriction] * 1e-6)
        entry["line_pressure_mean"] = float(np.mean(rv.P[2]))
        entry["line_pressure_p2p"] = float(np.ptp(rv.P[2]))
    run.history.append(entry)
    return entry


def _periodic(run, rev, rv):
    """Whether revolution ``rev`` ends the run: after ``min_revolutions``, the chambers
    (:func:`_cycle_change`) and the mean outlet flow repeat to ``periodic_tol``, the stored
    mass is below :data:`MASS_TOL`, the casing no longer wears, and no RT sizing moved the
    line in this revolution (:func:`_resize_restriction`, run here while sizing)."""
    opt, history, mech = run.opt, run.history, run.model.mech
    qm = rv.qm
    dq = (abs(qm - history[-2]["mean_outlet_flow"]) / max(abs(qm), 1e-30)
          if len(history) > 1 else np.inf)
    # the revolution after the release starts with the line's step to its orbit (a flow
    # pulse between the outlet volume and the line): not a periodic revolution either
    resized = run.sizing or (run.released and rev == run.released + 1)
    if run.sizing:
        _resize_restriction(run, rev, rv)
    worn = mech is None or rv.growth < opt.periodic_tol * mech.C
    return bool(rev >= opt.min_revolutions and rv.change < opt.periodic_tol
                and dq < opt.periodic_tol and rv.stored < MASS_TOL and not resized and worn)


def _resize_restriction(run, rev, rv):
    """RT: the restriction re-sized for the delivered flow after revolution ``rev``, and the
    line released once the chambers repeat and the area has settled.

    The line is held at the target pressure, so the restriction that carries the mean inflow
    of the line at that pressure scales with the flow (the orifice flow at a given pressure
    difference is proportional to its area): re-sized after every revolution, then the line
    is released once the chambers repeat and the area has settled (or after
    ``restriction_iterations`` revolutions), on the periodic orbit of its linearised
    equation (:func:`_line_ripple_start`). Released, the mean line pressure stays at the
    target up to the ripple's second-order effect on the mean orifice flow; the slow mode of
    the line capacitance charging through the restriction (1.6 revolutions for Ref 2 at
    2000 rpm) is not excited.
    """
    model, net, op, opt, y0 = run.model, run.model.net, run.op, run.opt, run.y0
    net_in = (model.Bo[2] @ rv.m_o + model.Bg[2] @ rv.m_g)
    out = rv.m_o[net.restriction]
    q_in, q_r = float(np.mean(net_in + out)), float(np.mean(out))
    factor = float(np.clip(q_in / q_r, 0.1, 10.0)) if q_in > 0.0 and q_r > 0.0 else 1.0
    model.area_scale[net.restriction] *= factor
    if ((abs(factor - 1.0) < 0.25 * opt.periodic_tol and rv.change < opt.periodic_tol)
            or rev >= opt.restriction_iterations):
        run.sizing = model.hold_line = False
        run.released = rev
        j_end = y0[model.j0:model.j0 + model.n_journal] if model.mech else None
        p_end = model.pressures(rv.end, y0[:net.n_states],
                                model.geometry(rv.end, 1, j_end))[:, 0]
        p_end[2] = op.outlet_pressure + _line_ripple_start(
            net_in + out, q_r, net.volume[0, 2], run.props, op, op.inlet_pressure)
        y0[2] = model.states_from_pressures(rv.end, p_end, j_end)[2]


def _build_result(run, rv, rev, seconds):
    """The :class:`SimulationResult` of the last revolution ``rv`` (:func:`_result`) with its
    mass balance, history, ``final_state`` and the summary metrics of Chapter 7
    (:func:`gearmodel.simulation.results.summary_metrics`)."""
    model, net, table, op, props = run.model, run.model.net, run.table, run.op, run.props
    mech, films, y0, ts = model.mech, model.films, run.y0, run.ts
    res = _result(model, net, table, op, props, run.circuit, run.T, ts[:-1], rv.samples,
                  rv.fractions, rv.journals)
    res.mass_per_revolution = dict(zip(_Model.MASS_NAMES, rv.masses.tolist()))
    res.mass_per_revolution["storage_inlet"] = float(rv.storage[0])
    res.mass_per_revolution["storage_total"] = float(np.sum(rv.storage))
    res.port_density = {"inlet": float(np.mean(props.density(res.pressures["inlet"]))),
                        "outlet": float(np.mean(props.density(res.pressures["outlet"])))}
    res.history = run.history
    j_end = y0[model.j0:model.j0 + model.n_journal] if mech else None
    res.final_state = model.pressures(rev * run.T, y0[:net.n_states],
                                      model.geometry(rev * run.T, 1, j_end))[:, 0]
    if mech is not None:
        res.final_state = np.concatenate([res.final_state, y0[model.j0:model.j0 + 8]])
        res.casing = mech.casing if not mech.rigid else None
    if model.n_axial:
        res.final_state = np.concatenate([res.final_state, y0[model.a0:model.a0 + 2]])
    res.metrics = summary_metrics(res, table, op, seconds, rev, run.circuit)
    if films is not None:
        z_s = rv.sol.y[model.a0:model.a0 + 2, :-1] if model.n_axial else None
        res.lateral = lateral_samples(films, rv.start + ts[:-1], rv.samples, z_s)
        res.metrics["lateral"] = lateral_summary(res.lateral, run.lateral)
    last = run.history[-1]
    res.metrics["periodic"] = bool(last["pressure_change"] < run.opt.periodic_tol
                                   and last["mass_stored"] < MASS_TOL)
    return res


def _line_ripple_start(m_in, m_r, volume, props, op, tank):
    """Line pressure deviation [Pa] at the start of the revolution on the periodic orbit of
    the linearised delivery line, for releasing it after the restriction sizing.

    ``(V rho / K) dp/dt = mdot_in(t) - m_r (1 + p / (2 dp))``: the line's compliance fed by
    the inflow samples ``m_in`` of the held revolution (uniform in time) and drained by the
    restriction, linearised about its mean mass flow ``m_r`` at the pressure rise ``dp``. Its
    periodic solution is ``P_k = M_k / (i w_k C + m_r / (2 dp))`` harmonic by harmonic.
    Released from the constant target instead, the line carries a transient of the ripple's
    size that decays with ``C 2 dp / m_r`` (1.6 revolutions for Ref 2 at 2000 rpm), and the
    delivery pressure ripple read 0.476 bar one revolution after the release against 0.435
    three revolutions later.
    """
    m_in = np.asarray(m_in, dtype=float)
    n = len(m_in)
    rho, K = props.density_and_bulk_modulus(op.outlet_pressure)
    C = volume * float(rho) / float(K)
    dp = op.outlet_pressure - tank
    spec = np.fft.rfft(m_in - np.mean(m_in))
    w = op.omega * np.arange(len(spec))
    P = spec / (1j * w * C + m_r / (2.0 * dp))
    P[0] = 0.0
    return float(np.fft.irfft(P, n)[0])


def _result(model, net, table, op, f, circuit, T, ts, y, fractions=None, journals=None):
    phi = np.mod(op.omega * ts, 2.0 * np.pi)
    motion = (model.mech.state(op.omega * ts, journals, angles=True)
              if model.mech is not None else None)
    _, _, P, q_o, m_o, q_g, m_g = model.flows(ts, y, model.geometry(ts, len(ts), journals),
                                             motion=motion)
    rho_in, rho_out = f.density(P[0]), f.density(P[1])
    pressures = {"inlet": P[0], "outlet": P[1]}
    if circuit == "RT":
        pressures["line"] = P[2]
    for name, sl in net.dc_slices.items():
        pressures[name] = P[sl].T
    leak = {}
    for fam in ("RL", "LL", "DL"):
        idx = [j for j, nm in enumerate(net.g_names) if nm.startswith(fam + "_")]
        if idx:
            leak[fam] = q_g[idx].sum(axis=0)
        idx = [j for j, nm in enumerate(net.o_names) if nm.startswith(fam + "_")]
        if idx:
            leak[fam] = leak.get(fam, 0.0) + q_o[idx].sum(axis=0)
    drain = m_g[net.drains].sum(axis=0) if len(net.drains) else np.zeros(len(ts))
    if model.films is not None:
        # the films' flow into the shaft drains (they replace DL)
        drain = drain + film_drain_samples(model.films, ts, y)
    kin = np.interp(phi, np.append(table.phi, 2.0 * np.pi),
                    np.append(table.kinematic_flow, table.kinematic_flow[0])) * op.omega
    gas = f.gas_volume_fraction(P[: net.n_states]).T
    if model.dynamic and fractions is not None and fractions.size:
        # free gas + vapour volume fraction of Eq 184: 1 - rho (1 - f_v - f_g) / rho_l
        S = net.n_states
        fv, fg = fractions[:S], fractions[S:]
        p = P[:S]
        rho = fl.mixture_density_dynamic(model.raw, p, fv, fg)
        gas = np.clip(1.0 - rho * (1.0 - fv - fg) / fl.liquid_density(model.raw, p), 0.0, 1.0).T
    return SimulationResult(
        phi=phi, t=ts - ts[0], pressures=pressures,
        outlet_flow=m_o[net.outlet_port] / rho_out, inlet_flow=m_o[net.inlet_port] / rho_in,
        kinematic_flow=kin, leakages=leak,
        mass_flows={"inlet": m_o[net.inlet_port], "outlet": m_o[net.outlet_port], "drain": drain},
        gas_fraction=gas, metrics={},
        motion=motion_samples(model.mech, motion, P) if motion is not None else None)
