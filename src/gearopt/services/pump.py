"""One pump design judged against a pump campaign's requirements (``problem: pump``): its
kinematic check, its sizing to the displacement within the envelope, its chamber table on the
search grid and its simulations at every duty point, the simulated objectives and the margins
of every limit.

:func:`judge_design` runs in a worker (loky or Dask) and writes its record atomically to the
run folder's cache before it returns, so a killed campaign keeps every finished judgement and
a resumed one finds it by its key. It never raises and never returns NaN for a design it
could judge: a design the kinematics refuse, that does not fit the envelope or that the
simulator cannot build or run is a record with ``status`` ``infeasible`` or ``failed`` and
the reason.

Every design gets the Section 4.4 grooves made for it with Section 4.4.1's 1 deg porting
overlap (``section4.4-overlap``, the practical layout of a built pump; the exact eta = 0
placement leaves a space sealed at the switch), at its dual-flank centre distance. The duty
points share the table and run in order, each from the periodic state of the one before (a
warm start).
"""

from __future__ import annotations

import hashlib
import json
import math
import time
from dataclasses import dataclass

import numpy as np

from gearmodel import ConstraintSettings, GearPair, evaluate
from gearmodel.data.validation import json_ready
from gearopt.inputs.design import pair_mapping
from gearopt.services.simulate import build_table, run_errors, simulate_prepared, variant
from gearopt.services.verify import design_steps
from gearopt.storage.atomic import write_text

__all__ = ["Judge", "design_key", "judge_design", "objectives", "size_design"]

#: the seven model variables of a design (lengths in module units, angles in radians)
MODEL_VARIABLES = ("x", "ha", "hb", "alpha_d", "alpha_c", "rho_d", "rho_c")
#: summary keys kept per duty point
POINT_KEYS = ("volumetric_efficiency", "mean_outlet_flow_lpm", "flow_ripple_rms_lpm",
              "flow_ripple_p2p_lpm", "pressure_ripple_p2p_bar", "max_chamber_pressure_bar",
              "min_chamber_pressure_bar", "max_gas_volume_fraction", "revolutions", "periodic")
#: the margins of a record (normalised; <= 0 meets the limit), in the order of a campaign's
#: constraint vector
MARGINS = ("kinematic", "envelope", "tip_land", "simulated", "volumetric_efficiency",
           "max_chamber_pressure", "min_chamber_pressure", "bearing_load")
#: the margin of a limit that could not be evaluated (the design was not simulated)
UNJUDGED = 1.0e3


@dataclass(frozen=True)
class Judge:
    """What a judgement needs, in SI except where named (picklable, sent to the workers).

    ``duty``: ``(speed_rpm, delta_p_bar, inlet_bar, weight)`` per duty point; ``limits`` the
    campaign's :class:`gearopt.inputs.pump.Limits` as a dict (its edge units: mm, bar, N).
    """

    displacement: float
    duty: tuple
    circuit: str
    fluid: str
    limits: dict
    width_modules: float
    steps: int
    min_revolutions: int
    max_revolutions: int
    tip_width_min: float = 0.0
    grooves: str = "section4.4-overlap"

    @classmethod
    def of(cls, campaign):
        """The judge of a :class:`gearopt.inputs.pump.PumpCampaign`."""
        r, s = campaign.requirements, campaign.search
        return cls(displacement=r.displacement_cc * 1e-6,
                   duty=tuple((d.speed_rpm, d.delta_p_bar, d.inlet_bar, d.weight)
                              for d in r.duty_points),
                   circuit=r.circuit, fluid=r.fluid, limits=r.limits.model_dump(),
                   width_modules=s.width_modules, steps=s.steps,
                   min_revolutions=s.min_revolutions, max_revolutions=s.max_revolutions,
                   tip_width_min=kinematic_tip_width(campaign))

    @property
    def weights(self):
        w = np.array([d[3] for d in self.duty], dtype=float)
        return w / w.sum()


def kinematic_tip_width(campaign):
    """The kinematic search's tip-width bound [module units]: the smallest tip land [mm] at
    the smallest module allowed, so that every design of the kinematic front keeps the land
    at whatever module it is sized to (checked again after sizing)."""
    lim = campaign.requirements.limits
    return float(lim.min_tip_land_mm / lim.module_mm[0])


def design_key(teeth, x):
    """Cache key of a design: its tooth count and its seven model variables to 12 digits."""
    text = json.dumps([int(teeth)] + [float(f"{v:.12g}") for v in np.asarray(x, float)])
    return hashlib.sha1(text.encode()).hexdigest()[:16]


def size_design(mean_flow, outer_radius, displacement, limits, width_modules):
    """Module and face width [m] that give ``displacement`` [m^3/rev] within the envelope.

    Eq 125's mean flow, ``V = 2 pi q m^2 b`` (``q`` the kinematic mean flow in module units),
    at the face width ``width_modules`` modules; a module above the largest allowed (the
    ``module_mm`` bound or the tip circle ``2 r_a m`` within ``max_outer_diameter_mm``) or
    below the smallest is moved to the bound and the face width follows; a face width out of
    its bounds is moved to the bound and the module follows. Returns ``(module, width,
    margin, reason)``: ``margin`` > 0 (relative) when the displacement does not fit.
    """
    q, ra = float(mean_flow), float(outer_radius)
    if not (q > 0.0 and ra > 0.0 and math.isfinite(q) and math.isfinite(ra)):
        return math.nan, math.nan, UNJUDGED, "no positive kinematic mean flow"
    m_lo, m_hi = (v * 1e-3 for v in limits["module_mm"])
    b_lo, b_hi = (v * 1e-3 for v in limits["face_width_mm"])
    if limits.get("max_outer_diameter_mm"):
        m_hi = min(m_hi, limits["max_outer_diameter_mm"] * 1e-3 / (2.0 * ra))
    c = displacement / (2.0 * math.pi * q)            # = m^2 b
    m = (c / width_modules) ** (1.0 / 3.0)
    m = min(max(m, m_lo), m_hi) if m_lo <= m_hi else m_hi
    b = c / m ** 2
    if b > b_hi or b < b_lo:
        b = min(max(b, b_lo), b_hi)
        m = math.sqrt(c / b)
    # what is left out of range: relative excess of the module over its bounds
    over = max((m - m_hi) / m_hi, (m_lo - m) / m_lo, 0.0)
    if over > 1e-9:
        return m, b, over, (f"the displacement {displacement * 1e6:g} cm^3 does not fit: module "
                            f"{m * 1e3:.3g} mm at face width {b * 1e3:.3g} mm (allowed module "
                            f"{m_lo * 1e3:g} .. {m_hi * 1e3:.3g} mm, face width "
                            f"{b_lo * 1e3:g} .. {b_hi * 1e3:g} mm)")
    return m, b, 0.0, ""


def objectives(points, weights):
    """The four simulated objectives (:data:`gearopt.inputs.pump.OBJECTIVES`) of the duty
    points' records: weighted means of ``1 - eta_v`` and of the flow-ripple RMS [L/min], the
    largest chamber pressure [bar] and bearing load [N] over the points."""
    eta = np.array([p["volumetric_efficiency"] for p in points], dtype=float)
    rms = np.array([p["flow_ripple_rms_lpm"] for p in points], dtype=float)
    return {"leakage": float(weights @ (1.0 - eta)),
            "flow_ripple_rms_lpm": float(weights @ rms),
            "max_chamber_pressure_bar": max(p["max_chamber_pressure_bar"] for p in points),
            "bearing_load_max_N": max(p["bearing_load_max_N"] for p in points)}


def simulated_margins(points, limits):
    """Normalised margins of the simulated limits (<= 0 met; 0 without a limit)."""
    def worst(values, bound, sense):
        if bound is None:
            return 0.0
        scale = max(abs(bound), 1e-6)
        v = np.asarray(values, dtype=float)
        return float(np.max((v - bound) if sense == "max" else (bound - v)) / scale)

    return {"volumetric_efficiency": worst([p["volumetric_efficiency"] for p in points],
                                           limits["min_volumetric_efficiency"] or None, "min"),
            "max_chamber_pressure": worst([p["max_chamber_pressure_bar"] for p in points],
                                          limits["max_chamber_pressure_bar"], "max"),
            "min_chamber_pressure": worst([p["min_chamber_pressure_bar"] for p in points],
                                          limits["min_chamber_pressure_bar"], "min"),
            "bearing_load": worst([p["bearing_load_max_N"] for p in points],
                                  limits["max_bearing_load_N"], "max")}


def _kinematics(judge, teeth, x):
    """The kinematic evaluation of one design (the campaign's tip-width bound)."""
    settings = ConstraintSettings(tip_width_min=judge.tip_width_min)
    ev = evaluate(int(teeth), np.asarray(x, dtype=float)[None, :], settings)
    reason = ""
    if not bool(ev.feasible[0]):
        reason = f"kinematics: violates {', '.join(ev.reasons(0)) or 'a constraint'}"
    return ev, reason


def _header(judge, teeth, x):
    """A record's design part: the kinematic numbers and the sizing."""
    ev, reason = _kinematics(judge, teeth, x)
    rec = {"teeth": int(teeth), **{k: float(v) for k, v in zip(MODEL_VARIABLES, x)},
           "of1": float(ev.of1[0]), "of2": float(ev.of2[0]),
           "tip_width": float(ev.tip_width[0]), "contact_ratio": float(ev.contact_ratio[0]),
           "mean_flow": float(ev.mean_flow[0]), "outer_radius": float(ev.outer_radius[0])}
    margins = dict.fromkeys(MARGINS, UNJUDGED)
    margins["kinematic"] = 0.0 if not reason else 1.0
    m, b, over, why = size_design(ev.mean_flow[0], ev.outer_radius[0], judge.displacement,
                                  judge.limits, judge.width_modules)
    margins["envelope"] = over
    rec.update(module_mm=m * 1e3, width_mm=b * 1e3,
               outer_diameter_mm=2.0 * rec["outer_radius"] * m * 1e3,
               tip_land_mm=rec["tip_width"] * m * 1e3)
    land = judge.limits["min_tip_land_mm"]
    margins["tip_land"] = ((land - rec["tip_land_mm"]) / max(land, 1e-3)
                           if math.isfinite(rec["tip_land_mm"]) else UNJUDGED)
    reason = reason or why
    if not reason and margins["tip_land"] > 0.0:
        reason = (f"tip land {rec['tip_land_mm']:.3g} mm below min_tip_land_mm = {land:g} mm "
                  "after sizing")
    return rec, margins, reason


def _simulate(judge, teeth, x, rec):
    """The duty points of a sized design on one table; fills ``rec`` (raises what the
    simulator raises)."""
    pair = GearPair(int(teeth), *map(float, x), module=rec["module_mm"] * 1e-3,
                    width=rec["width_mm"] * 1e-3, name=f"z{int(teeth)}-{rec['key']}")
    data = {"design": pair_mapping(pair), "grooves": judge.grooves, "circuit": judge.circuit,
            "fluid": judge.fluid, "geometry": {"steps": design_steps(judge.steps, teeth)},
            "solver": {"min_revolutions": judge.min_revolutions,
                       "max_revolutions": judge.max_revolutions}}
    table, state = None, None
    t0 = time.perf_counter()
    for speed, dp, inlet, _ in judge.duty:
        prep = variant(data, f"pump design {rec['key']}", None,
                       operating_point={"speed_rpm": speed, "delta_p_bar": dp, "inlet_bar": inlet})
        if table is None:
            table = build_table(prep)
            rec["seconds_table"] = time.perf_counter() - t0
        res, _, _, _, _ = simulate_prepared(prep, table, initial_state=state)
        state = res.final_state
        m = res.metrics
        point = {k: m.get(k) for k in POINT_KEYS}
        mech = m.get("mechanics") or {}
        # the largest of the four journal bearings' peak loads (magnitude)
        peaks = (mech.get("bearing_load_max_N") or {}).values()
        point["bearing_load_max_N"] = max((math.hypot(*v) for v in peaks), default=math.nan)
        point["shaft_torque_Nm"] = mech.get("shaft_torque_Nm")
        rec["points"].append(point)
    rec["seconds_simulation"] = time.perf_counter() - t0 - rec.get("seconds_table", 0.0)


def judge_design(judge, teeth, x, path=None):
    """The record of one design (``teeth``, the seven model variables ``x``), written to
    ``path`` (atomically) if given. Never raises."""
    t0 = time.perf_counter()
    x = np.asarray(x, dtype=float)
    key = design_key(teeth, x)
    rec = {"key": key, "status": "ok", "reason": "", "points": []}
    margins = dict.fromkeys(MARGINS, UNJUDGED)
    try:
        head, margins, reason = _header(judge, teeth, x)
        rec.update(head)
        if reason:
            rec.update(status="infeasible", reason=reason)
        else:
            _simulate(judge, teeth, x, rec)
            rec.update(objectives(rec["points"], judge.weights))
            margins.update(simulated_margins(rec["points"], judge.limits), simulated=0.0)
            bad = [k for k, v in rec.items() if isinstance(v, float) and not math.isfinite(v)
                   and k in ("leakage", "flow_ripple_rms_lpm", "max_chamber_pressure_bar",
                             "bearing_load_max_N")]
            if bad:
                raise FloatingPointError(f"the simulation gave a non-finite {bad[0]}")
    except run_errors() as exc:
        rec.update(status="failed", reason=str(exc).splitlines()[0] or type(exc).__name__,
                   points=[])
        # the geometric margins stand; the simulated ones were not reached
        margins = {k: (v if k in ("kinematic", "envelope", "tip_land") else UNJUDGED)
                   for k, v in margins.items()}
    except Exception as exc:        # noqa: BLE001 - a campaign never stops on one design
        rec.update(status="failed", reason=f"internal error: {type(exc).__name__}: "
                                           f"{str(exc).splitlines()[0] if str(exc) else ''}",
                   points=[])
        margins = dict.fromkeys(MARGINS, UNJUDGED)
    rec["margins"] = margins
    rec["seconds"] = time.perf_counter() - t0
    if path is not None:
        write_text(path, json.dumps(json_ready(rec)))
    return rec
