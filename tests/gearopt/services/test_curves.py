"""``gearopt.services.curves.design_curves``: the stored curves of selected designs (the pair
meshing at its centre distance and the flow over one pitch), module units.

Independent references: Gear 1 (Table 18: r_a = 8.2, r_r = 5.74, r'_p = 7 module units; the
closed-form mean flow of Eq 126 and peak-to-peak (pi K)^2/4 of Eq 127); the cosine pair's tip
radius N/2 + beta and its Gauss-Legendre mean flow; meshing gears touch without overlapping.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from shapely.geometry import Polygon

from gearmodel.profiles.cosine import flow_statistics_quadrature
from gearopt.services.curves import design_curves

GEAR1 = {"teeth": 14, "x": 0.0, "ha": 1.2, "hb": 1.26, "alpha_d_deg": 20.0, "alpha_c_deg": 20.0,
         "rho_d": 0.16, "rho_c": 0.16}
COLUMNS = ["teeth", "curve", "x", "y", "center_distance", "pitch_radius", "outer_radius",
           "mean_flow", "dual_flank_exists", "error"]


def _pts(df, curve):
    return df.loc[df["curve"] == curve, ["x", "y"]].to_numpy()


def _mesh_checks(df, a, r_min, r_max):
    g1, g2 = _pts(df, "gear1"), _pts(df, "gear2")
    r1 = np.hypot(g1[:, 0], g1[:, 1])
    r2 = np.hypot(g2[:, 0] - a, g2[:, 1])                  # the second gear turns about (a, 0)
    for r in (r1, r2):
        assert r.min() == pytest.approx(r_min, abs=1e-6)
        assert r.max() == pytest.approx(r_max, abs=1e-6)
    p1, p2 = Polygon(g1), Polygon(g2)
    assert p1.is_valid and p2.is_valid
    assert p1.area == pytest.approx(p2.area, rel=1e-12)    # identical gears
    assert p1.intersection(p2).area < 1e-6 * p1.area       # in mesh, no overlap ...
    assert p1.distance(p2) < 1e-3                          # ... and in contact


def test_involute_pair_and_flow_of_gear1():
    df = design_curves(pd.DataFrame([GEAR1]))
    assert list(df.columns) == COLUMNS
    assert set(df["curve"]) == {"gear1", "gear2", "flow"}
    row = df.iloc[0]
    assert row["center_distance"] == pytest.approx(14.0, abs=1e-12)
    assert row["pitch_radius"] == pytest.approx(7.0, abs=1e-12)
    assert row["outer_radius"] == pytest.approx(8.2, abs=1e-12)
    assert bool(row["dual_flank_exists"]) and row["error"] == ""
    pk = math.pi * math.cos(math.radians(20)) / 2
    q = 8.2 ** 2 - 7.0 ** 2 - pk ** 2 / 12
    assert row["mean_flow"] == pytest.approx(q, rel=1e-12)
    flow = _pts(df, "flow")
    assert len(flow) == 400 and flow[0, 0] == 0.0 and flow[-1, 0] < 2 * math.pi / 14
    assert flow[:, 1].mean() == pytest.approx(q, rel=1e-5)
    assert np.ptp(flow[:, 1]) == pytest.approx(pk ** 2 / 4, rel=1e-4)
    _mesh_checks(df, 14.0, 5.74, 8.2)


def test_cosine_pair_and_flow():
    z, beta = 10, 1.1
    df = design_curves(pd.DataFrame([{"teeth": z, "beta": beta}]))
    row = df.iloc[0]
    assert (row["center_distance"], row["pitch_radius"]) == (10.0, 5.0)
    assert row["outer_radius"] == pytest.approx(z / 2 + beta, rel=1e-15)
    mean, delta, _ = flow_statistics_quadrature(z, beta)
    assert row["mean_flow"] == pytest.approx(float(mean), rel=1e-6)
    assert np.ptp(_pts(df, "flow")[:, 1]) == pytest.approx(float(delta), rel=1e-6)
    _mesh_checks(df, 10.0, z / 2 - beta, z / 2 + beta)


def test_a_design_that_cannot_be_drawn_is_one_error_row():
    df = design_curves(pd.DataFrame([dict(GEAR1, teeth=12, ha=float("nan")), GEAR1]))
    err = df[df["curve"] == "error"]
    assert len(err) == 1 and err.iloc[0]["teeth"] == 12 and err.iloc[0]["error"]
    assert set(df.loc[df["teeth"] == 14, "curve"]) == {"gear1", "gear2", "flow"}


def test_no_design_gives_the_empty_frame():
    df = design_curves(pd.DataFrame(columns=list(GEAR1)))
    assert df.empty and list(df.columns) == COLUMNS
