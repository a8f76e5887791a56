"""Roots-blower circular-arc profile with its conjugate dedendum (Section 2.2.1, Eqs 29-34).

The addendum of each lobe (above the pitch circle) is a circular arc of radius ``rho``
centred at ``C = (0, a)`` on the lobe centreline; the dedendum (below the pitch circle) is
the curve generated on the identical mating rotor by that arc (Eq 31). Two rotors run at
centre distance ``2 r`` with ratio 1. Parameters: number of lobes ``N`` and ``a / r``.

Conventions
-----------
Lengths are in the units of the pitch radius ``r`` (``pitch_radius=1`` by default, pass a
radius in mm to get mm); angles in radians. In the rotor frame the lobe centreline is on
+y and polar angles ``psi`` are measured from +y towards +x, so a point is
``(R sin psi, R cos psi)`` (as in :mod:`gearmodel.profiles.outline`). The addendum arc spans
``psi in [-pi/(2N), pi/(2N)]``, the dedendum of the neighbouring space
``psi in [pi/(2N), 3 pi/(2N)]`` (space centreline at ``psi = pi/N``).

The meshing frame of Eqs 31-34: rotor 1 centred at the origin, rotor 2 at ``(0, 2r)``, pitch
point ``P = (0, r)``. Rotor 1 turns counter-clockwise by ``phi`` (``(x, y) -> R(phi)(x, y)``
with the standard rotation matrix), rotor 2 clockwise by ``phi``. Eq 31 gives the dedendum
in the frame of rotor 2 (its origin ``O2``, axes parallel to the fixed ones at ``phi = 0``),
where the space that receives the lobe of rotor 1 faces -y; :func:`dedendum_points`
rotates it into the rotor frame above.

References
----------
[1] The dissertation shipped as the project reference (``dissertation.txt``), Section 2.2.1
    and Table 1; ERRATA E27.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from gearmodel.profiles.planar import repeat_teeth, rotate

__all__ = ["addendum_points", "admissible_ratio_range", "arc_end_parameter", "arc_radius", "concave_convex_bound", "cusp_onset_ratio", "dedendum_mesh_frame", "dedendum_points", "dedendum_speed", "gear_outline", "line_of_action", "mesh_transform", "root_radius", "rotation_angle", "tip_radius", "tooth_outline"]


def arc_radius(teeth, a_over_r, pitch_radius=1.0):
    """Radius ``rho`` of the addendum arc (Eq 29).

    Parameters
    ----------
    teeth : int or array_like
        Number of lobes ``N``.
    a_over_r : float or array_like
        Distance of the arc centre from the rotor centre over the pitch radius [-].
    pitch_radius : float, optional
        ``r`` [length]; 1 gives ``rho / r``.

    Returns
    -------
    ndarray
        ``rho = sqrt(r^2 + a^2 - 2 a r cos(pi / 2N))`` [length].

    Notes
    -----
    Eq 29 of [1]: the arc passes through the pitch-circle points at ``psi = +-pi/(2N)``, so
    the addendum occupies half of the angular pitch ``2 pi / N``.
    """
    r = np.asarray(pitch_radius, dtype=float)
    a = np.asarray(a_over_r, dtype=float) * r
    return np.sqrt(r * r + a * a - 2.0 * a * r * np.cos(np.pi / (2.0 * np.asarray(teeth, dtype=float))))


def arc_end_parameter(teeth, a_over_r):
    """Arc parameter ``theta_e`` of Eq 30 where the addendum arc meets the pitch circle [rad].

    ``rho sin(theta_e) = r sin(pi/2N)``, ``a + rho cos(theta_e) = r cos(pi/2N)``;
    ``theta_e`` exceeds ``pi/2`` when the arc overhangs its centre (``a/r`` near 1).
    """
    n = np.asarray(teeth, dtype=float)
    k = np.asarray(a_over_r, dtype=float)
    rho = arc_radius(n, k)
    b = np.pi / (2.0 * n)
    return np.arctan2(np.sin(b) / rho, (np.cos(b) - k) / rho)


def rotation_angle(theta, a_over_r):
    """Rotor rotation ``phi`` at which the arc point ``theta`` is in contact (Eqs 32-33) [rad].

    ``phi = theta - arcsin(a/r sin(theta))``, the principal branch of the meshing condition
    ``r sin(theta - phi) - a sin(theta) = 0`` (Eq 32: the arc normal, which passes through
    ``C``, passes through the pitch point). At ``theta = +-theta_e`` it gives
    ``phi = +-pi/(2N)``: the arc ends touch the mating rotor on the pitch point.
    """
    theta = np.asarray(theta, dtype=float)
    return theta - np.arcsin(np.asarray(a_over_r, dtype=float) * np.sin(theta))


def _theta_grid(teeth, a_over_r, n):
    te = float(arc_end_parameter(teeth, a_over_r))
    return np.linspace(-te, te, int(n))


def addendum_points(teeth, a_over_r, pitch_radius=1.0, n=201, theta=None):
    """Points ``(n, 2)`` of the addendum circular arc in the rotor frame (Eq 30).

    ``x1 = rho sin(theta)``, ``y1 = a + rho cos(theta)``, ``theta in [-theta_e, theta_e]``
    (polar angle increasing from ``-pi/(2N)`` to ``pi/(2N)``) unless ``theta`` is given.
    """
    th = _theta_grid(teeth, a_over_r, n) if theta is None else np.asarray(theta, dtype=float)
    r = float(pitch_radius)
    rho = float(arc_radius(teeth, a_over_r, r))
    a = float(a_over_r) * r
    return np.column_stack([rho * np.sin(th), a + rho * np.cos(th)])


def dedendum_mesh_frame(theta, teeth, a_over_r, pitch_radius=1.0):
    """Dedendum curve (Curve 2) of Eq 31 in the meshing frame of rotor 2 [length].

    Parameters
    ----------
    theta : array_like
        Arc parameter of the generating point [rad]; ``phi`` follows from Eq 33.

    Returns
    -------
    ndarray, shape (n, 2)
        ``x2 = rho sin(theta - 2 phi) - a sin(2 phi) + 2 r sin(phi)``,
        ``y2 = rho cos(theta - 2 phi) + a cos(2 phi) - 2 r cos(phi)`` (Eq 31), relative to
        ``O2`` with the receiving space facing -y.

    Notes
    -----
    Rederived: the arc point rotated with rotor 1 (``R(phi) p``, Eq 34) is expressed in the
    frame of rotor 2, ``q = R(phi) (R(phi) p - (0, 2r))``; this is Eq 31 as printed.
    """
    th = np.asarray(theta, dtype=float)
    r = float(pitch_radius)
    rho = float(arc_radius(teeth, a_over_r, r))
    a = float(a_over_r) * r
    phi = rotation_angle(th, a_over_r)
    return np.column_stack([rho * np.sin(th - 2 * phi) - a * np.sin(2 * phi) + 2 * r * np.sin(phi),
                            rho * np.cos(th - 2 * phi) + a * np.cos(2 * phi) - 2 * r * np.cos(phi)])


def mesh_transform(teeth):
    """Rotation [rad] taking rotor-frame points into the Eq 31 frame of rotor 2 at ``phi = 0``.

    ``q = R(pi + pi/N) g``: the space centreline at ``psi = pi/N`` (standard angle
    ``pi/2 - pi/N``) is turned to face -y. The same placement puts the second rotor of a
    pair: fixed-frame points are ``(0, 2r) + R(-phi) R(pi + pi/N) g``.
    """
    return np.pi + np.pi / float(teeth)


def dedendum_points(teeth, a_over_r, pitch_radius=1.0, n=201, theta=None):
    """Points ``(n, 2)`` of the conjugate dedendum in the rotor frame (Eqs 31-33).

    The curve of :func:`dedendum_mesh_frame` rotated by ``-(pi + pi/N)``; ordered with the
    polar angle increasing from ``pi/(2N)`` to ``3 pi/(2N)`` (space centreline at ``pi/N``).
    With ``theta`` given, the points follow ``theta`` (no reordering).
    """
    th = _theta_grid(teeth, a_over_r, n) if theta is None else np.asarray(theta, dtype=float)
    g = rotate(dedendum_mesh_frame(th, teeth, a_over_r, pitch_radius), -mesh_transform(teeth))
    if theta is None:
        psi = np.arctan2(g[:, 0], g[:, 1])
        if psi[-1] < psi[0]:
            g = g[::-1]
    return g


def line_of_action(teeth, a_over_r, pitch_radius=1.0, n=201):
    """Figure-eight line of action in the meshing frame ``(n', 2)`` (Eq 34).

    The lobe of rotor 1 contacts along
    ``x_f = rho sin(theta - phi) - a sin(phi)``, ``y_f = rho cos(theta - phi) + a cos(phi)``
    (Eq 34, the arc point rotated by ``phi``) for ``theta in [-theta_e, theta_e]``, a loop
    above the pitch point ``P = (0, r)`` that begins and ends at ``P``. While the lobe of
    rotor 2 meshes with the dedendum of rotor 1 the contact runs along the point reflection
    of that loop through ``P``; the two loops form the closed figure eight.
    """
    th = _theta_grid(teeth, a_over_r, n)
    r = float(pitch_radius)
    rho = float(arc_radius(teeth, a_over_r, r))
    a = float(a_over_r) * r
    phi = rotation_angle(th, a_over_r)
    upper = np.column_stack([rho * np.sin(th - phi) - a * np.sin(phi),
                             rho * np.cos(th - phi) + a * np.cos(phi)])
    lower = np.column_stack([-upper[:, 0], 2.0 * r - upper[:, 1]])
    return np.vstack([upper, lower[1:]])


def dedendum_speed(theta, teeth, a_over_r):
    """Signed speed ``s = dX2/dtheta . t`` of the dedendum curve along its tangent (``r = 1``).

    Returns
    -------
    ndarray
        ``s = rho (1 - 2 phi') + 2 phi' (r cos(theta - phi) - a cos(theta))`` with
        ``phi' = 1 - (a/r) cos(theta) / sqrt(1 - (a/r)^2 sin^2(theta))`` (Eq 33),
        ``t = (cos(theta - 2 phi), -sin(theta - 2 phi))`` the tangent of the arc carried to
        the frame of rotor 2.

    Notes
    -----
    Differentiating Eq 31 gives ``dX2/dtheta = s t + 2 phi' (r sin(theta - phi) - a sin(theta)) n``;
    the normal part vanishes by Eq 32, so the generated curve is regular where ``s != 0``
    and has a cusp (a singular point, the "singularities" of Table 1) where ``s`` changes
    sign. ``s(0) = rho (2a/r - 1) + 2 (r - a)^2``.
    """
    th = np.asarray(theta, dtype=float)
    k = np.asarray(a_over_r, dtype=float)
    rho = arc_radius(teeth, k)
    q = k * np.sin(th)
    phi = th - np.arcsin(q)
    dphi = 1.0 - k * np.cos(th) / np.sqrt(1.0 - q * q)
    return rho * (1.0 - 2.0 * dphi) + 2.0 * dphi * (np.cos(th - phi) - k * np.cos(th))


def tip_radius(teeth, a_over_r, pitch_radius=1.0):
    """Outer radius ``a + rho`` [length] (top of the addendum arc, ``theta = 0``)."""
    return float(a_over_r) * pitch_radius + arc_radius(teeth, a_over_r, pitch_radius)


def root_radius(teeth, a_over_r, pitch_radius=1.0):
    """Root radius ``2r - a - rho`` [length]: the dedendum point cut by the arc top (``phi = 0``)."""
    return 2.0 * pitch_radius - tip_radius(teeth, a_over_r, pitch_radius)


def _min_speed(teeth, k, n_grid=2001):
    """Minimum of :func:`dedendum_speed` over ``[0, theta_e]`` (even in theta) and its argument."""
    te = float(arc_end_parameter(teeth, k))
    th = np.linspace(0.0, te, n_grid)
    s = dedendum_speed(th, teeth, k)
    i = int(np.argmin(s))
    h = te / (n_grid - 1)
    lo, hi = max(0.0, th[i] - h), min(te, th[i] + h)
    if hi - lo <= 0.0:
        return float(s[i]), float(th[i])
    res = minimize_scalar(lambda t: float(dedendum_speed(t, teeth, k)), bounds=(lo, hi),
                          method="bounded", options={"xatol": 1e-13})
    if res.fun < s[i]:
        return float(res.fun), float(res.x)
    return float(s[i]), float(th[i])


def concave_convex_bound(teeth=None):
    """Lower bound of ``a/r`` for a concave root (concave-convex profile), 0.5 (Table 1).

    The tangent of the dedendum turns at ``d(theta - 2 phi)/dtheta = 1 - 2 phi'`` per unit
    ``theta``, which at the root (``theta = 0``, ``phi' = 1 - a/r`` from Eq 33) is
    ``2 a/r - 1``: the root is convex below ``a/r = 1/2`` and concave above, for every ``N``.
    """
    return 0.5


def cusp_onset_ratio(teeth, xtol=1e-13):
    """Largest ``a/r`` for which the dedendum curve has no cusp (Table 1 upper bound) [-].

    Root of ``min_theta s(theta; a/r) = 0`` with ``s`` from :func:`dedendum_speed`, found
    by bracketing on ``(0.5, 1)``.

    Notes
    -----
    Table 1 of [1] prints 0.9288 (N = 2) and 0.9670 (N = 3); the cusp onset is
    0.928822 and 0.966930 (ERRATA E27; 0.96693 rounds to 0.9669, Table 1's 0.9670 is
    0.96693 rounded up). At onset the double root of ``s`` lies at ``theta = pi/2``:
    there ``phi' = 1`` and ``s = 2 sqrt(r^2 - a^2) - rho``, and ``ds/dtheta = 0`` holds
    when ``rho = 2 sqrt(r^2 - a^2)``. With Eq 29 this gives the closed form
    ``a/r = (c + sqrt(c^2 + 15)) / 5``, ``c = cos(pi / 2N)`` (derived here, not in [1]).
    """
    f = lambda k: _min_speed(teeth, k)[0]
    return brentq(f, 0.5 + 1e-9, 1.0 - 1e-12, xtol=xtol, rtol=4 * np.finfo(float).eps)


def admissible_ratio_range(teeth):
    """Range ``(lower, upper)`` of ``a/r`` for a concave-convex profile without cusp (Table 1).

    ``lower`` from :func:`concave_convex_bound`, ``upper`` from :func:`cusp_onset_ratio`.
    """
    return concave_convex_bound(teeth), cusp_onset_ratio(teeth)


def tooth_outline(teeth, a_over_r, pitch_radius=1.0, n=201):
    """One lobe from the left space centreline (``psi = -pi/N``) to the right one ``(n', 2)``.

    Left half of the dedendum (mirror of the right), addendum arc, right half of the
    dedendum. Copies rotated by ``2 pi / N`` join into :func:`gear_outline`.
    """
    add = addendum_points(teeth, a_over_r, pitch_radius, n)
    ded = dedendum_points(teeth, a_over_r, pitch_radius, 2 * (n // 2) + 1)
    right = ded[: len(ded) // 2 + 1]                   # psi from pi/2N to pi/N
    left = np.column_stack([-right[::-1, 0], right[::-1, 1]])
    return np.vstack([left[:-1], add, right[1:]])


def gear_outline(teeth, a_over_r, pitch_radius=1.0, n=201):
    """Closed rotor outline ``(n', 2)`` (first point not repeated), lobe 0 centred on +y.

    Each period is the addendum arc followed by the dedendum of the next space; periods are
    rotated clockwise by ``2 pi k / N`` so the polar angle increases along the outline.
    """
    add = addendum_points(teeth, a_over_r, pitch_radius, n)
    ded = dedendum_points(teeth, a_over_r, pitch_radius, n)
    period = np.vstack([add[:-1], ded[:-1]])
    z = int(teeth)
    return repeat_teeth(period, z)
