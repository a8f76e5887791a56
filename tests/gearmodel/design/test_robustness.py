"""Robustness of gearmodel.evaluate over the Table 14 box and far beyond it.

Limiting/conservation content: NaN/inf designs must come back infeasible with a reason, and
every feasible design must satisfy the physical inequalities OF1, OF2 > 0 and CR > 1 that the
constraint set is meant to guarantee. pytest turns RuntimeWarning into errors (pyproject).
"""

from __future__ import annotations

import itertools
import warnings

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from gearmodel import GearPair, evaluate

FIELDS = ("outer_radius", "root_radius", "base_radius_drive", "base_radius_coast", "r_uc_drive",
          "r_uc_coast", "g_drive", "g_coast", "pitch_radius_dual_flank", "contact_ratio",
          "backlash_check", "tip_width", "root_clearance", "mean_flow", "peak_to_peak")

BOX = dict(x=(-3.0, 4.0), ha=(-1.0, 5.0), hb=(-1.0, 5.0), alpha_d=(-0.2, 1.6),
           alpha_c=(-0.2, 1.6), rho_d=(-0.2, 1.5), rho_c=(-0.2, 1.5))
SPECIAL = [0.0, np.nan, np.inf, -np.inf, 1e-300, -1e-300, 1e300, np.pi / 2]


def _column(lo, hi):
    return st.one_of(st.floats(lo, hi, allow_nan=False), st.sampled_from(SPECIAL + [lo, hi]))


design = st.tuples(*(_column(*BOX[k]) for k in BOX))


def _check(z, X):
    X = np.asarray(X, dtype=float)
    with warnings.catch_warnings():
        warnings.simplefilter("error")           # any warning at all is a failure
        ev = evaluate(z, X)
    n = X.shape[0]
    assert ev.F.shape == (n, 2) and ev.G.shape == (n, len(ev.constraint_names))
    assert np.all(np.isfinite(ev.F)) and np.all(np.isfinite(ev.G))
    for k in FIELDS:
        v = getattr(ev, k)
        assert v.shape == (n,) and np.all(np.isfinite(v)), k
    bad_in = ~np.all(np.isfinite(X), axis=1)
    assert not np.any(ev.feasible & bad_in)
    for i in np.nonzero(bad_in)[0]:
        assert ev.reasons(i), i
    f = ev.feasible
    assert np.all(ev.of1[f] > 0) and np.all(ev.of2[f] > 0)
    assert np.all(ev.contact_ratio[f] > 1.0)
    # feasible <=> no reason
    for i in range(n):
        assert bool(ev.feasible[i]) == (not ev.reasons(i))
    return ev


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(z=st.integers(3, 60), rows=st.lists(design, min_size=1, max_size=8))
def test_evaluate_never_fails(z, rows):
    _check(z, rows)


def test_corners_and_degenerate_values():
    corners = np.array(list(itertools.product(*BOX.values())))          # 2^7 box corners
    t14 = np.array(list(itertools.product((-1.0, 2.0), (0.0, 3.0), (0.0, 3.0), (0.0, np.radians(30)),
                                          (0.0, np.radians(30)), (0.0, 0.5), (0.0, 0.5))))
    a = np.radians(20)
    degenerate = np.array([
        [0, 0, 0, 0, 0, 0, 0],                  # all zero
        [0, 1, 1.25, 0, 0, 0.2, 0.2],           # alpha = 0
        [0, 1, 1.25, a, a, 0, 0],               # rho = 0
        [0, 0, 0, a, a, 0.2, 0.2],              # ha = hb = 0
        [0, 1, 1.25, a, a, 0.38, 0.38],         # standard gear, equal angles
        [0, 1, 1.25, np.pi / 2, np.pi / 2, 0.2, 0.2],
        [0, 1, 1.25, a, a, 2.25, 2.25],         # rho = ha + hb
        [np.nan] * 7,
        [np.inf, 1, 1.25, a, a, 0.2, 0.2],
        [0, -np.inf, 1.25, a, a, 0.2, 0.2],
        [0, 1, 1.25, np.nan, a, 0.2, 0.2],
        [0, 1, 1.25, a, a, 0.2, np.nan],
    ])
    for z in (3, 4, 7, 12, 19, 60):
        for X in (corners, t14, degenerate):
            _check(z, X)
    ev = _check(14, degenerate)
    assert ev.feasible[4]                       # the standard 14-tooth gear is feasible
    assert not ev.feasible[7:].any()


def test_nan_design_is_infeasible_with_reason():
    ev = evaluate(14, [[np.nan, 1, 1.25, 0.35, 0.35, 0.2, 0.2]])
    assert not ev.feasible[0]
    assert "non-finite geometry" in ev.reasons(0)


def test_gear_pair_metrics_degenerate_inputs():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for vals in ([0, 0, 0, 0, 0, 0, 0], [np.nan, 1, 1.25, 0.35, 0.35, 0.2, 0.2]):
            m = GearPair(14, *vals, module=2e-3, width=20e-3, center_distance=30e-3).metrics()
            assert not m["feasible"] and m["reasons"]
