"""The four lateral films of a pump (Section 5.9): face meshes, control-area assignment, mass
conservation, the fixed-gap formula as a limiting case, and the settings' errors."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import shapely

from gearmodel.chambers.revolution import chamber_areas
from gearmodel.chambers.table import involute_table_from_chambers, tip_angles
from gearmodel.data.design_files import load_design
from gearmodel.errors import InputError
from gearmodel.fluid import get_fluid
from gearmodel.fluid.table import TabulatedFluid
from gearmodel.lubrication.films import (
    FACES,
    LateralFilms,
    LateralSettings,
    face_outline,
)
from gearmodel.lubrication.mesh import FaceMesh, face_mesh
from gearmodel.lubrication.reynolds import FilmSolver
from gearmodel.network.builder import build_network
from gearmodel.network.settings import LeakageSettings, PortSettings
from gearmodel.simulation.model import _initial_pressures
from gearmodel.simulation.options import OperatingPoint

OP = OperatingPoint(speed_rpm=2000, inlet_pressure=1e5, outlet_pressure=201e5)


def _pump(name, steps):
    pair = load_design(name)
    table = involute_table_from_chambers(
        pair, chamber_areas(pair, n_steps=steps, casing_radius=19.32e-3 / pair.module),
        outlines=False)
    props = TabulatedFluid(get_fluid("iso-vg46-table11"), p_max=400e5)
    ports = PortSettings(**PortSettings().resolved(table))
    leak = LeakageSettings()
    fixed = build_network(table, "VT", leak, ports, None, None)
    net = build_network(table, "VT", dataclasses.replace(leak, lateral_gap=0.0), ports, None,
                        None)
    return pair, table, props, fixed, net


@pytest.fixture(scope="module")
def spur():
    return _pump("ref2-spur", 110)


@pytest.fixture(scope="module")
def helical():
    return _pump("ref2-helical", 143)


def test_gear_face_mesh_is_conforming_and_near_equilateral(spur):
    pair, table, *_ = spur
    ring = face_outline(pair, table)
    for n in (600, 2400):
        m = face_mesh(ring, 0.6 * table.root_radius, n)
        # the triangle count within 15 % of the target, every angle above 15 deg
        assert abs(m.n_triangles - n) < 0.15 * n
        assert np.degrees(m.min_angle()) > 15.0
        P = m.points[m.triangles]
        area = 0.5 * np.sum((P[:, 1, 0] - P[:, 0, 0]) * (P[:, 2, 1] - P[:, 0, 1])
                            - (P[:, 1, 1] - P[:, 0, 1]) * (P[:, 2, 0] - P[:, 0, 0]))
        assert area == pytest.approx(m.area, rel=1e-9)        # all counter-clockwise
        # the meshed face is the gear face minus the bore within the chord error of the
        # resampled rings (0.53 % at 600 triangles, 0.2 % at 2400)
        full = shapely.Polygon(ring).area - np.pi * (0.6 * table.root_radius) ** 2
        assert m.area == pytest.approx(full, rel=2.0 * m.spacing / table.root_radius * 0.05)
    with pytest.raises(InputError, match="shaft bore radius"):
        face_mesh(ring, 1.1 * table.root_radius, 600)


def test_rectangle_film_is_the_fixed_gap_formula():
    # a channel of length L and width b with fixed end pressures and walls along the sides:
    # the film's flow is the gap formula rho h^3 b dp / (12 mu L), P1-exact (linear field)
    Lc, b, h, mu, rho = 4e-3, 10e-3, 15e-6, 0.03, 860.0
    nx, ny = 41, 21
    X, Y = np.meshgrid(np.linspace(0, Lc, nx), np.linspace(0, b, ny))
    pts = np.column_stack([X.ravel(), Y.ravel()])
    idx = np.arange(nx * ny).reshape(ny, nx)
    a, bb, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    tri = np.vstack([np.column_stack([a, bb, c]), np.column_stack([a, c, d])])
    ring = np.concatenate([idx[0, :], idx[1:, -1], idx[-1, -2::-1], idx[-2:0:-1, 0]])
    mesh = FaceMesh(pts, tri, ring, np.zeros(0, dtype=int), Lc / (nx - 1), Lc * b)
    B = np.zeros((len(ring), 2))
    x = pts[ring, 0]
    B[x == 0.0, 0] = 1.0
    B[x == Lc, 1] = 1.0
    fm = FilmSolver(mesh, B).solve(np.full(len(pts), h), np.zeros(len(pts)),
                                   np.full(len(pts), rho), np.full(len(pts), mu), 0.0)
    q = fm.flows(np.array([50e5, 1e5]))
    assert q[1] == pytest.approx(rho * h ** 3 * b * 49e5 / (12.0 * mu * Lc), rel=1e-9)
    assert q.sum() == pytest.approx(0.0, abs=1e-12 * q[1])
    # the shear force of the pressure flow on the gear surface: -int (h/2) dp/dx dA =
    # (h/2) (p_1 - p_2) b towards the low pressure (Eq 221 at the gear surface)
    (sx, sx0, _), (sy, sy0, _) = fm.shear
    g = np.array([50e5, 1e5])
    assert sx @ g + sx0 == pytest.approx(0.5 * h * 49e5 * b, rel=1e-9)
    assert abs(sy @ g + sy0) < 1e-9 * 0.5 * h * 49e5 * b


def _films(pump, **kw):
    pair, table, props, fixed, net = pump
    settings = LateralSettings(model="reynolds", mesh="coarse", **kw)
    return LateralFilms(table, net, settings, pair, OP, props, 0.6 * table.root_radius)


def test_boundary_nodes_take_the_pressure_of_their_tooth_space(spur, helical):
    for pump in (spur, helical):
        pair, table, props, fixed, net = pump
        films = _films(pump)
        z = table.teeth
        phi = 0.3
        for f, (gname, face, delta) in enumerate(FACES):
            g = 0 if gname == "driver" else 1
            R, _ = films._frame(g, face, phi)
            solver = films.solvers[g]
            X = films.mesh.points[solver.bnodes] @ R.T
            ang = np.arctan2(X[:, 1], X[:, 0])
            k = np.argmax(solver.B[:, :z], axis=1)
            on_space = solver.B[:, :z].sum(axis=1) > 0
            # the spaces' centres: half-way between the tips of the teeth k-1 and k, at the
            # transverse section of the face (helix: phi + Theta (1/2 - z/H))
            pf = phi + films.face_offset[face]
            th = np.asarray(tip_angles(np.array([pf]), z, films.phase2)[g][0])
            centre = np.angle(np.exp(1j * th) + np.exp(1j * np.roll(th, 1)))
            d = np.angle(np.exp(1j * (ang[on_space] - centre[k[on_space]])))
            assert np.max(np.abs(d)) < np.pi / z + 1e-9, (gname, face)


def test_films_conserve_mass_and_a_spur_pair_has_no_axial_load(spur):
    pair, table, props, fixed, net = spur
    films = _films(spur)
    p = _initial_pressures(table, net, OP)
    films.update(0.0, p)
    Q, qd = films.flows(p[:, None])
    # no squeeze: every kg that leaves the chambers goes to the drain
    assert Q.sum() == pytest.approx(-qd[0], rel=1e-9)
    assert qd[0] > 0.0
    # spur: the top and bottom films see the same pressures and cancel on each gear
    F = films.fa @ p + films.fb
    one = abs(float(films.maps[0].force @ (films.Wn[0] @ p + films.gb) + films.maps[0].force0))
    assert np.all(np.abs(F) < 1e-9 * one)


def test_film_conductances_against_the_fixed_gap_connections(spur):
    # centred, untilted, no wedge: the film between a space and the shaft agrees with DL's
    # rectangle within 15 %; between neighbouring spaces the film conducts 1.3-1.7 times LL's
    # rectangle (the tooth is thicker below the pitch circle and the body below the root
    # connects the spaces too), see the README's lateral-film section
    pair, table, props, fixed, net = spur
    films = _films(spur, wedge=False)
    p = _initial_pressures(table, net, OP)
    films.update(0.0, p)
    z = table.teeth
    fm = films.maps[1]
    nu = float(props.state(np.array([[np.mean(p)]]))[2][0, 0])
    adj = -np.mean([fm.L[k, (k + 1) % z] for k in range(z)]) * nu
    drain = -np.mean(fm.L[:z, z]) * nu
    ll = np.mean([fixed.g_cond[0, j] for j, n in enumerate(fixed.g_names) if n.startswith("LL_top")])
    dl = np.mean([fixed.g_cond[0, j] for j, n in enumerate(fixed.g_names) if n.startswith("DL_top")])
    assert drain == pytest.approx(dl, rel=0.15)
    assert 1.2 * ll < adj < 2.0 * ll


def test_lateral_settings_name_the_field_and_range():
    with pytest.raises(InputError, match=r"lateral.model = 'film': allowed fixed, reynolds"):
        LateralSettings(model="film")
    with pytest.raises(InputError, match=r"lateral.gap_um = 0.1: allowed \[0.5, 500\] um"):
        LateralSettings(model="reynolds", gap=0.1e-6)
    with pytest.raises(InputError, match=r"lateral.mesh = 'huge'"):
        LateralSettings(model="reynolds", mesh="huge")
    with pytest.raises(InputError, match=r"lateral.pistons_mm"):
        LateralSettings(model="reynolds", pistons=(0.012, -0.001))
    with pytest.raises(InputError, match=r"lateral.steps"):
        LateralSettings(model="reynolds", steps=5)
    with pytest.raises(InputError, match=r"lateral.axial = 'floating'"):
        LateralSettings(model="reynolds", axial="floating")


def test_face_force_converges_with_the_mesh(helical):
    # Figure 151 on Ref 2 helical (the README gives the revolution means of the periodic run:
    # 0.17 % between 2290 and 9350 triangles): at one state, the driver top film's force moves
    # by less than 2 % between the two finest of three meshes, and less than between the
    # coarser pair
    pair, table, props, fixed, net = helical
    p = _initial_pressures(table, net, OP)
    forces = []
    for n in (300, 1200, 4800):
        films = LateralFilms(table, net, LateralSettings(model="reynolds", mesh=n), pair, OP,
                             props, 0.6 * table.root_radius)
        films.update(0.0, p)
        films.update(0.0, p)
        fm = films.maps[0]
        forces.append(fm.force @ (films.Wn[0] @ p + films.gb) + fm.force0)
    d1, d2 = abs(forces[1] / forces[0] - 1.0), abs(forces[2] / forces[1] - 1.0)
    assert d2 < 0.02 and d2 < d1


def test_cchgp_faces_follow_the_sealing_surface():
    """Ref 3 (CCHGP): the face outline is the chamber model's gear 1 at phi = 0; the rounded
    tip's wall is the arc within twice the tip clearance; a face's boundary groups take the
    upper DC of a space while the face's section is before its sealing phase (Table 9) and
    its lower DC after it; the films conserve mass (the drain closes the reaction fluxes)."""
    from gearmodel.chambers.cchgp import pair_geometry
    from gearmodel.chambers.table import cchgp_table
    from gearmodel.lubrication.films import tip_wall

    z = 8
    table = cchgp_table(z, np.radians(28.0), 4e-3, 32e-3, np.radians(21.44), n_steps=160,
                        casing_radius=18.78e-3, opening_angle=np.radians(70.0), outlines=False)
    ring = face_outline(None, table)
    g = pair_geometry(z, np.radians(28.0))
    ref = shapely.Polygon(g.gear1(np.array([0.0]), g.ring)[0] * table.module)
    # the two outlines are built with different point counts (41 / 101 arc points)
    assert ref.symmetric_difference(shapely.Polygon(ring)).area < 1e-4 * ref.area
    wall, half = tip_wall(table, ring)
    assert half is None
    assert wall == pytest.approx(2 * table.outer_radius - table.casing_radius, abs=1e-9)
    props = TabulatedFluid(get_fluid("iso-vg46-table11"), p_max=1000e5)
    ports = PortSettings(**PortSettings().resolved(table))
    net = build_network(table, "VT", LeakageSettings(lateral_gap=0.0), ports, None, None)
    films = LateralFilms(table, net, LateralSettings(model="reynolds", mesh="coarse"), None,
                         OP, props, 0.6 * table.root_radius)
    up = table.fractions["up1"]
    v1, v3 = net.dc_slices["V1"].start, net.dc_slices["V3"].start
    for i in (0, 7, 33, 101):
        W = films.face_maps(table.phi[i])
        for f, (gname, face, _) in enumerate(FACES):
            if gname != "driver":
                continue
            cols = np.argmax(W[f][:z], axis=1)
            upper = up[i] > 0.0 if face == "top" else up[i] >= 1.0
            np.testing.assert_array_equal(cols, np.where(upper, v1, v3) + np.arange(z))
    rng = np.random.default_rng(1)
    p = 1e5 + 200e5 * rng.random(net.n_states)
    films.update(0.001, p)
    Q, qd = films.flows(p[:, None])
    assert abs(Q.sum() + qd[0]) < 1e-9 * np.abs(Q).sum()
