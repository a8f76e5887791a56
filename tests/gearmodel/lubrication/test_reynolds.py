"""The lateral-film solver (Section 5.9) against closed forms: the annulus with fixed pressures
(log profile), the squeeze-film annulus load and the moment of a rotating face against a tilted
one."""

from __future__ import annotations

import numpy as np
import pytest

from gearmodel.lubrication.mesh import face_mesh
from gearmodel.lubrication.reynolds import FilmSolver

RO, RI = 20e-3, 6e-3
MU, RHO, H0 = 0.04, 870.0, 20e-6


@pytest.fixture(scope="module")
def annulus():
    ang = 2.0 * np.pi * np.arange(1440) / 1440
    ring = RO * np.column_stack([np.cos(ang), np.sin(ang)])
    mesh = face_mesh(ring, RI, 16000)
    nb_o, nb_i = len(mesh.outer), len(mesh.inner)
    B = np.zeros((nb_o + nb_i, 2))
    B[:nb_o, 0] = 1.0          # group 0: outer circle, group 1: bore
    B[nb_o:, 1] = 1.0
    return mesh, FilmSolver(mesh, B)


def _state(mesh, h=None, hdot=0.0):
    n = len(mesh.points)
    h = np.full(n, H0) if h is None else h
    return h, np.full(n, hdot), np.full(n, RHO), np.full(n, MU)


def test_annulus_log_profile_and_flow(annulus):
    mesh, solver = annulus
    fm = solver.solve(*_state(mesh), omega=0.0)
    g = np.array([200e5, 1e5])
    p = fm.field(g)
    r = np.hypot(*mesh.points.T)
    exact = g[1] + (g[0] - g[1]) * np.log(r / RI) / np.log(RO / RI)
    # P1 elements at 16000 triangles (0.4 mm): nodal error O(h^2 |p''|), largest at the bore
    assert np.max(np.abs(p - exact)) / (g[0] - g[1]) < 1e-3
    q = fm.flows(g)
    q_exact = 2.0 * np.pi * RHO * H0 ** 3 / (12.0 * MU) * (g[0] - g[1]) / np.log(RO / RI)
    # mass conservation to round-off; the flux within 1e-3 (the inscribed polygons)
    assert abs(q.sum()) < 1e-12 * q_exact
    assert q[1] == pytest.approx(q_exact, rel=1e-3)
    # the map: a uniform pressure drives no flow, L symmetric
    assert np.allclose(fm.L.sum(axis=1), 0.0, atol=1e-9 * np.abs(fm.L).max())
    assert np.allclose(fm.L, fm.L.T, atol=1e-9 * np.abs(fm.L).max())


def _squeeze_load(hdot):
    return (3.0 * np.pi * MU * (-hdot) / (2.0 * H0 ** 3)
            * (RO ** 4 - RI ** 4 - (RO ** 2 - RI ** 2) ** 2 / np.log(RO / RI)))


def test_squeeze_film_annulus_load(annulus):
    mesh, solver = annulus
    hdot = -2e-4
    fm = solver.solve(*_state(mesh, hdot=hdot), omega=0.0)
    W = _squeeze_load(hdot)
    assert fm.force0 == pytest.approx(W, rel=1e-2)
    # the axial-velocity column is the same squeeze per unit rate
    fm0 = solver.solve(*_state(mesh), omega=0.0)
    assert fm0.force_w * hdot == pytest.approx(W, rel=1e-2)
    # the squeezed volume leaves through the boundaries: sum of flows = -rho hdot A
    assert fm.flows(np.zeros(2)).sum() == pytest.approx(-RHO * hdot * mesh.area, rel=1e-9)


def test_moment_of_a_rotating_face_against_a_tilted_one(annulus):
    mesh, solver = annulus
    alpha, omega = 1e-3 * H0 / RO, 200.0          # tilt [rad]: 1e-3 of the gap at r_o
    h = H0 + alpha * mesh.points[:, 1]
    fm = solver.solve(*_state(mesh, h=h), omega=omega)
    # linearised (h^3 -> h0^3): lap(p) = C x, C = 6 mu omega alpha / h0^3; p = f(r) cos(theta),
    # f = C r^3 / 8 + A r + B / r with f(r_i) = f(r_o) = 0; int p x dA = pi int f r^2 dr
    C = 6.0 * MU * omega * alpha / H0 ** 3
    A, B = np.linalg.solve([[RI, 1.0 / RI], [RO, 1.0 / RO]], [-C * RI ** 3 / 8, -C * RO ** 3 / 8])
    Mx = np.pi * (C * (RO ** 6 - RI ** 6) / 48 + A * (RO ** 4 - RI ** 4) / 4
                  + B * (RO ** 2 - RI ** 2) / 2)
    assert fm.mx[1] == pytest.approx(Mx, rel=1e-2)
    # no net force and no moment about x at first order in the tilt
    assert abs(fm.force0) < 1e-2 * abs(Mx) / RO
    assert abs(fm.my[1]) < 1e-2 * abs(Mx)


def test_couette_torque_of_a_parallel_annulus(annulus):
    mesh, solver = annulus
    omega = -150.0
    fm = solver.solve(*_state(mesh), omega=omega)
    # int mu |omega| r^2 / h dA = pi mu |omega| (r_o^4 - r_i^4) / (2 h); no gradient part at
    # equal boundary pressures
    exact = np.pi * MU * abs(omega) * (RO ** 4 - RI ** 4) / (2.0 * H0)
    assert fm.torque0 + fm.torque @ np.array([1e5, 1e5]) == pytest.approx(exact, rel=2e-3)


def test_shear_force_of_a_pressure_drop_over_a_parallel_annulus(annulus):
    mesh, solver = annulus
    fm = solver.solve(*_state(mesh), omega=80.0)
    # axisymmetric: no net in-plane force, the Couette drag cancels around the axis and the
    # radial pressure gradient integrates to zero
    g = np.array([200e5, 1e5])
    for vec, c0, cw in fm.shear:
        f = vec @ g + c0
        assert abs(f) < 1e-6 * np.pi * MU * 80.0 * RO ** 3 / H0 + 1e-9 * 200e5 * H0 * RO


def test_compressible_rotation_flux_converges_to_the_nonlinear_balance():
    """The rotation flux of a compressible film, rho(p) h u / 2, at a 2 um gap: the passes with
    its density linearised (drho, p_lin) converge to a field that satisfies the nonlinear
    mass balance (assembled here with rho(p) in both terms), where the passes with the density
    lagged by one pass diverge (a gassy oil, K = 2e8 Pa: their loop gain, of order
    6 mu U L / (h^2 K), is above one here; at K = 1e9 Pa they still converge, by 0.2 a pass)."""
    from skfem import BilinearForm, LinearForm, asm
    from skfem.helpers import dot, grad

    ang = 2.0 * np.pi * np.arange(720) / 720
    mesh = face_mesh(RO * np.column_stack([np.cos(ang), np.sin(ang)]), RI, 2000)
    nb_o, nb_i = len(mesh.outer), len(mesh.inner)
    B = np.zeros((nb_o + nb_i, nb_o + 1))
    B[np.arange(nb_o), np.arange(nb_o)] = 1.0                    # every outer node its own
    B[nb_o:, nb_o] = 1.0
    solver = FilmSolver(mesh, B)
    theta = np.arctan2(*mesh.points[mesh.outer][:, ::-1].T)
    g = np.append(100e5 + 90e5 * np.cos(theta), 1e5)
    bulk, h, omega = 2e8, 2e-6, 200.0
    n = len(mesh.points)
    hh, mu = np.full(n, h), np.full(n, MU)

    def rho(p):
        return RHO * np.exp((p - 1e5) / bulk)

    def passes(newton, k):
        p = np.full(n, g.mean())
        steps = []
        for _ in range(k):
            lin = dict(drho=rho(p) / bulk, p_lin=p) if newton else {}
            q = solver.solve(hh, 0.0 * hh, rho(p), mu, omega, **lin).field(g)
            steps.append(np.max(np.abs(q - p)))
            p = q
        return p, steps

    p, steps = passes(True, 8)
    assert steps[-1] < 1e-6 * 1e5                    # converged to 1e-6 bar, quadratically
    _, lagged = passes(False, 8)
    assert lagged[-1] > lagged[1] > 1e5              # each pass moves the field further
    # the nonlinear balance at the interior nodes, assembled independently
    b = solver.basis
    rq, hq = b.interpolate(rho(p)), b.interpolate(hh)
    xq, yq = np.asarray(b.global_coordinates())
    ux, uy = -omega * yq, omega * xq

    @BilinearForm
    def diff(u, v, w):
        return w["c"] * dot(grad(u), grad(v))

    @LinearForm
    def rot(v, w):
        return w["rh"] * 0.5 * (w["ux"] * grad(v)[0] + w["uy"] * grad(v)[1])

    K = asm(diff, b, c=rq * hq ** 3 / (12.0 * MU))
    F = asm(rot, b, rh=rq * hq, ux=ux, uy=uy)
    interior = np.setdiff1d(np.arange(n), np.concatenate([mesh.outer, mesh.inner]))
    r = (K @ p - F)[interior]
    assert np.max(np.abs(r)) < 1e-6 * np.max(np.abs(F[interior]))
