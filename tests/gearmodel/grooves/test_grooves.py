"""Relief grooves (Sections 4.4, 5.4, 8.3; gearmodel.grooves) against independent numbers.

The references are the chamber model's own DC areas (a groove covering everything), the
minimum-volume angle of the DC area curves (maximum-delivery switching, Eq 141 / Figure 79),
the delimiting-point relations of :mod:`gearmodel.kinematics.porting` (Eqs 137, 143, 148), the
mirror symmetry of a symmetric dual-flank mesh and :func:`gearmodel.chambers.helical.
axial_average`.

Tolerances used throughout:

* ``THR = 1e-6`` (module units squared): an overlap below it counts as closed. At the switch
  the discretised contact point of the chamber model lies up to ~2e-3 above the analytic one,
  which leaves a sliver of ~1e-8 (8.9e-9 measured for Gear 1 at its switch).
* ``TOL_PHASE = 1e-3`` rad: the chamber model's contact points lie within 1.4e-3 module units
  of the analytic line of action (Gear 1, ``n_involute = 150``), i.e. within
  ``1.4e-3 / (r_b cos(alpha'))`` = 2.3e-4 rad of the analytic phase; the parabolic vertex of
  the sampled area minimum adds O(h^3). A switching phase is located on the grid of distinct
  pair phases, so the bracket is one grid step wide on top of this.
"""

from __future__ import annotations

import math
from importlib import resources

import numpy as np
import pytest
import shapely
import yaml
from shapely import affinity
from shapely.geometry import Polygon, box

from gearmodel import GearPair, evaluate
from gearmodel.chambers.helical import axial_average
from gearmodel.chambers.revolution import chamber_areas
from gearmodel.data.design_files import load_design
from gearmodel.grooves.layouts import (
    get_groove_layout,
    groove_layout_names,
    layout_from_mapping,
)
from gearmodel.grooves.openings import (
    backflow_openings,
    lateral_openings,
    overlap_areas,
)
from gearmodel.grooves.placement import (
    helical_section44_layout,
    section44_layout,
    section44_placement,
)
from gearmodel.grooves.shapes import (
    GrooveLayout,
    annular_sector,
    figure212_layout,
    polygon_groove,
)
from gearmodel.kinematics.porting import (
    dual_flank_switch_parameters,
    secondary_contact_ratio,
)
from gearmodel.meshing.contact import contact_ratio

THR = 1e-6
TOL_PHASE = 1e-3
D = np.radians


# --- fixtures (small step counts: N | n except Gear 2, whose 132 steps give 924 phases) -------
@pytest.fixture(scope="module")
def gear1():
    p = load_design("gear1")
    return p, chamber_areas(p, n_steps=14 * 10)


@pytest.fixture(scope="module")
def gear2():
    p = load_design("gear2")
    return p, chamber_areas(p, n_steps=11 * 12)          # gcd(132, 14) = 2: 924 pair phases


@pytest.fixture(scope="module")
def ref2():
    p = load_design("ref2-spur")
    return p, chamber_areas(p, n_steps=11 * 12)


def _grid(result):
    """Index of every (step, pair) into the distinct pair phases (as chamber_areas builds them)."""
    n, z = len(result.phi), result.geometry.teeth
    g = math.gcd(n, z)
    num = (np.arange(n)[:, None] * z + np.arange(z)[None, :] * n) % (n * z)
    return num // g


def _on_grid(result, values, size):
    out = np.full(size, np.nan)
    out[_grid(result)] = values
    return out


def _sorted(psi, *curves):
    o = np.argsort(psi)
    return (psi[o],) + tuple(c[o] for c in curves)


def _area_minimum(psi, area, centre, half=0.3):
    """Parabolic vertex of the sampled area minimum within ``centre +- half``."""
    ps, a = _sorted(psi, area)
    win = np.abs(ps - centre) < half
    i = int(np.argmin(np.where(win, a, np.inf)))
    x = (a[i - 1] - a[i + 1]) / (2.0 * (a[i - 1] - 2.0 * a[i] + a[i + 1]))
    return ps[i] + x * (ps[1] - ps[0])


def _closing(psi, opening, centre, half=0.4):
    """(last phase with the opening open, next phase) within ``centre +- half``."""
    ps, h = _sorted(psi, opening)
    win = np.nonzero(np.abs(ps - centre) < half)[0]
    open_ = win[h[win] > THR]
    j = int(open_.max())
    return ps[j], ps[j + 1]


def _opening(psi, opening, centre, half=0.4):
    """(last closed phase, first phase with the opening open) within ``centre +- half``."""
    ps, h = _sorted(psi, opening)
    win = np.nonzero(np.abs(ps - centre) < half)[0]
    j = int(win[h[win] > THR].min())
    return ps[j - 1], ps[j]


def _contact_ratios(p, a):
    e = evaluate(p.teeth, [p.variables()])
    rw = a / 2.0
    crp = float(contact_ratio(rw, e.base_radius_drive[0], e.r_uc_drive[0], e.outer_radius[0],
                              p.alpha_d))
    crs = float(secondary_contact_ratio(rw, e.base_radius_coast[0], e.r_uc_coast[0],
                                        e.outer_radius[0], p.alpha_c))
    return crp, crs


# --- independent areas -------------------------------------------------------------------------
def test_groove_covering_everything_gives_the_dc_area(gear1, gear2):
    """HG = DC area at every step; dc_polygons re-evaluates the deformed outlines and the
    intersection re-nodes them: differences of 1e-14 were measured, hence 1e-12."""
    for p, r in (gear1, gear2):
        big = box(-50, -50, 50, 50)
        top_only = GrooveLayout(big, None, None, None)
        lo = lateral_openings(r, top_only)
        scale = r.area1.max()
        np.testing.assert_allclose(lo.HG1, r.area1, rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(lo.HG2, r.area2, rtol=0, atol=1e-12 * scale)
        assert not lo.LG1.any() and not lo.LG2.any()
        both = lateral_openings(r, GrooveLayout.spur(big, None))
        np.testing.assert_allclose(both.HG1, 2 * r.area1, rtol=0, atol=2e-12 * scale)


def test_far_and_empty_grooves_give_zero(gear1):
    _, r = gear1
    far = GrooveLayout.spur(box(100, 100, 101, 101), Polygon())
    lo = lateral_openings(r, far)
    for k in ("HG1", "LG1", "HG2", "LG2"):
        assert np.all(getattr(lo, k) == 0.0)


@pytest.mark.parametrize("name, which", [("gear1", "gear1"), ("gear2", "gear2"),
                                         ("ref2-spur", "ref2")])
def test_openings_between_zero_and_the_dc_area(name, which, request):
    p, r = request.getfixturevalue(which)
    lay = section44_layout(p)
    lo = lateral_openings(r, lay)
    for arr in (lo.HG1, lo.LG1, lo.HG2, lo.LG2):
        assert np.isfinite(arr).all() and arr.min() >= 0.0
    # delivery and suction grooves are disjoint: per face HG + LG <= A (rounding 1e-12)
    assert not lay.delivery_top.intersects(lay.suction_top)
    tol = 1e-12 * r.area1.max()
    assert np.all(lo.HG1 + lo.LG1 <= 2 * r.area1 + tol)
    assert np.all(lo.HG2 + lo.LG2 <= 2 * r.area2 + tol)


# --- switching angles --------------------------------------------------------------------------
@pytest.mark.parametrize("which", ["gear1", "ref2"])
def test_dual_flank_maximum_delivery_switches_at_the_minimum_volume(which, request):
    """Eq 141 / Figure 85b: each DC leaves the delivery groove and joins the suction groove
    at its own minimum volume, and is never connected to both (connected porting)."""
    p, r = request.getfixturevalue(which)
    lo = lateral_openings(r, section44_layout(p, eta=0.0))
    M = lo.psi.size
    h = 2 * np.pi / M
    c = lo.curves
    for gear, area, centre in ((1, r.area1, 0.0), (2, r.area2, -r.geometry.phase)):
        psi_min = _area_minimum(lo.psi, _on_grid(r, area, M), centre)
        hg, lg = c[("delivery", "top"), gear], c[("suction", "top"), gear]
        a, b = _closing(lo.psi, hg, centre)
        assert b - a == pytest.approx(h)
        assert a - TOL_PHASE <= psi_min <= b + TOL_PHASE
        a2, b2 = _opening(lo.psi, lg, centre)
        assert a2 - TOL_PHASE <= psi_min <= b2 + TOL_PHASE
        assert np.all(np.minimum(hg, lg) <= THR)                     # never both open


def test_single_flank_maximum_delivery_switches_at_the_combined_minimum(gear2):
    """Eq 129 / Figure 79: the combined space DC1 + DC2 switches at its minimum volume; DC1
    carries the delivery side, DC2 the suction side of the switch."""
    p, r = gear2
    lo = lateral_openings(r, section44_layout(p, eta=0.0))
    M = lo.psi.size
    h = 2 * np.pi / M
    comb = _on_grid(r, r.area1 + r.area2, M)
    psi_min = _area_minimum(lo.psi, comb, -0.1)
    a, b = _closing(lo.psi, lo.curves[("delivery", "top"), 1], psi_min)
    assert b - a == pytest.approx(h)
    assert a - TOL_PHASE <= psi_min <= b + TOL_PHASE
    a2, b2 = _opening(lo.psi, lo.curves[("suction", "top"), 2], psi_min)
    assert a2 - TOL_PHASE <= psi_min <= b2 + TOL_PHASE


def test_minimum_delivery_switches_at_the_start_of_the_flank_sealing(gear1, gear2):
    """eta = 1: the switch moves from the minimum volume to phi_del of Eq 143 (dual flank) /
    Eq 136 (single flank), by (pi/N)(C(eta=1) - C(eta=0)) of Eq 148 (groove_flow) or
    (pi/N)(CR_p - 1)."""
    p, r = gear1
    z = p.teeth
    crp, crs = _contact_ratios(p, r.geometry.center_distance)
    c0 = dual_flank_switch_parameters(p.alpha_d, p.alpha_c, crp, crs, 0.0, 0.0)
    c1 = dual_flank_switch_parameters(p.alpha_d, p.alpha_c, crp, crs, 1.0, 1.0)
    lo = lateral_openings(r, section44_layout(p, eta=1.0))
    M = lo.psi.size
    for gear, area, centre in ((1, r.area1, 0.0), (2, r.area2, -r.geometry.phase)):
        psi_min = _area_minimum(lo.psi, _on_grid(r, area, M), centre)
        expect = psi_min - np.pi / z * (c1[gear - 1] - c0[gear - 1])
        a, b = _closing(lo.psi, lo.curves[("delivery", "top"), gear], expect)
        assert a - TOL_PHASE <= expect <= b + TOL_PHASE
        a2, b2 = _opening(lo.psi, lo.curves[("suction", "top"), gear], expect)
        assert a2 - TOL_PHASE <= expect <= b2 + TOL_PHASE

    p, r = gear2
    crp, _ = _contact_ratios(p, r.geometry.center_distance)
    lo = lateral_openings(r, section44_layout(p, eta=1.0))
    M = lo.psi.size
    psi_min = _area_minimum(lo.psi, _on_grid(r, r.area1 + r.area2, M), -0.1)
    expect = psi_min - np.pi / p.teeth * (crp - 1.0)
    a, b = _closing(lo.psi, lo.curves[("delivery", "top"), 1], expect)
    assert a - TOL_PHASE <= expect <= b + TOL_PHASE
    a2, b2 = _opening(lo.psi, lo.curves[("suction", "top"), 2], expect)
    assert a2 - TOL_PHASE <= expect <= b2 + TOL_PHASE


def test_porting_overlap_keeps_both_grooves_open_around_the_minimum(gear1, gear2):
    """``overlap`` (Section 4.4.1's small overlapping porting): the delivery groove closes
    ``overlap / 2`` after the maximum-delivery switch (the minimum volume) and the suction
    groove opens ``overlap / 2`` before it, for dual (gear 1) and single flank (gear 2); each
    inner edge moves by the contact travel ``r_b overlap / 2`` projected on ``y``. 6 deg: half
    of it is more than one step of the coarse gear-1 grid (2.57 deg), so the shifted switch
    cannot share a bracket with the unshifted one."""
    d = math.radians(6.0)
    p, r = gear1
    base, wide = section44_placement(p), section44_placement(p, overlap=d)
    z = p.teeth
    rbd, rbc = z * math.cos(p.alpha_d) / 2, z * math.cos(p.alpha_c) / 2
    assert base.delivery_edge[0] - wide.delivery_edge[0] == pytest.approx(
        rbd * d / 2 * math.cos(base.alpha_w_d), rel=1e-12)
    assert base.suction_edge[0] - wide.suction_edge[0] == pytest.approx(
        rbc * d / 2 * math.cos(base.alpha_w_c), rel=1e-12)
    assert wide.record()["overlap_deg"] == pytest.approx(6.0)
    lo = lateral_openings(r, section44_layout(p, overlap=d))
    M = lo.psi.size
    for gear, area, centre in ((1, r.area1, 0.0), (2, r.area2, -r.geometry.phase)):
        psi_min = _area_minimum(lo.psi, _on_grid(r, area, M), centre)
        a, b = _closing(lo.psi, lo.curves[("delivery", "top"), gear], psi_min + d / 2)
        assert a - TOL_PHASE <= psi_min + d / 2 <= b + TOL_PHASE
        a2, b2 = _opening(lo.psi, lo.curves[("suction", "top"), gear], psi_min - d / 2)
        assert a2 - TOL_PHASE <= psi_min - d / 2 <= b2 + TOL_PHASE
    p, r = gear2
    lo = lateral_openings(r, section44_layout(p, overlap=d))
    M = lo.psi.size
    psi_min = _area_minimum(lo.psi, _on_grid(r, r.area1 + r.area2, M), -0.1)
    a, b = _closing(lo.psi, lo.curves[("delivery", "top"), 1], psi_min + d / 2)
    assert a - TOL_PHASE <= psi_min + d / 2 <= b + TOL_PHASE
    a2, b2 = _opening(lo.psi, lo.curves[("suction", "top"), 2], psi_min - d / 2)
    assert a2 - TOL_PHASE <= psi_min - d / 2 <= b2 + TOL_PHASE
    with pytest.raises(ValueError, match="overlap = -1 deg: allowed 0 <= overlap"):
        section44_placement(p, overlap=math.radians(-1.0))


def test_asymmetric_dual_flank_stepped_edges_switch_each_dc_at_its_minimum():
    """Table 15 z = 14 row (alpha_d != alpha_c, dual flank): DC1 and DC2 switch at
    different edge heights (d* cos(alpha'_d) vs d* cos(alpha'_c)), one per gear side."""
    pair = GearPair(14, -0.0998, 1.5040, 1.6180, D(20.933), D(17.992), 0.3262, 0.2770)
    pl = section44_placement(pair)
    assert pl.contact == "dual"
    assert pl.delivery_edge[0] != pytest.approx(pl.delivery_edge[1], abs=1e-3)
    assert pl.delivery_edge[0] == pytest.approx(pl.suction_edge[1], abs=1e-12)   # mirror
    r = chamber_areas(pair, n_steps=14 * 20)
    lo = lateral_openings(r, section44_layout(pair))
    M = lo.psi.size
    for gear, area, centre in ((1, r.area1, 0.0), (2, r.area2, -r.geometry.phase)):
        psi_min = _area_minimum(lo.psi, _on_grid(r, area, M), centre)
        a, b = _closing(lo.psi, lo.curves[("delivery", "top"), gear], centre)
        assert a - TOL_PHASE <= psi_min <= b + TOL_PHASE
        a2, b2 = _opening(lo.psi, lo.curves[("suction", "top"), gear], centre)
        assert a2 - TOL_PHASE <= psi_min <= b2 + TOL_PHASE


# --- symmetry ----------------------------------------------------------------------------------
def test_symmetric_dual_flank_layout_mirrors_hg_into_lg(gear1):
    """A symmetric dual-flank mesh at -psi is the mirror image (about the line of centres) of
    the mesh at psi; with mirror-symmetric grooves HG1(psi) = LG1(-psi) and, about the DC2
    middle -pi/N, HG2(psi) = LG2(-2 pi/N - psi). Measured 1e-14 (rounding)."""
    p, r = gear1
    lay = section44_layout(p)
    assert lay.parameters["placement"].symmetric
    lo = lateral_openings(r, lay)
    n, z = lo.HG1.shape
    i, k = np.arange(n), np.arange(z)
    tol = 1e-12 * lo.HG1.max()
    np.testing.assert_allclose(lo.HG1, lo.LG1[np.ix_((n - i) % n, (z - k) % z)], rtol=0, atol=tol)
    np.testing.assert_allclose(lo.HG2, lo.LG2[np.ix_((n - i) % n, (z - k - 1) % z)], rtol=0,
                               atol=tol)


def test_single_flank_layout_is_point_symmetric_not_mirror_symmetric():
    """Single flank: switching contacts (a/2 -+ s, +-e) on one line of action; the suction
    groove is the delivery groove turned by pi about the pitch point."""
    p = load_design("gear2")
    lay = section44_layout(p)
    pl = lay.parameters["placement"]
    assert pl.contact == "single" and not pl.symmetric
    a = pl.center_distance
    turned = affinity.rotate(lay.delivery_top, 180.0, origin=(a / 2, 0.0))
    assert shapely.symmetric_difference(turned, lay.suction_top).area < 1e-12
    # Eq 137 at eta = 0: equal distances (gamma_d/2) cos(alpha'_w); eta > 0 separates them
    g = np.pi * np.cos(p.alpha_d)
    assert pl.delivery_edge[0] == pytest.approx(0.5 * g * np.cos(pl.alpha_w_d), rel=1e-12)
    assert pl.suction_edge[0] == pytest.approx(pl.delivery_edge[0], rel=1e-12)
    half = section44_placement(p, eta=0.5)
    e = (half.cr_p - 1) * 0.5
    assert half.delivery_edge[0] == pytest.approx(0.5 * g * (1 + e) * np.cos(half.alpha_w_d))
    assert half.suction_edge[0] == pytest.approx(0.5 * g * (1 - e) * np.cos(half.alpha_w_d))


# --- helical faces (Eq 191) --------------------------------------------------------------------
def test_helical_shift_signs_and_the_spur_limit(gear1):
    """Top plate at psi - Theta/2 (lagging), bottom at psi + Theta/2; Theta -> 0 is the spur
    result (interpolation weight Theta/(2h) ~ 1e-10 times a step change of at most 1.3)."""
    p, r = gear1
    lay = section44_layout(p)
    spur = lateral_openings(r, lay)
    tiny = lateral_openings(r, lay, rotation=1e-9)
    for k in ("HG1", "LG1", "HG2", "LG2"):
        np.testing.assert_allclose(getattr(tiny, k), getattr(spur, k), rtol=0, atol=1e-8)
    n = spur.HG1.shape[0]
    theta = 2 * 3 * 2 * np.pi / n                  # Theta/2 = 3 grid steps: no interpolation
    hel = lateral_openings(r, lay, rotation=theta)
    top = spur.faces["delivery", "top", 1]
    bot = spur.faces["delivery", "bottom", 1]
    np.testing.assert_array_equal(hel.faces["delivery", "top", 1], np.roll(top, 3, axis=0))
    np.testing.assert_array_equal(hel.faces["delivery", "bottom", 1], np.roll(bot, -3, axis=0))
    exact = lateral_openings(r, lay, rotation=theta, method="exact")
    np.testing.assert_array_equal(exact.HG1, hel.HG1)


def test_helical_interpolation_accuracy(ref2):
    """Interpolated against re-evaluated outlines at Ref 2's Theta = 28.976 deg (ERRATA E18):
    the error is O(h^2) except within one step of a Rule 2 deformed/undeformed switch, where
    it is bounded by the jump. Measured 99th percentile: 4.2e-2 (n = 132), 8.8e-3 (264),
    1.9e-3 (528) for openings up to 2.03; max error 0.12 next to a 0.73 jump."""
    p, r = ref2
    lay = section44_layout(p)
    theta = D(28.976)
    a = lateral_openings(r, lay, rotation=theta)
    b = lateral_openings(r, lay, rotation=theta, method="exact")
    err = np.abs(a.faces["delivery", "top", 1] - b.faces["delivery", "top", 1])
    f = a.curves[("delivery", "top"), 1]
    jump = np.max(np.abs(np.diff(np.append(f, f[0]))))
    assert err.max() <= jump
    assert np.quantile(err, 0.99) <= 0.05 * f.max()
    r2 = chamber_areas(p, n_steps=11 * 24)
    a2 = lateral_openings(r2, lay, rotation=theta)
    b2 = lateral_openings(r2, lay, rotation=theta, method="exact")
    err2 = np.abs(a2.faces["delivery", "top", 1] - b2.faces["delivery", "top", 1])
    assert np.quantile(err2, 0.99) <= np.quantile(err, 0.99) / 3.0     # O(h^2): 1/4


def test_full_turn_helix_averages_like_the_axial_average(gear1):
    """Theta = 2 pi: both faces see psi + pi, i.e. the space half a turn away (N = 14 even),
    so the sum over the spaces is the spur one; the revolution mean of every opening equals
    the full-turn axial average (helical_chambers.axial_average) of the spur opening, for
    any Theta (uniform periodic linear interpolation keeps the mean)."""
    p, r = gear1
    lay = section44_layout(p)
    spur = lateral_openings(r, lay)
    full = lateral_openings(r, lay, rotation=2 * np.pi)
    z = p.teeth
    np.testing.assert_allclose(full.HG1, np.roll(spur.HG1, -z // 2, axis=1), rtol=0, atol=1e-12)
    np.testing.assert_allclose(full.HG1.sum(axis=1), spur.HG1.sum(axis=1), rtol=1e-12)
    avg = axial_average(spur.HG1, r.phi, 2 * np.pi)
    np.testing.assert_allclose(full.HG1.mean(axis=0), avg[0], rtol=1e-12)
    odd = lateral_openings(r, lay, rotation=0.7)
    np.testing.assert_allclose(odd.HG1.mean(axis=0), spur.HG1.mean(axis=0), rtol=1e-12)


# --- robustness --------------------------------------------------------------------------------
def test_overlap_of_invalid_and_missing_outlines_is_finite():
    bowtie = Polygon([(0, 0), (2, 2), (2, 0), (0, 2)])             # self-intersecting
    spike = Polygon([(0, 0), (1, 0), (1, 1), (1, 0), (0, 1)])       # degenerate ring
    polys = np.array([bowtie, None, Polygon(), spike, box(0, 0, 1, 1)], dtype=object)
    a = overlap_areas(polys, box(-1, -1, 3, 3))
    assert np.isfinite(a).all() and (a >= 0).all()
    assert a[0] == pytest.approx(2.0) and a[1] == 0.0 and a[2] == 0.0
    assert a[4] == pytest.approx(1.0)

    class Degenerate:                          # a chamber source returning invalid outlines
        phi = 2 * np.pi * np.arange(12) / 12
        teeth = 4

        def dc_polygons(self, which, psi):
            out = np.empty(np.shape(psi), dtype=object)
            out[...] = bowtie
            return out

    lo = lateral_openings(Degenerate(), GrooveLayout.spur(box(1, 0, 3, 3), None))
    assert np.all(lo.HG1 == pytest.approx(2 * 1.0))


def test_backflow_groove_connects_neighbouring_spaces(gear1):
    """HS1_k = per face min(overlap_k, overlap_k+1): a sector across one tooth tip on the
    sealed arc of gear 1 opens while it bridges two spaces."""
    _, r = gear1
    g = r.geometry
    sector = annular_sector((0.0, 0.0), g.root_radius + 0.2, g.outer_radius - 0.05, np.pi,
                            1.2 * np.pi / g.teeth)
    lay = GrooveLayout.spur(None, None, backflow=sector)
    out = backflow_openings(r, lay)
    o = out["O1"] / 2
    np.testing.assert_array_equal(out["HS1"], 2 * np.minimum(o, np.roll(o, -1, axis=1)))
    assert out["HS1"].max() > 0.0 and not out["HS2"].any()
    assert np.all((out["O1"] > 0).sum(axis=1) <= 3)                 # it spans ~1.2 pitches


# --- constructors and shipped layouts ----------------------------------------------------------
def test_figure212_reduces_to_the_section44_rectangle():
    p = load_design("gear1")
    pl = section44_placement(p)
    a = pl.center_distance
    w = pl.delivery_x[1] - pl.delivery_x[0]
    lay = figure212_layout(a, {"distance": pl.delivery_edge[0], "width": w}, outer=pl.outer)
    ref = section44_layout(p)
    assert shapely.symmetric_difference(lay.delivery_top, ref.delivery_top).area < 1e-12
    assert shapely.symmetric_difference(lay.suction_top, ref.suction_top).area < 1e-12
    pt = figure212_layout(a, {"distance": 0.5, "offset": -0.4, "width": 2.0, "tilt": 0.1},
                          symmetry="point", outer=4.0)
    turned = affinity.rotate(pt.delivery_top, 180.0, origin=(a / 2, 0.0))
    assert shapely.symmetric_difference(turned, pt.suction_top).area < 1e-12


def test_polygon_groove_and_layout_mapping():
    p = load_design("gear1")
    sq = [(6, 1), (8, 1), (8, 3), (6, 3)]
    g = polygon_groove(sq)
    assert g.area == pytest.approx(4.0)
    mm = polygon_groove([(x * 2.5, y * 2.5) for x, y in sq], scale=1 / 2.5)
    assert shapely.symmetric_difference(g, mm).area < 1e-12
    lay = layout_from_mapping({"kind": "polygons", "units": "mm",
                               "delivery": [[15, 2.5], [20, 2.5], [20, 7.5], [15, 7.5]],
                               "suction_top": [[15, -2.5], [20, -2.5], [20, -7.5]]}, p)
    assert lay.delivery_bottom.area == pytest.approx(4.0)
    assert lay.suction_bottom.is_empty and lay.suction_top.area == pytest.approx(2.0)
    with pytest.raises(ValueError):
        section44_placement(p, eta=1.5)


@pytest.mark.parametrize("name, design", [("gear1-section8.3", "gear1"),
                                          ("gear2-section8.3", "gear2"),
                                          ("ref2-spur-section4.4", "ref2-spur")])
def test_shipped_layouts_reproduce_their_recorded_numbers(name, design):
    assert name in groove_layout_names()
    p = load_design(design)
    lay = get_groove_layout(name, p)
    ref = resources.files("gearmodel") / "data" / "grooves" / f"{name}.yaml"
    rec = yaml.safe_load(ref.read_text(encoding="utf-8"))["recorded"]
    got = lay.parameters
    for key in ("delivery_edge_mm", "suction_edge_mm", "delivery_x_mm", "suction_x_mm"):
        np.testing.assert_allclose(got[key], rec[key], rtol=0, atol=5e-5)   # 4 decimals
    assert got["outer_mm"] == pytest.approx(rec["outer_mm"], abs=5e-5)
    assert got["cr_p"] == pytest.approx(rec["contact_ratio_primary"], abs=5e-5)
    assert lay.same_faces
    pl = got["placement"]
    assert pl.symmetric == (design != "gear2")          # Section 8.3: only Gear 2 asymmetric
    # dual flank at eta = 0: the edge is d* cos(alpha') (Eq 121)
    if pl.contact == "dual":
        ca = np.cos(p.alpha_d)
        dstar = 0.5 * np.pi * ca * ca / (2 * ca)
        assert pl.delivery_edge[0] == pytest.approx(dstar * np.cos(pl.alpha_w_d), rel=1e-12)


def test_openings_in_square_metres(gear1):
    p, r = gear1
    lo = lateral_openings(r, get_groove_layout("gear1-section8.3", p))
    si = lo.as_dict(p.module)
    np.testing.assert_allclose(si["HG1"], lo.HG1 * p.module ** 2, rtol=1e-15)
    assert set(si) == {"HG1", "LG1", "HG2", "LG2"}


# --- backflow grooves (Section 7.3.2, Table 6 HS) ----------------------------------------------
def test_backflow_sectors_pressurize_the_last_sealed_space_early():
    """A backflow groove from the casing edge onto the sealed arc joins the last sealed space
    to the open one ahead of it before the sealed space's radial passage opens; gear 2's
    groove is the mirror image, so its connection opens half a pitch later (symmetric dual
    flank, Eq 288)."""
    from gearmodel.chambers.table import involute_table
    from gearmodel.ripple import opening_onsets

    p = load_design("ref2-spur")
    t = involute_table(p, n_steps=264, n_jobs=1, center_distance=0.03179, casing_radius=0.01936)
    spec = {"kind": "section4.4", "backflow_sectors": {"lead_deg": 18, "lag_deg": 4,
                                                       "inner": 4.9, "outer": 5.7}}
    lay = layout_from_mapping(spec, p)
    assert lay.backflow_top.equals(lay.backflow_bottom)
    mirror = affinity.scale(lay.backflow_top, -1.0, 1.0, origin=(11.0 / 2, 0.0))
    assert shapely.symmetric_difference(mirror, lay.backflow_top).area < 1e-9
    hs = backflow_openings(t, lay)
    pitch = 2 * np.pi / 11
    on_hs1, on_hv1 = (opening_onsets(t.phi, a)[0] for a in (hs["HS1"], t.openings["HV1"]))
    early = np.mod(on_hv1 - on_hs1, 2 * np.pi)
    assert 0.0 < early < 0.5 * pitch                 # before the radial passage, within a pitch
    on_hs2 = opening_onsets(t.phi, hs["HS2"])[0]
    assert np.mod(on_hs2 - on_hs1, pitch) == pytest.approx(pitch / 2, abs=2 * t.phi[1])


def test_layout_mapping_refuses_a_bad_backflow_groove():
    p = load_design("ref2-spur")
    with pytest.raises(ValueError, match="unknown key"):
        layout_from_mapping({"kind": "section4.4", "backflow_sectors": {"lead": 3}}, p)
    with pytest.raises(ValueError, match="lead_deg"):
        layout_from_mapping({"kind": "section4.4", "backflow_sectors": {"inner": 4, "outer": 5}}, p)
    with pytest.raises(ValueError, match="inner < outer"):
        layout_from_mapping({"kind": "section4.4",
                             "backflow_sectors": {"lead_deg": 10, "inner": 5, "outer": 4}}, p)


def test_a_section44_file_on_a_helical_pair_gets_the_helical_plates():
    """The file kind ``section4.4`` builds the same plates as the simulator's ``section4.4``
    keyword (Figure 102): a spur layout on a helical pump would join a space to both ports."""
    from gearmodel.profiles.helical import helix_rotation

    p = load_design("ref2-helical")
    rot = float(helix_rotation(p.width, p.helix_angle, p.teeth, p.module))
    ref = helical_section44_layout(p, rot)
    got = layout_from_mapping({"kind": "section4.4"}, p)
    for kind in ("delivery", "suction"):
        for face in ("top", "bottom"):
            assert shapely.symmetric_difference(got.groove(kind, face),
                                                ref.groove(kind, face)).area < 1e-12
    assert not got.same_faces
