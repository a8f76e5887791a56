"""The linearized circuit of a simulation file's pump and load, and the simulations beside
the ripple-source model: shared by :mod:`gearopt.services.ripple` (the model and its
validation) and :mod:`gearopt.services.impedance` (the Section 7.3.3 study).

The circuit is the simulator's own (:mod:`gearmodel.network.builder`), linearized at the
operating point: the pump's outlet volume ``C_o`` (port volume, fixed and mean variable outlet
volume) discharges through the outlet port (Eq 274 at the mean kinematic flow, ``R_p``) into
the constant delivery pressure (VT) or into the delivery line ``C_l`` and its restriction
``R_r = 2 dp / Q`` (RT).
"""

from __future__ import annotations

import numpy as np

from gearmodel.fluid.parameters import get_fluid
from gearmodel.fluid.static import bulk_modulus, density
from gearmodel.network.settings import PortSettings
from gearmodel.ripple import (
    Chain,
    capacitance,
    filtered,
    orifice_resistance,
    resample_periodic,
)
from gearopt.services.simulate import execute, run_errors, variant

__all__ = ["brief_metrics", "circuit_elements", "kinematic_prep", "kinematic_solution",
           "load_chain", "pressurization_chain", "simulated_outlet_flow"]


def _fluid_state(prep):
    f = get_fluid(prep.fluid)
    op = prep.operating_point
    rho_hi, rho_lo = float(density(f, op.outlet_pressure)), float(density(f, op.inlet_pressure))
    return f, rho_hi, rho_lo, float(bulk_modulus(f, op.outlet_pressure))


def circuit_elements(prep, table):
    """The linearized load and the single-DC elements of ``prep`` (SI), as a dict."""

    op = prep.operating_point
    _, rho, rho_lo, K = _fluid_state(prep)
    pr = (prep.ports or PortSettings()).resolved(table)
    q = table.displacement * op.speed_rpm / 60.0
    cq = prep.options.cq_max
    v_out = pr["outlet_volume"] + table.fixed_out + float(np.mean(table.var_out))
    el = {"mean_flow": q, "density": rho, "density_low": rho_lo, "bulk_modulus": K, "cq": cq,
          "C_o": float(capacitance(v_out, K)),
          "R_p": float(orifice_resistance(rho, q, pr["outlet_area"], cq))}
    if prep.circuit == "RT":
        el["C_l"] = float(capacitance(pr["line_volume"], K))
        el["R_r"] = 2.0 * op.delta_p / q           # Eq 274 of the orifice sized for q at dp
    # the space: its sealed volume, compressed from p_low to p_high (secant capacitance, so
    # that C1 dp is the mass the pressurization carries at the fluid model's densities)
    v_ts = max(float(np.max(v)) for k, v in table.volumes.items() if k.startswith("V"))
    dp = op.delta_p
    el["V_ts"] = v_ts
    el["C1"] = v_ts * (rho - rho_lo) / (rho * dp) if dp > 0.0 else float(capacitance(v_ts, K))
    return el


def load_chain(el):
    """The load seen by the kinematic source: a :class:`gearmodel.ripple.Chain` whose node 0
    is the outlet volume and whose connection 0 is the outlet port."""

    if "C_l" in el:
        return Chain((el["C_o"], el["C_l"]), (el["R_p"], el["R_r"]))
    return Chain((el["C_o"],), (el["R_p"],))


def pressurization_chain(el, r1):
    """The single-DC circuit (Figure 194) with the load behind the outlet volume: node 0 the
    space, node 1 the outlet volume, connection 1 the outlet port."""

    if "C_l" in el:
        return Chain((el["C1"], el["C_o"], el["C_l"]), (r1, el["R_p"], el["R_r"]))
    return Chain((el["C1"], el["C_o"]), (r1, el["R_p"]))


def simulated_outlet_flow(prep, table, n):
    """Outlet flow [m^3/s] of a run of ``prep`` resampled on ``n`` uniform angles, and its
    metrics; never raises for a failed run (``None`` and the reason)."""

    try:
        res, seconds = execute(prep, table)
    except run_errors() as exc:
        return None, {"failed": str(exc).splitlines()[0]}
    m = dict(res.metrics)
    m["simulation_seconds"] = seconds
    return resample_periodic(res.phi, res.outlet_flow, n), m


def kinematic_prep(prep):
    """The kinematic circuit of ``prep`` (Figure 185, middle): the same pump at ``dp = 0`` in
    the VT circuit (an RT restriction cannot be sized at ``dp = 0``)."""
    return variant(prep.spec.model_dump(), prep.where, None, circuit="VT",
                   operating_point={"delta_p_bar": 0.0})


def kinematic_solution(q0, prep, p0, table):
    """S1 of the simulator: the ``dp = 0`` VT outlet flow ``q0`` of :func:`kinematic_prep`,
    for an RT circuit passed through the RT load over the VT one (``H_RT / H_VT`` per
    harmonic)."""

    if q0 is None or prep.circuit == "VT":
        return q0
    vt, rt = load_chain(circuit_elements(p0, table)), load_chain(circuit_elements(prep, table))
    k = np.arange(1, len(q0) // 2 + 1) * prep.operating_point.omega
    return filtered(q0, rt.transfer(k, 0, 0) / vt.transfer(k, 0, 0))


def brief_metrics(m):
    """The few metrics of a simulation the ripple summaries keep beside the model."""
    keys = ("failed", "volumetric_efficiency", "flow_ripple_p2p_lpm", "flow_ripple_rms_lpm",
            "max_chamber_pressure_bar", "revolutions", "simulation_seconds")
    return {k: m[k] for k in keys if k in m}
