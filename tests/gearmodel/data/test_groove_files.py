"""The shipped groove-layout files (gearmodel/data/grooves/*.yaml) load, validate and place their
grooves where the dissertation's numbers put them.

The references are computed here from printed design values, not from the model: the root and
addendum radii and centre distances of Tables 3, 18 and 19, the dual-flank edge distance
d* cos(alpha') of Eq 121 (design angles, ERRATA E11) and the single-flank switching contact at
gamma_d / 2 from the pitch point on the operating line of action (Eq 137, Figure 81a). The
``recorded`` block of each file (model output) is checked in tests/gearmodel/grooves.
"""

from __future__ import annotations

import math
from importlib import resources

import numpy as np
import pytest
import shapely
import yaml
from shapely import affinity

from gearmodel.data import load_design, parameter_set_names
from gearmodel.grooves.layouts import get_groove_layout, groove_layout_names

# keys of the layout schema (gearmodel.grooves.layouts.layout_from_mapping docstring)
COMMON = {"name", "source", "design", "kind", "recorded", "backflow_sectors"}
SECTION44 = {"eta", "eta1", "eta2", "contact", "align", "width", "width_mm", "outer", "outer_mm",
             "overlap_deg"}

# printed design data: root radius R_r, addendum radius R_a, centre distance a [mm], module [mm],
# pressure angle [deg], teeth, contact mode (from the table captions / Section 2.5); the
# centre distance is the design file's (the printed one); "d_rr", "d_ra": half a unit of the
# last printed digit of R_r and R_a
PRINTED = {
    # Table 18
    "gear1-section8.3": {"rr": 14.3500, "ra": 20.5000, "d_rr": 5e-5, "d_ra": 5e-5, "a": 35.0,
                         "m": 2.5, "alpha": 20.0, "z": 14, "contact": "dual"},
    # Table 19 (module 17.35/7.1, E16)
    "gear2-section8.3": {"rr": 14.20, "ra": 20.50, "d_rr": 5e-3, "d_ra": 5e-3, "a": 35.0,
                         "m": 17.35 / 7.1, "alpha": 20.0, "z": 14, "contact": "single"},
    # Table 3: root radius m(z/2 + x) - h_d = 2.89 * 5.5 - 3.43 from printed inputs (E3),
    # "outer radius" 19.295
    "ref2-spur-section4.4": {"rr": 2.89 * 5.5 - 3.43, "ra": 19.295, "d_rr": 1e-9, "d_ra": 5e-4,
                             "a": 31.79, "m": 2.89, "alpha": 22.0, "z": 11, "contact": "dual"},
}


def _file(name):
    ref = resources.files("gearmodel") / "data" / "grooves" / f"{name}.yaml"
    return yaml.safe_load(ref.read_text(encoding="utf-8"))


@pytest.fixture(scope="module", params=groove_layout_names())
def shipped(request):
    name = request.param
    data = _file(name)
    pair = load_design(data["design"])
    return name, data, pair, get_groove_layout(name, pair)


def test_every_layout_has_a_printed_reference():
    assert set(groove_layout_names()) == set(PRINTED)


def test_layout_file_keys_and_design(shipped):
    name, data, pair, layout = shipped
    assert data["name"] == name
    assert data["kind"] == "section4.4"
    unknown = set(data) - COMMON - SECTION44
    assert not unknown, f"{name}: keys outside the layout schema: {sorted(unknown)}"
    assert data["design"] in parameter_set_names()
    assert layout.parameters["design"] == data["design"]
    # the contact mode named in the file is the design's, as its table says
    assert data["contact"] == PRINTED[name]["contact"]
    assert bool(pair.metrics()["single_flank"]) is (data["contact"] == "single")
    assert layout.parameters["contact"] == data["contact"]


def test_layout_grooves_are_valid_rectangles(shipped):
    _, _, _, layout = shipped
    assert layout.same_faces                              # spur pumps: both plates alike
    for kind in ("delivery", "suction"):
        g = layout.groove(kind, "top")
        assert g.geom_type == "Polygon" and g.is_valid and not g.is_empty
        x0, y0, x1, y1 = g.bounds
        assert g.area == pytest.approx((x1 - x0) * (y1 - y0), rel=1e-12)   # rectangular
    assert layout.delivery_top.intersection(layout.suction_top).area == 0.0
    assert layout.backflow_top.is_empty


def test_layout_spans_the_printed_radii(shipped):
    """Each groove spans the gap between the root circles (width a - 2 R_r) and reaches the
    height where the addendum circles intersect, sqrt(R_a^2 - (a/2)^2); delivery above the
    line of centres (y > 0), suction below."""
    name, _, pair, layout = shipped
    ref = PRINTED[name]
    mm = pair.module * 1e3
    outer = math.sqrt(ref["ra"] ** 2 - (ref["a"] / 2) ** 2)
    for kind, sign in (("delivery", 1.0), ("suction", -1.0)):
        x0, y0, x1, y1 = (v * mm for v in layout.groove(kind, "top").bounds)
        assert abs((x1 - x0) - (ref["a"] - 2 * ref["rr"])) <= 2 * ref["d_rr"] + 1e-12
        far = y1 if sign > 0 else -y0
        # d(outer) / d(R_a) = R_a / outer
        assert abs(far - outer) <= ref["ra"] / outer * ref["d_ra"] + 1e-12
        assert (y0 if sign > 0 else -y1) > 0.0


def _edge_and_shift(ref):
    """Groove edge distance from the line of centres and the x shift of its centre from the
    pitch point, from the printed data: dual flank Eq 121 at alpha' = alpha (x = 0), single
    flank the drive contact gamma_d / 2 from the pitch point at alpha'_w = arccos(r_b / (a/2))."""
    m, a_deg, z, a = ref["m"], ref["alpha"], ref["z"], ref["a"]
    alpha = math.radians(a_deg)
    if ref["contact"] == "dual":
        dstar = 0.5 * math.pi * m * math.cos(alpha) ** 2 / (2 * math.cos(alpha))   # Eq 121
        return dstar * math.cos(alpha), 0.0
    rb = m * z * math.cos(alpha) / 2
    aw = math.acos(rb / (a / 2))
    half_pitch = 0.5 * math.pi * m * math.cos(alpha)
    return half_pitch * math.cos(aw), half_pitch * math.sin(aw)


def test_layout_edges_follow_section44(shipped):
    """Inner edges at d* cos(alpha') (dual flank, Eq 121) or (gamma_d/2) cos(alpha'_w) (single
    flank, Eq 137); dual-flank grooves are centred on the line of centres' normal through the
    pitch point, single-flank ones shifted by (gamma_d/2) sin(alpha'_w): delivery towards gear
    1, suction towards gear 2. Gear 2 at 35 mm: edge 3.3131 mm, shift 1.4261 mm."""
    name, _, pair, layout = shipped
    ref = PRINTED[name]
    edge, shift = _edge_and_shift(ref)
    mm = pair.module * 1e3
    for kind, sign in (("delivery", 1.0), ("suction", -1.0)):
        x0, y0, x1, y1 = (v * mm for v in layout.groove(kind, "top").bounds)
        near = y0 if sign > 0 else -y1
        assert near == pytest.approx(edge, abs=1e-9)
        centre = 0.5 * (x0 + x1) - ref["a"] / 2
        assert centre == pytest.approx(-sign * shift, abs=1e-9)


def test_layout_symmetry_section83(shipped):
    """Section 8.3: a dual-flank pump uses a groove design symmetric about the line of centres,
    a single-flank one an asymmetric design; for Gear 2 it is point-symmetric about the pitch
    point (the file's comment)."""
    name, _, pair, layout = shipped
    a = pair.center_distance_module_units()
    d, s = layout.delivery_top, layout.suction_top
    mirrored = affinity.scale(d, 1.0, -1.0, origin=(0.0, 0.0))
    turned = affinity.rotate(d, 180.0, origin=(a / 2, 0.0))
    mirror_gap = shapely.symmetric_difference(mirrored, s).area
    turn_gap = shapely.symmetric_difference(turned, s).area
    if PRINTED[name]["contact"] == "dual":
        assert mirror_gap < 1e-12 * s.area
    else:
        assert mirror_gap > 0.1 * s.area and turn_gap < 1e-12 * s.area


def test_layout_follows_the_pair_it_is_built_for():
    """The file holds the rule, not the coordinates: the gear1 layout built for Ref 2 spur is
    Ref 2's own layout (same kind and eta)."""
    own = get_groove_layout("ref2-spur-section4.4", load_design("ref2-spur"))
    other = get_groove_layout("gear1-section8.3", load_design("ref2-spur"))
    assert shapely.symmetric_difference(own.delivery_top, other.delivery_top).area < 1e-12
    assert not np.allclose(other.delivery_top.bounds,
                           get_groove_layout("gear1-section8.3", load_design("gear1"))
                           .delivery_top.bounds)


def test_unknown_layout_name_is_refused_with_the_shipped_names():
    with pytest.raises(ValueError) as exc:
        get_groove_layout("gear9", load_design("gear1"))
    msg = str(exc.value)
    assert "gear9" in msg and "\n" not in msg
    assert all(n in msg for n in groove_layout_names())
