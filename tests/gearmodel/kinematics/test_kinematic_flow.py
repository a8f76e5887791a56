"""Kinematic flow of involute pumps (Chapter 4: Eqs 98-104, 120-127, 157; ERRATA E11, E21, E22)."""

from __future__ import annotations

import numpy as np
import pytest

from gearmodel import evaluate
from gearmodel.design.objectives import pump_volume
from gearmodel.kinematics.analytic import (
    flow_over_pitch,
    flow_peak_to_peak,
    helical_flow_offset,
    mean_flow,
)

D = np.radians
N = 200_000     # samples per pitch: midpoint averaging error ~ (pitch/N)^2 << 1e-6


def _cases():
    rng = np.random.default_rng(7)
    out = []
    for _ in range(8):
        z = int(rng.integers(8, 25))
        ad, ac = rng.uniform(D(10), D(40)), rng.uniform(D(10), D(40))
        rp = z / 2 + rng.uniform(-0.2, 0.3)
        ra = rp + rng.uniform(0.9, 1.6)
        out.append((z, ad, ac, rp, ra))
    out.append((12, D(45), D(15), 16 / 2.5 * 1.0, 18.5 / 2.5))     # Figure 75-like asymmetry
    return out


@pytest.mark.parametrize("dual", [True, False], ids=["dual", "single"])
@pytest.mark.parametrize("case", _cases())
def test_flow_over_pitch_mean_ripple_max(case, dual):
    z, ad, ac, rp, ra = case
    ang, q = flow_over_pitch(ra, rp, ad, ac, z, dual_flank=dual, n=N)
    assert ang[-1] < 2 * np.pi / z and ang[1] - ang[0] == pytest.approx(2 * np.pi / z / N)
    # the samples are equally spaced over one period: their mean is the time average
    assert q.mean() == pytest.approx(mean_flow(ra, rp, ad, ac, dual), rel=1e-6)   # Eq 126/102
    d = (0.5 * np.pi * np.cos(ad) * np.cos(ac) / (np.cos(ad) + np.cos(ac)) if dual
         else 0.5 * np.pi * np.cos(ad))
    # Eq 103: maximum at u = 0; sampling misses it by at most (r_b dtheta)^2 ~ 1e-12
    assert q.max() == pytest.approx(ra ** 2 - rp ** 2, abs=1e-9)
    # Eq 127 (dual, closed form written here) / Eq 104 (single): delta = d^2. The samples
    # straddle the jump u = d -> -d, so |u| reaches d only to within one step r_b dtheta:
    # tolerance 2 d r_b dtheta (~1e-5 relative at N = 2e5)
    step = z / 2 * max(np.cos(ad), np.cos(ac)) * 2 * np.pi / z / N
    assert q.max() - q.min() == pytest.approx(d * d, abs=2 * d * step)
    assert q.max() - q.min() <= d * d + 1e-12
    assert flow_peak_to_peak(ad, ac, dual) == pytest.approx(d * d, rel=1e-14)


@pytest.mark.parametrize("a_deg", [14.5, 20.0, 25.0, 31.0])
def test_symmetric_reduces_to_bonacini(a_deg):
    a = D(a_deg)
    ra, rp = 8.3, 7.0
    gamma = np.pi * np.cos(a)                                       # Eq 116, m = 1
    # Eq 102/104 dual flank with the u range +-gamma/4 (Eq 100)
    assert mean_flow(ra, rp, a, a, True) == pytest.approx(ra ** 2 - rp ** 2 - gamma ** 2 / 48, rel=1e-14)
    assert flow_peak_to_peak(a, a, True) == pytest.approx(gamma ** 2 / 16, rel=1e-14)
    # single flank, +-gamma/2 (Eq 99)
    assert mean_flow(ra, rp, a, a, False) == pytest.approx(ra ** 2 - rp ** 2 - gamma ** 2 / 12, rel=1e-14)
    assert flow_peak_to_peak(a, a, False) == pytest.approx(gamma ** 2 / 4, rel=1e-14)
    # and single flank only depends on the drive angle
    assert mean_flow(ra, rp, a, D(5), False) == pytest.approx(mean_flow(ra, rp, a, a, False), rel=1e-14)


@pytest.mark.parametrize("case", _cases())
def test_dual_flank_has_one_coast_and_one_drive_interval_per_pitch(case):
    z, ad, ac, rp, ra = case
    n = 20_000
    ang, q = flow_over_pitch(ra, rp, ad, ac, z, dual_flank=True, n=n)
    d = 0.5 * np.pi * np.cos(ad) * np.cos(ac) / (np.cos(ad) + np.cos(ac))
    u2 = ra ** 2 - rp ** 2 - q                       # u^2 from Bonacini (E21)
    # switching instants: u jumps from +d* to -d*, i.e. u^2 passes through d*^2 with a cusp
    # minimum of Q; on a periodic signal count the local maxima of u^2 (= minima of Q)
    up = np.roll(u2, -1)
    dn = np.roll(u2, 1)
    minima = np.nonzero((u2 >= up) & (u2 > dn))[0]
    assert minima.size == 2                          # two flow minima per pitch, 2N per rev
    maxima = np.nonzero((q >= np.roll(q, -1)) & (q > np.roll(q, 1)))[0]
    assert maxima.size == 2                          # one u = 0 passage per interval
    # the intervals between the switches last 2 d*/r_bc (coast) and 2 d*/r_bd (drive),
    # Eqs 120-125; together one pitch 2 pi/N
    t1, t2 = np.sort(ang[minima])
    lengths = sorted([t2 - t1, 2 * np.pi / z - (t2 - t1)])
    expect = sorted([2 * d / (z / 2 * np.cos(ac)), 2 * d / (z / 2 * np.cos(ad))])
    # one sample (pitch/n) of timing resolution
    np.testing.assert_allclose(lengths, expect, atol=2 * 2 * np.pi / z / n)
    # both minima have the value of Eq 104 with d*, to one sampling step in u (see above)
    step = z / 2 * max(np.cos(ad), np.cos(ac)) * 2 * np.pi / z / n
    assert q.min() == pytest.approx(ra ** 2 - rp ** 2 - d * d, abs=2 * d * step)


@pytest.mark.parametrize("dual", [True, False])
def test_helical_offset_eq157_symmetric(dual):
    rng = np.random.default_rng(9)
    for _ in range(20):
        a, beta, hm = rng.uniform(D(10), D(35)), rng.uniform(0, D(30)), rng.uniform(2, 20)
        # Eq 157: reduction omega cos^2(alpha) tan^2(beta) H^3 / 12, normalised by m^2 H omega
        eq157 = np.cos(a) ** 2 * np.tan(beta) ** 2 * hm ** 2 / 12
        assert helical_flow_offset(beta, hm, a, a, dual) == pytest.approx(eq157, rel=1e-13)
        # and the asymmetric generalisation is continuous in alpha_c -> alpha_d
        near = helical_flow_offset(beta, hm, a, a + 1e-7, dual)
        assert near == pytest.approx(eq157, rel=1e-6)


def test_helical_offset_is_the_axial_average_of_u_squared():
    """Eq 157 re-derived numerically: average over z of (u0 + tan(beta) cos(alpha) z)^2
    minus u0^2, with u0 = 0 at mid-width."""
    a, beta, hm = D(22), D(15), 30 / 2.89
    zz = (np.arange(100_000) + 0.5) / 100_000 * hm - hm / 2
    avg = np.mean((np.tan(beta) * np.cos(a) * zz) ** 2)
    assert helical_flow_offset(beta, hm, a, a) == pytest.approx(avg, rel=1e-8)


def test_objectives_consistent_with_flow():
    rng = np.random.default_rng(10)
    z = 14
    X = np.column_stack([rng.uniform(-0.3, 0.3, 200), rng.uniform(1.0, 1.6, 200),
                         rng.uniform(1.2, 1.7, 200), rng.uniform(D(15), D(30), 200),
                         rng.uniform(D(12), D(25), 200), rng.uniform(0.05, 0.4, 200),
                         rng.uniform(0.05, 0.4, 200)])
    ev = evaluate(z, X)
    ok = ev.finite & (ev.mean_flow > 0)
    assert ok.sum() > 100
    ra, rw, ad, ac = ev.outer_radius, ev.pitch_radius_dual_flank, X[:, 3], X[:, 4]
    np.testing.assert_allclose(ev.of1[ok], (ev.peak_to_peak / ev.mean_flow)[ok], rtol=1e-13)
    np.testing.assert_allclose(ev.of2[ok], (pump_volume(ra, rw) / ev.mean_flow)[ok], rtol=1e-13)
    # Eq 305 bounding box written here, and the Eq 303 form with K (E11)
    np.testing.assert_allclose(ev.of2[ok], (4 * ra * (rw + ra) / mean_flow(ra, rw, ad, ac))[ok],
                               rtol=1e-13)
    K = np.cos(ad) * np.cos(ac) / (np.cos(ad) + np.cos(ac))
    of1_303 = (np.pi * K) ** 2 / (4 * ra ** 2 - 4 * rw ** 2 - (np.pi * K) ** 2 / 3)
    np.testing.assert_allclose(ev.of1[ok], of1_303[ok], rtol=1e-12)
    # and against a sampled pitch of Eq 125
    for i in np.nonzero(ok)[0][:5]:
        _, q = flow_over_pitch(ra[i], rw[i], ad[i], ac[i], z, n=N)
        # 1e-4: sampled peak-to-peak is short by <= 2 d r_b dtheta (~1e-5 relative)
        assert ev.of1[i] == pytest.approx((q.max() - q.min()) / q.mean(), rel=1e-4)
