"""Ref 2 helical against spur, RT, 2000 rpm / 200 bar (Figure 140), the shipped files: the
pressure-ripple metric follows the pump's harmonics.

Independent reference: the RT delivery line is a compliance ``C = V_line / K`` (10
displacements, Table 11 bulk modulus at the line pressure) fed by the outlet flow and shorted
at the pump orders (``k omega C R_r`` ~ 50 at 22/rev), so its pressure harmonics are the flow
harmonics over ``k omega C``: the peak-to-peak synthesized from the outlet flow's harmonics at
multiples of N through ``1 / (j k omega C)`` predicts the metric. The shipped files as they
are (1452 steps, 5 revolutions; about 3.3 CPU minutes for both). Measured with the current
leakage law: helical 0.4133 bar (raw 0.4148; 22/rev 0.203 bar from 0.81 L/min of flow;
1.98 L/min p2p), spur 0.4088 bar (raw 0.4093; 22/rev 0.074, 44/rev 0.075 bar from 0.31 and
0.62 L/min; 8.89 L/min p2p); with the earlier one 0.4547 / 0.4564 bar (raw 0.4558 / 0.4569).
The spur's larger flow peaks sit at high orders, which the line divides by k; the helical's
delivered 22/rev harmonic is 2.6-3x the spur's (its smaller pressurization pulse adds to the
kinematic 22/rev where the spur's cancels it), so the two peak-to-peaks come out alike. At 726 steps the spur's last revolution still drifts by 9 mbar (raw 0.4114,
periodic part 0.4024 bar), which is what the metric removes.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest

from gearmodel.fluid.parameters import get_fluid
from gearmodel.fluid.static import bulk_modulus
from gearmodel.units import BAR

#: the helical file only in the suite, on half the shipped grid (the spur's run is twice as long;
#: the numbers above were measured on both at 1452 steps)
CASES = ("ref2-helical-rt",)
STEPS = "726"


@pytest.fixture(scope="module")
def runs(simulate_run, repo_root):
    out = {}
    for case in CASES:
        folder = simulate_run(case, repo_root / "campaigns" / "simulations" / f"{case}.yaml",
                              "--steps", STEPS)
        out[case] = (json.loads((folder / "summary.json").read_text()),
                     pd.read_parquet(folder / "timeseries.parquet"))
    return out


def _line_prediction(s, df):
    """The line pressure's peak-to-peak from the outlet flow through ``1 / (j k omega C)``,
    the orders that are multiples of N only."""
    q = df["outlet_flow_m3s"].to_numpy()
    n, z = q.size, s["teeth"]
    omega = s["speed_rpm"] * math.pi / 30.0
    K = float(bulk_modulus(get_fluid(s["fluid"]), s["mean_delivery_pressure_bar"] * BAR))
    C = 10.0 * s["displacement_cc_rev"] * 1e-6 / K
    spec = np.fft.rfft(q)
    k = np.arange(spec.size)
    keep = np.zeros_like(spec)
    pump = (k % z == 0) & (k > 0)
    keep[pump] = spec[pump] / (1j * k[pump] * omega * C)
    return float(np.ptp(np.fft.irfft(keep, n))) / BAR


@pytest.mark.slow
@pytest.mark.parametrize("case", CASES)
def test_the_pressure_ripple_is_the_pumps_periodic_part(runs, case):
    s, df = runs[case]
    assert s["periodic"] and s["circuit"] == "RT"
    p2p = s["pressure_ripple_p2p_bar"]
    # the revolution is periodic: nothing but the pump's pitch-periodic part
    assert s["pressure_ripple_raw_p2p_bar"] == pytest.approx(p2p, rel=1e-2)
    assert abs(s["pressure_drift_bar"]) < 1e-2 * p2p
    assert s["pressure_ripple_residual_rms_bar"] < 1e-2 * p2p
    # the pump's orders through the line's compliance give the metric
    assert _line_prediction(s, df) == pytest.approx(p2p, rel=2e-2)

