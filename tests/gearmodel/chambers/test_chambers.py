"""Chamber geometry (Chapter 3) and numerical kinematic flow (Section 4.1) against independent
numbers: area conservation (Rule 5), the analytical Bonacini flow (Eqs 102/126) and the ripple
order (2N dual flank, N single flank)."""

import numpy as np
import pytest
import shapely

from gearmodel.chambers.placement import ChamberGeometry, working_profile_indices
from gearmodel.chambers.revolution import chamber_areas
from gearmodel.data.design_files import load_design
from gearmodel.kinematics.analytic import flow_peak_to_peak, mean_flow
from gearmodel.kinematics.numerical import (
    kinematic_flow,
    refined_extremum,
    ripple_harmonic,
)
from gearmodel.meshing.contact import dual_flank_pitch_radius
from gearmodel.profiles.involute import addendum_radius
from gearmodel.profiles.outline import tooth_outline
from gearmodel.profiles.undercut import undercut_radius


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


REF1_A = 33.36 / 2.016          # Ref 1 operating centre distance [module units]


def test_refined_extremum_kink_and_smooth():
    """Kink (V) between samples and smooth parabola are located between the samples."""
    x = np.linspace(0.0, 1.0, 200, endpoint=False)
    v = 1.0 + 3.0 * np.abs(x - 0.50123) - 0.5 * (x - 0.50123) ** 2
    assert refined_extremum(v, -1) == pytest.approx(1.0, abs=1e-12)
    p = 2.0 - 7.0 * (x - 0.3031) ** 2
    assert refined_extremum(p, +1) == pytest.approx(2.0, abs=1e-12)


@pytest.fixture(scope="module")
def ref1_geometry():
    return ChamberGeometry.from_pair(load_design("ref1"), center_distance=REF1_A)


def test_ref1_single_flank_placement_has_no_overlap(ref1_geometry):
    """Ref 1 runs below the coast base circles (r_w < r_b,c): the E8 half-backlash lag made
    the drive flanks penetrate (5e-3 overlap) and the chambers self-intersect; gear 2 now lags
    until the drive flanks touch (gap of the outline discretisation, < 1e-4)."""
    g = ref1_geometry
    psi = np.linspace(0.0, 2.0 * np.pi / g.teeth, 121)
    rect = (g.center_distance - g.outer_radius, -g.outer_radius, g.outer_radius, g.outer_radius)
    d = np.array([shapely.distance(shapely.clip_by_rect(shapely.Polygon(x1), *rect),
                                   shapely.clip_by_rect(shapely.Polygon(x2), *rect))
                  for x1, x2 in zip(g.gear1(psi), g.gear2(psi))])
    assert d.min() > 0.0
    assert d.min() < 1e-4


def test_ref1_chambers_valid_in_mesh(ref1_geometry):
    g = ref1_geometry
    ev = g.evaluate_pair(np.linspace(-0.9, 0.9, 181))
    assert ev["valid1"].all() and ev["valid2"].all()


def test_ref1_single_flank_flow_coarse():
    """Ref 1 at 360 steps (N | n): measured mean -3.9e-4, refined peak-to-peak +3.3e-4
    (sampled peak-to-peak -6.1e-3: the kink of the single-flank flow falls between samples)."""
    p = load_design("ref1")
    r = chamber_areas(p, n_steps=360, center_distance=REF1_A)
    f = kinematic_flow(r)
    qa, pa = _analytic(p, REF1_A, False)
    assert r.conservation_error < 1e-6
    assert f.mean == pytest.approx(qa, rel=1e-3)
    assert f.peak_to_peak_refined == pytest.approx(pa, rel=1e-3)
    assert ripple_harmonic(f.q_out) == p.teeth
    assert f.balance_error < 1e-3 * qa


@pytest.mark.slow
def test_ref1_flow_against_bonacini_3600():
    """Measured at 3600 steps: mean -6.2e-6, refined peak-to-peak -1.6e-4 (0.1 % criterion);
    ~10 s (N = 18 divides 3600, the variable areas are computed over one pitch)."""
    p = load_design("ref1")
    r = chamber_areas(p, n_steps=3600, center_distance=REF1_A, n_jobs=2)
    f = kinematic_flow(r)
    qa, pa = _analytic(p, REF1_A, False)
    assert r.conservation_error < 1e-6
    assert f.mean == pytest.approx(qa, rel=1e-3)
    assert f.peak_to_peak_refined == pytest.approx(pa, rel=1e-3)
    assert ripple_harmonic(f.q_out) == p.teeth


@pytest.mark.slow
@pytest.mark.parametrize("a_mm, dual, steps, tol_mean, tol_ptp", [
    # measured: mean -3.6e-5, peak-to-peak +4.1e-6 at 1000 steps (central differences); ~16 s
    (31.79, True, 1000, 1e-3, 1e-3),
    # measured at 3520 steps (= 320 N: one pitch of variable areas, ~6 s): mean -1.4e-5,
    # refined peak-to-peak +4.1e-5 (sampled -5.0e-3, grid-dependent kink); at 3600 steps
    # (~60-80 s) mean -1.4e-5, peak-to-peak -1.4e-5 (refined +8.8e-5)
    (32.01, False, 3520, 1e-3, 1e-3),
    # measured at 3520 steps (~9 s): mean -1.5e-5, refined peak-to-peak -2.2e-5; at 3600
    # steps (~60 s): mean -1.4e-5, peak-to-peak +3.4e-5 (refined +5.7e-5)
    (31.79, True, 3520, 1e-3, 1e-3),
])
def test_ref2_flow_against_bonacini(a_mm, dual, steps, tol_mean, tol_ptp):
    p = load_design("ref2-spur")
    a = a_mm / (p.module * 1e3)
    r = chamber_areas(p, n_steps=steps, center_distance=a, n_jobs=2)
    f = kinematic_flow(r)
    qa, pa = _analytic(p, a, dual)
    assert r.conservation_error < 1e-6
    assert f.mean == pytest.approx(qa, rel=tol_mean)
    assert f.peak_to_peak_refined == pytest.approx(pa, rel=tol_ptp)
    assert ripple_harmonic(f.q_out) == (2 if dual else 1) * p.teeth
