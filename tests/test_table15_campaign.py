"""The shipped table15 campaign reaches the Table 15 designs, reproducibly (slow: ~3 min)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from gearopt.campaign import load_campaign
from gearopt.runner import run_campaign

ROOT = Path(__file__).resolve().parents[1]

# Table 15 of the dissertation: OF1 [%] and OF2 of the selected design per tooth count
TABLE15 = {12: (2.8838, 20.8013), 13: (2.6256, 21.7377), 14: (2.3894, 22.4247),
           15: (2.1973, 23.2583), 16: (2.0268, 23.993), 17: (1.8801, 24.7453),
           18: (1.7445, 25.3673), 19: (1.6393, 26.3182)}
#: a front design counts when it is within 0.5 % of the Table 15 design on both objectives
#: or better (the Table 15 designs are themselves numerical optima, Section 8.1.3)
TOL = 0.005


@pytest.mark.slow
def test_table15_front_reaches_table15_and_is_reproducible(tmp_path):
    c = load_campaign(ROOT / "campaigns" / "table15_asymmetric.yaml")
    a = run_campaign(c, out_dir=tmp_path, n_jobs=2, verbose=False, report=False)
    front = pd.read_csv(a / "pareto.csv")
    front = front[front.front == "teeth"]
    misses = {}
    for z, (of1, of2) in TABLE15.items():
        f = front[front.teeth == z]
        hit = (100 * f.of1 <= of1 * (1 + TOL)) & (f.of2 <= of2 * (1 + TOL))
        if not hit.any():
            misses[z] = (100 * f.of1.min(), f.of2.min())
    assert not misses, f"no front design within {TOL:.1%} of Table 15 for {misses}"
    b = run_campaign(c, out_dir=tmp_path, n_jobs=1, verbose=False, report=False)
    assert (a / "pareto.csv").read_bytes() == (b / "pareto.csv").read_bytes()
