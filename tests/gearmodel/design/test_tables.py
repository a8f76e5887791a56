"""Tables 15 and 16 of Section 8.1 reproduce from their printed parameters (ERRATA E13-E15).

The printed table values are the reference data; the model computes OF1, OF2, CR and TW.
"""

from __future__ import annotations

import numpy as np
import pytest

from gearmodel import evaluate

D = np.radians
TEETH = (12, 13, 14, 15, 16, 17, 18, 19)

# Table 15 (asymmetric), columns z = 12 ... 19, as printed
T15 = dict(
    ha=(1.3617, 1.4762, 1.5040, 1.5346, 1.5755, 1.5641, 1.5981, 1.6711),
    hb=(1.5147, 1.5771, 1.6180, 1.6542, 1.6649, 1.7346, 1.8106, 1.8016),
    ad=(26.115, 19.777, 20.933, 20.845, 19.54, 21.861, 21.598, 18.699),
    ac=(22.411, 17.134, 17.992, 17.868, 17.97, 19.625, 19.243, 16.708),
    rd=(0.0798, 0.4850, 0.3262, 0.1905, 0.101, 0.0963, 0.2415, 0.2318),
    rc=(0.0699, 0.2225, 0.2770, 0.2483, 0.453, 0.2712, 0.0632, 0.3259),
    x=(-0.2117, -0.0215, -0.0998, -0.1197, -0.1246, -0.2371, -0.2589, -0.1440),
    cr=(1.0817, 1.000, 1.000, 1.000, 1.0099, 1.037, 1.000, 1.000),
    tw=(0.0,) * 8,
    of1=(2.8838, 2.6256, 2.3894, 2.1973, 2.0268, 1.8801, 1.7445, 1.6393),
    of2=(20.8013, 21.7377, 22.4247, 23.2583, 23.993, 24.7453, 25.3673, 26.3182),
)
# Table 16 (symmetric): alpha_c = alpha_d, rho_c = rho_d; E14: "15.469" -> 1.5469,
# "17.212" -> 1.7212, "21.176 4" -> 21.1764
T16 = dict(
    ha=(1.3276, 1.3662, 1.3907, 1.4525, 1.4494, 1.5724, 1.5469, 1.5877),
    hb=(1.4629, 1.4833, 1.5445, 1.5749, 1.6412, 1.6615, 1.7212, 1.7496),
    a=(25.527, 25.140, 25.182, 23.39, 24.637, 19.697, 22.340, 21.468),
    rho=(0.1376, 0.1326, 0.0845, 0.1375, 0.0510, 0.2706, 0.0871, 0.0599),
    x=(-0.2274, -0.2668, -0.313, -0.2668, -0.3738, -0.15667, -0.32528, -0.30784),
    cr=(1.000, 1.000, 1.000, 1.015, 1.000, 1.000, 1.000, 1.000),
    tw=(0.0,) * 8,
    of1=(2.9156, 2.6346, 2.4029, 2.2119, 2.0311, 1.9004, 1.7584, 1.6462),
    of2=(21.1764, 21.8550, 22.6153, 23.4886, 24.0625, 25.1516, 25.6668, 26.4690),
)


def _t15_row(i):
    z = TEETH[i]
    rd, rc = T15["rd"][i], T15["rc"][i]
    if z in (16, 18):                       # E14: rho_d and rho_c swapped in these columns
        rd, rc = rc, rd
    X = [T15["x"][i], T15["ha"][i], T15["hb"][i], D(T15["ad"][i]), D(T15["ac"][i]), rd, rc]
    return z, np.array(X), {k: T15[k][i] for k in ("cr", "tw", "of1", "of2")}


def _t16_row(i):
    a, rho = D(T16["a"][i]), T16["rho"][i]
    X = [T16["x"][i], T16["ha"][i], T16["hb"][i], a, a, rho, rho]
    return TEETH[i], np.array(X), {k: T16[k][i] for k in ("cr", "tw", "of1", "of2")}


ROWS = [("T15", i) for i in range(8)] + [("T16", i) for i in range(8)]
IDS = [f"{t}-z{TEETH[i]}" for t, i in ROWS]

# half a unit in the last printed digit of each parameter (x, ha, hb, alpha_d, alpha_c,
# rho_d, rho_c), from the digits as printed in the tables
def _half_ulp(s):
    s = repr(s)
    dec = len(s.split(".")[1]) if "." in s else 0
    return 0.5 * 10.0 ** (-dec)


def _row(table, i):
    return _t15_row(i) if table == "T15" else _t16_row(i)


def _printed_rounding(table, i):
    if table == "T15":
        src = (T15["x"][i], T15["ha"][i], T15["hb"][i], T15["ad"][i], T15["ac"][i],
               T15["rd"][i], T15["rc"][i])
        h = np.array([_half_ulp(v) for v in src])
        h[3:5] = D(h[3:5])
        return [np.eye(7)[k] * h[k] for k in range(7)]
    src = (T16["x"][i], T16["ha"][i], T16["hb"][i], T16["a"][i], T16["rho"][i])
    h = [_half_ulp(v) for v in src]
    e = np.eye(7)
    # symmetric table: one printed angle and one radius drive both flanks
    return [e[0] * h[0], e[1] * h[1], e[2] * h[2], (e[3] + e[4]) * D(h[3]), (e[5] + e[6]) * h[4]]


@pytest.mark.parametrize("table,i", ROWS, ids=IDS)
def test_objectives_reproduce(table, i):
    z, X, ref = _row(table, i)
    ev = evaluate(z, X[None, :])
    # E15: the printed OF1 [%] and OF2 come back to <= 1e-4 relative; 1e-3 leaves room for
    # the rounding of the printed parameters (their effect on OF1/OF2 is ~1e-5)
    assert ev.of1[0] * 100 == pytest.approx(ref["of1"], rel=1e-3)
    assert ev.of2[0] == pytest.approx(ref["of2"], rel=1e-3)
    # sharper: what E15 claims (observed max 6.9e-5)
    assert abs(ev.of1[0] * 100 / ref["of1"] - 1) < 1.5e-4
    assert abs(ev.of2[0] / ref["of2"] - 1) < 1.5e-4


@pytest.mark.parametrize("table,i", ROWS, ids=IDS)
def test_contact_ratio_and_tip_width_reproduce(table, i):
    z, X, ref = _row(table, i)
    ev = evaluate(z, X[None, :])
    assert ev.undercut_drive[0] and ev.undercut_coast[0]       # E4/E6: all rows undercut
    # CR: 1e-3 absolute, or the linear effect of rounding the printed parameters to their
    # printed digits if larger (Table 16 z = 15 prints alpha = 23.39 deg with two decimals:
    # +-0.005 deg moves CR by +-1.1e-3, and the model gives 1.01603 against 1.015)
    spread = 0.0
    for dX in _printed_rounding(table, i):
        e2 = evaluate(z, np.array([X + dX, X - dX]))
        spread += abs(e2.contact_ratio[0] - e2.contact_ratio[1]) / 2
    assert abs(ev.contact_ratio[0] - ref["cr"]) <= max(1e-3, spread)
    # TW: E15 +-0.003 (the optimiser sat on TW = 0 and the printed parameters are rounded)
    assert ev.tip_width[0] == pytest.approx(ref["tw"], abs=3e-3)


@pytest.mark.parametrize("i", [4, 6], ids=["z16", "z18"])
def test_table15_fillet_swap_is_needed(i):
    """E14: with rho_d/rho_c in the printed order CR misses the printed value by > 0.05."""
    z, X, ref = _t15_row(i)
    X = X.copy()
    X[5], X[6] = X[6], X[5]
    ev = evaluate(z, X[None, :])
    assert abs(ev.contact_ratio[0] - ref["cr"]) > 0.05
