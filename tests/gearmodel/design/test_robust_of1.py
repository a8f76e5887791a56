"""Robust OF1 over the centre-distance tolerance (the design studies) against the closed forms of
the kinematic flow: dual flank at the nominal distance (Eqs 126-127), single flank with the
operating pitch radius a/2 beyond it (Eqs 99, 102-104)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearmodel import evaluate
from gearmodel.design.objectives import robust_of1
from gearmodel.kinematics.analytic import non_uniformity
from gearmodel.meshing.contact import backlash

X = np.array([[0.0, 1.0, 1.25, math.radians(20), math.radians(20), 0.38, 0.38],
              [0.2, 1.0, 1.25, math.radians(25), math.radians(18), 0.3, 0.3]])


def test_worst_case_is_single_flank_at_the_far_end():
    ev = evaluate(12, X)
    m, tol = 2e-3, 20e-6
    worst, changed = robust_of1(ev.outer_radius, ev.pitch_radius_dual_flank, 12, X[:, 0],
                                X[:, 3], X[:, 4], tol, m, samples=9)
    a_end = 2 * ev.pitch_radius_dual_flank + tol / m
    expect = non_uniformity(ev.outer_radius, 0.5 * a_end, X[:, 3], X[:, 4], dual_flank=False)
    np.testing.assert_allclose(worst, expect, rtol=1e-12)
    assert changed.all()
    assert np.all(worst > ev.F[:, 0])           # one contact per pitch: a larger ripple
    assert np.all(backlash(a_end, 12, X[:, 0], X[:, 3], X[:, 4]) * m > 3e-6)


def test_a_tolerance_inside_the_dual_flank_band_keeps_the_mode():
    """0.5 um of centre distance opens less than Eq 90's 3 um of backlash: still dual flank,
    and the worst case is the nominal OF1 within the pitch-radius change."""
    ev = evaluate(12, X)
    worst, changed = robust_of1(ev.outer_radius, ev.pitch_radius_dual_flank, 12, X[:, 0],
                                X[:, 3], X[:, 4], 0.5e-6, 2e-3)
    assert not changed.any()
    np.testing.assert_allclose(worst, ev.F[:, 0], rtol=1e-3)
    assert np.all(worst >= ev.F[:, 0])
