"""Chamber tables of kinematically feasible designs that ended in a GEOS ``TopologyException``,
and the named check that refuses a pair the chamber model cannot build.

At the dual-flank centre distance the two gear outlines (polylines) cross by a sliver where
the flanks touch (the dual-flank phase is the smallest overlap of the two polygons, not zero).
The segment between the facing flanks was the zero-length line at one crossing and the
deformed DC ring a bow-tie through the sliver, which broke the variable-area union
(``side location conflict`` / ``found non-noded intersection``): 109 of 300 feasible
``table15_asymmetric`` designs (z = 10..15) before the fix.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from scipy.stats import qmc

from gearmodel import ConstraintSettings, GearPair, evaluate
from gearmodel.chambers.placement import ChamberGeometry
from gearmodel.chambers.table import involute_table
from gearmodel.design.constraints import check_chamber_geometry
from gearmodel.errors import InputError
from gearmodel.profiles.involute import addendum_radius, root_radius

#: a z = 14 Sobol design of table15_asymmetric (alpha_c near 6 deg, dual flank): at 252 steps
#: "GEOSException: TopologyException: side location conflict at 7.2742 -1.2671" in the
#: variable-area union
Z14 = dict(teeth=14, x=1.877813189290464, ha=0.12001717463135719, hb=1.8048191154375672,
           alpha_d_deg=21.60691159777343, alpha_c_deg=5.908869132399558,
           rho_d=0.22458892362192273, rho_c=0.164492956828326)
#: the phases [deg] of its bow-tie DCs at 252 steps (DC1, DC2): the gears' polygons overlap
BOW_TIES = {1: (5.714285714285712,), 2: (-21.428571428571463, 4.285714285714278)}
#: another z = 14 pick (alpha_c 6.7 deg): "side location conflict at 7.2992 0.3991" at 336 steps
Z14_LOW_COAST = dict(teeth=14, x=0.8020181655883789, ha=0.8752064639702439,
                     hb=1.4505782201886177, alpha_d_deg=29.92709197103977,
                     alpha_c_deg=6.685212096199392, rho_d=0.15172071708366275,
                     rho_c=0.13340491335839033)


def _pair(d, module=1e-3, width=1e-2):
    return GearPair(d["teeth"], d["x"], d["ha"], d["hb"], math.radians(d["alpha_d_deg"]),
                    math.radians(d["alpha_c_deg"]), d["rho_d"], d["rho_c"], module=module,
                    width=width, name=f"z{d['teeth']}")


@pytest.mark.parametrize("design", [Z14, Z14_LOW_COAST])
def test_the_designs_are_kinematically_feasible(design):
    p = _pair(design)
    assert bool(evaluate(p.teeth, np.array([list(p.variables())])).feasible[0])


def test_deformed_chambers_at_the_dual_flank_contact_are_valid():
    """The bow-tie DCs lose the overlap inside both gears: one valid polygon outside them."""
    g = ChamberGeometry.from_pair(_pair(Z14))
    assert g.contact_mode == "dual-flank"
    for which, phases in BOW_TIES.items():
        psi = np.radians(phases)
        ev = g.evaluate_pair(psi)
        # the ring as built is a bow-tie (Rule 2 reads it as before); its polygon is valid
        assert not np.any(ev[f"valid{which}"]), which
        assert np.all(shapely.is_valid(ev[f"dc{which}"])), which
        # the cause is still there: the two gear polygons overlap by a sliver at these phases
        lens = shapely.area(shapely.intersection(shapely.polygons(g.gear1(psi)),
                                                 shapely.polygons(g.gear2(psi))))
        assert np.all(lens > 0.0) and np.all(lens < 1e-4)
        # the DC is one polygon outside both gears
        dc = ev[f"dc{which}"]
        assert all(shapely.get_type_id(d) == 3 for d in dc)
        inside = shapely.area(shapely.intersection(dc, shapely.polygons(g.gear1(psi))))
        assert np.all(inside < 1e-9)


def _kinematic_displacement(p):
    q = float(evaluate(p.teeth, np.array([list(p.variables())])).mean_flow[0])
    return 2.0 * math.pi * q * p.module ** 2 * p.width


def _rule5_error(t):
    ex = t.extras
    return float(np.max(np.abs(ex["cv_sum"] - ex["total"]) / ex["total"]))


def test_table_of_the_z14_design_builds_and_conserves():
    """The table that raised the TopologyException: Rule 5 at every step and the displacement
    against the kinematic one of :func:`gearmodel.evaluate` (Eq 125)."""
    p = _pair(Z14)
    t = involute_table(p, n_steps=252, outlines=False)
    assert _rule5_error(t) < 1e-10
    assert t.displacement == pytest.approx(_kinematic_displacement(p), rel=2e-3)
    for v in t.volumes.values():
        assert np.all(np.isfinite(v)) and np.all(v > 0.0)


def test_table_of_the_low_coast_angle_design_builds_and_conserves_area():
    p = _pair(Z14_LOW_COAST)
    t = involute_table(p, n_steps=336, outlines=False)
    assert _rule5_error(t) < 1e-10


def test_displacement_of_the_low_coast_angle_design():
    """Once its undeformed shape is free of gear 2 (psi = -32 deg) the deformed DC1 peaks at
    0.92 of the undeformed area (its top segment cuts across the tooth space): Rule 2 never
    switches it by its area, and it stayed deformed until its ring broke (-68 deg), with 1.43
    times the kinematic displacement. It now switches where its deformed area stops rising."""
    p = _pair(Z14_LOW_COAST)
    t = involute_table(p, n_steps=336, outlines=False)
    assert t.displacement == pytest.approx(_kinematic_displacement(p), rel=2e-3)
    assert _rule5_error(t) < 1e-10


def test_three_teeth_with_the_root_circle_past_the_centre_are_refused_by_name(monkeypatch):
    """Ref 2's tooth on 3 teeth: r_r = 1.5 - 1.73 < 0 (was "TopologyException: side location
    conflict"). Refused before any outline or polygon is made."""
    import gearmodel.chambers.placement as placement

    def no_outline(*args, **kwargs):
        raise AssertionError("an outline was made")

    monkeypatch.setattr(placement, "tooth_outline", no_outline)
    p = GearPair(3, 0.0, 3.4 / 2.89, 5.0 / 2.89, math.radians(22.0), math.radians(22.0),
                 0.4 / 2.89, 0.4 / 2.89, module=2.89e-3, width=0.03, name="z3")
    with pytest.raises(InputError, match=r"root radius r_r = z/2 \+ x - h_b = -0.23.*allowed > 0"):
        ChamberGeometry.from_pair(p, center_distance=3.0)


@pytest.mark.parametrize(("a", "why"), [(11.0, "do not reach"), (2.5, "cuts into the root")])
def test_centre_distance_outside_the_meshing_range_is_refused(a, why):
    p = GearPair(3, 0.0, 3.4 / 2.89, 3.43 / 2.89, math.radians(22.0), math.radians(22.0),
                 0.4 / 2.89, 0.4 / 2.89, module=2.89e-3, width=0.03, name="z3")
    ra = float(addendum_radius(3, 0.0, p.addendum))
    rr = float(root_radius(3, 0.0, p.dedendum))
    with pytest.raises(InputError, match=rf"centre distance a = .*allowed \[r_a \+ r_r, 2 r_a\) "
                                         rf"= \[{rr + ra:.6g}, {2 * ra:.6g}\).*{why}"):
        ChamberGeometry.from_pair(p, center_distance=a)


def test_teeth_below_three_are_refused():
    with pytest.raises(InputError, match=r"teeth = 2: allowed >= 3"):
        check_chamber_geometry(2, 0.0, 1.0, 1.25, 2.0)


@pytest.mark.parametrize("z", [3, 7, 10, 14])
def test_every_kinematically_feasible_design_passes_the_check(z):
    """The named check never refuses a design the kinematic constraints call feasible."""
    # Table 14 bounds: x, h_a, h_b, alpha_d, alpha_c, rho_d, rho_c (module units, radians)
    lo = np.array([-1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    hi = np.array([2.0, 3.0, 3.0, math.radians(30.0), math.radians(30.0), 0.5, 0.5])
    X = lo + qmc.Sobol(7, seed=z).random(4096) * (hi - lo)
    e = evaluate(z, X, ConstraintSettings())
    for i in np.nonzero(e.feasible)[0]:
        x, ha, hb = X[i, :3]
        check_chamber_geometry(z, x, ha, hb, 2.0 * e.pitch_radius_dual_flank[i])
    # the refused root radii never come with a feasible design
    rr = root_radius(z, X[:, 0], X[:, 2])
    assert not np.any(e.feasible & (rr <= 0.0))
