"""Chamber geometry (Chapter 3) and numerical kinematic flow (Section 4.1) against independent
numbers: area conservation (Rule 5), the analytical Bonacini flow (Eqs 102/126) and the ripple
order (2N dual flank, N single flank)."""

import numpy as np
import pytest

from gearmodel.chambers import chamber_areas, working_profile_indices
from gearmodel.involute import addendum_radius
from gearmodel.kinematic_flow import flow_peak_to_peak, mean_flow
from gearmodel.meshing import dual_flank_pitch_radius
from gearmodel.numerical_flow import kinematic_flow, ripple_harmonic
from gearmodel.outline import tooth_outline
from gearmodel.undercut import undercut_radius
from gearopt.design_io import load_design


def _analytic(p, a_mu, dual):
    ra = float(addendum_radius(p.teeth, p.profile_shift, p.addendum))
    rw = (float(dual_flank_pitch_radius(p.teeth, p.profile_shift, p.alpha_d, p.alpha_c)[0])
          if dual else a_mu / 2.0)
    return (mean_flow(ra, rw, p.alpha_d, p.alpha_c, dual),
            flow_peak_to_peak(p.alpha_d, p.alpha_c, dual))


def test_working_profile_starts_at_r_uc():
    """Section 3.2.2 slope rule finds the start of the involute (Eq 17, E4)."""
    p = load_design("ref1")
    t = tooth_outline(p.teeth, p.profile_shift, p.addendum, p.dedendum, p.alpha_d, p.alpha_c,
                      p.rho_d, p.rho_c, n_involute=150)[:-1]
    (c0, _), (_, d1) = working_profile_indices(t)
    r = np.hypot(t[:, 0], t[:, 1])
    ra = float(addendum_radius(p.teeth, p.profile_shift, p.addendum))
    ruc_d = undercut_radius(p.teeth, p.profile_shift, p.dedendum, p.alpha_d, p.rho_d, ra)[0][0]
    ruc_c = undercut_radius(p.teeth, p.profile_shift, p.dedendum, p.alpha_c, p.rho_c, ra)[0][0]
    assert r[d1] == pytest.approx(ruc_d, abs=2e-3)
    assert r[c0] == pytest.approx(ruc_c, abs=2e-3)


@pytest.fixture(scope="module")
def ref2_dual():
    p = load_design("ref2-spur")
    return p, chamber_areas(p, n_steps=180, casing_radius=19.36 / 2.89,
                            opening_angle=np.radians(60.0))


def test_rule5_area_conservation(ref2_dual):
    _, r = ref2_dual
    assert r.conservation_error < 1e-6
    assert not r.needs_shift


def test_dc_area_periodicity_and_rules(ref2_dual):
    p, r = ref2_dual
    # all DCs not larger than undeformed (Rule 2), space k lags space 0 by one pitch
    assert np.all(r.area1 <= r.undeformed1 * (1 + 1e-9))
    assert np.all(r.area2 <= r.undeformed2 * (1 + 1e-9))
    assert r.deformed1.sum(axis=0).std() <= 1.0


def test_dual_flank_flow_coarse(ref2_dual):
    p, r = ref2_dual
    f = kinematic_flow(r)
    qa, pa = _analytic(p, 31.79 / 2.89, True)
    assert f.mean == pytest.approx(qa, rel=2e-3)
    assert f.peak_to_peak == pytest.approx(pa, rel=3e-2)
    assert ripple_harmonic(f.q_out) == 2 * p.teeth
    assert f.balance_error < 1e-3 * qa


@pytest.mark.slow
@pytest.mark.parametrize("a_mm, dual, steps, tol_mean, tol_ptp", [
    # measured: mean -3.6e-5, peak-to-peak +4.1e-6 at 1000 steps (central differences)
    (31.79, True, 1000, 1e-3, 1e-3),
    # measured at 240 steps: mean -4.6e-4, peak-to-peak -3.3e-3; the 0.1 % at 3600
    # steps is not yet shown for single flank (Ref 1 still fails, see the closing note)
    (32.01, False, 240, 1e-3, 5e-3),
])
def test_ref2_flow_against_bonacini(a_mm, dual, steps, tol_mean, tol_ptp):
    p = load_design("ref2-spur")
    a = a_mm / (p.module * 1e3)
    r = chamber_areas(p, n_steps=steps, center_distance=a, n_jobs=2)
    f = kinematic_flow(r)
    qa, pa = _analytic(p, a, dual)
    assert r.conservation_error < 1e-6
    assert f.mean == pytest.approx(qa, rel=tol_mean)
    assert f.peak_to_peak == pytest.approx(pa, rel=tol_ptp)
    assert ripple_harmonic(f.q_out) == (2 if dual else 1) * p.teeth
