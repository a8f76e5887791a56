"""One pump design judged against a pump campaign's requirements
(gearopt.services.pump): the sizing against Eq 125's closed form and the envelope, the
objectives and margins on known points, and whole judgements (an unbuildable design is a
record with its reason; a real one delivers its displacement)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from gearopt.services.pump import (
    MARGINS,
    UNJUDGED,
    Judge,
    design_key,
    judge_design,
    objectives,
    simulated_margins,
    size_design,
)

LIMITS = {"min_volumetric_efficiency": 0.8, "max_chamber_pressure_bar": 450.0,
          "min_chamber_pressure_bar": 0.2, "max_bearing_load_N": 12000.0,
          "max_outer_diameter_mm": None, "face_width_mm": (1.0, 500.0), "min_tip_land_mm": 0.1,
          "module_mm": (0.2, 50.0)}
#: a feasible z = 12 design (module units, radians)
X12 = np.array([0.3, 1.0, 1.25, math.radians(20.0), math.radians(20.0), 0.38, 0.38])


def test_sizing_is_eq125_at_the_preferred_width():
    """Inside every bound: b = k m and V = 2 pi q m^2 b exactly."""
    q, ra, V = 13.894, 7.3, 20e-6
    m, b, over, why = size_design(q, ra, V, LIMITS, 10.0)
    assert over == 0.0 and why == ""
    assert b == pytest.approx(10.0 * m, rel=1e-12)
    assert 2.0 * math.pi * q * m ** 2 * b == pytest.approx(V, rel=1e-12)
    assert m == pytest.approx((V / (2.0 * math.pi * q * 10.0)) ** (1.0 / 3.0), rel=1e-12)


def test_sizing_moves_to_the_envelope():
    """A tip circle bound caps the module at D / (2 r_a) and the width makes up the
    displacement; a width bound then too tight leaves the displacement out of reach."""
    q, ra, V = 13.894, 7.3, 20e-6
    lim = {**LIMITS, "max_outer_diameter_mm": 36.0}
    m, b, over, _ = size_design(q, ra, V, lim, 10.0)
    assert m == pytest.approx(36e-3 / (2.0 * ra), rel=1e-12)
    assert 2.0 * math.pi * q * m ** 2 * b == pytest.approx(V, rel=1e-12)
    assert over == 0.0
    tight = {**lim, "face_width_mm": (5.0, 20.0)}
    m, b, over, why = size_design(q, ra, V, tight, 10.0)
    assert b == pytest.approx(20e-3) and over > 0.0
    assert "does not fit" in why and "face width 5 .. 20 mm" in why
    # the module the displacement would need at the widest face, over the cap
    assert over == pytest.approx(math.sqrt(V / (2 * math.pi * q * 20e-3)) / (36e-3 / (2 * ra))
                                 - 1.0, rel=1e-9)


def test_objectives_and_margins_of_known_points():
    pts = [{"volumetric_efficiency": 0.9, "flow_ripple_rms_lpm": 1.0,
            "max_chamber_pressure_bar": 400.0, "min_chamber_pressure_bar": 0.3,
            "bearing_load_max_N": 9000.0},
           {"volumetric_efficiency": 0.7, "flow_ripple_rms_lpm": 3.0,
            "max_chamber_pressure_bar": 480.0, "min_chamber_pressure_bar": 0.1,
            "bearing_load_max_N": 13000.0}]
    w = np.array([0.75, 0.25])
    o = objectives(pts, w)
    assert o["leakage"] == pytest.approx(0.75 * 0.1 + 0.25 * 0.3)
    assert o["flow_ripple_rms_lpm"] == pytest.approx(1.5)
    assert o["max_chamber_pressure_bar"] == 480.0 and o["bearing_load_max_N"] == 13000.0
    g = simulated_margins(pts, LIMITS)
    assert g["volumetric_efficiency"] == pytest.approx((0.8 - 0.7) / 0.8)
    assert g["max_chamber_pressure"] == pytest.approx(30.0 / 450.0)
    assert g["min_chamber_pressure"] == pytest.approx(0.1 / 0.2)
    assert g["bearing_load"] == pytest.approx(1000.0 / 12000.0)
    assert simulated_margins(pts[:1], LIMITS)["volumetric_efficiency"] < 0.0
    none = {**LIMITS, "max_bearing_load_N": None}
    assert simulated_margins(pts, none)["bearing_load"] == 0.0


def test_design_key_is_stable_and_tells_designs_apart():
    assert design_key(12, X12) == design_key(12, X12.copy() * (1.0 + 1e-15))
    assert design_key(12, X12) != design_key(13, X12)
    assert design_key(12, X12) != design_key(12, X12 + np.eye(7)[2] * 1e-6)


def _judge(**kw):
    base = dict(displacement=20e-6, duty=((2000.0, 200.0, 1.0, 1.0),), circuit="VT",
                fluid="iso-vg46-table11", limits=LIMITS, width_modules=10.0, steps=220,
                min_revolutions=1, max_revolutions=2)
    base.update(kw)
    return Judge(**base)


def test_an_unbuildable_design_is_a_record_with_its_reason(tmp_path):
    bad = np.array([3.0, 3.0, 0.1, 0.1, 0.1, 0.1, 0.1])        # pointed, undercut teeth
    rec = judge_design(_judge(), 12, bad, tmp_path / "r.json")
    assert rec["status"] == "infeasible" and rec["reason"].startswith("kinematics: violates")
    assert rec["margins"]["kinematic"] > 0.0 and rec["margins"]["simulated"] == UNJUDGED
    assert set(rec["margins"]) == set(MARGINS)
    assert json.loads((tmp_path / "r.json").read_text()) == json.loads(json.dumps(rec))
    small = _judge(limits={**LIMITS, "face_width_mm": (1.0, 2.0), "module_mm": (0.2, 1.0)})
    rec = judge_design(small, 12, X12)
    assert rec["status"] == "infeasible" and "does not fit" in rec["reason"]


def test_a_judged_design_delivers_its_displacement(tmp_path):
    """Sized to 20 cm^3 and simulated at 2000 rpm / 200 bar: the delivered flow over eta_v
    is the displacement times the speed (the chamber table's displacement against Eq 125's
    mean flow: within 3 %), every number finite, the record cached as returned."""
    rec = judge_design(_judge(), 12, X12, tmp_path / "r.json")
    assert rec["status"] == "ok", rec["reason"]
    p = rec["points"][0]
    assert 0.5 < p["volumetric_efficiency"] <= 1.0
    kinematic_lpm = p["mean_outlet_flow_lpm"] / p["volumetric_efficiency"]
    assert kinematic_lpm == pytest.approx(20e-3 * 2000.0, rel=0.03)
    assert rec["leakage"] == pytest.approx(1.0 - p["volumetric_efficiency"])
    assert all(math.isfinite(rec[k]) for k in ("leakage", "flow_ripple_rms_lpm",
                                                "max_chamber_pressure_bar",
                                                "bearing_load_max_N"))
    assert rec["tip_land_mm"] == pytest.approx(rec["tip_width"] * rec["module_mm"])
    assert json.loads((tmp_path / "r.json").read_text()) == json.loads(json.dumps(rec))
