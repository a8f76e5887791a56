"""Involute/circular-arc profile of continuous-contact helical gear pumps (CCHGP).

Section 2.2.1 (Eqs 35-41) gives the transverse profile: tip and root are circular arcs of
the same radius ``r`` centred on the pitch circle (tip arc on the tooth centreline, root
arc on the space centreline), joined by an involute tangent to both. Section 4.6 (Eqs
162-175) gives the kinematic flow of the helical pump built from it.

Conventions
-----------
Lengths in the units of the pitch radius ``R`` passed in (mm for Ref 3, Table 4), angles
in radians. Tooth frame: tooth centreline on +y, polar angle ``psi`` from +y towards +x,
a point is ``(rho sin psi, rho cos psi)``; the right-hand (x > 0) flank is the one of Eq 37
(as in :mod:`gearmodel.profiles.involute`). Meshing frame: gear 1 at the origin turning
counter-clockwise by ``phi``, gear 2 at ``(0, 2R)`` turning clockwise, pitch point
``P = (0, R)``; at ``phi = 0`` the tip-arc centre of the top tooth of gear 1 is at ``P``.

Geometry (derived here; the text states it without proof)
----------------------------------------------------------
The involute normals are tangent to the base circle ``r_b = R cos(alpha)``. The normal
through the tip-arc centre ``O1 = (0, R)`` meets the base circle at roll ``tan(alpha)``
measured on the involute of Eq 37, so the involute point at roll ``theta_B`` is at distance
``r_b (theta_B - tan alpha)`` from ``O1`` along its normal: tangency to a circle of radius
``r`` centred at ``O1`` needs ``r = r_b (theta_B - tan alpha)``, and likewise for the root
arc about ``O2`` (on the pitch circle at ``psi = pi/N``). During the mesh the contact runs
along the straight line of action through ``P`` for ``|u| <= r`` on the drive flank, then
jumps over the tip/root arcs (which coincide when their centres are both at ``P``) to the
coast flank for ``|u| <= r``. Continuous single contact over one angular pitch,
``2 (2 r / r_b) = 2 pi / N``, gives ``r = r_b pi / (2N)``: Eq 35 (a product) and Eq 36.
The text locates O1 and O2 on "Line OA and OB"; O2 lies on line OD, the space centreline
through the root point D (for Ref 3 the tangent point B is at ``psi = 8.06 deg``, the space
centreline at ``pi/N = 22.5 deg``). The profile contact ratio is ``2 r / gamma = 1/2`` with the base pitch
``gamma = 2 pi r_b / N = pi m_t cos(alpha)`` (Eq 152), and ``u`` runs over
``[-gamma/4, gamma/4]`` with period ``pi/N`` in the rotation (ERRATA E23).

References
----------
[1] The dissertation shipped as the project reference (``dissertation.txt``): Sections
    2.2.1, 2.5 (Table 4, Ref 3) and 4.6; ERRATA E19, E23, E28.
"""

from __future__ import annotations

import numpy as np

from gearmodel.numerics import wrap_angle
from gearmodel.profiles.planar import repeat_teeth

__all__ = ["arc_radius", "base_pitch", "base_radius", "contact_distance", "displacement", "flank_points", "flow_extrema", "flow_fluctuation", "gear_outline", "helix_angle_for_contact_ratio", "helix_contact_ratio", "helix_rotation", "involute_points", "involute_roll_limits", "kinematic_flow", "line_of_action", "mean_flow", "minimum_helix_angle", "profile_contact_ratio", "root_arc_points", "root_radius", "tip_arc_points", "tip_radius", "tooth_outline"]


def base_radius(pitch_radius, pressure_angle):
    """``r_b = R cos(alpha)`` [length] (Eq 154 with ``R = m_t N / 2``)."""
    return np.asarray(pitch_radius, dtype=float) * np.cos(pressure_angle)


def arc_radius(pitch_radius, teeth, pressure_angle):
    """Radius ``r`` of the tip and root arcs (Eq 35) [length].

    ``r = R cos(alpha) pi / (2N) = r_b pi / (2N)``; with ``R = m_t N / 2`` this is
    ``pi m_t cos(alpha) / 4 = gamma / 4``.

    Notes
    -----
    Eq 35 of [1] reads ``r = R . cos(alpha) . pi/2N``, a product; derived in the module
    notes from tangency of the involute to both arcs and single continuous contact.
    """
    return base_radius(pitch_radius, pressure_angle) * np.pi / (2.0 * np.asarray(teeth, dtype=float))


def tip_radius(pitch_radius, teeth, pressure_angle):
    """Untruncated tip radius ``R + r`` [length] (top of the tip arc).

    For Ref 3 (``R = 16`` mm, ``N = 8``, ``alpha = 28 deg``) this is 18.774 mm, the radius
    that reproduces the printed displacement 18.875 cc/rev; Table 4's "addendum radius"
    18.755 mm is a truncated tip (ERRATA E19).
    """
    return np.asarray(pitch_radius, dtype=float) + arc_radius(pitch_radius, teeth, pressure_angle)


def root_radius(pitch_radius, teeth, pressure_angle):
    """Root radius ``R - r`` [length] (bottom of the root arc)."""
    return np.asarray(pitch_radius, dtype=float) - arc_radius(pitch_radius, teeth, pressure_angle)


def base_pitch(transverse_module, pressure_angle):
    """Transverse base pitch ``gamma = pi m_t cos(alpha)`` [length] (Eq 152)."""
    return np.pi * np.asarray(transverse_module, dtype=float) * np.cos(pressure_angle)


def involute_roll_limits(teeth, pressure_angle):
    """Involute parameters of the tangent points with the tip and root arcs (Eq 36) [rad].

    Returns
    -------
    theta_B, theta_C : float
        ``tan(alpha) + pi/(2N)`` (tip arc, point B) and ``tan(alpha) - pi/(2N)`` (root arc,
        point C). The profile needs ``theta_C >= 0``, i.e. ``tan(alpha) >= pi/(2N)``.
    """
    t = np.tan(pressure_angle)
    h = np.pi / (2.0 * float(teeth))
    return t + h, t - h


def involute_points(theta, pitch_radius, teeth, pressure_angle):
    """Points ``(n, 2)`` of the right-hand involute flank at roll parameters ``theta`` (Eq 37).

    ``f(theta) = r_b R(theta - phi) (theta, 1)^T`` with the standard rotation matrix and
    ``phi = tan(alpha) - alpha + pi/(2N)``: polar angle ``phi - theta + arctan(theta)``,
    radius ``r_b sqrt(1 + theta^2)``. The flank crosses the pitch circle (``theta =
    tan(alpha)``) at ``psi = pi/(2N)``: tooth and space are equal on the pitch circle.
    """
    th = np.asarray(theta, dtype=float)
    rb = float(base_radius(pitch_radius, pressure_angle))
    phi = np.tan(pressure_angle) - pressure_angle + np.pi / (2.0 * float(teeth))
    e = th - phi
    return rb * np.column_stack([th * np.cos(e) - np.sin(e), th * np.sin(e) + np.cos(e)])


def _arc(center, radius, start, end, n):
    """Points of the circle arc from ``start`` to ``end`` (points on it), the short way."""
    a0 = np.arctan2(start[0] - center[0], start[1] - center[1])
    a1 = np.arctan2(end[0] - center[0], end[1] - center[1])
    d = wrap_angle(a1 - a0)
    lam = a0 + d * np.linspace(0.0, 1.0, int(n))
    return np.column_stack([center[0] + radius * np.sin(lam), center[1] + radius * np.cos(lam)])


def tip_arc_points(pitch_radius, teeth, pressure_angle, n=101):
    """Tip arc ``(n, 2)`` from A (on the tooth centreline, radius ``R + r``) to B (Eq 36)."""
    R = float(pitch_radius)
    r = float(arc_radius(R, teeth, pressure_angle))
    tb, _ = involute_roll_limits(teeth, pressure_angle)
    b = involute_points([tb], R, teeth, pressure_angle)[0]
    return _arc((0.0, R), r, (0.0, R + r), b, n)


def root_arc_points(pitch_radius, teeth, pressure_angle, n=101):
    """Root arc ``(n, 2)`` from C (Eq 36) to D (on the space centreline, radius ``R - r``)."""
    R = float(pitch_radius)
    r = float(arc_radius(R, teeth, pressure_angle))
    _, tc = involute_roll_limits(teeth, pressure_angle)
    c = involute_points([tc], R, teeth, pressure_angle)[0]
    w = np.pi / float(teeth)
    o2 = (R * np.sin(w), R * np.cos(w))
    d = ((R - r) * np.sin(w), (R - r) * np.cos(w))
    return _arc(o2, r, c, d, n)


def flank_points(pitch_radius, teeth, pressure_angle, n_arc=101, n_involute=201):
    """Right half of a tooth ``(n, 2)``: tip arc A-B, involute B-C, root arc C-D.

    The polar angle increases from 0 (A, tooth centreline) to ``pi/N`` (D, space
    centreline); the radius decreases from ``R + r`` to ``R - r``.
    """
    tb, tc = involute_roll_limits(teeth, pressure_angle)
    tip = tip_arc_points(pitch_radius, teeth, pressure_angle, n_arc)
    inv = involute_points(np.linspace(tb, tc, int(n_involute)), pitch_radius, teeth, pressure_angle)
    root = root_arc_points(pitch_radius, teeth, pressure_angle, n_arc)
    return np.vstack([tip, inv[1:], root[1:]])


def tooth_outline(pitch_radius, teeth, pressure_angle, n_arc=101, n_involute=201):
    """One tooth from the left space centreline (``psi = -pi/N``) to the right one ``(n, 2)``."""
    right = flank_points(pitch_radius, teeth, pressure_angle, n_arc, n_involute)
    left = np.column_stack([-right[::-1, 0], right[::-1, 1]])
    return np.vstack([left[:-1], right])


def gear_outline(pitch_radius, teeth, pressure_angle, n_arc=101, n_involute=201):
    """Closed transverse gear outline ``(n, 2)`` (first point not repeated), tooth 0 on +y."""
    t = tooth_outline(pitch_radius, teeth, pressure_angle, n_arc, n_involute)[:-1]
    z = int(teeth)
    return repeat_teeth(t, z)


def line_of_action(pitch_radius, teeth, pressure_angle, n_line=51, n_arc=101):
    """Closed "deformed figure-eight" line of action in the meshing frame ``(n, 2)``.

    Two straight segments through ``P = (0, R)`` at ``+-alpha`` to the common tangent, of
    half length ``r`` (involute contact, ``|u| <= gamma/4``), closed above and below ``P``
    by arcs of radius ``r`` about ``P`` (the tip arc of one gear coinciding with the root
    arc of the other at the switching instants). Order: P, drive segment up to the right,
    upper arc, coast segment down through P to the lower right, lower arc, back to P.
    """
    R = float(pitch_radius)
    r = float(arc_radius(R, teeth, pressure_angle))
    a = float(pressure_angle)
    s = np.linspace(0.0, 1.0, int(n_line))[:, None]
    p = np.array([0.0, R])
    up_r = p + r * np.array([np.cos(a), np.sin(a)])
    up_l = p + r * np.array([-np.cos(a), np.sin(a)])
    lam_u = np.linspace(a, np.pi - a, int(n_arc))             # standard angles about P
    lam_d = np.linspace(-a, -np.pi + a, int(n_arc))
    arc_u = p + r * np.column_stack([np.cos(lam_u), np.sin(lam_u)])
    arc_d = p + r * np.column_stack([np.cos(lam_d), np.sin(lam_d)])
    seg1 = p + s * (up_r - p)
    seg2 = up_l + np.linspace(0.0, 2.0, 2 * int(n_line) - 1)[:, None] * (p - up_l)
    seg3 = arc_d[-1] + s * (p - arc_d[-1])
    return np.vstack([seg1, arc_u[1:], seg2[1:], arc_d[1:], seg3[1:]])


def profile_contact_ratio(teeth, pressure_angle):
    """Transverse contact ratio of the involute portion: ``r_b (theta_B - theta_C) / gamma`` = 1/2.

    The contact length on one flank is ``r_b (theta_B - theta_C) = r_b pi / N`` (Eq 36),
    the base pitch ``2 pi r_b / N``; the arcs add only instantaneous contacts. [1] states
    ``CR_p = 0.5`` for this family (before Eq 38).
    """
    tb, tc = involute_roll_limits(teeth, pressure_angle)
    return (tb - tc) / (2.0 * np.pi / float(teeth))


def helix_rotation(width, helix_angle, teeth, transverse_module):
    """Total helix rotation ``Theta = 2 pi H tan(beta) / (N m_t pi)`` [rad] (Eq 40)."""
    return 2.0 * np.asarray(width, dtype=float) * np.tan(helix_angle) / (float(teeth) * transverse_module)


def helix_contact_ratio(width, helix_angle, transverse_module):
    """``CR_helix = Theta / (2 pi / N) = H tan(beta_p) / (pi m_t)`` [-] (Eqs 39-40).

    Equivalently ``H tan(beta) cos(alpha) / gamma``: the shift of the contact point along the
    line of action across the face width (Eq 156) in base pitches.
    """
    return np.asarray(width, dtype=float) * np.tan(helix_angle) / (np.pi * transverse_module)


def helix_angle_for_contact_ratio(cr_helix, width, transverse_module):
    """Pitch helix angle ``beta_p = arctan(CR_helix pi m_t / H)`` [rad] (inverse of Eq 39).

    Ref 3 (``H = 32`` mm, ``m_t = 4`` mm): ``CR_helix = 1`` at 21.4399 deg (ERRATA E19);
    Table 4 prints 21.44 deg.
    """
    return np.arctan(np.asarray(cr_helix, dtype=float) * np.pi * transverse_module / width)


def minimum_helix_angle(width, transverse_module, profile_cr=0.5):
    """Smallest ``beta_p`` with ``CR_p + CR_helix >= 1`` (Eqs 38, 41) [rad].

    Notes
    -----
    Eq 41 of [1] (``Theta >= pi/N``) is cited in the text that follows it as "Equation
    (13)"; it is Eq 41 (ERRATA E28). With ``CR_p = 0.5`` the bound is ``CR_helix >= 0.5``.
    """
    return helix_angle_for_contact_ratio(1.0 - profile_cr, width, transverse_module)


def contact_distance(phase, pitch_radius, teeth, pressure_angle):
    """Distance ``u`` of the bounding contact from the pitch point on the mid section [length].

    ``u`` grows at ``du = r_b dphi`` (Eq 172) from ``-gamma/4`` to ``gamma/4`` and jumps back at
    the switch between flanks: a sawtooth of period ``pi/N`` in the rotation (ERRATA E23).
    ``phase = 0`` is the instant the mid-section contact passes the pitch point.
    """
    rb = float(base_radius(pitch_radius, pressure_angle))
    d = float(arc_radius(pitch_radius, teeth, pressure_angle))
    u = rb * np.asarray(phase, dtype=float)
    return u - 2.0 * d * np.floor((u + d) / (2.0 * d))


def _saw_square_integral(u, d):
    """Antiderivative of ``saw(u)^2`` (sawtooth of half range ``d``, period ``2d``), continuous."""
    k = np.floor((u + d) / (2.0 * d))
    w = u - 2.0 * d * k
    return k * (2.0 * d ** 3 / 3.0) + (w ** 3 + d ** 3) / 3.0


def kinematic_flow(phase, teeth, transverse_module, pressure_angle, width, helix_angle,
                   outer_radius=None):
    """Instantaneous kinematic flow of the CCHGP pair ``Q / omega`` [length^3/rad] (Eqs 170-172).

    Parameters
    ----------
    phase : array_like
        Gear rotation from the instant the mid-section contact passes the pitch point [rad].
    teeth : int
    transverse_module : float
        ``m_t`` [length]; ``R = m_t N / 2``.
    pressure_angle : float
        Transverse pressure angle [rad].
    width : float
        Face width ``H`` [length].
    helix_angle : float
        Pitch helix angle ``beta_p`` [rad].
    outer_radius : float, optional
        Tip (casing) radius in Bonacini's formula; default the untruncated ``R + r``.

    Returns
    -------
    ndarray
        ``Q/omega = int_{-H/2}^{H/2} (r_a^2 - R^2 - u(z)^2) dz`` with
        ``u(z) = saw(u_0 + tan(beta) cos(alpha) z)`` (Eqs 156, 170-171), evaluated in closed
        form from the antiderivative of the squared sawtooth.

    Notes
    -----
    Every transverse section delivers Bonacini's flow (Eq 170, E21) because the sealing
    contact splits each tooth space into separate chambers (Section 4.6). ``u`` on a
    section is the sawtooth of :func:`contact_distance` (range ``[-gamma/4, gamma/4]``,
    period ``pi/N``, E23), not the single-flank range of Eq 150 named in the Figure 93
    caption. The flow is constant when ``2 CR_helix`` is an integer.
    """
    R = transverse_module * teeth / 2.0
    ra = float(tip_radius(R, teeth, pressure_angle)) if outer_radius is None else float(outer_radius)
    d = float(arc_radius(R, teeth, pressure_angle))
    u0 = contact_distance(phase, R, teeth, pressure_angle)
    c = np.tan(helix_angle) * np.cos(pressure_angle)
    if abs(c) * width < 1e-12 * d:
        sq = width * u0 ** 2
    else:
        h = 0.5 * width
        sq = (_saw_square_integral(u0 + c * h, d) - _saw_square_integral(u0 - c * h, d)) / c
    return width * (ra ** 2 - R ** 2) - sq


def flow_extrema(cr_helix, teeth, transverse_module, pressure_angle, width, outer_radius=None):
    """The two extrema of the CCHGP kinematic flow ``Q / omega`` [length^3/rad] (Eqs 173-174).

    Returns
    -------
    q1, q2 : ndarray
        ``Q_extrm,1`` (Eq 173; NaN outside ``0 <= CR_h <= 2``) and ``Q_extrm,2`` (Eq 174; NaN
        outside ``0 <= CR_h <= 1.5``). Either can be the maximum.

    Notes
    -----
    Rederived (the text omits the derivation): with ``s = u / (gamma/4)`` the flow is
    ``H [r_a^2 - R^2 - (gamma/4)^2 <saw(s)^2>]``, the mean over a window of length
    ``L = 4 CR_h`` of the period-2 sawtooth. Its stationary windows are centred on the jump
    (``s = 1``: Eq 173) and on ``s = 0`` (Eq 174). For the window centred on the jump
    ``<s^2> = (1 - (1 - L/2)^3) / (3 L/2)`` for ``L <= 4`` and ``(3 - (3 - L/2)^3)/(3 L/2)``
    for ``4 <= L <= 8``; for the window centred on 0, ``L^2/12`` for ``L <= 2`` and
    ``(2 + (L/2 - 2)^3) / (3 L/2)`` for ``2 <= L <= 6``. These are Eqs 173-174 as printed.
    They hold for ``u in [-gamma/4, gamma/4]`` with period ``pi/N`` (ERRATA E23).
    """
    cr = np.asarray(cr_helix, dtype=float)
    R = transverse_module * teeth / 2.0
    ra = float(tip_radius(R, teeth, pressure_angle)) if outer_radius is None else float(outer_radius)
    g2 = float(base_pitch(transverse_module, pressure_angle)) ** 2
    base = ra ** 2 - R ** 2
    with np.errstate(divide="ignore", invalid="ignore"):
        e1 = np.where(cr <= 1.0, g2 / 48.0 * (3.0 - 6.0 * cr + 4.0 * cr ** 2),
                      g2 / 4.0 * (9.0 / 4.0 - 1.0 / cr - 1.5 * cr + cr ** 2 / 3.0))
        e2 = np.where(cr <= 0.5, g2 / 12.0 * cr ** 2,
                      g2 / 48.0 * (12.0 - 3.0 / cr - 12.0 * cr + 4.0 * cr ** 2))
    q1 = np.where((cr >= 0.0) & (cr <= 2.0), width * (base - e1), np.nan)
    q2 = np.where((cr >= 0.0) & (cr <= 1.5), width * (base - e2), np.nan)
    return q1, q2


def flow_fluctuation(cr_helix, teeth, transverse_module, pressure_angle, width):
    """Peak-to-peak kinematic flow ``delta / omega = |Q_extrm,1 - Q_extrm,2| / omega`` (Eq 175).

    Zero at ``CR_helix = 0.5, 1, 1.5`` (ERRATA E23); defined for ``0 <= CR_h <= 1.5``.
    """
    q1, q2 = flow_extrema(cr_helix, teeth, transverse_module, pressure_angle, width)
    return np.abs(q1 - q2)


def mean_flow(teeth, transverse_module, pressure_angle, width, outer_radius=None):
    """Mean kinematic flow ``Q_mean / omega = H (r_a^2 - R^2 - gamma^2 / 48)`` [length^3/rad].

    ``u`` is uniform on ``[-gamma/4, gamma/4]`` on every section, so the mean does not depend
    on the helix (Eq 169 with ``CR_helix = 1`` is the special case where the flow is
    constant and equal to it; Eq 102 with the dual-flank range ``gamma/4``).
    """
    R = transverse_module * teeth / 2.0
    ra = float(tip_radius(R, teeth, pressure_angle)) if outer_radius is None else float(outer_radius)
    g = float(base_pitch(transverse_module, pressure_angle))
    return width * (ra ** 2 - R ** 2 - g * g / 48.0)


def displacement(teeth, transverse_module, pressure_angle, width, outer_radius=None):
    """Kinematic displacement ``2 pi Q_mean / omega`` [length^3/rev] (mm^3 for mm inputs).

    Ref 3 (Table 4): 18.878 cm^3/rev with the untruncated tip ``R + r = 18.774`` mm against the
    printed 18.875 (0.02 %); the printed addendum radius 18.755 mm gives 18.735 (ERRATA E19).
    """
    return 2.0 * np.pi * mean_flow(teeth, transverse_module, pressure_angle, width, outer_radius)
