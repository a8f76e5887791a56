"""The right-hand side of the lumped model (Eq 176 in mass-conserving form): the network's
connections evaluated for every node and Jacobian column at once, the initial pressures, the
output sampling and the per-state absolute tolerances."""


from __future__ import annotations

import numpy as np

from gearmodel.fluid.cavitation import (
    cavitation_rates,
    equilibrium_fractions,
    mixture_bulk_modulus_dynamic,
    mixture_density_dynamic,
)
from gearmodel.hydraulics.gap import conductance_flow
from gearmodel.hydraulics.orifice import choked_orifice_flow, orifice_flow
from gearmodel.numerics import wrap_angle
from gearmodel.units import BAR

#: largest bulk modulus [Pa] (at the outlet pressure) of a fluid integrated in the mass form.
#: The excess-mass tolerance is ``rho V dp_tol / K``: for a fluid 700 times stiffer than oil
#: (``K = 1e12``, the kinematic limit of the tests) the integrator must follow ``rho_ref V(t)``
#: to 1e-10 and stalled (5e-9 s in 20000 steps), while the pressure form's mass error
#: ``rho V dp_err / K`` is itself negligible there. 1e10 is five times any mineral oil.
MASS_FORM_MAX_K = 1e10


#: smallest ratio of a chamber's least to its mean volume integrated in the mass form. The
#: excess-mass tolerance follows the mean volume, so a chamber that empties to the network's
#: dead volume (a CCHGP part whose sealing surface has left the face: 2.3e-4 of its mean for
#: Ref 3) makes the dead volume's pressure ``K dz / (rho V)`` noise and the integrator stalled
#: (1.3e-7 of a quarter revolution in 5000 steps). Involute spaces keep at least 6.5 % (Ref 2
#: spur; helical 11 %, Gear 1 7.4 %, Gear 2 11 %).
MASS_FORM_MIN_VOLUME = 1e-2


def _volume_ratio(net):
    """Least over the chambers of (least volume / mean volume) on the grid."""
    V = net.volume[:, 3:net.n_states]
    if V.size == 0:
        return 1.0
    return float(np.min(V.min(axis=0) / np.maximum(V.mean(axis=0), 1e-300)))


class EvaluationBudgetExceeded(RuntimeError):
    """The ODE took more right-hand-side evaluations than its budget (raised through
    ``solve_ivp`` at the simulated time ``args[0]`` [s])."""


class _Model:
    """Right-hand side of the network (vectorized over columns of states); ``fluid`` is a
    :class:`gearmodel.fluid.table.TabulatedFluid`."""

    def __init__(self, net, fluid, op, options, boundary, raw=None, mechanics=None, films=None):
        self.net, self.fluid, self.op, self.opt = net, fluid, op, options
        #: the moving-gear sub-model (:class:`gearmodel.mechanics.micromotion.MicroMotion`)
        #: or None (gears at their nominal centres)
        self.mech = mechanics
        #: the lateral films (:class:`gearmodel.lubrication.films.LateralFilms`) or None (the
        #: network's fixed LL/DL gaps)
        self.films = films
        self.boundary = np.asarray(boundary, dtype=float)
        S = net.n_states
        self.S = S
        self.dynamic = options.cavitation == "dynamic"
        self.raw = raw
        # the excess node masses are the states (mass form, see :meth:`pressures`) unless the
        # dynamic cavitation model needs the pressures
        mass = options.states == "mass" and not self.dynamic
        stiff = float(fluid.bulk_modulus(op.outlet_pressure)) >= MASS_FORM_MAX_K
        empties = _volume_ratio(net) < MASS_FORM_MIN_VOLUME
        self.mass_form = mass and not stiff and not empties
        # chambers that empty (CCHGP parts) cannot take the excess masses; their log
        # densities keep the mass error of a node ``rho V d(ln rho)`` independent of the bulk
        # modulus, where the pressure form's ``rho V dp / K`` grew 1e5-fold in released gas
        self.density_form = mass and not stiff and empties
        # reference densities of the excess-mass states (mass form): the port volumes at
        # their port pressures, the chambers at the inlet pressure
        self.rho_ref = np.full(S, float(fluid.density(op.inlet_pressure)))
        self.rho_ref[1:3] = float(fluid.density(op.outlet_pressure))
        # Jacobian steps of the excess masses: 1e-7 of a node's mean mass moves its
        # pressure by 1e-7 K, 140 Pa in the liquid and below 1 Pa where gas is released
        self.mass_step = 1e-7 * self.rho_ref * np.mean(net.volume, axis=0)[:S]
        if self.dynamic:
            fv, fg = equilibrium_fractions(raw, self.boundary)
            self.boundary_fractions = (np.asarray(fv, dtype=float), np.asarray(fg, dtype=float))
        self.n_fractions = 2 * S if self.dynamic else 0
        # the journal positions follow the pressures and fractions (8 states with micro-motion)
        self.j0 = S + self.n_fractions
        self.n_journal = 8 if mechanics is not None else 0
        # then the gears' axial positions (2 states with floating gears, lateral.axial dynamic)
        self.a0 = self.j0 + self.n_journal
        self.n_axial = films.n_axial if films is not None else 0
        # RT circuit while the restriction is sized: the delivery line is held at its
        # target pressure (a boundary for the pump, see gearmodel.simulation.solver)
        self.hold_line = False
        #: the callable the integrator takes: this model, or its compiled right-hand side
        #: (:func:`gearmodel.simulation.solver.compiled_rhs`)
        self.rhs = self
        self.Bo = np.zeros((S + 2, len(net.o_up)))
        self.Bo[net.o_up, np.arange(len(net.o_up))] -= 1.0
        self.Bo[net.o_dn, np.arange(len(net.o_dn))] += 1.0
        self.Bg = np.zeros((S + 2, len(net.g_up)))
        self.Bg[net.g_up, np.arange(len(net.g_up))] -= 1.0
        self.Bg[net.g_dn, np.arange(len(net.g_dn))] += 1.0
        self.Bo, self.Bg = self.Bo[:S], self.Bg[:S]
        self.area_scale = np.ones(len(net.o_up))
        self._sound = None
        # DC <-> port orifices (HV/HG to the outlet volume, LV/LG to the inlet volume; flow
        # positive from the DC) for the deficit budget of :func:`deficit_budget`
        up = np.asarray(net.o_up)
        dc_up = (up >= 3) & (up < S)          # a DC (not a port volume, not a boundary node)
        self.to_out = (dc_up & (np.asarray(net.o_dn) == 1)).astype(float)
        self.to_in = (dc_up & (np.asarray(net.o_dn) == 0)).astype(float)

    def geometry(self, t, cols, journals=None):
        """The network's angle tables at times ``t`` (scalar or (cols,)); with moving gears
        whose tables span several centre distances, at the centre distance of the journal
        states ``journals`` (8, cols) (:meth:`gearmodel.mechanics.micromotion.MicroMotion.geometry`)."""
        phi = self.op.omega * np.broadcast_to(np.atleast_1d(t), (cols,))
        if journals is None or self.mech is None or self.mech.blend is None:
            return self.net.at(phi)
        J = np.broadcast_to(np.asarray(journals, dtype=float).reshape(8, -1), (8, cols))
        return self.mech.blend.at(phi, self.mech.mid_distance(J))[0]

    def pressures(self, t, y, geometry=None):
        """Node pressures [Pa] (S, m) of states ``y`` (S or more rows) at times ``t``.

        Pressure form: the states themselves. Mass form: the states are the excess masses
        ``z = m - rho_ref V(t)`` of the nodes and ``p = p(z / V + rho_ref)``. Their equation
        ``dz/dt = sum(mdot) - rho_ref dV/dt`` conserves the mass in the pump up to the
        integration error of the known ``rho_ref V(t)`` (the flows cancel exactly between
        nodes: the integrator keeps linear invariants), and ``z`` is as smooth as the
        pressure. With the masses ``m`` themselves as states the error estimate carried the
        cubic-spline volume's derivatives and a revolution took twice the steps (Ref 2 spur
        VT, 440 steps: 1871 against 911 per quarter revolution; ``z``: 1029-1448).
        """
        y = np.asarray(y, dtype=float)
        y = y if y.ndim == 2 else y[:, None]
        if self.density_form:
            return self.fluid.pressure(self.rho_ref[:, None] * np.exp(y[: self.S]))
        if not self.mass_form:
            return y[: self.S]
        geo = self.geometry(t, y.shape[1]) if geometry is None else geometry
        return self.fluid.pressure(y[: self.S] / geo[0].T + self.rho_ref[:, None])

    def states_from_pressures(self, t, p, journals=None):
        """Initial states of node pressures ``p`` (S,) at time ``t`` (journal positions
        ``journals`` (8,) with moving gears)."""
        p = np.asarray(p, dtype=float)
        if self.density_form:
            return np.log(np.asarray(self.fluid.density(p)) / self.rho_ref)
        if not self.mass_form:
            return p
        return ((np.asarray(self.fluid.density(p)) - self.rho_ref)
                * self.geometry(t, 1, journals)[0][0])

    def flows(self, t, y, geometry=None, motion=None):
        """Connection volume flows (at the mean density) and their mass flows, shape (C, m),
        for node pressures ``y`` (S, m); ``motion`` is the moving-gear state
        (:meth:`gearmodel.mechanics.micromotion.MicroMotion.state`) whose tip gaps replace
        the radial-leakage conductances of the nominal centres."""
        y = np.asarray(y, dtype=float)
        cols = y.shape[1]
        geo = self.geometry(t, cols) if geometry is None else geometry
        V, dV, A, Dh, G, Cou, R, Rport, X = geo
        if motion is not None and self.mech.rl_orifices is not None:
            A, Dh = A.copy(), Dh.copy()
            ro = self.mech.rl_orifices
            scale, Dh[:, ro] = self.mech.orifice_gaps(motion)
            A[:, ro] = A[:, ro] * scale
        elif motion is not None:
            G, Cou = G.copy(), Cou.copy()
            rl = self.mech.rl.ravel()
            G[:, rl], Cou[:, rl], x_rl = self.mech.conductances(motion, G[:, rl], Cou[:, rl])
            if x_rl is not None:
                X = np.zeros(G.shape) if X is None else X.copy()
                X[:, rl] = x_rl
        P = np.vstack([y, np.repeat(self.boundary[:, None], cols, axis=1)])
        f, o = self.fluid, self.opt
        n = self.net
        # one table lookup for the node states and one for the connection mean pressures
        rho_n, K_n, _ = f.state(P)
        pu, pd = P[n.o_up], P[n.o_dn]
        gu, gd = P[n.g_up], P[n.g_dn]
        rho_c, _, nu_c = f.state(0.5 * (np.vstack([pu, gu]) + np.vstack([pd, gd])))
        no = len(n.o_up)
        rho_m, nu = rho_c[:no], nu_c[:no]
        area = A.T * self.area_scale[:, None]
        if o.choking:
            c = np.sqrt(K_n / rho_n) if self._sound is None else np.vstack(
                [self._sound, np.sqrt(K_n[self.S:] / rho_n[self.S:])])
            q_o = choked_orifice_flow(pu, pd, area, rho_m, Dh.T, nu, c[n.o_up], c[n.o_dn],
                                      cq_max=o.cq_max, lambda_crit=o.lambda_crit)
        else:
            q_o = orifice_flow(pu, pd, area, rho_m, Dh.T, nu, cq_max=o.cq_max,
                               lambda_crit=o.lambda_crit)
        rho_g = rho_c[no:]
        q_g = conductance_flow(gu, gd, G.T, Cou.T * self.op.omega, rho_g * nu_c[no:],
                               None if X is None else X.T, rho_g)
        self._node_state = (rho_n, K_n)
        self._relabel = (R, Rport)
        return V, dV, P, q_o, rho_m * q_o, q_g, rho_g * q_g

    def jacobian(self, t, y):
        """Forward-difference Jacobian in one vectorized call.

        The step is ``1e-6 max(|p|, 1 bar)`` for every pressure (1e-7 of the mean node mass for
        the excess masses of the mass form). scipy's adaptive
        ``num_jac`` grows its step without bound for columns that are exactly zero (a chamber
        sealed by the casing with the leakage off has no connection) until it overflows, so
        the solver gets this fixed-step estimate instead.
        """
        y = np.asarray(y, dtype=float)
        f0 = self(t, y)
        h = 1e-6 * np.maximum(np.abs(y), BAR)
        h[: self.S] = self.state_steps(y)
        h[self.S:self.S + self.n_fractions] = 1e-7          # vapour / gas mass fractions
        h[self.S + self.n_fractions:] = 1.0  # the mass integrals do not feed back
        if self.mech is not None:            # journal positions: 1e-5 of the clearance
            h[self.j0:self.j0 + self.n_journal] = 1e-5 * self.mech.C
        if self.n_axial:                     # axial positions: 1e-5 of the mean gap
            h[self.a0:self.a0 + self.n_axial] = 1e-5 * self.films.s.gap
        f1 = self(t, y[:, None] + np.diag(h))
        return (f1 - f0[:, None]) / h[None, :]

    def state_steps(self, y):
        """Forward-difference steps of the node states (S,) at states ``y``: ``1e-6 max(|p|,
        1 bar)`` for pressures, 1e-7 of the mean node mass for the excess masses of the mass
        form, 1e-8 for the log densities of the density form (14 Pa in the liquid)."""
        if self.mass_form:
            return np.array(self.mass_step, dtype=float)
        if self.density_form:
            return np.full(self.S, 1e-8)
        return 1e-6 * np.maximum(np.abs(np.asarray(y, dtype=float)[: self.S]), BAR)

    #: extra states after the pressures: the mass [kg] since the start of the revolution
    #: through the inlet port, the outlet port and the journal drains (exact cycle means),
    #: then the directional DC-port masses of the deficit budget: backflow from the outlet
    #: volume into the DCs, carry-over from the DCs to the inlet volume, suction from the
    #: inlet volume into the DCs, and the Rule 2 relabel mass the DCs take from the inlet /
    #: the outlet volume (:data:`MASS_NAMES`)
    N_MASS = 8
    MASS_NAMES = ("inlet", "outlet", "drain", "backflow", "carry_over", "suction",
                  "relabel_in", "relabel_out")

    def _dynamic_state(self, p, fv, fg):
        """Eq 184 density and bulk modulus of the nodes, and d rho / d f_v, d rho / d f_g."""
        raw = self.raw
        rho = mixture_density_dynamic(raw, p, fv, fg)
        K = mixture_bulk_modulus_dynamic(raw, p, fv, fg)
        eps = 1e-7
        drv = (mixture_density_dynamic(raw, p, fv + eps, fg) - rho) / eps
        drg = (mixture_density_dynamic(raw, p, fv, fg + eps) - rho) / eps
        return rho, K, drv, drg

    #: right-hand-side evaluations left in this revolution (:attr:`SimulationOptions.max_evaluations`;
    #: the solver resets it every revolution)
    evaluations_left = np.inf

    def __call__(self, t, y):
        self.evaluations_left -= 1
        if self.evaluations_left < 0:
            raise EvaluationBudgetExceeded(t)
        y2 = y if y.ndim == 2 else y[:, None]
        S = self.S
        cols = y2.shape[1]
        mech, motion = self.mech, None
        if mech is not None:
            J = y2[self.j0:self.j0 + self.n_journal]
            phi = self.op.omega * np.broadcast_to(np.atleast_1d(t), (cols,))
            motion = mech.state(phi, J)
            if mech.blend is not None:
                geo, dvda = mech.geometry(phi, motion)
            else:
                geo = self.net.at(phi)
        else:
            geo = self.geometry(t, cols)
        p = self.pressures(t, y2, geo)
        if self.dynamic:
            fv, fg = y2[S:2 * S], y2[2 * S:3 * S]
            rho_d, K_d, drv, drg = self._dynamic_state(p, fv, fg)
            self._sound = np.sqrt(K_d / rho_d)
        if mech is not None:
            journal_rates = mech.rates(motion, p)
            if mech.blend is not None:
                # the chambers also change with the centre distance: dV/da da/dt
                geo = mech.volume_rate(geo, dvda, motion, journal_rates)
        V, dV, P, _, m_o, _, m_g = self.flows(t, p, geo, motion)
        self._sound = None
        mdot = self.Bo @ m_o + self.Bg @ m_g
        films, w = self.films, None
        if films is not None:
            # the lateral films' mass flows (Eq 215's map of this film step), with the axial
            # velocities of Eq 248 for floating gears
            if self.n_axial:
                w = films.axial_velocity(t, p, y2[self.a0:self.a0 + self.n_axial])
            q_film, q_film_drain = films.flows(p, w)
            mdot = mdot + q_film
        rho, K = (x[: self.S] for x in self._node_state)
        if self.dynamic:
            rho, K = rho_d, K_d
        # Rule 2 switches: the volume a DC gains (R > 0) or gives up comes from / goes to the
        # variable volume of its port with the donor's density (no flow, a relabelling)
        R, Rport = self._relabel
        rel_in = rel_out = np.zeros(p.shape[1])
        if np.any(R):
            Rt, Pt = R.T, Rport.T                              # (S, m)
            cols = np.arange(Rt.shape[1])[None, :]
            rho_port = rho[Pt, cols]
            m_rel = self.op.omega * Rt * np.where(Rt > 0.0, rho_port, rho)
            mdot = mdot + m_rel
            rel_in = np.sum(np.where(Pt == 0, m_rel, 0.0), axis=0)
            rel_out = np.sum(np.where(Pt == 1, m_rel, 0.0), axis=0)
            mdot[0] -= rel_in
            mdot[1] -= rel_out
            # a CCHGP space moving whole to its partner DC (Network.flip): the donor is a DC
            dc = (Pt >= 3) & (Rt != 0.0)
            if np.any(dc):
                np.subtract.at(mdot, (Pt[dc], np.broadcast_to(cols, Pt.shape)[dc]), m_rel[dc])
        n = self.net
        if self.dynamic:
            # species balance d(M f)/dt = sum(upwind f mdot) + M r (Eqs 181-183), M = rho V
            cols = p.shape[1]
            bv, bg = (np.repeat(b[:, None], cols, axis=1) for b in self.boundary_fractions)
            FV, FG = np.vstack([fv, bv]), np.vstack([fg, bg])
            flux = []
            for F in (FV, FG):
                up_o = np.where(m_o > 0.0, F[n.o_up], F[n.o_dn])
                up_g = np.where(m_g > 0.0, F[n.g_up], F[n.g_dn]) if len(n.g_up) else 0.0
                flux.append(self.Bo @ (m_o * up_o) + (self.Bg @ (m_g * up_g) if len(n.g_up)
                                                      else 0.0))
            M = rho * V.T
            rv, rg = cavitation_rates(self.raw, p, fv, fg)
            dfv = (flux[0] - fv * mdot) / M + rv
            dfg = (flux[1] - fg * mdot) / M + rg
            dp = K / rho * ((mdot - rho * self.op.omega * dV.T) / V.T - drv * dfv - drg * dfg)
        elif self.mass_form:
            dp = mdot - self.rho_ref[:, None] * self.op.omega * dV.T     # dz/dt
        elif self.density_form:
            dp = (mdot / rho - self.op.omega * dV.T) / V.T               # d ln(rho) / dt
        else:
            dp = K / V.T * (mdot / rho - self.op.omega * dV.T)
        drain = m_g[n.drains].sum(axis=0) if len(n.drains) else np.zeros(dp.shape[1])
        if films is not None:
            drain = drain + q_film_drain
        back = self.to_out @ np.maximum(-m_o, 0.0)
        carry = self.to_in @ np.maximum(m_o, 0.0)
        suction = self.to_in @ np.maximum(-m_o, 0.0)
        if self.hold_line:
            dp[2] = 0.0
        parts = [dp] + ([dfv, dfg] if self.dynamic else []) + (
            [journal_rates] if motion is not None else []) + (
            [w] if w is not None else []) + [
            m_o[n.inlet_port][None], m_o[n.outlet_port][None], drain[None], back[None],
            carry[None], suction[None], rel_in[None], rel_out[None]]
        out = np.vstack(parts)
        return out if y.ndim == 2 else out[:, 0]


def _initial_pressures(table, net, op):
    """Inlet pressure on the inlet side, outlet pressure on the outlet side and a linear rise
    along the casing-sealed arc (from the inlet opening to the outlet opening)."""
    S = net.n_states
    p = np.full(S, op.inlet_pressure)
    p[1] = p[2] = op.outlet_pressure
    z = table.teeth
    psi = 2.0 * np.pi * np.arange(z) / z
    oa = table.opening_angle
    theta1 = -psi
    theta2 = -(psi + table.inputs.get("gear2_phase_rad", 0.0))
    for name, sl in net.dc_slices.items():
        th = (theta1 if name in ("V1", "V3") else theta2)
        th = wrap_angle(th)
        s = np.mod(-oa - th, 2.0 * np.pi) / (2.0 * np.pi - 2.0 * oa)
        frac = np.where(th > 0.0, 1.0, np.where(th >= -oa, 0.0, np.clip(s, 0.0, 1.0)))
        p[sl] = op.inlet_pressure + frac * op.delta_p
    return p


def output_samples(n_steps, spacing_deg=0.1):
    """Default output samples per revolution: the smallest multiple of the geometry grid
    ``n_steps`` with samples at most ``spacing_deg`` apart.

    The summary metrics (peak-to-peak and RMS ripple, chamber pressure extremes) are taken
    on these samples of the continuous solution, so they do not change with the sampling
    when the geometry grid is refined: a pressurisation pulse narrower than a grid step
    (Ref 2 spur 2000 rpm / 200 bar: sampled on the grid, its flow ripple read 7.56 L/min at
    440 steps and 11.88 at 880) is sampled alike at ``N`` and ``2N`` steps.
    """
    n = int(n_steps)
    return n * int(np.ceil(360.0 / spacing_deg / n))


def port_pressure_drop(net, table, op, options, props):
    """Pressure drop [Pa] of the kinematic flow through the smaller port orifice (Eq 177).

    ``rho/2 (Q / (c_q A))^2`` with ``Q`` the mean kinematic flow, ``A`` the port area and
    ``c_q = cq_max``: the pressure difference that carries the delivery out of the pump at a
    vanishing pressure rise. At 0 bar every port and groove flow is driven by pressure
    differences of this order (Ref 2 spur, 1000 rpm: about 1 kPa).
    """
    q = table.displacement * op.speed_rpm / 60.0
    a = min(float(np.min(net.o_area[:, net.outlet_port])),
            float(np.min(net.o_area[:, net.inlet_port])))
    rho = float(props.density(op.inlet_pressure))
    return 0.5 * rho * (q / (options.cq_max * a)) ** 2


def _tolerances(net, table, op, options, props, n_fractions, form="pressure", journal=None,
                axial=None):
    """Absolute tolerances of the states: pressures [Pa] or node masses [kg], mass fractions,
    port masses [kg].

    The pressure tolerance is ``options.atol`` but at most 1 % of the port pressure drop of
    :func:`port_pressure_drop`: with a scalar 200 Pa the outlet-volume pressure that drives
    a 1 kPa port flow at 0 bar carried a 20 % error, and the outlet flow was noise (single
    samples of 0.39 against 22.55 L/min, Ref 2 spur 1000 rpm). The integrated port masses
    get ``1e-7`` of the kinematic mass per revolution (a pressure tolerance in kg left them
    uncontrolled), the mass fractions 1e-9.

    In the mass form the tolerance of a node's excess mass is the mass that moves the node's
    pressure by the pressure form's tolerance ``p_tol + rtol p_ref`` in the liquid:
    ``rho V_mean / K (p_tol + rtol p_ref)`` at ``p_ref``, the port's own pressure for the
    port volumes and the geometric mean of the port pressures for the chambers (which swing
    between them). Where gas is released ``K`` is smaller and the same mass tolerance is a
    tighter pressure tolerance. The relative tolerance of the integrator is then negligible
    (:func:`integrator_rtol`): a relative tolerance on ``rho V`` would be one on the
    density, ``rtol K`` in pressure (140 bar at ``rtol = 1e-4``).

    In the density form (log densities ``ln(rho / rho_ref)``, chambers that empty) the
    tolerance is the same pressure tolerance over ``K`` in the liquid: ``(p_tol + rtol
    p_ref) / K``, a relative mass tolerance that holds also where gas is released.
    """
    S = net.n_states
    p_tol = min(float(options.atol), 0.01 * port_pressure_drop(net, table, op, options, props))
    m_rev = table.displacement * float(props.density(op.inlet_pressure))
    # journal positions [m]: 2e-4 of the clearance (10 nm at 50 um)
    jt = np.full(8, 2e-4 * journal) if journal else np.zeros(0)
    # axial positions [m] (floating gears): 1e-4 of the mean lateral gap (2 nm at 20 um)
    at = np.full(2, 1e-4 * axial) if axial else np.zeros(0)
    tail = np.concatenate([np.full(n_fractions, 1e-9), jt, at, np.full(_Model.N_MASS, 1e-7 * m_rev)])
    if form == "pressure":
        return np.concatenate([np.full(S, p_tol), tail])
    p_ref = np.full(S, np.sqrt(op.inlet_pressure * op.outlet_pressure))
    p_ref[0], p_ref[1:3] = op.inlet_pressure, op.outlet_pressure
    p_liquid = np.maximum(p_ref, 10.0 * max(float(getattr(props.fluid, "gas_saturation_pressure",
                                                          1e5)), 1e5))
    rho, K = props.density_and_bulk_modulus(p_liquid)
    if form == "density":
        return np.concatenate([(p_tol + options.rtol * p_ref) / K, tail])
    v_mean = np.mean(net.volume, axis=0)[:S]
    return np.concatenate([rho * v_mean / K * (p_tol + options.rtol * p_ref), tail])


def integrator_rtol(model, options):
    """Relative tolerance handed to the integrator.

    ``options.rtol`` in the pressure form. In the mass form the tolerances are absolute
    (:func:`_tolerances`) and the relative one only sets the Newton tolerance of scipy's
    BDF, ``max(10 eps / rtol, min(0.03, rtol^0.5))``: it gets ``10 eps / min(0.03,
    options.rtol^0.5)`` (2.2e-13 at ``rtol = 1e-4``), the Newton tolerance of the pressure
    form. At ``1e-12`` the Newton tolerance was 4.5 times tighter and a revolution took 2.1
    times the right-hand-side calls (Ref 2 spur VT, 440 steps).
    """
    if not (model.mass_form or model.density_form):
        return options.rtol
    return 10.0 * np.finfo(float).eps / min(0.03, float(options.rtol) ** 0.5)


def _node_masses(model, t, y, journals=None):
    """Mass ``rho(p) V`` [kg] of every state node at time ``t`` from the states ``y`` (S,)
    (and the journal positions (8,) with moving gears): the states themselves in the mass
    form (static fluid model)."""
    y = np.asarray(y, dtype=float)
    V = model.geometry(t, 1, journals)[0][0]
    if model.mass_form:
        return y + model.rho_ref * V
    if model.density_form:
        return model.rho_ref * np.exp(y) * V
    return np.asarray(model.fluid.density(y)) * V
