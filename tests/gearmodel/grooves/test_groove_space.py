"""The groove design space of Section 8.3: the shipped Section 4.4 layouts are points
of it, its bounds follow from the geometry, and the short-circuit and symmetry measures match
closed forms."""

import math

import numpy as np
import pytest
import shapely
from shapely.geometry import box

from gearmodel.data.design_files import load_design
from gearmodel.grooves import get_groove_layout
from gearmodel.grooves.openings import overlap_areas
from gearmodel.grooves.space import (
    LAND,
    GrooveSpace,
    short_circuit_area,
    symmetry_indices,
)

OPENING = math.radians(60.0)


@pytest.fixture(scope="module", params=["gear1", "gear2"])
def shipped(request):
    pair = load_design(request.param)
    layout = get_groove_layout(f"{request.param}-section8.3", pair)
    return request.param, pair, layout, GrooveSpace.for_pair(pair, OPENING)


def test_section44_layouts_are_points_of_the_space(shipped):
    _, _, layout, space = shipped
    x, exact = space.point_of(layout)
    assert exact
    assert all(v < 0.0 for v in space.margins(x).values())
    rebuilt = space.layout(x)
    for kind in ("delivery", "suction"):
        a, b = rebuilt.groove(kind, "top"), layout.groove(kind, "top")
        # the same rectangle up to the rounding of its corner coordinates
        assert a.symmetric_difference(b).area < 1e-12 * b.area


def test_bounds_follow_from_the_geometry(shipped):
    _, _, layout, space = shipped
    # the outer edge is Section 4.4's: the height where the addendum circles meet
    assert space.outer == pytest.approx(layout.parameters["outer"], rel=1e-12)
    i = space.names.index("delivery_distance")
    assert space.lower[i] == LAND and space.upper[i] == pytest.approx(0.5 * space.outer)
    # the window keeps one module to the shaft bores (0.6 r_f by default)
    rf = layout.parameters["placement"].root_radius
    assert space.window == pytest.approx((0.6 * rf + 1.0, space.center_distance - 0.6 * rf - 1.0))


def test_bushing_margin_is_the_excess_beyond_the_window():
    space = GrooveSpace.create(14.0, 5.74, 8.2, 14, OPENING, shaft_radius=3.0)
    assert space.window == pytest.approx((4.0, 10.0))
    # delivery centred 1.5 right of the pitch point and 6 wide: x in [5.5, 11.5], 1.5 beyond
    # the window; suction centred and 2 wide: x in [6, 8], 2 inside either end
    m = space.margins(np.array([0.5, 1.5, 6.0, 0.5, 0.0, 2.0]))
    assert m["bushing_delivery"] == pytest.approx(11.5 - 10.0)
    assert m["bushing_suction"] == pytest.approx(4.0 - 6.0)


def test_symmetry_indices_closed_form():
    a = 14.0
    space = GrooveSpace.create(a, 5.74, 8.2, 14, OPENING)
    # centred rectangles: mirror and point images at once
    sym = symmetry_indices(space.layout([0.7, 0.0, 2.5, 0.7, 0.0, 2.5]), a)
    assert sym["mirror"] == pytest.approx(0.0, abs=1e-12)
    assert sym["point"] == pytest.approx(0.0, abs=1e-12)
    # point-symmetric offsets c, -c: the mirror image is shifted by 2c, so the Jaccard
    # distance of two equal rectangles is 1 - (w - 2c) / (w + 2c)
    c, w = 0.4, 2.5
    sym = symmetry_indices(space.layout([0.7, c, w, 0.7, -c, w]), a)
    assert sym["point"] == pytest.approx(0.0, abs=1e-12)
    assert sym["mirror"] == pytest.approx(1.0 - (w - 2 * c) / (w + 2 * c), rel=1e-12)
    # mirror-symmetric but off-centre: the point image is the one shifted by 2c
    sym = symmetry_indices(space.layout([0.7, c, w, 0.7, c, w]), a)
    assert sym["mirror"] == pytest.approx(0.0, abs=1e-12)
    assert sym["point"] == pytest.approx(1.0 - (w - 2 * c) / (w + 2 * c), rel=1e-12)


def test_gear2_baseline_is_point_symmetric_not_mirror(shipped):
    name, _, layout, space = shipped
    sym = symmetry_indices(layout, space.center_distance)
    assert sym["point"] == pytest.approx(0.0, abs=1e-9)
    if name == "gear1":
        assert sym["mirror"] == pytest.approx(0.0, abs=1e-9)
    else:
        p = layout.parameters
        c = 0.5 * sum(p["delivery_x"]) - 0.5 * space.center_distance
        w = p["delivery_x"][1] - p["delivery_x"][0]
        assert sym["mirror"] == pytest.approx(1.0 - (w - 2 * abs(c)) / (w + 2 * abs(c)),
                                              rel=1e-9)


def test_short_circuit_area_of_a_space_across_both_grooves():
    a = 14.0
    space = GrooveSpace.create(a, 5.74, 8.2, 14, OPENING)
    layout = space.layout([0.5, 0.0, 2.0, 0.3, 0.0, 2.0])
    # a space spanning y in [-1, 1], 1 wide at the pitch point: 0.5 x 1 in the delivery
    # groove, 0.7 x 1 in the suction groove; the short circuit is the smaller
    spaces = np.array([box(6.5, -1.0, 7.5, 1.0), box(6.5, 0.6, 7.5, 1.0)], dtype=object)
    hg = overlap_areas(spaces, layout.groove("delivery", "top"))
    lg = overlap_areas(spaces, layout.groove("suction", "top"))
    assert hg == pytest.approx([0.5, 0.4]) and lg == pytest.approx([0.7, 0.0])
    assert short_circuit_area(hg[None, :], lg[None, :]) == pytest.approx(0.5)
    assert short_circuit_area(np.zeros((3, 2)), np.ones((3, 2))) == 0.0
    with pytest.raises(ValueError, match="differ"):
        short_circuit_area(np.zeros((3, 2)), np.zeros((2, 3)))


def test_mirror_and_point_spaces_have_three_variables_per_face():
    mirror = GrooveSpace.create(14.0, 5.74, 8.2, 14, OPENING, symmetry="mirror")
    point = GrooveSpace.create(14.0, 5.74, 8.2, 14, OPENING, symmetry="point",
                               faces="separate", backflow=True)
    assert mirror.names == ("delivery_distance", "delivery_offset", "delivery_width")
    assert len(point.names) == 8 and point.names[-2:] == ("backflow_lead", "backflow_depth")
    lay = point.layout(np.r_[0.7, 0.4, 2.0, 0.8, -0.3, 2.2, 0.2, 1.0])
    assert symmetry_indices(lay, 14.0, "top")["point"] == pytest.approx(0.0, abs=1e-12)
    assert symmetry_indices(lay, 14.0, "bottom")["point"] == pytest.approx(0.0, abs=1e-12)
    assert not lay.backflow_top.is_empty
    with pytest.raises(ValueError, match="symmetry"):
        GrooveSpace.create(14.0, 5.74, 8.2, 14, OPENING, symmetry="left")
    with pytest.raises(ValueError, match="6 variables"):
        GrooveSpace.create(14.0, 5.74, 8.2, 14, OPENING).layout([1.0, 2.0])


def test_delivery_notch_area_is_the_curved_triangle():
    from gearmodel.grooves.space import delivery_notch

    a, edge, ro = 14.0, math.radians(60.0), 8.2
    L, w = 0.3, 1.2
    notch = delivery_notch(a, edge, L, w, ro, n_arc=4000)
    # int_0^L (ro^2 - r_in^2) / 2 dtheta with r_in = ro - w (1 - theta / L)
    exact = 0.5 * L * (ro * w - w * w / 3.0)
    assert notch.area == pytest.approx(2.0 * exact, rel=1e-6)
    # both gears, on the delivery side, mirror images about x = a/2, beyond the casing edge
    parts = sorted(shapely.get_parts(notch), key=lambda p: p.centroid.x)
    assert len(parts) == 2 and all(p.centroid.y > 0.0 for p in parts)
    assert parts[0].centroid.x == pytest.approx(a - parts[1].centroid.x, rel=1e-9)
    ang = math.atan2(parts[0].centroid.y, parts[0].centroid.x)
    assert edge < ang < edge + L
    with pytest.raises(ValueError, match="notch"):
        delivery_notch(a, edge, 0.3, 9.0, ro)


def test_notch_space_adds_two_variables_to_the_delivery_groove():
    space = GrooveSpace.create(14.0, 5.74, 8.2, 14, OPENING, notch=True)
    assert space.names[-2:] == ("notch_length", "notch_width")
    x = np.r_[0.7, 0.0, 2.5, 0.7, 0.0, 2.5, 0.2, 1.0]
    lay = space.layout(x)
    plain = GrooveSpace.create(14.0, 5.74, 8.2, 14, OPENING).layout(x[:6])
    extra = lay.delivery_top.area - plain.delivery_top.area
    assert extra == pytest.approx(2 * 0.5 * 0.2 * (8.2 * 1.0 - 1.0 / 3.0), rel=1e-2)
    assert lay.suction_top.equals(plain.suction_top)
