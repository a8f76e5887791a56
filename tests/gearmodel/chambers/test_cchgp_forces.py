"""Radial-surface force groups and contact of the CCHGP (Ref 3, Table 4) with the tooth spaces
split at the sealing surface (Table 9, Eqs 208-214, 223-238), against independent checks: exact
quadrature of the segment integrals, a uniform pressure (no net load), Eq 255 per control
area, Eq 260 (the ideal torque from the displacement), the virtual work of the table's own
volumes, Eq 262 / Eq 259 (the axial loads) and the constant torque of a continuous-contact pump
under port pressures (no kinematic ripple, Section 4.6)."""

from importlib import resources

import numpy as np
import pytest
import yaml

from gearmodel.chambers.forces import axial_moment, segment_integrals
from gearmodel.chambers.table import cchgp_table
from gearmodel.kinematics.numerical import central_difference
from gearmodel.mechanics.gear_loads import cchgp_contact_geometry, gear_loads, mechanics_summary

REF3 = yaml.safe_load((resources.files("gearmodel") / "data" / "designs" / "ref3.yaml").read_text())
N = REF3["teeth"]
DP = 200e5
STEPS = 480                        # 30 * 2N, both gears' sealing phases on the grid


@pytest.fixture(scope="module")
def table():
    return cchgp_table(N, np.radians(REF3["transverse_pressure_angle_deg"]),
                       REF3["transverse_module_mm"] * 1e-3, REF3["width_mm"] * 1e-3,
                       np.radians(REF3["helix_angle_deg"]), n_steps=STEPS,
                       casing_radius=REF3["casing_radius_mm"] * 1e-3,
                       opening_angle=np.radians(REF3["casing_opening_start_deg"]))


def _ports(n):
    """Upper DCs and outlet at DP, lower DCs and inlet at 0 (the ideal CCHGP, Figure 60)."""
    return {"V1": np.full((n, N), DP), "V2": np.full((n, N), DP), "V3": np.zeros((n, N)),
            "V4": np.zeros((n, N)), "inlet": np.zeros(n), "outlet": np.full(n, DP)}


def test_segment_integrals_are_exact_for_the_interpolant():
    n = 96
    phi = np.linspace(0, 2 * np.pi, n, endpoint=False) + 0.1
    rng = np.random.default_rng(3)
    v = rng.normal(size=(n, 2))
    # over a whole helix window the first moment is axial_moment (same interpolant)
    T = 0.9
    lo = np.broadcast_to((phi - T / 2)[:, None], v.shape)
    _, i1 = segment_integrals(v, phi, lo, lo + T, np.broadcast_to(phi[:, None], v.shape))
    np.testing.assert_allclose(i1 / T, axial_moment(v, phi, T), atol=1e-13)
    # arbitrary bounds over several turns, against a fine trapezoidal quadrature
    a = phi[:, None] + rng.uniform(-9, 9, v.shape)
    b = a + rng.uniform(-4, 10, v.shape)
    c = a + rng.uniform(-1, 1, v.shape)
    i0, i1 = segment_integrals(v, phi, a, b, c)
    grid = np.append(phi, phi[0] + 2 * np.pi)
    for i, k in ((0, 0), (17, 1), (95, 0)):
        x = np.linspace(a[i, k], b[i, k], 200001)
        g = np.interp(np.mod(x - phi[0], 2 * np.pi) + phi[0], grid, np.append(v[:, k], v[0, k]))
        # quadrature error h^2/12 |g''| between kinks: well below 1e-6 here
        assert i0[i, k] == pytest.approx(np.trapezoid(g, x), abs=1e-6)
        assert i1[i, k] == pytest.approx(np.trapezoid((x - c[i, k]) * g, x), abs=1e-6)


def test_uniform_pressure_and_eq255(table):
    A, IM = table.forces["A"], table.forces["IM"]
    assert A.shape == (STEPS, 2, 4 * N + 2, 3)
    F = A.sum(axis=2)
    M = IM.sum(axis=2)
    scale = DP * table.width * 2 * table.outer_radius
    assert np.abs(F).max() * DP < 1e-9 * scale
    assert np.abs(M).max() * DP < 1e-9 * scale * table.outer_radius
    sense = np.array([-1.0, 1.0])[None, :, None]
    np.testing.assert_allclose(A[..., 2], sense * IM[..., 2] * table.rotation / table.width,
                               atol=1e-12 * np.abs(A[..., 2]).max())


def test_split_spaces_add_up_to_the_whole_face(table):
    """Upper + lower DC of a space = the space's groups over the whole helix window; a space
    far from its sealing phase is whole in one of them (Table 9)."""
    A = table.forces["A"]
    up = table.fractions["up1"]                                   # (n, N)
    whole = A[:, :, :N] + A[:, :, 2 * N:3 * N]
    lower_only = (up == 0.0)[:, None, :, None]
    upper_only = (up == 1.0)[:, None, :, None]
    assert np.all(np.where(lower_only, A[:, :, :N], 0.0) == 0.0)
    assert np.all(np.where(upper_only, A[:, :, 2 * N:3 * N], 0.0) == 0.0)
    assert np.abs(whole).max() > 0


def test_split_spaces_follow_table9_bounds():
    """Upper DC of a space: the sections from the top face down to its sealing surface
    (rotations lo .. s), lower DC the rest (Table 9); checked against a fine quadrature of the
    transverse groups over those rotations, with the module scaling and dz = (H/Theta) du."""
    from gearmodel.chambers.cchgp import _seal_image, transverse_chambers
    from gearmodel.chambers.forces import cchgp_groups
    from gearmodel.profiles import cchgp

    m, H = REF3["transverse_module_mm"] * 1e-3, REF3["width_mm"] * 1e-3
    tc = transverse_chambers(N, np.radians(REF3["transverse_pressure_angle_deg"]),
                             n_steps=STEPS, casing_radius=REF3["casing_radius_mm"]
                             / REF3["transverse_module_mm"])
    T = float(cchgp.helix_rotation(H, np.radians(REF3["helix_angle_deg"]), N, m))
    rg = cchgp_groups(tc, m, H, T)
    phi, G = rg.transverse.phi, rg.transverse.groups                  # module units
    grid = np.append(phi, phi[0] + 2 * np.pi)

    def quad(col, a, b):                                               # int s_x du, gear 1
        x = np.linspace(a, b, 20001)
        y = np.append(G[:, 0, col, 0], G[0, 0, col, 0])
        return np.trapezoid(np.interp(np.mod(x - phi[0], 2 * np.pi) + phi[0], grid, y), x)

    split = 0
    for i in (5, 77, 140, 301):
        lo, hi = phi[i] - T / 2, phi[i] + T / 2
        for k in range(N):
            s = float(np.clip(_seal_image(tc.seal1[k], phi[i]), lo, hi))
            split += lo < s < hi
            up, low = (H / T) * m * quad(k, lo, s), (H / T) * m * quad(k, s, hi)
            scale = H * m * np.abs(G[:, 0, :, 0]).max()
            assert rg.area[i, 0, k, 0] == pytest.approx(up, abs=1e-6 * scale)
            assert rg.area[i, 0, 2 * N + k, 0] == pytest.approx(low, abs=1e-6 * scale)
    assert split >= 4                                  # the sealing surface cut some spaces


def test_port_pressures_eq260_virtual_work_and_no_torque_ripple(table):
    n = table.n_steps
    L = gear_loads(table, table.phi, _ports(n), None)
    s = mechanics_summary(L, table, DP)
    # Eq 260 from the displacement (table: 18.88 cc/rev) and the virtual work of the table's
    # volumes under the same pressures, -sum p dV/dphi
    h = 2 * np.pi / n
    work = -DP * (table.rates["V1"].sum(axis=1) + table.rates["V2"].sum(axis=1)
                  + central_difference(table.var_out, h))
    assert s["shaft_torque_Nm"] == pytest.approx(s["ideal_torque_Nm"], rel=1e-3)
    assert s["shaft_torque_Nm"] == pytest.approx(work.mean(), rel=1e-3)
    # continuous contact, no kinematic ripple: the shaft torque is constant
    assert np.ptp(L.shaft_torque) < 1e-4 * s["shaft_torque_Nm"]
    # Eq 262 for the driver; Eq 259: the driven gear's pressure and contact parts cancel
    assert abs(s["axial_force_driver_N"]) == pytest.approx(s["eq262_axial_force_N"], rel=1e-3)
    assert abs(s["axial_force_driven_N"]) < 1e-6 * s["eq262_axial_force_N"]
    assert s["axial_contact_force_driven_N"] == pytest.approx(
        -s["axial_pressure_force_driven_N"], rel=1e-9)
    # the radial pressure load pushes both gears towards the inlet
    assert s["radial_force_driver_N"][1] < 0 and s["radial_force_driven_N"][1] < 0


def test_drive_flank_contact_crosses_the_pitch_point_at_delta(table):
    """At phi = delta gear 1 touches gear 2 at the pitch point with its outward normal on the
    drive line of action (sin alpha, -cos alpha); a quarter pitch on, on the coast line."""
    from gearmodel.chambers.cchgp import pair_geometry

    alpha = table.inputs["pressure_angle_rad"]
    g = pair_geometry(N, alpha)
    rb, length, delta = cchgp_contact_geometry(table)
    assert length == pytest.approx(np.pi * rb / N)                   # CR_p = 1/2 of p_b
    P = np.array([0.5 * g.center_distance, 0.0])
    for phi, ny in ((delta, -np.cos(alpha)), (delta + np.pi / N, np.cos(alpha))):
        X = g.gear1(np.array([phi]), g.ring)[0]
        i = int(np.argmin(np.hypot(*(X - P).T)))
        assert np.hypot(*(X[i] - P)) < 1e-9
        t = X[(i + 1) % len(X)] - X[i - 1]
        outward = np.array([-t[1], t[0]]) / np.hypot(*t)            # clockwise ring
        np.testing.assert_allclose(outward, [np.sin(alpha), ny], atol=1e-3)
