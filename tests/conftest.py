"""Shared fixtures: the repository root, shipped design data and an in-process ``gearopt``."""

from __future__ import annotations

import contextlib
import copy
import io
from importlib import resources
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def repo_root():
    """The repository folder (``campaigns/``, ``benchmarks/``, ``src/``)."""
    return ROOT


@pytest.fixture(scope="session")
def design_data():
    """``design_data(name)``: the mapping of a shipped design file (``gearopt designs``)."""

    def load(name):
        ref = resources.files("gearmodel") / "data" / "designs" / f"{name}.yaml"
        return yaml.safe_load(ref.read_text(encoding="utf-8"))

    return load


@pytest.fixture(scope="session")
def gearopt_cli():
    """``gearopt_cli(*argv)``: ``(status, stdout, stderr)`` of ``gearopt`` run in-process."""
    from gearopt.cli.main import main

    def run(*argv):
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = main([str(a) for a in argv])
        return code, out.getvalue(), err.getvalue()

    return run


@pytest.fixture(scope="session")
def simulate_run(tmp_path_factory, gearopt_cli):
    """``simulate_run(name, *argv)``: the new folder of a ``gearopt simulate *argv`` that must
    succeed (its stderr is the failure message otherwise)."""

    def run(name, *argv):
        out = tmp_path_factory.mktemp(name) / "run"
        code, _, stderr = gearopt_cli("simulate", *argv, "--out", out)
        assert code == 0, stderr
        return out

    return run


@pytest.fixture(scope="session")
def simulation_file():
    """``simulation_file(folder, shipped, steps, **sections)``: a shipped simulation file
    (``campaigns/simulations/<shipped>.yaml``) on ``steps`` geometry steps with sections merged
    in, written to ``folder/sim.yaml``; returns its path."""
    root = Path(__file__).resolve().parents[1] / "campaigns" / "simulations"

    def write(folder, shipped, steps, **sections):
        d = yaml.safe_load((root / f"{shipped}.yaml").read_text())
        d["geometry"] = {**(d.get("geometry") or {}), "steps": steps}
        for key, value in sections.items():
            d[key] = {**(d.get(key) or {}), **value} if isinstance(value, dict) else value
        f = Path(folder) / "sim.yaml"
        f.write_text(yaml.safe_dump(d, sort_keys=False))
        return str(f)

    return write


CHROMIUM_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update",
                  "--disable-sync", "--hide-scrollbars", "--enable-logging=stderr", "--v=0")


@pytest.fixture(scope="session")
def chromium(tmp_path_factory):
    """``chromium(html, screenshot=None)``: ``(dom, console)`` of a page after its scripts ran.

    ``dom`` is the serialized DOM (plotly has drawn its figures into it), ``console`` the
    list of console messages. Debian's ``chromium`` (installed by ``.ci/run``); without it
    the browser checks are skipped locally and fail in CI.
    """
    import os
    import shutil
    import subprocess

    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        if os.environ.get("CI"):
            pytest.fail("chromium is not installed (.ci/run installs Debian's package)")
        pytest.skip("chromium is not installed (apt-get install chromium)")
    profile = tmp_path_factory.mktemp("chromium-profile")

    def run(html, screenshot=None, size=(1400, 2400)):
        url = Path(html).resolve().as_uri()
        args = [exe, *CHROMIUM_FLAGS, f"--user-data-dir={profile}", "--virtual-time-budget=20000"]
        if screenshot is None:
            args += ["--dump-dom", url]
        else:
            args += [f"--screenshot={screenshot}", f"--window-size={size[0]},{size[1]}", url]
        p = subprocess.run(args, capture_output=True, text=True, timeout=180)
        console = [line.split("] ", 1)[-1] for line in p.stderr.splitlines() if ":CONSOLE" in line]
        return p.stdout, console

    return run


def pytest_collection_modifyitems(config, items):
    """The whole-campaign tests (tests/integration, the longest: table15 runs its campaign three
    times, about 12 minutes) first, so that the two xdist workers of ``.ci/run`` do not wait
    for it at the end of the slow suite; the order is otherwise unchanged."""
    items.sort(key=lambda item: not item.nodeid.startswith("tests/integration/"))


#: a pump campaign small enough for the slow suite (two tooth counts, tiny budgets, 220 steps)
TINY_PUMP = {
    "name": "tiny", "problem": "pump",
    "requirements": {"displacement_cc": 20,
                     "duty_points": [{"speed_rpm": 1500, "delta_p_bar": 200, "weight": 0.6},
                                     {"speed_rpm": 2500, "delta_p_bar": 100, "weight": 0.4}],
                     "limits": {"min_volumetric_efficiency": 0.7, "min_tip_land_mm": 0.1,
                                "module_mm": [2.0, 4.0], "face_width_mm": [10, 40],
                                "max_outer_diameter_mm": 60}},
    "search": {"teeth": [12, 13],
               "kinematic": {"sobol_designs": 1024, "pop_size": 12, "generations": 5,
                             "islands": 1},
               "rerank": {"per_teeth": 2}, "simulated": {"pop_size": 4, "generations": 1},
               "steps": 220, "picks": 1, "grooves": {"initial": 2, "pop_size": 2, "generations": 0},
               "map": {"speeds_rpm": [1500, 2500], "pressures_bar": [200]}},
    "n_jobs": 2}


@pytest.fixture(scope="session")
def tiny_pump_spec():
    """A copy of :data:`TINY_PUMP` (the campaign's mapping)."""
    return copy.deepcopy(TINY_PUMP)


@pytest.fixture(scope="session")
def tiny_pump(tmp_path_factory, gearopt_cli):
    """``(spec, run_dir)``: :data:`TINY_PUMP` and its run folder, made once by ``gearopt run``
    (about two minutes; the modules that use it share an xdist group)."""
    root = tmp_path_factory.mktemp("tiny-pump")
    (root / "tiny.yaml").write_text(yaml.safe_dump(TINY_PUMP))
    code, _, err = gearopt_cli("run", root / "tiny.yaml", "--out", root / "runs", "--quiet")
    assert code == 0, err
    (folder,) = [p for p in (root / "runs").iterdir() if p.is_dir()]
    return TINY_PUMP, folder


class GrooveSurrogate:
    """Closed-form stand-in for :func:`gearopt.services.grooves.simulate_point` in a groove
    campaign, counting its calls: the "ripple" is the distance of the delivery groove's mean
    opening from a target, the "peak pressure" grows as the opening shrinks; ``fail_after``
    calls it raises ``KeyboardInterrupt`` (a killed run), every ``fail_every``-th a
    ``SolverError`` (a failed simulation)."""

    def __init__(self, fail_after=None, fail_every=None):
        self.calls = 0
        self.fail_after = fail_after
        self.fail_every = fail_every

    def __call__(self, prep, table, openings, initial_state=None):
        self.calls += 1
        if self.fail_after is not None and self.calls > self.fail_after:
            raise KeyboardInterrupt("killed")
        hg = openings["HG1"].mean() * 1e6            # mm^2
        lg = openings["LG1"].mean() * 1e6
        if self.fail_every and self.calls > 1 and self.calls % self.fail_every == 0:
            from gearmodel.errors import SolverError

            raise SolverError("surrogate: integration failed")
        m = {"volumetric_efficiency": 0.9 - 1e-3 * abs(hg - lg),
             "flow_ripple_rms_lpm": 1.0 + abs(hg - 1.0),
             "max_chamber_pressure_bar": 300.0 / (0.2 + hg),
             "min_chamber_pressure_bar": 0.2, "mean_outlet_flow_lpm": 50.0,
             "flow_ripple_p2p_lpm": 5.0, "pressure_ripple_p2p_bar": 1.0,
             "mean_delivery_pressure_bar": 201.0, "max_gas_volume_fraction": 0.1,
             "mass_balance_error": 0.0, "revolutions": 2, "periodic": True,
             "shaft_torque_Nm": None}
        n = len(table.phi)
        import types

        import numpy as np

        res = types.SimpleNamespace(
            final_state=np.full(3, 1e5), phi=np.asarray(table.phi), outlet_flow=np.ones(n),
            pressures={"V1": np.ones((n, 14)) * 1e5})
        return m, res


@pytest.fixture(scope="session")
def groove_surrogate():
    """The class :class:`GrooveSurrogate` (the groove campaign tests build their own)."""
    return GrooveSurrogate
