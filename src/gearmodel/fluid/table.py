"""Tabulated fluid properties for the simulator's right-hand side.

The static fluid model of :mod:`gearmodel.fluid` (Section 5.3) is evaluated hundreds of
thousands of times per simulated revolution. :class:`TabulatedFluid` samples it once on a
pressure grid and interpolates, keeping the one property the pressure build-up equation
(Eq 176) relies on for mass conservation: the bulk modulus is exactly ``rho dp/drho`` of the
interpolated density. The log-density ``L(p) = ln rho`` is interpolated by cubic Hermite
polynomials with the exact slopes ``dL/dp = 1/K`` at the nodes, so ``rho = exp(L)`` and
``K = 1/L'`` come from the same C1 interpolant.
"""

from __future__ import annotations

import numpy as np

from gearmodel.fluid import static
from gearmodel.fluid.parameters import MIN_PRESSURE

__all__ = ["TabulatedFluid"]


def _default_grid(fluid, p_max):
    """Dense below a few bar (gas release, vapour), geometric above."""
    hi_sat = max(float(getattr(fluid, "gas_saturation_pressure", 1e5)), 1e5)
    # the fluid model blends pressures below 2 MIN_PRESSURE into a floor (its K grows without
    # bound there): the table starts above the blend and holds its end values below
    low = np.linspace(3.0 * MIN_PRESSURE, 3.0 * hi_sat, 1001)
    high = np.geomspace(3.0 * hi_sat, p_max, 401)[1:]
    return np.concatenate([low, high])


class TabulatedFluid:
    """Interpolated static properties of a :class:`gearmodel.fluid.parameters.Fluid`.

    Parameters
    ----------
    fluid : gearmodel.fluid.parameters.Fluid
    p_max : float
        Upper end of the table [Pa]; pressures beyond it (and below ``3 MIN_PRESSURE`` =
        300 Pa, where :mod:`gearmodel.fluid` blends into its pressure floor) take the end
        values.
    grid : ndarray, optional
        Pressure nodes [Pa] (increasing); default a dense grid below a few bar and a
        geometric one above, refined by bisection until the density and the bulk modulus at
        every cell mid-point are within ``tol`` (relative) of the fluid model.

    Notes
    -----
    On a cell ``[p_i, p_i+1]`` of width ``h`` with ``t = (p - p_i)/h``,
    ``L = h00 L_i + h10 h L'_i + h01 L_i+1 + h11 h L'_i+1`` (cubic Hermite), ``K = 1/L'``.
    The viscosity, sound speed and gas fraction are interpolated linearly (they do not enter
    the mass balance).
    """

    def __init__(self, fluid, p_max=2e9, grid=None, tol=1e-4, max_nodes=50_000):
        self.fluid = fluid
        p = _default_grid(fluid, p_max) if grid is None else np.asarray(grid, dtype=float)
        self._set(p)
        # bisect the cells whose mid-point density or bulk modulus is off by more than tol
        while grid is None and len(self.p) < max_nodes:
            mid = 0.5 * (self.p[1:] + self.p[:-1])
            L, dL = self.log_density(mid)
            K_true = static.bulk_modulus(fluid, mid)
            bad = ((np.abs(L - np.log(static.density(fluid, mid))) > tol)
                   | (np.abs(1.0 / dL / K_true - 1.0) > tol))
            if not bad.any():
                break
            self._set(np.sort(np.concatenate([self.p, mid[bad]])))

    def _set(self, p):
        fluid = self.fluid
        self.p = p
        self.L = np.log(static.density(fluid, p))
        self.dL = 1.0 / static.bulk_modulus(fluid, p)
        self.nu = static.kinematic_viscosity(fluid, p)
        self.gas = static.gas_volume_fraction(fluid, p)

    def _cell(self, p):
        p = np.clip(np.asarray(p, dtype=float), self.p[0], self.p[-1])
        i = np.clip(np.searchsorted(self.p, p, side="right") - 1, 0, len(self.p) - 2)
        h = self.p[i + 1] - self.p[i]
        return p, i, h, (p - self.p[i]) / h

    def log_density(self, p):
        """``ln rho`` and its pressure derivative ``1/K``."""
        return self._hermite(self._cell(p))

    def _hermite(self, cell):
        _, i, h, t = cell
        t2, t3 = t * t, t * t * t
        L0, L1, d0, d1 = self.L[i], self.L[i + 1], self.dL[i] * h, self.dL[i + 1] * h
        L = (2 * t3 - 3 * t2 + 1) * L0 + (t3 - 2 * t2 + t) * d0 + (-2 * t3 + 3 * t2) * L1 \
            + (t3 - t2) * d1
        dL = ((6 * t2 - 6 * t) * L0 + (3 * t2 - 4 * t + 1) * d0 + (-6 * t2 + 6 * t) * L1
              + (3 * t2 - 2 * t) * d1) / h
        return L, dL

    def pressure(self, rho, newton_steps=3):
        """Pressure [Pa] of a density [kg/m^3]: the inverse of :meth:`density`.

        The mass-form simulator keeps the node masses as states and needs ``p(m / V)``. On
        the cell of ``L = ln rho`` (``L`` increases strictly along the table) the estimate
        is the cubic Hermite interpolant of ``p(L)`` with the slopes ``dp/dL = K``, and
        Newton steps on the forward interpolant ``L(p)`` (monotone on every cell) take it
        to round-off: three steps make the round trip ``density(pressure(rho))`` exact to
        ``1e-13`` relative for the shipped fluids (two leave ``1e-9`` at the gas-release
        knee near 1 bar; checked in the tests). Beyond the table the pressure follows the
        end bulk modulus: ``p_end + K_end (L - L_end)`` above it and ``p_0 exp(K_0 (L -
        L_0) / p_0)`` below it (a gas-like law that keeps the pressure positive as a node
        empties).
        """
        L = np.log(np.maximum(np.asarray(rho, dtype=float), 1e-300))
        Ls = self.L
        i = np.searchsorted(Ls, L, side="right") - 1
        i = np.minimum(np.maximum(i, 0), len(Ls) - 2)
        p0, p1 = self.p[i], self.p[i + 1]
        h = p1 - p0
        L0, L1 = Ls[i], Ls[i + 1]
        dL = L1 - L0
        d0, d1 = self.dL[i] * h, self.dL[i + 1] * h
        # inverse Hermite estimate: p(L) with slopes K = 1/L'
        u = np.minimum(np.maximum((L - L0) / dL, 0.0), 1.0)
        u2, u3 = u * u, u * u * u
        t = (-2 * u3 + 3 * u2) + ((u3 - 2 * u2 + u) * dL / d0 + (u3 - u2) * dL / d1)
        t = np.minimum(np.maximum(t, 0.0), 1.0)
        for _ in range(newton_steps):
            t2, t3 = t * t, t * t * t
            g = ((2 * t3 - 3 * t2 + 1) * L0 + (t3 - 2 * t2 + t) * d0 + (-2 * t3 + 3 * t2) * L1
                 + (t3 - t2) * d1 - L)
            dg = ((6 * t2 - 6 * t) * (L0 - L1) + (3 * t2 - 4 * t + 1) * d0 + (3 * t2 - 2 * t) * d1)
            t = np.minimum(np.maximum(t - g / np.where(dg > 0.0, dg, 1.0), 0.0), 1.0)
        p = p0 + t * h
        lo, hi = L < Ls[0], L > Ls[-1]
        if lo.any() or hi.any():
            pe, K0, Ke = self.p[-1], 1.0 / self.dL[0], 1.0 / self.dL[-1]
            below = self.p[0] * np.exp(np.minimum(K0 * (L - Ls[0]) / self.p[0], 0.0))
            p = np.where(lo, below, np.where(hi, pe + Ke * (L - Ls[-1]), p))
        return p

    def state(self, p):
        """``(rho, K, nu)`` from one cell lookup (the right-hand side's call)."""
        cell = self._cell(p)
        L, dL = self._hermite(cell)
        _, i, _, t = cell
        nu = self.nu[i] * (1.0 - t) + self.nu[i + 1] * t
        return np.exp(L), 1.0 / dL, nu

    def density(self, p):
        """Density [kg/m^3]."""
        return np.exp(self.log_density(p)[0])

    def bulk_modulus(self, p):
        """Bulk modulus ``rho dp/drho`` of :meth:`density` [Pa]."""
        return 1.0 / self.log_density(p)[1]

    def density_and_bulk_modulus(self, p):
        L, dL = self.log_density(p)
        return np.exp(L), 1.0 / dL

    def _lin(self, values, p):
        _, i, _, t = self._cell(p)
        return values[i] * (1.0 - t) + values[i + 1] * t

    def kinematic_viscosity(self, p):
        """Kinematic viscosity [m^2/s]."""
        return self._lin(self.nu, p)

    def dynamic_viscosity(self, p):
        """Dynamic viscosity ``rho nu`` [Pa s]."""
        return self.density(p) * self.kinematic_viscosity(p)

    def speed_of_sound(self, p):
        """``sqrt(K/rho)`` [m/s] (Eq 189)."""
        rho, K = self.density_and_bulk_modulus(p)
        return np.sqrt(K / rho)

    def gas_volume_fraction(self, p):
        """Free gas and vapour volume fraction."""
        return self._lin(self.gas, p)
