"""The fundamental (repeats per revolution) and the dominant harmonic are different things."""

from __future__ import annotations

import numpy as np
import pytest

from gearmodel.kinematics.ripple import fundamental_order, ripple


def test_fundamental_is_the_period_not_the_largest_harmonic():
    # a dual-flank Ref 2 flow at pressure: 2N = 22 repeats per revolution, but the
    # pressurization spikes make the 44th harmonic 2.4 times the 22nd
    th = np.linspace(0.0, 2.0 * np.pi, 4400, endpoint=False)
    q = 20.0 + 0.5 * np.sin(22 * th) + 1.2 * np.sin(44 * th) + 0.3 * np.cos(66 * th)
    r = ripple(q)
    assert r.dominant == 44
    assert r.fundamental == 22


def test_orders_of_a_single_flank_like_signal_and_a_constant():
    th = np.linspace(0.0, 2.0 * np.pi, 2200, endpoint=False)
    q = 1.0 + 0.2 * np.sin(11 * th) + 0.05 * np.sin(33 * th)
    assert ripple(q).fundamental == 11 and ripple(q).dominant == 11
    assert ripple(np.full(100, 3.0)).fundamental == 0
    assert ripple(np.full(100, 3.0)).dominant == 0


def test_round_off_harmonics_do_not_break_the_fundamental():
    th = np.linspace(0.0, 2.0 * np.pi, 2200, endpoint=False)
    rng = np.random.default_rng(1)
    q = 1.0 + 0.2 * np.sin(22 * th) + 1e-9 * rng.standard_normal(th.size)
    assert ripple(q).fundamental == 22
    # a real once-per-revolution component (above the threshold) is a fundamental of 1
    assert ripple(q + 1e-2 * np.sin(th)).fundamental == 1
    # numerical noise off the multiples of 22 at 0.1 % of the largest harmonic is not
    assert ripple(q + 2e-4 * np.sin(7 * th)).fundamental == 22


@pytest.mark.parametrize("orders, expect", [((12, 24, 36), 12), ((10, 15), 5), ((7,), 7)])
def test_fundamental_order_is_the_gcd_of_the_significant_orders(orders, expect):
    h = np.zeros(50)
    for k in orders:
        h[k] = 1.0
    h[1] = 1e-3
    assert fundamental_order(h) == expect
