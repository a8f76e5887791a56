"""Fluid-pressure force groups on the radial surface of the gears (Section 5.7.1, Eqs 200-214).

For every gear ``g`` (1: driver at the origin, 2: driven at ``(a, 0)``) and every control area
``c`` of the transverse partition of the chamber model -- the tooth-space DCs ``V1_k`` (gear-1
space of pair ``k``) and ``V2_k`` (gear-2 space of pair ``k``), the inlet and the outlet volume
(variable plus fixed port areas) -- the *interfacial curve* ``C(c, g)`` is the part of gear
``g``'s transverse outline bounding ``c``. The line integrals of Eq 200 along it (transverse
groups, module units) and their integrals over the face width (3-D groups of Eqs 211-214, SI)
turn the lumped chamber pressures into forces and moments on each gear:
``F = sum_c p_c A_c``, ``M = sum_c p_c IM_c`` (Eq 213).

Partition of the outline (which control area each outline edge belongs to)
---------------------------------------------------------------------------
The outline (the clockwise polygon ``ChamberGeometry.ring``, edges split to at most
``max_edge``) is assigned edge by edge at every step, following the partition policy of
:mod:`gearmodel.chambers.openings` (every boundary edge belongs to the control volume on its
outer side): an edge belongs to the control area that contains a probe point ``1e-6`` module
units outside its midpoint.

- Away from the mesh a DC is its undeformed sector, which covers the gear surface of its
  space from the drive tip corner of one tooth to the coast tip corner of the next: those
  edges go to that DC without a probe.
- Edges of the spaces whose DC is deformed at that step, edges inside the other gear's
  addendum disc and all tip-land edges are probed against every DC outline of the step
  (:meth:`gearmodel.chambers.results.ChamberResult.dc_polygons`, deformed DCs win).
- A probe in no DC but inside an addendum disc lies in a variable area: ``out`` for
  ``y > 0``, ``in`` otherwise (the variable parts are booked by the sign of their centroid
  ``y`` in :mod:`gearmodel.chambers.ports`; the parts lie well away from ``y = 0``). A
  tip-land probe counts as outside its own addendum disc (the polygonal land dips below the
  circle ``r_a`` by its chord sagitta, far more than the probe offset).
- A probe outside both addendum discs is in the annulus of the fixed port areas: open to the
  port whose opening sector (``opening_angle`` from the line of centres at the nearer gear
  centre) contains it (``out`` for ``y > 0``, ``in`` otherwise), casing-sealed elsewhere.
- A casing-sealed tip land is split at its middle (a vertex is inserted there): the coast
  half goes to the space on its coast side, the drive half to the space on its drive side.
  The tip-gap pressure falls from the leading to the trailing space; half-and-half is the
  lumped equivalent of a linear drop. On a circular land the split does not change the
  torque (``r dr = 0`` there), only the radial force.

Every edge of each outline therefore belongs to exactly one control area at every step, so
the groups of all control areas of a gear add up to the closed-outline integrals (zero net
force and moment under a uniform pressure). The resolution of the assignment is one edge
(``max_edge``, default 0.02 module units): an edge cut by a segment end point is booked
whole to the side of its midpoint.

Sign conventions (derived from ``dF = -p n dA`` and ``M = r x F``)
------------------------------------------------------------------
Both outlines are traversed clockwise about their own centre (gear body on the right of the
curve), for gear 2 as well: the pressure of the fluid pushes the wall along ``(dy, -dx)``.
Positions ``(x, y)`` in Eq 200 are measured from the gear's own centre, ``zeta = z - H/2``
from the mid-face plane (moments about the gear centre at mid face, so that a spur gear has
``M_x = M_y = 0``).

Helical gears (Eqs 71-73 as in :mod:`gearmodel.chambers.helical`): the section at ``z`` is the
transverse geometry at the gear-1 rotation ``phi_z = phi + Theta (1/2 - z/H)``. In the
counter-clockwise sense the gear-1 section turns by ``-phi_z`` and the gear-2 section by
``phi_z + const``, so the profile twist rates are ``theta'_1 = Theta/H`` and
``theta'_2 = -Theta/H``. The wall normal of the twisted surface then gives, per unit face
width, ``F'_x = p s_x``, ``F'_y = p s_y``, ``F'_z = p theta' k_r`` and
``M'_x = p (theta' j_y - zeta s_y)``, ``M'_y = p (zeta s_x - theta' j_x)``,
``M'_z = -p (k_x + k_y)``.

References
----------
[1] The dissertation shipped as the project reference (``dissertation.txt``): Section 5.7.1
    (Eqs 200-214, Table 9, Figures 116-118), Section 6.1 (Eqs 253-262); ERRATA E32.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from gearmodel.chambers.cchgp import upper_fraction
from gearmodel.chambers.helical import axial_average
from gearmodel.chambers.interfaces import (
    cchgp_control_labels,
    control_labels,
    edge_labels,
    label_sums,
    outline_edges,
)
from gearmodel.chambers.symmetry import half_turn_shift, half_turn_steps
from gearmodel.profiles.helical import helix_rotation

__all__ = ["GROUPS", "RadialForceGroups", "TransverseGroups", "axial_moment", "cchgp_groups",
           "edge_groups", "radial_groups", "radial_groups_for_pair", "segment_integrals",
           "transverse_groups"]

#: the transverse groups of Eq 200, in the order of the last axis of ``TransverseGroups.groups``
GROUPS = ("s_x", "s_y", "k_x", "k_y", "k_r", "j_x", "j_y")

#: outward offset [module units] of the edge midpoints that probe the neighbouring volume


# --------------------------------------------------------------------------------------------
# Eq 200 on straight edges
# --------------------------------------------------------------------------------------------
def edge_groups(p0, p1):
    """Transverse groups of Eq 200 on straight edges, integrated exactly.

    Parameters
    ----------
    p0, p1 : ndarray, shape (..., 2)
        Start and end points of each edge, measured from the gear centre, traversed clockwise
        about the gear (gear body on the right) [length unit L].

    Returns
    -------
    ndarray, shape (..., 7)
        ``s_x, s_y`` [L], ``k_x, k_y, k_r`` [L^2], ``j_x, j_y`` [L^3] (order :data:`GROUPS`).

    Notes
    -----
    With the clockwise orientation the wall force per unit pressure and face width is
    ``(dy, -dx)``, so

    - ``s_x = int_C dy = y_2 - y_1``, ``s_y = -int_C dx = -(x_2 - x_1)``,
    - ``k_x = int_C x dx``, ``k_y = int_C y dy``, ``k_r = int_C r dr = (r_2^2 - r_1^2)/2``
      (evaluated from the radii, independently of ``k_x + k_y``, Eq 253),
    - ``j_x = int_C x r dr``, ``j_y = int_C y r dr``: on the edge ``q(t) = p_0 + t d``,
      ``r dr = (p_0.d + t |d|^2) dt``, a polynomial integrated in closed form.

    Eq 200 of [1] defines ``s_y = int_C dx`` with Eq 203 ``F'_y = p s_y``; with the curve
    oriented so that the pressure acts onto the gear (clockwise about it) the wall force is
    ``p (dy, -dx)``, so the correct form is ``s_y = -int_C dx`` (the printed ``s_x`` is
    right). ``F = p (s_x, s_y)`` here is the physical force vector on the gear.
    """
    p0 = np.asarray(p0, dtype=float)
    p1 = np.asarray(p1, dtype=float)
    x0, y0 = p0[..., 0], p0[..., 1]
    x1, y1 = p1[..., 0], p1[..., 1]
    dx, dy = x1 - x0, y1 - y0
    a = x0 * dx + y0 * dy                 # p0 . d
    b = dx * dx + dy * dy                 # |d|^2
    r0, r1 = np.hypot(x0, y0), np.hypot(x1, y1)
    out = np.empty(p0.shape[:-1] + (7,))
    out[..., 0] = dy
    out[..., 1] = -dx
    out[..., 2] = 0.5 * (x1 * x1 - x0 * x0)
    out[..., 3] = 0.5 * (y1 * y1 - y0 * y0)
    out[..., 4] = 0.5 * (r1 * r1 - r0 * r0)
    # int_0^1 (x0 + t dx)(a + t b) dt
    out[..., 5] = x0 * a + 0.5 * (x0 * b + dx * a) + dx * b / 3.0
    out[..., 6] = y0 * a + 0.5 * (y0 * b + dy * a) + dy * b / 3.0
    return out


# --------------------------------------------------------------------------------------------
# transverse groups per control area (Eq 200)
# --------------------------------------------------------------------------------------------
@dataclass
class TransverseGroups:
    """Eq 200 per step, gear and control area (module units).

    Attributes
    ----------
    phi : ndarray (n,)
        Gear-1 rotation grid [rad] of the chamber model.
    labels : tuple of str (C,)
        :func:`control_labels` (``C = 2N + 2``).
    groups : ndarray (n, 2, C, 7)
        ``s_x, s_y`` [m_u], ``k_x, k_y, k_r`` [m_u^2], ``j_x, j_y`` [m_u^3] (order
        :data:`GROUPS`) of the interfacial curve of gear ``g`` (axis 1: gear 1, gear 2) with
        control area ``c``, positions from the gear's own centre.
    teeth : int
    """

    phi: np.ndarray
    labels: tuple
    groups: np.ndarray
    teeth: int

    def group(self, name):
        """``(n, 2, C)`` array of one group of :data:`GROUPS`."""
        return self.groups[..., GROUPS.index(name)]


def transverse_groups(result, max_edge=0.02):
    """Transverse groups of Eq 200 of every control area on both gears over the revolution.

    Parameters
    ----------
    result : ChamberResult
        Transverse (spur or mid-section) chamber model.
    max_edge : float
        Assignment resolution [module units] (:func:`outline_edges`).

    Returns
    -------
    TransverseGroups

    Notes
    -----
    The outline edges are assigned to the control areas (module notes) and Eq 200 is
    integrated exactly on each edge (:func:`edge_groups`); the groups of a control area are
    the sums over its edges (an interfacial curve may have several pieces, e.g. an inlet area
    touching a gear on both sides of a DC). When ``N`` divides the step count the partition
    repeats every pitch (pair ``k`` at step ``i + n/N`` is pair ``k + 1`` at step ``i``, in the
    same pump-frame position), so it is evaluated on the first ``n/N`` steps and tiled, as in
    :func:`gearmodel.chambers.revolution.chamber_areas`. Where the gear-2 phase lies on the
    grid (:mod:`gearmodel.chambers.symmetry`) half of those steps are the half-turn images of
    the others (:func:`_half_turn_groups`).
    """
    g = result.geometry
    z = g.teeth
    n = len(result.phi)
    C = 2 * z + 2
    edges = outline_edges(g, max_edge)
    n_b = n // z if n % z == 0 else n
    base = np.arange(n_b)
    shift = half_turn_shift(g, n)
    if shift is not None:
        partner, pairs, canonical = half_turn_steps(n_b, n, shift)
        base = base[canonical]
    labels, _ = edge_labels(result, edges, base)                     # (n_b, 2, E)
    phi_b = result.phi[base]
    moments = np.ascontiguousarray(_frame_moments(edges).T)          # (8, E), gear frame
    out = np.empty((base.size, 2, C, 7))
    for gi, angle in enumerate((-phi_b, phi_b + g.phase + np.pi)):
        # the gear-frame sums per control area, turned with the gear
        out[:, gi] = _turned_groups(label_sums(labels[:, gi], moments, C), angle)
    if shift is not None:
        out = _half_turn_groups(out, canonical, partner, pairs, z)
    if n_b < n:
        full = np.empty((n, 2, C, 7))
        for j in range(z):
            blk = out.copy()
            # pair k at step i + j n/N is pair k + j at step i
            blk[:, :, :z] = np.roll(out[:, :, :z], -j, axis=2)
            blk[:, :, z:2 * z] = np.roll(out[:, :, z:2 * z], -j, axis=2)
            full[j * n_b:(j + 1) * n_b] = blk
        out = full
    return TransverseGroups(phi=np.asarray(result.phi, dtype=float), labels=control_labels(z),
                            groups=out, teeth=z)


def _frame_moments(edges):
    """Per outline edge in the gear frame (:class:`OutlineEdges`, coordinates ``(u, v)``):
    ``s_u, s_v, k_uu, k_vv, k_uv, k_r, j_u, j_v`` (E, 8), the groups of :func:`edge_groups`
    with ``k_uv = (u_1 v_1 - u_0 v_0) / 2``, from which the groups of the turned edge follow
    (:func:`_turned_groups`)."""
    eg = edge_groups(edges.p0, edges.p1)
    k_uv = 0.5 * (edges.p1[:, 0] * edges.p1[:, 1] - edges.p0[:, 0] * edges.p0[:, 1])
    return np.column_stack([eg[:, :4], k_uv, eg[:, 4:]])


def _turned_groups(sums, angle):
    """The groups of :data:`GROUPS` of outline pieces turned counter-clockwise by ``angle``
    (m,) [rad] about the gear centre, from their gear-frame sums ``sums`` (m, C, 8) of
    :func:`_frame_moments`: ``s`` and ``j`` turn as vectors, ``k_x = int x dx`` and
    ``k_y = int y dy`` as the diagonal of the tensor ``(k_uu, k_uv; k_uv, k_vv)``, and
    ``k_r`` does not change."""
    c = np.cos(angle)[:, None]
    s = np.sin(angle)[:, None]
    su, sv, kuu, kvv, kuv, kr, ju, jv = np.moveaxis(sums, -1, 0)
    cs = c * s
    return np.stack([c * su - s * sv, s * su + c * sv,
                     c * c * kuu - 2.0 * cs * kuv + s * s * kvv,
                     s * s * kuu + 2.0 * cs * kuv + c * c * kvv, kr,
                     c * ju - s * jv, s * ju + c * jv], axis=-1)


#: sign of each group of :data:`GROUPS` under the half turn about the pitch point, which
#: turns every position from a gear centre ``(x, y)`` into ``(-x, -y)`` (odd degree: -1)
_HALF_TURN_SIGN = np.array([-1.0, -1.0, 1.0, 1.0, 1.0, -1.0, -1.0])


def _half_turn_groups(out, canonical, partner, pairs, teeth):
    """The groups of every step of a pitch from those of the canonical steps ``out``
    (:func:`gearmodel.chambers.symmetry.half_turn_steps`): at a step ``i`` that is the
    half-turn image of step ``r = partner[i]`` with its pairs moved on by ``q = pairs[i]``,
    gear 1's groups are gear 2's at ``r`` (``V1_k`` from ``V2_(q - k)``, ``V2_k`` from
    ``V1_(q - k)``, ``in`` from ``out`` and back) with the signs :data:`_HALF_TURN_SIGN`,
    and gear 2's gear 1's."""
    z = int(teeth)
    full = np.empty((canonical.size,) + out.shape[1:])
    full[canonical] = out
    src = (pairs[:, None] - np.arange(z)[None, :]) % z                # (n_b, N)
    for i in np.nonzero(~canonical)[0]:
        perm = np.concatenate([z + src[i], src[i], [2 * z + 1, 2 * z]])
        r = partner[i]
        full[i, 0] = _HALF_TURN_SIGN * full[r, 1][perm]
        full[i, 1] = _HALF_TURN_SIGN * full[r, 0][perm]
    return full


# --------------------------------------------------------------------------------------------
# axial integration (Eq 214)
# --------------------------------------------------------------------------------------------
def _prim_a(m, t):
    """Antiderivative of ``(m + t)(1 - t)``."""
    return m * t + 0.5 * (1 - m) * t ** 2 - t ** 3 / 3.0


def _prim_b(m, t):
    """Antiderivative of ``(m + t) t``."""
    return 0.5 * m * t ** 2 + t ** 3 / 3.0


def _window_weights(n, rotation, order):
    """``[(m, w_m)]`` with ``int_{-T/2}^{T/2} u^order f(phi_j + u) du = sum_m w_m f_(j+m)``
    for the piecewise-linear periodic interpolant of samples on a uniform grid of ``n``
    points per revolution (``T = |rotation|``)."""
    h = 2.0 * np.pi / n
    T = abs(float(rotation))
    lo, hi = -0.5 * T, 0.5 * T
    weights = {}
    for m in range(int(np.floor(lo / h)), int(np.ceil(hi / h))):
        u0, u1 = max(lo, m * h), min(hi, (m + 1) * h)
        if u1 <= u0:
            continue
        t0, t1 = (u0 - m * h) / h, (u1 - m * h) / h
        if order == 0:      # int (1 - t) h dt, int t h dt
            wa = h * ((t1 - t0) - 0.5 * (t1 ** 2 - t0 ** 2))
            wb = h * 0.5 * (t1 ** 2 - t0 ** 2)
        else:               # u = h (m + t): int h (m + t)(1 - t) h dt, int h (m + t) t h dt
            wa = h * h * (_prim_a(m, t1) - _prim_a(m, t0))
            wb = h * h * (_prim_b(m, t1) - _prim_b(m, t0))
        weights[m] = weights.get(m, 0.0) + wa
        weights[m + 1] = weights.get(m + 1, 0.0) + wb
    return sorted(weights.items())


def _window_integral(values, phi, rotation, order):
    a = np.asarray(values, dtype=float)
    n = len(phi)
    flat = a.reshape(n, -1)
    out = np.zeros_like(flat)
    if rotation != 0.0:
        for m, w in _window_weights(n, rotation, order):
            out += w * np.roll(flat, -m, axis=0)
        out /= abs(float(rotation))
    return out.reshape(a.shape)


def axial_moment(values, phi, rotation):
    """``(1/|Theta|) int_{-|Theta|/2}^{|Theta|/2} u A(phi + u) du`` of a periodic curve.

    The first moment of the helix window of Eq 72 (the zeroth moment is
    :func:`gearmodel.chambers.helical.axial_average`): with the section at height ``z`` at the
    rotation ``phi + u``, ``u = Theta (1/2 - z/H)`` (Eq 73),
    ``int_0^H (z - H/2) A dz = -(H^2 / Theta) axial_moment(A)``.

    Parameters
    ----------
    values : ndarray, shape (n,) or (n, k)
        Curve(s) sampled on the uniform grid ``phi`` of one revolution.
    phi : ndarray (n,)
    rotation : float
        Helix rotation ``Theta`` [rad]; 0 returns zeros.

    Returns
    -------
    ndarray, shape of ``values`` [unit of ``values`` times rad]

    Notes
    -----
    Exact for the piecewise-linear interpolant of the samples (as ``axial_average``): the
    window is cut into grid cells and ``u`` times the linear interpolant is integrated in
    closed form on each, which makes the integral a fixed circular filter of the samples.
    """
    return _window_integral(values, phi, rotation, 1)


# --------------------------------------------------------------------------------------------
# 3-D groups (Eqs 211-214)
# --------------------------------------------------------------------------------------------
@dataclass
class RadialForceGroups:
    """Application areas and moment groups of the radial-surface pressure force (Eqs 211-212).

    Attributes
    ----------
    phi : ndarray (n,)
        Gear-1 rotation [rad].
    labels : tuple of str (C,)
        :func:`control_labels`: ``V1_0 .. V1_(N-1), V2_0 .. V2_(N-1), in, out``.
    area : ndarray (n, 2, C, 3)
        ``A_x, A_y, A_z`` [m^2] of gear ``g`` (axis 1: gear 1, gear 2) and control area ``c``:
        the force of a pressure ``p`` [Pa] in ``c`` on gear ``g`` is ``p * area``.
    moment : ndarray (n, 2, C, 3)
        ``IM_x, IM_y, IM_z`` [m^3]: its moment about the gear's own centre at mid face.
    module, width : float
        [m].
    rotation : float
        Helix rotation ``Theta`` [rad] (0: spur), in the sense of
        :func:`gearmodel.chambers.helical.helical_result`.
    transverse : TransverseGroups
        The transverse groups they were integrated from.

    Notes
    -----
    :attr:`SENSE` is the sign of each gear's rotation about ``+z`` (gear 1 clockwise, gear 2
    counter-clockwise): ``SENSE[g] * moment[..., 2]`` is the moment along the gear's own
    rotation, ``area[..., 2] = SENSE[g] * moment[..., 2] * Theta / H`` (Eq 255), and the
    driver's shaft torque for a pressure field is ``M_z1 - M_z2`` (virtual work of two gears
    turning in opposite senses, the driven gear's torque carried through the contact).
    """

    phi: np.ndarray
    labels: tuple
    area: np.ndarray
    moment: np.ndarray
    module: float
    width: float
    rotation: float
    transverse: TransverseGroups = field(default=None, repr=False)

    #: sign of each gear's rotation about +z (gear 1 turns clockwise, gear 2 counter-clockwise)
    SENSE = (-1.0, 1.0)

    def forces(self, pressure):
        """Net force and moment on each gear (Eq 213).

        Parameters
        ----------
        pressure : array_like, shape (C,) or (n, C)
            Pressure of every control area [Pa] (order :attr:`labels`).

        Returns
        -------
        force, moment : ndarray (n, 2, 3)
            ``F`` [N] and ``M`` [N m] (about each gear's centre at mid face) on gear 1, 2.
        """
        p = np.asarray(pressure, dtype=float)
        if p.ndim == 1:
            p = np.broadcast_to(p, (len(self.phi), p.size))
        F = np.einsum("nc,ngcj->ngj", p, self.area)
        M = np.einsum("nc,ngcj->ngj", p, self.moment)
        return F, M


def radial_groups(transverse, module, width, rotation=0.0):
    """3-D groups of Eqs 211-214 from the transverse groups, integrated over the face width.

    Parameters
    ----------
    transverse : TransverseGroups
        Of the transverse (spur) section, on a uniform grid of one revolution.
    module, width : float
        Transverse module and face width ``H`` [m].
    rotation : float
        Helix rotation ``Theta`` [rad] (Eq 60; :func:`gearmodel.profiles.helical.helix_rotation`);
        0 for spur gears.

    Returns
    -------
    RadialForceGroups

    Notes
    -----
    With ``theta'_g`` the counter-clockwise twist rate of gear ``g``'s section along ``z``
    (``Theta/H`` for gear 1, ``-Theta/H`` for gear 2, module notes), ``W0`` the axial average
    (Eq 72, :func:`gearmodel.chambers.helical.axial_average`) and ``W1``
    :func:`axial_moment` of a transverse group over the helix window, with ``dz = H/Theta
    dphi`` (Eq 214):

    - ``A_x = H W0[s_x]``, ``A_y = H W0[s_y]``, ``A_z = theta' H W0[k_r] = int k_r dtheta``
      (Eqs 206, 210, 212);
    - ``IM_x = int (theta' j_y - zeta s_y) dz = theta' H W0[j_y] + (H^2/Theta) W1[s_y]``,
    - ``IM_y = int (zeta s_x - theta' j_x) dz = -(H^2/Theta) W1[s_x] - theta' H W0[j_x]``,
    - ``IM_z = -H (W0[k_x] + W0[k_y])``,

    lengths scaled by the module (``s m``, ``k m^2``, ``j m^3``). Spur gears: ``A = H s``,
    ``A_z = IM_x = IM_y = 0`` (moments about mid face). Then ``A_z = -theta' IM_z``: in terms
    of the moment along each gear's own rotation, ``IM_w = -IM_z`` (gear 1), ``+IM_z``
    (gear 2), ``A_z = IM_w Theta / H`` for both gears (Eq 255).

    Errata (resolved from ``M = r x F`` with the force ``p (dy, -dx)`` of :func:`edge_groups`):

    - Eq 212 of [1] reads ``IM_x = int z s_y dz + int j_y dphi``; the correct form is
      ``IM_x = -int zeta s_y dz + int j_y dtheta`` (``M_x = y F_z - z F_y``).
    - Eq 212 reads ``IM_y = int z s_x dz + int j_x dphi``; Eq 207 has ``M'_y,fz = -p j_x``, and
      the correct form is ``IM_y = int zeta s_x dz - int j_x dtheta`` (``M_y = z F_x - x F_z``).
    - Eq 212 reads ``IM_z = int k_y dz + int k_x dz``; for the curve oriented so that the
      pressure acts onto the gear the torque is ``x dF_y - y dF_x = -p r dr``, so the correct
      form is ``IM_z = -int (k_x + k_y) dz``, and Eq 255 holds with the moment taken along the
      gear's rotation (``A_z = IM_w Theta/H``).
    - Eq 210 integrates ``M_x,fz``, ``M_y,fz`` over the helix shift like ``F_z`` (E32), with
      the twist of each gear's own section (opposite for the two gears).
    - ``z`` in Eqs 202, 204 is measured from the mid-face plane (Figure 55b), not from the
      bottom face of Table 9's bounds.

    The involute pumps have no sealing surface: every DC spans the whole face. The CCHGP's
    split at the sealing surface (Table 9) is :func:`cchgp_groups`.

    ``W0`` is :func:`gearmodel.chambers.helical.axial_average` (as the table volumes), which
    interpolates the periodic antiderivative linearly; ``W1`` integrates the linear
    interpolant of the samples exactly. Both keep the cycle mean and agree to ``O(h^2)`` on
    smooth curves; where a group jumps (an edge changing control area) they differ by
    ``O(h / Theta)`` of the jump. For ``|Theta|`` below one step ``W0`` is the 1-2-1 filter of
    the samples, not the samples themselves: use ``rotation=0`` for spur gears.
    """
    m, H, T = float(module), float(width), float(rotation)
    grp = transverse.groups                               # (n, 2, C, 7)
    phi = transverse.phi
    n = len(phi)
    scale = np.array([m, m, m * m, m * m, m * m, m ** 3, m ** 3])
    G = grp * scale                                       # SI per unit width
    area = np.zeros(grp.shape[:3] + (3,))
    moment = np.zeros(grp.shape[:3] + (3,))
    if T == 0.0:
        area[..., 0] = H * G[..., 0]
        area[..., 1] = H * G[..., 1]
        moment[..., 2] = -H * (G[..., 2] + G[..., 3])
    else:
        flat = G.reshape(n, -1)
        W0 = axial_average(flat, phi, T).reshape(G.shape)
        W1 = axial_moment(flat, phi, T).reshape(G.shape)
        twist = np.array([T / H, -T / H])[None, :, None]  # theta'_g [rad/m]
        area[..., 0] = H * W0[..., 0]
        area[..., 1] = H * W0[..., 1]
        area[..., 2] = twist * H * W0[..., 4]
        moment[..., 0] = twist * H * W0[..., 6] + (H * H / T) * W1[..., 1]
        moment[..., 1] = -(H * H / T) * W1[..., 0] - twist * H * W0[..., 5]
        moment[..., 2] = -H * (W0[..., 2] + W0[..., 3])
    return RadialForceGroups(phi=phi, labels=transverse.labels, area=area, moment=moment,
                             module=m, width=H, rotation=T, transverse=transverse)


def radial_groups_for_pair(pair, result, max_edge=0.02):
    """:func:`radial_groups` of a :class:`gearmodel.GearPair` (``module``, ``width``,
    ``helix_angle``) from its transverse :class:`gearmodel.chambers.results.ChamberResult`.

    The helix rotation is Eq 60 (:func:`gearmodel.profiles.helical.helix_rotation`), as in
    :func:`gearmodel.chambers.table.involute_table_from_chambers`.
    """
    if pair.module is None or pair.width is None:
        raise ValueError("the pair needs 'module' and 'width' for the force groups")
    m, H = float(pair.module), float(pair.width)
    rot = float(helix_rotation(H, pair.helix_angle, pair.teeth, m)) if pair.helix_angle else 0.0
    return radial_groups(transverse_groups(result, max_edge), m, H, rot)


# --------------------------------------------------------------------------------------------
# CCHGP: the tooth spaces split at the sealing surface (Table 9)
# --------------------------------------------------------------------------------------------
def segment_integrals(values, phi, a, b, centre):
    """``int_a^b g(u) du`` and ``int_a^b (u - centre) g(u) du`` of periodic curves.

    Parameters
    ----------
    values : ndarray (n, K)
        Columns sampled on the uniform grid ``phi`` of one revolution; ``g`` is their periodic
        piecewise-linear interpolant.
    phi : ndarray (n,)
    a, b, centre : ndarray (n, K)
        Bounds and moment centre of each integral [rad] (any real values, ``a <= b``
        or not: the integrals are signed).

    Returns
    -------
    I0, I1 : ndarray (n, K)

    Notes
    -----
    Both are differences of exact antiderivatives of the interpolant on the unwrapped axis:
    in cell ``j`` (``u = phi_0 + (j + t) h``) ``g`` is ``g_j + t d_j``, so
    ``P0 = C0_j + h (g_j t + d_j t^2/2)`` and
    ``P1 = int (u - phi_0) g du = C1_j + h [j h (g_j t + d_j t^2/2) + h (g_j t^2/2 + d_j t^3/3)]``;
    ``T`` whole turns add ``T S0`` to ``P0`` and ``T S1 + pi S0 T (T - 1) + 2 pi T P0`` to
    ``P1`` (``S0``, ``S1`` the integrals over one turn). Over a whole helix window they are
    :func:`axial_moment` (exact for the same interpolant) times ``|Theta|``.
    """
    v = np.asarray(values, dtype=float)
    n, K = v.shape
    h = 2.0 * np.pi / n
    g0, g1 = v, np.roll(v, -1, axis=0)
    d = g1 - g0
    jh = (np.arange(n) * h)[:, None]
    c0 = h * (g0 + 0.5 * d)
    c1 = h * (jh * (g0 + 0.5 * d) + h * (0.5 * g0 + d / 3.0))
    C0 = np.vstack([np.zeros((1, K)), np.cumsum(c0, axis=0)])
    C1 = np.vstack([np.zeros((1, K)), np.cumsum(c1, axis=0)])
    S0, S1 = C0[-1], C1[-1]
    col = np.arange(K)[None, :]

    def prims(x):
        s = (np.asarray(x, dtype=float) - phi[0]) / h
        J = np.floor(s)
        t = s - J
        J = J.astype(int)
        T = J // n
        j = J - T * n
        gj, dj = g0[j, col], d[j, col]
        lin = gj * t + 0.5 * dj * t * t
        p0 = C0[j, col] + h * lin
        p1 = C1[j, col] + h * (j * h * lin + h * (0.5 * gj * t * t + dj * t ** 3 / 3.0))
        return (T * S0 + p0,
                T * S1 + np.pi * S0 * T * (T - 1) + 2.0 * np.pi * T * p0 + p1)

    a0, a1 = prims(a)
    b0, b1 = prims(b)
    i0 = b0 - a0
    return i0, (b1 - a1) - (np.asarray(centre, dtype=float) - phi[0]) * i0


def cchgp_groups(chambers, module, width, rotation, max_edge=0.02):
    """3-D force groups of the CCHGP with its tooth spaces split at the sealing surface
    (Eqs 208-214, Table 9).

    Parameters
    ----------
    chambers : gearmodel.chambers.cchgp.TransverseChambers
        The transverse chamber model and the sealing phases of every space.
    module, width : float
        Transverse module and face width ``H`` [m].
    rotation : float
        Helix rotation ``Theta`` [rad], ``0 < Theta < 2 pi``.

    Returns
    -------
    RadialForceGroups
        Control areas :func:`gearmodel.chambers.interfaces.cchgp_control_labels`: ``V1_k``,
        ``V2_k`` (upper DCs), ``V3_k``, ``V4_k`` (lower), ``in``, ``out``.

    Notes
    -----
    The section at height ``z`` is the transverse pair at ``u = phi + Theta (1/2 - z/H)``
    (Eq 73, as :func:`gearmodel.chambers.cchgp.helical_volumes`). Space ``k`` of gear 1 with
    the sealing-phase image ``s`` nearest to ``phi`` belongs to the upper DC ``V1_k`` in the
    sections ``u <= s`` (``z >= Z'_d``, Table 9) and to the lower DC ``V3_k`` in the others;
    gear 2's spaces likewise (``V2_k``, ``V4_k``); a space without sealing surface is whole
    in one of them, and the inlet and outlet areas span the face. With ``dz = -(H/Theta) du``
    and ``zeta = z - H/2 = -(H/Theta)(u - phi)``, the groups of :func:`radial_groups` become
    segment integrals (:func:`segment_integrals`) ``I0 = int g du``, ``I1 = int (u - phi) g du``
    over each DC's phase interval:
    ``A_x,y = (H/Theta) I0[s_x,y]``, ``A_z = theta' (H/Theta) I0[k_r]``,
    ``IM_x = theta' (H/Theta) I0[j_y] + (H/Theta)^2 I1[s_y]``,
    ``IM_y = -(H/Theta)^2 I1[s_x] - theta' (H/Theta) I0[j_x]``,
    ``IM_z = -(H/Theta) (I0[k_x] + I0[k_y])``.
    The upper and lower parts of a space add up to its whole-face groups, so a uniform
    pressure still gives no net load, and ``A_z = -theta' IM_z`` (Eq 255) holds per DC.
    The volume split of the table interpolates the antiderivative of the area linearly
    between the steps, these integrals integrate the interpolant of the groups exactly: the
    two differ by ``O(h^2)`` in the cell that holds the sealing phase.
    """
    T, m, H = float(rotation), float(module), float(width)
    if not 0.0 < T < 2.0 * np.pi:
        raise ValueError("helix rotation must be in (0, 2 pi)")
    tg = transverse_groups(chambers.result, max_edge)
    z, phi = tg.teeth, tg.phi
    n = len(phi)
    scale = np.array([m, m, m * m, m * m, m * m, m ** 3, m ** 3])
    G = tg.groups * scale                                     # (n, 2, 2N + 2, 7), SI per width
    lo, hi = (phi - 0.5 * T)[:, None], (phi + 0.5 * T)[:, None]
    # the sealing phase of every space within the helix window (the table's upper fraction
    # turned back into a rotation); in/out unsplit
    up = np.column_stack([upper_fraction(phi, chambers.seal1, T),
                          upper_fraction(phi, chambers.seal2, T), np.ones((n, 2))])
    sc = lo + T * up                                          # (n, 2N + 2)
    shape = G.shape
    flat = G.reshape(n, -1)

    def spread(x):                                            # (n, C) -> (n, 2 C 7)
        return np.broadcast_to(x[:, None, :, None], shape).reshape(n, -1)

    centre = spread(np.broadcast_to(phi[:, None], sc.shape))
    parts = []
    for a, b in ((np.broadcast_to(lo, sc.shape), sc), (sc, np.broadcast_to(hi, sc.shape))):
        i0, i1 = segment_integrals(flat, phi, spread(a), spread(b), centre)
        parts.append((i0.reshape(shape), i1.reshape(shape)))
    (u0, u1), (l0, l1) = parts
    # 3-D control areas: V1 (upper of gear-1 spaces), V2, V3 (lower), V4, in, out
    I0 = np.concatenate([u0[:, :, :2 * z], l0[:, :, :2 * z], u0[:, :, 2 * z:]], axis=2)
    I1 = np.concatenate([u1[:, :, :2 * z], l1[:, :, :2 * z], u1[:, :, 2 * z:]], axis=2)
    k = H / T
    twist = np.array([T / H, -T / H])[None, :, None]
    area = np.empty(I0.shape[:3] + (3,))
    moment = np.empty(I0.shape[:3] + (3,))
    area[..., 0] = k * I0[..., 0]
    area[..., 1] = k * I0[..., 1]
    area[..., 2] = twist * k * I0[..., 4]
    moment[..., 0] = twist * k * I0[..., 6] + k * k * I1[..., 1]
    moment[..., 1] = -k * k * I1[..., 0] - twist * k * I0[..., 5]
    moment[..., 2] = -k * (I0[..., 2] + I0[..., 3])
    return RadialForceGroups(phi=phi, labels=cchgp_control_labels(z), area=area, moment=moment,
                             module=m, width=H, rotation=T, transverse=tg)
