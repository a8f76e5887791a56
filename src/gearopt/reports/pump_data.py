"""Reading a pump campaign's run folder (``problem: pump``) for its report: the resolved
campaign, the stage book, the judged designs, the picks and each pick's files. Nothing is
recomputed; a missing or unreadable file becomes a note and an empty table."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from gearopt.inputs.pump import OBJECTIVES, STAGES

__all__ = ["STAGES", "PickFiles", "PumpRun", "load_pump_run"]

#: the boolean columns of the record tables
BOOLEANS = ("kinematic_pick", "feasible", "on_front", "meets_requirements", "fits")


@dataclass
class PickFiles:
    """One pick's row of ``selected.csv`` and the files of ``picks/pick-K/``."""

    label: str
    row: dict
    folder: Path
    requirements: list = field(default_factory=list)
    loads: dict | None = None
    map: pd.DataFrame | None = None
    drawing: dict | None = None
    grooves: dict | None = None        #: the groove campaign's selected.csv row (or None)
    summary: dict = field(default_factory=dict)     #: ``summary.json`` (stage 5's summary)
    groove_dir: Path | None = None


@dataclass
class PumpRun:
    """Everything the report reads from a pump run folder."""

    run_dir: Path
    campaign: dict
    stages: dict
    meta: dict
    evaluations: pd.DataFrame
    selected: pd.DataFrame
    sized: pd.DataFrame
    kin_pareto: pd.DataFrame
    kin_selected: pd.DataFrame
    kin_folder: str | None
    picks: list
    notes: list

    @property
    def duty_points(self):
        return list((self.campaign.get("requirements") or {}).get("duty_points") or [])

    @property
    def limits(self):
        return dict((self.campaign.get("requirements") or {}).get("limits") or {})

    @property
    def teeth(self):
        teeth = set((self.campaign.get("search") or {}).get("teeth") or [])
        for frame in (self.evaluations, self.kin_pareto):
            if "teeth" in frame.columns:
                teeth.update(int(z) for z in frame["teeth"].dropna().unique())
        return sorted(int(z) for z in teeth)

    def result(self, stage):
        """The summary dict ``stages.json`` holds for ``stage`` (empty if not run)."""
        return dict((self.stages.get(stage) or {}).get("result") or {})

    def seconds(self, stage):
        v = (self.stages.get(stage) or {}).get("seconds")
        if v is None:
            v = (self.meta.get("stages") or {}).get(stage)
        return None if v is None else float(v)


def to_bool(series):
    """A column of ``True``/``False`` (strings, numbers or NaN) as booleans (NaN: False)."""
    if series.dtype == bool:
        return series
    return series.astype(str).str.strip().str.lower().isin(("true", "1", "1.0", "yes"))


def read_csv(path, notes, required=True, name=None):
    """``path`` as a frame with its boolean columns as booleans (empty, with a note, when
    missing or unreadable)."""
    path = Path(path)
    name = name or path.name
    if not path.is_file():
        if required:
            notes.append(f"{name} is missing.")
        return pd.DataFrame()
    try:
        frame = pd.read_csv(path)
    except pd.errors.EmptyDataError:
        return pd.DataFrame()
    except (OSError, ValueError) as exc:
        notes.append(f"{name} could not be read ({exc}).")
        return pd.DataFrame()
    for c in BOOLEANS:
        if c in frame.columns:
            frame[c] = to_bool(frame[c])
    return frame


def read_json(path, notes, required=True, name=None):
    """The JSON of ``path`` (``None``, with a note when ``required``, if missing or broken)."""
    path = Path(path)
    name = name or path.name
    if not path.is_file():
        if required:
            notes.append(f"{name} is missing.")
        return None
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        notes.append(f"{name} could not be read ({exc}).")
        return None


def _read_campaign(run_dir, notes):
    import yaml

    path = run_dir / "campaign.yaml"
    if not path.is_file():
        notes.append("campaign.yaml is missing.")
        return {}, ""
    text = path.read_text(encoding="utf-8")
    try:
        data = yaml.safe_load(text) or {}
    except yaml.YAMLError as exc:
        notes.append(f"campaign.yaml could not be read ({exc}).")
        return {}, text
    return (data if isinstance(data, dict) else {}), text


def _groove_dir(folder, label, name):
    """The pick's groove campaign folder: the one ``selected.csv`` or ``summary.json`` names,
    else the newest ``<label>-grooves-*`` with a ``config.json``."""
    if isinstance(name, str) and name and (folder / name).is_dir():
        return folder / name
    found = sorted(p for p in folder.glob(f"{label}-grooves-*") if (p / "config.json").is_file())
    return found[-1] if found else None


def _pick_files(run_dir, row, notes):
    label = str(row.get("label") or "")
    folder = run_dir / "picks" / label
    pf = PickFiles(label=label, row=row, folder=folder)
    rel = f"picks/{label}"
    pf.requirements = read_json(folder / "requirements.json", notes,
                                name=f"{rel}/requirements.json") or []
    pf.loads = read_json(folder / "loads.json", notes, name=f"{rel}/loads.json")
    frame = read_csv(folder / "map" / "map.csv", notes, name=f"{rel}/map/map.csv")
    pf.map = frame if len(frame) else None
    pf.summary = read_json(folder / "summary.json", notes, required=False) or {}
    gdir = _groove_dir(folder, label, row.get("groove_run") or pf.summary.get("groove_run"))
    if gdir is not None:
        pf.groove_dir = gdir
        pf.drawing = read_json(gdir / "drawing.json", notes,
                               name=f"{rel}/{gdir.name}/drawing.json")
        sel = read_csv(gdir / "selected.csv", notes, required=False)
        pf.grooves = sel.iloc[0].to_dict() if len(sel) else None
    else:
        notes.append(f"{label}: no groove campaign folder (picks/{label}/{label}-grooves-*).")
    return pf


def load_pump_run(run_dir):
    """The :class:`PumpRun` of ``run_dir`` (missing files noted in ``notes``)."""
    run_dir = Path(run_dir)
    notes = []
    campaign, text = _read_campaign(run_dir, notes)
    campaign["_text"] = text
    stages = read_json(run_dir / "stages.json", notes) or {}
    meta = read_json(run_dir / "meta.json", notes, required=False) or {}
    if not meta:
        notes.append("meta.json is missing: the run has not finished (or was stopped); the "
                     "report shows the stages done so far.")
    evaluations = read_csv(run_dir / "evaluations.csv", notes, required="picks" in stages)
    selected = read_csv(run_dir / "selected.csv", notes, required="picks" in stages)
    sized = read_csv(run_dir / "sized.csv", notes, required="sizing" in stages)
    kin_folder = (stages.get("kinematic") or {}).get("result", {}).get("folder")
    kin_pareto = kin_selected = pd.DataFrame()
    if kin_folder:
        kin_pareto = read_csv(run_dir / kin_folder / "pareto.csv", notes,
                              name=f"{kin_folder}/pareto.csv")
        kin_selected = read_csv(run_dir / kin_folder / "selected.csv", notes,
                                name=f"{kin_folder}/selected.csv")
    for frame in (evaluations, selected):
        for c in OBJECTIVES:
            if c in frame.columns:
                frame[c] = pd.to_numeric(frame[c], errors="coerce")
    picks = [_pick_files(run_dir, r.to_dict(), notes) for _, r in selected.iterrows()
             if isinstance(r.get("label"), str)]
    return PumpRun(run_dir, campaign, stages, meta, evaluations, selected, sized, kin_pareto,
                   kin_selected, kin_folder, picks, notes)


def finite(v):
    """``float(v)`` when finite, else ``None``."""
    try:
        f = float(v)
    except (TypeError, ValueError):
        return None
    return f if math.isfinite(f) else None


def point_columns(frame, key):
    """``[(i, column), ...]`` of the per-duty-point columns ``key@i`` of ``frame``."""
    out = []
    for c in frame.columns:
        name, _, idx = str(c).partition("@")
        if name == key and idx.isdigit():
            out.append((int(idx), c))
    return sorted(out)
