"""The shipped design files (gearmodel.data.design_files, gearmodel.data.families) load, and the
designs whose numbers the dissertation prints reproduce them from the model.

References: the printed values of Table 2 (Ref 1), Table 3 (Ref 2), Table 4 (Ref 3), Table 18
(Gear 1), Table 19 (Gear 2), the Figure 205 caption and Eqs 49, 50, 56 (cosine rack), with the
readings of ERRATA E16-E20, E25. A printed value is matched to half a unit of its last printed
digit unless the docstring of the test says why a wider band is needed.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from gearmodel import GearPair
from gearmodel.data import (
    FAMILY_MODELS,
    DesignFile,
    load_design,
    parameter_set_names,
    read_design,
)
from gearmodel.errors import InputError

INVOLUTE = ("gear1", "gear2", "ref1", "ref2-spur", "ref2-helical")


def _half_ulp(printed):
    """Half a unit in the last digit of a value printed as ``printed`` (a string)."""
    decimals = len(printed.split(".")[1]) if "." in printed else 0
    return 0.5 * 10.0 ** (-decimals)


def _printed_units(pair):
    """The model's evaluation of ``pair`` in the units of the dissertation tables."""
    m = pair.metrics()
    mm = pair.module * 1e3
    return {
        "module_mm": mm,
        "addendum_radius_mm": m["outer_radius_mu"] * mm,
        "root_radius_mm": m["root_radius_mu"] * mm,
        "contact_ratio": m["contact_ratio"],                 # at the dual-flank pitch radius
        "tip_width_mm": m["tip_width_mu"] * mm,
        "pitch_diameter_mm": 2.0 * m["pitch_radius_dual_flank_mu"] * mm,
        "center_distance_mm": m["center_distance"] * 1e3,
        "root_clearance_mm": m["root_clearance_operating_mu"] * mm,
        "displacement_cc_rev": m["displacement"] * 1e6,
        "backlash_mm": m["backlash"] * 1e3,
        "helix_rotation_deg": math.degrees(m["helix_rotation"]),
        "helix_contact_ratio": m["helix_contact_ratio"],
    }


# (design, quantity, value as printed, table); contact ratios of Gear 1 and Ref 2's profile
# contact ratio are in their own tests below
PRINTED = [
    ("gear1", "addendum_radius_mm", "20.5000", "Table 18"),
    ("gear1", "root_radius_mm", "14.3500", "Table 18"),
    ("gear1", "tip_width_mm", "0.9280", "Table 18"),
    ("gear1", "pitch_diameter_mm", "35.0000", "Table 18"),
    ("gear1", "center_distance_mm", "35.000", "Table 18"),
    ("gear1", "root_clearance_mm", "0.1500", "Table 18"),
    ("gear1", "displacement_cc_rev", "24.8204", "Table 18"),
    ("gear2", "contact_ratio", "1.5667", "Table 19"),        # dual-flank pitch radius (E16)
    ("gear2", "tip_width_mm", "0.4235", "Table 19"),
    ("gear2", "pitch_diameter_mm", "34.6771", "Table 19"),   # the dual-flank one (E16)
    ("gear2", "center_distance_mm", "35.000", "Table 19"),
    ("gear2", "root_clearance_mm", "0.3", "Table 19"),
    ("gear2", "addendum_radius_mm", "20.50", "Table 19"),
    ("gear2", "root_radius_mm", "14.20", "Table 19"),        # r_r = z/2 + x - h_b (E3)
    ("gear2", "backlash_mm", "0.2709", "Table 19"),          # E8
    ("ref1", "addendum_radius_mm", "19.27", "Table 2"),
    ("ref1", "root_radius_mm", "13.33", "Table 2"),
    ("ref1", "center_distance_mm", "33.36", "Table 2"),
    ("ref1", "displacement_cc_rev", "22.2", "Table 2"),
    ("ref2-spur", "addendum_radius_mm", "19.295", "Table 3"),  # "Outer radius"
    ("ref2-spur", "center_distance_mm", "31.79", "Table 3"),
    ("ref2-spur", "pitch_diameter_mm", "31.79", "Table 3"),    # dual flank at 31.79 mm
    ("ref2-spur", "displacement_cc_rev", "22.27", "Table 3"),
    ("ref2-helical", "displacement_cc_rev", "21.40", "Table 3"),  # Eq 157 (E18)
    ("ref2-helical", "helix_rotation_deg", "28.976", "Table 3"),  # transverse module (E18)
]


@pytest.fixture(scope="module")
def evaluated():
    return {name: _printed_units(load_design(name)) for name in INVOLUTE}


@pytest.mark.parametrize("name", parameter_set_names())
def test_every_shipped_design_loads(name):
    data, where = read_design(name)
    assert where == name and data["name"] == name
    assert data["source"].startswith(("Table", "Figure"))
    if data["family"] in FAMILY_MODELS:
        # cosine and CCHGP have their own schema; the involute loader refuses them by family
        model = FAMILY_MODELS[data["family"]](**data)
        assert model.teeth == data["teeth"]
        with pytest.raises(InputError, match=f"family '{data['family']}'"):
            load_design(name)
    else:
        pair = load_design(name)
        assert isinstance(pair, GearPair) and pair.name == name
        assert pair.teeth == data["teeth"]
        assert pair.module == pytest.approx(data["module_mm"] * 1e-3, rel=1e-15)
        assert pair.width == pytest.approx(data["width_mm"] * 1e-3, rel=1e-15)
        metrics = pair.metrics()
        assert metrics["feasible"], metrics["reasons"]


def test_shipped_names_cover_every_file_with_a_schema():
    names = parameter_set_names()
    assert set(INVOLUTE) | {"ref3", "cosine-z10"} <= set(names)
    for name in names:
        family = read_design(name)[0]["family"]
        assert family in FAMILY_MODELS or family in DesignFile.model_fields["family"].annotation.__args__


def test_gear1_file_reads_table18_in_si_and_module_units():
    """Table 18 in mm: module 2.5, addendum 3.0, dedendum 3.15, fillet 0.4 (E16: mm, not a
    coefficient), 20 deg, 35 mm length and centre distance."""
    p = load_design("gear1")
    assert (p.teeth, p.profile_shift) == (14, 0.0)
    assert p.module == pytest.approx(2.5e-3, rel=1e-15)
    assert (p.addendum, p.dedendum) == pytest.approx((3.0 / 2.5, 3.15 / 2.5), rel=1e-15)
    assert (p.rho_d, p.rho_c) == pytest.approx((0.4 / 2.5, 0.4 / 2.5), rel=1e-15)
    assert (p.alpha_d, p.alpha_c) == pytest.approx((math.radians(20),) * 2, rel=1e-15)
    assert (p.width, p.center_distance) == pytest.approx((35e-3, 35e-3), rel=1e-15)


@pytest.mark.parametrize("name, key, printed, table", PRINTED,
                         ids=[f"{t.replace(' ', '')}-{n}-{k}" for n, k, _, t in PRINTED])
def test_printed_table_values_reproduce(evaluated, name, key, printed, table):
    got = evaluated[name][key]
    # half a unit of the last printed digit (+ a rounding-error allowance of 1e-12)
    assert abs(got - float(printed)) <= _half_ulp(printed) + 1e-12, (table, got)


def test_gear1_contact_ratio_table18():
    """Table 18 prints CR = 1.3276; the model gives 1.32772 (1.2e-4 above it, 2.4 half-units
    of the 4th decimal). CR = 2 L1 / gamma_d is limited by the undercut (E6) and L1 grows with
    sqrt(r_uc^2 - r_b^2); r_uc sits only 0.014 module units above the base circle, where a
    shift of r_uc by 29 nm gives the printed value. The band is E15's reproduction level for
    the contact ratio of this design model (Tables 15/16, <= 1e-3)."""
    cr = load_design("gear1").metrics()["contact_ratio"]
    assert abs(cr - 1.3276) <= 1e-3
    assert abs(load_design("gear1").metrics()["contact_ratio_operating"] - cr) < 1e-12  # dual


def test_ref2_helix_contact_ratio_table3():
    """Table 3: total contact ratio 2.019 (helical) minus profile contact ratio 1.134 gives the
    helix part 0.885 +- 1e-3 (both printed to 3 decimals). The profile part itself is E18's
    open item (1.149 with rho = 0.4 mm), so only the difference is compared."""
    got = load_design("ref2-helical").metrics()["helix_contact_ratio"]
    assert abs(got - (2.019 - 1.134)) <= 2 * _half_ulp("2.019")


def test_gear2_module_is_the_unrounded_17_35_over_7_1():
    """Table 19 prints the module as 2.443; the file holds 17.35/7.1 = 2.443662 (E16), which
    the printed digits truncate (E16 says "rounded": rounding gives 2.444). Only the full value
    reproduces the printed dual-flank pitch diameter 34.6771 mm: with 2.443 it is 9.4 um off."""
    p = load_design("gear2")
    assert p.module * 1e3 == pytest.approx(17.35 / 7.1, rel=1e-15)
    assert 0.0 <= p.module * 1e3 - 2.443 < 1e-3
    printed_module = GearPair(**{**p.__dict__, "module": 2.443e-3})
    off = _printed_units(printed_module)["pitch_diameter_mm"] - 34.6771
    assert abs(off) > 100 * _half_ulp("34.6771")


@pytest.mark.parametrize("name, single", [("gear1", False), ("gear2", True), ("ref1", True),
                                          ("ref2-spur", False), ("ref2-helical", False)])
def test_contact_mode_matches_the_tables(name, single):
    """Table 18 'dual-flank', Table 19 'single-flank', Section 2.5: Ref 1 single flank (Eq 68
    has no solution, E20), Ref 2 dual flank."""
    m = load_design(name).metrics()
    assert bool(m["single_flank"]) is single
    if not single:
        assert abs(m["backlash"]) < 1e-9          # at the dual-flank centre distance
    if name == "ref1":
        from gearmodel.meshing.contact import dual_flank_pitch_radius
        p = load_design(name)
        assert not dual_flank_pitch_radius(p.teeth, p.profile_shift, p.alpha_d, p.alpha_c)[1]


# --- Ref 3 (Table 4, CCHGP) ---------------------------------------------------------------------
@pytest.fixture(scope="module")
def ref3():
    data, _ = read_design("ref3")
    return FAMILY_MODELS["cchgp"](**data).metrics()


def test_ref3_ideal_displacement_table4(ref3):
    """Table 4: ideal displacement 18.875 cc/rev with the untruncated tip (E19). The band is
    the effect of the printed axial length 32.0 mm (+-0.05 mm; displacement ~ H) plus half a
    unit of the printed value; the printed addendum radius 18.755 mm (truncated tip) falls
    outside it (E19: 18.735)."""
    tol = 18.875 * 0.05 / 32.0 + _half_ulp("18.875")
    assert abs(ref3["displacement_cc_rev"] - 18.875) <= tol
    assert abs(ref3["displacement_truncated_cc_rev"] - 18.875) > tol


def test_ref3_geometry_table4(ref3):
    """Table 4: pitch radius m_t N / 2 = 16 = journal-bearing centre distance 32.00 / 2 (dual
    flank); CR_helix = 1 at the printed 21.44 deg (E19), i.e. helix rotation 2 pi / N = 45 deg
    (Section 6.3.1: "helix rotation angle 2pi/N (45 deg for this pump)"); +-0.005 deg of the printed angle moves CR_helix by
    H sec^2(beta) dbeta / (pi m_t) = 2.6e-4."""
    assert abs(ref3["pitch_radius_mm"] - 32.00 / 2) <= _half_ulp("32.00") / 2
    beta = math.radians(21.44)
    dcr = 32.0 * math.radians(0.005) / math.cos(beta) ** 2 / (math.pi * 4.0)
    assert abs(ref3["helix_contact_ratio"] - 1.0) <= dcr
    assert abs(ref3["helix_rotation_deg"] - 45.0) <= 45.0 * dcr
    assert abs(ref3["helix_angle_for_continuous_contact_deg"] - 21.44) <= _half_ulp("21.44")
    assert ref3["feasible"] and ref3["reasons"] == []


# --- cosine rack (Figure 205, Eqs 49-57) --------------------------------------------------------
def test_cosine_z10_figure205():
    """Figure 205: z = 10, beta = 1.2. beta_max(10) is the real root of Eq 49 at equality,
    4 beta^3 = N/2 + beta; beta_min the root of Eq 56, printed 1.07278 in Eq 57 and read as
    1.07277 by E25 (the root 1.0727696 is 1.04e-5 from the printed digits, i.e. the printed
    last digit is one too high); the pitch-point pressure angle is Eq 50. 1.2 > beta_max: refused with
    a reason that cites Eq 49."""
    data, _ = read_design("cosine-z10")
    assert (data["teeth"], data["beta"]) == (10, 1.2)
    out = FAMILY_MODELS["cosine"](**data).metrics()
    roots = np.roots([4.0, 0.0, -1.0, -10 / 2])
    beta_max = float(roots[np.abs(roots.imag) < 1e-12].real[0])
    assert out["beta_max"] == pytest.approx(beta_max, abs=1e-9)

    def eq56(b):
        c = np.arccos(-1.0 / (4.0 * b * b))
        return 2.0 * b * b * np.sin(2.0 * np.pi - c) + np.pi - 0.5 * c

    assert out["beta_min"] == pytest.approx(brentq(eq56, 1.0, 1.2, xtol=1e-14), abs=1e-9)
    assert abs(out["beta_min"] - 1.07277) <= _half_ulp("1.07277")        # E25
    assert abs(out["beta_min"] - 1.07278) <= 2 * _half_ulp("1.07278") + 1e-6  # Eq 57 as printed
    assert out["equivalent_pressure_angle_deg"] == pytest.approx(
        math.degrees(math.atan(1.0 / (2.0 * 1.2))), abs=1e-9)
    assert not out["feasible"]
    assert len(out["reasons"]) == 1 and "Eq 49" in out["reasons"][0]
