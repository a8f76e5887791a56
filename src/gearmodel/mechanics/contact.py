"""Contact forces of involute spur and helical gear pairs (Section 5.7.3, Eqs 223-239; ERRATA E34,
E37), and of the CCHGP, whose loaded drive-flank contact is an involute segment of the same kind
(:func:`gearmodel.mechanics.gear_loads.cchgp_contact_geometry`).

Frame (project convention): gear 1 (driver) at the origin turning clockwise, gear 2 (driven) at
``(a, 0)`` turning counter-clockwise, outlet on ``y > 0``, inlet on ``y < 0``, z along the axes
with the gears on ``z in [0, H]``. SI units and radians. Everything broadcasts over time steps
(or designs); contact lines carry one trailing axis over the tooth pairs.

Line of action and the ``u-z`` plane (Figure 120)
-------------------------------------------------
For the drive flanks the transverse line of action passes through the pitch point
``P = (r_w1, 0)`` (``r_w1 = a r_b1 / (r_b1 + r_b2)``), touches the driver's base circle at
``r_b1 (cos alpha_t, sin alpha_t)`` on the outlet side and the driven gear's on the inlet side.
The coordinate ``u`` runs along it from the outlet side to the inlet side, unit vector
``e_u = (sin alpha_t, -cos alpha_t)``, ``u = 0`` at P; ``alpha_t = arccos((r_b1 + r_b2)/a)`` is
the working transverse pressure angle. A contact point moves toward +u as the driver turns, at
``du/dphi = r_b1``. The involute-to-involute segment is ``|u| <= L/2`` with ``L = CR_p p_b``
(Eq 223; ``p_b = 2 pi r_b / N`` the base pitch).

Helix rotation ``Theta`` (signed): the driver's transverse section at the top face leads the one
at the bottom face by ``Theta`` in the driver's sense of rotation, so on the plane of action a
contact line is the straight line ``u(z) = u_mid + (z - H/2) tan(beta_b)`` with the signed base
helix angle ``tan(beta_b) = Theta r_b1 / H`` (Eq 224). ``Theta = 0``: spur gears.

References
----------
[1] The dissertation shipped as the project reference, Section 5.7.3.
[2] ISO 6336-1:2019, Calculation of load capacity of spur and helical gears - Part 1, clause 9
    (tooth stiffness parameters c' and c_gamma).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = [
    "DEFAULT_SINGLE_STIFFNESS",
    "ContactForce",
    "ContactLines",
    "contact_force",
    "contact_lines",
    "correction_force",
    "correction_loads",
    "working_geometry",
]

#: single-tooth-pair stiffness per unit face width, c' = 14 N/(mm um) = 1.4e10 N/m^2: ISO 6336-1
#: clause 9 ([2]), the value for solid steel spur gears with the standard basic rack
DEFAULT_SINGLE_STIFFNESS = 14.0e9


class ContactLines(NamedTuple):
    """Contact lines on the plane of action; arrays of shape ``phi.shape + (n_pairs,)``.

    ``u_mid`` [m]: intersection with mid-face ``z = H/2`` (Eq 230, extended to every pair);
    ``u1, u2`` [m]: ends at the bottom / top side (Eq 231); ``z1, z2`` [m]: their axial
    positions; ``length`` [m] (Eq 229; spur: ``H`` on the segment, 0 off it);
    ``u_c, z_c`` [m]: centroid, the midpoint of the ends (E34); ``base_helix_angle`` [rad]:
    signed ``beta_b`` (broadcast shape of the inputs, without the pair axis).
    """

    u_mid: np.ndarray
    u1: np.ndarray
    u2: np.ndarray
    z1: np.ndarray
    z2: np.ndarray
    length: np.ndarray
    u_c: np.ndarray
    z_c: np.ndarray
    base_helix_angle: np.ndarray


class ContactForce(NamedTuple):
    """Contact force and moment on each gear; tuples ``(x, y, z)`` of arrays.

    Moments are about each gear's own centre at mid-face, ``(0, 0, H/2)`` for the driver and
    ``(a, 0, H/2)`` for the driven gear. ``line_force`` [N] is the magnitude carried by each
    contact line (pair axis last), ``total`` [N] the magnitude ``F_c`` (Eq 226).
    """

    force_driver: tuple
    moment_driver: tuple
    force_driven: tuple
    moment_driven: tuple
    line_force: np.ndarray
    total: np.ndarray


def working_geometry(base_radius_driver, base_radius_driven, center_distance):
    """Working transverse pressure angle ``alpha_t`` [rad] and pitch radius ``r_w1`` [m].

    ``cos(alpha_t) = (r_b1 + r_b2) / a`` and ``r_w1 = a r_b1 / (r_b1 + r_b2)`` (the pitch point
    divides the centre distance in the ratio of the base radii). ``a`` is clipped below at
    ``r_b1 + r_b2``.
    """
    rb1 = np.asarray(base_radius_driver, dtype=float)
    rb2 = np.asarray(base_radius_driven, dtype=float)
    a = np.asarray(center_distance, dtype=float)
    alpha = np.arccos(np.clip((rb1 + rb2) / a, -1.0, 1.0))
    return alpha, a * rb1 / (rb1 + rb2)


def contact_lines(phi, delta, helix_rotation, base_radius, contact_length, n_teeth, face_width,
                  n_pairs=None):
    """Every contact line of the drive flanks on the plane of action (Eqs 223, 224, 229-232).

    Parameters
    ----------
    phi : array_like
        Driver angular position [rad], increasing with its (clockwise) rotation (Eq 230).
    delta : array_like
        Meshing angle ``delta`` [rad] (Figure 12): ``phi = delta`` puts a contact at the
        pitch point on the mid-face section.
    helix_rotation : array_like
        Signed helix rotation ``Theta`` of the driver [rad] (module docstring); 0 for spur.
    base_radius : array_like
        Driver base radius ``r_b1`` [m].
    contact_length : array_like
        Length ``L`` [m] of the involute contact segment on the line of action
        (Eq 223: ``CR_p`` times the base pitch).
    n_teeth : array_like
        Driver teeth ``N`` (the pairs are one base pitch ``2 pi r_b1 / N`` apart).
    face_width : array_like
        ``H`` [m].
    n_pairs : int, optional
        Tooth pairs to return; default the most that can touch the window,
        ``ceil((L + |Theta| r_b) / p_b) + 1``. Pairs not in contact have zero length.

    Returns
    -------
    ContactLines

    Notes
    -----
    Pair ``k`` crosses mid-face at ``u_mid,k = (phi - delta) r_b + k p_b`` (Eq 230 for
    ``k = 0``); the returned pairs are the consecutive ``k`` starting with the first one that
    can reach the window ``|u| <= L/2``. Ends (Eq 231, ``Theta`` signed):
    ``u1 = clip(u_mid - Theta r_b / 2, -L/2, L/2)`` (bottom side),
    ``u2 = clip(u_mid + Theta r_b / 2, -L/2, L/2)`` (top side), with axial positions
    ``z_j = H/2 + (u_j - u_mid) / tan(beta_b)`` and length
    ``hypot(u2 - u1, z2 - z1) = |u1 - u2| / |sin(beta_b)|`` (Eq 229). Eq 229 is 0/0 for spur
    gears; there the line is the whole face width, ``z1 = 0``, ``z2 = H``, length ``H`` for
    ``-L/2 <= u_mid < L/2`` (half-open so that a pair leaving and one entering at an integer
    contact ratio are not both counted) and zero otherwise. Centroid: ``u_c = (u1 + u2)/2``,
    ``z_c = (z1 + z2)/2`` (E34; Eq 232 is not printed in [1]).
    """
    phi = np.asarray(phi, dtype=float)
    rb = np.asarray(base_radius, dtype=float)
    theta = np.asarray(helix_rotation, dtype=float)
    big_l = np.asarray(contact_length, dtype=float)
    h = np.asarray(face_width, dtype=float)
    pb = 2.0 * np.pi * rb / np.asarray(n_teeth, dtype=float)
    half_window = 0.5 * big_l + 0.5 * np.abs(theta) * rb
    if n_pairs is None:
        n_pairs = int(np.max(np.ceil(2.0 * half_window / pb))) + 1
    s = (phi - np.asarray(delta, dtype=float)) * rb
    k0 = np.ceil((-half_window - s) / pb)
    k = np.arange(n_pairs, dtype=float)
    ex = (...,) + (None,)
    u_mid = (s + k0 * pb)[ex] + k * np.asarray(pb)[ex]
    tan_b = theta * rb / h
    spur = tan_b == 0.0
    lo, hi = -0.5 * big_l, 0.5 * big_l
    shift = (0.5 * theta * rb)[ex]
    u1 = np.clip(u_mid - shift, lo[ex], hi[ex])
    u2 = np.clip(u_mid + shift, lo[ex], hi[ex])
    tan_safe = np.where(spur, 1.0, tan_b)[ex]
    hh = h[ex]
    on = (u_mid >= lo[ex]) & (u_mid < hi[ex])
    z1 = np.where(spur[ex], np.where(on, 0.0, 0.5 * hh),
                  np.clip(0.5 * hh + (u1 - u_mid) / tan_safe, 0.0, hh))
    z2 = np.where(spur[ex], np.where(on, hh, 0.5 * hh),
                  np.clip(0.5 * hh + (u2 - u_mid) / tan_safe, 0.0, hh))
    u1 = np.where(spur[ex] & ~on, u_mid, u1)
    u2 = np.where(spur[ex] & ~on, u_mid, u2)
    length = np.hypot(u2 - u1, z2 - z1)
    return ContactLines(u_mid, u1, u2, z1, z2, length, 0.5 * (u1 + u2), 0.5 * (z1 + z2),
                        np.arctan(tan_b))


def contact_force(driven_torque, lines, base_radius_driver, base_radius_driven, center_distance,
                  face_width):
    """Drive-flank contact force and its moments on both gears (Eqs 225-228, 233-238).

    Parameters
    ----------
    driven_torque : array_like
        ``T_slave`` [N m]: the load torque of the fluid on the driven gear, positive when it
        resists the driven gear's (counter-clockwise) rotation, i.e. the fluid's moment on
        gear 2 is ``-T_slave e_z``. Negative values (the fluid driving gear 2, which would move
        the contact to the coast flanks) are not modelled and give zero force.
    lines : ContactLines
        From :func:`contact_lines` (same broadcast shape as ``driven_torque``).
    base_radius_driver, base_radius_driven : array_like
        ``r_b1``, ``r_b2`` [m].
    center_distance : array_like
        Instantaneous centre distance ``a`` [m] (sets the working pressure angle).
    face_width : array_like
        ``H`` [m].

    Returns
    -------
    ContactForce
        Forces and moments (about each gear's mid-face centre) on driver and driven gear.

    Notes
    -----
    Magnitude (Eqs 225-226): the transverse component balances the driven torque about the
    driven gear's base circle, ``F_c cos(beta_b) r_b2 = T_slave``, where Eq 226's
    ``m z cos(alpha_0t) / 2`` is ``r_b2``. Direction: normal to the tooth, hence in the plane
    of action and perpendicular to the contact line ``(tan(beta_b), 1)`` in ``(u, z)``; on the
    driven gear it pushes toward +u:
    ``F_driven = F_c (cos(beta_b) sin(alpha_t), -cos(beta_b) cos(alpha_t), -sin(beta_b))``
    and ``F_driver = -F_driven`` (Eqs 227-228 with the signed ``beta_b``; the driver's axial
    component is ``+F_c sin(beta_b)``, ``|F_z| = F_u tan(beta_b)`` with ``F_u = T/r_b2``,
    Eq 258). Each line carries ``F_c L_i / sum L`` (Eqs 233-235) at its centroid.

    Eq 236 of [1] reads ``x_i = u_i sin(alpha_0t)``, ``y_i = -u_i cos(alpha_0t)``: these are
    coordinates relative to the pitch point, measured with the standard pressure angle. The
    correct position of the centroid is ``P + u_i e_u`` with the working angle ``alpha_t`` of
    Eq 227 (the line of action of the actual centre distance), and Eqs 237-238, as printed
    with one ``r_i`` for both gears, give the moment about the pitch point; the moment about
    each gear's centre ``c_g`` is ``(r_i - c_g) x F``. Without the pitch point's offset the
    moment of the axial component, ``-r_w1 F_z`` in ``M_y`` of the driver, is lost and
    ``M_z`` comes out zero instead of the torque. With it, ``M_z`` of the driven gear equals
    ``T_slave`` for every line position (the lever arm of a force along the line of action is
    the base radius).
    """
    t = np.maximum(np.asarray(driven_torque, dtype=float), 0.0)
    rb2 = np.asarray(base_radius_driven, dtype=float)
    a = np.asarray(center_distance, dtype=float)
    h = np.asarray(face_width, dtype=float)
    alpha, rw1 = working_geometry(base_radius_driver, rb2, a)
    beta = np.asarray(lines.base_helix_angle, dtype=float)
    cb, sb = np.cos(beta), np.sin(beta)
    fc = t / (rb2 * cb)                                                  # Eq 226
    total_len = np.sum(lines.length, axis=-1)
    share = lines.length / np.where(total_len > 0.0, total_len, 1.0)[..., None]
    f_line = fc[..., None] * share                                       # Eq 235
    ex = (...,) + (None,)
    sa, ca = np.sin(alpha), np.cos(alpha)
    # unit direction of the force on the driven gear
    nx, ny, nz = cb * sa, -cb * ca, -sb
    # centroid positions in the pump frame
    px = rw1[ex] + lines.u_c * sa[ex]
    py = -lines.u_c * ca[ex]
    pz = lines.z_c

    def _moments(cx, sign):
        rx, ry, rz = px - cx, py, pz - 0.5 * h[ex]
        fx, fy, fz = (sign * f_line * np.asarray(c)[ex] for c in (nx, ny, nz))
        return (np.sum(ry * fz - rz * fy, axis=-1), np.sum(rz * fx - rx * fz, axis=-1),
                np.sum(rx * fy - ry * fx, axis=-1))

    f_tot = np.sum(f_line, axis=-1)
    force_driven = (f_tot * nx, f_tot * ny, f_tot * nz)
    force_driver = tuple(-c for c in force_driven)
    return ContactForce(force_driver, _moments(0.0, -1.0), force_driven, _moments(a[ex], 1.0),
                        f_line, np.where(total_len > 0.0, fc, 0.0))


def correction_force(center_distance_top, center_distance_bottom, dual_flank_distance,
                     stiffness_per_width=DEFAULT_SINGLE_STIFFNESS, face_width=None):
    """Dual-flank correction force at the top and bottom ends of the mesh (Eq 239, Fig 126).

    Parameters
    ----------
    center_distance_top, center_distance_bottom : array_like
        Instantaneous centre distance ``i`` [m] of the two gear axes at the top (``z = H``)
        and bottom (``z = 0``) face sections (e.g. from
        :func:`gearmodel.mechanics.loads.eccentric_position` of both gears).
    dual_flank_distance : array_like
        Dual-flank (zero-backlash) centre distance ``i_df`` [m].
    stiffness_per_width : array_like, optional
        Meshing stiffness per unit face width [N/m^2]; default ISO 6336-1's single stiffness
        ``c' = 14 N/(mm um)`` (:data:`DEFAULT_SINGLE_STIFFNESS`).
    face_width : array_like
        ``H`` [m] (required).

    Returns
    -------
    force_top, force_bottom : ndarray
        Magnitudes [N] >= 0 of the two concentrated forces that push the gears apart along
        their centre line, at the top and bottom face.

    Notes
    -----
    Eq 239 of [1] (E37: ``i`` the instantaneous and ``i_df`` the dual-flank centre distance),
    ``F_c2 = K (i_df - i)`` for ``i <= i_df``, 0 otherwise, applied as the two springs of
    Figure 126, one per end with ``K = c' H / 2`` each, so that uniform penetration gives the
    total ``c' H (i_df - i)`` of a distributed spring bed. A misaligned pair penetrating at
    one end only loads that end. The end springs carry a linearly varying penetration with
    the right total force but three times the moment of the distributed bed
    (``c' (d_t - d_b) H^2 / 4`` against ``/12``); this is the dissertation's model and is
    kept. ``K`` is the radial stiffness of Eq 239; the flank geometry (the two normal
    contacts of the dual-flank mesh inclined by the pressure angle) is folded into it, as in [1].
    """
    if face_width is None:
        raise TypeError("correction_force() needs face_width")
    k_end = 0.5 * np.asarray(stiffness_per_width, dtype=float) * np.asarray(face_width, dtype=float)
    i_df = np.asarray(dual_flank_distance, dtype=float)
    top = k_end * np.maximum(i_df - np.asarray(center_distance_top, dtype=float), 0.0)
    bottom = k_end * np.maximum(i_df - np.asarray(center_distance_bottom, dtype=float), 0.0)
    return top, bottom


def correction_loads(force_top, force_bottom, direction_x, direction_y, face_width):
    """Forces and moments of the correction springs on both gears (Eqs 239, 243).

    Parameters
    ----------
    force_top, force_bottom : array_like
        Spring force magnitudes [N] from :func:`correction_force`.
    direction_x, direction_y : array_like
        Unit vector ``n`` from the driver's axis to the driven gear's axis (``(1, 0)`` in the
        nominal position).
    face_width : array_like
        ``H`` [m].

    Returns
    -------
    force_driver, moment_driver, force_driven, moment_driven : tuple of ndarray
        ``(x, y, z)`` components [N, N m]; moments about each gear's mid-face centre.

    Notes
    -----
    The driven gear is pushed along ``+n``, the driver along ``-n``. The points of application
    lie on the centre line at ``z' = +H/2`` (top) and ``-H/2`` (bottom) from the centres, so
    with ``r = rho n + z' e_z`` the moment is ``z' e_z x f n = (-z' f n_y, z' f n_x, 0)``.
    """
    ft = np.asarray(force_top, dtype=float)
    fb = np.asarray(force_bottom, dtype=float)
    nx = np.asarray(direction_x, dtype=float)
    ny = np.asarray(direction_y, dtype=float)
    half = 0.5 * np.asarray(face_width, dtype=float)
    f = ft + fb
    lever = half * (ft - fb)                                  # sum of z' f
    zero = np.zeros_like(f * nx)
    force_driven = (f * nx, f * ny, zero)
    moment_driven = (-lever * ny, lever * nx, zero)
    force_driver = (-f * nx, -f * ny, zero)
    moment_driver = (lever * ny, -lever * nx, zero)
    return force_driver, moment_driver, force_driven, moment_driven
