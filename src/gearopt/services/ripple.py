"""The ripple-source workflow shared by ``gearopt ripple`` and :func:`gearopt.api.ripple_design`
(Chapter 7): the linearized circuit of a simulation file's pump and load, the kinematic source
S1 through the load, the closed-form pressurization source S2, their superposition, and on
request the full simulations beside them (``validate``) and the numerical impedance study of
Section 7.3.3 (``impedance``).

The circuit is the simulator's own (:mod:`gearmodel.network.builder`), linearized at the
operating point: the pump's outlet volume ``C_o`` (port volume, fixed and mean variable outlet
volume) discharges through the outlet port (Eq 274 at the mean kinematic flow, ``R_p``) into
the constant delivery pressure (VT) or into the delivery line ``C_l`` and its restriction
``R_r = 2 dp / Q`` (RT). The delivered flow is the outlet-port flow, as in
``gearopt simulate``'s ``outlet_flow``.
"""

from __future__ import annotations

import math
import time

import numpy as np

from gearmodel.chambers.placement import ChamberGeometry
from gearmodel.data.validation import json_ready
from gearmodel.fluid.parameters import get_fluid
from gearmodel.fluid.static import dynamic_viscosity
from gearmodel.network.builder import build_network
from gearmodel.profiles.involute import addendum_radius
from gearmodel.ripple import (
    align_to,
    cosine_series,
    delivered_flow,
    effective_resistance,
    eq270_volume,
    filtered,
    fit_pressurization,
    groove_kinematic_flow,
    orifice_pressurization,
    phase_delay,
    pitch_periodic,
    pump_pressurization_flow,
    resample_periodic,
    single_dc_pressures,
    superposition_error,
    time_constants,
)
from gearmodel.ripple.prepressure import sealed_arc_pressures
from gearmodel.units import BAR
from gearmodel.units import LPM_PER_M3S as LPM
from gearopt.errors import InputError
from gearopt.reports.ripple import build_ripple_report
from gearopt.services.impedance import impedance_study
from gearopt.services.ripple_circuit import (
    brief_metrics,
    circuit_elements,
    kinematic_prep,
    kinematic_solution,
    load_chain,
    pressurization_chain,
    simulated_outlet_flow,
)
from gearopt.services.simulate import build_table, groove_openings
from gearopt.storage.atomic import atomic_path, write_text
from gearopt.storage.execution import check_n_jobs, processes

#: harmonics of the pitch frequency reported (orders N, 2N, ... per revolution)
HARMONICS = 12



# ----------------------------------------------------------------------------------------
# the linearized circuit
# ----------------------------------------------------------------------------------------
# ----------------------------------------------------------------------------------------
# sources
# ----------------------------------------------------------------------------------------
def _high_openings(prep, table):
    """The groove openings of the network (``{}`` without grooves) and, per gear, the opening
    [m^2] (n, N) of every space towards high pressure: its radial passage HV, the delivery
    groove HG and the backflow groove HS to its leading neighbour."""
    g = groove_openings(prep, table) or {}
    out = [g]
    for gear in (1, 2):
        a = np.array(table.openings[f"HV{gear}"], dtype=float)
        for key in (f"HG{gear}", f"HS{gear}"):
            if key in g:
                a = a + g[key]
        out.append(a)
    return out


def _onset(phi, area):
    """Onset [rad] of the pressurization of space 0 and its opening [m^2] over one revolution
    from the onset sample on: the opening that ends its longest closed stretch (the trip over
    the sealed casing arc); the onset is interpolated between grid points (the opening grows
    from zero)."""
    a = np.asarray(area, dtype=float)[:, 0]
    n = len(a)
    on = a > 0.0
    if not on.any() or on.all():
        raise ValueError("a tooth space never seals or never opens to the delivery")
    starts = np.flatnonzero(on & ~np.roll(on, 1))
    closed = []
    for s in starts:
        k = 1
        while not on[(s - k) % n]:
            k += 1
        closed.append(k)
    i = int(starts[int(np.argmax(closed))])
    h = phi[1] - phi[0]
    a1, a2 = a[i], a[(i + 1) % n]
    back = min(a1 / (a2 - a1), 1.0) if a2 > a1 else 0.0
    return float(np.mod(phi[i] - back * h, 2.0 * math.pi)), np.roll(a, -i), i, back


def _lead_series(lead, back, h, c1, dp, density, cq):
    """The opening from the onset on a uniform time grid fine enough for its pressurization:
    zero at the onset, ``lead[0]`` a fraction ``back`` of a step ``h`` [s] later, then the
    table's samples; the step resolves the orifice charge time of the first opening."""
    t = np.concatenate([[0.0], back * h + h * np.arange(len(lead))])
    a = np.concatenate([[0.0], lead])
    # the area-time sqrt(dp) / k that completes the charge (Eq 273, see
    # gearmodel.ripple.pressurization.effective_resistance), reached on the table's samples
    need = math.sqrt(max(dp, 1.0)) * 2.0 * c1 / (cq * math.sqrt(2.0 / density))
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (a[1:] + a[:-1]) * np.diff(t))])
    k = int(np.searchsorted(cum, need))
    done = float(t[min(k, len(t) - 1)]) if k < len(t) else float(t[-1])
    step = min(h / 16.0, max(done / 400.0, 1e-12))
    end = min(t[-1], 1.5 * done + 2.0 * h)
    grid = np.arange(0.0, end + step, step)
    return step, np.interp(grid, t, a)


def kinematic_source(prep, table, n):
    """S1 source [m^3/s] on ``n`` uniform angles of one revolution, and what it is."""
    omega = prep.operating_point.omega
    ref = resample_periodic(table.phi, table.kinematic_flow * omega, n)
    layout = prep.layout
    pl = (layout.parameters.get("placement") if layout is not None else None)
    if pl is None:
        return ref, "chamber model (Section 4.1, connected porting)"
    p = prep.pair

    ra = float(addendum_radius(p.teeth, p.profile_shift, p.addendum))
    # a helical space is switched whole by the lateral plates at its mid-section's phase:
    # its kinematic flow is the transverse one (the chamber model agrees: Ref 2 helical
    # 1.6697 L/min p2p at 2000 rpm, as spur); the axial average of Eq 72 would assume every
    # transverse slice switched at its own phase
    _, q = groove_kinematic_flow(pl, ra, p.teeth, p.alpha_d, p.alpha_c, p.module, p.width,
                                 omega, 0.0, n=n)
    if len(q) != n:
        q = resample_periodic((np.arange(len(q)) + 0.5) * 2.0 * np.pi / len(q), q, n)
    _, q = align_to(ref, q)
    return q, (f"Eq 128 with Eq {'147' if pl.contact == 'dual' else '137'} (eta1 = "
               f"{pl.eta1:g}, eta2 = {pl.eta2:g})")


def pressurization(prep, table, el, r1=None, shift=0.0, pre=None):
    """The single-DC pressurization of ``prep``'s spaces: onsets and phase delay, the orifice
    pulse through the opening, and the linear closed form (Eqs 282-285) with ``R1`` from the
    opening (or the given one, shifted by ``shift`` [s]); ``pre`` reuses the pre-pressures of
    an earlier call (:func:`prepressures`)."""
    op = prep.operating_point
    omega = op.omega
    h = (table.phi[1] - table.phi[0]) / omega
    grooves, a1, a2 = _high_openings(prep, table)
    on1, lead1, i1, back1 = _onset(table.phi, a1)
    on2, lead2, i2, back2 = _onset(table.phi, a2)
    pitch = 2.0 * math.pi / table.teeth
    out = {"onsets_rad": (on1, on2), "phase_delay_rad": float(np.mod(on2 - on1, pitch))}
    if not op.delta_p > 0.0:
        return out
    if pre is None:
        pre = prepressures(prep, table, el, (i1, i2), grooves or None)
    left = [max(op.delta_p - v, 0.0) for v in pre]     # what the pulse still has to lift
    out["prepressure_pa"] = pre
    out["pulse_rise_pa"] = left
    tiny = 1e-3 * op.delta_p                           # a space already at the delivery
    pulses = []
    for lead, back, dp in zip((lead1, lead2), (back1, back2), left, strict=True):
        if dp > tiny:
            step, area = _lead_series(lead, back, h, el["C1"], dp, el["density"], el["cq"])
            pulses.append(orifice_pressurization(area, step, el["C1"], dp, el["density"],
                                                 el["cq"], refine=1))
        else:
            pulses.append((np.array([0.0, h]), np.zeros(2)))
    out["pulses"] = pulses
    rise = left[0] if left[0] > tiny else op.delta_p
    step, area = _lead_series(lead1, back1, h, el["C1"], rise, el["density"], el["cq"])
    r1_open, delay = effective_resistance(area, step, el["C1"], rise, el["density"], el["cq"],
                                          refine=4)
    if r1 is None:
        r1 = r1_open
    else:
        delay = 0.0                               # a fitted R1 comes with its own shift
    chain = pressurization_chain(el, r1)
    init = np.zeros(chain.size)
    init[0] = -left[0]
    rates, amps = chain.modes(init, 1)
    out.update(r1_opening=r1_open, delay_opening_s=delay, r1=r1, rates=rates, amplitudes=amps,
               onset_times=(on1 / omega + shift + delay, on2 / omega + shift + delay))
    return out


def prepressures(prep, table, el, onset_samples, grooves=None):
    """Pressure rise [Pa] above the suction of a space of each gear when its pressurization
    starts: 0 with leakage off (sealed spaces, Section 7.3.1), else from the leakage network
    of the sealed casing arc (:func:`gearmodel.ripple.prepressure.sealed_arc_pressures`)."""
    if not prep.leakage.enabled:
        return [0.0, 0.0]

    op = prep.operating_point
    net = build_network(table, prep.circuit, prep.leakage, prep.ports,
                        grooves if grooves is not None else groove_openings(prep, table))
    mu = float(dynamic_viscosity(get_fluid(prep.fluid),
                                 0.5 * (op.inlet_pressure + op.outlet_pressure)))
    P = sealed_arc_pressures(net, op.inlet_pressure, op.outlet_pressure, op.omega, mu,
                             el["bulk_modulus"], el["density"], el["cq"], revolutions=2)
    n = table.n_steps
    out = []
    for name, i in zip(("V1", "V2"), onset_samples, strict=True):
        node = net.dc_slices[name].start           # space 0 of the gear
        out.append(float(P[(i - 1) % n, node] - op.inlet_pressure))
    return out


def s2_flow(t, teeth, omega, pz, form, transfer):
    """S2 [m^3/s] at ``t``: ``orifice`` (the pulses of both gears, one every pitch, through
    the load) or ``linear`` (the closed form of Eqs 282-288)."""
    if "rates" not in pz:
        return np.zeros_like(t)
    if form == "linear":
        return pump_pressurization_flow(t, pz["rates"], pz["amplitudes"], teeth, omega,
                                        pz["onset_times"])
    period = 2.0 * math.pi / (teeth * omega)
    raw = sum(pitch_periodic(t, pt, q, period, on / omega)
              for (pt, q), on in zip(pz["pulses"], pz["onsets_rad"], strict=True))
    k = np.arange(1, len(t) // 2 + 1) * omega
    return filtered(raw, transfer(k))


# ----------------------------------------------------------------------------------------
# the estimate
# ----------------------------------------------------------------------------------------
def quick_steps(teeth, family):
    """Angular steps of the table of a closed-form estimate: at least 264, a multiple of 2N."""
    per = 2 * int(teeth) * (2 if family == "cchgp" else 1)
    return per * max(math.ceil(264 / per), 6)


S2_FORMS = ("orifice", "linear")


def _harmonics(series, keys, orders):
    out = {}
    for key in keys:
        _, amp, ph = cosine_series(series[key])
        name = key.removesuffix("_m3s")
        out[f"{name}_amp_lpm"] = amp[orders - 1] * LPM
        out[f"{name}_phase_deg"] = np.degrees(ph[orders - 1])
    return out


def estimate(prep, table=None, s2_form="orifice"):
    """The ripple-source model of ``prep``: ``(summary, series, harmonics, table)``.

    ``series`` holds one revolution on uniform angles (SI), ``harmonics`` one row per
    harmonic of the pitch frequency (orders ``N, 2N, ...`` per revolution). Without a table
    the chamber model runs at :func:`quick_steps`. ``s2_form`` picks the S2 of the total:
    ``orifice`` (each space pressurized through its opening by Eq 273, the load linear) or
    ``linear`` (Eqs 282-285 with the effective ``R1`` of the opening).
    """
    if s2_form not in S2_FORMS:
        raise InputError(f"ripple: s2 = {s2_form!r}: allowed {', '.join(S2_FORMS)}")
    t0 = time.perf_counter()
    if table is None:
        import dataclasses

        prep = dataclasses.replace(prep, steps=quick_steps(prep.teeth, prep.family))
        # one process: starting a pool costs about what the few hundred steps do
        table = build_table(prep, n_jobs=1)
    op = prep.operating_point
    omega, z = op.omega, table.teeth
    n = z * 384
    el = circuit_elements(prep, table)
    load = load_chain(el)
    src, src_what = kinematic_source(prep, table, n)
    transfer = (lambda w: load.transfer(w, 0, 0))
    s1 = delivered_flow(src, omega, transfer=transfer)
    pz = pressurization(prep, table, el)
    t = np.arange(n) * (2.0 * math.pi / n) / omega
    s2 = {form: s2_flow(t, z, omega, pz, form, transfer) for form in S2_FORMS}
    series = {"t_s": t, "phi_rad": omega * t, "s1_source_m3s": src, "s1_m3s": s1,
              "s2_m3s": s2[s2_form], "s2_linear_m3s": s2["linear"],
              "s2_orifice_m3s": s2["orifice"], "total_m3s": s1 + s2[s2_form]}
    orders = z * np.arange(1, HARMONICS + 1)
    zk = 1.0 / transfer(orders * omega)
    harm = {"order_per_rev": orders, "frequency_hz": orders * op.speed_rpm / 60.0,
            "load_impedance_mag": np.abs(zk),
            "load_impedance_phase_deg": np.degrees(np.angle(zk)),
            **_harmonics(series, ("s1_source_m3s", "s1_m3s", "s2_m3s", "total_m3s"), orders)}
    total = series["total_m3s"]
    summary = {
        "design": prep.design_name, "circuit": prep.circuit,
        "speed_rpm": op.speed_rpm, "delta_p_bar": op.delta_p / BAR, "teeth": int(z),
        "grooves": str(prep.grooves), "s1_source": src_what, "s2_form": s2_form,
        "circuit_elements": {
            "pump_capacitance_m3_per_pa": el["C_o"], "port_resistance_pa_s_m3": el["R_p"],
            **({"line_capacitance_m3_per_pa": el["C_l"],
                "restriction_resistance_pa_s_m3": el["R_r"]} if "C_l" in el else {}),
            "space_volume_cm3": el["V_ts"] * 1e6, "space_capacitance_m3_per_pa": el["C1"],
            "bulk_modulus_bar": el["bulk_modulus"] / BAR, "density_kg_m3": el["density"]},
        "phase_delay_deg": math.degrees(pz["phase_delay_rad"]),
        "pressurization_onsets_deg": [math.degrees(v) for v in pz["onsets_rad"]],
        "prepressure_bar": [v / BAR for v in pz.get("prepressure_pa", (0.0, 0.0))],
        "prepressure_model": ("leakage network of the sealed arc (RL, LL, DL, HS)"
                              if prep.leakage.enabled else "sealed spaces (leakage off)"),
    }
    if prep.family == "involute":
        g = ChamberGeometry.from_pair(prep.pair, table.center_distance / table.module,
                                      table.casing_radius / table.module, table.opening_angle)
        summary["phase_delay_geometry_deg"] = math.degrees(phase_delay(g))
    if "rates" in pz:
        t1, t2 = _tau_pair(el, pz["r1"])
        # the flow lent by the delivery over one pressurization, over C1 times the rise the
        # pulse lifts (1 exactly)
        lent = float(np.sum(pz["amplitudes"] / pz["rates"]))
        rise = pz["pulse_rise_pa"][0]
        summary.update(
            r1_source="opening: the linear R1 and onset delay with the mean time and spread "
                      "of the orifice pressurization through the space's opening",
            r1_pa_s_m3=pz["r1"], r1_delay_s=pz["delay_opening_s"], tau1_s=t1, tau2_s=t2,
            time_constants_s=sorted((-1.0 / r for r in pz["rates"]), reverse=True),
            pressurization_volume_ratio=(lent / (el["C1"] * rise) if rise > 0.0 else 1.0),
            pulse_share=[v / op.delta_p for v in pz["pulse_rise_pa"]])
    summary["harmonics"] = {k: np.asarray(v).tolist() for k, v in harm.items()}
    summary["figure195"] = figure195_curves(el, pz.get("r1"))
    summary.update({
        "s1_p2p_lpm": float(np.ptp(s1) * LPM), "s1_rms_lpm": float(np.std(s1) * LPM),
        "s1_source_p2p_lpm": float(np.ptp(src) * LPM),
        "s2_p2p_lpm": float(np.ptp(series["s2_m3s"]) * LPM),
        "s2_rms_lpm": float(np.std(series["s2_m3s"]) * LPM),
        "s2_mean_lpm": float(np.mean(series["s2_m3s"]) * LPM),
        # Eq 270 with the displacement, the simulator's deficit-budget definition (its
        # ``compression``); negative: lent by the delivery
        "eq270_mean_lpm": -eq270_volume(table.displacement, el["density_low"], el["density"])
        * op.speed_rpm / 60.0 * LPM,
        # what pressurizing every tooth space of both gears once per revolution from p_low
        # would take, 2 N V_ts (1 - rho_low / rho_high) n: the bound of S2's mean
        "space_pressurization_mean_lpm": float(-2 * z * el["C1"] * op.delta_p
                                               * op.speed_rpm / 60.0 * LPM),
        "total_p2p_lpm": float(np.ptp(total) * LPM), "total_rms_lpm": float(np.std(total) * LPM),
        "model_seconds": time.perf_counter() - t0,
    })
    return summary, series, harm, table


def figure195_curves(el, r1, c_ratio=0.1, r_ratios=(1.0, 5.0, 15.0, 50.0)):
    """Normalized single-DC solutions (Eqs 282-283): ``p2* = Q2 R2 / dp`` against
    ``t* = t / (R1 C1)`` for ``C = 0.1`` and several ``R`` (Figure 195a), and ``p1*``, ``p2*``
    of this pump's space with its effective ``R1``."""
    t = np.linspace(0.0, 8.0, 161)
    out = {"t": t.tolist(), "q2": {}}
    for r in r_ratios:
        _, p2 = single_dc_pressures(t, 1.0, 1.0, 1.0 / r, 1.0 / c_ratio)
        out["q2"][f"{r:g}"] = p2.tolist()
    if r1:
        p1, p2 = single_dc_pressures(t, 1.0, 1.0, el["R_p"] / r1, el["C_o"] / el["C1"])
        out["own"] = {"t": t.tolist(), "p1": p1.tolist(), "p2": p2.tolist(),
                      "c_ratio": el["C1"] / el["C_o"], "r_ratio": r1 / el["R_p"]}
    return out


def _tau_pair(el, r1):
    """``tau1, tau2`` [s] of Eq 285 for the space and the outlet volume (``C2 = C_o``,
    ``R2 = R_p``)."""
    t1, t2 = time_constants(el["C1"] / el["C_o"], r1 / el["R_p"])
    return float(t1) * r1 * el["C1"], float(t2) * r1 * el["C1"]


# ----------------------------------------------------------------------------------------
# simulations beside the model
# ----------------------------------------------------------------------------------------
def validate_against_simulation(prep, table, summary, series, harm, n_jobs=1):
    """Run the full simulation and its ``dp = 0`` kinematic solution on ``table`` (in parallel
    with ``n_jobs`` > 1); add the decomposition (S2 = full - S1), the fitted ``R1`` and the
    superposition errors."""
    from joblib import Parallel, delayed

    n = len(series["t_s"])
    op = prep.operating_point
    omega, z = op.omega, table.teeth
    el = circuit_elements(prep, table)
    load = load_chain(el)
    transfer = (lambda w: load.transfer(w, 0, 0))
    p0 = kinematic_prep(prep)
    (full, m_full), (q0, m_kin) = Parallel(n_jobs=min(int(n_jobs), 2))(
        delayed(simulated_outlet_flow)(p, table, n) for p in (prep, p0))
    s1_sim = kinematic_solution(q0, prep, p0, table)
    out = {"simulation": brief_metrics(m_full), "kinematic_simulation": brief_metrics(m_kin)}
    if full is None or s1_sim is None:
        out["validation_failed"] = m_full.get("failed") or m_kin.get("failed")
        return out
    s2_sim = full - s1_sim
    series.update(simulated_m3s=full, simulated_s1_m3s=s1_sim, simulated_s2_m3s=s2_sim)
    pz0 = pressurization(prep, table, el)
    t = series["t_s"]

    def linear(r1, shift):
        pz = pressurization(prep, table, el, r1=r1, shift=shift, pre=pz0["prepressure_pa"])
        return s2_flow(t, z, omega, pz, "linear", transfer)

    pitch_t = 2.0 * math.pi / (z * omega)
    r1f, shf = fit_pressurization(t, s2_sim, linear, pz0["r1"], 0.25 * pitch_t)
    series["s2_fitted_m3s"] = linear(r1f, shf)
    s1 = series["s1_m3s"]
    forms = {"orifice": series["s2_orifice_m3s"], "linear_opening": series["s2_linear_m3s"],
             "linear_fitted": series["s2_fitted_m3s"]}
    chosen = series["s2_m3s"]
    orders = harm["order_per_rev"]
    harm.update(_harmonics(series, ("simulated_m3s", "simulated_s1_m3s", "simulated_s2_m3s"),
                           orders))
    out.update({
        "superposition_rms_error": superposition_error(s1 + chosen, full),
        "superposition_rms_error_by_s2": {k: superposition_error(s1 + v, full)
                                          for k, v in forms.items()},
        "s2_rms_error_by_s2": {k: superposition_error(v, s2_sim) for k, v in forms.items()},
        "decomposition_rms_error": superposition_error(s1_sim + chosen, full),
        "kinematic_rms_error": superposition_error(s1, s1_sim),
        "r1_fitted_pa_s_m3": r1f, "r1_fitted_shift_deg": math.degrees(shf * omega),
        "simulated_p2p_lpm": float(np.ptp(full) * LPM),
        "simulated_rms_lpm": float(np.std(full) * LPM),
        "simulated_s1_p2p_lpm": float(np.ptp(s1_sim) * LPM),
        "simulated_s2_rms_lpm": float(np.std(s2_sim) * LPM),
        "simulated_s2_mean_lpm": float(np.mean(s2_sim) * LPM),
    })
    return out


# ----------------------------------------------------------------------------------------
# the workflow
# ----------------------------------------------------------------------------------------
def run_ripple(prep, validate=False, impedance=False, s2_form="orifice", out=None, n_jobs=1):
    """The ripple-source model of ``prep``, with the simulations beside it on request.

    Returns ``(summary, series, harmonics, study)``; ``out`` (a new or empty folder) is
    needed for ``impedance`` (it receives the backflow-groove file). The closed-form model
    alone runs the chamber model at :func:`quick_steps`; ``validate`` and ``impedance`` build
    the simulator's table once and use it for the model and every run.
    """
    n_jobs = processes(check_n_jobs(n_jobs, "ripple: --n-jobs: "))
    if prep.family != "involute":
        raise InputError(f"ripple: {prep.design_name} is a CCHGP design; the ripple-source "
                         "model is built for involute pumps (a CCHGP tooth space is two DCs "
                         "split at its sealing surface, each with its own openings)")
    t0 = time.perf_counter()
    table = None
    if validate or impedance:
        try:
            table = build_table(prep, n_jobs=n_jobs)
        except ValueError as exc:
            raise InputError(f"{prep.where}: chamber model: {str(exc).splitlines()[0]}") from None
    try:
        summary, series, harm, table = estimate(prep, table, s2_form=s2_form)
    except ValueError as exc:
        raise InputError(f"{prep.where}: ripple model: {str(exc).splitlines()[0]}") from None
    study = None
    if validate:
        summary["validation"] = validate_against_simulation(prep, table, summary, series, harm,
                                                            n_jobs=n_jobs)
        summary["harmonics"] = {k: np.asarray(v).tolist() for k, v in harm.items()}
    if impedance:
        if out is None:
            raise InputError("ripple: --impedance needs --out")
        out.mkdir(parents=True, exist_ok=True)
        study = impedance_study(prep, table, out, n_jobs=n_jobs)
        summary["impedance"] = {k: v for k, v in study.items() if k != "configurations"}
        summary["impedance"]["configurations"] = {
            lab: {k: v for k, v in rec.items() if not isinstance(v, np.ndarray)}
            for lab, rec in study["configurations"].items()}
    summary["seconds"] = time.perf_counter() - t0
    return summary, series, harm, study


def write_ripple_folder(out, summary, series, harm, study=None):
    """``summary.json``, ``harmonics.csv``, ``series.parquet`` and ``report.html`` (each
    written atomically) into ``out``."""
    import json

    import pandas as pd

    frame = pd.DataFrame({k: v for k, v in series.items()})
    for k in list(frame.columns):
        if k.endswith("_m3s"):
            frame[k.removesuffix("_m3s") + "_lpm"] = frame[k] * LPM
    frame.insert(1, "phi_deg", np.degrees(frame["phi_rad"].to_numpy()))
    hf = pd.DataFrame(harm)
    extra = None
    if study is not None:
        extra = {lab: {k: rec[k] for k in ("s2_vt", "s2_rt") if k in rec}
                 for lab, rec in study["configurations"].items()}
    page = build_ripple_report(frame, hf, summary, extra)
    out.mkdir(parents=True, exist_ok=True)
    with atomic_path(out / "series.parquet") as tmp:
        frame.to_parquet(tmp, index=False)
    with atomic_path(out / "harmonics.csv") as tmp:
        hf.to_csv(tmp, index=False)
    if extra:
        s2 = pd.DataFrame({"phi_deg": frame["phi_deg"],
                           **{f"{lab}_{k}_lpm": v * LPM for lab, d in extra.items()
                              for k, v in d.items()}})
        with atomic_path(out / "impedance_s2.parquet") as tmp:
            s2.to_parquet(tmp, index=False)
    write_text(out / "summary.json", json.dumps(json_ready(summary), indent=2))
    write_text(out / "report.html", page)
