"""The simulator's fluid property table against the fluid model it samples and against the
mass-balance identity K = rho dp/drho that Eq 176 relies on."""

import numpy as np
import pytest

from gearmodel import fluid as fl
from gearmodel.fluid.table import TabulatedFluid


@pytest.mark.parametrize("name", ["iso-vg46-table11", "iso-vg46-50c", "stiff"])
def test_table_is_mass_consistent_and_close_to_the_model(name):
    """K of the table equals rho dp/drho of the table's own density (central differences inside
    each cell with Richardson extrapolation, exact for the cubic up to round-off: 1e-5), and
    both stay within
    0.3 % of the fluid model between 300 Pa and 1000 bar (the bisection refinement targets 1e-4
    at the cell mid-points; measured 5e-5 on the density, 2.2e-3 on K next to the gas-release
    corner)."""
    f = fl.get_fluid(name)
    t = TabulatedFluid(f)
    p = np.concatenate([np.linspace(400.0, 5e5, 20001), np.geomspace(5e5, 1e8, 2001)])
    cells = (t.p[1:] + t.p[:-1]) / 2
    keep = cells < 1e8
    pc, w = cells[keep], np.diff(t.p)[keep]

    def dlog(h):
        return (np.log(t.density(pc + h)) - np.log(t.density(pc - h))) / (2 * h)

    # Richardson: the h^2 term of the cubic cancels, the step stays inside the cell
    h = 0.2 * w
    k_fd = 3.0 / (4.0 * dlog(h / 2) - dlog(h))
    np.testing.assert_allclose(t.bulk_modulus(pc), k_fd, rtol=1e-5)
    np.testing.assert_allclose(t.density(p), fl.density(f, p), rtol=1e-4)
    np.testing.assert_allclose(t.bulk_modulus(p), fl.bulk_modulus(f, p), rtol=3e-3)
    rho, K, nu = t.state(p)
    np.testing.assert_array_equal(rho, t.density(p))
    np.testing.assert_array_equal(K, t.bulk_modulus(p))
    np.testing.assert_allclose(nu, fl.kinematic_viscosity(f, p), rtol=1e-9)


def test_stiff_liquid_closed_form():
    """A constant bulk modulus gives rho = rho0 exp((p - p0)/K) (integrating dp/drho = K/rho)."""
    f = fl.Fluid.stiff(bulk_modulus=1.5e9)
    t = TabulatedFluid(f)
    p = np.array([1e5, 5e6, 2e7, 5e7])
    expected = f.liquid_density * np.exp((p - f.reference_pressure) / 1.5e9)
    np.testing.assert_allclose(t.density(p), expected, rtol=1e-10)
    # round-off of the cubic's derivative on the narrow low-pressure cells: 1.5e-9
    np.testing.assert_allclose(t.bulk_modulus(p), 1.5e9, rtol=1e-8)
    assert np.all(np.isfinite(t.density(np.array([-1e6, 0.0, 1e12]))))


@pytest.mark.parametrize("name", sorted(fl.FLUIDS))
def test_pressure_inverts_the_density(name):
    """The mass-form simulator's p(rho): the round trip density(pressure(rho)) is exact to
    round-off (1e-13 relative) over the whole table, through the Table 11 fluid's gas-release
    knee near 1 bar, and beyond the table it follows the end bulk modulus."""
    t = TabulatedFluid(fl.get_fluid(name), p_max=2e9)
    p = np.concatenate([np.geomspace(301.0, 1.9e9, 50001), np.linspace(0.5e5, 3e5, 20001)])
    rho = t.density(p)
    np.testing.assert_allclose(t.density(t.pressure(rho)), rho, rtol=1e-13)
    # above the table: p_end + K_end ln(rho / rho_end) (a constant bulk modulus)
    rho_end, K_end = t.density_and_bulk_modulus(t.p[-1])
    assert t.pressure(rho_end * 1.001) == pytest.approx(t.p[-1] + K_end * np.log(1.001),
                                                        rel=1e-12)
    # below it: positive and increasing with the density
    low = t.pressure(np.geomspace(1e-6, 0.99, 50) * t.density(t.p[0]))
    assert np.all(low >= 0.0) and np.all(np.diff(low) >= 0.0)
