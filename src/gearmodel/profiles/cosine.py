"""Cosine-rack gear profile and its kinematic flow (Section 2.2.2, Eqs 42-57; Section 8.2,
Eqs 307-308; ERRATA E21, E24-E26).

A rack with the sinusoidal profile of Eq 42 generates two identical gears (the second method
of Figure 21). The design variables are the tooth count ``z = N`` and the amplitude ratio
``beta = A/m``; the module only scales. All lengths are in module units and all angles in
radians. The profile parameter is ``theta = 2u/m`` (Eq 46): ``theta = 0`` and ``theta = pi``
are the two pitch-point contacts of one rack period (one per flank), ``theta = pi/2`` is the
gear tip and ``theta = 3 pi/2`` the root.

Frames: the gear centre is the origin and the pitch point is ``P = (0, N/2)``. A rack point
of parameter ``theta`` is in contact when the rack has moved by ``s = -theta/2 -
beta^2 sin(2 theta)`` and the gear has turned (rolling, ``r_p = N/2``) by ``phi = 2 s / N``
(Eq 52, counter-clockwise positive). Unless stated otherwise, profile points are given in the
gear frame of Eq 44 (pitch point of ``theta = 0`` on ``+y``); :func:`tooth_points` and
:func:`gear_points` rotate them so that a tooth centreline lies on ``+y`` like
:func:`gearmodel.profiles.involute.involute_points`.
"""

from __future__ import annotations

import numpy as np

from gearmodel.numerics import bisect, newton_bisect

# --------------------------------------------------------------------------------------------
# rack, meshing curve and generated profile (Eqs 42-47, 52)
# --------------------------------------------------------------------------------------------

def pitch_radius(teeth):
    """Generating (and operating) pitch radius ``r_p = N/2`` [module units]."""
    return np.asarray(teeth, dtype=float) / 2.0


def rack_points(teeth, beta, theta, shift=0.0):
    """Points of the cosine rack cutter (Eq 42) in the gear-centre frame [module units].

    Parameters
    ----------
    teeth : int
        ``N``; places the pitch line at ``y = N/2``.
    beta : float
        Amplitude-to-module ratio ``A/m`` [-].
    theta : array_like
        Profile parameter ``theta = 2u/m`` [rad] (Eq 46).
    shift : float, optional
        Rack displacement along ``x`` [module units].

    Returns
    -------
    ndarray, shape (n, 2)
        ``(theta/2 + shift, N/2 + beta sin(theta))``.

    Notes
    -----
    Eq 42 of [1] divided by ``m``. The rack period ``pi`` (in ``x``) is the circular pitch.
    """
    theta = np.asarray(theta, dtype=float)
    return np.stack([0.5 * theta + shift, pitch_radius(teeth) + beta * np.sin(theta)], axis=-1)


def rack_position(beta, theta):
    """Rack displacement ``s(theta) = -theta/2 - beta^2 sin(2 theta)`` at which the rack point
    ``theta`` is in contact [module units].

    Notes
    -----
    Meshing condition: the rack normal ``(-2 beta cos(theta), 1)`` at the displaced point
    ``(theta/2 + s, N/2 + beta sin(theta))`` passes through the pitch point ``(0, N/2)``.
    """
    theta = np.asarray(theta, dtype=float)
    return -0.5 * theta - beta * beta * np.sin(2.0 * theta)


def gear_rotation(teeth, beta, theta):
    """Gear rotation at which parameter ``theta`` is in contact (Eq 52) [rad].

    ``phi = -(2 beta^2 sin(2 theta) + theta) / N = s / r_p``.
    """
    return 2.0 * rack_position(beta, theta) / np.asarray(teeth, dtype=float)


def meshing_curve(teeth, beta, theta):
    """Meshing curve (line of action) ``M(theta)`` in the fixed frame (Eq 45) [module units].

    Returns
    -------
    ndarray, shape (n, 2)
        ``(-beta^2 sin(2 theta), N/2 + beta sin(theta))``: the figure-8 of Figure 25, with the
        crossing at the pitch point (``theta = 0, pi``). It is also the gear-gear line of action
        of the identical pair at centre distance ``N``.
    """
    theta = np.asarray(theta, dtype=float)
    return np.stack([-beta * beta * np.sin(2.0 * theta),
                     pitch_radius(teeth) + beta * np.sin(theta)], axis=-1)


def _mesh_complex(teeth, beta, theta):
    """``M``, ``M'``, ``M''`` of Eq 45 as complex numbers (``x + i y``)."""
    b2 = beta * beta
    m0 = -b2 * np.sin(2 * theta) + 1j * (pitch_radius(teeth) + beta * np.sin(theta))
    m1 = -2 * b2 * np.cos(2 * theta) + 1j * beta * np.cos(theta)
    m2 = 4 * b2 * np.sin(2 * theta) - 1j * beta * np.sin(theta)
    return m0, m1, m2


def profile_complex(teeth, beta, theta, derivatives=False):
    """Generated gear profile ``w(theta)`` as a complex number (Eqs 43-44, ERRATA E24).

    Parameters
    ----------
    teeth : int
    beta : float
    theta : array_like
        Profile parameter [rad].
    derivatives : bool, optional
        Also return ``dw/dtheta`` and ``d^2w/dtheta^2``.

    Returns
    -------
    w : ndarray of complex
        ``x + i y`` in the gear frame [module units]; with ``derivatives`` a tuple
        ``(w, w', w'')``.

    Notes
    -----
    ``w = M(theta) exp(i phi(theta))``: the contact point of Eq 45 turned back by the gear
    rotation of Eq 52. Eq 44 of [1] reads, in its second line, ``exp(i(-2 beta/N sin 2 theta
    - theta/N))``; the correct form is ``exp(i(-2 beta^2/N sin 2 theta - theta/N))`` (E24), as
    its own first line (``2 A^2/(m^2 N)``) and Eq 52 give.
    """
    theta = np.asarray(theta, dtype=float)
    z = np.asarray(teeth, dtype=float)
    b2 = beta * beta
    phi = gear_rotation(teeth, beta, theta)
    e = np.exp(1j * phi)
    m0, m1, m2 = _mesh_complex(teeth, beta, theta)
    w = m0 * e
    if not derivatives:
        return w
    p1 = -(1.0 + 4.0 * b2 * np.cos(2 * theta)) / z         # Eq 53
    p2 = 8.0 * b2 * np.sin(2 * theta) / z
    w1 = (m1 + 1j * p1 * m0) * e
    w2 = (m2 + 2j * p1 * m1 + 1j * p2 * m0 - p1 * p1 * m0) * e
    return w, w1, w2


def profile_points(teeth, beta, theta):
    """Generated gear profile points ``(Re w, Im w)`` in the Eq 44 frame, shape (n, 2)."""
    w = profile_complex(teeth, beta, theta)
    return np.stack([w.real, w.imag], axis=-1)


def _curvature_radius(d1, d2):
    """Signed radius of curvature ``|c'|^3 / (x'y'' - x''y')`` of a complex-valued curve."""
    cross = (np.conj(d1) * d2).imag
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.abs(d1) ** 3 / cross


def meshing_curve_curvature_radius(beta, theta):
    """Radius of curvature of the meshing curve (Eq 47 corrected, ERRATA E24) [module units].

    Notes
    -----
    Eq 47 of [1] reads ``R = |x'y'' - x''y'| / (x' + y')^{3/2}``; the correct form is
    ``R = (x'^2 + y'^2)^{3/2} / |x'y'' - x''y'|``. The printed fraction (with E24's squared
    denominator) is the curvature ``1/R``; only the reciprocal gives Eq 48, ``R = 4 beta^3``
    at ``theta = pi/2``. Independent of ``N``.
    """
    theta = np.asarray(theta, dtype=float)
    _, m1, m2 = _mesh_complex(0.0, beta, theta)
    return np.abs(_curvature_radius(m1, m2))


def tip_curvature_radius(beta):
    """``R = 4 beta^3`` (Eq 48): meshing-curve curvature radius at ``theta = pi/2`` (E24)."""
    return 4.0 * np.asarray(beta, dtype=float) ** 3


def profile_curvature_radius(teeth, beta, theta):
    """Signed radius of curvature of the generated gear profile [module units].

    ``|w'|^3 / (x''y' - x'y'')``: positive where the profile is convex (``theta`` runs
    clockwise round the gear), ``0`` at a cusp. At ``theta = pi/2`` it vanishes exactly on the
    Eq 49 limit (E24); beyond it the tip segment runs backwards (see
    :func:`singularity_margin`), so the sign there no longer tells convexity.
    """
    _, w1, w2 = profile_complex(teeth, beta, theta, derivatives=True)
    return -_curvature_radius(w1, w2)


# --------------------------------------------------------------------------------------------
# bounds of beta (Eqs 48-49, 53-57)
# --------------------------------------------------------------------------------------------

def singularity_margin(teeth, beta):
    """``N/2 + beta - 4 beta^3`` (Eq 49); the design is free of the tip singularity if >= 0.

    Notes
    -----
    From first principles: ``dw/dtheta`` at the tip ``theta = pi/2`` is
    ``exp(i phi) (2 beta^2 - (4 beta^2 - 1)(N/2 + beta)/N) = exp(i phi) margin / N``, so the
    generated profile has a cusp exactly when the margin is zero and turns back on itself
    (swallowtail, Figure 23 right) when it is negative (E24). Equivalently the meshing curve,
    tangent to the tip circle ``r_a = N/2 + beta`` there, has a curvature radius ``4 beta^3``
    (Eq 48) that must not exceed ``r_a``.
    """
    b = np.asarray(beta, dtype=float)
    return pitch_radius(teeth) + b - 4.0 * b ** 3


def beta_upper_bound(teeth):
    """Largest ``beta`` without tip singularity: the real root of ``4 b^3 - b - N/2 = 0``.

    Notes
    -----
    Eq 49 with equality, solved by Cardano's formula (one real root since
    ``N^2/256 > 1/1728`` for ``N >= 1``). Figure 24 plots it.
    """
    q = pitch_radius(teeth) / 4.0                         # b^3 - b/4 - q = 0, q = N/8
    disc = np.sqrt(q * q / 4.0 - 1.0 / 1728.0)
    return np.cbrt(q / 2.0 + disc) + np.cbrt(q / 2.0 - disc)


def contact_ratio_condition(beta):
    """Left-hand side of Eq 56; ``<= 0`` is the contact-ratio condition ``CR >= 1``.

    ``2 beta^2 sin(2 pi - arccos(-1/(4 beta^2))) + pi - arccos(-1/(4 beta^2))/2``.

    Notes
    -----
    ``phi(theta_2*) >= 0`` (Eq 55) with ``theta_2* = pi - theta_1*`` (Eq 54) the local minimum
    of ``g(theta) = theta + 2 beta^2 sin(2 theta) = -N phi``: equivalently ``g(theta_1*) >= pi``,
    i.e. the monotone branch of ``g`` through the pitch-point contact ``theta = 0`` still
    exists when the other flank's contact ``theta = pi`` is at the pitch point (Figure 30).
    """
    b2 = np.asarray(beta, dtype=float) ** 2
    c = np.arccos(-1.0 / (4.0 * b2))
    return 2.0 * b2 * np.sin(2.0 * np.pi - c) + np.pi - 0.5 * c


def beta_lower_bound():
    """Smallest ``beta`` with contact ratio ``>= 1``: root of Eq 56 (Eq 57, ERRATA E25).

    Returns
    -------
    float
        ``1.0727696...``, independent of ``N``.

    Notes
    -----
    Eq 57 of [1] reads ``beta >= 1.07278``; the root is 1.0727696, which rounds to 1.07277
    (E25). Solved by bisection; Eq 56 is decreasing in ``beta`` on ``[1, 2]``.
    """
    return bisect(contact_ratio_condition, 1.0, 2.0)


def is_admissible(teeth, beta):
    """``beta_lower_bound() <= beta <= beta_upper_bound(N)`` (Eqs 49, 57)."""
    b = np.asarray(beta, dtype=float)
    return (b >= beta_lower_bound()) & ~_singular(teeth, b)


def _singular(teeth, beta):
    """Eq 49 violated beyond round-off (the bound itself, from Cardano, is admissible)."""
    b = np.asarray(beta, dtype=float)
    return singularity_margin(teeth, b) < -1e-12 * (pitch_radius(teeth) + b)


def pressure_angle(beta, theta):
    """Pressure angle at profile parameter ``theta`` (Eq 51) [rad], ``atan(1/(2 beta |cos theta|))``.

    Notes
    -----
    The common normal at the contact point is the rack normal ``(-2 beta cos(theta), 1)``; its
    angle to the pitch-line tangent is Eq 51. The magnitude is returned (both flanks);
    ``pi/2`` at the tip and root.
    """
    theta = np.asarray(theta, dtype=float)
    return np.arctan2(1.0, 2.0 * np.asarray(beta, dtype=float) * np.abs(np.cos(theta)))


def equivalent_pressure_angle(beta):
    """Pressure angle at the pitch point, ``atan(1/(2 beta))`` (Eq 50, Section 8.2) [rad]."""
    return np.arctan(1.0 / (2.0 * np.asarray(beta, dtype=float)))


# --------------------------------------------------------------------------------------------
# tip radius and drawing points
# --------------------------------------------------------------------------------------------

def _centreline_offset(teeth, beta, theta):
    """Polar angle of ``w(theta)`` from the tooth centreline (tip at ``theta = pi/2``) [rad]."""
    w = profile_complex(teeth, beta, theta)
    z = np.asarray(teeth, dtype=float)
    return np.angle(w * np.exp(1j * np.pi / (2.0 * z))) - np.pi / 2.0


def _angular_rate(teeth, beta, theta):
    """``d arg(w)/d theta``."""
    w, w1, _ = profile_complex(teeth, beta, theta, derivatives=True)
    return (w1 * np.conj(w)).imag / (w * np.conj(w)).real


def tip_parameter(teeth, beta):
    """Parameter ``theta_x`` where the left flank meets the tooth centreline [rad].

    ``pi/2`` for designs within Eq 49. Beyond it the two flanks cross on the centreline before
    the tip (the swallowtail of Figure 23); the loop beyond the crossing is cut away by the
    rack, and ``theta_x < pi/2`` is the crossing.
    """
    z, b = np.broadcast_arrays(np.asarray(teeth, dtype=float), np.asarray(beta, dtype=float))
    singular = _singular(z, b)
    # angular rate < 0 at the pitch point, > 0 at the tip when singular: bracket the turn
    quarter = np.full(z.shape, 0.5 * np.pi)
    turn = bisect(lambda t: _angular_rate(z, b, t), np.zeros(z.shape), quarter)
    cross = bisect(lambda t: _centreline_offset(z, b, t), np.zeros(z.shape), turn)
    return np.where(singular, cross, quarter)


def tip_radius(teeth, beta):
    """Outer (sealing) radius of the generated gear [module units].

    ``N/2 + beta`` within Eq 49 (the "outer radius" of Eq 49); beyond it the radius of the
    flank crossing on the centreline (:func:`tip_parameter`), which is smaller.
    """
    return np.abs(profile_complex(teeth, beta, tip_parameter(teeth, beta)))


def root_radius(teeth, beta):
    """Root radius ``N/2 - beta`` (``theta = 3 pi/2``) [module units]."""
    return pitch_radius(teeth) - np.asarray(beta, dtype=float)


def tooth_points(teeth, beta, n=401, trim=True):
    """Points of one tooth from root to root, tooth centreline on ``+y`` [module units].

    Parameters
    ----------
    teeth : int
    beta : float
    n : int, optional
        Number of points (``theta`` uniform on ``[-pi/2, 3 pi/2]``, both roots included).
    trim : bool, optional
        For designs beyond Eq 49, replace the swallowtail loop by its crossing point (the
        tooth as cut). No effect on admissible designs.

    Returns
    -------
    ndarray, shape (n, 2)
        Right-hand flank (``theta`` in ``(pi/2, 3 pi/2]``) at ``x > 0``.
    """
    z = float(teeth)
    theta = np.linspace(-0.5 * np.pi, 1.5 * np.pi, n)
    if trim:
        tx = float(tip_parameter(z, beta))
        theta = np.where(theta < np.pi - tx, np.minimum(theta, tx), np.maximum(theta, np.pi - tx))
    w = profile_complex(z, beta, theta) * np.exp(1j * np.pi / (2.0 * z))
    return np.stack([w.real, w.imag], axis=-1)


def gear_points(teeth, beta, n_per_tooth=200, trim=True):
    """Closed outline of the whole gear (clockwise from the root left of the top tooth).

    Returns
    -------
    ndarray, shape (N * n_per_tooth, 2)
        Each tooth's ``[-pi/2, 3 pi/2)`` (the last root is the next tooth's first); tooth
        ``k`` is tooth 0 turned by ``-2 pi k/N``, since ``w(theta + 2 pi) = w(theta)
        exp(-2 pi i/N)``.
    """
    z = int(teeth)
    pts = tooth_points(z, beta, n_per_tooth + 1, trim=trim)[:-1]
    w = pts[:, 0] + 1j * pts[:, 1]
    rot = np.exp(-2j * np.pi * np.arange(z) / z)
    allw = (rot[:, None] * w[None, :]).ravel()
    return np.stack([allw.real, allw.imag], axis=-1)


# --------------------------------------------------------------------------------------------
# contacts and kinematic flow (Eqs 307-308, ERRATA E21, E26)
# --------------------------------------------------------------------------------------------

def _contacts_from_phase(beta, phase):
    """Contact ``theta`` for rack phases ``phase = N * rotation`` (shape S + (n,)) -> S + (n, 4, K)."""
    b = np.asarray(beta, dtype=float)
    phase = np.asarray(phase, dtype=float)
    b2 = (b * b)[..., None, None, None]
    t1 = 0.5 * np.arccos(np.clip(-1.0 / (4.0 * b * b), -1.0, 1.0))   # Eq 54 (pi/2 if beta<=1/2)
    t1 = t1[..., None, None]
    # the four monotone branches of g over one period, along axis -2: S + (1, 4, 1)
    a = np.stack([-t1, t1, np.pi - t1, np.pi + t1], axis=-2)
    c = np.stack([t1, np.pi - t1, np.pi + t1, 2 * np.pi - t1], axis=-2)

    def g(t):
        return t + 2.0 * b2 * np.sin(2.0 * t)

    ga, gc = g(a), g(c)
    glo, ghi = np.minimum(ga, gc), np.maximum(ga, gc)
    kmin = int(np.floor((np.min(glo) - 2 * np.pi) / (2 * np.pi)))
    kmax = int(np.ceil(np.max(ghi) / (2 * np.pi)))
    target = np.mod(phase, 2 * np.pi)[..., None, None]
    y = target + 2 * np.pi * np.arange(kmin, kmax + 1)               # S + (n, 1, K)
    shape = np.broadcast_shapes(y.shape, a.shape)
    y = np.broadcast_to(y, shape)
    inside = (y >= glo) & (y <= ghi)
    sign = np.where(np.broadcast_to(gc > ga, shape), 1.0, -1.0)
    # roots only where the branch reaches the phase (the others are nan)
    sign, y = sign[inside], y[inside]
    b2i = np.broadcast_to(b2, shape)[inside]
    root = newton_bisect(lambda t: sign * (t + 2.0 * b2i * np.sin(2.0 * t) - y),
                         lambda t: sign * (1.0 + 4.0 * b2i * np.cos(2.0 * t)),
                         np.broadcast_to(a, shape)[inside], np.broadcast_to(c, shape)[inside])
    out = np.full(shape, np.nan)
    out[inside] = root
    return out


def contact_parameters(teeth, beta, angle):
    """All contact parameters ``theta`` at gear rotations ``angle`` [rad].

    Parameters
    ----------
    teeth, beta : array_like
        Broadcast together to the design shape ``S``.
    angle : array_like, shape (n,) or S + (n,)
        Gear rotation ``-phi`` (Eq 52 with the sign reversed, so that it grows with
        ``theta``) [rad].

    Returns
    -------
    ndarray, shape S + (n, 4, K)
        ``theta`` of every contact, one per monotone branch of ``g(theta) = theta +
        2 beta^2 sin 2 theta = -N phi`` in the period ``[-theta_1*, 2 pi - theta_1*]`` (Eq 54)
        and per rack tooth ``k``; ``nan`` where that branch has no contact. A rack point
        ``theta`` is in contact when ``g(theta) = N angle + 2 pi k``: the rack is periodic in
        ``theta`` with ``2 pi`` (one circular pitch, one angular pitch ``2 pi/N`` of the gear).
        Each root is found by bisection on its branch (machine precision).
    """
    z, b = np.broadcast_arrays(np.asarray(teeth, dtype=float), np.asarray(beta, dtype=float))
    return _contacts_from_phase(b, z[..., None] * np.asarray(angle, dtype=float))


def contact_distance_sq(beta, theta):
    """Squared distance ``|M(theta) - P|^2 = beta^4 sin^2 2 theta + beta^2 sin^2 theta``."""
    theta = np.asarray(theta, dtype=float)
    b = np.asarray(beta, dtype=float)
    return b ** 4 * np.sin(2 * theta) ** 2 + b * b * np.sin(theta) ** 2


def _nearest_u(beta, theta):
    d2 = contact_distance_sq(np.asarray(beta, dtype=float)[..., None, None, None], theta)
    return np.sqrt(np.nanmin(d2, axis=(-1, -2)))


def nearest_contact_distance(teeth, beta, angle):
    """``u``: distance from the pitch point to the nearest contact point (ERRATA E26).

    Returns
    -------
    ndarray, shape S + (n,)
        [module units], at the gear rotations ``angle`` of :func:`contact_parameters`.
    """
    z, b = np.broadcast_arrays(np.asarray(teeth, dtype=float), np.asarray(beta, dtype=float))
    return _nearest_u(b, contact_parameters(z, b, angle))


def flow_over_pitch(teeth, beta, n=720):
    """Kinematic flow of an identical cosine pair over one angular pitch (Eq 307).

    Parameters
    ----------
    teeth, beta : array_like
        Designs, broadcast to shape ``S``.
    n : int, optional
        Samples per pitch, ``angle_j = 2 pi j/(N n)``, ``j = 0..n-1``. With ``n`` a multiple
        of 4 the instants of the flow maxima (``u = 0``, a pitch-point contact) and minima
        (hand-over of the nearest contact between the flanks) lie on the grid.

    Returns
    -------
    angle : ndarray, shape S + (n,)
        Gear rotation from the instant the ``theta = 0`` contact is at the pitch point [rad].
    flow : ndarray, shape S + (n,)
        ``Q/(m^2 b omega) = r_a^2 - r_p^2 - u^2``.

    Notes
    -----
    Eq 307 is Bonacini's formula (Eq 98 is missing from [1], E21); ``u`` is the distance from
    the pitch point to the nearest contact point on the meshing curve (E26). For identical
    gears at centre distance ``2 r_p`` it holds for any conjugate profile: the chambers lose
    ``b omega (r_a^2 - rho_1^2/2 - rho_2^2/2)`` with ``rho_i`` the distances from the centres
    to the sealing contact, and ``rho_1^2 + rho_2^2 = 2 r_p^2 + 2 u^2`` (Apollonius, ``P`` is
    the midpoint of the centres), so ``u`` is the Euclidean distance, not an arc length.
    ``r_a`` is :func:`tip_radius` (``N/2 + beta`` within Eq 49).
    """
    z, b = np.broadcast_arrays(np.asarray(teeth, dtype=float), np.asarray(beta, dtype=float))
    phase = np.broadcast_to(2 * np.pi * np.arange(n) / n, z.shape + (n,))
    u = _nearest_u(b, _contacts_from_phase(b, phase))
    ra, rp = tip_radius(z, b), pitch_radius(z)
    return phase / z[..., None], (ra * ra - rp * rp)[..., None] - u * u


def flow_summary(teeth, beta, n=720):
    """Mean, peak-to-peak and non-uniformity of :func:`flow_over_pitch` from one flow curve.

    Returns
    -------
    mean, peak_to_peak, non_uniformity : ndarray, shape S
        ``Q_mean/(m^2 b omega)``, ``delta/(m^2 b omega)`` (Figure 207) and ``OF = delta/Q_mean``
        [-] (Eq 308). The samples are equally spaced over one period, so their mean is the
        periodic trapezoidal rule; with ``n`` a multiple of 4 the kinks of ``u`` are nodes and
        the error is ``O(n^-2)`` (below 1e-6 relative at ``n = 720``).
    """
    q = flow_over_pitch(teeth, beta, n)[1]
    mean, ptp = q.mean(axis=-1), q.max(axis=-1) - q.min(axis=-1)
    return mean, ptp, ptp / mean


def mean_flow(teeth, beta, n=720):
    """Mean of :func:`flow_over_pitch` over the pitch, ``Q_mean/(m^2 b omega)`` (see
    :func:`flow_summary`)."""
    return flow_summary(teeth, beta, n)[0]


def flow_peak_to_peak(teeth, beta, n=720):
    """Peak-to-peak flow ``delta/(m^2 b omega)`` on the angle grid (Figure 207)."""
    return flow_summary(teeth, beta, n)[1]


def non_uniformity(teeth, beta, n=720):
    """Flow non-uniformity ``OF = delta/Q_mean`` [-] (Eq 308) on the angle grid."""
    return flow_summary(teeth, beta, n)[2]


def handover_parameter(beta):
    """``theta*`` with ``g(theta*) = pi/2``: contact at the flank hand-over [rad].

    Half way between the two pitch-point passages (``g = 0`` and ``g = pi``) the nearest
    contacts of the two flanks, ``theta*`` and ``pi - theta*`` mirrored, are equally far from
    ``P`` (``g`` is odd and ``|M(theta) - P|`` even about ``0`` and ``pi``). Valid for
    ``beta >= beta_lower_bound()`` (the central branch of ``g`` covers ``[-pi, pi]``).
    """
    b2 = np.asarray(beta, dtype=float) ** 2
    t1 = 0.5 * np.arccos(-1.0 / (4.0 * b2))
    return bisect(lambda t: t + 2 * b2 * np.sin(2 * t) - 0.5 * np.pi, np.zeros_like(t1), t1)


def flow_statistics_quadrature(teeth, beta, order=48):
    """Mean flow, peak-to-peak and non-uniformity without a time grid.

    Returns
    -------
    mean, delta, of : ndarray
        ``Q_mean``, ``delta`` (per ``m^2 b omega``) and ``delta/Q_mean``.

    Notes
    -----
    Within the admissible range the nearest contact is on the central branch of ``g`` through
    a pitch-point contact, so over half a pitch (phase ``g`` from ``-pi/2`` to ``pi/2``)
    ``u = |M(theta) - P|`` with ``theta`` from ``-theta*`` to ``theta*``
    (:func:`handover_parameter`). Hence ``delta = u(theta*)^2`` and, changing the variable
    from time to ``theta`` (``dg = g'(theta) d theta``),
    ``mean(u^2) = (1/pi) int_{-theta*}^{theta*} |M - P|^2 (1 + 4 beta^2 cos 2 theta) d theta``,
    integrated by Gauss-Legendre (smooth integrand, machine precision). An independent check
    of :func:`non_uniformity`.
    """
    z, b = np.broadcast_arrays(np.asarray(teeth, dtype=float), np.asarray(beta, dtype=float))
    ts = handover_parameter(b)
    x, wts = np.polynomial.legendre.leggauss(order)
    th = ts[..., None] * x
    f = contact_distance_sq(b[..., None], th) * (1 + 4 * b[..., None] ** 2 * np.cos(2 * th))
    mean_u2 = ts * (f * wts).sum(axis=-1) / np.pi
    ra, rp = tip_radius(z, b), pitch_radius(z)
    delta = contact_distance_sq(b, ts)
    mean = ra * ra - rp * rp - mean_u2
    return mean, delta, delta / mean
