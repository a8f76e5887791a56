"""The fast chamber pipeline against the straightforward one it replaced (issue 29).

:func:`gearmodel.chambers.revolution.chamber_areas` builds the deformed DCs only from the middle
of the mesh to their Rule 2 switches, finds the variable areas from per-phase leftovers of the
deformed DCs' sectors and skips the opening probes of the outline walls;
``method="reference"`` (:mod:`gearmodel.chambers.reference`) is today's pipeline. Both must give
the same DCs, Rule 2 flags and switch phases, segment lengths and openings, and the same
variable areas to the golden-file tolerance (the leftover overlays keep the sector's and the
other gear's outlines 1e-12 module units off the DCs' edges).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from gearmodel.chambers import reference
from gearmodel.chambers.cchgp import transverse_chambers
from gearmodel.chambers.placement import ChamberGeometry, _nearest_points
from gearmodel.chambers.revolution import _pair_phases, chamber_areas
from gearmodel.chambers.table import involute_table
from gearmodel.data.design_files import load_design

#: the golden-file tolerance (tests/gearmodel/chambers/test_golden_table.py)
RTOL = 1e-9
#: the DC areas, segments and openings come out of the same polygons
EXACT = 1e-12

EXACT_KEYS = ("area1", "area2", "top", "mid", "bot", "fixed_in", "fixed_out", "total", "hv1",
              "lv1", "hv2", "lv2", "fg", "cl")


def _close(got, want, tol, key):
    got, want = np.asarray(got, dtype=float), np.asarray(want, dtype=float)
    scale = max(float(np.nanmax(np.abs(want))), 1e-300)
    np.testing.assert_array_equal(np.isnan(got), np.isnan(want), err_msg=key)
    np.testing.assert_allclose(got, want, rtol=0, atol=tol * scale, err_msg=key)


def _same_result(fast, ref):
    for key in ("deformed1", "deformed2", "port1", "port2"):
        np.testing.assert_array_equal(getattr(fast, key), getattr(ref, key), err_msg=key)
    for key in EXACT_KEYS:
        _close(getattr(fast, key), getattr(ref, key), EXACT, key)
    for key in ("var_in", "var_out", "cv_sum"):
        _close(getattr(fast, key), getattr(ref, key), RTOL, key)
    for key, val in ref.transitions.items():
        np.testing.assert_allclose(fast.transitions[key], val, rtol=0, atol=1e-12, err_msg=key)
    assert fast.needs_shift == ref.needs_shift


@pytest.mark.parametrize(("design", "steps"), [("ref2-spur", 110), ("ref1", 144)])
def test_fast_chamber_model_matches_the_reference(design, steps):
    p = load_design(design)
    fast = chamber_areas(p, n_steps=steps)
    ref = chamber_areas(p, n_steps=steps, method="reference")
    _same_result(fast, ref)
    # the DC outlines of every space at every step (the deformed ones from the run's cache)
    psi = fast.phi[:, None] + 2.0 * np.pi * np.arange(p.teeth) / p.teeth
    for which in (1, 2):
        a, b = fast.dc_polygons(which, psi[::5]), ref.dc_polygons(which, psi[::5])
        np.testing.assert_allclose(shapely.area(a), shapely.area(b), rtol=0, atol=1e-12)


def test_fast_cchgp_chambers_match_the_reference():
    """The conjugate CCHGP pair (zero-area DCs, repaired polygons) at 96 steps."""
    fast = transverse_chambers(8, math.radians(28.0), n_steps=96).result
    ref = transverse_chambers(8, math.radians(28.0), n_steps=96, method="reference").result
    _same_result(fast, ref)


def test_fast_chambers_of_the_cosine_pair_match_the_reference():
    """The shipped cosine design (Figure 205, z = 10, beta = 1.2) from its outline: repeated
    outline points, a swallowtail cut off at the tip, single flank."""
    from gearmodel.profiles import cosine

    z, beta = 10, 1.2
    g = ChamberGeometry.from_outline(cosine.gear_points(z, beta), z, 2.0 * cosine.pitch_radius(z))
    fast = chamber_areas(None, n_steps=2 * z * 6, geometry=g)
    ref = chamber_areas(None, n_steps=2 * z * 6, geometry=g, method="reference")
    _same_result(fast, ref)


def test_fast_table_matches_the_reference_within_the_golden_tolerance():
    p = load_design("ref2-spur")
    fast = involute_table(p, n_steps=110)
    ref = involute_table(p, n_steps=110, method="reference")
    for group in ("volumes", "rates", "openings", "relabel", "hydraulic", "forces",
                  "tip_profile"):
        for key, val in getattr(ref, group).items():
            _close(getattr(fast, group)[key], val, RTOL, f"{group}.{key}")
    for key in ("var_in", "var_out", "kinematic_flow", "tip1", "tip2"):
        _close(getattr(fast, key), getattr(ref, key), RTOL, key)
    for key, val in ref.outlines.items():
        np.testing.assert_array_equal(fast.outlines[key]["offsets"], val["offsets"])
        np.testing.assert_array_equal(fast.outlines[key]["xy"], val["xy"])


def test_unknown_method_is_refused():
    with pytest.raises(ValueError, match="method must be"):
        chamber_areas(load_design("ref2-spur"), n_steps=22, method="fastest")


@pytest.mark.parametrize("design", ["ref2-spur", "ref1"])
def test_pair_chambers_are_the_straightforward_construction(design):
    """:meth:`ChamberGeometry.evaluate_pair` (chains placed per piece, clipped where needed)
    builds the very polygons of today's construction, bow-tie repairs included."""
    g = ChamberGeometry.from_pair(load_design(design))
    _, _, _, psi, _ = _pair_phases(g, 2 * g.teeth * 8, None)
    new, old = g.evaluate_pair(psi), reference.evaluate_pair(g, psi)
    for key in ("area1", "area2", "valid1", "valid2", "top", "mid", "bot"):
        np.testing.assert_array_equal(new[key], old[key], err_msg=key)
    for key in ("dc1", "dc2"):
        assert [shapely.to_wkb(q) for q in new[key]] == [shapely.to_wkb(q) for q in old[key]]
    one = g.evaluate_pair(psi[::3], which=(2,))
    assert "dc1" not in one
    np.testing.assert_array_equal(one["area2"], old["area2"][::3])


def test_nearest_points_are_those_of_shortest_line():
    """The block-pruned search gives GEOS's shortest line between facing flanks, at any
    relative position of the gears (first nearest pair in order, touching lines included)."""
    g = ChamberGeometry.from_pair(load_design("ref2-spur"))
    psi = np.random.default_rng(29).uniform(-np.pi, np.pi, 400)
    turns, rows = g.turns(psi), np.arange(psi.size)
    for (ta, fa), (tb, fb) in (((0, "drive"), (1, "drive")), ((1, "coast"), (1, "coast"))):
        A = g.placed(turns, 1, rows, g.ring[g._idx(ta, fa)])
        B = g.placed(turns, 2, rows, g.ring[g._idx(tb, fb)])
        want = shapely.get_coordinates(shapely.shortest_line(shapely.linestrings(A),
                                                             shapely.linestrings(B)))
        np.testing.assert_array_equal(_nearest_points(A, B).reshape(-1, 2), want)
    # crossing polylines: the first touching pair
    A = np.array([[[0.0, 0.0], [1.0, 1.0], [2.0, 0.0], [3.0, 1.0]]])
    B = np.array([[[0.0, 1.0], [3.0, 0.0]]])
    want = shapely.get_coordinates(shapely.shortest_line(shapely.linestrings(A[0]),
                                                         shapely.linestrings(B[0])))
    np.testing.assert_array_equal(_nearest_points(A, B).reshape(-1, 2), want)
