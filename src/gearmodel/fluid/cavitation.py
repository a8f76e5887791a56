"""Dynamic cavitation model of Eqs 181-186: gas and vapour fractions as states with release and
absorption rates, and the mixture density, bulk modulus and speed of sound."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from gearmodel.fluid.parameters import Fluid
from gearmodel.fluid.static import (
    as_output,
    effective_pressure,
    gas_density,
    liquid_state,
    released_gas_share,
    total_gas_mass_fraction,
    vapour_density,
)

__all__ = ["EQ186", "CavitationConstants", "cavitation_rates", "equilibrium_fractions", "equilibrium_gas_fraction", "mixture_bulk_modulus_dynamic", "mixture_density_dynamic", "speed_of_sound_dynamic"]


# ------------------------------------------------------------------------ dynamic model

@dataclass(frozen=True)
class CavitationConstants:
    """Constants of the dynamic cavitation/aeration model (Eq 186 of [1] as defaults).

    Parameters
    ----------
    k11, k12, k21, k22 : float
        Empirical rate constants of Eqs 181-182 [-], positive; Eq 186: 0.0004, 0.2, 0.8, 0.2.
    tau : float
        Characteristic time [s], positive; Eq 186: 0.04 s.
    pressure_unit : float
        Unit of the pressure differences under the square roots of Eqs 181-182 [Pa],
        positive; default 1 Pa (SI; module errata). 1e5 reads them in bar.
    switch_width : float
        Width [Pa] below ``p_v`` over which Eq 181 switches from condensation to evaporation
        with a cubic smoothstep (the printed rate jumps at ``p_v``); default 1000 Pa.
    sqrt_regularisation : float
        ``delta`` [Pa] of ``x^2 / (x^2 + delta^2)^(3/4)``, the C-infinity replacement of
        ``sqrt(|x|)`` (infinite slope at 0); relative change below 1e-4 for ``|x| > 100 delta``.
        Default 10 Pa.

    Notes
    -----
    The pressures of Eq 186, ``p0 = 1.013 bar`` and ``p_v = 0.3 bar``, are fluid properties
    here: ``p0`` is :attr:`Fluid.gas_saturation_pressure`, ``p_v`` is
    :attr:`Fluid.vapour_pressure` (the ``"iso-vg46-50c"`` fluid has exactly these values).
    """

    k11: float = 0.0004
    k12: float = 0.2
    k21: float = 0.8
    k22: float = 0.2
    tau: float = 0.04
    pressure_unit: float = 1.0
    switch_width: float = 1000.0
    sqrt_regularisation: float = 10.0

    def __post_init__(self):
        for f in fields(self):
            v = getattr(self, f.name)
            if (isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating))
                    or not math.isfinite(float(v)) or float(v) <= 0.0):
                raise ValueError(f"{f.name} must be a positive finite number, got {v!r}")
            object.__setattr__(self, f.name, float(v))


EQ186 = CavitationConstants()


def _sqrt_abs(x, c):
    """Smooth ``sqrt(|x| / pressure_unit)``."""
    d2 = c.sqrt_regularisation ** 2
    return x * x / (x * x + d2) ** 0.75 / math.sqrt(c.pressure_unit)


def _evaporation_weight(fluid, pe, c):
    """0 for ``p >= p_v``, 1 for ``p <= p_v - switch_width``, cubic smoothstep between."""
    s = np.clip((fluid.vapour_pressure - pe) / c.switch_width, 0.0, 1.0)
    return s * s * (3.0 - 2.0 * s)


def equilibrium_gas_fraction(fluid: Fluid, p):
    """Equilibrium free-gas mass fraction ``f_gH`` of Eq 183 [-].

    Parameters
    ----------
    fluid : Fluid
    p : array_like
        Absolute pressure [Pa].

    Returns
    -------
    ndarray
        ``f_g0 * r(p)`` with ``f_g0`` = :func:`total_gas_mass_fraction` and ``r`` =
        :func:`released_gas_share`: ``f_g0`` for ``p <= p_v``,
        ``f_g0 (1 - (p - p_v)/(p0 - p_v))`` for ``p_v < p < p0``, 0 for ``p >= p0``, corners
        rounded as in the static model.

    Notes
    -----
    Eq 183 of [1] prints ``p <= p_v`` for all three branches (module errata); its ``p0`` is the
    gas saturation pressure. With the same rounding as the static model, the dynamic model
    in equilibrium (``f_v = 0``, ``f_g = f_gH``, ``p >= p_v``) has the static density.
    """
    return as_output(total_gas_mass_fraction(fluid) * np.asarray(released_gas_share(fluid, p)))


def equilibrium_fractions(fluid: Fluid, p, constants: CavitationConstants = EQ186):
    """Mass fractions ``(f_v, f_g)`` at which both rates of :func:`cavitation_rates` vanish.

    Parameters
    ----------
    fluid : Fluid
    p : array_like
        Absolute pressure [Pa].
    constants : CavitationConstants

    Returns
    -------
    f_v, f_g : ndarray
        ``f_g = f_gH(p)`` (Eq 183); ``f_v = 0`` for ``p >= p_v``, ``1 - f_g0`` (all liquid
        vaporised, the zero of Eq 181's first branch) for ``p <= p_v - switch_width``, and the
        zero of the blended rate in between. Initial conditions for the dynamic model.
    """
    c = constants
    pe = effective_pressure(p)
    y_g = total_gas_mass_fraction(fluid)
    w = _evaporation_weight(fluid, pe, c)
    ev = w * c.k11
    co = (1.0 - w) * c.k12 * _sqrt_abs(pe - fluid.vapour_pressure, c)
    den = ev + co
    f_v = np.where(den > 0.0, ev * (1.0 - y_g) / np.where(den > 0.0, den, 1.0), 0.0)
    return as_output(f_v), equilibrium_gas_fraction(fluid, pe)


def cavitation_rates(fluid: Fluid, p, f_v, f_g, constants: CavitationConstants = EQ186):
    """Rates ``(df_v/dt, df_g/dt)`` of vapour and free-gas mass fractions (Eqs 181-183) [1/s].

    Parameters
    ----------
    fluid : Fluid
    p : array_like
        Absolute pressure [Pa], any finite value (clipped as in :func:`effective_pressure`).
    f_v, f_g : array_like
        Vapour and free-gas mass fractions, broadcast against ``p``. Values are clipped to
        [-1, 2] (solver overshoots slightly outside [0, 1] keep their restoring rate).
    constants : CavitationConstants
        Defaults to Eq 186.

    Returns
    -------
    df_v, df_g : ndarray
        Broadcast shape of the inputs.

    Notes
    -----
    Eq 181 of [1]: ``df_v/dt = k11/tau (1 - f_g0 - f_v)`` for ``p <= p_v`` (evaporation),
    ``-k12/tau f_v sqrt(|p - p_v|)`` for ``p > p_v`` (condensation), blended over
    ``switch_width`` below ``p_v``.

    Eq 182 as read here (module errata): ``df_g/dt = k21/tau (f_gH - f_g) sqrt(|p - p0|)`` for
    ``f_g <= f_gH`` (release), ``-k22/tau (f_g - f_gH) sqrt(|p - p0|)`` for ``f_g > f_gH``
    (absorption), with ``p0`` the gas saturation pressure and ``f_gH`` of Eq 183. The switch
    between ``k21`` and ``k22`` is smoothed with ``tanh((f_gH - f_g) / (1e-3 f_g0))``, so the
    rate is C1 in ``f_g`` and zero exactly at ``f_g = f_gH``; ``sqrt(|x|)`` is regularised
    (:class:`CavitationConstants`). Both rates are continuous and C1 in ``p``.
    """
    c = constants
    pe = effective_pressure(p)
    f_v = np.clip(np.asarray(f_v, dtype=float), -1.0, 2.0)
    f_g = np.clip(np.asarray(f_g, dtype=float), -1.0, 2.0)
    y_g = total_gas_mass_fraction(fluid)
    w = _evaporation_weight(fluid, pe, c)
    evap = c.k11 / c.tau * (1.0 - y_g - f_v)
    cond = -c.k12 / c.tau * f_v * _sqrt_abs(pe - fluid.vapour_pressure, c)
    df_v = w * evap + (1.0 - w) * cond
    d = np.asarray(equilibrium_gas_fraction(fluid, pe)) - f_g
    eps = 1e-3 * y_g + 1e-15
    k = 0.5 * (c.k21 + c.k22) + 0.5 * (c.k21 - c.k22) * np.tanh(d / eps)
    df_g = k / c.tau * d * _sqrt_abs(pe - fluid.gas_saturation_pressure, c)
    df_v, df_g = np.broadcast_arrays(df_v, df_g)
    return as_output(np.array(df_v)), as_output(np.array(df_g))


def _dynamic_state(fluid, p, f_v, f_g):
    pe = effective_pressure(p)
    fv = np.clip(np.asarray(f_v, dtype=float), 0.0, 1.0)
    fg = np.clip(np.asarray(f_g, dtype=float), 0.0, 1.0 - fv)
    k_l, rho_l = liquid_state(fluid, pe)
    rho_g = gas_density(fluid, pe)
    rho_v = vapour_density(fluid, pe)
    fl = 1.0 - fv - fg
    rho = 1.0 / (fv / rho_v + fg / rho_g + fl / rho_l)
    a_v, a_g, a_l = rho * fv / rho_v, rho * fg / rho_g, rho * fl / rho_l
    k = 1.0 / ((a_v + a_g) / (fluid.polytropic_index * pe) + a_l / k_l)
    return rho, k


def mixture_density_dynamic(fluid: Fluid, p, f_v, f_g):
    """Mixture density of the dynamic model (Eq 184 of [1]) [kg/m^3].

    Parameters
    ----------
    fluid : Fluid
    p : array_like
        Absolute pressure [Pa], any finite value.
    f_v, f_g : array_like
        Vapour and free-gas *mass* fractions (module errata), broadcast against ``p``; clipped
        to ``0 <= f_v <= 1``, ``0 <= f_g <= 1 - f_v``.

    Returns
    -------
    ndarray
        ``1 / (f_v/rho_v + f_g/rho_g + (1 - f_v - f_g)/rho_l)`` with ``rho_l`` of Eq 269 and the
        polytropic gas and vapour densities of the static model.
    """
    return as_output(_dynamic_state(fluid, p, f_v, f_g)[0])


def mixture_bulk_modulus_dynamic(fluid: Fluid, p, f_v, f_g):
    """Mixture bulk modulus of the dynamic model at frozen composition (Eq 184 of [1]) [Pa].

    Parameters
    ----------
    fluid : Fluid
    p : array_like
        Absolute pressure [Pa], any finite value.
    f_v, f_g : array_like
        Vapour and free-gas mass fractions, as in :func:`mixture_density_dynamic`.

    Returns
    -------
    ndarray
        ``1 / (alpha_g/(lambda p) + alpha_v/(lambda p) + alpha_l/K_l(p))`` with the volume
        fractions ``alpha_i = rho f_i / rho_i`` (Wood's equation). Equals
        ``rho dp/drho`` of :func:`mixture_density_dynamic` at fixed ``f_v``, ``f_g``, and is
        never below the static (equilibrium) :func:`bulk_modulus` at the same composition.
    """
    return as_output(_dynamic_state(fluid, p, f_v, f_g)[1])


def speed_of_sound_dynamic(fluid: Fluid, p, f_v, f_g):
    """Speed of sound ``sqrt(K/rho)`` of the dynamic model (Eqs 184, 189 of [1]) [m/s].

    Parameters
    ----------
    fluid : Fluid
    p : array_like
        Absolute pressure [Pa], any finite value.
    f_v, f_g : array_like
        Vapour and free-gas mass fractions, as in :func:`mixture_density_dynamic`.

    Returns
    -------
    ndarray
    """
    rho, k = _dynamic_state(fluid, p, f_v, f_g)
    return as_output(np.sqrt(k / rho))
