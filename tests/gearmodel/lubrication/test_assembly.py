"""The direct P1 assembly of the film's forms against scikit-fem's generic assembly (the
reference), and its forms against closed forms on single triangles."""

from __future__ import annotations

import numpy as np
import pytest
from skfem import Basis, ElementTriP1, MeshTri

from gearmodel.lubrication.assembly import P1Forms, submatrix_map
from gearmodel.lubrication.mesh import face_mesh
from gearmodel.lubrication.reynolds import FilmSolver


def _tilted_state(mesh, seed=3):
    """A film state with every term on: a tilted gap with a squeeze rate, a pressure-dependent
    density and viscosity, the rotation flux linearised about a nonuniform field."""
    x, y = mesh.points[:, 0], mesh.points[:, 1]
    rng = np.random.default_rng(seed)
    h = 20e-6 + 4e-4 * (0.7 * x - 0.4 * y)
    hdot = 1e-3 * (0.3 * x + 0.5 * y)
    p = 1e5 + 2e7 * rng.random(len(x))
    rho = 870.0 * (1.0 + p / 1.6e9)
    mu = 0.04 * np.exp(2e-8 * p)
    return h, hdot, rho, mu, rho / 1.6e9, p


@pytest.fixture(scope="module")
def face():
    ang = 2.0 * np.pi * np.arange(720) / 720
    ring = 20e-3 * (1.0 + 0.05 * np.cos(12 * ang))[:, None] * np.column_stack(
        [np.cos(ang), np.sin(ang)])
    mesh = face_mesh(ring, 6e-3, 2400)
    nb_o, nb_i = len(mesh.outer), len(mesh.inner)
    B = np.zeros((nb_o + nb_i, 3))
    th = np.arctan2(mesh.points[mesh.outer, 1], mesh.points[mesh.outer, 0])
    B[np.arange(nb_o), (th > 0).astype(int)] = 1.0        # two spaces: upper and lower half
    B[nb_o:, 2] = 1.0                                     # the bore
    return mesh, B


@pytest.mark.parametrize("omega", [210.0, -210.0])
def test_direct_assembly_equals_scikit_fem(face, omega):
    mesh, B = face
    direct = FilmSolver(mesh, B)
    ref = FilmSolver(mesh, B, like=direct, assembly="skfem")
    h, hdot, rho, mu, drho, p = _tilted_state(mesh)
    a = direct.solve(h, hdot, rho, mu, omega, drho=drho, p_lin=p)
    b = ref.solve(h, hdot, rho, mu, omega, drho=drho, p_lin=p)
    for name in ("P", "p0", "pw", "L", "q0", "qw", "force", "torque"):
        x, y = np.asarray(getattr(a, name)), np.asarray(getattr(b, name))
        assert np.allclose(x, y, rtol=1e-10, atol=1e-12 * np.max(np.abs(y))), name
    for name in ("force0", "force_w", "torque0", "torque_w"):
        assert getattr(a, name) == pytest.approx(getattr(b, name), rel=1e-10, abs=1e-14)
    for ta, tb in zip(a.mx + a.my, b.mx + b.my):
        assert np.allclose(ta, tb, rtol=1e-10, atol=1e-16)
    for sa, sb in zip(a.shear, b.shear):
        for x, y in zip(sa, sb):
            assert np.allclose(x, y, rtol=1e-10, atol=1e-16)


def test_direct_forms_on_one_triangle_against_closed_forms():
    # the unit right triangle (0,0), (1,0), (0,1): area 1/2, P1 stiffness and mass known
    m = MeshTri(np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]), np.array([[0], [1], [2]]))
    forms = P1Forms(Basis(m, ElementTriP1(), intorder=4))
    one = np.ones_like(forms.dx)
    K = forms.diffusion(2.0 * one).toarray()
    assert np.allclose(K, 2.0 * 0.5 * np.array([[2, -1, -1], [-1, 1, 0], [-1, 0, 1]]))
    # int v dA = A / 3 for every vertex; int x v dA = A (2 x_i + sum of the others) / 12
    assert np.allclose(forms.source(one), [1 / 6] * 3)
    x = forms.interpolate(np.array([0.0, 1.0, 0.0]))
    assert np.allclose(forms.source(x), 0.5 * np.array([1, 2, 1]) / 12)
    # int dv/dx dA = A grad_x(v): (-1, 1, 0) / 2
    assert np.allclose(forms.flux(one, 0 * one), [-0.5, 0.5, 0.0])
    # advection with a = 1, u = (2, 0): A[i, j] = int (phi_j) dphi_i/dx = grad_x(i) A / 3
    A = forms.advection(one, 2.0 * one, 0 * one).toarray()
    assert np.allclose(A, np.outer([-1, 1, 0], [1, 1, 1]) / 6)
    assert forms.integral(one) == pytest.approx(0.5)


def test_submatrix_map_takes_the_entries_of_any_matrix_on_the_pattern(face):
    mesh, B = face
    forms = FilmSolver(mesh, B).forms
    rows = np.arange(0, forms.N, 3)
    cols = np.arange(1, forms.N, 2)
    sub, take = submatrix_map(forms.pattern, rows, cols, "csc")
    M = forms.diffusion(forms.interpolate(np.linspace(1.0, 2.0, forms.N)))
    got = sub.copy()
    got.data = M.data[take]
    assert np.allclose(got.toarray(), M.toarray()[rows][:, cols], rtol=0, atol=0)
