"""Steady compressible Reynolds equation of a lateral film (Eqs 215-222) by linear finite
elements (scikit-fem) on a :class:`gearmodel.lubrication.mesh.FaceMesh`.

scikit-fem (BSD-3, pure numpy/scipy, installs from a wheel) gives the basis and quadrature on
the fixed mesh; the forms are assembled directly on its P1 triangles
(:class:`gearmodel.lubrication.assembly.P1Forms`, ten times faster than scikit-fem's generic
``asm``, which stays as the reference: ``FilmSolver(assembly="skfem")``). Every film state
(gap heights, squeeze rates, density and viscosity) is one assembly and one sparse LU
factorisation (scipy's SuperLU). The film is then an affine map from the
pressures of its boundary control areas ``g`` and the gear's axial velocity ``w`` to the
pressure field, the mass flows into the control areas, the axial force, the tilting moments
and the torque loss (:class:`FilmMap`): the lumped model evaluates that map at every
right-hand-side call, so the films are coupled implicitly to the chamber pressures.

Equation (weak form, Dirichlet on the whole boundary)::

    int c grad(p).grad(v) dA = int rho h (u / 2).grad(v) dA - int rho hdot v dA,
    c = rho h^3 / (12 mu),

the conservative form of Eq 215, ``div(-c grad p + rho h u / 2) + rho hdot = 0`` (Eq 215 as
printed drops ``(h / 2) u.grad(rho)``, which vanishes at a uniform density). ``u`` is the
velocity of the gear surface relative to the bushing (Eq 216, ``Omega x r``; the bushing is at
rest) and ``hdot`` the rate of the gap at a point fixed to the bushing (Eq 218). The gear frame
of the mesh is a rotation of the bushing frame, which leaves the equation unchanged: the gap
and its rate are evaluated at the nodes' bushing-frame positions and ``u`` in gear-frame
components.

Shear (Eqs 221-222): Eq 222 of [1] reads ``tau = -(h/2) grad p + (mu/h) v``; that is the
fluid's stress on the bushing (the wall at rest). On the gear surface, which moves with ``v``,
the fluid's stress is ``-(h/2) grad p - (mu/h) v``: the shear force on the gear is its
integral, and the torque against the rotation ``int sign(Omega) (r x ((h/2) grad p + mu v /
h))_z dA``. Eq 221's ``M_z = int |r x tau| dA`` takes the signed z-component, not the
magnitude (an absolute value would count opposing local torques as loss).

The mass flow leaving the film into a boundary control area is the consistent (reaction)
flux ``-sum_i (K p - F)_i`` over its boundary nodes: exact to round-off in the balance
``sum of the flows = -int rho hdot dA``.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy.sparse.linalg import splu
from skfem import Basis, BilinearForm, ElementTriP1, LinearForm, MeshTri, asm
from skfem.helpers import dot, grad

from gearmodel.lubrication.assembly import P1Forms, submatrix_map

__all__ = ["ASSEMBLIES", "FilmMap", "FilmSolver"]

#: the assemblies of :class:`FilmSolver`
ASSEMBLIES = ("direct", "skfem")


@BilinearForm
def _diffusion(u, v, w):
    return w["c"] * dot(grad(u), grad(v))


@BilinearForm
def _mass(u, v, w):
    return u * v


@LinearForm
def _wedge(v, w):
    # rho h (u / 2) . grad(v)
    return w["rh"] * 0.5 * (w["ux"] * grad(v)[0] + w["uy"] * grad(v)[1])


@BilinearForm
def _advection(u, v, w):
    # (drho/dp) p h (u / 2) . grad(v): the density wedge's dependence on the pressure
    return w["ah"] * 0.5 * u * (w["ux"] * grad(v)[0] + w["uy"] * grad(v)[1])


@LinearForm
def _source(v, w):
    return w["s"] * v


@LinearForm
def _grad_x(v, w):
    # (h / 2) dv/dx, (h / 2) dv/dy: the pressure-gradient part of the shear force
    return 0.5 * w["h"] * grad(v)[0]


@LinearForm
def _grad_y(v, w):
    return 0.5 * w["h"] * grad(v)[1]


@LinearForm
def _spin(v, w):
    # (h / 2) (x dv/dy - y dv/dx): the pressure-gradient part of the shear torque
    return 0.5 * w["h"] * (w["x"] * grad(v)[1] - w["y"] * grad(v)[0])


@dataclasses.dataclass
class FilmMap:
    """Affine map of one film state: ``p = P g + p0 + pw w`` and its integrals.

    ``g`` (G,) are the control-area pressures [Pa] and ``w`` the axial velocity [m/s] that
    enters the squeeze term as ``hdot = delta w`` (the sign ``delta`` of Eq 219 is folded in).

    Attributes
    ----------
    P, p0, pw : ndarray (N, G), (N,), (N,)
        Nodal pressure field.
    L, q0, qw : ndarray (G, G), (G,), (G,)
        Mass flows into the control areas ``Q = -(L g + q0 + qw w)`` [kg/s]. ``L`` is
        symmetric with zero row sums (a uniform pressure drives no flow).
    force, force0, force_w : ndarray (G,), float, float
        ``int p dA`` [N] (the face's normal force, without the sign of Eq 220).
    mx, my : tuple of (ndarray (G,), float, float)
        ``int p x dA``, ``int p y dA`` [N m] in the gear frame.
    torque, torque0, torque_w : ndarray (G,), float, float
        Torque [N m] the film puts against the gear's rotation (Eqs 221-222, shear at the gear
        surface).
    shear : tuple of two (ndarray (G,), float, float)
        In-plane shear force [N] of the film on the gear, ``(F_x, F_y)`` in the gear frame
        (Eq 221 with the gear-surface stress ``-(h/2) grad p - mu u / h``).
    h_min : float
        Smallest gap [m] on the face.
    """

    P: np.ndarray
    p0: np.ndarray
    pw: np.ndarray
    L: np.ndarray
    q0: np.ndarray
    qw: np.ndarray
    force: np.ndarray
    force0: float
    force_w: float
    mx: tuple
    my: tuple
    torque: np.ndarray
    torque0: float
    torque_w: float
    h_min: float
    shear: tuple = ()

    def field(self, g, w=0.0):
        return self.P @ g + self.p0 + self.pw * w

    def flows(self, g, w=0.0):
        """Mass flows into the control areas [kg/s] (G,) or (G, m) for ``g`` (G,) or (G, m)."""
        return -(self.L @ g + _col(self.q0, g) + _col(self.qw, g) * w)


def _col(v, g):
    """``v`` (G,) shaped to broadcast against ``g`` (G,) or (G, m)."""
    return v if np.ndim(g) == 1 else v[:, None]


class FilmSolver:
    """Finite-element Reynolds solver on one face mesh.

    Parameters
    ----------
    mesh : FaceMesh
    boundary_weights : ndarray (N_b, G)
        For every boundary node (``mesh.outer`` then ``mesh.inner``) the weights of the
        control-area pressures that set its pressure (rows sum to 1), or a row of zeros for a
        node on a wall (no flux through the boundary there).
    like : FilmSolver, optional
        A solver on the same mesh whose basis, quadrature and mass matrix are reused (the
        other gear's, with other boundary weights).
    assembly : {"direct", "skfem"}
        How a film state's forms are assembled: ``"direct"``
        (:class:`gearmodel.lubrication.assembly.P1Forms`, the default) or scikit-fem's generic
        ``asm`` (the reference, ten times slower; the simulator's ``kernel: numpy``).
    """

    def __init__(self, mesh, boundary_weights, like=None, assembly="direct"):
        if assembly not in ASSEMBLIES:
            raise ValueError(f"FilmSolver: assembly = {assembly!r}: allowed "
                             f"{', '.join(ASSEMBLIES)}")
        self.assembly = assembly
        self.mesh = mesh
        N = len(mesh.points)
        bnodes = np.concatenate([mesh.outer, mesh.inner]).astype(int)
        B = np.asarray(boundary_weights, dtype=float)
        if B.shape[0] != len(bnodes):
            raise ValueError("FilmSolver: one weight row per boundary node")
        # a boundary node with no weights is free: zero normal flux (natural condition)
        fixed = B.sum(axis=1) > 0.0
        self.bnodes, self.B = bnodes[fixed], B[fixed]
        interior = np.ones(N, dtype=bool)
        interior[self.bnodes] = False
        self.inodes = np.flatnonzero(interior)
        if like is not None:
            if like.mesh is not mesh:
                raise ValueError("FilmSolver: like= needs a solver on the same mesh")
            for k in ("basis", "xq", "yq", "M", "w_area", "w_x", "w_y", "r2q", "forms"):
                setattr(self, k, getattr(like, k))
            self._blocks()
            return
        m = MeshTri(np.ascontiguousarray(mesh.points.T), np.ascontiguousarray(mesh.triangles.T))
        self.basis = Basis(m, ElementTriP1(), intorder=4)
        xq = np.asarray(self.basis.global_coordinates())
        self.xq, self.yq = xq[0], xq[1]
        self.M = asm(_mass, self.basis).tocsr()
        self.w_area = self.M @ np.ones(N)
        self.w_x = self.M @ mesh.points[:, 0]
        self.w_y = self.M @ mesh.points[:, 1]
        self.r2q = self.xq ** 2 + self.yq ** 2
        self.forms = P1Forms(self.basis)
        self._blocks()

    def _blocks(self):
        """The interior and interior-boundary blocks of the direct assembly's pattern and where
        their entries sit in a full matrix's data (:func:`submatrix_map`)."""
        pattern = self.forms.pattern
        self._KII, self._take_II = submatrix_map(pattern, self.inodes, self.inodes, "csc")
        self._KIB, self._take_IB = submatrix_map(pattern, self.inodes, self.bnodes)

    def interpolate(self, nodal):
        return np.asarray(self.basis.interpolate(np.asarray(nodal, dtype=float)))

    def solve(self, h, hdot, rho, mu, omega, wedge=True, drho=None, p_lin=None):
        """Film map of one state.

        Parameters
        ----------
        h, hdot : ndarray (N,)
            Gap [m] and its rate without the axial velocity [m/s] at the nodes.
        rho, mu : ndarray (N,)
            Density [kg/m^3] and dynamic viscosity [Pa s] at the nodes.
        omega : float
            Signed angular speed of the gear relative to the bushing [rad/s] (positive
            counter-clockwise in the gear frame's orientation).
        wedge : bool
            Include the rotation (Couette) flux of Eq 215; False keeps pressure flow and
            squeeze only (the shear torque keeps the rotation).
        drho, p_lin : ndarray (N,), optional
            ``d rho / d p`` [kg/(m^3 Pa)] at the nodes' pressures ``p_lin`` [Pa] at which
            ``rho`` was taken: the density of the rotation flux is then linearised about them,
            ``rho(p) = rho + drho (p - p_lin)``, and its pressure part is implicit in the map.

        Returns
        -------
        FilmMap

        Notes
        -----
        At gaps of a few micrometres the rotation flux outweighs the pressure flow by two
        orders of magnitude (``6 mu U L / h^2`` against the boundary pressures), and its
        density term, ``(h/2) u.grad(rho)``, reacts to the film's own pressure with a gain of
        order ``6 mu U L / (h^2 K)``: taken at the field of the step before (lagged), the
        passes diverge for a CCHGP face at 2 um (the force swung by +-2 kN from pass to pass).
        With ``drho`` the term is linearised about that field (one Newton step for the density
        of the wedge; viscosity and the diffusion coefficient stay lagged), which holds the
        passes to the lagged coefficients' weak dependence.
        """
        forms = self._forms_skfem if self.assembly == "skfem" else self._forms_direct
        K, KII, KIB, F0, Fw, tv, shear_v, couette, drag0 = forms(h, hdot, rho, mu, omega,
                                                                 wedge, drho, p_lin)
        I, Bn = self.inodes, self.bnodes
        lu = splu(KII)
        rhs = np.column_stack([-(KIB @ self.B), F0[I], Fw[I]])
        sol = lu.solve(rhs)
        G = self.B.shape[1]
        N = len(self.mesh.points)
        Pall = np.zeros((N, G + 2))
        Pall[I] = sol
        Pall[Bn, :G] = self.B
        R = K @ Pall
        R[:, G] -= F0
        R[:, G + 1] -= Fw
        RB = self.B.T @ R[Bn]
        P, p0, pw = Pall[:, :G], Pall[:, G], Pall[:, G + 1]
        fa = self.w_area @ Pall
        fx = self.w_x @ Pall
        fy = self.w_y @ Pall
        tq = tv @ Pall
        # shear force on the gear: -int (h/2) grad p dA - int mu u / h dA
        shear = []
        for axis in (0, 1):
            sv = -(shear_v[axis] @ Pall)
            shear.append((sv[:G], float(sv[G]) - drag0[axis], float(sv[G + 1])))
        return FilmMap(P, p0, pw, RB[:, :G], RB[:, G], RB[:, G + 1],
                       fa[:G], float(fa[G]), float(fa[G + 1]),
                       (fx[:G], float(fx[G]), float(fx[G + 1])),
                       (fy[:G], float(fy[G]), float(fy[G + 1])),
                       tq[:G], float(tq[G]) + couette, float(tq[G + 1]), float(np.min(h)),
                       tuple(shear))

    def _forms_skfem(self, h, hdot, rho, mu, omega, wedge, drho, p_lin):
        """The film state's matrices and vectors by scikit-fem's ``asm`` (the reference
        assembly): ``K`` (N, N) with its interior block ``KII`` (CSC) and interior-boundary
        block ``KIB``, the loads ``F0``, ``Fw`` (N,), the torque vector ``tv`` (N,), the two
        shear vectors, the Couette torque [N m] and the two Couette shear forces [N]."""
        hq, rq, mq = self.interpolate(h), self.interpolate(rho), self.interpolate(mu)
        if np.any(hq <= 0.0):
            raise ValueError("FilmSolver: the gap closes on the face")
        K = asm(_diffusion, self.basis, c=rq * hq ** 3 / (12.0 * mq)).tocsr()
        ux, uy = (-omega * self.yq, omega * self.xq) if wedge else (0.0 * self.yq, 0.0 * self.xq)
        r_wedge = rq
        if drho is not None and wedge:
            aq = self.interpolate(drho)
            K = K - asm(_advection, self.basis, ah=aq * hq, ux=ux, uy=uy).tocsr()
            r_wedge = rq - aq * self.interpolate(p_lin)
        F0 = (asm(_wedge, self.basis, rh=r_wedge * hq, ux=ux, uy=uy)
              - asm(_source, self.basis, s=rq * self.interpolate(hdot)))
        Fw = -asm(_source, self.basis, s=rq)
        I, Bn = self.inodes, self.bnodes
        KII = K[I][:, I].tocsc()
        KIB = K[I][:, Bn]
        sign = 1.0 if omega >= 0.0 else -1.0
        tv = sign * asm(_spin, self.basis, h=hq, x=self.xq, y=self.yq)
        couette = float(np.sum(self.basis.dx * mq * abs(omega) * self.r2q / hq))
        drag = (-omega * self.yq, omega * self.xq)
        shear_v = tuple(asm(form, self.basis, h=hq) for form in (_grad_x, _grad_y))
        drag0 = tuple(float(np.sum(self.basis.dx * mq * d / hq)) for d in drag)
        return K, KII, KIB, F0, Fw, tv, shear_v, couette, drag0

    def _forms_direct(self, h, hdot, rho, mu, omega, wedge, drho, p_lin):
        """:meth:`_forms_skfem` by the direct P1 assembly
        (:class:`gearmodel.lubrication.assembly.P1Forms`, equal to round-off)."""
        fm = self.forms
        with_p = drho is not None and wedge
        nodal = [h, rho, mu, hdot] + ([drho, p_lin] if with_p else [])
        hq, rq, mq, hdq, *lin = fm.interpolate(np.vstack(nodal))
        if np.any(hq <= 0.0):
            raise ValueError("FilmSolver: the gap closes on the face")
        K = fm.diffusion(rq * hq ** 3 / (12.0 * mq))
        ux, uy = (-omega * self.yq, omega * self.xq) if wedge else (0.0 * self.yq, 0.0 * self.xq)
        r_wedge = rq
        if with_p:
            aq, plq = lin
            K.data -= fm.advection(aq * hq, ux, uy).data
            r_wedge = rq - aq * plq
        rh = 0.5 * r_wedge * hq
        half = 0.5 * hq
        zero = np.zeros_like(hq)
        sign = 1.0 if omega >= 0.0 else -1.0
        # the rotation flux, the torque's pressure part and the two shear vectors at once
        wedge_f, tv, sx, sy = fm.flux(np.stack([rh * ux, -half * self.yq, half, zero]),
                                      np.stack([rh * uy, half * self.xq, zero, half]))
        F0 = wedge_f - fm.source(rq * hdq)
        Fw = -fm.source(rq)
        KII, KIB = self._KII.copy(), self._KIB.copy()
        KII.data = K.data[self._take_II]
        KIB.data = K.data[self._take_IB]
        couette = fm.integral(mq * abs(omega) * self.r2q / hq)
        drag0 = (fm.integral(mq * -omega * self.yq / hq), fm.integral(mq * omega * self.xq / hq))
        return K, KII, KIB, F0, Fw, sign * tv, (sx, sy), couette, drag0
