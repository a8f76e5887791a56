"""The run folders read back: :func:`load_run` and its result objects (the face is
:mod:`gearopt.api`, which re-exports them).

Every command that writes a folder (``gearopt run`` for a kinematic or a groove campaign,
``gearopt simulate``, ``gearopt ripple``, ``gearopt map``) has a result class here that
reads what the folder holds: the small files (JSON records, the resolved input, the picks) when
the object is made, the large ones (the evaluation log, the time series) on first use. Like
pymoo's ``Result``, an optimisation result has ``X`` (the variables of its front) and ``F``
(the objectives of the same rows).

The module only reads files (pandas, PyYAML and JSON): it imports nothing of :mod:`gearopt`
but its errors, so it sits below every layer.

>>> from gearopt import api
>>> run = api.load_run("runs/quickstart-20261225-030201")     # doctest: +SKIP
>>> run.selected[["teeth", "of1", "of2"]]                     # doctest: +SKIP
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import pandas as pd
import yaml

from gearopt.errors import InputError

__all__ = ["CampaignResult", "GrooveCampaignResult", "MapResult", "PumpCampaignResult",
           "RippleResult", "RunResult", "SimulationFolderResult", "load_run", "run_kind",
           "run_label"]

#: a folder argument: a path as a string or a path object
PathLike = str | os.PathLike[str]
#: a float array (the ``X`` and ``F`` of an optimisation result)
FloatArray = npt.NDArray[np.float64]
#: the files a finished folder of each kind holds
_FILES = {
    "campaign": ("config.json", "meta.json", "pareto.csv", "selected.csv",
                 "evaluations.parquet"),
    "grooves": ("config.json", "meta.json", "front.csv", "selected.csv", "evaluations.parquet"),
    "simulation": ("summary.json", "simulation.yaml", "timeseries.parquet", "history.csv"),
    "ripple": ("summary.json", "harmonics.csv", "series.parquet"),
    "map": ("map.json", "map.csv"),
    "pump": ("config.json", "meta.json", "stages.json", "selected.csv", "evaluations.csv"),
}
#: how messages name a folder of each kind
_LABELS = {"campaign": "campaign", "grooves": "groove campaign", "simulation": "simulation",
           "ripple": "ripple", "map": "map", "pump": "pump campaign"}


def _json(path: Path) -> dict[str, Any]:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, ValueError) as exc:
        raise InputError(f"{path}: not valid JSON ({str(exc).splitlines()[0]})") from None
    if not isinstance(data, dict):
        raise InputError(f"{path}: expected a JSON object")
    return data


def _yaml(path: Path) -> dict[str, Any]:
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, yaml.YAMLError) as exc:
        raise InputError(f"{path}: not valid YAML ({str(exc).splitlines()[0]})") from None
    return data if isinstance(data, dict) else {}


def _csv(path: Path) -> pd.DataFrame:
    """The frame of a CSV file; an empty file (a campaign without a pick) is an empty frame."""
    if path.stat().st_size <= 1:
        return pd.DataFrame()
    frame: pd.DataFrame = pd.read_csv(path)
    return frame


def _parquet(path: Path) -> pd.DataFrame:
    frame: pd.DataFrame = pd.read_parquet(path)
    return frame


class RunResult:
    """What every run folder gives: ``folder``, ``kind`` (``"campaign"``, ``"grooves"``,
    ``"pump"``, ``"simulation"``, ``"ripple"`` or ``"map"``), ``meta`` (the folder's JSON record:
    ``meta.json``, ``summary.json`` or ``map.json``) and ``inputs`` (the resolved input the
    run used, as plain data; ``None`` where the folder keeps none, a ripple folder)."""

    __slots__ = ("_cache", "folder", "inputs", "meta")
    kind = "run"

    def __init__(self, folder: PathLike) -> None:
        """Read ``folder``; a file its kind needs that is missing is an :class:`InputError`."""
        self.folder = Path(folder)
        for name in _FILES.get(self.kind, ()):
            if not (self.folder / name).is_file():
                raise InputError(f"{self.folder}: not a finished {_LABELS[self.kind]} folder "
                                 f"({name} missing)")
        self._cache: dict[str, Any] = {}
        self.meta: dict[str, Any] = {}
        self.inputs: dict[str, Any] | None = None
        self._read()

    def _read(self) -> None:
        """Read the small files of the folder into ``meta`` and ``inputs``."""

    def _frame(self, name: str) -> pd.DataFrame:
        """The frame of the folder's file ``name`` (CSV or Parquet), read once."""
        if name not in self._cache:
            path = self.folder / name
            self._cache[name] = _parquet(path) if name.endswith(".parquet") else _csv(path)
        frame: pd.DataFrame = self._cache[name]
        return frame

    def __repr__(self) -> str:
        return f"{type(self).__name__}({str(self.folder)!r})"


class CampaignResult(RunResult):
    """A kinematic campaign's run folder (``gearopt run`` / :func:`gearopt.api.run_campaign`).

    ``selected`` the MCDM pick per tooth count (``selected.csv``), ``pareto`` every front
    (``pareto.csv``: ``front = teeth`` per tooth count, ``global`` across them, and
    ``nominal`` for a robust campaign), ``front`` the global front alone (for a sweep of
    tip widths one global front per ``tip_width_min``), ``global_picks`` the MCDM pick of each
    global front (``meta.json``), ``evaluations`` every evaluated design
    (``evaluations.parquet``, read on first use), ``convergence`` the hypervolume per
    generation, ``verified`` the ``verified.csv`` of ``gearopt verify`` (``None`` before);
    ``inputs`` the resolved campaign, ``hash`` its configuration hash. ``X`` and ``F`` are the
    global front's ``variables`` (tooth count first) and ``(of1, of2)``, as numpy arrays.
    """

    __slots__ = ("hash",)
    kind = "campaign"

    def _read(self) -> None:
        config = _json(self.folder / "config.json")
        self.inputs = dict(config.get("resolved") or {})
        self.hash: str = str(config.get("hash", ""))
        self.meta = _json(self.folder / "meta.json")

    @property
    def selected(self) -> pd.DataFrame:
        """The MCDM pick per tooth count (``selected.csv``)."""
        return self._frame("selected.csv")

    @property
    def pareto(self) -> pd.DataFrame:
        """Every front (``pareto.csv``), the ``front`` column telling them apart."""
        return self._frame("pareto.csv")

    @property
    def front(self) -> pd.DataFrame:
        """The global front: the rows of ``pareto`` with ``front == "global"``."""
        p = self.pareto
        return p[p["front"] == "global"].reset_index(drop=True)

    @property
    def global_picks(self) -> pd.DataFrame:
        """The MCDM pick of each global front (``meta.json``'s ``selected_global``)."""
        return pd.DataFrame(self.meta.get("selected_global") or [])

    @property
    def evaluations(self) -> pd.DataFrame:
        """Every evaluated design, Sobol and NSGA-II (``evaluations.parquet``)."""
        return self._frame("evaluations.parquet")

    @property
    def convergence(self) -> pd.DataFrame:
        """Hypervolume per generation, island and tooth count (``convergence.csv``)."""
        return self._frame("convergence.csv")

    @property
    def verified(self) -> pd.DataFrame | None:
        """The simulated check of the picks (``verified.csv``), ``None`` without one."""
        return self._frame("verified.csv") if (self.folder / "verified.csv").is_file() else None

    @property
    def variables(self) -> list[str]:
        """The columns of ``X``: ``teeth`` and the design variables of the family."""
        cols = list(self.pareto.columns)
        return ["teeth", *cols[cols.index("of2") + 1:cols.index("tip_width_min")]]

    @property
    def X(self) -> FloatArray:
        """The global front's variables, one row per design (columns ``variables``)."""
        return np.asarray(self.front[self.variables], dtype=np.float64)

    @property
    def F(self) -> FloatArray:
        """The global front's objectives ``(of1, of2)``, the rows of ``X``."""
        return np.asarray(self.front[["of1", "of2"]], dtype=np.float64)

    def __repr__(self) -> str:
        return (f"CampaignResult({str(self.folder)!r}: {len(self.selected)} picks, "
                f"a global front of {len(self.front)})")


class _SearchRunResult(RunResult):
    """A campaign run folder with ``config.json`` (``inputs``: the resolved campaign),
    ``meta.json``, ``selected.csv`` (``selected``) and ``front.csv`` (``front``): a groove
    or a pump campaign's."""

    __slots__ = ()

    def _read(self) -> None:
        self.inputs = dict(_json(self.folder / "config.json").get("resolved") or {})
        self.meta = _json(self.folder / "meta.json")

    @property
    def selected(self) -> pd.DataFrame:
        """The picks (``selected.csv``; empty when nothing was feasible)."""
        return self._frame("selected.csv")

    @property
    def front(self) -> pd.DataFrame:
        """The front of the search (``front.csv``)."""
        return self._frame("front.csv")


class GrooveCampaignResult(_SearchRunResult):
    """A groove campaign's run folder (``problem: grooves``).

    ``selected`` the pick and the next front layouts re-simulated on the full grid
    (``selected.csv``; empty when no candidate was feasible), ``front`` the front
    (``front.csv``), ``evaluations`` every candidate (``evaluations.parquet``), ``baseline`` the
    baseline layout's full-grid summary per operating point, ``series`` the outlet flow and
    tooth-space pressure of the baseline and the picks (``series/*.parquet`` by name);
    ``inputs`` the resolved campaign (with ``simulation_input``, the simulation file). ``X`` and
    ``F`` are the front's ``variables`` (mm) and ``objectives`` (the summary keys).
    """

    __slots__ = ()
    kind = "grooves"


    @property
    def evaluations(self) -> pd.DataFrame:
        """Every candidate: variables, status and reason, summary keys."""
        return self._frame("evaluations.parquet")

    @property
    def baseline(self) -> pd.DataFrame:
        """The baseline layout's full-grid summary, one row per operating point."""
        return pd.DataFrame(self.meta.get("baseline_full") or [])

    @property
    def series(self) -> dict[str, pd.DataFrame]:
        """The time series of the baseline and the picks, by file name (``selected-0-0``)."""
        files = sorted((self.folder / "series").glob("*.parquet"))
        return {f.stem: self._frame(f"series/{f.name}") for f in files}

    @property
    def variables(self) -> list[str]:
        """The columns of ``X``: the groove variables in mm (deg for a notch length)."""
        return list(self.meta.get("bounds_mm") or {})

    @property
    def objectives(self) -> list[str]:
        """The columns of ``F``: the summary keys of the objectives."""
        return [str(k) for k in self.meta.get("objectives") or []]

    @property
    def X(self) -> FloatArray:
        """The front's variables, one row per layout (columns ``variables``)."""
        return np.asarray(self.front[self.variables], dtype=np.float64)

    @property
    def F(self) -> FloatArray:
        """The front's objective values (columns ``objectives``)."""
        return np.asarray(self.front[self.objectives], dtype=np.float64)


class SimulationFolderResult(RunResult):
    """A ``gearopt simulate`` folder: ``summary`` (``summary.json``, also ``meta``),
    ``inputs`` (``simulation.yaml``: rerunning it repeats the run), ``timeseries`` (the last
    revolution, ``timeseries.parquet``), ``forces`` (``forces.parquet``, ``None`` without
    one), ``history`` (per revolution, ``history.csv``), and the files to pass back:
    ``geometry_file`` (``geometry.npz``: ``simulate_design(..., geometry=...)`` skips the
    chamber model), ``films_file`` (``films.npz`` of a Reynolds-film run, else ``None``)."""

    __slots__ = ()
    kind = "simulation"

    def _read(self) -> None:
        self.meta = _json(self.folder / "summary.json")
        self.inputs = _yaml(self.folder / "simulation.yaml")

    @property
    def summary(self) -> dict[str, Any]:
        """The run's summary (``summary.json``)."""
        return self.meta

    @property
    def timeseries(self) -> pd.DataFrame:
        """The last revolution: SI columns, ``phi_deg`` and the ``*_lpm``, ``*_bar`` ones."""
        return self._frame("timeseries.parquet")

    @property
    def forces(self) -> pd.DataFrame | None:
        """Per sample the gears' forces and moments and the bearing loads."""
        return self._frame("forces.parquet") if (self.folder / "forces.parquet").is_file() else None

    @property
    def history(self) -> pd.DataFrame:
        """One row per revolution (pressure change, mean flow, mass balance, ODE counts)."""
        return self._frame("history.csv")

    @property
    def geometry_file(self) -> Path | None:
        """``geometry.npz``, the chamber geometry table of the run."""
        path = self.folder / "geometry.npz"
        return path if path.is_file() else None

    @property
    def films_file(self) -> Path | None:
        """``films.npz`` of a run with the lateral Reynolds films."""
        path = self.folder / "films.npz"
        return path if path.is_file() else None


class RippleResult(RunResult):
    """A ``gearopt ripple`` folder: ``summary`` (``summary.json``, also ``meta``),
    ``harmonics`` (per harmonic of the pitch frequency, ``harmonics.csv``) and ``series``
    (one revolution of S1, S2 and the total, ``series.parquet``). The folder keeps no input
    file (``inputs`` is ``None``); ``summary`` names the design and the operating point."""

    __slots__ = ()
    kind = "ripple"

    def _read(self) -> None:
        self.meta = _json(self.folder / "summary.json")

    @property
    def summary(self) -> dict[str, Any]:
        """The model's record (``summary.json``: time constants, phase delay, ripple)."""
        return self.meta

    @property
    def harmonics(self) -> pd.DataFrame:
        """Amplitude and phase of S1, S2 and the total and the load impedance per harmonic."""
        return self._frame("harmonics.csv")

    @property
    def series(self) -> pd.DataFrame:
        """One revolution on uniform angles: the sources in m^3/s and L/min."""
        return self._frame("series.parquet")


class MapResult(RunResult):
    """A ``gearopt map`` folder: ``points`` (``map.csv``, one row per operating point with its
    status and the summary keys), ``meta`` (``map.json``: the grid and the timings),
    ``inputs`` (the resolved simulation of every point), ``speeds_rpm``, ``pressures_bar``
    (the grid) and ``geometry_file`` (the shared ``geometry.npz``)."""

    __slots__ = ()
    kind = "map"

    def _read(self) -> None:
        self.meta = _json(self.folder / "map.json")
        spec = self.meta.get("spec") or {}
        self.inputs = dict(spec.get("input") or {})

    @property
    def points(self) -> pd.DataFrame:
        """One row per point of the grid (``map.csv``)."""
        return self._frame("map.csv")

    @property
    def speeds_rpm(self) -> list[float]:
        """The speeds of the grid [rpm]."""
        return [float(v) for v in (self.meta.get("spec") or {}).get("speeds_rpm", [])]

    @property
    def pressures_bar(self) -> list[float]:
        """The pressure rises of the grid [bar]."""
        return [float(v) for v in (self.meta.get("spec") or {}).get("pressures_bar", [])]

    @property
    def geometry_file(self) -> Path | None:
        """``geometry.npz``, the chamber geometry table every point used."""
        path = self.folder / "geometry.npz"
        return path if path.is_file() else None


class PumpCampaignResult(_SearchRunResult):
    """A pump campaign's run folder (``problem: pump``, :mod:`gearopt.campaign.pump`).

    ``selected`` the picks with their requirement checks, grooves, loads and map
    (``selected.csv``), ``evaluations`` every judged design of stages 3 and 4 with its
    simulated objectives, margins and duty-point metrics (``evaluations.csv``), ``front`` the
    simulated front (``front.csv``), ``sized`` the kinematic fronts sized to the displacement
    (``sized.csv``), ``stages`` the stage split and summaries (``stages.json``), ``kinematic``
    the stage-1 campaign (a :class:`CampaignResult`) and ``requirements`` the requirement
    checks of each pick (``picks/pick-K/requirements.json``).
    """

    __slots__ = ()
    kind = "pump"


    @property
    def evaluations(self) -> pd.DataFrame:
        """Every judged design (``evaluations.csv``)."""
        return self._frame("evaluations.csv")

    @property
    def sized(self) -> pd.DataFrame:
        """The kinematic fronts and picks sized to the displacement (``sized.csv``)."""
        return self._frame("sized.csv")

    @property
    def stages(self) -> dict[str, Any]:
        """Seconds and summary of each stage (``stages.json``)."""
        return _json(self.folder / "stages.json")

    @property
    def kinematic(self) -> CampaignResult:
        """The stage-1 kinematic campaign."""
        return CampaignResult(self.folder / str(self.stages["kinematic"]["result"]["folder"]))

    @property
    def requirements(self) -> list[list[dict[str, Any]]]:
        """Per pick, the check of every requirement (limit, value, met, by how much)."""
        out: list[list[dict[str, Any]]] = []
        for k in range(len(self.selected)):
            data = json.loads((self.folder / "picks" / f"pick-{k}" / "requirements.json")
                              .read_text(encoding="utf-8"))
            out.append(list(data))
        return out


def run_kind(folder: Path) -> str:
    """The kind of a run folder (``"campaign"``, ``"grooves"``, ``"pump"``, ``"simulation"``,
    ``"ripple"``, ``"map"``) from the files it holds; :class:`InputError` for any other."""
    return _kind(Path(folder))


def run_label(kind: str) -> str:
    """How messages name a folder of ``kind`` (``"groove campaign"``)."""
    return _LABELS.get(kind, kind)


def _kind(folder: Path) -> str:
    """The kind of a run folder, from the files it holds."""
    if (folder / "config.json").is_file():
        resolved = _json(folder / "config.json").get("resolved") or {}
        if resolved.get("problem") == "grooves":
            return "grooves"
        if resolved.get("problem") == "pump":
            if not (folder / "meta.json").is_file():
                raise InputError(f"{folder}: an unfinished pump campaign run (meta.json "
                                 "missing); finish it with api.run_campaign(CAMPAIGN, "
                                 "resume=FOLDER)")
            return "pump"
        if not (folder / "pareto.csv").is_file():
            raise InputError(f"{folder}: an unfinished campaign run (pareto.csv missing); "
                             "finish it with api.run_campaign(CAMPAIGN, resume=FOLDER)")
        return "campaign"
    if (folder / "map.json").is_file():
        return "map"
    if (folder / "summary.json").is_file():
        if (folder / "harmonics.csv").is_file():
            return "ripple"
        if (folder / "timeseries.parquet").is_file():
            return "simulation"
    raise InputError(f"{folder}: not a run folder (allowed: the folder of a campaign, a groove "
                     "campaign, a pump campaign, a simulation, a ripple model or an operating "
                     "map)")


_RESULTS: dict[str, type[RunResult]] = {
    "campaign": CampaignResult, "grooves": GrooveCampaignResult,
    "simulation": SimulationFolderResult, "ripple": RippleResult, "map": MapResult,
    "pump": PumpCampaignResult}


def load_run(folder: PathLike) -> RunResult:
    """The result object of a run folder, whatever wrote it.

    Parameters
    ----------
    folder : str or os.PathLike
        The folder of a kinematic campaign (what :func:`gearopt.api.run_campaign` returns), a
        groove campaign, a simulation (``gearopt simulate --out``), a ripple model or an
        operating map (:func:`gearopt.api.map_design`).

    Returns
    -------
    RunResult
        A :class:`CampaignResult`, :class:`GrooveCampaignResult`,
        :class:`PumpCampaignResult`, :class:`SimulationFolderResult`, :class:`RippleResult` or :class:`MapResult`; each has
        ``folder``, ``kind``, ``meta`` and ``inputs``, and the frames of its files.

    Raises
    ------
    gearopt.errors.InputError
        A missing folder, one that no command wrote, or an unfinished one.

    Examples
    --------
    >>> from gearopt import api
    >>> run = api.load_run(api.run_campaign("campaigns/quickstart.yaml"))  # doctest: +SKIP
    >>> run.selected[["teeth", "of1", "of2"]]        # selected.csv         # doctest: +SKIP
    >>> run.front                                    # the global front     # doctest: +SKIP
    >>> run.X.shape, run.F.shape                     # (n, 8), (n, 2)       # doctest: +SKIP
    >>> sim = api.load_run("runs/ref2")              # gearopt simulate ... --out runs/ref2
    ...                                              # doctest: +SKIP
    >>> sim.summary["volumetric_efficiency"], sim.timeseries["outlet_flow_lpm"]  # doctest: +SKIP
    """
    path = Path(folder)
    if not path.is_dir():
        raise InputError(f"{path}: no such run folder")
    return _RESULTS[_kind(path)](path.absolute())     # a colon in a relative name is no URI
