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

import numpy as np
from scipy.integrate import solve_ivp

from gearmodel import fluid as fl
from gearmodel.errors import InputError, SolverError
from gearmodel.fluid.table import TabulatedFluid
from gearmodel.lubrication.films import LateralFilms
from gearmodel.mechanics.micromotion import MicroMotion
from gearmodel.network.builder import build_network
from gearmodel.network.settings import LeakageSettings, PortSettings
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
from gearmodel.simulation.lateral import (
    CCHGP_FILMS_ON_JOURNALS,
    balance_failed_error,
    film_drain_samples,
    film_event,
    integrate_with_films,
    lateral_samples,
    lateral_summary,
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


def simulate(table, operating_point, fluid="iso-vg46-table11", circuit="VT", leakage=None,
             ports=None, grooves=None, options=None, vl_area=None, progress=None,
             initial_state=None, mechanics=None, pair=None, center_tables=(), lateral=None):
    """Periodic steady state of a pump at an operating point (Sections 5.1-5.6).

    Parameters
    ----------
    table : GeometryTable
        Chamber geometry (:func:`gearmodel.chambers.table.involute_table` or ``cchgp_table``).
    operating_point : OperatingPoint
    fluid : str or gearmodel.fluid.parameters.Fluid
        A named fluid of :data:`gearmodel.fluid.parameters.FLUIDS` or a fluid object.
    circuit : {"VT", "RT"}
        Volume or restriction termination (Figure 44).
    leakage : LeakageSettings, optional
        ``LeakageSettings(enabled=False)`` removes RL, LL and DL.
    ports : PortSettings, optional
    grooves : dict of ndarray (n, N), optional
        Relief-groove openings ``HG1, LG1, HG2, LG2`` [m^2] on the table's grid (Eq 191).
    options : SimulationOptions, optional
    vl_area : float or (float, float), optional
        CCHGP axial leakage areas [m^2] overriding the table's (Section 5.5).
    progress : callable, optional
        Called with the history entry after every revolution.
    initial_state : ndarray (S,), optional
        Node pressures [Pa] at ``phi = 0`` to start from: the ``final_state`` of an earlier
        run of the same table and circuit (a warm start, e.g. a groove candidate from the
        baseline's periodic state). Default: inlet pressure on the inlet side, outlet
        pressure on the outlet side and a linear rise along the sealed arc. An RT run still
        sizes its restriction from the kinematic flow. With micro-motion it may carry the
        8 journal positions [m] after the pressures (a ``final_state`` of such a run).
    mechanics : MechanicsSettings, optional
        ``micromotion=True`` integrates the four journals with the pressures
        (:mod:`gearmodel.mechanics.micromotion`); default: gears at their nominal centres.
    pair : GearPair, optional
        The design of ``table`` (needed with micro-motion: contact lines, dual-flank
        distance).
    center_tables : sequence of (GeometryTable, grooves), optional
        With micro-motion, tables of the same pump on the same grid at other centre
        distances with their groove openings (:func:`gearmodel.mechanics.centre.centre_distances`):
        the geometry then follows the journals' centre distance (blended linearly).
    lateral : LateralSettings, optional
        ``model="reynolds"`` replaces the fixed lateral gaps (LL, DL) by the four Reynolds
        films and, with ``axial="dynamic"``, lets the gears float on them
        (:mod:`gearmodel.lubrication.films`, :mod:`gearmodel.simulation.lateral`); needs
        ``pair``. The result then has ``lateral`` (:func:`lateral_samples`) and the summary
        block ``metrics["lateral"]``.

    Returns
    -------
    SimulationResult
        With ``final_state``, the node pressures (then the journal positions, with
        micro-motion) at the end of the last revolution, and with micro-motion ``motion``
        (:func:`gearmodel.simulation.motion.motion_samples`) and, after a wear run,
        ``casing`` (the worn :class:`gearmodel.mechanics.casing.CasingProfile`).
    """
    if table is None:
        raise InputError("simulate: no geometry table (build one with gearmodel.chambers.table "
                         "or `gearopt geometry`)")
    op = operating_point
    opt = options or SimulationOptions()
    circuit = str(circuit).upper()
    if circuit not in ("VT", "RT"):
        raise InputError(f"circuit = {circuit!r}: allowed 'VT' or 'RT'")
    if circuit == "RT" and op.outlet_pressure <= op.inlet_pressure:
        raise InputError(f"operating_point.outlet_pressure = {op.outlet_pressure / BAR:g} bar "
                         f"is not above the inlet pressure {op.inlet_pressure / BAR:g} bar: the "
                         "RT circuit needs a restriction pressure drop (allowed: outlet > inlet)")
    f = fl.get_fluid(fluid) if isinstance(fluid, str) else fluid
    props = TabulatedFluid(f, p_max=fluid_table_limit(op))
    leakage = leakage or LeakageSettings()
    # every table's network gets the port volumes and areas of the nominal table
    ports = PortSettings(**(ports or PortSettings()).resolved(table))
    films_on = lateral is not None and lateral.on
    if films_on and pair is None and table.family != "cchgp":
        raise InputError("simulate: lateral.model = reynolds needs the gear pair (pair=)")
    if films_on and opt.cavitation == "dynamic":
        raise InputError("simulate: lateral.model = reynolds runs with options.cavitation = "
                         "'static' (the films carry no gas fractions)")
    # the films replace the fixed lateral gaps LL and DL
    leak_net = dataclasses.replace(leakage, lateral_gap=0.0) if films_on else leakage
    net = build_network(table, circuit, leak_net, ports, grooves, vl_area)
    tank = op.inlet_pressure
    boundary = (op.inlet_pressure, op.outlet_pressure if circuit == "VT" else tank)
    mech = None
    if mechanics is not None and mechanics.micromotion:
        if films_on and table.family == "cchgp":
            raise InputError(CCHGP_FILMS_ON_JOURNALS.format(where="simulate"))
        if pair is None and table.family != "cchgp":
            raise InputError("simulate: mechanics.micromotion needs the gear pair (pair=)")
        rho, _, nu = props.state(np.array([[op.inlet_pressure]]))
        mu = float(rho[0, 0] * nu[0, 0])             # the drain's film, inlet pressure
        others = [(t, build_network(t, circuit, leak_net, ports, g, vl_area))
                  for t, g in center_tables]
        mech = MicroMotion(table, net, mechanics, pair, op.omega, mu, leakage, others)
    films = None
    if films_on:
        films = LateralFilms(table, net, lateral, pair, op, props, leakage.shaft(table.root_radius))
    model = _Model(net, props, op, opt, boundary, raw=f, mechanics=mech, films=films)
    T = 2.0 * np.pi / op.omega
    ns = opt.samples_per_revolution or output_samples(table.n_steps)
    ts = T * np.arange(ns + 1) / ns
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
    frac0 = (np.concatenate([np.asarray(x, dtype=float) for x in fl.equilibrium_fractions(f, p_init)])
             if model.dynamic else np.zeros(0))
    y0 = np.concatenate([model.states_from_pressures(0.0, p_init, j_init), frac0, j_init,
                         z_init, np.zeros(_Model.N_MASS)])
    # states carried over between revolutions: pressures, fractions, journals, axial positions
    nk = net.n_states + model.n_fractions + model.n_journal + model.n_axial
    sizing = net.restriction is not None and opt.restriction_iterations > 0
    released = 0               # the revolution at whose end the line was released
    if net.restriction is not None:
        # size the restriction for the kinematic flow at the target pressure drop (Eq 177),
        # then for the delivered flow with the line held at the target (below)
        dp = op.outlet_pressure - tank
        rho = float(props.density(op.outlet_pressure))
        q = table.displacement * op.speed_rpm / 60.0
        model.area_scale[net.restriction] = q / (opt.cq_max * np.sqrt(2.0 * dp / rho)) / 1e-6
        model.hold_line = sizing
    form = "mass" if model.mass_form else "density" if model.density_form else "pressure"
    atol = _tolerances(net, table, op, opt, props, model.n_fractions, form,
                       mech.C if mech is not None else None,
                       lateral.gap if model.n_axial else None)
    events = [e for e in (metal_contact_event(model) if mech is not None else None,
                          film_event(model) if model.n_axial else None) if e is not None]
    events = events or None
    rtol = integrator_rtol(model, opt)
    history = []
    prev = prev_j = prev_z = None
    vmax = float(np.max(net.volume[:, 3:])) if net.n_states > 3 else 1.0
    t0 = time.perf_counter()
    rev = 0
    samples = None
    for rev in range(1, opt.max_revolutions + 1):
        start = (rev - 1) * T
        end = start + T
        model.evaluations_left = opt.max_evaluations
        ivp = dict(method=opt.method, rtol=rtol, atol=atol, vectorized=True,
                   **({} if opt.method == "LSODA" else {"jac": model.jacobian}))
        try:
            if films is not None:
                sol = integrate_with_films(model, start, end, y0, ts, events, **ivp)
            else:
                sol = solve_ivp(model, (start, end), y0, t_eval=np.clip(start + ts, start, end),
                                events=events, **ivp)
        except EvaluationBudgetExceeded as exc:
            deg = np.degrees((exc.args[0] - start) * op.omega)
            raise SolverError(f"simulate: revolution {rev} took more than solver.max_evaluations "
                              f"= {opt.max_evaluations} ODE evaluations (stopped at {deg:.3g} "
                              "deg of the revolution); raise it, or coarsen the tolerances"
                              ) from None
        if sol.status == 1:
            if mech is not None and len(sol.t_events[0]):
                raise metal_contact_error(model, sol, start, rev)
            raise balance_failed_error(model, sol, start, rev)
        if not sol.success:
            raise SolverError(f"simulate: the integrator failed in revolution {rev}: "
                               f"{sol.message}")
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
        y0 = np.concatenate([sol.y[:nk, -1], np.zeros(_Model.N_MASS)])
        V_s, _, P, _, m_o, _, m_g = model.flows(start + ts[:-1], samples, geo_s)
        q_out = m_o[net.outlet_port] / props.density(P[1])
        # cycle-to-cycle change: the RMS over the revolution of each node's pressure change
        # (a sharp pressurisation spike that moves by one solver step would dominate a
        # maximum), worst node
        # chambers count only while they hold fluid: an emptied CCHGP part (its sealing
        # surface has left the face) keeps a dead volume whose pressure drifts with no effect
        change = np.inf
        if prev is not None:
            live = (V_s.T > 0.01 * vmax) | (np.arange(S) < 3)[:, None]
            sq = np.where(live, (samples - prev) ** 2, 0.0).sum(axis=1)
            rms = np.sqrt(sq / np.maximum(live.sum(axis=1), 1))
            # per node relative to its own swing over the cycle (a trapped chamber of a stiff
            # fluid swings by thousands of bar), at least the pressure rise plus 1 bar
            swing = np.maximum(np.ptp(samples, axis=1), op.delta_p + BAR)
            change = float(np.max(rms / swing))
            if mech is not None:
                # and every journal's RMS change relative to the clearance
                jrms = np.sqrt(np.mean((journals - prev_j) ** 2, axis=1)) / mech.C
                change = max(change, float(np.max(jrms)))
            if model.n_axial:
                # and every gear's axial position relative to the mean gap
                za = sol.y[model.a0:model.a0 + 2, :-1]
                zrms = np.sqrt(np.mean((za - prev_z) ** 2, axis=1)) / lateral.gap
                change = max(change, float(np.max(zrms)))
        qm = float(np.mean(q_out))
        # (m_in - m_out - m_drain) / m_in: the mass stored in the pump over the revolution
        # (zero at a periodic state) plus the integration error of the mass conservation;
        # the periodicity test takes the stored mass itself (sum of rho V of the nodes)
        m_in = abs(masses[0]) if masses[0] else 1.0
        imbalance = abs(masses[0] - masses[1] - masses[2]) / m_in
        stored = abs(float(np.sum(storage))) / m_in if not model.dynamic else imbalance
        entry = {"revolution": rev, "pressure_change": change, "mean_outlet_flow": qm,
                 "mass_imbalance": float(imbalance), "mass_stored": float(stored)}
        growth = 0.0
        if mech is not None:
            entry["eccentricity_ratio_max"] = float(np.max(mech.eccentricity_ratio(journals)))
            if not mech.rigid:
                growth = mech.record_wear(op.omega * (start + ts[:-1]), journals)
                entry["wear_growth_um"] = growth * 1e6
        if films is not None:
            entry["film_min_um"] = float(min(r["h_min"].min() for r in films.record) * 1e6)
            if model.n_axial:
                za = sol.y[model.a0:model.a0 + 2, -1] * 1e6
                entry["axial_position_driver_um"] = float(za[0])
                entry["axial_position_driven_um"] = float(za[1])
        if net.restriction is not None:
            entry["restriction_area"] = float(model.area_scale[net.restriction] * 1e-6)
            entry["line_pressure_mean"] = float(np.mean(P[2]))
            entry["line_pressure_p2p"] = float(np.ptp(P[2]))
        history.append(entry)
        if progress is not None:
            progress(entry)
        dq = (abs(qm - history[-2]["mean_outlet_flow"]) / max(abs(qm), 1e-30)
              if len(history) > 1 else np.inf)
        # the revolution after the release starts with the line's step to its orbit (a flow
        # pulse between the outlet volume and the line): not a periodic revolution either
        resized = sizing or (released and rev == released + 1)
        if sizing:
            # the line is held at the target pressure, so the restriction that carries the
            # mean inflow of the line at that pressure scales with the flow (the orifice flow
            # at a given pressure difference is proportional to its area): re-sized after
            # every revolution, then the line is released once the chambers repeat and the
            # area has settled (or after restriction_iterations revolutions). Released, the
            # mean line pressure stays at the target up to the ripple's second-order effect
            # on the mean orifice flow; the slow mode of the line capacitance charging
            # through the restriction (1.6 revolutions for Ref 2 at 2000 rpm) is not excited
            net_in = (model.Bo[2] @ m_o + model.Bg[2] @ m_g)
            out = m_o[net.restriction]
            q_in, q_r = float(np.mean(net_in + out)), float(np.mean(out))
            factor = float(np.clip(q_in / q_r, 0.1, 10.0)) if q_in > 0.0 and q_r > 0.0 else 1.0
            model.area_scale[net.restriction] *= factor
            if ((abs(factor - 1.0) < 0.25 * opt.periodic_tol and change < opt.periodic_tol)
                    or rev >= opt.restriction_iterations):
                sizing = model.hold_line = False
                released = rev
                j_end = y0[model.j0:model.j0 + model.n_journal] if mech else None
                p_end = model.pressures(end, y0[:S], model.geometry(end, 1, j_end))[:, 0]
                p_end[2] = op.outlet_pressure + _line_ripple_start(
                    net_in + out, q_r, net.volume[0, 2], props, op, tank)
                y0[2] = model.states_from_pressures(end, p_end, j_end)[2]
        worn = mech is None or growth < opt.periodic_tol * mech.C
        if (rev >= opt.min_revolutions and change < opt.periodic_tol and dq < opt.periodic_tol
                and stored < MASS_TOL and not resized and worn):
            break
        prev = samples
        prev_j = journals
        if model.n_axial:
            prev_z = sol.y[model.a0:model.a0 + 2, :-1]
    seconds = time.perf_counter() - t0
    res = _result(model, net, table, op, props, circuit, T, ts[:-1], samples, fractions,
                  journals)
    res.mass_per_revolution = dict(zip(_Model.MASS_NAMES, masses.tolist()))
    res.mass_per_revolution["storage_inlet"] = float(storage[0])
    res.mass_per_revolution["storage_total"] = float(np.sum(storage))
    res.port_density = {"inlet": float(np.mean(props.density(res.pressures["inlet"]))),
                        "outlet": float(np.mean(props.density(res.pressures["outlet"])))}
    res.history = history
    j_end = y0[model.j0:model.j0 + model.n_journal] if mech else None
    res.final_state = model.pressures(rev * T, y0[:net.n_states],
                                      model.geometry(rev * T, 1, j_end))[:, 0]
    if mech is not None:
        res.final_state = np.concatenate([res.final_state, y0[model.j0:model.j0 + 8]])
        res.casing = mech.casing if not mech.rigid else None
    if model.n_axial:
        res.final_state = np.concatenate([res.final_state, y0[model.a0:model.a0 + 2]])
    res.metrics = summary_metrics(res, table, op, seconds, rev, circuit)
    if films is not None:
        z_s = sol.y[model.a0:model.a0 + 2, :-1] if model.n_axial else None
        res.lateral = lateral_samples(films, start + ts[:-1], samples, z_s)
        res.metrics["lateral"] = lateral_summary(res.lateral, lateral)
    last = history[-1]
    res.metrics["periodic"] = bool(last["pressure_change"] < opt.periodic_tol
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
    V, dV, P, q_o, m_o, q_g, m_g = model.flows(ts, y, model.geometry(ts, len(ts), journals),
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
