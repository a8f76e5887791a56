"""``pressure_ripple_p2p_bar`` of ``summary_metrics`` is the pump's periodic part of the
delivery pressure; the raw peak-to-peak, the drift and the residual are kept beside it.

Independent reference: a delivery pressure made of a tooth-pitch harmonic ``a cos(2N phi)``
(peak-to-peak ``2 a`` exactly on these samples) and a linear drift ``D`` over the revolution
(the RT line still charging through its restriction), whose raw peak-to-peak is
``2 a + D (1 - 1/(4N))``.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from gearmodel.simulation.results import summary_metrics
from gearmodel.units import BAR

N, M = 11, 4356


def _result(p_line):
    phi = 2.0 * np.pi * np.arange(M) / M
    q = np.full(M, 5e-4)
    return SimpleNamespace(
        phi=phi, outlet_flow=q, inlet_flow=q, mass_per_revolution={},
        pressures={"V1": np.full((M, N), 1e5), "outlet": p_line, "line": p_line},
        mass_flows={"inlet": q * 850.0, "outlet": q * 850.0, "drain": np.zeros(M)},
        gas_fraction=np.zeros((M, 3)), leakages={"DL": np.zeros(M)})


@pytest.mark.parametrize("circuit", ["RT", "VT"])
def test_the_pressure_ripple_is_the_periodic_part(circuit):
    a, drift = 0.2 * BAR, 0.3 * BAR
    phi = 2.0 * np.pi * np.arange(M) / M
    p = 201.0 * BAR + a * np.cos(2 * N * phi) + drift * phi / (2.0 * np.pi)
    table = SimpleNamespace(displacement=21.4e-6, teeth=N, contact_mode="dual-flank")
    op = SimpleNamespace(speed_rpm=2000.0, delta_p=200.0 * BAR)
    m = summary_metrics(_result(p), table, op, 1.0, 5, circuit)
    assert m["pressure_ripple_p2p_bar"] == pytest.approx(0.4, rel=1e-10)
    assert m["pressure_drift_bar"] == pytest.approx(0.3, rel=1e-9)
    assert m["pressure_ripple_residual_rms_bar"] == pytest.approx(0.0, abs=1e-9)
    assert m["pressure_ripple_raw_p2p_bar"] == pytest.approx(0.4 + 0.3 * (1 - 1 / 44), rel=1e-3)
    assert m["pressure_ripple_fundamental_per_rev"] == 2 * N        # the largest harmonic
