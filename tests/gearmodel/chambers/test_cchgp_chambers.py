"""CCHGP displacement chambers (Section 3.3.2, Eqs 76-77) and numerical kinematic flow with the
four-chamber bookkeeping (Eqs 91-92) for Ref 3 (Table 4), against independent numbers: the
printed displacement 18.875 cc/rev (untruncated tip R + r = 18.774 mm, ERRATA E19), the
closed-form extrema of Eqs 173-174 (E23), Bonacini's transverse flow with the sawtooth contact
distance, and area/volume conservation (Rule 5)."""

from importlib import resources

import numpy as np
import pytest
import yaml

from gearmodel.chambers import cchgp as cc
from gearmodel.chambers.placement import ChamberGeometry
from gearmodel.kinematics.numerical import kinematic_flow as transverse_flow
from gearmodel.profiles import cchgp

REF3 = yaml.safe_load((resources.files("gearmodel") / "data" / "designs" / "ref3.yaml").read_text())
N = REF3["teeth"]
M = REF3["transverse_module_mm"]
ALPHA = np.radians(REF3["transverse_pressure_angle_deg"])
H = REF3["width_mm"]
RC = REF3["casing_radius_mm"] / M              # casing radius [module units]
STEPS = 480                                    # 30 * 2N: both gears' zero-area phases on the grid


@pytest.fixture(scope="module")
def transverse():
    return cc.transverse_chambers(N, ALPHA, n_steps=STEPS, casing_radius=RC)


def _flow(tc, cr):
    v = cc.helical_volumes(tc, cc.helix_rotation_for_contact_ratio(cr, N))
    return v, cc.kinematic_flow(v)


def test_from_outline_geometry_of_the_conjugate_pair():
    """Generic-outline constructor: radii R +- r, the numerical interlocking phase is the
    symmetric pi/N with no free interval (dual flank, no backlash), working profiles = tip arc
    + involute (the root arc starts at point C, Eq 36)."""
    R = N / 2.0
    outline = cchgp.gear_outline(R, N, ALPHA, n_arc=41, n_involute=81)
    g = ChamberGeometry.from_outline(outline, N, 2.0 * R, casing_radius=RC)
    r = float(cchgp.arc_radius(R, N, ALPHA))
    assert g.outer_radius == pytest.approx(R + r, abs=1e-12)
    assert g.outer_radius * M == pytest.approx(18.774, abs=1e-3)             # E19
    assert g.root_radius == pytest.approx(R - r, abs=1e-12)
    assert g.phase == pytest.approx(np.pi / N, abs=1e-9)
    assert g.backlash < 1e-9
    _, tc = cchgp.involute_roll_limits(N, ALPHA)
    c = cchgp.involute_points([tc], R, N, ALPHA)[0]
    tooth = outline[:g.tooth_points]
    (c0, _c1), (d0, d1) = g.coast, g.drive
    assert np.hypot(*tooth[d1]) == pytest.approx(np.hypot(*c), abs=1e-12)
    assert np.hypot(*tooth[c0]) == pytest.approx(np.hypot(*c), abs=1e-12)
    assert np.hypot(*tooth[d0]) == pytest.approx(R + r, abs=1e-12)


def test_transverse_area_reaches_zero_and_conserves(transverse):
    """The CCHGP area curve reaches zero at the conjugate contact (Section 3.3.2), at the space
    centred on the line of centres (DC1: phi = -2 pi k/N; DC2 half a pitch earlier); Rule 5."""
    tc = transverse
    r = tc.result
    assert tc.min1.max() < 1e-12 * r.undeformed1 + 1e-12
    assert tc.min2.max() < 1e-12 * r.undeformed2 + 1e-12
    k = np.arange(N)
    wrap = lambda x: (x + np.pi) % (2 * np.pi) - np.pi
    assert np.allclose(wrap(tc.seal1 + 2 * np.pi * k / N), 0.0, atol=1e-12)
    assert np.allclose(wrap(tc.seal2 + 2 * np.pi * k / N + np.pi / N), 0.0, atol=1e-12)
    # Rule 5 (acceptance criterion 1e-6; measured 2e-15 since deformed DCs end at their undeformed
    # neighbours, 2.7e-6 before)
    assert r.conservation_error < 1e-6


def test_transverse_flow_is_bonacini_with_sawtooth_contact(transverse):
    """Spur CCHGP section (dual-flank bookkeeping, Eqs 83-84): Q = r_a^2 - R^2 - u^2 with u the
    sawtooth of period pi/N over [-gamma/4, gamma/4] (Eq 170, E23); measured max difference
    6.5e-4 of the mean at 480 steps."""
    f = transverse_flow(transverse.result, mode="dual")
    qa = cchgp.kinematic_flow(f.phi + np.pi / (2 * N), N, 1.0, ALPHA, 1.0, 0.0)
    mean = float(cchgp.mean_flow(N, 1.0, ALPHA, 1.0))
    assert np.abs(f.q_out - qa).max() < 2e-3 * mean
    assert f.balance_error < 1e-3 * mean


def test_sealing_surface_positions_figure62(transverse):
    """CR_helix = 1: in each gear exactly one tooth space holds a sealing surface at any time;
    it runs from the bottom (z = 0) to the top face in one pitch, Z'/H = 1/2 + (phi - s)/Theta;
    the sealing surface of the driven space lags the driver's by half a pitch."""
    v, _ = _flow(transverse, 1.0)
    inner = (v.phi * N / (2 * np.pi)) % 1.0
    mask = (np.abs(inner - 0.0) > 1e-9) & (np.abs(inner - 0.5) > 1e-9)
    assert np.all(np.sum(np.isfinite(v.z_d), axis=1)[mask] == 1)
    assert np.all(np.sum(np.isfinite(v.z_s), axis=1)[mask] == 1)
    # space 0 of gear 1: Z' = 0 at phi = -pi/N, H/2 at 0, H at +pi/N
    z0 = v.z_d[:, 0]
    h = 2 * np.pi / STEPS
    for phi, want in ((0.0, 0.5), (-np.pi / N + 3 * h, 3 * h * N / (2 * np.pi)),
                      (np.pi / N - 3 * h, 1.0 - 3 * h * N / (2 * np.pi))):
        i = int(round((phi % (2 * np.pi)) / h)) % STEPS
        assert z0[i] == pytest.approx(want, abs=1e-9)
    # the driven space of pair 0 seals half a pitch earlier: its Z' leads by H/2
    assert v.z_s[0, 0] == pytest.approx(1.0, abs=1e-9)
    i = STEPS - int(round((np.pi / (2 * N)) / h))        # phi = -pi/(2N)
    assert v.z_d[i, 0] == pytest.approx(0.25, abs=1e-9)
    assert v.z_s[i, 0] == pytest.approx(0.75, abs=1e-9)


@pytest.mark.parametrize("cr", [0.25, 0.75, 1.0])
def test_volumes_conserve_and_sealed_dcs_are_monotone(transverse, cr):
    """Eq 76-78: V1 + V3 (V2 + V4) is the whole tooth space, the control volumes add up to the
    fluid volume; a sealed upper DC only decreases (outlet), a sealed lower DC only increases
    (inlet) (Section 3.3.2)."""
    v, f = _flow(transverse, cr)
    assert v.conservation_error < 1e-6
    for up, low, z in ((v.d1, v.d3, v.z_d), (v.d2, v.d4, v.z_s)):
        sealed = np.isfinite(z)
        assert up[sealed].max() <= 1e-12
        assert low[sealed].min() >= -1e-12
    assert f.balance_error < 1e-4 * f.mean


def test_ref3_cr1_constant_flow_and_displacement(transverse):
    """Ref 3 at CR_helix = 1 (beta_p = 21.4399 deg, E19), untruncated tip R + r: fluctuation
    <= 0.5 % of the mean, displacement within 0.1 % of 18.875 cc/rev (measured: fluctuation
    3.6e-8 of the mean, 18.8779 cc/rev, +0.015 %); the variable volumes are constant (Eq 162)."""
    beta = np.radians(21.4399)
    assert float(cchgp.helix_contact_ratio(H, beta, M)) == pytest.approx(1.0, abs=1e-5)
    v, f = _flow(transverse, float(cchgp.helix_contact_ratio(H, beta, M)))
    assert f.peak_to_peak <= 5e-3 * f.mean
    assert f.peak_to_peak <= 1e-6 * f.mean          # measured 3.6e-8 (CR_h = 1 - 1e-6)
    disp_cc = f.displacement(M, H) / 1e3                  # mm^3 -> cm^3
    assert disp_cc == pytest.approx(18.875, rel=1e-3)
    assert np.ptp(v.var_in) < 1e-6 * v.var_in.mean() and np.ptp(v.var_out) < 1e-6 * v.var_out.mean()
    # the analytical value with the same tip (Section 4.6): 18.8779 vs 18.878
    assert disp_cc == pytest.approx(float(cchgp.displacement(N, M, ALPHA, H)) / 1e3, rel=2e-4)


@pytest.mark.parametrize("cr", [0.25, 0.75])
def test_flow_extrema_match_eqs_173_174(transverse, cr):
    """Same transverse profile, other helix angles: numerical extrema vs Eqs 173-174 (E23)
    within 1 % (measured 0.03 % at 0.25, 0.012 % at 0.75) and the whole curve vs the
    closed form of Eqs 170-172 (measured 0.034 % / 0.013 % of the mean)."""
    _, f = _flow(transverse, cr)
    scale = M * M * H
    q1, q2 = (float(q) / scale for q in cchgp.flow_extrema(cr, N, M, ALPHA, H))
    lo, hi = min(q1, q2), max(q1, q2)
    assert f.q_out.max() == pytest.approx(hi, rel=1e-2)
    assert f.q_out.min() == pytest.approx(lo, rel=1e-2)
    assert f.peak_to_peak == pytest.approx(hi - lo, rel=5e-2)
    beta = float(cchgp.helix_angle_for_contact_ratio(cr, H, M))
    qa = cchgp.kinematic_flow(f.phi + np.pi / (2 * N), N, M, ALPHA, H, beta) / scale
    assert np.abs(f.q_out - qa).max() < 2e-3 * f.mean
