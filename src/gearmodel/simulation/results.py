"""Results of a simulation run: the time series of the last (periodic) revolution, the summary
metrics of ``summary.json`` and the per-revolution budget of the delivered-flow deficit."""


from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from gearmodel.kinematics.ripple import ripple
from gearmodel.ripple.pressurization import eq270_volume
from gearmodel.ripple.spectrum import periodic_part
from gearmodel.units import BAR, LPM_PER_M3S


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
    final_state : ndarray (S,)
        Node pressures [Pa] at the end of the last revolution (``phi = 0`` of the next):
        the ``initial_state`` of a warm-started run of the same table and circuit; with
        micro-motion the 8 journal positions [m] follow.
    motion : dict, optional
        With micro-motion, per sample (:func:`gearmodel.simulation.motion.motion_samples`).
    casing : CasingProfile, optional
        After a wear run, the worn casing.
    lateral : dict, optional
        With the Reynolds films, their per-step outputs of the last revolution
        (:func:`gearmodel.simulation.lateral.lateral_samples`).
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
    final_state: np.ndarray | None = None
    motion: dict | None = None
    casing: object | None = None
    lateral: dict | None = None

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


def summary_metrics(res, table, op, seconds, revolutions, circuit):
    """Summary of a periodic revolution (the ``summary.json`` keys of ``gearopt simulate``).

    Notes
    -----
    ``pressure_ripple_p2p_bar`` is the peak-to-peak of the pump's periodic part of the
    delivery pressure (the RT line, the outlet volume in VT): the part that repeats every
    tooth pitch, ``2 pi / N`` (:func:`gearmodel.ripple.spectrum.periodic_part`, i.e. the
    harmonics at multiples of ``N`` once the linear change over the revolution is removed).
    The pump is the only periodic source of the circuit and its geometry repeats every pitch
    (in both contact modes); what does not repeat from pitch to pitch is not pump ripple but
    the circuit settling: the RT line charging through its restriction (its one slow mode,
    1.6 revolutions for Ref 2 at 2000 rpm), a revolution that is not yet periodic. Those are
    reported apart: ``pressure_drift_bar`` (the linear change over the revolution, removed) and
    ``pressure_ripple_residual_rms_bar`` (the rest that is neither); the peak-to-peak of the
    raw samples is ``pressure_ripple_raw_p2p_bar``. On a periodic revolution the two
    peak-to-peaks agree (Ref 2 RT 2000 rpm / 200 bar, shipped files: within 0.4 %, drifts of
    0.5-1.6 mbar against 0.41-0.46 bar); at 726 steps the spur's last revolution drifts by
    9 mbar and the raw value reads 2 % high.
    """
    lpm = LPM_PER_M3S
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
    flow_rp, pressure_rp = ripple(q), ripple(p_out)
    pump_p = periodic_part(p_out, table.teeth)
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
        "pressure_ripple_p2p_bar": pump_p.peak_to_peak / BAR,
        "pressure_ripple_raw_p2p_bar": float(np.ptp(p_out) / BAR),
        "pressure_drift_bar": pump_p.drift / BAR,
        "pressure_ripple_residual_rms_bar": pump_p.residual_rms / BAR,
        "mean_delivery_pressure_bar": float(np.mean(p_out) / BAR),
        # the old keys hold the largest harmonic; the fundamental is the period (2N, N)
        "ripple_fundamental_per_rev": flow_rp.dominant,
        "ripple_fundamental_order": flow_rp.fundamental,
        "ripple_dominant_order": flow_rp.dominant,
        "pressure_ripple_fundamental_per_rev": pressure_rp.dominant,
        "pressure_ripple_fundamental_order": pressure_rp.fundamental,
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


def deficit_budget(mass, kinematic_volume, rho_in, rho_out):
    """Per-revolution budget of the delivered-flow deficit by mechanism.

    With the masses of one revolution (``SimulationResult.mass_per_revolution``) the outlet
    mass is exactly ``m_out = L_f - L_b + R_in - m_drain - dM`` (``L_f`` suction from the
    inlet volume into the DCs, ``L_b`` carry-over from the DCs back to it, ``R_in`` the Rule 2
    relabel mass from the inlet volume, ``dM`` the mass stored in the pump over the
    revolution minus that of the inlet volume), so the deficit against the kinematic volume
    ``V_k`` at the outlet density splits as

    ``V_k - m_out / rho_out = V_k (1 - rho_in / rho_out)``   (compression; Eq 270,
    :func:`gearmodel.ripple.pressurization.eq270_volume` of the displacement ``V_k``, as the
    ``eq270_mean_lpm`` of ``gearopt ripple``; ``n V dp / K`` to first order)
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
        "compression": eq270_volume(vk, rho_in, rho_out) / vk,
        "filling": (rho_in * vk - mass["suction"] - mass["relabel_in"]) * d,
        "carry_over": mass["carry_over"] * d,
        "leakage": mass["drain"] * d,
        "unsteady": storage * d,
    }
    out["sum"] = float(sum(out.values()))
    out["deficit"] = 1.0 - mass["outlet"] * d
    out["backflow"] = mass["backflow"] * d
    return {k: float(v) for k, v in out.items()}
