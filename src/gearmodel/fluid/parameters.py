"""Fluid properties of hydraulic oil with aeration and cavitation (Section 5.3 of [1]).

Two models are provided, both vectorized over numpy arrays of pressure and safe to call from a
stiff ODE right-hand side (continuous and C1 in the pressure, finite and positive for every
finite pressure, no warnings):

* the **static model** (Eq 188: ``K = K(p)``, ``rho = rho(p)``, ``mu = mu(p)``), used for most
  results of [1]: :func:`density`, :func:`bulk_modulus`, :func:`speed_of_sound` (Eq 189),
  :func:`dynamic_viscosity`, :func:`kinematic_viscosity`, :func:`gas_volume_fraction` and
  :func:`properties` (all at once);
* the **dynamic model** of Eqs 181-186 (gas release/absorption and vaporisation/condensation at
  finite rates): :func:`cavitation_rates`, :func:`mixture_density_dynamic`,
  :func:`mixture_bulk_modulus_dynamic`, :func:`speed_of_sound_dynamic` and
  :func:`equilibrium_fractions`.

Units are SI throughout: absolute pressure in Pa, density in kg/m^3, bulk modulus in Pa, dynamic
viscosity in Pa s, kinematic viscosity in m^2/s, temperature in K.

Static model
------------
One kilogram of fluid holds a fixed mass ``y_G`` of non-condensable gas (air) and ``1 - y_G`` of
oil. ``y_G`` follows from the dissolved-gas volume fraction ``X0`` at the reference state
(``p0``, ``T``): the total gas, if it were all free at ``p0`` and ``T``, would fill the fraction
``X0`` of the mixture volume, ``y_G / (1 - y_G) = X0 / (1 - X0) * rho_g(p0) / rho0`` with the
ideal-gas density ``rho_g(p0) = p0 / (R T)`` (:func:`total_gas_mass_fraction`).

* Liquid: the bulk modulus is linear in the pressure, ``K_l = K0 + K1 (p - p0)`` (Eq 269), so
  ``d rho_l / rho_l = dp / K_l`` integrates to ``rho_l = rho0 (K_l / K0)^(1/K1)``
  (``rho0 exp((p - p0)/K0)`` for ``K1 = 0``). The dissolved gas adds no volume: ``rho0`` is
  the density of the oil with its dissolved gas.
* Gas release (Henry's law, Eq 183 read correctly): the released share ``r`` of the gas is 0 at
  and above the gas saturation pressure ``p_gs``, 1 at and below the vapour pressure ``p_v``
  and linear in between, ``r = (p_gs - p) / (p_gs - p_v)``. The free gas is a polytropic ideal
  gas, ``rho_g = rho_g(p0) (p/p0)^(1/lambda)``, bulk modulus ``lambda p``; for the default
  ``lambda = 1`` it is the isothermal ideal gas ``p / (R T)`` at the fluid temperature.
* Vapour (regularisation, see below): below ``p_v`` the share ``beta`` of the oil-phase volume
  (liquid + vapour) is vapour, rising from 0 at ``p_v`` to 1 at ``p_v - vapour_band``
  (default band ``p_v``: the oil is fully vaporised at zero absolute pressure). The vapour is a
  polytropic gas of density ``rho_v (p/p_v)^(1/lambda)`` (``rho_v`` is the vapour density at
  ``p_v``).

Per unit mass the volumes are ``V_lv = (1 - y_G r) / rho_lv`` (oil phase, of density
``rho_lv = (1 - beta) rho_l + beta rho_v``) and ``V_g = y_G r / rho_g``; the mixture density is
``rho = 1 / (V_lv + V_g)``, i.e. the volume-fraction weighted sum
``alpha_l rho_l + alpha_v rho_v + alpha_g rho_g``. Because the composition per unit mass is
fixed, the bulk modulus returned is the exact equilibrium value ``K = rho dp/drho`` of this
density (mass conservation in a control volume, ``V drho/dt = (rho/K) V dp/dt``, holds exactly):

``1/K = alpha_l/K_l + alpha_v/(lambda p) + alpha_g/(lambda p) + (mass-transfer terms)``,

where the first three terms are the frozen mixture compressibility of Eq 184 (Wood's equation,
1/K = sum of alpha_i / K_i) and the mass-transfer terms, ``rho y_G (-dr/dp) (1/rho_g - 1/rho_lv)``
for the gas release and ``(alpha_l + alpha_v) (-dbeta/dp) (rho_l - rho_v) / rho_lv`` for the
vaporisation, are the volume created by the phase change per unit pressure drop. They make the
speed of sound ``C = sqrt(K/rho)`` (Eq 189) collapse from about 1270 m/s to a few tens of m/s
just below ``p_gs`` (Figure 100) and to a few m/s below ``p_v``.

Regularisation and clipping (documented departures from the piecewise-linear laws)
----------------------------------------------------------------------------------
* The corners of the piecewise-linear ramps ``r(p)`` and ``beta(p)`` are rounded *inside* their
  intervals over ``2 * smoothing`` of the interval length at each end, with a C2 polynomial
  (the integral of the cubic smoothstep), so ``K`` is C1. No gas is released above ``p_gs``
  and the release is complete at ``p_v`` exactly; the middle part is linear with slope
  ``1/(1 - 2 smoothing)``, so the released share departs from the straight line by at most
  ``smoothing / (1 - 2 smoothing)`` (5.6 % of the gas content for the default 0.05) and is
  exact at the middle of the interval.
* Vapour: in thermodynamic equilibrium the pressure of a boiling liquid cannot fall below
  ``p_v`` (density and volume fraction are vertical steps at ``p_v``, ``K = 0``), which no
  pressure-state ODE can integrate. The vapour volume ramp over ``vapour_band`` replaces the
  step by a finite, smooth compressibility; in the vapour band the speed of sound is about
  ``sqrt(vapour_band (1 - 2 smoothing) / rho_l)`` (6.5 m/s for gas-free ISO VG 46,
  7.2-7.4 m/s with the 9 % gas of Table 11).
* Pressures below ``2 * MIN_PRESSURE`` (200 Pa absolute), including ``p <= 0``, are replaced by
  the C1 blend ``MIN_PRESSURE + p^2 / (4 MIN_PRESSURE)`` (``MIN_PRESSURE`` for ``p <= 0``);
  pressures above ``MAX_PRESSURE`` (1e10 Pa) by ``MAX_PRESSURE``. In these two ranges the
  properties are those of the clipped pressure (``K = rho dp/drho`` holds from 200 Pa to
  1e10 Pa). NaN input gives NaN.

Errata of [1] used here
-----------------------
* Table 11 of [1] reads "Bulk modulus at reference pressure (K0) 1.3704 bar"; the correct value is
  1.3704e9 Pa (13704 bar = 1.3704 GPa). With 1.3704 bar the liquid would be 10^4 times more
  compressible than any oil (sound speed 12.7 m/s) and Eq 269 would give ``K < 0`` below
  0.77 bar; 1.37 GPa gives 1270 m/s at ``p0``, the range of 1.3-1.8 GPa (1250-1450 m/s)
  measured for ISO VG 46 mineral oils, and ``K1 = 5.6`` is the usual Tait-type slope for it.
* Eq 183 prints ``p <= p_v`` as the condition of all three branches; the branches are
  ``p <= p_v``, ``p_v < p < p0`` and ``p >= p0`` (``p0`` is the gas saturation pressure).
* Eqs 181-184 mix volume and mass fractions: the density of Eq 184,
  ``1/rho = f_v/rho_v + f_g/rho_g + (1 - f_v - f_g)/rho_l``, is the mixture rule for *mass*
  fractions (as Eq 268 of the CFD model, which transports mass fractions), and the text calls
  ``f_g0`` a mass fraction. ``f_v`` and ``f_g`` are therefore mass fractions here (they do not
  change when a closed volume is compressed and are carried passively between chambers), and
  the ``alpha`` of the bulk modulus of Eq 184 are the *volume* fractions
  ``alpha_i = rho f_i / rho_i`` (the text says "mass fraction", but compressibilities add by
  volume); ``E0`` is the liquid bulk modulus ``K_l(p)`` of Eq 269. With these readings
  ``K = rho dp/drho`` at frozen composition.
* Eq 182: the first branch has ``sqrt(p0 - p)``, imaginary for ``p > p0`` (reached with
  ``f_g = f_gH = 0``); ``sqrt(|p - p0|)`` is used in both branches. The second branch relaxes
  ``f_g`` towards 0 (``-k22/tau f_g ...``) instead of towards the equilibrium ``f_gH``; it is
  read as ``-k22/tau (f_g - f_gH) ...``, identical for ``p >= p0`` where ``f_gH = 0``. As printed,
  ``f_g > f_gH > 0`` would decay through ``f_gH`` and chatter there (the rate jumps from
  ``-k22 f_gH ...`` to 0), which an implicit solver cannot step over.
* Eqs 181-182 do not say in which unit the pressure under the square roots is; SI (Pa) is used
  (:attr:`CavitationConstants.pressure_unit`). With the Eq 186 constants this gives release
  time constants ``tau / (k21 sqrt(dp))`` of 0.2-0.3 ms at 0.3-0.7 bar below saturation and
  an absorption time constant of 0.06 ms at 100 bar, i.e. "much faster than the dynamics of
  fluid-pressure", as the text states; in bar they would be 60-90 ms and 20 ms, longer than
  a tooth passage (about 5 ms at 1000 rpm).

References
----------
[1] The dissertation shipped as the project reference (``dissertation.txt``): Section 5.3
    (Eqs 181-190, Figures 96, 99, 100), Section 6.4 (Eqs 268-269, Table 11).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gearmodel.errors import InputError

__all__ = ["AIR_GAS_CONSTANT", "FLUIDS", "MAX_PRESSURE", "MIN_PRESSURE", "Fluid", "get_fluid"]

MIN_PRESSURE = 100.0
"""Smallest absolute pressure [Pa] at which properties are evaluated (used for ``p <= 0``)."""
MAX_PRESSURE = 1e10
"""Largest absolute pressure [Pa] at which properties are evaluated (higher ones are clipped)."""
AIR_GAS_CONSTANT = 8.314462618 / 0.0289647
"""Specific gas constant of dry air [J/(kg K)]: R / M = 8.314462618 / 0.0289647 = 287.05."""

MAX_EXP = 300.0  # cap of exponents: products of two exp(300) * 1e5 are finite doubles


def _check(name, value, lo, hi, unit="", lo_open=False, hi_open=False, extra=""):
    """Raise ValueError naming ``Fluid.<name>`` unless ``value`` is a real number in range."""
    lb = "(" if lo_open else "["
    rb = ")" if hi_open else "]"
    rng = f"{lb}{lo:g}, {hi:g}{rb}{(' ' + unit) if unit else ''}"
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        # ValueError, not TypeError: every bad parameter raises the one documented error
        raise InputError(f"{name} must be a real number in {rng}, got {value!r}")  # noqa: TRY004
    v = float(value)
    ok = math.isfinite(v) and (v > lo if lo_open else v >= lo) and (v < hi if hi_open else v <= hi)
    if not ok:
        raise InputError(f"{name} must be in {rng}{extra}, got {value!r}")
    return v


@dataclass(frozen=True)
class Fluid:
    """Parameters of a hydraulic oil with dissolved gas (Table 11 of [1]).

    Parameters
    ----------
    liquid_density : float
        Liquid density ``rho0`` at the reference pressure [kg/m^3], in (1, 1e5).
    reference_pressure : float
        Reference pressure ``p0`` of density and bulk modulus [Pa abs], in (0, 1e8].
    bulk_modulus : float
        Liquid bulk modulus ``K0`` at ``p0`` [Pa], in [1e6, 1e13]; together with
        ``bulk_modulus_slope`` it must keep ``K(p) > 0`` down to ``MIN_PRESSURE``.
    bulk_modulus_slope : float
        Linear pressure coefficient ``K1`` of the bulk modulus (Eq 269) [-], in [0, 100].
    kinematic_viscosity : float
        Kinematic viscosity ``nu0`` at ``p0`` [m^2/s], in (0, 1].
    vapour_pressure : float
        Vapour (liquid saturation) pressure ``p_v`` [Pa abs], in [0, gas_saturation_pressure);
        0 disables cavitation.
    gas_saturation_pressure : float
        Pressure above which all gas is dissolved, ``p_gs`` [Pa abs], in (0, 1e7].
    vapour_density : float
        Vapour density at ``p_v`` [kg/m^3], in (0, liquid_density).
    dissolved_gas_fraction : float
        Volume fraction ``X0`` the total gas content would occupy if free at ``p0`` and
        ``temperature`` [-], in [0, 1).
    temperature : float
        Fluid temperature [K], in (0, 2000].
    pressure_viscosity_coefficient : float, optional
        Barus coefficient ``a`` of ``nu = nu0 exp(a (p - p0))`` [1/Pa], in [0, 1e-7]; default 0
        (constant viscosity, as in Table 11).
    polytropic_index : float, optional
        Polytropic index ``lambda`` of gas and vapour [-], in [1, 5/3]; default 1 (isothermal).
    gas_constant : float, optional
        Specific gas constant ``R`` of the dissolved gas [J/(kg K)], in (0, 1e5]; default air.
    smoothing : float, optional
        Relative corner rounding of the gas-release and vapour ramps [-], in (0, 0.25];
        default 0.05 (see the module notes).
    vapour_band : float or None, optional
        Pressure drop below ``p_v`` over which the oil phase turns fully into vapour [Pa], in
        (0, 1e8]; ``None`` (default) means ``vapour_pressure``.
    name : str, optional
        Label.

    Raises
    ------
    ValueError
        Naming the field and its allowed range, for a value of the wrong type or out of range.

    Notes
    -----
    ``K(p) = K0 + K1 (p - p0)`` is Eq 269 of [1]. Use :meth:`stiff` for a gas-free,
    non-cavitating, almost incompressible test fluid and :func:`get_fluid` for the named fluids.

    References
    ----------
    [1] The dissertation shipped as the project reference (``dissertation.txt``), Table 11.
    """

    liquid_density: float
    reference_pressure: float
    bulk_modulus: float
    bulk_modulus_slope: float
    kinematic_viscosity: float
    vapour_pressure: float
    gas_saturation_pressure: float
    vapour_density: float
    dissolved_gas_fraction: float
    temperature: float
    pressure_viscosity_coefficient: float = 0.0
    polytropic_index: float = 1.0
    gas_constant: float = AIR_GAS_CONSTANT
    smoothing: float = 0.05
    vapour_band: float | None = None
    name: str = ""

    def __post_init__(self):
        def set_(key, value):                   # the dataclass is frozen
            object.__setattr__(self, key, value)

        set_("liquid_density", _check("liquid_density", self.liquid_density, 1.0, 1e5,
                                      "kg/m^3", lo_open=True, hi_open=True))
        set_("reference_pressure", _check("reference_pressure", self.reference_pressure, 0.0,
                                          1e8, "Pa", lo_open=True))
        set_("bulk_modulus", _check("bulk_modulus", self.bulk_modulus, 1e6, 1e13, "Pa"))
        set_("bulk_modulus_slope", _check("bulk_modulus_slope", self.bulk_modulus_slope, 0.0,
                                          100.0))
        k_min = self.bulk_modulus + self.bulk_modulus_slope * (MIN_PRESSURE
                                                               - self.reference_pressure)
        if k_min <= 0.0:
            raise ValueError(
                f"bulk_modulus must exceed bulk_modulus_slope * (reference_pressure - "
                f"MIN_PRESSURE) = {self.bulk_modulus - k_min:g} Pa so that K(p) > 0 at all "
                f"pressures, got {self.bulk_modulus!r}")
        set_("kinematic_viscosity", _check("kinematic_viscosity", self.kinematic_viscosity, 0.0,
                                           1.0, "m^2/s", lo_open=True))
        set_("gas_saturation_pressure", _check("gas_saturation_pressure",
                                               self.gas_saturation_pressure, 0.0, 1e7, "Pa",
                                               lo_open=True))
        set_("vapour_pressure", _check(
            "vapour_pressure", self.vapour_pressure, 0.0, self.gas_saturation_pressure, "Pa",
            hi_open=True, extra=" (below gas_saturation_pressure)"))
        set_("vapour_density", _check("vapour_density", self.vapour_density, 0.0,
                                      self.liquid_density, "kg/m^3", lo_open=True, hi_open=True,
                                      extra=" (below liquid_density)"))
        set_("dissolved_gas_fraction", _check("dissolved_gas_fraction",
                                              self.dissolved_gas_fraction, 0.0, 1.0,
                                              hi_open=True))
        set_("temperature", _check("temperature", self.temperature, 0.0, 2000.0, "K",
                                   lo_open=True))
        set_("pressure_viscosity_coefficient", _check(
            "pressure_viscosity_coefficient", self.pressure_viscosity_coefficient, 0.0, 1e-7,
            "1/Pa"))
        set_("polytropic_index", _check("polytropic_index", self.polytropic_index, 1.0,
                                        5.0 / 3.0))
        set_("gas_constant", _check("gas_constant", self.gas_constant, 0.0, 1e5, "J/(kg K)",
                                    lo_open=True))
        set_("smoothing", _check("smoothing", self.smoothing, 0.0, 0.25, lo_open=True))
        if self.vapour_band is not None:
            set_("vapour_band", _check("vapour_band", self.vapour_band, 0.0, 1e8, "Pa",
                                       lo_open=True))
        if not isinstance(self.name, str):
            raise ValueError(f"name must be a str, got {self.name!r}")  # noqa: TRY004
        rho_g = self.gas_saturation_pressure / (self.gas_constant * self.temperature)
        if rho_g >= 0.5 * self.liquid_density:
            raise ValueError(
                f"gas_saturation_pressure: the free-gas density p/(R T) = {rho_g:g} kg/m^3 at "
                f"gas_saturation_pressure must be below half the liquid_density; lower "
                f"gas_saturation_pressure (got {self.gas_saturation_pressure!r})")

    @property
    def band(self) -> float:
        """Vapour band actually used [Pa]: ``vapour_band`` or, if None, ``vapour_pressure``."""
        return self.vapour_pressure if self.vapour_band is None else self.vapour_band

    @classmethod
    def stiff(cls, bulk_modulus=1e11, liquid_density=850.0, kinematic_viscosity=46e-6,
              reference_pressure=101300.0, temperature=300.0, name="stiff"):
        """Gas-free, non-cavitating liquid with a large constant bulk modulus (simulator tests).

        Parameters
        ----------
        bulk_modulus : float
            Constant bulk modulus [Pa] (``K1 = 0``); default 1e11 Pa, about 70 times an oil.
        liquid_density, kinematic_viscosity, reference_pressure, temperature : float
            As in :class:`Fluid`; defaults from Table 11 of [1].
        name : str
            Label.

        Returns
        -------
        Fluid
            No dissolved gas, vapour pressure 0 (no cavitation at any pressure, since the
            properties are evaluated at ``p >= MIN_PRESSURE > 0``), so the density is
            ``rho0 exp((p - p0)/K)`` and the speed of sound ``sqrt(K/rho)`` everywhere.
        """
        return cls(liquid_density=liquid_density, reference_pressure=reference_pressure,
                   bulk_modulus=bulk_modulus, bulk_modulus_slope=0.0,
                   kinematic_viscosity=kinematic_viscosity, vapour_pressure=0.0,
                   gas_saturation_pressure=reference_pressure, vapour_density=0.0245,
                   dissolved_gas_fraction=0.0, temperature=temperature, name=name)


FLUIDS: dict[str, Fluid] = {
    # Table 11 of [1] (CFD study of Section 6.4), K0 corrected from "1.3704 bar".
    "iso-vg46-table11": Fluid(
        liquid_density=850.0, reference_pressure=1.013e5, bulk_modulus=1.3704e9,
        bulk_modulus_slope=5.6, kinematic_viscosity=46e-6, vapour_pressure=0.4e5,
        gas_saturation_pressure=1.015e5, vapour_density=0.0245, dissolved_gas_fraction=0.09,
        temperature=300.0, name="iso-vg46-table11"),
    # Figure 96 caption of [1]: ISO VG 46 at 50 degC, 9 % dissolved gas, p_v = 0.3 bar;
    # p0 = 1.013 bar of Eq 186 as the gas saturation pressure; the rest from Table 11.
    "iso-vg46-50c": Fluid(
        liquid_density=850.0, reference_pressure=1.013e5, bulk_modulus=1.3704e9,
        bulk_modulus_slope=5.6, kinematic_viscosity=46e-6, vapour_pressure=0.3e5,
        gas_saturation_pressure=1.013e5, vapour_density=0.0245, dissolved_gas_fraction=0.09,
        temperature=323.15, name="iso-vg46-50c"),
    "stiff": Fluid.stiff(),
}


def get_fluid(name: str) -> Fluid:
    """Named fluid of :data:`FLUIDS`.

    Parameters
    ----------
    name : str
        ``"iso-vg46-table11"``, ``"iso-vg46-50c"`` or ``"stiff"``.

    Returns
    -------
    Fluid

    Raises
    ------
    ValueError
        For an unknown name; the message lists the known names.

    Notes
    -----
    ``"iso-vg46-table11"`` -- Table 11 of [1]: ``rho0 = 850 kg/m^3``, ``p0 = 1.013 bar``,
    ``K1 = 5.6``, ``nu = 46 mm^2/s``, ``p_v = 0.4 bar``, ``p_gs = 1.015 bar``,
    ``rho_v = 0.0245 kg/m^3``, ``X0 = 9 %``, ``T = 300 K``. Table 11 of [1] reads "Bulk modulus
    at reference pressure (K0) 1.3704 bar"; the correct value is 1.3704e9 Pa (13704 bar): a
    mineral oil has 1.3-1.8 GPa (sound speed 1250-1450 m/s), whereas 1.3704 bar would mean a
    sound speed of 12.7 m/s in the pure liquid and, with ``K1 = 5.6``, a negative bulk modulus
    below 0.77 bar.

    ``"iso-vg46-50c"`` -- the fluid of Figure 96 of [1], "ISO VG 46 at 50 degC with 9 % dissolved
    gas content and saturated vapour pressure of 0.3 bar": ``T = 323.15 K``, ``X0 = 9 %`` and
    ``p_v = 0.3 bar`` from the caption; ``p_gs = 1.013 bar`` from Eq 186 (the ``p0`` of
    Eqs 182-183, tuned for this oil with ``p_v = 0.3 bar``); ``rho0``, ``p0``, ``K0``
    (corrected as above), ``K1``, ``nu`` and ``rho_v`` from Table 11. Table 11 belongs to 300 K:
    at 50 degC a VI-100 ISO VG 46 oil has about 30 mm^2/s instead of 46 and is some 1-2 %
    lighter; use :func:`dataclasses.replace` to set measured values.

    ``"stiff"`` -- :meth:`Fluid.stiff` with its defaults (``K = 1e11 Pa`` constant, no gas, no
    cavitation).

    References
    ----------
    [1] The dissertation shipped as the project reference (``dissertation.txt``), Table 11,
        Figure 96, Eq 186.
    """
    try:
        return FLUIDS[name]
    except (KeyError, TypeError):
        raise InputError(f"unknown fluid {name!r}; known fluids: "
                         f"{', '.join(sorted(FLUIDS))}") from None
"""The constants of Eq 186 of [1] (tuned for ISO 46 oil)."""
