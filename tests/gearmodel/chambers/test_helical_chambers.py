"""Helical pumps by axial integration of the transverse chamber model (Eqs 71-75) against
Eq 157 (Section 4.5, Figure 90)."""

from __future__ import annotations

import numpy as np
import pytest

from gearmodel.chambers.helical import axial_average, helical_result
from gearmodel.chambers.revolution import chamber_areas
from gearmodel.data.design_files import load_design
from gearmodel.design.pair import evaluate_pairs
from gearmodel.kinematics.numerical import kinematic_flow
from gearmodel.profiles.helical import helix_rotation


def test_axial_average_of_a_sine_is_exact():
    # mean of sin over [phi - T/2, phi + T/2] = sin(phi) * sin(T/2) / (T/2)
    phi = np.linspace(0, 2 * np.pi, 720, endpoint=False)
    a = np.column_stack([np.sin(3 * phi), 2 + np.cos(phi)])
    T = 0.7
    avg = axial_average(a, phi, T)
    # error bound: trapezoidal rule h^2 max|A''| / 12 plus the linear interpolation of the
    # antiderivative at both window ends, 2 (h^2 / 8) max|A'| / T
    h2 = (2 * np.pi / 720) ** 2
    bound = lambda d1, d2: h2 * (d2 / 12 + d1 / (4 * T))   # noqa: E731
    np.testing.assert_allclose(avg[:, 0], np.sin(3 * phi) * np.sin(1.5 * T) / (1.5 * T),
                               atol=bound(3, 9))
    np.testing.assert_allclose(avg[:, 1], 2 + np.cos(phi) * np.sin(0.5 * T) / (0.5 * T),
                               atol=bound(1, 1))
    assert avg.mean(axis=0) == pytest.approx(a.mean(axis=0), abs=1e-12)   # the mean is kept


@pytest.fixture(scope="module")
def ref2():
    p = load_design("ref2-spur")
    return p, chamber_areas(p, n_steps=1100, n_jobs=2)     # 1100 = 100 N: one-pitch tiling


def _eq157(p, beta):
    r = evaluate_pairs([p.teeth], [p.variables()], module=[p.module], width=[p.width],
                       center_distance=[p.center_distance], helix_angle=[beta])
    return r["displacement"][0] * 1e6


@pytest.mark.parametrize("deg", [0.0, 5.0, 10.0, 15.0, 20.0])
def test_ref2_helical_mean_flow_follows_eq157(ref2, deg):
    p, r = ref2
    beta = np.radians(deg)
    theta = float(helix_rotation(p.width, beta, p.teeth, p.module))
    f = kinematic_flow(helical_result(r, theta))
    cc = f.mean * 2 * np.pi * p.module ** 2 * p.width * 1e6
    # Section 4.5: Eq 157 is exact while CR_p - CR_helix >= 0.5 (Eq 161; to about 15 deg for
    # Ref 2) and a close estimate beyond it (Figure 90); the acceptance is 1 % at 15 deg
    assert cc == pytest.approx(_eq157(p, beta), rel=1e-3 if deg <= 15 else 1e-2)
    if deg == 15.0:
        assert cc == pytest.approx(21.40, abs=5e-3)          # Table 3, Ref 2 helical


def test_helix_lowers_displacement_not_ripple(ref2):
    # Figure 90 / Eq 157: a constant offset, the flow oscillation unchanged while Eq 161 holds
    p, r = ref2
    flows = [kinematic_flow(helical_result(r, float(helix_rotation(p.width, np.radians(d),
                                                                    p.teeth, p.module))))
             for d in (0.0, 5.0, 10.0)]
    means = [f.mean for f in flows]
    assert means[0] > means[1] > means[2]
    assert flows[2].peak_to_peak == pytest.approx(flows[0].peak_to_peak, rel=1e-3)
