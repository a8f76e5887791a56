"""Static fluid model of Section 5.3: liquid, released gas (Henry) and vapour in equilibrium, mass
consistent so that K = rho dp/drho (Figures 94-96, Table 11). See :mod:`gearmodel.fluid`."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from gearmodel.fluid.parameters import MAX_EXP, MAX_PRESSURE, MIN_PRESSURE, Fluid

__all__ = ["FluidProperties", "bulk_modulus", "density", "dynamic_viscosity", "effective_pressure", "gas_volume_fraction", "kinematic_viscosity", "liquid_bulk_modulus", "liquid_density", "properties", "released_gas_share", "speed_of_sound", "total_gas_mass_fraction"]


class FluidProperties(NamedTuple):
    """Static-model properties at an array of pressures (see :func:`properties`)."""

    effective_pressure: np.ndarray  #: pressure the properties were evaluated at [Pa]
    density: np.ndarray  #: mixture density [kg/m^3]
    bulk_modulus: np.ndarray  #: equilibrium mixture bulk modulus rho dp/drho [Pa]
    speed_of_sound: np.ndarray  #: sqrt(K / rho) [m/s] (Eq 189)
    dynamic_viscosity: np.ndarray  #: [Pa s]
    kinematic_viscosity: np.ndarray  #: [m^2/s]
    gas_volume_fraction: np.ndarray  #: free gas + vapour [-]
    free_gas_volume_fraction: np.ndarray  #: free (released) gas [-]
    vapour_volume_fraction: np.ndarray  #: vapour [-]


# ----------------------------------------------------------------------------- helpers

def as_output(x):
    """0-d arrays to numpy scalars, arrays unchanged."""
    x = np.asarray(x)
    return x[()] if x.ndim == 0 else x


def effective_pressure(p):
    """Pressure at which the properties are evaluated [Pa].

    Parameters
    ----------
    p : array_like
        Absolute pressure [Pa], any finite value.

    Returns
    -------
    ndarray
        ``p`` for ``2 MIN_PRESSURE <= p <= MAX_PRESSURE``; ``MIN_PRESSURE + p^2/(4 MIN_PRESSURE)``
        for ``0 < p < 2 MIN_PRESSURE``; ``MIN_PRESSURE`` for ``p <= 0``; ``MAX_PRESSURE`` above
        it. C1 at 0 and ``2 MIN_PRESSURE``, continuous at ``MAX_PRESSURE``.
    """
    p = np.asarray(p, dtype=float)
    q = np.clip(p, 0.0, 2.0 * MIN_PRESSURE)
    low = MIN_PRESSURE + q * q / (4.0 * MIN_PRESSURE)
    return np.where(p >= 2.0 * MIN_PRESSURE, np.minimum(p, MAX_PRESSURE), low)


def _smooth_ramp(y, h):
    """C2 rounding of ``max(y, 0)`` over ``[-h, h]``; returns the value and its derivative."""
    t = np.clip((y + h) / (2.0 * h), 0.0, 1.0)
    t2 = t * t
    value = np.where(y >= h, y, 2.0 * h * (t2 * t - 0.5 * t2 * t2))
    return value, t2 * (3.0 - 2.0 * t)


def _smooth_unit_step(x, h):
    """Ramp from 0 at ``x <= 0`` to 1 at ``x >= 1``, linear in between with C2 corners.

    Corners rounded over ``[0, 2h]`` and ``[1 - 2h, 1]``; middle slope ``1/(1 - 2h)``.
    Returns the value and its derivative with respect to ``x``.
    """
    a, da = _smooth_ramp(x - h, h)
    b, db = _smooth_ramp(x - 1.0 + h, h)
    s = 1.0 - 2.0 * h
    top = x >= 1.0                               # exactly 1 (a - b may round to s - ulp)
    return np.where(top, 1.0, (a - b) / s), np.where(top, 0.0, (da - db) / s)


def total_gas_mass_fraction(fluid: Fluid) -> float:
    """Mass fraction ``y_G`` of non-condensable gas (dissolved + free) in the fluid [-].

    Parameters
    ----------
    fluid : Fluid

    Returns
    -------
    float
        ``q / (1 + q)`` with ``q = X0/(1 - X0) * rho_g(p0)/rho0`` and ``rho_g(p0) = p0/(R T)``:
        the gas that would fill the volume fraction ``X0`` if free at ``p0`` and ``T``. This
        is ``f_g0`` of Eqs 181-183 of [1] (a mass fraction, see the module errata). About
        1.37e-4 for the Table 11 oil.
    """
    x0 = fluid.dissolved_gas_fraction
    rho_g0 = fluid.reference_pressure / (fluid.gas_constant * fluid.temperature)
    q = x0 / (1.0 - x0) * rho_g0 / fluid.liquid_density
    return q / (1.0 + q)


def liquid_state(fluid, p):
    """Liquid bulk modulus (Eq 269) and density at effective pressures ``p``."""
    k1 = fluid.bulk_modulus_slope
    dp = p - fluid.reference_pressure
    k = fluid.bulk_modulus + k1 * dp
    if k1 == 0.0:
        e = dp / fluid.bulk_modulus
    else:
        e = np.log1p(k1 * dp / fluid.bulk_modulus) / k1
    return k, fluid.liquid_density * np.exp(np.minimum(e, MAX_EXP))


def gas_density(fluid, p):
    rho_g0 = fluid.reference_pressure / (fluid.gas_constant * fluid.temperature)
    return rho_g0 * (p / fluid.reference_pressure) ** (1.0 / fluid.polytropic_index)


def vapour_density(fluid, p):
    p_ref = fluid.vapour_pressure if fluid.vapour_pressure > 0.0 else fluid.reference_pressure
    return fluid.vapour_density * (p / p_ref) ** (1.0 / fluid.polytropic_index)


def _release(fluid, p):
    """Released gas share ``r`` and ``dr/dp`` (Eq 183 with rounded corners)."""
    span = fluid.gas_saturation_pressure - fluid.vapour_pressure
    s, ds = _smooth_unit_step((fluid.gas_saturation_pressure - p) / span, fluid.smoothing)
    return s, -ds / span


def _vapour_share(fluid, p):
    """Vapour share ``beta`` of the oil-phase volume and ``dbeta/dp`` (regularisation)."""
    if fluid.vapour_pressure <= 0.0:
        z = np.zeros_like(p)
        return z, z
    band = fluid.band
    s, ds = _smooth_unit_step((fluid.vapour_pressure - p) / band, fluid.smoothing)
    return s, -ds / band


def _static_state(fluid, p):
    """All static-model quantities at the raw pressures ``p``."""
    pe = effective_pressure(p)
    lam = fluid.polytropic_index
    k_l, rho_l = liquid_state(fluid, pe)
    rho_g = gas_density(fluid, pe)
    rho_v = vapour_density(fluid, pe)
    y_g = total_gas_mass_fraction(fluid)
    if y_g > 0.0:
        r, dr = _release(fluid, pe)
    else:
        r = dr = np.zeros_like(pe)
    beta, dbeta = _vapour_share(fluid, pe)
    m_lv = 1.0 - y_g * r                         # oil-phase (liquid + vapour) mass
    rho_lv = (1.0 - beta) * rho_l + beta * rho_v
    v_lv = m_lv / rho_lv                         # volumes per unit mass
    v_g = y_g * r / rho_g
    v = v_lv + v_g
    rho = 1.0 / v
    a_g = v_g / v
    a_lv = v_lv / v
    a_v = beta * a_lv
    # d rho_lv / dp along the equilibrium path (dbeta <= 0)
    drho_lv = (1.0 - beta) * rho_l / k_l + beta * rho_v / (lam * pe) - dbeta * (rho_l - rho_v)
    inv_k = (a_g / (lam * pe) + a_lv * drho_lv / rho_lv
             + rho * y_g * (-dr) * (1.0 / rho_g - 1.0 / rho_lv))
    k = 1.0 / inv_k
    return {"p": pe, "rho": rho, "k": k, "a_g": a_g, "a_v": a_v, "rho_l": rho_l, "k_l": k_l}


def _nu(fluid, pe):
    a = fluid.pressure_viscosity_coefficient
    if a == 0.0:
        return np.full_like(pe, fluid.kinematic_viscosity)
    return fluid.kinematic_viscosity * np.exp(np.minimum(a * (pe - fluid.reference_pressure),
                                                         MAX_EXP))


# ------------------------------------------------------------------------- static model

def liquid_density(fluid: Fluid, p):
    """Density of the gas-free liquid [kg/m^3].

    Parameters
    ----------
    fluid : Fluid
    p : array_like
        Absolute pressure [Pa] (clipped as in :func:`effective_pressure`).

    Returns
    -------
    ndarray
        ``rho0 (K(p)/K0)^(1/K1)``, the integral of ``drho/rho = dp/K`` with Eq 269 of [1]
        (``rho0 exp((p - p0)/K0)`` for ``K1 = 0``).
    """
    return as_output(liquid_state(fluid, effective_pressure(p))[1])


def liquid_bulk_modulus(fluid: Fluid, p):
    """Bulk modulus of the gas-free liquid, ``K0 + K1 (p - p0)`` (Eq 269 of [1]) [Pa].

    Parameters
    ----------
    fluid : Fluid
    p : array_like
        Absolute pressure [Pa] (clipped as in :func:`effective_pressure`).

    Returns
    -------
    ndarray
    """
    return as_output(liquid_state(fluid, effective_pressure(p))[0])


def released_gas_share(fluid: Fluid, p):
    """Share of the gas content that is free in static equilibrium [-] (Henry's law).

    Parameters
    ----------
    fluid : Fluid
    p : array_like
        Absolute pressure [Pa].

    Returns
    -------
    ndarray
        0 for ``p >= p_gs``, 1 for ``p <= p_v``, ``(p_gs - p)/(p_gs - p_v)`` in between with
        rounded corners (module notes); 0 everywhere for a gas-free fluid.

    Notes
    -----
    Eq 183 of [1], ``f_gH = f_g0 r``, with its branch conditions corrected (module errata).
    """
    pe = effective_pressure(p)
    if total_gas_mass_fraction(fluid) == 0.0:
        return as_output(np.zeros_like(pe))
    return as_output(_release(fluid, pe)[0])


def density(fluid: Fluid, p):
    """Static-model mixture density [kg/m^3].

    Parameters
    ----------
    fluid : Fluid
    p : array_like
        Absolute pressure [Pa], any finite value (clipped as in :func:`effective_pressure`).

    Returns
    -------
    ndarray
        ``1 / (V_lv + V_g)`` per unit mass: liquid (Eq 269), released gas (Eq 183) and vapour
        (module notes). Equals :func:`liquid_density` for ``p >= p_gs``.

    Notes
    -----
    Eq 188 of [1], ``rho = rho(p)``; the mixture rule is that of Eqs 184 and 268.
    """
    return as_output(_static_state(fluid, p)["rho"])


def bulk_modulus(fluid: Fluid, p):
    """Static-model (equilibrium) mixture bulk modulus ``K = rho dp/drho`` [Pa].

    Parameters
    ----------
    fluid : Fluid
    p : array_like
        Absolute pressure [Pa], any finite value.

    Returns
    -------
    ndarray
        Positive and finite; ``K0 + K1 (p - p0)`` for ``p >= p_gs``.

    Notes
    -----
    ``1/K = sum(alpha_i / K_i)`` (the frozen mixture rule of Eq 184 of [1] with the volume
    fractions, ``K_l`` of Eq 269 and ``K_g = K_v = lambda p``) plus the compressibility of the
    gas release and vaporisation (module notes). It is the exact derivative of
    :func:`density`, so a pressure ODE ``dp/dt = K/(rho V) (mdot - rho dV/dt)`` conserves mass.
    Eq 188 of [1].
    """
    return as_output(_static_state(fluid, p)["k"])


def kinematic_viscosity(fluid: Fluid, p):
    """Kinematic viscosity ``nu0 exp(a (p - p0))`` [m^2/s].

    Parameters
    ----------
    fluid : Fluid
    p : array_like
        Absolute pressure [Pa] (clipped as in :func:`effective_pressure`).

    Returns
    -------
    ndarray
        The constant Table 11 value for the default ``a = 0``.

    Notes
    -----
    Table 11 of [1] gives a constant kinematic viscosity; the optional Barus factor is applied
    to it (the gas phases are taken as carried by the liquid, so the mixture keeps the liquid's
    kinematic viscosity).
    """
    return as_output(_nu(fluid, effective_pressure(p)))


def dynamic_viscosity(fluid: Fluid, p):
    """Static-model mixture dynamic viscosity ``mu = rho(p) nu(p)`` [Pa s].

    Parameters
    ----------
    fluid : Fluid
    p : array_like
        Absolute pressure [Pa], any finite value.

    Returns
    -------
    ndarray
        Mixture density times :func:`kinematic_viscosity`: the volume-weighted rule
        ``alpha_l mu_l`` with inviscid gas bubbles, up to the gas mass (< 1e-3 relative).

    Notes
    -----
    Eq 188 of [1], ``mu = mu(p)`` (Figure 96c).
    """
    s = _static_state(fluid, p)
    return as_output(s["rho"] * _nu(fluid, s["p"]))


def gas_volume_fraction(fluid: Fluid, p):
    """Static-model volume fraction of free gas plus vapour [-].

    Parameters
    ----------
    fluid : Fluid
    p : array_like
        Absolute pressure [Pa], any finite value.

    Returns
    -------
    ndarray
        In [0, 1]; 0 for ``p >= p_gs``. Eq 185 of [1], ``f = f_v + f_g`` as volume fractions.
    """
    s = _static_state(fluid, p)
    return as_output(s["a_g"] + s["a_v"])


def speed_of_sound(fluid: Fluid, p):
    """Static-model speed of sound ``C = sqrt(K/rho)`` (Eq 189 of [1]) [m/s].

    Parameters
    ----------
    fluid : Fluid
    p : array_like
        Absolute pressure [Pa], any finite value.

    Returns
    -------
    ndarray
        About 1270 m/s for the gas-free Table 11 oil at ``p0``; it collapses just below the
        gas saturation pressure (Figure 100 of [1]) and is a few m/s in the vapour band. This
        is the speed limiting the cavitating orifice flow of Eq 190.
    """
    s = _static_state(fluid, p)
    return as_output(np.sqrt(s["k"] / s["rho"]))


def properties(fluid: Fluid, p) -> FluidProperties:
    """All static-model properties at once (one evaluation of the mixture state).

    Parameters
    ----------
    fluid : Fluid
    p : array_like
        Absolute pressure [Pa], any finite value.

    Returns
    -------
    FluidProperties
        Named tuple of arrays shaped like ``p``: ``effective_pressure`` [Pa], ``density``
        [kg/m^3], ``bulk_modulus`` [Pa], ``speed_of_sound`` [m/s], ``dynamic_viscosity``
        [Pa s], ``kinematic_viscosity`` [m^2/s], ``gas_volume_fraction``,
        ``free_gas_volume_fraction`` and ``vapour_volume_fraction`` [-].

    Notes
    -----
    Eqs 183-189 of [1]; see :func:`density` and :func:`bulk_modulus`.
    """
    s = _static_state(fluid, p)
    nu = _nu(fluid, s["p"])
    return FluidProperties(
        effective_pressure=as_output(s["p"]), density=as_output(s["rho"]), bulk_modulus=as_output(s["k"]),
        speed_of_sound=as_output(np.sqrt(s["k"] / s["rho"])),
        dynamic_viscosity=as_output(s["rho"] * nu), kinematic_viscosity=as_output(nu),
        gas_volume_fraction=as_output(s["a_g"] + s["a_v"]),
        free_gas_volume_fraction=as_output(s["a_g"]), vapour_volume_fraction=as_output(s["a_v"]))
