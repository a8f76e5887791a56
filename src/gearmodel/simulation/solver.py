"""Lumped-parameter pressure and flow simulation of gear pumps (Sections 5.1-5.6, Chapter 7).

Model, parameters and solver are kept apart: the geometry comes from a
:class:`gearmodel.chambers.table.GeometryTable`, the network of nodes and connections from
:func:`gearmodel.network.builder.build_network`, the fluid from :mod:`gearmodel.fluid`, and this
module integrates the pressure build-up equations to a periodic steady state.

Governing equation (Eq 176), written for mass conservation: every connection carries the mass
flow ``rho_bar Q`` (``Q`` from Eq 177 or Eq 180 with the density at the mean pressure), and a
node of volume ``V`` and pressure ``p`` obeys ``d(rho V)/dt = sum(mdot)``, i.e.

    dp/dt = K(p) / V [ sum(mdot) / rho(p) - dV/dt ],

which is Eq 176 with each inflow ``Q_i = mdot_i / rho(p)`` expressed at the node's density. With
the static fluid model (``K = rho dp/drho``) the mass in the pump is exactly conserved, so over
a periodic cycle the mean inlet mass flow equals the mean outlet plus drained mass flows.

Solver: a stiff BDF (or LSODA/Radau) integrator of :func:`scipy.integrate.solve_ivp` on a
right-hand side vectorized over the connections and over the columns of the finite-difference
Jacobian, revolution by revolution until the chamber pressures and the outlet flow repeat
(cycle-to-cycle change below ``periodic_tol``).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

from gearmodel import fluid as fl
from gearmodel import hydraulics as con
from gearmodel.errors import InputError, SolverError
from gearmodel.fluid.table import TabulatedFluid
from gearmodel.network.builder import LeakageSettings, PortSettings, build_network
from gearmodel.numerics import wrap_angle
from gearmodel.units import BAR

__all__ = ["OperatingPoint", "SimulationOptions", "SimulationResult", "deficit_budget",
           "port_pressure_drop", "simulate"]


#: largest mass stored in the pump over a revolution, relative to the inlet mass, of a
#: periodic state
MASS_TOL = 1e-3


@dataclass(frozen=True)
class OperatingPoint:
    """Shaft speed and port pressures.

    Attributes
    ----------
    speed_rpm : float
        Shaft speed of gear 1 [rpm], > 0.
    outlet_pressure : float
        Absolute delivery pressure [Pa]: the source pressure of the VT circuit, the target
        mean delivery-line pressure of the RT circuit.
    inlet_pressure : float
        Absolute inlet (tank) pressure [Pa].
    """

    speed_rpm: float
    outlet_pressure: float
    inlet_pressure: float = 1.0 * BAR

    def __post_init__(self):
        for name, lo in (("speed_rpm", 0.0), ("outlet_pressure", 0.0), ("inlet_pressure", 0.0)):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > lo):
                unit = "rpm" if name == "speed_rpm" else "Pa (absolute)"
                raise InputError(f"operating_point.{name} = {v}: allowed > {lo:g} {unit}")

    @classmethod
    def from_delta_p(cls, speed_rpm, delta_p_bar, inlet_bar=1.0):
        """Operating point from the pressure rise [bar] over an inlet pressure [bar abs]."""
        if not np.isfinite(delta_p_bar) or delta_p_bar < 0.0:
            raise InputError(f"operating_point.delta_p_bar = {delta_p_bar}: allowed >= 0 bar")
        return cls(float(speed_rpm), (inlet_bar + delta_p_bar) * BAR, inlet_bar * BAR)

    @property
    def omega(self):
        """Shaft speed [rad/s]."""
        return self.speed_rpm * 2.0 * np.pi / 60.0

    @property
    def delta_p(self):
        return self.outlet_pressure - self.inlet_pressure


@dataclass(frozen=True)
class SimulationOptions:
    """Solver and sub-model options.

    Attributes
    ----------
    cq_max, lambda_crit : float
        Discharge-coefficient law of Eq 178 (0.7 and 1000 in [1]).
    choking : bool
        Sonic limit of the orifices (Eqs 187-190).
    method : str
        ``solve_ivp`` method ("BDF", "LSODA", "Radau").
    rtol : float
        Relative tolerance; ``atol`` [Pa] the absolute one on the pressures, lowered to 1 % of
        the port pressure drop of the kinematic flow where that is smaller (see
        :func:`port_pressure_drop`: at a low pressure rise every port and groove flow is
        driven by that drop, about 1 kPa for Ref 2 at 1000 rpm, and a 200 Pa tolerance left
        the outlet flow as noise). The port-mass integrals get their own tolerance. BDF on
        the pressures does not conserve ``rho(p) V`` exactly; the error per step is
        ``V rho dp_err / K``, largest where the Table 11 fluid releases gas (``K`` = 3.7 MPa
        at 1 bar against 1.37 GPa at 2 bar): Ref 2 spur 2000 rpm / 200 bar, 440 steps, mass
        balance -1.03e-3 at rtol 1e-4 and -1.22e-3 at 5e-5 with 2e-5 of it stored (the
        pressure tolerance, not ``rtol``, limits it).
    max_revolutions, min_revolutions : int
        Bounds on the revolutions run to periodic steady state.
    periodic_tol : float
        Largest cycle-to-cycle change that counts as periodic: of the RMS over the revolution
        of every node's pressure change relative to its swing over the cycle (at least the
        pressure rise plus 1 bar; chambers only while they hold fluid), and of the mean outlet
        flow (relative).
    samples_per_revolution : int, optional
        Output samples per revolution; default :func:`output_samples` (a multiple of the
        geometry grid with samples at most 0.1 deg apart).
    cavitation : {"static", "dynamic"}
        ``static``: pressure-dependent fluid properties with gas release and vapour in
        equilibrium (Section 5.3, Eq 188). ``dynamic``: the vapour and free-gas mass fractions
        of every node are states that relax by Eqs 181-183 (constants of Eq 186) and are
        carried between nodes with the flow (upwind); density and bulk modulus by Eq 184.
    restriction_iterations : int
        RT circuit: revolutions over which the restriction area may be re-sized to bring the
        mean delivery-line pressure to the target (then held fixed); the run is not periodic
        while it is still being re-sized.
    """

    cq_max: float = 0.7
    lambda_crit: float = 1000.0
    choking: bool = True
    method: str = "BDF"
    rtol: float = 1e-4
    atol: float = 200.0
    max_revolutions: int = 40
    min_revolutions: int = 3
    periodic_tol: float = 2e-3
    samples_per_revolution: int | None = None
    restriction_iterations: int = 20
    cavitation: str = "static"

    def __post_init__(self):
        if self.cavitation not in ("static", "dynamic"):
            raise InputError(f"options.cavitation = {self.cavitation!r}: allowed 'static' or "
                             "'dynamic'")
        if self.method not in ("BDF", "LSODA", "Radau"):
            raise InputError(f"options.method = {self.method!r}: allowed BDF, LSODA, Radau")
        if not 0.0 < self.cq_max <= 1.0:
            raise InputError(f"options.cq_max = {self.cq_max}: allowed (0, 1]")
        if not self.lambda_crit > 0.0:
            raise InputError(f"options.lambda_crit = {self.lambda_crit}: allowed > 0")
        if not 1 <= self.min_revolutions <= self.max_revolutions:
            raise InputError("options.min_revolutions/max_revolutions: allowed "
                             "1 <= min_revolutions <= max_revolutions")
        if not 0.0 < self.periodic_tol < 1.0:
            raise InputError(f"options.periodic_tol = {self.periodic_tol}: allowed (0, 1)")


@dataclass
class SimulationResult:
    """Time series over the last (periodic) revolution and the summary metrics.

    Attributes
    ----------
    phi : ndarray (m,)
        Shaft angle of gear 1 [rad] at the samples; ``t`` the time [s] from its start.
    pressures : dict of ndarray
        [Pa]: ``V1``.. (m, N) chamber pressures per cluster, ``inlet``, ``outlet`` (pump port
        volumes) and ``line`` (RT delivery line) (m,).
    outlet_flow, inlet_flow : ndarray (m,)
        Flow through the outlet / inlet port [m^3/s] at the density of the pump's
        outlet / inlet volume.
    kinematic_flow : ndarray (m,)
        Kinematic outlet flow of the geometry model at the same angles [m^3/s].
    leakages : dict of ndarray (m,)
        Summed flow of each leakage family [m^3/s] (RL, LL: from leading to trailing spaces;
        DL: to the drain).
    mass_flows : dict of ndarray (m,)
        ``inlet``, ``outlet``, ``drain`` mass flows [kg/s].
    gas_fraction : ndarray (m, S)
        Free gas and vapour volume fraction of every state node.
    metrics : dict
        Summary (see :func:`summary_metrics`).
    history : list of dict
        Per revolution: pressure change, mean outlet flow, restriction area.
    mass_per_revolution : dict
        ``inlet``, ``outlet``, ``drain`` mass [kg] through the ports and the journal drains
        over the last revolution, integrated with the pressures (exact cycle means).
    """

    phi: np.ndarray
    t: np.ndarray
    pressures: dict
    outlet_flow: np.ndarray
    inlet_flow: np.ndarray
    kinematic_flow: np.ndarray
    leakages: dict
    mass_flows: dict
    gas_fraction: np.ndarray
    metrics: dict
    history: list = field(default_factory=list)
    mass_per_revolution: dict = field(default_factory=dict)
    port_density: dict = field(default_factory=dict)

    def to_frame(self):
        """The time series as a flat :class:`pandas.DataFrame` (SI units)."""
        import pandas as pd

        cols = {"phi_rad": self.phi, "t_s": self.t, "outlet_flow_m3s": self.outlet_flow,
                "inlet_flow_m3s": self.inlet_flow, "kinematic_flow_m3s": self.kinematic_flow}
        for k, v in self.pressures.items():
            if v.ndim == 1:
                cols[f"p_{k}_pa"] = v
            else:
                for j in range(v.shape[1]):
                    cols[f"p_{k}_{j}_pa"] = v[:, j]
        for k, v in self.leakages.items():
            cols[f"leak_{k}_m3s"] = v
        for k, v in self.mass_flows.items():
            cols[f"mdot_{k}_kgs"] = v
        return pd.DataFrame(cols)


class _Model:
    """Right-hand side of the network (vectorized over columns of states); ``fluid`` is a
    :class:`gearmodel.fluid.table.TabulatedFluid`."""

    def __init__(self, net, fluid, op, options, boundary, raw=None):
        self.net, self.fluid, self.op, self.opt = net, fluid, op, options
        self.boundary = np.asarray(boundary, dtype=float)
        S = net.n_states
        self.S = S
        self.dynamic = options.cavitation == "dynamic"
        self.raw = raw
        if self.dynamic:
            fv, fg = fl.equilibrium_fractions(raw, self.boundary)
            self.boundary_fractions = (np.asarray(fv, dtype=float), np.asarray(fg, dtype=float))
        self.n_fractions = 2 * S if self.dynamic else 0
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

    def flows(self, t, y):
        """Connection volume flows (at the mean density) and their mass flows, shape (C, m)."""
        y = np.asarray(y, dtype=float)
        cols = y.shape[1]
        phi = self.op.omega * np.broadcast_to(np.atleast_1d(t), (cols,))
        V, dV, A, Dh, G, Cou, R, Rport = self.net.at(phi)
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
            q_o = con.choked_orifice_flow(pu, pd, area, rho_m, Dh.T, nu, c[n.o_up], c[n.o_dn],
                                          cq_max=o.cq_max, lambda_crit=o.lambda_crit)
        else:
            q_o = con.orifice_flow(pu, pd, area, rho_m, Dh.T, nu, cq_max=o.cq_max,
                                   lambda_crit=o.lambda_crit)
        rho_g = rho_c[no:]
        q_g = G.T * (gu - gd) / (rho_g * nu_c[no:]) + Cou.T * self.op.omega
        self._node_state = (rho_n, K_n)
        self._relabel = (R, Rport)
        return V, dV, P, q_o, rho_m * q_o, q_g, rho_g * q_g

    def jacobian(self, t, y):
        """Forward-difference Jacobian in one vectorized call.

        The step is ``1e-6 max(|p|, 1 bar)`` for every pressure. scipy's adaptive
        ``num_jac`` grows its step without bound for columns that are exactly zero (a chamber
        sealed by the casing with the leakage off has no connection) until it overflows, so
        the solver gets this fixed-step estimate instead.
        """
        y = np.asarray(y, dtype=float)
        f0 = self(t, y)
        h = 1e-6 * np.maximum(np.abs(y), BAR)
        h[self.S:self.S + self.n_fractions] = 1e-7          # vapour / gas mass fractions
        h[self.S + self.n_fractions:] = 1.0  # the mass integrals do not feed back
        f1 = self(t, y[:, None] + np.diag(h))
        return (f1 - f0[:, None]) / h[None, :]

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
        rho = fl.mixture_density_dynamic(raw, p, fv, fg)
        K = fl.mixture_bulk_modulus_dynamic(raw, p, fv, fg)
        eps = 1e-7
        drv = (fl.mixture_density_dynamic(raw, p, fv + eps, fg) - rho) / eps
        drg = (fl.mixture_density_dynamic(raw, p, fv, fg + eps) - rho) / eps
        return rho, K, drv, drg

    def __call__(self, t, y):
        y2 = y if y.ndim == 2 else y[:, None]
        S = self.S
        p = y2[:S]
        if self.dynamic:
            fv, fg = y2[S:2 * S], y2[2 * S:3 * S]
            rho_d, K_d, drv, drg = self._dynamic_state(p, fv, fg)
            self._sound = np.sqrt(K_d / rho_d)
        V, dV, P, _, m_o, _, m_g = self.flows(t, p)
        self._sound = None
        mdot = self.Bo @ m_o + self.Bg @ m_g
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
            rv, rg = fl.cavitation_rates(self.raw, p, fv, fg)
            dfv = (flux[0] - fv * mdot) / M + rv
            dfg = (flux[1] - fg * mdot) / M + rg
            dp = K / rho * ((mdot - rho * self.op.omega * dV.T) / V.T - drv * dfv - drg * dfg)
        else:
            dp = K / V.T * (mdot / rho - self.op.omega * dV.T)
        drain = m_g[n.drains].sum(axis=0) if len(n.drains) else np.zeros(dp.shape[1])
        back = self.to_out @ np.maximum(-m_o, 0.0)
        carry = self.to_in @ np.maximum(m_o, 0.0)
        suction = self.to_in @ np.maximum(-m_o, 0.0)
        parts = [dp] + ([dfv, dfg] if self.dynamic else []) + [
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


def _tolerances(net, table, op, options, props, n_fractions):
    """Absolute tolerances of the states: pressures [Pa], mass fractions, port masses [kg].

    The pressure tolerance is ``options.atol`` but at most 1 % of the port pressure drop of
    :func:`port_pressure_drop`: with a scalar 200 Pa the outlet-volume pressure that drives
    a 1 kPa port flow at 0 bar carried a 20 % error, and the outlet flow was noise (single
    samples of 0.39 against 22.55 L/min, Ref 2 spur 1000 rpm). The integrated port masses
    get ``1e-7`` of the kinematic mass per revolution (a pressure tolerance in kg left them
    uncontrolled), the mass fractions 1e-9.
    """
    S = net.n_states
    p_tol = min(float(options.atol), 0.01 * port_pressure_drop(net, table, op, options, props))
    m_rev = table.displacement * float(props.density(op.inlet_pressure))
    return np.concatenate([np.full(S, p_tol), np.full(n_fractions, 1e-9),
                           np.full(_Model.N_MASS, 1e-7 * m_rev)])


def _fundamental(x):
    """Order (per revolution) of the largest harmonic of one revolution of samples."""
    spec = np.abs(np.fft.rfft(np.asarray(x) - np.mean(x)))
    if spec.size < 2 or not np.any(spec[1:]):
        return 0
    return int(np.argmax(spec[1:]) + 1)


def summary_metrics(res, table, op, seconds, revolutions, circuit):
    """Summary of a periodic revolution (the ``summary.json`` keys of ``gearopt simulate``)."""
    lpm = 60e3
    q = res.outlet_flow
    kin_mean = table.displacement * op.speed_rpm / 60.0
    dcs = np.concatenate([v.reshape(len(res.phi), -1) for k, v in res.pressures.items()
                          if k.startswith("V")], axis=1)
    p_out = res.pressures["line"] if circuit == "RT" else res.pressures["outlet"]
    if res.mass_per_revolution:
        mi, mo, md = (res.mass_per_revolution[k] for k in ("inlet", "outlet", "drain"))
    else:
        mi, mo, md = (float(np.mean(res.mass_flows[k])) for k in ("inlet", "outlet", "drain"))
    q_mean, q_in_mean = float(np.mean(q)), float(np.mean(res.inlet_flow))
    if res.mass_per_revolution:
        # exact cycle means: the integrated port masses at the mean port densities
        T = 60.0 / op.speed_rpm
        q_mean = mo / T / res.port_density["outlet"]
        q_in_mean = mi / T / res.port_density["inlet"]
    return {
        "circuit": circuit,
        "speed_rpm": op.speed_rpm,
        "delta_p_bar": op.delta_p / BAR,
        "volumetric_efficiency": float(q_mean / kin_mean),
        "mean_outlet_flow_lpm": float(q_mean * lpm),
        "mean_inlet_flow_lpm": float(q_in_mean * lpm),
        "kinematic_mean_flow_lpm": float(kin_mean * lpm),
        "flow_ripple_p2p_lpm": float(np.ptp(q) * lpm),
        "flow_ripple_rms_lpm": float(np.std(q) * lpm),
        "pressure_ripple_p2p_bar": float(np.ptp(p_out) / BAR),
        "mean_delivery_pressure_bar": float(np.mean(p_out) / BAR),
        "ripple_fundamental_per_rev": _fundamental(q),
        "pressure_ripple_fundamental_per_rev": _fundamental(p_out),
        "max_chamber_pressure_bar": float(dcs.max() / BAR),
        "min_chamber_pressure_bar": float(dcs.min() / BAR),
        "max_gas_volume_fraction": float(res.gas_fraction.max()),
        "mass_balance_error": float((mi - mo - md) / mi) if mi else 0.0,
        "drained_leakage_lpm": float(np.mean(res.leakages.get("DL", np.zeros(1))) * lpm),
        "revolutions": int(revolutions),
        "seconds_per_revolution": float(seconds / max(revolutions, 1)),
        "contact_mode": table.contact_mode,
        **({"deficit_budget": deficit_budget(
            res.mass_per_revolution, table.displacement, res.port_density["inlet"],
            res.port_density["outlet"])} if "suction" in res.mass_per_revolution else {}),
    }


def simulate(table, operating_point, fluid="iso-vg46-table11", circuit="VT", leakage=None,
             ports=None, grooves=None, options=None, vl_area=None, progress=None):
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

    Returns
    -------
    SimulationResult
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
    props = TabulatedFluid(f, p_max=max(2e9, 20.0 * op.outlet_pressure))
    net = build_network(table, circuit, leakage or LeakageSettings(), ports or PortSettings(),
                        grooves, vl_area)
    tank = op.inlet_pressure
    boundary = (op.inlet_pressure, op.outlet_pressure if circuit == "VT" else tank)
    model = _Model(net, props, op, opt, boundary, raw=f)
    T = 2.0 * np.pi / op.omega
    ns = opt.samples_per_revolution or output_samples(table.n_steps)
    ts = T * np.arange(ns + 1) / ns
    p_init = _initial_pressures(table, net, op)
    frac0 = (np.concatenate([np.asarray(x, dtype=float) for x in fl.equilibrium_fractions(f, p_init)])
             if model.dynamic else np.zeros(0))
    y0 = np.concatenate([p_init, frac0, np.zeros(_Model.N_MASS)])
    nk = net.n_states + model.n_fractions           # states carried over between revolutions
    if net.restriction is not None:
        # size the restriction for the kinematic flow at the target pressure drop (Eq 177)
        dp = op.outlet_pressure - tank
        rho = float(props.density(op.outlet_pressure))
        q = table.displacement * op.speed_rpm / 60.0
        model.area_scale[net.restriction] = q / (opt.cq_max * np.sqrt(2.0 * dp / rho)) / 1e-6
    atol = _tolerances(net, table, op, opt, props, model.n_fractions)
    history = []
    prev = None
    vmax = float(np.max(net.volume[:, 3:])) if net.n_states > 3 else 1.0
    t0 = time.perf_counter()
    rev = 0
    samples = None
    for rev in range(1, opt.max_revolutions + 1):
        start = (rev - 1) * T
        end = start + T
        sol = solve_ivp(model, (start, end), y0, method=opt.method,
                        t_eval=np.clip(start + ts, start, end),
                        rtol=opt.rtol, atol=atol, vectorized=True,
                        **({} if opt.method == "LSODA" else {"jac": model.jacobian}))
        if not sol.success:
            raise SolverError(f"simulate: the integrator failed in revolution {rev}: "
                               f"{sol.message}")
        S = net.n_states
        samples = sol.y[:S, :-1]
        fractions = sol.y[S:nk, :-1]
        masses = sol.y[nk:, -1] - y0[nk:]
        storage = _node_masses(model, net, props, end, sol.y[:S, -1]) - _node_masses(
            model, net, props, start, y0[:S])
        y0 = np.concatenate([sol.y[:nk, -1], np.zeros(_Model.N_MASS)])
        V_s, _, P, _, m_o, _, _ = model.flows(start + ts[:-1], samples)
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
        qm = float(np.mean(q_out))
        # (m_in - m_out - m_drain) / m_in: the mass stored in the pump over the revolution
        # (zero at a periodic state) plus the integration error of the mass conservation;
        # the periodicity test takes the stored mass itself (sum of rho V of the nodes)
        m_in = abs(masses[0]) if masses[0] else 1.0
        imbalance = abs(masses[0] - masses[1] - masses[2]) / m_in
        stored = abs(float(np.sum(storage))) / m_in if not model.dynamic else imbalance
        entry = {"revolution": rev, "pressure_change": change, "mean_outlet_flow": qm,
                 "mass_imbalance": float(imbalance), "mass_stored": float(stored)}
        if net.restriction is not None:
            entry["restriction_area"] = float(model.area_scale[net.restriction] * 1e-6)
        history.append(entry)
        if progress is not None:
            progress(entry)
        dq = (abs(qm - history[-2]["mean_outlet_flow"]) / max(abs(qm), 1e-30)
              if len(history) > 1 else np.inf)
        resized = False
        if net.restriction is not None and rev <= opt.restriction_iterations:
            # the line relaxes within a fraction of a revolution after a change of the
            # restriction: size it from the mean of the last half revolution, where
            # p_line - p_tank ~ (Q / A)^2 at the delivered flow Q. Re-sized while the line
            # pressure is off by more than periodic_tol of the pressure drop (0.2 periodic_tol
            # re-sized Ref 2 helical RT in every one of its 20 restriction iterations)
            p_line = float(np.mean(P[2, P.shape[1] // 2:]))
            ratio = (p_line - tank) / (op.outlet_pressure - tank)
            if abs(ratio - 1.0) > opt.periodic_tol:
                model.area_scale[net.restriction] *= np.sqrt(max(ratio, 1e-3))
                resized = True
        if (rev >= opt.min_revolutions and change < opt.periodic_tol and dq < opt.periodic_tol
                and stored < MASS_TOL and not resized):
            break
        prev = samples
    seconds = time.perf_counter() - t0
    res = _result(model, net, table, op, props, circuit, T, ts[:-1], samples, fractions)
    res.mass_per_revolution = dict(zip(_Model.MASS_NAMES, masses.tolist()))
    res.mass_per_revolution["storage_inlet"] = float(storage[0])
    res.mass_per_revolution["storage_total"] = float(np.sum(storage))
    res.port_density = {"inlet": float(np.mean(props.density(res.pressures["inlet"]))),
                        "outlet": float(np.mean(props.density(res.pressures["outlet"])))}
    res.history = history
    res.metrics = summary_metrics(res, table, op, seconds, rev, circuit)
    last = history[-1]
    res.metrics["periodic"] = bool(last["pressure_change"] < opt.periodic_tol
                                   and last["mass_stored"] < MASS_TOL)
    return res


def _node_masses(model, net, props, t, p):
    """Mass ``rho(p) V`` [kg] of every state node at time ``t`` (static fluid model)."""
    V = net.at(np.atleast_1d(model.op.omega * t))[0][0]
    return np.asarray(props.density(np.asarray(p, dtype=float))) * V


def deficit_budget(mass, kinematic_volume, rho_in, rho_out):
    """Per-revolution budget of the delivered-flow deficit by mechanism.

    With the masses of one revolution (``SimulationResult.mass_per_revolution``) the outlet
    mass is exactly ``m_out = L_f - L_b + R_in - m_drain - dM`` (``L_f`` suction from the
    inlet volume into the DCs, ``L_b`` carry-over from the DCs back to it, ``R_in`` the Rule 2
    relabel mass from the inlet volume, ``dM`` the mass stored in the pump over the
    revolution minus that of the inlet volume), so the deficit against the kinematic volume
    ``V_k`` at the outlet density splits as

    ``V_k - m_out / rho_out = V_k (1 - rho_in / rho_out)``   (compression; Eq 270 to first
    order, ``n V dp / K``)
    ``+ (rho_in V_k - L_f - R_in) / rho_out``   (filling loss: the expanding spaces take less
    than ``V_k`` of inlet-density fluid, by gas release / vapour and by the leakage that
    refills them)
    ``+ L_b / rho_out``   (carry-over: trapped high-pressure fluid expanding into the suction)
    ``+ m_drain / rho_out``   (drained leakage)
    ``+ dM / rho_out``   (not periodic: mass stored over the revolution).

    Parameters
    ----------
    mass : dict
        [kg] per revolution: ``outlet``, ``drain``, ``carry_over``, ``suction``,
        ``relabel_in``, ``storage_total``, ``storage_inlet``; ``backflow`` is reported too.
    kinematic_volume : float
        Kinematic (geometric) displacement per revolution [m^3].
    rho_in, rho_out : float
        Mean inlet / outlet port densities [kg/m^3].

    Returns
    -------
    dict
        Fractions of the kinematic volume: ``compression``, ``filling``, ``carry_over``,
        ``leakage``, ``unsteady``, their ``sum``, the simulated ``deficit``
        (``1 - eta_v``) and the measured ``backflow`` from the outlet into the DCs (the
        pulse that pressurises the arriving spaces; the compression plus the pressurisation
        of the dead volume carried over).
    """
    vk = float(kinematic_volume)
    d = 1.0 / (rho_out * vk)
    storage = mass.get("storage_total", 0.0) - mass.get("storage_inlet", 0.0)
    out = {
        "compression": 1.0 - rho_in / rho_out,
        "filling": (rho_in * vk - mass["suction"] - mass["relabel_in"]) * d,
        "carry_over": mass["carry_over"] * d,
        "leakage": mass["drain"] * d,
        "unsteady": storage * d,
    }
    out["sum"] = float(sum(out.values()))
    out["deficit"] = 1.0 - mass["outlet"] * d
    out["backflow"] = mass["backflow"] * d
    return {k: float(v) for k, v in out.items()}


def _result(model, net, table, op, f, circuit, T, ts, y, fractions=None):
    V, dV, P, q_o, m_o, q_g, m_g = model.flows(ts, y)
    phi = np.mod(op.omega * ts, 2.0 * np.pi)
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
        gas_fraction=gas, metrics={})
