"""The chamber pipeline's shortcuts (issue 29) against numbers it does not compute itself.

:func:`gearmodel.chambers.revolution.chamber_areas` builds the deformed DCs only from the
middle of the mesh to their Rule 2 switches, keeps them in the result's cache for
:meth:`~gearmodel.chambers.results.ChamberResult.dc_polygons`, finds the variable areas from
per-phase leftovers of the deformed DCs' sectors and places the chains of
:meth:`~gearmodel.chambers.placement.ChamberGeometry.evaluate_pair` per piece. Here: Rule 5
(the control volumes fill the casing discs less the gears, an area found by an overlay of its
own), the cached outlines against outlines built afresh, the pair chambers against the gear
polygons, and the nearest-point search against GEOS's shortest line. The shipped tables are
held by the golden file (``test_golden_table.py``), the flows by the analytical Bonacini flow
(``test_chambers.py``, ``test_cchgp_chambers.py``).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import shapely

from gearmodel.chambers.placement import ChamberGeometry
from gearmodel.chambers.polylines import nearest_points
from gearmodel.chambers.revolution import _pair_phases, chamber_areas
from gearmodel.data.design_files import load_design
from gearmodel.numerics import wrap_angle

#: Rule 5 on the golden-file scale (measured 2e-14 for both designs, 2.6e-8 for the cosine pair
#: against the acceptance criterion 1e-6 of ``test_chambers.py``)
RULE5 = 1e-9
#: areas of the same polygons built twice (measured below 1e-13 of the largest DC area)
EXACT = 1e-12


def _scaled(got, want, tol, what):
    got, want = np.asarray(got, dtype=float), np.asarray(want, dtype=float)
    scale = max(float(np.nanmax(np.abs(want))), 1e-300)
    np.testing.assert_allclose(got, want, rtol=0, atol=tol * scale, err_msg=what)


def _outlines_match_areas(r):
    """The pair-0 DC outlines at every step (the deformed ones from the run's cache) are those
    built afresh without the cache and have the areas of :attr:`area1` / :attr:`area2`.

    Not at a step on a Rule 2 transition: :meth:`ChamberResult.deformed_at` takes the DC as
    deformed strictly between the transitions, and the wrapped grid angle may land an ulp
    inside one of them (Ref 1 at 144 steps: step 131, ``phi = -0.5672320068981556`` against
    ``-0.5672320068981573``), where the outline is the deformed DC and the area the undeformed
    one."""
    fresh = dataclasses.replace(r, cache=None)
    for which in (1, 2):
        area = getattr(r, f"area{which}")[:, 0]
        cached = shapely.area(r.dc_polygons(which, r.phi))
        _scaled(shapely.area(fresh.dc_polygons(which, r.phi)), cached, EXACT, f"dc{which} fresh")
        ends = np.asarray(r.transitions[f"dc{which}"])
        off = np.abs(wrap_angle(r.phi)[:, None] - ends).min(axis=1) > 1e-9
        assert off.sum() >= r.phi.size - 2
        _scaled(cached[off], area[off], EXACT, f"dc{which} cached")
        assert np.all(area <= getattr(r, f"undeformed{which}") * (1 + 1e-9))      # Rule 2


@pytest.mark.parametrize(("design", "steps"), [("ref2-spur", 110), ("ref1", 144)])
def test_chamber_model_conserves_area_and_reuses_its_chambers(design, steps):
    r = chamber_areas(load_design(design), n_steps=steps)
    assert r.conservation_error < RULE5
    assert np.all(np.isfinite(r.var_in)) and np.all(np.isfinite(r.var_out))
    assert r.var_in.min() >= 0.0 and r.var_out.min() >= 0.0
    _outlines_match_areas(r)


def test_chambers_of_the_cosine_pair_conserve_area():
    """The shipped cosine design (Figure 205, z = 10, beta = 1.2) from its outline: repeated
    outline points, a swallowtail cut off at the tip, single flank."""
    from gearmodel.profiles import cosine

    z, beta = 10, 1.2
    g = ChamberGeometry.from_outline(cosine.gear_points(z, beta), z, 2.0 * cosine.pitch_radius(z))
    r = chamber_areas(None, n_steps=2 * z * 6, geometry=g)
    assert r.conservation_error < 1e-6
    assert np.all(np.isfinite(r.var_in)) and np.all(np.isfinite(r.var_out))
    _outlines_match_areas(r)


@pytest.mark.parametrize("design", ["ref2-spur", "ref1"])
def test_pair_chambers_lie_between_the_gears(design):
    """:meth:`ChamberGeometry.evaluate_pair` (chains placed per piece, clipped where needed):
    the DCs that can be formed are valid polygons of the returned areas, outside both gears and
    apart from each other; building one DC only gives the same polygons."""
    g = ChamberGeometry.from_pair(load_design(design))
    _, _, _, psi, _ = _pair_phases(g, 2 * g.teeth * 8, None)
    ev = g.evaluate_pair(psi)
    gears = (shapely.polygons(g.gear1(psi)), shapely.polygons(g.gear2(psi)))
    both = ev["valid1"] & ev["valid2"]
    assert both.sum() > psi.size // 2
    for which in (1, 2):
        ok = ev[f"valid{which}"]
        dc = ev[f"dc{which}"][ok]
        assert shapely.is_valid(dc).all()
        np.testing.assert_array_equal(shapely.area(dc), ev[f"area{which}"][ok])
        for gear in gears:
            inside = shapely.area(shapely.intersection(dc, gear[ok]))
            assert inside.max() < EXACT * ev[f"area{which}"].max()
    overlap = shapely.area(shapely.intersection(ev["dc1"][both], ev["dc2"][both]))
    assert overlap.max() < EXACT * ev["area1"].max()
    one = g.evaluate_pair(psi[::3], which=(2,))
    assert "dc1" not in one and "area1" not in one
    np.testing.assert_array_equal(one["area2"], ev["area2"][::3])
    assert all(a.equals_exact(b, 0.0) for a, b in zip(one["dc2"], ev["dc2"][::3]))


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
        np.testing.assert_array_equal(nearest_points(A, B).reshape(-1, 2), want)
    # crossing polylines: the first touching pair
    A = np.array([[[0.0, 0.0], [1.0, 1.0], [2.0, 0.0], [3.0, 1.0]]])
    B = np.array([[[0.0, 1.0], [3.0, 0.0]]])
    want = shapely.get_coordinates(shapely.shortest_line(shapely.linestrings(A[0]),
                                                         shapely.linestrings(B[0])))
    np.testing.assert_array_equal(nearest_points(A, B).reshape(-1, 2), want)
