"""Curves of the selected designs of a campaign run: the pair outlines meshing at their
centre distance and the kinematic flow over one pitch.

They are computed once, after the run, and stored in ``curves.parquet`` of the run folder, so
that the report reads results and never recomputes physics. Long format, module units and
radians: one row per point with ``teeth``, ``curve`` (``gear1``, ``gear2``: outline points;
``flow``: ``x`` the gear rotation [rad] and ``y`` = Q/(m^2 b omega)), ``x``, ``y`` and the
per-design columns ``center_distance``, ``pitch_radius``, ``outer_radius``, ``mean_flow``
and ``dual_flank_exists``; a design whose curves cannot be built has one row with ``curve =
"error"`` and the reason in ``error``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from gearmodel import GearPair
from gearmodel.meshing.contact import dual_flank_pitch_radius
from gearmodel.profiles import cosine
from gearmodel.profiles.involute import addendum_radius
from gearmodel.profiles.outline import pair_outline
from gearopt.reports.campaign_data import valid_designs
from gearopt.services.geometry import analytic_flow
from gearopt.storage.atomic import atomic_path

CURVES_NAME = "curves.parquet"
_COLUMNS = ("teeth", "curve", "x", "y", "center_distance", "pitch_radius", "outer_radius",
            "mean_flow", "dual_flank_exists", "error")


def _involute_curves(row):
    z = int(row["teeth"])
    x, ha, hb = float(row["x"]), float(row["ha"]), float(row["hb"])
    ad, ac = math.radians(float(row["alpha_d_deg"])), math.radians(float(row["alpha_c_deg"]))
    rd, rc = float(row["rho_d"]), float(row["rho_c"])
    rw, exists, _ = dual_flank_pitch_radius(z, x, ad, ac)
    rw = float(rw)
    ra = float(addendum_radius(z, x, ha))
    g1, g2 = pair_outline(z, x, ha, hb, ad, ac, rd, rc, center_distance=2.0 * rw)
    q_mean, _, ang, q = analytic_flow(GearPair(z, x, ha, hb, ad, ac, rd, rc), 2.0 * rw,
                                      single=False, n=400)
    info = dict(center_distance=2.0 * rw, pitch_radius=rw, outer_radius=ra, mean_flow=q_mean,
                dual_flank_exists=bool(exists))
    return [("gear1", g1), ("gear2", g2), ("flow", np.column_stack([ang, q]))], info


def _cosine_curves(row):
    z, beta = int(row["teeth"]), float(row["beta"])
    g = cosine.gear_points(z, beta)
    c, s = np.cos(np.pi + np.pi / z), np.sin(np.pi + np.pi / z)
    g2 = np.column_stack([c * g[:, 0] - s * g[:, 1] + z, s * g[:, 0] + c * g[:, 1]])
    ang, q = cosine.flow_over_pitch(z, beta)
    ang, q = np.ravel(ang), np.ravel(q)
    info = dict(center_distance=float(z), pitch_radius=z / 2.0, outer_radius=z / 2.0 + beta,
                mean_flow=float(np.mean(q)), dual_flank_exists=True)
    return [("gear1", g), ("gear2", g2), ("flow", np.column_stack([ang, q]))], info


def design_curves(selected):
    """The curves of every selected design (rows of ``selected.csv``) as one DataFrame."""
    import pandas as pd

    frames = []
    for _, row in selected.iterrows():
        build = _cosine_curves if "beta" in selected.columns else _involute_curves
        try:
            curves, info = build(row)
        except Exception as exc:            # a drawing, not a result: keep the reason
            frames.append(pd.DataFrame([{"teeth": int(row["teeth"]), "curve": "error",
                                         "error": f"{type(exc).__name__}: {exc}"}]))
            continue
        for name, pts in curves:
            df = pd.DataFrame({"x": pts[:, 0], "y": pts[:, 1]})
            df.insert(0, "curve", name)
            df.insert(0, "teeth", int(row["teeth"]))
            for k, v in info.items():
                df[k] = v
            df["error"] = ""
            frames.append(df)
    if not frames:
        return pd.DataFrame(columns=list(_COLUMNS))
    return pd.concat(frames, ignore_index=True).reindex(columns=list(_COLUMNS))


def write_curves(run_dir):
    """Compute the curves of ``run_dir/selected.csv`` and write ``curves.parquet`` atomically."""
    import pandas as pd

    run_dir = Path(run_dir)
    selected = pd.read_csv(run_dir / "selected.csv")
    df = design_curves(valid_designs(selected))
    with atomic_path(run_dir / CURVES_NAME) as tmp:
        df.to_parquet(tmp, index=False)
    return run_dir / CURVES_NAME


def ensure_curves(run_dir):
    """``curves.parquet`` of a run folder, written first if an older run lacks it."""
    path = Path(run_dir) / CURVES_NAME
    if not path.is_file() and (Path(run_dir) / "selected.csv").is_file():
        write_curves(run_dir)
    return path
