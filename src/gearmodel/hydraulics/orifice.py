"""Fluid-dynamic connections of the lumped-parameter model (Sections 5.2-5.6 of [1]).

Flow laws between displacement chambers (DCs) and the geometry that feeds them:

* :func:`discharge_coefficient`, :func:`orifice_flow` -- modified (turbulent/laminar) orifice,
  Eqs 177-179;
* :func:`sound_speed`, :func:`choked_orifice_flow` -- sonic choking of cavitating orifices,
  Eqs 187-190;
* :func:`gap_flow` -- laminar Couette-Poiseuille leakage, Eq 180 (corrected, see its Notes);
* :func:`hydraulic_diameter`, :func:`section_phase`, :func:`helical_opening_area`,
  :func:`helical_opening_perimeter` -- hydraulic diameter of helical openings, Eqs 194-198;
* :func:`tip_helix_angle`, :func:`tip_leakage_area`, :func:`tip_leakage_area_profile` -- radial
  (tip) leakage area, Eqs 192-193;
* :func:`radial_tip_gap` -- tip/casing gap of an eccentric gear (Figure 109).

Conventions, common to every function:

* SI units: Pa, m, m^2, m^3/s, kg/m^3, Pa s, m^2/s.
* Everything is numpy-vectorised and broadcasts; there are no Python loops over connections.
* A flow ``Q`` is positive from ``p_up`` to ``p_down``, i.e. it leaves the "up" chamber. In the
  pressure build-up equation (Eq 176), where ``Q_i`` is positive *into* a DC, a connection adds
  ``-Q`` to its "up" chamber and ``+Q`` to its "down" chamber.
* Zero areas, diameters, gaps, widths, perimeters and pressure differences are normal (closed
  connections) and give finite results without any floating-point warning; negative areas,
  diameters, gaps, bulk moduli and sound speeds (round-off) are treated as zero. Densities,
  viscosities, gap lengths, radii and face widths must be strictly positive; they are not
  guarded, so that the functions stay cheap inside an ODE right-hand side.
"""

from __future__ import annotations

import numpy as np

__all__ = ["CHOKE_SHARPNESS", "choked_orifice_flow", "discharge_coefficient",
    "orifice_conductance_laminar", "orifice_flow", "smooth_min", "sound_speed"]

#: Default exponent of the smooth minimum used by :func:`choked_orifice_flow`.
CHOKE_SHARPNESS = 16.0


def nonneg(x):
    return np.maximum(np.asarray(x, dtype=float), 0.0)


def _jet_speed(dp, rho):
    """Bernoulli speed ``sqrt(2 |dp| / rho)`` (Eq 187), written not to overflow for huge dp."""
    return np.sqrt(np.abs(dp)) * np.sqrt(2.0 / rho)


def discharge_coefficient(dp, rho, hydraulic_diameter, kinematic_viscosity, cq_max=0.7,
                          lambda_crit=1000.0):
    """Reynolds-dependent discharge coefficient ``c_q`` of the modified orifice (Eqs 178-179).

    Parameters
    ----------
    dp : array_like
        Pressure difference across the orifice [Pa]; only ``|dp|`` is used.
    rho : array_like
        Density at the mean pressure of the two chambers [kg/m^3], > 0.
    hydraulic_diameter : array_like
        Hydraulic diameter ``D_h`` of the opening [m], >= 0 (0: closed connection).
    kinematic_viscosity : array_like
        ``nu = mu / rho`` [m^2/s], > 0.
    cq_max : array_like, optional
        Turbulent (maximum) discharge coefficient, 0.7 in [1].
    lambda_crit : array_like, optional
        Critical flow number, 1000 for orifice plates [1].

    Returns
    -------
    ndarray
        ``c_q`` in ``[0, cq_max)`` [-], even in ``dp``.

    Notes
    -----
    ``c_q = cq_max tanh(2 lambda / lambda_crit)`` (Eq 178) with the flow number
    ``lambda = (D_h / nu) sqrt(2 |dp| / rho)`` (Eq 179). ``c_q`` itself behaves like
    ``sqrt(|dp|)`` at ``dp = 0``; use :func:`orifice_flow` for the flow, which is linear there.
    """
    u = _jet_speed(dp, rho)
    lam = nonneg(hydraulic_diameter) * u / kinematic_viscosity
    return cq_max * np.tanh(2.0 * lam / lambda_crit)


def orifice_flow(p_up, p_down, area, rho, hydraulic_diameter, kinematic_viscosity, cq_max=0.7,
                 lambda_crit=1000.0):
    """Volume flow through a modified (turbulent/laminar) orifice (Eqs 177-179).

    Parameters
    ----------
    p_up, p_down : array_like
        Pressures of the two connected chambers [Pa]. The flow is positive from ``p_up`` to
        ``p_down`` (when ``p_up > p_down``) and negative otherwise.
    area : array_like
        Opening area ``A`` [m^2], >= 0 (0: closed).
    rho : array_like
        Density at the mean pressure ``(p_up + p_down)/2`` [kg/m^3], > 0; supplied by the caller
        from the fluid-property model (Section 5.3).
    hydraulic_diameter : array_like
        ``D_h`` of the opening [m] (Eq 194), >= 0.
    kinematic_viscosity : array_like
        ``nu`` at the mean pressure [m^2/s], > 0.
    cq_max, lambda_crit : array_like, optional
        See :func:`discharge_coefficient`.

    Returns
    -------
    ndarray
        ``Q`` [m^3/s].

    Notes
    -----
    ``Q = sign(dp) c_q A sqrt(2 |dp| / rho)`` with ``dp = p_up - p_down`` (Eq 177 with the sign
    of the pressure difference) and ``c_q`` of Eqs 178-179. With ``u = sqrt(2|dp|/rho)`` and
    ``k = 2 D_h / (nu lambda_crit)``, ``Q = sign(dp) cq_max A u tanh(k u)``:

    * laminar limit (``k u << 1``): ``tanh(x) = x - x^3/3 + ...`` gives
      ``Q = G dp (1 - (2/3) k^2 |dp| / rho + ...)`` with the conductance
      ``G = 2 k cq_max A / rho = 4 cq_max A D_h / (nu lambda_crit rho)``
      (:func:`orifice_conductance_laminar`), so ``Q`` is linear in ``dp`` at ``dp = 0``: it is
      continuously differentiable with a Lipschitz derivative (the ``dp |dp|`` term is inherent
      to Eqs 178-179), with no infinite slope, unlike the bare Eq 177.
    * turbulent limit (``k u >> 1``): ``Q -> sign(dp) cq_max A sqrt(2 |dp| / rho)``.

    ``A = 0`` or ``D_h = 0`` give ``Q = 0`` for every ``dp``. The product ``u tanh(k u)`` is
    evaluated directly (no ``tanh(x)/x``), which is accurate for every ``u >= 0``.
    """
    dp = np.asarray(p_up, dtype=float) - np.asarray(p_down, dtype=float)
    u = _jet_speed(dp, rho)
    cq = discharge_coefficient(dp, rho, hydraulic_diameter, kinematic_viscosity, cq_max,
                               lambda_crit)
    # same operation order as choked_orifice_flow: it returns this value bitwise when unchoked
    return np.sign(dp) * nonneg(area) * (cq * u)


def orifice_conductance_laminar(area, rho, hydraulic_diameter, kinematic_viscosity, cq_max=0.7,
                                lambda_crit=1000.0):
    """Slope ``dQ/d(dp)`` of :func:`orifice_flow` at ``dp = 0`` [m^3/(s Pa)].

    Notes
    -----
    ``G = 4 cq_max A D_h / (nu lambda_crit rho)``, from ``tanh(x) ~ x`` in Eq 178 (see the Notes
    of :func:`orifice_flow`). Useful for the Jacobian of the simulator and for tests.
    """
    return (4.0 * cq_max * nonneg(area) * nonneg(hydraulic_diameter)
            / (kinematic_viscosity * lambda_crit * rho))


def sound_speed(bulk_modulus, rho):
    """Speed of sound ``C = sqrt(K / rho)`` [m/s] (Eq 189).

    Parameters
    ----------
    bulk_modulus : array_like
        Bulk modulus ``K(p)`` of the static fluid-property model [Pa]; negative values are
        treated as 0.
    rho : array_like
        Density ``rho(p)`` [kg/m^3], > 0.
    """
    return np.sqrt(nonneg(bulk_modulus) / rho)


def smooth_min(a, b, c, sharpness=CHOKE_SHARPNESS):
    """Smooth minimum of three non-negative arrays (generalised mean of order ``-n``).

    ``m_n = (a^-n + b^-n + c^-n)^(-1/n)``, with ``n = sharpness``; ``n = inf`` is the hard
    ``min``. Negative inputs are treated as 0.

    Notes
    -----
    For ``a, b, c > 0`` ``m_n`` is infinitely differentiable and homogeneous of degree 1;
    ``3^(-1/n) min <= m_n <= min``, and if the smallest argument is below ``r`` times the
    other two, ``m_n >= min (1 - 2 r^n / n)`` (Bernoulli's inequality). Any zero argument gives
    0. It is evaluated as ``m (sum (m / x_i)^n)^(-1/n)`` with the hard minimum ``m``, so that
    the powers stay in ``[0, 1]`` (no overflow, only silent underflow); the result is exactly
    symmetric in ``b`` and ``c``.
    """
    a, b, c = nonneg(a), nonneg(b), nonneg(c)
    m = np.minimum(np.minimum(a, b), c)
    if np.isinf(sharpness):
        return m
    ra, rb, rc = (np.divide(m, x, out=np.ones(m.shape), where=x > 0) ** sharpness
                  for x in (a, b, c))
    # ``rb + rc`` is commutative in floating point: exactly symmetric in b and c, so that the
    # choked flow is exactly antisymmetric when the two chambers are swapped
    return m * (ra + (rb + rc)) ** (-1.0 / sharpness)


def choked_orifice_flow(p_up, p_down, area, rho, hydraulic_diameter, kinematic_viscosity,
                        sound_speed_up, sound_speed_down, cq_max=0.7, lambda_crit=1000.0,
                        sharpness=CHOKE_SHARPNESS):
    """Orifice flow limited by the speed of sound of both chambers (Eqs 187-190).

    Parameters
    ----------
    p_up, p_down, area, rho, hydraulic_diameter, kinematic_viscosity, cq_max, lambda_crit
        As in :func:`orifice_flow` (SI units, ``rho`` at the mean pressure).
    sound_speed_up, sound_speed_down : array_like
        Speeds of sound ``C = sqrt(K/rho)`` (Eq 189, :func:`sound_speed`) in the two chambers,
        each at its own pressure [m/s].
    sharpness : float, optional
        Exponent ``n`` of the smooth minimum (:func:`smooth_min`), a scalar; ``np.inf`` gives
        the hard ``min`` of Eq 190 exactly. Default 16.

    Returns
    -------
    ndarray
        ``Q`` [m^3/s], positive from ``p_up`` to ``p_down``.

    Notes
    -----
    Eq 190 limits the mass flow, ``m = min(m_orif, rho_bar A C_in, rho_bar A C_out)`` with
    ``m_orif = rho_bar Q_orif`` (Eq 177, density at the mean pressure). Expressed as a volume
    flow at the same density ``rho_bar`` (the ``rho`` argument, as in :func:`orifice_flow`):

    ``Q = sign(dp) A min(v, C_up, C_down)``, ``v = |Q_orif| / A = c_q sqrt(2 |dp| / rho)``,

    i.e. the effective jet speed ``v`` is capped at the smaller of the two speeds of sound
    (Figure 99; the minimum is symmetric, so which chamber is "in" does not matter and
    ``Q(p1, p2) = -Q(p2, p1)`` holds). A caller wanting the volume flow at another density
    ``rho_x`` multiplies by ``rho / rho_x``.

    The hard minimum is only Lipschitz: its derivative jumps where the jet becomes sonic and
    where ``C_up = C_down``, which costs an implicit (BDF/LSODA) solver step rejections and
    Jacobian re-evaluations every time a connection chokes or un-chokes. The default therefore
    uses the smooth minimum ``(v^-n + C_up^-n + C_down^-n)^(-1/n)`` with ``n = 16``, which is
    C-infinity for positive arguments and deviates from the hard minimum by at most a factor
    ``3^(-1/16) = 0.934`` at a triple crossing, ``2^(-1/16) = 0.958`` at a double crossing, and by
    less than ``2 r^16 / 16`` (relative) when the jet speed is below ``r`` times both sound
    speeds (0.35 % at r = 0.8, 2e-6 at r = 0.5): the laminar limit at ``dp = 0`` is unchanged.
    Note that Eq 190 compares mass flows, so the jet speed that is capped is the effective
    ``c_q sqrt(2|dp|/rho)``, not the bare Bernoulli speed of Eq 187.
    A chamber with zero speed of sound (saturation pressure, Figure 100) blocks the connection,
    as stated in [1].
    """
    dp = np.asarray(p_up, dtype=float) - np.asarray(p_down, dtype=float)
    u = _jet_speed(dp, rho)
    v = discharge_coefficient(dp, rho, hydraulic_diameter, kinematic_viscosity, cq_max,
                              lambda_crit) * u
    return np.sign(dp) * nonneg(area) * smooth_min(v, sound_speed_up, sound_speed_down,
                                                    sharpness)
