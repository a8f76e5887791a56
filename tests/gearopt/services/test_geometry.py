"""``gearopt.services.geometry.analytic_flow``: the analytical kinematic flow (Eqs 102, 126,
157) in ``m^2 b omega`` units, against the displacements and non-uniformities printed for the
shipped designs: Gear 1 24.8204 cc/rev (Table 18, dual flank); Gear 2 at 35 mm single flank
24.1162 cc/rev and 0.1186 (the Eq 102 values of ERRATA E17); Ref 2 spur 22.27 and helical 21.40
cc/rev (Table 3, E18). ``V = 2 pi q m^2 b``."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearmodel.data.design_files import load_design
from gearopt.services.geometry import analytic_flow


def _cc(pair, q):
    return 2 * math.pi * q * pair.module ** 2 * pair.width * 1e6


@pytest.mark.parametrize("name, single, cc, tol, ptp_over_q", [
    ("gear1", False, 24.8204, 5e-5, None),
    ("gear2", True, 24.1162, 5e-5, 0.1186),
    ("ref2-spur", False, 22.27, 5e-3, None),
    ("ref2-helical", False, 21.40, 5e-3, None),
])
def test_mean_flow_reproduces_the_printed_displacement(name, single, cc, tol, ptp_over_q):
    pair = load_design(name)
    a = pair.center_distance / pair.module
    q, ptp, ang, flow = analytic_flow(pair, a, single, n=2000)
    assert _cc(pair, q) == pytest.approx(cc, abs=tol)
    if ptp_over_q is not None:
        assert ptp / q == pytest.approx(ptp_over_q, abs=5e-5)
    # the sampled pitch agrees with the closed-form mean and peak-to-peak
    assert len(ang) == 2000 and ang[0] == 0.0 and ang[-1] < 2 * math.pi / pair.teeth
    assert np.mean(flow) == pytest.approx(q, rel=1e-7)
    assert flow.max() - flow.min() == pytest.approx(ptp, rel=1e-6)


def test_dual_flank_gear1_is_eq126_and_eq127():
    pair = load_design("gear1")
    q, ptp, _, _ = analytic_flow(pair, 14.0, single=False, n=400)
    pk = math.pi * math.cos(math.radians(20)) / 2             # pi K of Eq 303 (E11)
    assert q == pytest.approx(8.2 ** 2 - 7.0 ** 2 - pk ** 2 / 12, rel=1e-12)
    assert ptp == pytest.approx(pk ** 2 / 4, rel=1e-12)
    # dual flank turns about the dual-flank pitch radius: the centre distance given is unused
    assert analytic_flow(pair, 14.3, single=False, n=400)[0] == q


def test_single_flank_turns_about_half_the_centre_distance():
    """Single flank, the pitch radius is a/2: a larger centre distance lowers the mean flow by
    the change of r_w^2 (Eq 102: Q = r_a^2 - r_w^2 - mean(u^2), u independent of a)."""
    pair = load_design("gear2")
    a = pair.center_distance / pair.module
    q1 = analytic_flow(pair, a, single=True, n=400)[0]
    q2 = analytic_flow(pair, a + 0.02, single=True, n=400)[0]
    assert q1 - q2 == pytest.approx(((a + 0.02) / 2) ** 2 - (a / 2) ** 2, rel=1e-9)
