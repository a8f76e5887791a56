"""The numerical impedance study of Section 7.3.3 (``gearopt ripple --impedance``): the
pressurization ripple S2 of the four configurations of Section 7.3.2 in the VT and the RT
circuit, ``Z_k = Q_VT,k / Q_RT,k`` per harmonic (Eq 290), against the S1 impedance of the
linearized load (:mod:`gearopt.services.ripple_circuit`)."""

from __future__ import annotations

import math
import time

import numpy as np

from gearmodel.data.groove_files import read_groove_layout
from gearmodel.kinematics.ripple import ripple
from gearmodel.ripple import numerical_impedance
from gearmodel.units import LPM_PER_M3S as LPM
from gearopt.errors import InputError
from gearopt.services.ripple_circuit import (
    brief_metrics,
    circuit_elements,
    kinematic_solution,
    load_chain,
    simulated_outlet_flow,
)
from gearopt.services.simulate import variant
from gearopt.storage.atomic import write_text

#: the four configurations of Section 7.3.2: (label, backflow groove, leakage overrides)
CONFIGURATIONS = (
    ("C1", False, {"enabled": False}),
    ("C2", True, {"enabled": False}),
    ("C3", True, {"enabled": True, "radial_clearance_um": 15.0, "lateral_gap_um": 0.0,
                  "journal_drain": False}),
    ("C4", True, {"enabled": True, "radial_clearance_um": 15.0, "lateral_gap_um": 0.0,
                  "journal_drain": False, "eccentricity1_um": [0.0, -15.0],
                  "eccentricity2_um": [0.0, -15.0]}),
)


def default_backflow(prep, table):
    """The backflow-groove spec of C2-C4 (:func:`gearmodel.grooves.shapes.backflow_sectors`):
    from the casing edge, 0.55 of a pitch onto the sealed arc and 0.12 into the opening,
    between 25 % and 60 % of the tooth depth above the root (module units)."""
    pitch = 360.0 / table.teeth
    ra, rr = table.outer_radius / table.module, table.root_radius / table.module
    return {"edge_deg": math.degrees(table.opening_angle), "lead_deg": 0.55 * pitch,
            "lag_deg": 0.12 * pitch, "inner": rr + 0.25 * (ra - rr),
            "outer": rr + 0.60 * (ra - rr)}


def impedance_study(prep, table, out_dir, n_jobs=1):
    """Section 7.3.2-7.3.3: the S2 of C1-C4 in VT and RT, and ``Z_k = Q_VT,k / Q_RT,k``.

    Runs, for each configuration, the full VT and RT simulations and the ``dp = 0`` one on the
    same table; the backflow groove of C2-C4 is written to ``out_dir/backflow-grooves.yaml``
    (the base layout plus :func:`default_backflow`).
    """
    import yaml
    from joblib import Parallel, delayed

    if prep.family != "involute":
        raise InputError("ripple --impedance: the C1-C4 configurations need an involute pump "
                         "(relief and backflow grooves)")
    t0 = time.perf_counter()
    n = table.teeth * 384
    base_grooves = str(prep.grooves)
    if base_grooves in ("none",):
        raise InputError("ripple --impedance: the configurations need relief grooves "
                         "(grooves: none given)")
    layout = ({"kind": "section4.4"} if base_grooves == "section4.4"
              else _layout_mapping(base_grooves))
    layout = {**layout, "name": "backflow", "backflow_sectors": default_backflow(prep, table)}
    bf_file = out_dir / "backflow-grooves.yaml"
    write_text(bf_file, yaml.safe_dump(layout, sort_keys=False))
    data = prep.spec.model_dump()
    base = getattr(prep, "base_dir", None)
    jobs = []
    for label, backflow, leak in CONFIGURATIONS:
        grooves = str(bf_file.resolve()) if backflow else base_grooves
        for circuit, dp in (("VT", None), ("RT", None), ("VT", 0.0)):
            op = {} if dp is None else {"delta_p_bar": dp}
            jobs.append((label, circuit, dp, variant(data, prep.where, base, circuit=circuit,
                                                     grooves=grooves, leakage=leak,
                                                     operating_point=op)))
    runs = Parallel(n_jobs=n_jobs)(delayed(simulated_outlet_flow)(p, table, n) for *_, p in jobs)
    omega = prep.operating_point.omega
    orders = _study_orders(runs, table.teeth)
    configs = {}
    s1_z = None
    for c, (label, _, _) in enumerate(CONFIGURATIONS):
        (_, _, _, p_vt), (_, _, _, p_rt), (_, _, _, p_0) = jobs[3 * c:3 * c + 3]
        (q_vt, m_vt), (q_rt, m_rt), (q_0, m_0) = runs[3 * c:3 * c + 3]
        rec = {"vt": brief_metrics(m_vt), "rt": brief_metrics(m_rt), "kinematic": brief_metrics(m_0)}
        if q_vt is None or q_rt is None or q_0 is None:
            configs[label] = {**rec, "failed": "a simulation failed"}
            continue
        s2_vt = q_vt - q_0
        s2_rt = q_rt - kinematic_solution(q_0, p_rt, p_0, table)
        zk = numerical_impedance(s2_vt, s2_rt, orders)
        w = orders * omega
        s1_z = (load_chain(circuit_elements(p_vt, table)).transfer(w, 0, 0)
                / load_chain(circuit_elements(p_rt, table)).transfer(w, 0, 0))
        configs[label] = {**rec,
                          "s2_vt_rms_lpm": float(np.std(s2_vt) * LPM),
                          "s2_rt_rms_lpm": float(np.std(s2_rt) * LPM),
                          "impedance_mag": np.abs(zk).tolist(),
                          "impedance_phase_deg": np.degrees(np.angle(zk)).tolist(),
                          "ratio_to_s1_mag": (np.abs(zk) / np.abs(s1_z)).tolist(),
                          "s2_vt": s2_vt, "s2_rt": s2_rt}
    return {"orders_per_rev": orders.tolist(),
            "s1_impedance_mag": None if s1_z is None else np.abs(s1_z).tolist(),
            "s1_impedance_phase_deg": None if s1_z is None else np.degrees(np.angle(s1_z)).tolist(),
            "configurations": configs, "backflow_grooves": str(bf_file.name),
            "simulations": len(jobs), "study_seconds": time.perf_counter() - t0}


def _study_orders(runs, teeth):
    """The first three harmonics of the ripple: multiples of its fundamental (2N for
    symmetric dual-flank gears, whose two pressurizations are half a pitch apart and cancel
    at the odd multiples of N), from the first configuration's VT S2."""
    for c in range(0, len(runs), 3):
        (q_vt, _), _, (q_0, _) = runs[c:c + 3]
        if q_vt is not None and q_0 is not None:
            f0 = ripple(q_vt - q_0).fundamental
            if f0 > 0:
                return f0 * np.arange(1, 4)
    return int(teeth) * np.arange(1, 4)


def _layout_mapping(path):
    return read_groove_layout(path)


