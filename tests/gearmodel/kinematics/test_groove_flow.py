"""Relief-groove porting (Section 4.4), ripple metrics and the Eq 157 validity condition."""

from __future__ import annotations

import numpy as np
import pytest

from gearmodel import evaluate
from gearmodel.kinematics.analytic import (
    flow_over_pitch,
    flow_peak_to_peak,
    helical_flow_is_exact,
    mean_flow,
)
from gearmodel.kinematics.porting import (
    delimiting_point_dual_flank,
    groove_flow_over_pitch,
    mean_flow_single_flank,
    secondary_contact_ratio,
)
from gearmodel.kinematics.ripple import ripple
from gearmodel.meshing.contact import backlash_check, backlash_interval_half, base_pitch

D = np.radians
# Ref 1 (single flank, Table 2): operating pitch radius 33.36/2 mm in module units
R1 = dict(z=18, x=-0.9, ra=19.27 / 2.016, a=33.36 / 2.016, ad=D(30.0), cr=1.9944)
# an asymmetric dual-flank design: the Table 15 z = 14 row
T15_14 = [-0.0998, 1.5040, 1.6180, D(20.933), D(17.992), 0.3262, 0.2770]


@pytest.mark.parametrize("eta", [0.0, 0.3, 0.5, 1.0])
def test_single_flank_mean_is_eq140(eta):
    # Eq 140 (closed form) against the sampled Bonacini flow over one pitch with Eq 137's u
    z, ra, a, ad, cr = R1["z"], R1["ra"], R1["a"], R1["ad"], R1["cr"]
    _, q = groove_flow_over_pitch(ra, a / 2, z, ad, ad, cr, eta1=eta, dual_flank=False, n=200000)
    assert q.mean() == pytest.approx(mean_flow_single_flank(ra, a, ad, cr, eta), rel=1e-9)
    # eta = 0 is Bonacini's single-flank Eq 102; every eta > 0 delivers less (Figure 83)
    base = mean_flow(ra, a / 2, ad, ad, dual_flank=False)
    if eta == 0.0:
        assert q.mean() == pytest.approx(base, rel=1e-9)
    else:
        assert q.mean() < base
        # the delimiting point spans one base pitch, shifted by (CR_p - 1) eta gamma/2
        delta = q.max() - q.min()
        g = base_pitch(ad)
        # midpoint samples miss the extremes by at most half a step: |d(u^2)| <= 2|u| du/2
        assert delta == pytest.approx((0.5 * g * (1 + (cr - 1) * eta)) ** 2, rel=1e-4)


def test_dual_flank_maximum_delivery_is_eq125():
    z = 14
    e = evaluate(z, [T15_14])
    ra, rw = e.outer_radius[0], e.pitch_radius_dual_flank[0]
    ad, ac = T15_14[3], T15_14[4]
    cr_s = secondary_contact_ratio(rw, e.base_radius_coast[0], e.r_uc_coast[0], ra, ac)
    _, q = groove_flow_over_pitch(ra, rw, z, ad, ac, e.contact_ratio[0], cr_s, 0.0, 0.0, n=200000)
    assert q.mean() == pytest.approx(mean_flow(ra, rw, ad, ac), rel=1e-8)           # Eq 126
    # extremes between midpoint samples: relative error ~ 1/n
    assert q.max() - q.min() == pytest.approx(flow_peak_to_peak(ad, ac), rel=1e-4)  # Eq 127
    d = backlash_interval_half(ad, ac)                # u runs over [-d*, d*] (Eq 121)
    assert q.min() == pytest.approx(ra ** 2 - rw ** 2 - d * d, rel=1e-6)
    assert q.max() == pytest.approx(ra ** 2 - rw ** 2, rel=1e-6)               # Eq 103


def test_dual_flank_minimum_delivery_delivers_less_and_u_is_continuous():
    z = 14
    e = evaluate(z, [T15_14])
    ra, rw = e.outer_radius[0], e.pitch_radius_dual_flank[0]
    ad, ac = T15_14[3], T15_14[4]
    cr_s = secondary_contact_ratio(rw, e.base_radius_coast[0], e.r_uc_coast[0], ra, ac)
    # Eq 142 is the backlash check BC > 1 in another form
    bc = backlash_check(rw, e.base_radius_coast[0], e.r_uc_coast[0], ra, ad, ac)
    cd, cc = np.cos(ad), np.cos(ac)
    assert (cr_s > cd / (cd + cc)) == (bc > 1.0)
    assert cr_s * base_pitch(ac) / 2 == pytest.approx(bc * backlash_interval_half(ad, ac), rel=1e-12)
    means = []
    for eta in (0.0, 0.5, 1.0):
        ph, q = groove_flow_over_pitch(ra, rw, z, ad, ac, e.contact_ratio[0], cr_s, eta, eta, n=100000)
        means.append(q.mean())
        u = delimiting_point_dual_flank(ph, z, ad, ac, e.contact_ratio[0], cr_s, eta, eta)
        # the bounding point jumps only where the chambers switch (two jumps per pitch)
        jumps = np.sum(np.abs(np.diff(u)) > 1e-3)
        assert jumps <= 2
    assert means[0] > means[1] > means[2]


def test_ripple_metrics_of_a_known_signal():
    n = 3600
    th = np.linspace(0, 2 * np.pi, n, endpoint=False)
    q = 10 + 0.5 * np.sin(22 * th) + 0.1 * np.cos(44 * th)
    r = ripple(q)
    assert r.mean == pytest.approx(10, rel=1e-12)
    assert r.harmonics[22] == pytest.approx(0.5, rel=1e-9)
    assert r.harmonics[44] == pytest.approx(0.1, rel=1e-9)
    assert r.fundamental == 22
    assert r.rms == pytest.approx(np.sqrt(0.5 ** 2 / 2 + 0.1 ** 2 / 2), rel=1e-9)


@pytest.mark.parametrize("dual, expect", [(True, 22), (False, 11)])
def test_bonacini_ripple_fundamental_is_2N_dual_and_N_single(dual, expect):
    # Ref 2 (N = 11): dual flank at 31.79 mm, single flank at 32.01 mm (Figure 72)
    m, z = 2.89, 11
    ra, a = 19.295 / m, (31.79 if dual else 32.01) / m
    _, q = flow_over_pitch(ra, a / 2, D(22), D(22), z, dual_flank=dual, n=2000)
    r = ripple(q, periods_in_signal=1, per_revolution=z)
    assert r.fundamental == expect


def test_eq157_validity_conditions():
    # Eq 160/161; the Section 4.5 reference gear: CR_p - CR_h >= 1 single, >= 0.5 dual
    assert helical_flow_is_exact(2.0, 1.0, dual_flank=False)
    assert not helical_flow_is_exact(1.9, 1.0, dual_flank=False)
    assert helical_flow_is_exact(1.5, 1.0) and not helical_flow_is_exact(1.4, 1.0)
