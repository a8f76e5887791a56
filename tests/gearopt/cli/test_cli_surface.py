"""The user's surface of ``gearopt`` (issue 26): what every command prints.

* a short summary of the answer (at most 25 lines, with units), ``--json`` for the record;
* progress in a log: one plain line per revolution / Sobol chunk / generation / map point,
  with the time elapsed and an estimate of the rest; bars count what will run;
* a reader that goes away ends the command quietly; ``--version`` and ``python -m gearopt``;
* a description for every command and a help text for every argument;
* a one-line warning when a simulation's grid is below the recommended one.

The simulations run Ref 2 spur on 110 steps for a few revolutions (seconds); the command as
the issue writes it (1452 steps) is the one ``slow`` case.
"""

from __future__ import annotations

import argparse
import io
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from gearopt.cli.main import build_parser
from gearopt.cli.summary import MAX_LINES, evaluate_lines, ripple_lines, simulate_lines

ROOT = Path(__file__).resolve().parents[3]
SIMULATIONS = ROOT / "campaigns" / "simulations"
#: Ref 2 spur on a coarse grid: about a second per run after the first compile
QUICK = ["ref2-spur", "--center-distance-mm", "31.79", "--steps", "110", "--n-jobs", "1"]
PROGRESS_LINE = re.compile(r"^simulate: revolution (\d+) .*; [0-9.]+ (s|min) elapsed")


def _python(*argv, **kwargs):
    return subprocess.run([sys.executable, "-m", "gearopt", *map(str, argv)],
                          capture_output=True, text=True, timeout=300, **kwargs)


def _shell(command, cwd):
    """``command`` in bash with ``pipefail`` (``gearopt`` is ``python -m gearopt``)."""
    command = command.replace("gearopt ", f"{sys.executable} -m gearopt ")
    return subprocess.run(["bash", "-o", "pipefail", "-c", command], cwd=cwd,
                          capture_output=True, text=True, timeout=600)


def _summary_block(text, command):
    """The summary lines of a log: from ``gearopt COMMAND:`` to the ``-> DIR`` line."""
    lines = text.splitlines()
    start = next(i for i, ln in enumerate(lines) if ln.startswith(f"gearopt {command}:"))
    end = next(i for i in range(start, len(lines)) if lines[i].startswith("-> "))
    return lines[start:end + 1]


# ---- help, version, python -m ------------------------------------------------------------

def _subparsers(parser):
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return action.choices


def test_every_command_has_a_description_and_every_argument_a_help_text():
    parser = build_parser()
    missing = [a.dest for a in parser._actions if not a.help]
    for name, sub in _subparsers(parser).items():
        if not sub.description:
            missing.append(f"{name}: description")
        missing += [f"{name} {a.option_strings or a.dest}" for a in sub._actions
                    if not a.help or a.help == argparse.SUPPRESS]
    assert not missing, missing
    run = _subparsers(parser)["run"].format_help()
    assert "CAMPAIGN.yaml" in run and "no progress output" in run and "--json" in run
    evaluate = _subparsers(parser)["evaluate"].format_help()
    assert "shipped design name" in evaluate and "METRICS.csv" in evaluate
    for name in ("simulate", "ripple", "geometry", "map", "verify", "run", "evaluate"):
        assert "--json" in _subparsers(parser)[name].format_help(), name


def test_version_and_help_by_every_entry_point():
    from importlib.metadata import version

    out = _python("--version")
    assert out.returncode == 0 and out.stdout.strip() == f"gearopt {version('gearopt')}"
    for argv in (["--help"], ["run", "--help"], ["evaluate", "--help"]):
        out = _python(*argv)
        assert out.returncode == 0 and "usage: gearopt" in out.stdout and not out.stderr
    out = subprocess.run([sys.executable, "-m", "gearopt.cli", "--help"], capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0 and "usage: gearopt" in out.stdout


# ---- a reader that goes away ---------------------------------------------------------------

def test_evaluate_json_into_head_exits_without_a_traceback(tmp_path):
    proc = _shell("gearopt evaluate gear1 --json | head -1", tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == "{\n" and "Traceback" not in proc.stderr and not proc.stderr


@pytest.fixture(scope="module")
def table(tmp_path_factory):
    """A saved Ref 2 spur table of 110 steps (``gearopt geometry``), for quick simulations."""
    out = tmp_path_factory.mktemp("geometry") / "g"
    proc = _python("geometry", "ref2-spur", "--steps", 110, "--n-jobs", 1, "--out", out)
    assert proc.returncode == 0, proc.stderr
    assert len(proc.stdout.splitlines()) <= MAX_LINES and "cm^3/rev" in proc.stdout
    return out / "geometry.npz"


@pytest.mark.parametrize("argv", [
    ["designs"], ["--help"], ["simulate", "--help"], ["evaluate", "gear1"],
    ["evaluate", "gear1", "--json"],
    ["simulate", "ref2-spur", "--geometry", "{table}", "--max-revolutions", 1, "--out", "{d}/s"],
    ["simulate", "ref2-spur", "--geometry", "{table}", "--max-revolutions", 1, "--json",
     "--out", "{d}/s"],
    ["ripple", "ref2-spur", "--out", "{d}/r"],
    ["geometry", "ref2-spur", "--steps", 110, "--n-jobs", 1, "--json", "--out", "{d}/g"],
], ids=lambda a: "-".join(str(x).strip("-{}") for x in a[:3]))
def test_a_closed_stdout_ends_every_command_quietly(argv, table, tmp_path):
    """The reader is gone before the command writes: status 0, no traceback, and the run
    folder is complete (the work is done before the printing)."""
    argv = [str(a).format(table=table, d=tmp_path) for a in argv]
    read, write = os.pipe()
    os.close(read)
    try:
        proc = subprocess.run([sys.executable, "-m", "gearopt", *argv], stdout=write,
                              stderr=subprocess.PIPE, text=True, timeout=300)
    finally:
        os.close(write)
    assert "Traceback" not in proc.stderr and "BrokenPipeError" not in proc.stderr, proc.stderr
    assert proc.returncode == 0
    if "--out" in argv:
        assert (Path(argv[argv.index("--out") + 1]) / "summary.json").is_file()


def test_a_closed_stderr_does_not_stop_a_simulation(table, tmp_path):
    """Progress lines into a pipe nobody reads: the run goes on and writes its folder."""
    read, write = os.pipe()
    os.close(read)
    try:
        proc = subprocess.run([sys.executable, "-m", "gearopt", "simulate", "ref2-spur",
                               "--geometry", str(table), "--max-revolutions", "2", "--out",
                               str(tmp_path / "s")], stdout=subprocess.PIPE, stderr=write,
                              text=True, timeout=300)
    finally:
        os.close(write)
    assert proc.returncode == 0
    assert (tmp_path / "s" / "report.html").is_file()
    assert proc.stdout.startswith("gearopt simulate: ref2-spur")


# ---- simulate: a log, the summary, --json, the grid warning --------------------------------

def test_simulate_into_a_log_has_a_line_per_revolution_and_a_short_summary(tmp_path):
    proc = _shell("gearopt simulate " + " ".join(QUICK) + " --max-revolutions 5 --out D "
                  "> log 2>&1", tmp_path)
    log = (tmp_path / "log").read_text()
    assert proc.returncode == 0, log
    assert "Traceback" not in log and "…" not in log
    history = (tmp_path / "D" / "history.csv").read_text().splitlines()[1:]
    revs = [int(m.group(1)) for m in map(PROGRESS_LINE.match, log.splitlines()) if m]
    assert revs == list(range(1, len(history) + 1)) and len(revs) >= 3
    # the bar no longer counts against the limit: before the minimum, the rest to it; then the
    # periodic test without a false total
    assert "revolution 2 of at least 3" in log and "left (revolution 3)" in log
    assert "revolution 3 (periodic test" in log and not re.search(r"\b\d/5\b", log)
    block = _summary_block(log, "simulate")
    assert len(block) <= MAX_LINES
    s = json.loads((tmp_path / "D" / "summary.json").read_text())
    text = "\n".join(block)
    for label, value in (("volumetric efficiency", f"{100 * s['volumetric_efficiency']:.2f} %"),
                         ("flow ripple", f"{s['flow_ripple_p2p_lpm']:.4g} L/min p-p"),
                         ("chamber pressure", f"peak {s['max_chamber_pressure_bar']:.4g} bar"),
                         ("shaft torque", f"{s['mechanics']['shaft_torque_Nm']:.4g} N m"),
                         ("revolutions", f"{s['revolutions']}, periodic")):
        assert label in text and value in text, (label, value, text)
    assert "bearing loads" in text and "kN" in text and "L/min delivered" in text
    # one warning line: 110 steps is below the recommended grid
    warnings = [ln for ln in log.splitlines() if ln.startswith("gearopt: warning:")]
    assert len(warnings) == 1 and "110 steps per revolution" in warnings[0]


def test_simulate_json_prints_the_whole_summary(table, tmp_path, gearopt_cli):
    code, text, err = gearopt_cli("simulate", "ref2-spur", "--geometry", table,
                                  "--max-revolutions", 1, "--json", "--quiet", "--out",
                                  tmp_path / "s")
    assert code == 0, err
    assert json.loads(text) == json.loads((tmp_path / "s" / "summary.json").read_text())
    assert not [ln for ln in err.splitlines() if ln.startswith("simulate:")]   # --quiet


@pytest.mark.slow
def test_the_issue_command_as_written(tmp_path):
    """``gearopt simulate campaigns/simulations/ref2-spur-vt.yaml --out D > log 2>&1``: one
    progress line per revolution, a summary of at most 25 lines, no warning at the default
    grid (1452 steps)."""
    proc = _shell(f"gearopt simulate {SIMULATIONS / 'ref2-spur-vt.yaml'} --out D > log 2>&1",
                  tmp_path)
    log = (tmp_path / "log").read_text()
    assert proc.returncode == 0, log
    history = (tmp_path / "D" / "history.csv").read_text().splitlines()[1:]
    revs = [int(m.group(1)) for m in map(PROGRESS_LINE.match, log.splitlines()) if m]
    assert revs == list(range(1, len(history) + 1))
    assert len(_summary_block(log, "simulate")) <= MAX_LINES
    assert "warning" not in log and "1452 steps per revolution" in log


def test_a_grid_below_the_recommended_one_is_a_one_line_warning(tmp_path, gearopt_cli):
    from gearopt.services.simulate import grid_note

    assert grid_note(None, 11) is None and grid_note(1452, 11) is None
    assert grid_note(2904, 11) is None and "1452" in grid_note(1430, 11)
    assert grid_note(720, 8, "cchgp") is None and "720" in grid_note(480, 8, "cchgp")
    code, out, err = gearopt_cli("simulate", SIMULATIONS / "ref2-spur-vt.yaml", "--steps", 440,
                                 "--max-revolutions", 1, "--n-jobs", 1, "--quiet", "--out",
                                 tmp_path / "s")
    assert code == 0, err
    steps = [ln for ln in err.splitlines() if "steps per revolution" in ln]
    assert len(steps) == 1 and steps[0].startswith("gearopt: warning: 440 steps per revolution "
                                                   "is below the recommended 1452"), err
    assert out.startswith("gearopt simulate: ref2-spur (ref2-spur-vt)")


def test_an_input_error_stays_one_line_with_a_coarse_grid(tmp_path, gearopt_cli):
    """The warning waits for the input checks: ``--n-jobs 0`` is still the only line."""
    code, out, err = gearopt_cli("simulate", *QUICK[:-2], "--n-jobs", 0, "--out", tmp_path / "s")
    assert code == 2 and out == "" and len(err.splitlines()) == 1, err
    code, out, err = gearopt_cli("map", "ref2-spur", "--steps", 110, "--speeds", 1000,
                                 "--pressures", 50, "--n-jobs", 0, "--out", tmp_path / "m")
    assert code == 2 and out == "" and len(err.splitlines()) == 1, err


class _Options:
    min_revolutions, max_revolutions, periodic_tol = 3, 40, 2e-3


def _entries(changes):
    return [{"revolution": k, "pressure_change": c, "mean_outlet_flow": 6e-4}
            for k, c in enumerate(changes, 1)]


def test_the_revolution_progress_in_a_log_and_on_a_terminal():
    from gearopt.cli.simulate import _Progress

    log = io.StringIO()
    with _Progress(_Options(), terminal=False, stream=log) as bar:
        for e in _entries([float("inf"), 4e-2, 1e-2, 2.5e-3, 6e-4]):
            bar(e)
    lines = log.getvalue().splitlines()
    assert len(lines) == 5 and all(PROGRESS_LINE.match(ln) for ln in lines)
    assert "revolution 1 of at least 3: change -, Q 36 L/min" in lines[0]
    assert "left (revolution 3)" in lines[1]
    # 1e-2 -> 2.5e-3: a 0.25x fall per revolution reaches 2e-3 in one more
    assert "revolution 4 (periodic test: change < 0.002, limit 40)" in lines[3]
    assert "about 1 more revolution," in lines[3]
    assert "/40" not in log.getvalue()
    term = io.StringIO()
    with _Progress(_Options(), terminal=True, stream=term) as bar:
        task = bar._p.tasks[0]
        assert task.total == 3                          # the minimum, not the limit of 40
        for e in _entries([float("inf"), 4e-2, 1e-2, 2.5e-3]):
            bar(e)
            assert task.total == max(3, e["revolution"] + (e["revolution"] >= 3))
        assert task.description == "revolution 4 (periodic test)"
    assert task.completed == task.total == 4
    with _Progress(_Options(), enabled=False, stream=log) as bar:
        bar(_entries([1.0])[0])
    assert len(log.getvalue().splitlines()) == 5


# ---- the other summaries ---------------------------------------------------------------------

def test_ripple_prints_its_source_metrics(tmp_path, gearopt_cli):
    code, text, err = gearopt_cli("ripple", "ref2-spur", "--out", tmp_path / "r")
    assert code == 0, err
    lines = text.splitlines()
    assert len(lines) <= MAX_LINES and lines[-1].startswith(f"-> {tmp_path / 'r'}")
    s = json.loads((tmp_path / "r" / "summary.json").read_text())
    for label, key in (("S1 kinematic", "s1_p2p_lpm"), ("S2 pressurization", "s2_p2p_lpm"),
                       ("total S1 + S2", "total_p2p_lpm")):
        line = next(ln for ln in lines if label in ln)
        assert f"{s[key]:.4g} L/min p-p" in line, line
    assert "tau1" in text and "phase delay" in text and "mm^3/bar" in text
    assert not re.search(r"e-1[4-9]", text), text           # no 2e-16 noise


def test_the_summaries_stay_short_with_every_block():
    s = json.loads(json.dumps({
        "design": "ref2-helical", "family": "involute", "teeth": 11, "circuit": "RT",
        "speed_rpm": 2000.0, "delta_p_bar": 200.0, "fluid": "x", "grooves": "g", "steps": 1452,
        "volumetric_efficiency": 0.9, "revolutions": 7, "periodic": False,
        "deficit_budget": {"deficit": 0.1, "carry_over": 0.05, "compression": 0.05},
        "mechanics": {"shaft_torque_Nm": 70.0, "ideal_torque_Nm": 68.0,
                      "axial_force_driver_N": 500.0, "axial_force_driven_N": -500.0,
                      "eq262_axial_force_N": 480.0,
                      "bearing_load_max_N": {"driver_top": [1e3, 2e3], "driver_bottom": [1e3, 1e3],
                                             "driven_top": [3e3, 0], "driven_bottom": [3e3, 0]},
                      "bearing_load_total_max_N": {"driver_top": 2.5e3, "driver_bottom": 2e3,
                                                   "driven_top": 3e3, "driven_bottom": 3e3},
                      "eccentricity_ratio_max": 0.8, "min_film_thickness_um": 2.0,
                      "min_tip_gap_um": 1.0, "casing_contact_fraction": 0.1},
        "lateral": {"axial_total_driver_N": 10.0, "axial_total_driven_N": 12.0,
                    "min_film_um": {"a": 3.0, "b": 4.0}, "film_ok": False,
                    "film_torque_loss_Nm": 0.5}}))
    lines = simulate_lines(s, "D")
    text = "\n".join(lines)
    assert len(lines) <= MAX_LINES and "NOT PERIODIC" in text and "BELOW LIMIT" in text
    assert "driver 2.5 / 2 kN" in text and "contacts included" in text and "Eq 262" in text
    r = {"design": "ref2-spur", "validation": {"superposition_rms_error": 0.12,
                                               "simulated_p2p_lpm": 7.0},
         "impedance": {"simulations": 12, "configurations": {
             f"C{k}": {"s2_vt_rms_lpm": 1.0, "s2_rt_rms_lpm": 0.9, "impedance_mag": [1.0]}
             for k in range(1, 5)}}}
    lines = ripple_lines(r, "R")
    assert len(lines) <= MAX_LINES and "superposition RMS error 12.0 %" in "\n".join(lines)


@pytest.mark.parametrize("name", ["gear1", "gear2", "ref1", "ref2-spur", "ref2-helical", "ref3",
                                  "cosine-z10"])
def test_evaluate_prints_a_short_summary_of_every_shipped_design(name):
    from gearopt.inputs.design import evaluate_any

    rec = evaluate_any(name)
    lines = evaluate_lines(rec)
    assert len(lines) <= MAX_LINES and lines[0].startswith(f"gearopt evaluate: {name}")
    if "of2" in rec:
        text = "\n".join(lines)
        assert "cm^3/rev" in text and "constraints" in text and " mm" in text


def test_map_prints_its_grid_and_a_line_per_point(tmp_path, gearopt_cli):
    code, text, err = gearopt_cli("map", "ref2-spur", "--steps", 110, "--max-revolutions", 1,
                                  "--n-jobs", 1, "--speeds", "2000,3000", "--pressures", 50,
                                  "--out", tmp_path / "m")
    assert code == 0, err
    points = [ln for ln in err.splitlines() if ln.startswith("map: point ")]
    assert len(points) == 2 and all("elapsed" in ln for ln in points), err
    assert sum(ln.startswith("gearopt: warning: 110 steps") for ln in err.splitlines()) == 1
    lines = text.splitlines()
    assert len(lines) <= MAX_LINES and "eta_v [%]" in lines[1] and "2000 rpm" in text


def test_run_into_a_log_prints_lines_not_cut_bars(tmp_path):
    data = yaml.safe_load((ROOT / "campaigns" / "quickstart.yaml").read_text())
    data.update(teeth=[12], sobol={"n_designs": 2048}, n_jobs=1, output=str(tmp_path / "runs"),
                nsga2={"pop_size": 12, "generations": 4, "islands": 1})
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(data))
    proc = _shell("gearopt run c.yaml > out 2> log", tmp_path)
    log = (tmp_path / "log").read_text()
    assert proc.returncode == 0, log
    assert re.search(r"^run: z=12 Sobol 2048/2048 designs; .* elapsed", log, re.M), log
    assert re.search(r"^run: z=12 NSGA-II 4/4 generations \(1 island\).* elapsed", log, re.M)
    progress = [ln for ln in log.splitlines() if "Sobol" in ln or "NSGA-II" in ln]
    assert progress and all(ln.startswith("run: ") for ln in progress), log
    assert "…" not in log                                  # nothing cut to 80 columns
    run_dir = (tmp_path / "out").read_text().strip()
    assert Path(run_dir).is_dir() and "selected designs" in log
