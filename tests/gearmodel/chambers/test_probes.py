"""The compiled shortcuts of the chamber model (issue 29) against what they replace: point
location against ``shapely.contains_xy``, the arc-length location against
``shapely.line_locate_point``, the clipping to outlines cut down to the teeth near the mesh
against the whole outlines, the rectangle clips of rings cut down to the vertices the clip
needs against the whole rings, the vectorized overlap areas of the interlocking phase against
``shapely.affinity`` and the half-turn symmetry of a symmetric dual-flank pump against the
model run without it."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import shapely

import gearmodel.chambers.revolution as revolution
from gearmodel.chambers.placement import ChamberGeometry
from gearmodel.chambers.polylines import (
    clip_to_domain,
    line_locate,
    nearest_points,
    placed_near_rect,
)
from gearmodel.chambers.probes import in_outline, locate, outline_index, polygon_index
from gearmodel.chambers.symmetry import half_turn_shift, half_turn_steps
from gearmodel.data.design_files import load_design
from gearmodel.profiles.outline import _overlap_areas

#: a result array of the half-turn path against the plain one, on the golden-file scale
#: (``test_golden_table.py``); measured 2e-13 (the located neighbour changes differ by
#: rounding at most one bisection step, 6e-10 module units of the openings)
HALF_TURN = 1e-9


@pytest.fixture(scope="module")
def ref2():
    return ChamberGeometry.from_pair(load_design("ref2-spur"))


def _points(n=20000, seed=3):
    return np.random.default_rng(seed).uniform([-8.0, -8.0], [22.0, 8.0], (n, 2))


def test_locate_is_contains_xy(ref2):
    """The last area holding each point (holes and multi-part areas too), with one area
    left out per point."""
    g = ref2
    ring = shapely.Point(3.0, 0.0).buffer(1.0).difference(shapely.Point(3.0, 0.0).buffer(0.5))
    areas = [shapely.polygons(g.gear1(0.1)), shapely.polygons(g.gear2(0.1)),
             shapely.MultiPolygon([ring, shapely.box(10.0, 0.0, 11.0, 1.0)]), None,
             shapely.Polygon()]
    q = _points()
    skip = np.random.default_rng(4).integers(-1, len(areas), len(q))
    want = np.full(len(q), -1)
    for j, area in enumerate(areas):
        if area is not None:
            want[shapely.contains_xy(area, q[:, 0], q[:, 1]) & (skip != j)] = j
    np.testing.assert_array_equal(locate(polygon_index(areas), q, skip), want)


@pytest.mark.parametrize(("which", "psi"), [(1, 0.1), (2, 0.1), (2, -0.3)])
def test_placed_outline_is_contains_xy(ref2, which, psi):
    """The gear outline indexed once in its own frame by polar angle and placed at a pair
    phase holds the points the placed polygon holds."""
    g = ref2
    q = _points()
    got = np.array([_in(g.gear_index(which, psi), p) for p in q[:2000]])
    poly = shapely.polygons((g.gear1 if which == 1 else g.gear2)(psi))
    np.testing.assert_array_equal(got, shapely.contains_xy(poly, q[:2000, 0], q[:2000, 1]))
    box = shapely.box(1.0, 1.0, 3.0, 2.0)
    index = outline_index(shapely.get_coordinates(box.exterior)[:-1])
    np.testing.assert_array_equal([_in(index, p) for p in q[:2000]],
                                  shapely.contains_xy(box, q[:2000, 0], q[:2000, 1]))


def _in(index, p):
    return in_outline(float(p[0]), float(p[1]), *index)


def test_line_locate_is_geos(ref2):
    """The arc-length location of the segment end points (and of points off the line) is
    GEOS's, bit for bit."""
    g = ref2
    psi = np.random.default_rng(7).uniform(-np.pi, np.pi, 2000)
    turns, rows = g.turns(psi), np.arange(psi.size)
    A = g.placed(turns, 1, rows, g.ring[g._idx(0, "drive")])
    B = g.placed(turns, 2, rows, g.ring[g._idx(1, "drive")])
    pts = nearest_points(A, B)
    off = pts[:, 1] + np.random.default_rng(1).normal(0.0, 0.05, (psi.size, 2))
    for X, p in ((A, pts[:, 0]), (B, pts[:, 1]), (B, off)):
        p = np.ascontiguousarray(p)
        want = shapely.line_locate_point(shapely.linestrings(X), shapely.points(p))
        np.testing.assert_array_equal(line_locate(X, p), want)


def test_clipping_to_cut_outlines_is_the_same(ref2):
    """The pair chambers clipped to the outlines cut down to the teeth near the mesh are those
    clipped to the whole outlines, vertex for vertex (the overlays' hairline parts too)."""
    g = ref2
    psi = np.linspace(-0.55, 0.55, 23)
    turns = g.turns(psi)
    segs = g.pair_segments(psi, turns)
    dcs = g._rings(turns, g.s_ring[:-1], [segs["top"]["p1"], (1, segs["top"]["t1"],
                                                                 segs["mid"]["t1"]),
                                           segs["mid"]["p1"], segs["mid"]["p2"],
                                           (2, segs["mid"]["t2"], segs["top"]["t2"]),
                                           segs["top"]["p2"]])[0]
    rows = np.nonzero(shapely.is_valid(dcs))[0]
    exact = g._clip_outlines[True]
    whole = [(which, ring, None) for which, ring, _ in exact]
    cut = clip_to_domain(g, dcs[rows], turns, rows, exact)
    full = clip_to_domain(g, dcs[rows], turns, rows, whole)
    assert all(a.equals_exact(b, 0.0) for a, b in zip(cut, full))


def _rects(rng, n, centre, size):
    """``n`` random rectangles (xmin, ymin, xmax, ymax) about ``centre`` of sides up to
    ``size``."""
    c = centre + rng.uniform(-1.0, 1.0, (n, 2)) * size
    h = rng.uniform(1e-3, 1.0, (n, 2)) * size
    return np.column_stack([c - h, c + h])


@pytest.mark.parametrize("which", [1, 2])
def test_rectangle_clips_of_the_reduced_rings_are_the_same(ref2, which):
    """The rings placed with only the vertices a rectangle clip needs
    (:func:`placed_near_rect`) clip to the polygons of the whole placed rings, vertex for
    vertex: the gear outline, its addendum outline and the cut outline of
    :func:`clip_to_domain`, for rectangles in the mesh, across a tooth, inside the gear body
    (the clip is the rectangle), beyond the gear (empty) and around the whole gear."""
    g = ref2
    rng = np.random.default_rng(7)
    psi = rng.uniform(-0.7, 0.7, 60)
    turns = g.turns(psi)
    rows = np.arange(psi.size)
    c, s = (turns[0], turns[1]) if which == 1 else (turns[2], turns[3])
    x0 = 0.0 if which == 1 else g.center_distance
    centre = np.array([0.5 * g.center_distance, 0.0])
    rects = np.vstack([_rects(rng, 20, centre, 1.0), _rects(rng, 20, centre, 4.0),
                       _rects(rng, 10, np.array([x0, 0.0]), 2.0),
                       _rects(rng, 5, np.array([x0, 0.0]), 30.0),
                       np.tile([x0 - 50.0, -50.0, x0 + 50.0, 50.0], (5, 1))])
    cut = g._clip_outlines[True][2][2][0]
    for ring in (g.ring, g.addendum_coords(), cut):
        whole = shapely.polygons(g.placed(turns, which, rows, ring))
        fewer = placed_near_rect(ring, c, s, x0, rects)
        assert shapely.get_num_coordinates(fewer).sum() < shapely.get_num_coordinates(whole).sum()
        for a, b, r in zip(whole, fewer, rects):
            want, got = shapely.clip_by_rect(a, *r), shapely.clip_by_rect(b, *r)
            assert got.geom_type == want.geom_type
            np.testing.assert_array_equal(shapely.get_coordinates(got),
                                          shapely.get_coordinates(want))


def test_vectorized_overlap_areas_are_those_of_the_placed_polygons(ref2):
    """The overlap areas of the interlocking-phase search
    (:func:`gearmodel.profiles.outline._overlap_areas`: all phases at once, gear 2 clipped to
    the lens box) are those of the reflected gear rotated and moved by
    ``shapely.affinity`` and overlaid whole, bit for bit."""
    from shapely import affinity
    from shapely.geometry import Polygon, box

    g = ref2
    a, ra = g.center_distance, g.outer_radius
    bounds = (a - ra - 1e-9, -ra, ra + 1e-9, ra)
    g1 = Polygon(g.ring).intersection(box(*bounds))
    base = Polygon(-g.ring)
    phases = np.concatenate([np.linspace(0.0, 2.0 * np.pi / g.teeth, 24),
                             g.phase + np.linspace(-1e-5, 1e-5, 9)])
    got = _overlap_areas(g1, shapely.get_coordinates(base.exterior), a, bounds, phases)
    want = [g1.intersection(affinity.translate(affinity.rotate(
        base, p, origin=(0.0, 0.0), use_radians=True), a, 0.0)).area for p in phases]
    np.testing.assert_array_equal(got, want)


def test_half_turn_steps_pair_up():
    """Every step of a pitch is the image of its partner's, and the partner's partner is the
    step itself."""
    partner, pairs, canonical = half_turn_steps(132, 1452, 66)
    np.testing.assert_array_equal(partner[partner], np.arange(132))
    assert canonical.sum() == 67 and np.all(pairs < 11)


def test_half_turn_path_gives_the_plain_model(monkeypatch):
    """Ref 2 spur (dual flank, gear-2 phase pi/N on a grid of 2N-multiple steps): the model
    with the half-turn symmetry gives the arrays of the model without it."""
    p = load_design("ref2-spur")
    g = ChamberGeometry.from_pair(p)
    assert half_turn_shift(g, 110) == 5
    fast = revolution.chamber_areas(p, n_steps=110, geometry=g)
    monkeypatch.setattr(revolution, "half_turn_shift", lambda geometry, n: None)
    plain = revolution.chamber_areas(p, n_steps=110, geometry=g)
    for f in dataclasses.fields(fast):
        a, b = getattr(fast, f.name), getattr(plain, f.name)
        if isinstance(a, np.ndarray) and a.dtype.kind == "f":
            scale = max(float(np.nanmax(np.abs(b))), 1e-300)
            np.testing.assert_allclose(a, b, rtol=0, atol=HALF_TURN * scale, err_msg=f.name)
        elif isinstance(a, np.ndarray):
            np.testing.assert_array_equal(a, b, err_msg=f.name)
    np.testing.assert_allclose(fast.transitions["dc2_switch"], plain.transitions["dc2_switch"],
                               rtol=0, atol=1e-11)
