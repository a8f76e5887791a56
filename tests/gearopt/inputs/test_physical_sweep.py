"""Every derived number is physical (issue 27, "must show" 3): a sweep of random designs over
the whole input box of each family, its edges included. A feasible design has finite numbers
with their physical meaning (a displacement between 0 and the ideal, a contact ratio of at
least 1, radii on the gear); an infeasible one has a reason, and reports no negative
displacement or contact ratio (NaN, with the reason, instead).

The boxes are the design-file schemas' (teeth 3 .. 200 here, the campaign limit; profile
shift -3 .. 5, addendum and dedendum 0 .. 5 modules, pressure angles 0 .. 45 deg, fillets
0 .. 1.5 modules: gearopt.inputs.bounds.BOUND_LIMITS), centre distances from 0.8 to 1.4 times
the pitch diameter (dual flank for half the designs), the cosine beta of its schema and the
CCHGP pressure angle, helix and truncated tip over the whole of theirs.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearmodel import evaluate_pairs
from gearmodel.data.families import CchgpDesign, CosineDesign
from gearopt.inputs.bounds import BOUND_LIMITS, TABLE14_BOUNDS
from gearopt.inputs.design import output_record

N = 2500


def _box(rng, n, lo, hi, edges=0.1):
    """``n`` values in ``[lo, hi]``, a tenth of them exactly on an end."""
    x = lo + (hi - lo) * rng.random(n)
    pick = rng.random(n)
    x = np.where(pick < edges / 2, lo, np.where(pick < edges, hi, x))
    return x


def _involute_box(rng, n, b, symmetric, teeth):
    x = _box(rng, n, *b["x"])
    ha, hb = _box(rng, n, *b["ha"]), _box(rng, n, *b["hb"])
    ad = np.radians(_box(rng, n, *b["alpha_d_deg"]))
    ac = ad if symmetric else np.radians(_box(rng, n, *b["alpha_c_deg"]))
    rd = _box(rng, n, *b["rho_d"])
    rc = rd if symmetric else _box(rng, n, *b["rho_c"])
    return rng.integers(*teeth, n), np.column_stack([x, ha, hb, ad, ac, rd, rc])


@pytest.fixture(scope="module", params=["involute-asymmetric", "involute-symmetric"])
def involute(request):
    """N designs over the whole box (3 .. 200 teeth, edges included; a few feasible) and N
    over Table 14's box (8 .. 30 teeth; 1-3 % feasible), at random centre distances from
    0.8 to 1.4 times the pitch diameter or dual flank."""
    symmetric = request.param == "involute-symmetric"
    rng = np.random.default_rng(28 if symmetric else 27)
    z1, X1 = _involute_box(rng, N, BOUND_LIMITS, symmetric, (3, 201))
    z2, X2 = _involute_box(rng, N, TABLE14_BOUNDS, symmetric, (8, 31))
    teeth, X = np.concatenate([z1, z2]), np.vstack([X1, X2])
    teeth[:50] = 3
    n = teeth.size
    m, width = np.full(n, 2e-3), np.full(n, 20e-3)
    a = np.where(rng.random(n) < 0.5, np.nan, teeth * m * (0.8 + 0.6 * rng.random(n)))
    a[N:] = np.where(rng.random(N) < 0.8, np.nan, a[N:])     # Table 14's: mostly dual flank
    res = evaluate_pairs(teeth, X, module=m, width=width, center_distance=a)
    return res, output_record(res, m), m, width


def test_feasible_involute_designs_are_physical(involute):
    res, rec, m, width = involute
    f = rec["feasible"]
    assert f.sum() >= 20, "the sweep found too few feasible designs to say anything"
    ra, rf = rec["outer_radius"][f], rec["root_radius"][f]
    assert np.all(rf > 0) and np.all(ra > rf)
    # the ideal: both gears sweep at most their tooth annulus per revolution
    ideal = 2 * np.pi * (m[f] / 1e-3) ** 2 * (width[f] / 1e-3) * (ra ** 2 - rf ** 2) / 1e3
    disp = rec["displacement_cc_rev"][f]
    assert np.all(np.isfinite(disp)) and np.all(disp > 0) and np.all(disp < ideal)
    assert np.all(rec["contact_ratio_operating"][f] >= 1.0)
    for key in ("r_uc_drive", "r_uc_coast"):
        assert np.all((rec[key][f] >= rf) & (rec[key][f] <= ra)), key
    assert np.all(rec["tip_width"][f] >= 0.0)
    for key in ("of1", "of2", "tip_width_mm", "backlash_mm", "non_uniformity_operating"):
        assert np.all(np.isfinite(rec[key][f])), key
    assert np.all(rec["of1"][f] > 0) and np.all(rec["of2"][f] > 1)


def test_infeasible_involute_designs_have_a_reason_and_no_absurd_number(involute):
    res, rec, _, _ = involute
    bad = ~rec["feasible"]
    assert bad.sum() > N
    assert all(rec["reasons"][bad]), "an infeasible design without a reason"
    for key in ("displacement_cc_rev", "contact_ratio", "contact_ratio_operating",
                "total_contact_ratio", "non_uniformity_operating"):
        v = rec[key]
        assert not np.any(v < 0), (key, v[v < 0][:5])            # NaN (with the reason) or >= 0
    # a negative displacement of the raw model (-13653 cc/rev at 500 mm in issue 27) is blanked
    raw_negative = res["displacement"] < 0
    assert raw_negative.any() and np.all(np.isnan(rec["displacement_cc_rev"][raw_negative]))
    assert all("no physical displacement" in r for r in rec["reasons"][raw_negative])
    for key in ("of1", "of2"):
        v = rec[key]
        assert not np.any(v >= 1e6), key                    # the optimiser's cap is not shown


def _sweep(model, draw, n=N):
    out = []
    for i in range(n):
        d = model(**draw(i))
        out.append((d, d.metrics()))
    return out


@pytest.mark.parametrize("n, beta_max", [(100, 3.0), pytest.param(2000, 20.0, marks=pytest.mark.slow)])
def test_cosine_designs_are_physical(n, beta_max):
    """The cosine flow integrals take 0.05 s a design below beta = 3 (the feasible ones lie
    there) and 0.7 s near the schema's 20: 100 designs up to 3 in the fast suite, 2000 over
    the whole box in the slow one."""
    rng = np.random.default_rng(7)
    teeth = rng.integers(3, 201, n)
    beta = _box(rng, n, 1e-6, beta_max)

    def draw(i):
        return {"family": "cosine", "teeth": int(teeth[i]), "beta": float(beta[i]),
                "module_mm": 2.0, "width_mm": 20.0}

    n_ok = 0
    for d, m in _sweep(CosineDesign, draw, n):
        if m["feasible"]:
            n_ok += 1
            assert m["root_radius"] > 0 and m["tip_radius"] > m["root_radius"], m
            assert m["displacement_cc_rev"] > 0 and math.isfinite(m["of1"]) and m["of1"] >= 0
            assert m["beta_min"] <= d.beta <= m["beta_max"]
        else:
            assert m["reasons"], m
    assert n_ok > n // 50


def test_cchgp_designs_are_physical():
    """Feasible: the truncated displacement between 0 and the ideal (untruncated) one, the
    tip above the root, a continuous contact; Ref 3's 3-tooth and 89 deg variants of issue 27
    (a truncated 62.97 cc/rev above the ideal 7.72) are infeasible with the tip range."""
    rng = np.random.default_rng(8)
    teeth = rng.integers(3, 201, N)
    alpha = _box(rng, N, 1e-3, 89.999)
    helix = _box(rng, N, 0.0, 79.999)
    ra_scale = _box(rng, N, 0.9, 1.2)

    def draw(i):
        m, z = 4.0, int(teeth[i])
        return {"family": "cchgp", "teeth": z, "transverse_module_mm": m,
                "transverse_pressure_angle_deg": float(alpha[i]), "width_mm": 32.0,
                "helix_angle_deg": float(helix[i]),
                "addendum_radius_mm": float(ra_scale[i] * (m * z / 2 + m))}

    n_ok = 0
    for d, m in _sweep(CchgpDesign, draw):
        if m["feasible"]:
            n_ok += 1
            assert 0 < m["displacement_truncated_cc_rev"] <= m["displacement_cc_rev"] * (1 + 1e-9)
            assert 0 < m["root_radius_mm"] < m["tip_radius_mm"]
            assert d.addendum_radius_mm <= m["tip_radius_mm"] * (1 + 1e-9)
            assert m["helix_contact_ratio"] >= 1 - 1e-3
        else:
            assert m["reasons"] and m["displacement_truncated_cc_rev"] is None, m
    assert n_ok > 20
    ref3 = dict(family="cchgp", teeth=3, transverse_module_mm=4.0,
                transverse_pressure_angle_deg=28.0, width_mm=32.0, helix_angle_deg=21.44,
                addendum_radius_mm=18.755)
    m = CchgpDesign(**ref3).metrics()
    assert not m["feasible"] and "allowed 7.7020" in m["reasons"][0] and "8.7739" in m["reasons"][0]
    m = CchgpDesign(**{**ref3, "teeth": 8, "transverse_pressure_angle_deg": 89.0}).metrics()
    assert not m["feasible"] and "16.0548" in m["reasons"][0]
