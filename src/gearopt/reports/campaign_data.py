"""Reading a campaign run folder for its report: campaign, fronts, selections, evaluations."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from gearmodel.design.evaluation import USER_VARIABLES

# --------------------------------------------------------------------------------------
# loading


def _read_campaign(run_dir, notes):
    path = run_dir / "campaign.yaml"
    if not path.exists():
        notes.append("campaign.yaml is missing.")
        return {}
    try:
        import yaml

        data = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
        if not isinstance(data, dict):
            raise ValueError("not a mapping")
        return data
    except Exception as exc:  # a broken campaign file must not stop the report
        notes.append(f"campaign.yaml could not be read ({exc}).")
        return {}


def campaign_teeth(campaign):
    t = campaign.get("teeth")
    try:
        if isinstance(t, dict):
            lo, hi = t.get("from", t.get("from_")), t.get("to")
            return list(range(int(lo), int(hi) + 1))
        if isinstance(t, (list, tuple)):
            return [int(v) for v in t]
        if t is not None:
            return [int(t)]
    except (TypeError, ValueError):
        pass
    return []


def _read_table(path, notes, reader):
    if not path.exists():
        notes.append(f"{path.name} is missing.")
        return pd.DataFrame()
    try:
        return reader(path)
    except Exception as exc:
        notes.append(f"{path.name} could not be read ({exc}).")
        return pd.DataFrame()


def _numeric(df, cols):
    for c in cols:
        if c in df.columns:
            df[c] = pd.to_numeric(df[c], errors="coerce")
    return df


def _with_columns(df, cols):
    extra = [c for c in cols if c not in df.columns]
    return df.reindex(columns=list(df.columns) + extra) if extra else df


def _bool(series):
    if series.dtype == bool:
        return series
    return series.astype(str).str.strip().str.lower().isin(("true", "1", "yes"))


def load_run(run_dir):
    run_dir = Path(run_dir).absolute()        # a colon in a relative name is no URI
    notes = []
    campaign = _read_campaign(run_dir, notes)
    ev = _read_table(run_dir / "evaluations.parquet", notes, pd.read_parquet)
    pareto = _read_table(run_dir / "pareto.csv", notes, pd.read_csv)
    selected = _read_table(run_dir / "selected.csv", notes, pd.read_csv)
    conv = _read_table(run_dir / "convergence.csv", notes, pd.read_csv)
    num = ("teeth", "generation", "of1", "of2", "cv", "contact_ratio", "tip_width",
           "backlash_check", "tip_width_min") + USER_VARIABLES
    # missing columns become empty ones, so that every section can filter on them
    ev = _with_columns(ev, ("teeth", "stage", "generation", "of1", "of2", "feasible") + USER_VARIABLES)
    pareto = _with_columns(pareto, ("front", "teeth", "of1", "of2") + USER_VARIABLES)
    selected = _with_columns(selected, ("teeth",) + USER_VARIABLES + ("of1", "of2"))
    for df in (ev, pareto, selected):
        _numeric(df, num)
    ev = ev[np.isfinite(ev["teeth"].to_numpy(dtype=float))]
    pareto = pareto[np.isfinite(pareto["teeth"].to_numpy(dtype=float))]
    selected = selected[np.isfinite(selected["teeth"].to_numpy(dtype=float))]
    if "feasible" in ev.columns:
        ev["feasible"] = _bool(ev["feasible"])
    if "extreme" in selected.columns:
        selected["extreme"] = _bool(selected["extreme"])
    conv = _with_columns(conv, ("teeth", "generation", "hv"))
    _numeric(conv, ("teeth", "tip_width_min", "island", "generation", "hv", "front_size"))
    conv = conv[np.isfinite(conv["teeth"].to_numpy(dtype=float))]
    return campaign, ev, pareto, selected, conv, notes


def valid_designs(selected):
    """Selected rows with a complete, finite design (others count as 'no design')."""
    design_cols = ("beta",) if "beta" in selected.columns else USER_VARIABLES
    cols = [c for c in ("teeth",) + design_cols if c in selected.columns]
    if len(cols) < 1 + len(design_cols) or selected.empty:
        return selected.iloc[0:0]
    ok = np.all(np.isfinite(selected[cols].to_numpy(dtype=float)), axis=1)
    return selected[ok].sort_values("teeth")


def load_curves(run_dir, notes):
    """The run's ``curves.parquet`` (outlines and flows of the selected designs), or ``None``
    with a note when it is missing (``gearopt report`` writes it for older runs)."""
    path = Path(run_dir) / "curves.parquet"
    if not path.is_file():
        notes.append("curves.parquet is missing: the gear drawings and flows are not shown "
                     "(gearopt report RUN_DIR writes it).")
        return None
    return _read_table(path, notes, pd.read_parquet)


def ranking(frame):
    """The verified rows ranked per operating point by the simulated flow-ripple RMS (1 best),
    beside the kinematic rank by OF1; failed rows last."""
    if frame.empty:
        return frame
    out = frame.copy()
    keys = ["speed_rpm", "delta_p_bar", "circuit"]
    ok = out["status"] == "ok"
    out["simulated_rank"] = np.nan
    out.loc[ok, "simulated_rank"] = out[ok].groupby(keys)["flow_ripple_rms_lpm"].rank()
    if "of1" in out.columns:
        out["kinematic_rank"] = out.groupby(keys)["of1"].rank()
    return out.sort_values(keys + ["simulated_rank"]).reset_index(drop=True)
