"""The feasible-design sweep of ``benchmarks/bench_feasible_sweep.py`` on 12 designs of
``table15_asymmetric`` (z = 10..15) whose chamber tables ended in a GEOS ``TopologyException``
before the chamber model dropped the gear-overlap faces of its deformed DCs (slow: about a
minute on 2 cores)."""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest

#: teeth, x, ha, hb, alpha_d_deg, alpha_c_deg, rho_d, rho_c: two per tooth count, each of them
#: "side location conflict" or "found non-noded intersection" at 360 steps before the fix;
#: the first of z = 10, 12, 13, 14, 15 has a DC split in two by a tip grazing the other gear's
#: fillet (a multi-part pocket)
DESIGNS = [
    (10, 0.5115160895511508, 0.7861483991146088, 1.048673054203391, 19.576627705246207,
     14.577252734452484, 0.09891745820641518, 0.4617743566632271),
    (10, 0.047282490879297256, 1.0252349115908146, 1.2287468891590834, 26.448228964582086,
     21.282389285042882, 0.47990942373871803, 0.13611664669588208),
    (11, 0.07310046067631797, 1.3736830307754884, 1.4775987176046634, 20.4394018470674,
     16.778969193607626, 0.3401640155605045, 0.29157695089486285),
    (11, 0.07308430261279693, 1.3736830307754884, 1.4775387716896309, 20.4394018470674,
     16.778969193607626, 0.34674466627280476, 0.29157695089486285),
    (12, -0.01161359716206789, 1.050130401737988, 1.0618297224864364, 19.704721374437213,
     17.706658216193315, 0.4714947687461972, 0.3238976555876434),
    (12, 0.7975598284974694, 0.3632449423894286, 1.5432971818372607, 13.183291750028728,
     1.534091094508767, 0.1351748607121408, 0.49394088611006737),
    (13, 0.02845793217420578, 0.6723624235019088, 0.6942099882289767, 15.141285695135592,
     13.680005064234136, 0.1620829557068646, 0.39291846146807075),
    (13, 0.3576441085459068, 1.3774569211521257, 1.5791735994449265, 14.176075607444778,
     10.689007954607497, 0.2884759759555393, 0.10193780776643144),
    (14, 1.7519893199205399, 0.28449363168329, 1.7961105331778526, 19.988988060504198,
     8.800115240737796, 0.44568598736077547, 0.3360738828778267),
    (14, -0.37191600259393454, 0.748060536570847, 1.2634559031575918, 26.036291029304262,
     25.22430290468037, 0.35207593720406294, 0.1943923868238926),
    (15, 0.3582387827336788, 0.8640657244250178, 1.00562116317451, 17.247006213292476,
     14.839185057207942, 0.30023410357534885, 0.39317123079672456),
    (15, 0.44872820089726717, 1.3854105908385617, 1.6650548516771897, 14.38931056508394,
     7.47323892477697, 0.007514702092167633, 0.2972548666652586),
]
_KEYS = ("teeth", "x", "ha", "hb", "alpha_d_deg", "alpha_c_deg", "rho_d", "rho_c")


@pytest.fixture(scope="module")
def bench(repo_root):
    path = repo_root / "benchmarks" / "bench_feasible_sweep.py"
    spec = importlib.util.spec_from_file_location("bench_feasible_sweep", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.slow
def test_formerly_failing_designs_all_build(bench):
    rows = [dict(zip(_KEYS, d)) for d in DESIGNS]
    frame = bench.sweep(rows, steps=360, n_jobs=2, simulate=False)
    reasons = frame.loc[frame["reason"] != "", "reason"].tolist()
    assert not any("TopologyException" in r for r in reasons), reasons
    assert frame["built"].all(), reasons
    # Rule 5: every region of the fluid domain in one control volume, at every step
    assert np.all(frame["conservation"] < 1e-10)
    assert "built: 12 of 12" in bench.summary(frame, simulate=False)


def test_a_failure_is_a_row_not_an_exception(bench):
    """A design the chamber model refuses (3 teeth, root circle past the centre) is a row
    with its stage and reason."""
    row = dict(teeth=3, x=0.0, ha=1.1765, hb=1.7301, alpha_d_deg=22.0, alpha_c_deg=22.0,
               rho_d=0.1384, rho_c=0.1384)
    rec = bench.sweep_one(row, steps=120, simulate=False)
    assert not rec["built"]
    assert rec["status"] in ("size", "prepare", "table")
    assert rec["reason"]
    text = bench.summary(__import__("pandas").DataFrame([rec]), simulate=False)
    assert "built: 0 of 1" in text and "failures: 1" in text
