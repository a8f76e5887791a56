"""Radial load allocation to the two journal bearings of a gear and its rigid-body micro-motion
(Section 5.8.2, Eqs 243-247; ERRATA E36).

Frame: z along the gear axis, the gear occupying ``z in [0, H]``; its centre (the reference
point of the total force and moment) at mid-face ``z = H/2``. The bottom bearing's load centre
is at ``z = -L_bottom``, the top one's at ``z = H + L_top`` (``L`` = distance from the gear face
to the bearing's load centre, half the bearing length by Eq 246). SI units, small angles.
Every argument broadcasts (one element per time step, gear, ...); vectors are passed as
separate components, not as stacked arrays.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "bearing_loads",
    "bearing_span",
    "eccentric_position",
    "rigid_body_motion",
]


def bearing_span(face_width, l_jb_bottom, l_jb_top):
    """Distance between the two bearing load centres ``H + L_bottom + L_top`` [m]."""
    return (np.asarray(face_width, dtype=float) + np.asarray(l_jb_bottom, dtype=float)
            + np.asarray(l_jb_top, dtype=float))


def bearing_loads(F, M, face_width, l_jb_bottom, l_jb_top):
    """Transverse loads the gear puts on its bottom and top bearings (Eq 245, E36).

    Parameters
    ----------
    F : sequence of array_like
        ``(Fx, Fy, Fz)`` [N]: total force on the gear (Eq 243). ``Fz`` is accepted for a
        uniform call but not used: it is carried by the lateral balance (Section 5.8).
    M : sequence of array_like
        ``(Mx, My, Mz)`` [N m]: total moment on the gear about its centre at ``z = H/2``
        (including the moment of ``Fz`` about that point). ``Mz`` is carried by the shaft
        torque and not used.
    face_width : array_like
        ``H`` [m].
    l_jb_bottom, l_jb_top : array_like
        Gear face to bearing load centre [m] (Eq 246: half the bearing length).

    Returns
    -------
    bottom, top : tuple of ndarray
        ``(F_x, F_y)`` [N] the gear puts on the bottom bearing (at ``z = -L_bottom``) and on
        the top one (at ``z = H + L_top``). The film reactions on the gear are their negatives.

    Notes
    -----
    The reactions ``-F_b``, ``-F_t`` act at ``z' = -a`` and ``z' = +b`` from the centre, with
    ``a = H/2 + L_bottom``, ``b = H/2 + L_top``. Equilibrium of the gear:
    ``F - F_b - F_t = 0`` and ``M + r_b x (-F_b) + r_t x (-F_t) = 0``; with
    ``(0, 0, z') x (f_x, f_y, 0) = (-z' f_y, z' f_x, 0)``:

    ``F_bx + F_tx = F_x``,  ``F_by + F_ty = F_y``,
    ``M_x = a F_by - b F_ty``,  ``M_y = -a F_bx + b F_tx``,

    which is Eq 245 of [1] with bearing 1 the bottom one (``z < 0``) and bearing 2 the top
    one, and ``F_j`` the load on the bearing (E36). Solution:
    ``F_bx = (b F_x - M_y)/(a + b)``, ``F_tx = (a F_x + M_y)/(a + b)``,
    ``F_by = (b F_y + M_x)/(a + b)``, ``F_ty = (a F_y - M_x)/(a + b)``.
    The bearings carry no axial load and no moment (point supports, Section 5.8.1).
    """
    fx, fy = (np.asarray(F[0], dtype=float), np.asarray(F[1], dtype=float))
    mx, my = (np.asarray(M[0], dtype=float), np.asarray(M[1], dtype=float))
    half = 0.5 * np.asarray(face_width, dtype=float)
    a = half + np.asarray(l_jb_bottom, dtype=float)
    b = half + np.asarray(l_jb_top, dtype=float)
    span = a + b
    bottom = ((b * fx - my) / span, (b * fy + mx) / span)
    top = ((a * fx + my) / span, (a * fy - mx) / span)
    return bottom, top


def rigid_body_motion(e_bottom, e_top, v_bottom, v_top, face_width, l_jb_bottom, l_jb_top):
    """Transverse micro-motion of the gear as a rigid body from its two journals (Eq 247).

    Parameters
    ----------
    e_bottom, e_top : sequence of array_like
        ``(x, y)`` [m] of the journal centres in the bottom / top bearing.
    v_bottom, v_top : sequence of array_like
        Their velocities ``(x', y')`` [m/s].
    face_width, l_jb_bottom, l_jb_top : array_like
        ``H`` and the face-to-load-centre distances [m].

    Returns
    -------
    position : tuple of ndarray
        ``(dx, dy, dtheta_x, dtheta_y)`` [m, m, rad, rad]: gear-centre (``z = H/2``)
        displacement and small tilt about x and y.
    rate : tuple of ndarray
        ``(u, v, omega_x, omega_y)`` [m/s, m/s, rad/s, rad/s], their time derivatives.

    Notes
    -----
    The axis is the straight line through the two journal centres. A small rotation
    ``(dtheta_x, dtheta_y, 0)`` moves the axis point at ``z'`` from the centre by
    ``(dtheta_y z', -dtheta_x z')``, so with ``s = H + L_bottom + L_top`` (journal to journal)

    ``dtheta_x = (dy_b - dy_t)/s``, ``dtheta_y = (dx_t - dx_b)/s``,
    ``dx = dx_b + (dx_t - dx_b) (H/2 + L_bottom)/s`` (and ``dy`` alike).

    Eq 247 of [1] reads ``dtheta_x = (dy_1 - dy_2)/H``, ``dtheta_y = -(dx_1 - dx_2)/H``; the
    correct form divides by the journal spacing ``H + L_jb1 + L_jb2``, because ``dx_j, dy_j``
    are displacements at the bearing load centres, not at the gear faces. The signs agree
    (bearing 1 = bottom), and so do they with Eq 218 (``h_top = h - (dtheta_x y -
    dtheta_y x)``). Eq 247's centre ``(dx_1 + dx_2)/2`` holds for ``L_bottom = L_top``; the
    weighted form above is the general one. The same linear maps give the rates.
    """
    s = bearing_span(face_width, l_jb_bottom, l_jb_top)
    wb = (0.5 * np.asarray(face_width, dtype=float) + np.asarray(l_jb_bottom, dtype=float)) / s

    def _map(pb, pt):
        xb, yb = np.asarray(pb[0], dtype=float), np.asarray(pb[1], dtype=float)
        xt, yt = np.asarray(pt[0], dtype=float), np.asarray(pt[1], dtype=float)
        return (xb + (xt - xb) * wb, yb + (yt - yb) * wb, (yb - yt) / s, (xt - xb) / s)

    return _map(e_bottom, e_top), _map(v_bottom, v_top)


def eccentric_position(z, e_bottom, e_top, face_width, l_jb_bottom, l_jb_top):
    """Transverse offset ``(x, y)`` [m] of the gear axis at axial position ``z`` [m].

    Parameters
    ----------
    z : array_like
        Axial position in the pump frame (``0`` bottom face, ``H`` top face); broadcasts
        against the journal positions (e.g. ``z[:, None]`` against time series).
    e_bottom, e_top : sequence of array_like
        ``(x, y)`` [m] of the journal centres in the bottom (``z = -L_bottom``) and top
        (``z = H + L_top``) bearings.
    face_width, l_jb_bottom, l_jb_top : array_like
        [m].

    Returns
    -------
    x, y : ndarray
        Offset of the axis at ``z``: linear interpolation (extrapolation outside the span)
        between the journal centres, the rigid axis of :func:`rigid_body_motion`
        (``x = dx + dtheta_y (z - H/2)``, ``y = dy - dtheta_x (z - H/2)``). Used for the tip
        gap of every axial section.
    """
    zb = -np.asarray(l_jb_bottom, dtype=float)
    t = (np.asarray(z, dtype=float) - zb) / bearing_span(face_width, l_jb_bottom, l_jb_top)
    xb, yb = np.asarray(e_bottom[0], dtype=float), np.asarray(e_bottom[1], dtype=float)
    xt, yt = np.asarray(e_top[0], dtype=float), np.asarray(e_top[1], dtype=float)
    return xb + (xt - xb) * t, yb + (yt - yb) * t
