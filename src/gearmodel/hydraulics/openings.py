"""Opening geometry of the connections: hydraulic diameters of helical openings (Eqs 194-198),
tip leakage areas (Eqs 192-193) and the tip/casing gap of an eccentric gear (Figure 109)."""

from __future__ import annotations

import numpy as np

from gearmodel.hydraulics.orifice import nonneg

__all__ = ["helical_opening_area", "helical_opening_perimeter", "hydraulic_diameter", "radial_tip_gap", "section_phase", "tip_helix_angle", "tip_leakage_area", "tip_leakage_area_profile"]


def hydraulic_diameter(area, perimeter):
    """Hydraulic diameter ``D_h = 4 A / P`` [m] (Eq 194).

    Parameters
    ----------
    area : array_like
        Opening area [m^2].
    perimeter : array_like
        Wetted perimeter of the opening [m].

    Returns
    -------
    ndarray
        ``D_h`` [m]; 0 where ``A <= 0`` or ``P <= 0`` (closed or degenerate opening), which
        makes :func:`orifice_flow` return 0 there.

    Notes
    -----
    The perimeter is floored at the isoperimetric minimum ``sqrt(4 pi A)``, so that ``D_h``
    never exceeds the diameter ``2 sqrt(A/pi)`` of the circle of the same area. This is a no-op
    for any consistent input -- a planar opening, and also a helical opening with
    ``A = int s dz`` (every surface spanning its boundary has an area >= ``int s dz``, and the
    minimal one <= ``P^2 / (4 pi)``) -- and keeps ``D_h`` finite for inconsistent data (a
    perimeter that underflowed while the area did not).
    """
    a = np.asarray(area, dtype=float)
    p = np.asarray(perimeter, dtype=float)
    a, p = np.broadcast_arrays(a, p)
    valid = (a > 0) & (p > 0)
    p_eff = np.maximum(p, np.sqrt(4.0 * np.pi * np.maximum(a, 0.0)))
    return 4.0 * np.divide(a, p_eff, out=np.zeros(a.shape), where=valid)


def section_phase(phi, z, face_width, helix_rotation):
    """Profile angle of the cross-section at axial position ``z`` [rad] (Eqs 72-73, 197).

    ``phi(z) = phi + Theta (1/2 - z/H)``: ``phi`` is the gear angle of the mid-section, ``z`` is
    measured from the bottom face (``z = 0``: ``phi + Theta/2``; ``z = H``: ``phi - Theta/2``).
    Use it to sample the 2-D segment lengths and end points on an axial grid for
    :func:`helical_opening_area` and :func:`helical_opening_perimeter`.
    """
    return phi + helix_rotation * (0.5 - np.asarray(z, dtype=float) / face_width)


def _trapz(y, z):
    z = np.asarray(z, dtype=float)
    return np.sum(0.5 * (y[..., 1:] + y[..., :-1]) * np.diff(z), axis=-1)


def helical_opening_area(z, segment_length):
    """Area of a helical radial opening, ``A = int s(z) dz`` [m^2] (Tables 5, 7).

    Parameters
    ----------
    z : array_like, shape (nz,)
        Increasing axial grid [m] from the lower to the upper delimiting section (``z_1``,
        ``z_2``: gear faces or sealing surfaces).
    segment_length : array_like, shape (..., nz)
        2-D segment length ``s`` (e.g. ``hvd``, ``lvs``, ``fg``, ``cl``) of the cross-section at
        each ``z`` [m]; negative values are treated as 0.

    Notes
    -----
    Trapezoidal rule, exact for an ``s`` that is piecewise linear on the grid; it is the area of
    the same piecewise-linear surface whose perimeter :func:`helical_opening_perimeter` returns.
    """
    return _trapz(nonneg(segment_length), z)


def helical_opening_perimeter(z, start_points, end_points, segment_length=None, sealed_tol=0.0):
    """Perimeter of a helical radial opening (Eqs 195-198), excluding fully sealed parts.

    Parameters
    ----------
    z : array_like, shape (nz,)
        Increasing axial grid [m], ``z[0] = z_1`` and ``z[-1] = z_2`` the delimiting sections.
    start_points, end_points : array_like, shape (..., nz, k)
        Transverse coordinates of the two end points of the 2-D segment at each ``z`` [m]
        (``k = 2`` for ``(x, y)``; ``k = 1`` for a scalar in-plane coordinate ``r(z)`` as in
        Eq 198). Broadcast against each other.
    segment_length : array_like, shape (..., nz), optional
        Segment length ``s(z)`` [m]; by default the straight distance between the end points.
    sealed_tol : float, optional
        A section with ``s <= sealed_tol`` [m] is sealed (default 0: exactly closed).

    Returns
    -------
    ndarray, shape (...)
        Perimeter ``P`` [m].

    Notes
    -----
    ``P = L_top + L_bottom + L_left + L_right`` (Eq 195). ``L_bottom = s(z_1)`` and
    ``L_top = s(z_2)`` are the segment lengths at the delimiting sections, at the profile angles
    of Eq 197 (:func:`section_phase`), Eq 196. The side curves are the 3-D paths of the two
    segment end points, ``L = int sqrt(|dr/dz|^2 + 1) dz`` (Eq 198), integrated here as the
    lengths of the polylines ``(r(z_j), z_j)``: exact for end points that move linearly in ``z``
    (a sheared opening), second order in the grid spacing otherwise.

    Fully sealed axial ranges (Figure 112) are excluded: a grid interval contributes its two
    side chords only if the opening is open (``s > sealed_tol``) at one of its ends. Where the
    opening closes at an interior section, ``s = 0`` there, so that section adds no top/bottom
    length; only the sections ``z_1`` and ``z_2`` can add one. An opening that closes between
    two samples is treated as closing at the sealed sample (linear interpolation of the end
    points), so the position of the closure is resolved to the grid spacing: refine the grid
    there if needed. Several open ranges separated by sealed ones give the sum of their
    perimeters. A fully sealed opening has ``P = 0``.
    """
    z = np.asarray(z, dtype=float)
    p0 = np.asarray(start_points, dtype=float)
    p1 = np.asarray(end_points, dtype=float)
    if segment_length is None:
        s = np.sqrt(np.sum((p1 - p0) ** 2, axis=-1))
    else:
        s = np.asarray(segment_length, dtype=float)
    is_open = s > sealed_tol
    s = np.where(is_open, s, 0.0)
    interval_open = is_open[..., 1:] | is_open[..., :-1]
    dz2 = np.diff(z) ** 2

    def side(p):
        return np.sqrt(np.sum(np.diff(p, axis=-2) ** 2, axis=-1) + dz2)

    sides = np.where(interval_open, side(p0) + side(p1), 0.0)
    return s[..., 0] + s[..., -1] + np.sum(sides, axis=-1)


def tip_helix_angle(tip_radius, teeth, cr_helix, face_width):
    """Helix angle at the addendum circle ``beta_a`` [rad] (Eq 193).

    ``beta_a = arctan(2 pi R_a CR_helix / (N H))``; ``2 pi CR_helix / N`` is the total helix
    rotation ``Theta`` (Eq 61), so ``tan(beta_a) = R_a Theta / H``.
    """
    return np.arctan2(2.0 * np.pi * tip_radius * cr_helix / teeth, face_width)


def tip_leakage_area(h_tip, face_width, tip_radius, teeth, cr_helix):
    """Radial (tip) leakage area for a gap uniform along the face width [m^2] (Eqs 192-193).

    Parameters
    ----------
    h_tip : array_like
        Radial gap between tooth tip and casing [m] (:func:`radial_tip_gap`); negative values
        (contact) are treated as 0.
    face_width : array_like
        Gear face width ``H`` [m] (the axial extent of the tip inside the casing).
    tip_radius : array_like
        Addendum radius ``R_a`` [m].
    teeth : array_like
        Number of teeth ``N``.
    cr_helix : array_like
        Helix contact ratio ``CR_helix = Theta N / (2 pi)`` (Eq 61); 0 for spur gears.

    Returns
    -------
    ndarray
        ``A_tip = h H / cos(beta_a)`` [m^2]; ``h H`` exactly for a spur gear.

    Notes
    -----
    Eq 192 with a constant ``h``: ``A = h H / cos(beta_a)``, ``beta_a`` from Eq 193. It is
    computed as ``h hypot(H, R_a Theta)``: ``H / cos(beta_a)`` is the length of the tip helix.
    """
    rot_arc = 2.0 * np.pi * np.asarray(tip_radius, dtype=float) * cr_helix / teeth
    return nonneg(h_tip) * np.hypot(face_width, rot_arc)


def tip_leakage_area_profile(z, h_tip, face_width, tip_radius, teeth, cr_helix):
    """Radial (tip) leakage area for a gap varying along ``z`` [m^2] (Eqs 192-193).

    Parameters
    ----------
    z : array_like, shape (nz,)
        Increasing axial grid [m] over the part of the tip that seals against the casing (the
        whole face, or the part inside the casing arc, Figure 105).
    h_tip : array_like, shape (..., nz)
        Radial gap at each ``z`` [m]; negative values are treated as 0. Set it to 0 on axial
        ranges where the tip does not form this connection.
    face_width : array_like
        Gear face width ``H`` [m], which fixes ``beta_a`` (Eq 193).
    tip_radius, teeth, cr_helix
        As in :func:`tip_leakage_area`.

    Returns
    -------
    ndarray, shape (...)
        ``A_tip = int h_tip(z) dz / cos(beta_a)`` (trapezoidal rule) [m^2].
    """
    rot_arc = 2.0 * np.pi * np.asarray(tip_radius, dtype=float) * cr_helix / teeth
    sec_beta = np.hypot(face_width, rot_arc) / face_width
    return _trapz(nonneg(h_tip), z) * sec_beta


def radial_tip_gap(theta, casing_radius, tip_radius, eccentricity_x, eccentricity_y,
                   reference="casing"):
    """Radial gap between the casing bore and the tip circle of an eccentric gear (Figure 109).

    Parameters
    ----------
    theta : array_like
        Polar angle [rad], measured from the x axis (Figure 55 axes: x joins the gear centres,
        outlet towards +y, inlet towards -y).
    casing_radius : array_like
        Radius ``R_c`` of the casing bore, centred at the nominal gear centre [m].
    tip_radius : array_like
        Tip (addendum) radius ``R_t`` [m]; the nominal clearance is ``c = R_c - R_t``.
    eccentricity_x, eccentricity_y : array_like
        Displacement ``e = (e_x, e_y)`` of the gear centre from the nominal centre [m] (e.g.
        ``e_y < 0`` for the shaft pushed towards the inlet, Figure 109).
    reference : {"casing", "gear"}, optional
        ``"casing"`` (default): ``theta`` is measured at the nominal (casing) centre, and the gap
        is the distance along that ray from the tip circle to the casing circle.
        ``"gear"``: ``theta`` is measured at the displaced gear centre (the angle of a tooth tip
        in the gear's own frame), and the gap is the distance along that ray from the tip
        circle to the casing.

    Returns
    -------
    ndarray
        Gap ``h >= 0`` [m].

    Notes
    -----
    With ``n = (cos theta, sin theta)``, ``e_n = e . n`` and ``e_t = e_x sin theta - e_y cos
    theta`` (the components of ``e`` along and across the ray), the exact gaps are

    * casing: ``h = R_c - e_n - sqrt(R_t^2 - e_t^2) = c - e_n + e_t^2 / (R_t + sqrt(R_t^2 - e_t^2))``
    * gear:   ``h = sqrt(R_c^2 - e_t^2) - e_n - R_t = c - e_n - e_t^2 / (R_c + sqrt(R_c^2 - e_t^2))``

    (evaluated in the right-hand, cancellation-free form). Both have the first-order
    approximation ``h ~ c - e_x cos theta - e_y sin theta`` with an error ``~ e_t^2 / (2R)``
    (``~1e-8 m`` for ``e = 25 um``, ``R = 20 mm``); they are exact, ``c -/+ |e|``, along the
    eccentricity direction and opposite to it. The gap is clipped at 0 where the tip would cut
    into the casing (contact: ``|e|`` larger than the clearance); the clip is a kink, which is
    harmless for a gap precomputed as a function of gear angle but should be replaced by a
    minimum gap if ``e`` is a state of the solver. A ray that misses the circle (``|e_t| > R``,
    only for eccentricities of the order of the radius) uses ``e_t = R``.
    """
    th = np.asarray(theta, dtype=float)
    rc = np.asarray(casing_radius, dtype=float)
    rt = np.asarray(tip_radius, dtype=float)
    ex = np.asarray(eccentricity_x, dtype=float)
    ey = np.asarray(eccentricity_y, dtype=float)
    c, s = np.cos(th), np.sin(th)
    e_n = ex * c + ey * s
    e_t2 = (ex * s - ey * c) ** 2
    if reference == "casing":
        r = rt
        sign = 1.0
    elif reference == "gear":
        r = rc
        sign = -1.0
    else:
        raise ValueError(f"reference must be 'casing' or 'gear', not {reference!r}")
    e_t2 = np.minimum(e_t2, r * r)
    second = e_t2 / (r + np.sqrt(r * r - e_t2))
    # r + sqrt(...) >= r > 0 for a physical radius, so the division is safe
    return np.maximum((rc - rt) - e_n + sign * second, 0.0)
