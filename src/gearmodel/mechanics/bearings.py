"""Short journal bearings by Booker's mobility method (Section 5.8.1, Eqs 240-242; ERRATA E35).

SI units and radians. Angular speeds are signed about +z (counter-clockwise positive): gear 1
(clockwise) has a negative journal speed. All functions broadcast over their arguments (one
element per bearing and time step); there are no Python loops over elements except the fixed
number of bisection steps of :func:`ocvirk_equilibrium`.

Frames
------
``x-y`` is the pump frame. The load frame ``xi-eta`` has ``xi`` along the load the journal
applies to the film (the load the gear puts on the bearing, ERRATA E36) and ``eta`` at +90 deg
(counter-clockwise) from it. The eccentricity ``e = (ex, ey)`` is the position of the journal
centre relative to the bearing centre [m]; ``(xi, eta)`` are the components of the
eccentricity ratio ``e / C`` in the load frame (E35).

References
----------
[1] The dissertation shipped as the project reference, Section 5.8.1.
[2] J. F. Booker, "Dynamically loaded journal bearings: mobility method of solution",
    J. Basic Eng. 87 (1965) 537-546.
[3] F. W. Ocvirk, "Short-bearing approximation for full journal bearings", NACA TN 2808 (1952).
"""

from __future__ import annotations

import numpy as np

from gearmodel.numerics import bisect

__all__ = [
    "journal_velocity",
    "mean_film_speed",
    "ocvirk_equilibrium",
    "ocvirk_load",
    "short_bearing_mobility",
]


def short_bearing_mobility(eps_xi, eps_eta, l_over_d):
    """Booker's closed-form mobility vector of a short (pi-film) journal bearing (Eq 241).

    Parameters
    ----------
    eps_xi, eps_eta : array_like
        Components ``xi``, ``eta`` [-] of the eccentricity ratio in the load frame
        (``xi`` along the load, ERRATA E35); ``xi**2 + eta**2 < 1``.
    l_over_d : array_like
        Bearing length over diameter ``L/D`` [-].

    Returns
    -------
    m_xi, m_eta : ndarray
        Mobility components [-]:
        ``M_xi = (1 - xi)**2.5 / (pi (L/D)**2)``,
        ``M_eta = -4 eta (1 - xi)**1.5 / (pi**2 (L/D)**2)``.

    Notes
    -----
    Eq 241 of [1] (Booker [2]). ``(1 - xi)`` is floored at 0 so that a numerical overshoot of
    ``xi`` past 1 gives zero mobility instead of NaN.

    Accuracy: the formula is exact in the limit ``eps -> 0`` (squeeze mobility
    ``1/(pi (L/D)^2)`` of the pi-film, and the small-eccentricity attitude ``pi/2``) and
    reproduces the ``(1 - eps)**-2.5`` growth of the squeeze load near contact. Its steady
    equilibrium (``eta^2 = pi xi (1 - xi)/4`` with ``W' M_xi = eta omega-bar``) against
    Ocvirk's short-bearing solution [3] (:func:`ocvirk_equilibrium`), measured for
    ``eps`` = 0.05-0.95: the eccentricity ratio is low by at most 0.0027 (0.47 % relative,
    largest near ``eps = 0.6``) and the attitude angle high by at most 0.62 deg (near
    ``eps = 0.8``); the error vanishes at both ends. This is well inside the ~3 % usually quoted for
    Booker's short-bearing formula. The pure-squeeze mobility (``eta = 0``, no rotation) against the exact
    pi-film squeeze integral is high by 0.2 % at ``eps = 0.05``, 2.6 % at 0.5, 5.2 % at 0.9
    and 6.0 % at 0.99, which bounds the error of transient squeeze velocities.
    """
    one_m_xi = np.maximum(1.0 - np.asarray(eps_xi, dtype=float), 0.0)
    lam2 = np.asarray(l_over_d, dtype=float) ** 2
    m_xi = one_m_xi ** 2.5 / (np.pi * lam2)
    m_eta = -4.0 * np.asarray(eps_eta, dtype=float) * one_m_xi ** 1.5 / (np.pi ** 2 * lam2)
    return m_xi, m_eta


def mean_film_speed(omega_journal, omega_bearing=0.0):
    """``omega-bar = (omega_journal + omega_bearing) / 2`` [rad/s] (Eq 240, ERRATA E35)."""
    return 0.5 * (np.asarray(omega_journal, dtype=float) + np.asarray(omega_bearing, dtype=float))


def journal_velocity(ex, ey, load_x, load_y, omega_journal, omega_bearing, mu, radius, length,
                     clearance):
    """Velocity of the journal centre of a short bearing under a given load (Eqs 240-242).

    Parameters
    ----------
    ex, ey : array_like
        Journal-centre position relative to the bearing centre [m]; ``hypot(ex, ey) < C``.
    load_x, load_y : array_like
        Load the journal applies to the film (the load the gear puts on this bearing) [N].
    omega_journal, omega_bearing : array_like
        Signed angular speeds of journal and bearing about +z [rad/s] (bushing fixed: 0).
    mu : array_like
        Film viscosity [Pa s].
    radius, length, clearance : array_like
        Journal radius ``R``, bearing length ``L`` and radial clearance ``C`` [m].

    Returns
    -------
    vx, vy : ndarray
        ``d ex/dt``, ``d ey/dt`` [m/s].

    Notes
    -----
    With ``(xi, eta)`` the eccentricity ratio in the load frame (``phi = atan2(F_y, F_x)``),
    Eq 240 of [1]:
    ``xi' = F (C/R)^2 / (mu L D) M_xi - eta omega-bar``,
    ``eta' = F (C/R)^2 / (mu L D) M_eta + xi omega-bar``,
    with the mobility of Eq 241 (:func:`short_bearing_mobility`) and
    ``omega-bar = (omega_journal + omega_bearing)/2`` (E35). The velocity is rotated back by
    Eq 242, which as printed has the positions ``xi, eta`` on the right; the correct form
    (E35) is ``x' = xi' cos(phi) - eta' sin(phi)``, ``y' = xi' sin(phi) + eta' cos(phi)``,
    and the result is multiplied by ``C`` to give metres per second. The whirl term
    ``omega-bar e_z x e`` is frame-independent and is added in ``x-y`` directly, so a zero load
    (undefined load direction) gives the pure whirl velocity without NaN.

    Near ``eps = 1``: for a journal moving toward the load (``xi -> 1``) both mobility
    components vanish like ``(1 - xi)**1.5`` or faster, so the film supports any load with a
    vanishing squeeze velocity and the exact flow keeps ``eps < 1``: on the circle
    ``eps = 1`` the radial rate is ``W'(1-xi)^2.5 (pi xi - 4 (1 + xi)) / (pi^2 (L/D)^2) < 0``
    (``W' = F (C/R)^2/(mu L D)``), i.e. the unit disc is invariant. A time integrator with
    too large a step can still overshoot; ``(1 - xi)`` is floored at 0 (zero mobility) so
    the velocity stays finite, and the caller should keep steps small where ``eps`` is near 1
    (a stiff method with the default tolerances does).
    """
    C = np.asarray(clearance, dtype=float)
    R = np.asarray(radius, dtype=float)
    L = np.asarray(length, dtype=float)
    fx = np.asarray(load_x, dtype=float)
    fy = np.asarray(load_y, dtype=float)
    exr = np.asarray(ex, dtype=float) / C
    eyr = np.asarray(ey, dtype=float) / C
    f = np.hypot(fx, fy)
    loaded = f > 0.0
    f_safe = np.where(loaded, f, 1.0)
    cphi = np.where(loaded, fx / f_safe, 1.0)
    sphi = np.where(loaded, fy / f_safe, 0.0)
    xi = exr * cphi + eyr * sphi
    eta = -exr * sphi + eyr * cphi
    m_xi, m_eta = short_bearing_mobility(xi, eta, L / (2.0 * R))
    w = f * (C / R) ** 2 / (mu * L * 2.0 * R)                     # F (C/R)^2 / (mu L D) [1/s]
    sq_xi = w * m_xi
    sq_eta = w * m_eta
    wbar = mean_film_speed(omega_journal, omega_bearing)
    vx = C * (sq_xi * cphi - sq_eta * sphi - wbar * eyr)
    vy = C * (sq_xi * sphi + sq_eta * cphi + wbar * exr)
    return vx, vy


def ocvirk_load(eccentricity_ratio, mu, omega, radius, length, clearance):
    """Steady load of Ocvirk's short bearing (pi-film) at an eccentricity ratio [N].

    ``W = mu U L^3 / (4 C^2) * eps / (1 - eps^2)^2 * sqrt(pi^2 (1 - eps^2) + 16 eps^2)``,
    ``U = |omega| R`` with ``omega`` the journal speed relative to the bearing [rad/s].

    Notes
    -----
    Ocvirk [3]; Hamrock, Fundamentals of Fluid Film Lubrication, Eq 12.44 (short-bearing
    load components ``W_r = mu U L^3 eps^2/(C^2 (1-eps^2)^2)``,
    ``W_t = pi mu U L^3 eps/(4 C^2 (1-eps^2)^1.5)``).
    """
    e = np.asarray(eccentricity_ratio, dtype=float)
    u = np.abs(np.asarray(omega, dtype=float)) * np.asarray(radius, dtype=float)
    one_m = 1.0 - e * e
    return (mu * u * np.asarray(length, dtype=float) ** 3 / (4.0 * np.asarray(clearance) ** 2)
            * e / one_m ** 2 * np.sqrt(np.pi ** 2 * one_m + 16.0 * e * e))


def ocvirk_equilibrium(load, mu, omega, radius, length, clearance):
    """Steady eccentricity ratio and attitude angle of Ocvirk's short bearing (pi-film).

    Parameters
    ----------
    load : array_like
        Steady load magnitude [N] (>= 0).
    mu : array_like
        Viscosity [Pa s].
    omega : array_like
        Journal speed relative to the bearing [rad/s] (sign ignored; nonzero).
    radius, length, clearance : array_like
        ``R``, ``L``, ``C`` [m].

    Returns
    -------
    eccentricity_ratio : ndarray
        ``eps`` in [0, 1) solving :func:`ocvirk_load` ``(eps) = load``.
    attitude_angle : ndarray
        ``phi`` [rad] from the load line to the line of centres, in the direction of rotation:
        ``tan(phi) = pi sqrt(1 - eps^2) / (4 eps)`` (``pi/2`` at zero load).

    Notes
    -----
    The load number is strictly increasing in ``eps`` on [0, 1) (from 0 to infinity), so a
    vectorized bisection (:func:`gearmodel.numerics.bisect`) on the bracket [0, 1) converges
    unconditionally, to round-off. This is the independent reference for Booker's
    approximation (:func:`journal_velocity`), not part of the simulator's ODE.
    """
    w = np.asarray(load, dtype=float)
    args = np.broadcast_arrays(w, np.asarray(mu, dtype=float), np.asarray(omega, dtype=float),
                               np.asarray(radius, dtype=float), np.asarray(length, dtype=float),
                               np.asarray(clearance, dtype=float))
    w, mu_, om, r, ln, c = (np.array(a, dtype=float) for a in args)
    # the load number runs from 0 at eps = 0 to infinity at eps = 1: stop just short of 1
    eps = bisect(lambda e: ocvirk_load(e, mu_, om, r, ln, c) - w, np.zeros_like(w),
                 np.full_like(w, 1.0 - 1e-15))
    eps = np.where(w > 0.0, eps, 0.0)
    phi = np.arctan2(np.pi * np.sqrt(1.0 - eps * eps), 4.0 * eps)
    return eps, phi
