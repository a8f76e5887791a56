"""``eq270_mean_lpm`` of the ripple-source model is Eq 270 of the displacement, the same
definition as the simulator's deficit budget (``compression``).

Independent reference: Ref 1's displacement in closed form (Eq 102, single flank: ``2 pi m^2 b
(r_a^2 - r_p^2 - gamma_d^2 / 12)`` at the operating pitch radius ``a / 2``, 22.20 cm^3/rev as
Section 2.5 prints "about 22.2 cc/rev"), times the speed and the compression
``1 - rho(p_in) / rho(p_out)`` of the fluid model (Eq 270 with the secant bulk modulus). Not
``2 N V_ts`` (31.8 cm^3 for Ref 1: the tooth spaces count the dead volume at the mesh too).
"""

from __future__ import annotations

import math

import pytest

from gearmodel.fluid.parameters import get_fluid
from gearmodel.fluid.static import density
from gearmodel.kinematics.analytic import displacement
from gearmodel.simulation.results import deficit_budget


@pytest.fixture(scope="module")
def ref1():
    """What ``gearopt ripple ref1`` runs (2000 rpm, 200 bar, VT), with its geometry table."""
    from gearopt.services.ripple import estimate
    from gearopt.services.simulate import prepare_input

    summary, _, _, table = estimate(prepare_input("ref1", {}))
    return summary, table


def _ref1_displacement(d):
    """Eq 102 from the Table 2 numbers of the design file (mm, deg)."""
    m = d["module_mm"]
    r_a = (m * (d["teeth"] / 2 + d["profile_shift"]) + d["addendum_mm"]) / m   # 19.27 mm
    r_p = d["center_distance_mm"] / 2 / m                                      # a / 2
    return displacement(r_a, r_p, math.radians(d["pressure_angle_drive_deg"]),
                        math.radians(d["pressure_angle_coast_deg"]), m * 1e-3,
                        d["width_mm"] * 1e-3, dual_flank=False)


def test_eq270_mean_is_displacement_times_speed_times_compression(ref1, design_data):
    s, table = ref1
    V = _ref1_displacement(design_data("ref1"))
    assert V * 1e6 == pytest.approx(22.2, abs=0.01)
    f = get_fluid("iso-vg46-table11")
    rho_in, rho_out = float(density(f, 1e5)), float(density(f, 201e5))
    expected = -V * 2000.0 / 60.0 * (1.0 - rho_in / rho_out) * 6e4
    assert s["eq270_mean_lpm"] == pytest.approx(expected, rel=2e-3)
    # not the tooth spaces of both gears, 2 N V_ts
    spaces = -2 * 18 * s["circuit_elements"]["space_volume_cm3"] * 1e-6 * 2000 / 60 \
        * (1 - rho_in / rho_out) * 6e4
    assert s["space_pressurization_mean_lpm"] == pytest.approx(spaces, rel=1e-9)
    assert abs(s["eq270_mean_lpm"] / spaces) == pytest.approx(V / (36 * 0.8834e-6), rel=2e-3)


def test_the_simulators_budget_uses_the_same_definition(ref1):
    """The deficit budget's ``compression`` of the same displacement and densities, times
    ``V n``, is ``-eq270_mean_lpm``."""
    s, table = ref1
    e = s["circuit_elements"]
    f = get_fluid("iso-vg46-table11")
    rho_in, rho_out = float(density(f, 1e5)), e["density_kg_m3"]
    V = table.displacement
    mass = {"outlet": 0.0, "drain": 0.0, "suction": 0.0, "relabel_in": 0.0, "carry_over": 0.0,
            "backflow": 0.0}
    b = deficit_budget(mass, V, rho_in, rho_out)
    assert -b["compression"] * V * 2000 / 60 * 6e4 == pytest.approx(s["eq270_mean_lpm"],
                                                                    rel=1e-12)
    assert math.isfinite(s["s2_mean_lpm"])
