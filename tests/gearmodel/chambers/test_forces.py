"""Radial-surface pressure-force groups (Section 5.7.1, Eqs 200-214) against independent numbers:
closed-form line integrals, the Eq 200 end-point forms on undeformed spaces, shapely contact
lengths of the DC outlines, closed-outline sums, the Eq 255 identity, a direct axial
quadrature and the pump torque of Eq 260 from Eq 157's displacement."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from gearmodel.chambers.forces import (
    _window_integral,
    axial_moment,
    edge_groups,
    radial_groups,
    radial_groups_for_pair,
    transverse_groups,
)
from gearmodel.chambers.helical import axial_average
from gearmodel.chambers.interfaces import control_labels, edge_labels, outline_edges
from gearmodel.chambers.revolution import chamber_areas
from gearmodel.chambers.table import tooth_dimensions
from gearmodel.data.design_files import load_design
from gearmodel.design.pair import evaluate_pairs
from gearmodel.numerics import wrap_angle

N_STEPS = 220          # 20 N: one-pitch tiling of the partition
DP = 200e5             # [Pa]


@pytest.fixture(scope="module")
def spur():
    p = load_design("ref2-spur")
    r = chamber_areas(p, n_steps=N_STEPS, n_jobs=1)
    tg = transverse_groups(r)
    return p, r, tg, radial_groups(tg, p.module, p.width)


@pytest.fixture(scope="module")
def helical(spur):
    # Ref 2 helical has the transverse geometry of Ref 2 spur (same GearPair but the helix)
    ph = load_design("ref2-helical")
    p, r = spur[0], spur[1]
    assert np.array_equal(ph.variables(), p.variables()) and ph.module == p.module
    return ph, r, radial_groups_for_pair(ph, r)


def _port_pressure(r, p_in=0.0, p_out=DP):
    """p_out on the DCs whose space centre faces the outlet opening (port flag +1) and on the
    outlet volume, p_in on the sealed and inlet DCs and the inlet volume: (n, 2N + 2)."""
    z = r.geometry.teeth
    P = np.full((len(r.phi), 2 * z + 2), p_in)
    P[:, :z] = np.where(r.port1 == 1, p_out, p_in)
    P[:, z:2 * z] = np.where(r.port2 == 1, p_out, p_in)
    P[:, 2 * z + 1] = p_out
    return P


def _displacement(p):
    res = evaluate_pairs([p.teeth], [p.variables()], module=[p.module], width=[p.width],
                         center_distance=[p.center_distance], helix_angle=[p.helix_angle])
    return float(res["displacement"][0])                       # Eq 157 [m^3/rev]


# ----------------------------------------------------------------------------------------
def test_edge_groups_closed_forms():
    # radial edge (1, 0) -> (2, 0): s_y = -1, k_x = k_r = 3/2, j_x = int r^2 dr = 7/3
    g = edge_groups(np.array([1.0, 0.0]), np.array([2.0, 0.0]))
    np.testing.assert_allclose(g, [0.0, -1.0, 1.5, 0.0, 1.5, 7.0 / 3.0, 0.0], atol=1e-15)
    # fine clockwise polygon arc of radius R from 90 deg to 0 deg: r dr = 0, s = end - start
    R, t = 2.0, np.linspace(np.pi / 2, 0.0, 2001)
    pts = R * np.column_stack([np.cos(t), np.sin(t)])
    s = edge_groups(pts[:-1], pts[1:]).sum(axis=0)
    np.testing.assert_allclose(s[:2], [0.0 - R, -(R - 0.0)], atol=1e-12)   # (dy, -dx)
    assert abs(s[4]) < 1e-12 and abs(s[5]) < 1e-6 and abs(s[6]) < 1e-6     # chords: O(h^2)
    # the pressure outside the quarter pushes it towards the centre: F = -p R (1, 1)
    np.testing.assert_allclose(s[:2], [-R, -R], atol=1e-12)
    # j_y on the segment (0, 1) -> (1, 1): int y r dr = int_0^1 x dx = 1/2
    assert edge_groups(np.array([0.0, 1.0]), np.array([1.0, 1.0]))[6] == pytest.approx(0.5)


def test_axial_moment_of_a_sine_is_exact():
    # (1/T) int_{-T/2}^{T/2} u sin(k (phi + u)) du = cos(k phi) 2 (sin(kT/2) - kT/2 cos(kT/2)) / (k^2 T)
    n = 720
    phi = np.linspace(0, 2 * np.pi, n, endpoint=False)
    T = 0.7
    for k in (1, 3):
        got = axial_moment(np.sin(k * phi), phi, T)
        x = 0.5 * k * T
        ref = np.cos(k * phi) * 2.0 * (np.sin(x) - x * np.cos(x)) / (k * k * T)
        np.testing.assert_allclose(got, ref, atol=2e-5 * k * k)
    # negative rotations integrate the same window; the zeroth moment is Eq 72's average
    np.testing.assert_allclose(axial_moment(np.sin(phi), phi, -T), axial_moment(np.sin(phi), phi, T))
    # the zeroth moment: Eq 72's average (axial_average interpolates the antiderivative
    # linearly, this filter integrates the linear interpolant; both O(h^2) of the exact mean)
    a = np.column_stack([np.sin(3 * phi), 2 + np.cos(phi)])
    exact = np.column_stack([np.sin(3 * phi) * np.sin(1.5 * T) / (1.5 * T),
                             2 + np.cos(phi) * np.sin(0.5 * T) / (0.5 * T)])
    h2 = (2 * np.pi / n) ** 2
    np.testing.assert_allclose(_window_integral(a, phi, T, 0), exact, atol=9 * h2 / 12)
    np.testing.assert_allclose(_window_integral(a, phi, T, 0), axial_average(a, phi, T),
                               atol=9 * h2 / 12 + 3 * h2 / (4 * T))


def test_labels_follow_the_table_order():
    assert control_labels(3) == ("V1_0", "V1_1", "V1_2", "V2_0", "V2_1", "V2_2", "in", "out")


# ----------------------------------------------------------------------------------------
def test_partition_matches_dc_contact_lengths(spur):
    # length of each interfacial curve vs the length of the DC outline lying on the gear
    # outline (shapely), plus the casing-sealed half lands the DC outline does not carry
    _p, r, _tg, _ = spur
    g = r.geometry
    z = g.teeth
    e = outline_edges(g)
    L = np.hypot(*(e.p1 - e.p0).T)
    land = L[e.land].sum() / z                     # one tip land
    steps = [0, 3, 7, 12, 19]
    labels, _ = edge_labels(r, e, steps)
    assert labels.min() >= 0 and labels.max() <= 2 * z + 1
    errs = []
    for j, i in enumerate(steps):
        psi = r.phi[i] + 2 * np.pi * np.arange(z) / z
        polys = list(r.dc_polygons(1, psi)) + list(r.dc_polygons(2, psi))
        for gi, place in enumerate((g.gear1, g.gear2)):
            buf = shapely.LinearRing(place(r.phi[i])).buffer(1e-7)
            lab = labels[j, gi]
            mid = 0.5 * (place(r.phi[i], e.p0) + place(r.phi[i], e.p1))
            for c, P in enumerate(polys):
                parts = [q for q in shapely.get_parts(P) if q.area > 1e-6]
                ref = sum(shapely.intersection(q.exterior, buf).length for q in parts)
                mine = lab == c
                # sealed half lands: booked to the DC, outside its outline (addendum arc)
                ids = np.nonzero(mine & e.land)[0]
                off = ids[shapely.distance(P.boundary, shapely.points(mid[ids])) > 1e-7]
                errs.append(abs(L[mine].sum() - L[off].sum() - ref))
    errs = np.array(errs)
    # exact but where a DC is clipped at a tooth corner to a zero-width contact along the
    # land (no fluid of that DC next to the wall; booked to the variable area)
    assert np.median(errs) < 1e-6
    assert errs.max() < land + 2 * 0.02


def test_undeformed_sealed_spaces_follow_the_eq200_end_points(spur):
    # C(V1_k, gear 1) of a sealed undeformed space runs from the middle of the land of ring
    # tooth k to that of ring tooth k + 1: s, k of Eq 200 from the end points alone
    _p, r, tg, _ = spur
    g = r.geometry
    z, nt = g.teeth, g.tooth_points
    tip_half, _ = tooth_dimensions(g.ring, z, 0.5 * g.center_distance)
    c0, d0 = g.coast[1], g.drive[0]

    def land_mid(t):
        pts = g.ring[t * nt + c0: t * nt + d0 + 1]
        s = np.concatenate([[0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
        return np.array([np.interp(0.5 * s[-1], s, pts[:, 0]), np.interp(0.5 * s[-1], s, pts[:, 1])])

    mids = np.array([land_mid(t) for t in range(z)])
    checked = 0
    for i in (0, 5, 11, 100, 219):
        for gear, place, deformed in ((1, g.gear1, r.deformed1), (2, g.gear2, r.deformed2)):
            X = place(r.phi[i], mids)
            if gear == 2:
                X[:, 0] -= g.center_distance
                ang = wrap_angle(np.pi - np.arctan2(X[:, 1], X[:, 0]))   # from -x
            else:
                ang = np.arctan2(X[:, 1], X[:, 0])
            for j in range(z):                      # ring space j between teeth j, j + 1
                t1, t2 = j, (j + 1) % z
                k = j if gear == 1 else (-j) % z
                if deformed[i, k] or min(abs(ang[t1]), abs(ang[t2])) < g.opening_angle + tip_half + 0.05:
                    continue
                (x1, y1), (x2, y2) = X[t1], X[t2]
                c = k if gear == 1 else z + k
                got = tg.groups[i, gear - 1, c, :5]
                ref = [y2 - y1, -(x2 - x1), 0.5 * (x2 ** 2 - x1 ** 2), 0.5 * (y2 ** 2 - y1 ** 2),
                       0.5 * (x2 ** 2 + y2 ** 2 - x1 ** 2 - y1 ** 2)]
                np.testing.assert_allclose(got, ref, atol=1e-11)
                checked += 1
    assert checked > 50


def test_partition_tiles_over_the_pitches(spur):
    # the groups are computed on the first n/N steps and tiled; classify a later step directly
    _p, r, tg, _ = spur
    g = r.geometry
    e = outline_edges(g)
    i = 3 * (N_STEPS // g.teeth) + 7
    lab, _ = edge_labels(r, e, [i])
    for gi, place in enumerate((g.gear1, g.gear2)):
        P0, P1 = place(r.phi[i], e.p0), place(r.phi[i], e.p1)
        if gi == 1:
            P0[:, 0] -= g.center_distance
            P1[:, 0] -= g.center_distance
        eg = edge_groups(P0, P1)
        direct = np.stack([np.bincount(lab[0, gi], weights=eg[:, q], minlength=2 * g.teeth + 2)
                           for q in range(7)], axis=-1)
        np.testing.assert_allclose(tg.groups[i, gi], direct, atol=1e-10)


# ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("case", ["spur", "helical"])
def test_uniform_pressure_gives_no_net_load(spur, helical, case):
    rg = spur[3] if case == "spur" else helical[2]
    p = 1e7
    F, M = rg.forces(np.full(len(rg.labels), p))
    size = rg.width * 2 * 6.6765 * rg.module                    # H * outer diameter [m^2]
    assert np.abs(F).max() < 1e-12 * p * size
    assert np.abs(M).max() < 1e-12 * p * size * 6.6765 * rg.module
    # the single control areas carry loads of order p * size
    assert np.abs(rg.area[..., :2]).max() * p > 0.05 * p * size


def test_spur_has_no_axial_force_or_tilting_moment(spur):
    p, _r, tg, rg = spur
    assert np.all(rg.area[..., 2] == 0.0)
    assert np.all(rg.moment[..., :2] == 0.0)
    # and the helical integration tends to it as the helix rotation vanishes: the axial
    # force and the tilting moments go with Theta; for a window inside one step the
    # average of Eq 72 (axial_average: linear antiderivative) is the 1-2-1 filter of the
    # samples
    theta = 1e-4
    small = radial_groups(tg, p.module, p.width, theta)
    scale_a = np.abs(rg.area).max()
    scale_m = np.abs(rg.moment).max()
    def filt(a):
        return 0.25 * (np.roll(a, 1, 0) + 2 * a + np.roll(a, -1, 0))

    np.testing.assert_allclose(small.area[..., :2], filt(rg.area[..., :2]), atol=1e-10 * scale_a)
    np.testing.assert_allclose(small.moment[..., 2], filt(rg.moment[..., 2]),
                               atol=1e-10 * scale_m)
    assert np.abs(small.area[..., 2]).max() < 1e-3 * scale_a
    assert np.abs(small.moment[..., :2]).max() < 1e-3 * scale_m


def test_eq255_axial_force_over_torque_is_theta_over_h(helical):
    # A_z = IM_w Theta / H with IM_w the moment along each gear's rotation (-z, +z)
    _ph, _r, rg = helical
    T, H = rg.rotation, rg.width
    assert T > 0.5
    sense = np.array([-1.0, 1.0])[None, :, None]
    resid = rg.area[..., 2] - sense * rg.moment[..., 2] * T / H
    assert np.abs(resid).max() < 1e-12 * np.abs(rg.area[..., 2]).max()
    assert np.abs(rg.area[..., 2]).max() > 1e-6                  # [m^2]: not trivially zero


def _direct(groups, phi_fn, T, H, m):
    """Eqs 208-212 by direct quadrature over z of transverse groups given as a function of
    the section rotation: ``groups(x)`` -> (nz, 2, C, 7) module units."""
    z = np.linspace(0.0, H, 8001)
    G = groups(phi_fn + T * (0.5 - z / H)) * np.array([m, m, m * m, m * m, m * m, m ** 3, m ** 3])
    zeta = (z - 0.5 * H)[:, None, None]
    twist = np.array([T / H, -T / H])[None, :, None]
    s_x, s_y, k_x, k_y, k_r, j_x, j_y = (G[..., q] for q in range(7))
    area = np.stack([np.trapezoid(s_x, z, axis=0), np.trapezoid(s_y, z, axis=0),
                     np.trapezoid(twist * k_r, z, axis=0)], axis=-1)
    moment = np.stack([np.trapezoid(twist * j_y - zeta * s_y, z, axis=0),
                       np.trapezoid(zeta * s_x - twist * j_x, z, axis=0),
                       np.trapezoid(-(k_x + k_y), z, axis=0)], axis=-1)
    return area, moment


def test_helical_integration_matches_a_direct_axial_quadrature():
    # smooth synthetic transverse groups: the windows of Eqs 212/214 against M = r x F
    # integrated over z (checks the z <-> helix-rotation map, the twists and the signs)
    from gearmodel.chambers.forces import TransverseGroups

    n, C = 720, 4
    phi = np.linspace(0, 2 * np.pi, n, endpoint=False)
    rng = np.random.default_rng(5)
    amp = rng.normal(size=(2, C, 7))
    ph0 = rng.uniform(0, 2 * np.pi, size=(2, C, 7))
    harm = rng.integers(1, 4, size=(2, C, 7))

    def groups(x):
        x = np.asarray(x)[:, None, None, None]
        return amp * np.cos(harm * x + ph0) + 0.3 * amp

    tg = TransverseGroups(phi=phi, labels=("a", "b", "c", "d"), groups=groups(phi), teeth=1)
    m, H, T = 0.003, 0.03, 0.6
    rg = radial_groups(tg, m, H, T)
    for i in (0, 100, 555):
        area, moment = _direct(groups, phi[i], T, H, m)
        # O(h^2) of the sampled windows (h = 2 pi / 720)
        np.testing.assert_allclose(rg.area[i], area, atol=3e-4 * np.abs(area).max())
        np.testing.assert_allclose(rg.moment[i], moment, atol=3e-4 * np.abs(moment).max())


def test_ref2_helical_groups_match_a_direct_axial_quadrature(spur, helical):
    # the same on the Ref 2 groups (linear interpolation between the 220 steps; the groups
    # jump where an edge changes control area, so the two interpolations differ by O(h/Theta))
    _p, _r, tg, _ = spur
    _ph, _, rg = helical
    n = len(tg.phi)

    def groups(x):
        u = np.mod(x, 2 * np.pi) * n / (2 * np.pi)
        i0 = np.floor(u).astype(int) % n
        w = (u - np.floor(u))[:, None, None, None]
        return tg.groups[i0] * (1 - w) + tg.groups[(i0 + 1) % n] * w

    for i in (0, 37, 150):
        area, moment = _direct(groups, tg.phi[i], rg.rotation, rg.width, rg.module)
        np.testing.assert_allclose(rg.area[i], area, atol=0.03 * np.abs(area).max())
        np.testing.assert_allclose(rg.moment[i], moment, atol=0.03 * np.abs(moment).max())


# ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("case", ["spur", "helical"])
def test_port_pressure_torque_matches_eq260(spur, helical, case):
    if case == "spur":
        p, r, _, rg = spur
    else:
        p, r, rg = helical
    F, M = rg.forces(_port_pressure(r))
    # virtual work of gears turning in opposite senses: the driver's torque plus the driven
    # gear's carried through the contact, T = M_z1 - M_z2
    torque = M[:, 0, 2] - M[:, 1, 2]
    eq260 = DP * _displacement(p) / (2 * np.pi)                   # Ref 2: 70.9 / 68.1 N m
    assert torque.mean() == pytest.approx(eq260, rel=0.02)
    # each gear takes about half (Eq 261) and the fluid resists both rotations
    assert M[:, 0, 2].mean() == pytest.approx(0.5 * eq260, rel=0.05)
    assert M[:, 1, 2].mean() == pytest.approx(-0.5 * eq260, rel=0.05)
    if case == "helical":
        # Eq 256 per gear: F_z = M_w Theta / H, towards -z for Theta > 0 (Section 6.2)
        Fz = F[:, :, 2].mean(axis=0)
        Mw = np.array([-M[:, 0, 2].mean(), M[:, 1, 2].mean()])
        np.testing.assert_allclose(Fz, Mw * rg.rotation / rg.width, rtol=1e-9)
        assert np.all(Fz < 0)


def test_port_pressure_radial_force_points_to_the_inlet(spur):
    p, r, _, rg = spur
    F, _ = rg.forces(_port_pressure(r))
    mean = F.mean(axis=0)                                         # (2, 3) [N]
    scale = DP * p.width * 2 * r.geometry.outer_radius * p.module   # dp H D_a: 23.2 kN
    assert np.all(mean[:, 1] < 0)                                 # towards the inlet
    mag = np.hypot(mean[:, 0], mean[:, 1])
    assert np.all((mag > 0.2 * scale) & (mag < scale))            # Ref 2: 0.46 dp H D_a
    # gear 1 is pushed away from gear 2 and gear 2 from gear 1 (mirror images)
    assert mean[0, 0] < 0 < mean[1, 0]
    assert mean[0, 1] == pytest.approx(mean[1, 1], rel=1e-2)


def test_geometry_table_carries_the_force_groups(tmp_path):
    """The table stores the groups (SI), they survive save/load, and a uniform pressure on
    every control area still gives no net force or moment on either gear."""
    from gearmodel.chambers.table import GeometryTable, involute_table
    from gearmodel.data.design_files import load_design

    t = involute_table(load_design("ref2-spur"), n_steps=110)
    A, IM = t.forces["A"], t.forces["IM"]
    assert A.shape == (110, 2, 2 * 11 + 2, 3) and IM.shape == A.shape
    t.save(tmp_path / "t.npz")
    back = GeometryTable.load(tmp_path / "t.npz")
    assert np.array_equal(back.forces["A"], A) and np.array_equal(back.forces["IM"], IM)
    p = 1e7                                            # 100 bar everywhere
    scale_f = p * np.abs(A).max()
    scale_m = p * np.abs(IM).max()
    assert np.abs(p * A.sum(axis=2)).max() < 1e-9 * scale_f
    assert np.abs(p * IM.sum(axis=2)).max() < 1e-9 * scale_m
