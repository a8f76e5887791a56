"""Input errors of the ``gearopt`` command line: status 2, one line, the key named, nothing written.

Every case runs the real command (``python -m gearopt.cli``) in its own folder. The ~25
subprocesses are started together by a module fixture (a few at a time) so the file costs
about a dozen seconds instead of half a minute; each test then checks its own case.
Message details (key paths, allowed values, odd keys) are separate tests,
mostly in-process (``load_campaign`` / ``read_designs``) to keep the cost down.
"""

from __future__ import annotations

import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest
import yaml

from gearopt.errors import InputError
from gearopt.inputs.batch import evaluate_csv, read_designs
from gearopt.inputs.campaign import load_campaign

ROOT = Path(__file__).resolve().parents[3]
QUICKSTART = yaml.safe_load((ROOT / "campaigns" / "quickstart.yaml").read_text())
GEAR1 = yaml.safe_load((ROOT / "src" / "gearmodel" / "data" / "designs" / "gear1.yaml").read_text())

CSV_HEAD = ("name,family,teeth,module_mm,profile_shift,addendum_mm,dedendum_mm,"
            "pressure_angle_drive_deg,pressure_angle_coast_deg,fillet_radius_drive_mm,"
            "fillet_radius_coast_mm")
CSV_GEAR1 = "gear1,involute-symmetric,14,2.5,0.0,3.0,3.15,20,20,0.4,0.4"


def _campaign(**changes):
    d = {k: (dict(v) if isinstance(v, dict) else v) for k, v in QUICKSTART.items()}
    for path, value in changes.items():
        *parents, leaf = path.split("__")
        node = d
        for p in parents:
            node = node.setdefault(p, {})
        node[leaf] = value
    return yaml.safe_dump(d, sort_keys=False)


def _design(drop=(), **changes):
    d = {k: v for k, v in GEAR1.items() if k not in drop}
    d.update(changes)
    return yaml.safe_dump(d, sort_keys=False)


# id -> (files to write, argv after "gearopt", substrings the error line must contain)
RUN = ["run", "c.yaml", "--out", "out"]
CASES = {
    # campaigns
    "unknown-top-level-key": ({"c.yaml": _campaign(colour="red")}, RUN, ["colour"]),
    # --n-jobs is checked by the executor, before the run folder is made
    "run-n-jobs-zero": ({"c.yaml": _campaign()}, [*RUN, "--n-jobs", "0"],
                        ["n_jobs = 0", "allowed a positive number of processes, or -1"]),
    "run-n-jobs-negative": ({"c.yaml": _campaign()}, [*RUN, "--n-jobs", "-5"],
                            ["n_jobs = -5", "or -1 for all cores"]),
    "unknown-nested-key": ({"c.yaml": _campaign(nsga2__popsize=60)}, RUN, ["nsga2.popsize"]),
    "wrong-type": ({"c.yaml": _campaign(nsga2__pop_size="many")}, RUN, ["nsga2.pop_size"]),
    "inverted-bounds": ({"c.yaml": _campaign(bounds={"x": [2, -1]})}, RUN, ["bounds", "x"]),
    "bounds-outside-allowed": ({"c.yaml": _campaign(bounds={"alpha_d_deg": [10, 60]})}, RUN,
                               ["bounds", "alpha_d_deg", "[0, 45]"]),
    "empty-teeth": ({"c.yaml": _campaign(teeth=[])}, RUN, ["teeth"]),
    "repeated-teeth": ({"c.yaml": _campaign(teeth=[12, 14, 12])}, RUN, ["teeth", "repeat"]),
    "teeth-out-of-range": ({"c.yaml": _campaign(teeth=[2, 14])}, RUN, ["teeth", "[3, 200]"]),
    "missing-file": ({}, ["run", "nowhere.yaml", "--out", "out"], ["nowhere.yaml", "not found"]),
    "bad-yaml": ({"c.yaml": "name: quickstart\nteeth: [12, 14\nseed: 1\n"}, RUN,
                 ["c.yaml", "YAML", "line"]),
    "yaml-list": ({"c.yaml": "- name: quickstart\n- teeth: [12]\n"}, RUN, ["c.yaml", "mapping"]),
    "negative-weights": ({"c.yaml": _campaign(mcdm__weights=[-0.5, 1.5])}, RUN,
                         ["mcdm.weights", ">= 0"]),
    "unknown-mcdm-method": ({"c.yaml": _campaign(mcdm__method="topsis")}, RUN,
                            ["mcdm.method", "linear", "pseudo-weights", "asf"]),
    "tip-width-repeats": ({"c.yaml": _campaign(constraints__tip_width_min=[0.0, 0.1, 0.1])}, RUN,
                          ["constraints.tip_width_min", "repeat"]),
    # design files and names
    "design-unknown-key": ({"d.yaml": _design(colour="red")}, ["evaluate", "d.yaml"], ["colour"]),
    "design-addendum-twice": ({"d.yaml": _design(addendum=1.2)}, ["evaluate", "d.yaml"],
                              ["'addendum'", "'addendum_mm'"]),
    "design-mm-without-module": (
        {"d.yaml": _design(drop=("module_mm", "width_mm", "center_distance_mm"))},
        ["evaluate", "d.yaml"], ["addendum_mm", "module_mm"]),
    "design-teeth-2": ({"d.yaml": _design(teeth=2)}, ["evaluate", "d.yaml", "--json"],
                       ["teeth", "3"]),
    "design-unknown-name": ({}, ["evaluate", "gear7"], ["gear7", "gear1", "ref2-helical"]),
    # batch CSV
    "csv-unknown-column": ({"d.csv": f"{CSV_HEAD},colour\n{CSV_GEAR1},red\n"},
                           ["evaluate", "d.csv", "--out", "m.csv"], ["colour", "profile_shift"]),
    "csv-missing-column": ({"d.csv": CSV_HEAD.replace(",profile_shift", "") + "\n"
                                     + CSV_GEAR1.replace(",0.0,", ",") + "\n"},
                           ["evaluate", "d.csv", "--out", "m.csv"], ["profile_shift", "required"]),
    "csv-out-exists": ({"d.csv": f"{CSV_HEAD}\n{CSV_GEAR1}\n", "m.csv": "keep me\n"},
                       ["evaluate", "d.csv", "--out", "m.csv"], ["m.csv", "exists"]),
}
#: cases whose --out folder exists (empty) beforehand and must stay empty
PRECREATED_OUT = {"unknown-nested-key", "inverted-bounds", "tip-width-repeats"}


def _tree(folder):
    return {str(p.relative_to(folder)): (p.read_bytes() if p.is_file() else None)
            for p in sorted(folder.rglob("*"))}


def _run_case(folder, argv):
    env = dict(os.environ, COLUMNS="200")
    return subprocess.run([sys.executable, "-m", "gearopt.cli", *argv], cwd=folder, env=env,
                          capture_output=True, text=True, timeout=120)


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    prepared = {}
    for cid, (files, argv, _) in CASES.items():
        folder = tmp_path_factory.mktemp(cid)
        for name, text in files.items():
            (folder / name).write_text(text, encoding="utf-8")
        if cid in PRECREATED_OUT:
            (folder / "out").mkdir()
        prepared[cid] = (folder, argv, _tree(folder))
    with ThreadPoolExecutor(max_workers=4) as pool:
        futures = {cid: pool.submit(_run_case, folder, argv)
                   for cid, (folder, argv, _) in prepared.items()}
        return {cid: (prepared[cid][0], prepared[cid][2], f.result()) for cid, f in futures.items()}


def _check(results, cid):
    folder, before, proc = results[cid]
    assert "Traceback" not in proc.stderr and "Traceback" not in proc.stdout, proc.stderr
    assert proc.returncode == 2, (proc.returncode, proc.stderr)
    lines = proc.stderr.splitlines()
    assert len(lines) == 1 and proc.stderr.endswith("\n"), proc.stderr
    line = lines[0]
    assert line.startswith("gearopt: error: "), line
    for part in CASES[cid][2]:
        assert part in line, (part, line)
    assert proc.stdout == ""
    # nothing written: the folder is byte-for-byte as prepared (no out/, no runs/, no m.csv)
    assert _tree(folder) == before
    assert not (folder / "runs").exists()
    if cid in PRECREATED_OUT:
        assert list((folder / "out").iterdir()) == []
    return line


@pytest.mark.parametrize("cid", list(CASES))
def test_input_error_is_one_line_status_2_and_writes_nothing(results, cid):
    _check(results, cid)


def test_existing_out_file_is_left_unchanged(results):
    folder, _, _ = results["csv-out-exists"]
    assert (folder / "m.csv").read_text() == "keep me\n"
    assert sorted(p.name for p in folder.iterdir()) == ["d.csv", "m.csv"]   # no temp file left


def test_overwrite_flag_replaces_the_file(tmp_path):
    (tmp_path / "d.csv").write_text(f"{CSV_HEAD}\n{CSV_GEAR1}\n")
    out = tmp_path / "m.csv"
    out.write_text("old\n")
    with pytest.raises(InputError, match="m.csv"):
        evaluate_csv(tmp_path / "d.csv", out)
    assert out.read_text() == "old\n"
    _, n, refused = evaluate_csv(tmp_path / "d.csv", out, overwrite=True)
    assert refused == []
    assert n == 1 and out.read_text().startswith('"teeth","of1"')


# ---- message details (in-process) ---------------------------------------------------------

def _message(tmp_path, text):
    path = tmp_path / "c.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(InputError) as info:
        load_campaign(path)
    msg = str(info.value)
    assert "\n" not in msg and "\r" not in msg, msg
    return msg


@pytest.mark.parametrize("bounds", [{"x": [2, -1]}, {"x": [-1, 9]}])
def test_bounds_error_names_the_key_path(tmp_path, bounds):
    assert "bounds.x" in _message(tmp_path, _campaign(bounds=bounds))


@pytest.mark.parametrize("text, allowed", [
    pytest.param(_campaign(nsga2__pop_size="many"), ["4", "10000"], id="pop_size-type"),
    pytest.param(_campaign(nsga2__popsize=60), ["pop_size", "generations"], id="unknown-key"),
])
def test_message_names_the_allowed_values(tmp_path, text, allowed):
    msg = _message(tmp_path, text)
    for part in allowed:
        assert part in msg, (part, msg)


def test_inverted_tooth_range_names_from_and_to(tmp_path):
    msg = _message(tmp_path, _campaign(teeth={"from": 15, "to": 12}))
    assert "from" in msg and "to" in msg and "list[int]" not in msg


def test_non_string_top_level_key_is_named(tmp_path):
    msg = _message(tmp_path, _campaign() + "on: 3\n")
    assert "True" in msg or "on" in msg.split(": ", 1)[1]


def test_unknown_key_with_line_break_still_one_line(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text(_campaign() + '"bad\\nkey": 1\n', encoding="utf-8")
    with pytest.raises(InputError) as info:
        load_campaign(path)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("weights", [[float("nan"), 1.0], [float("inf"), 1.0]])
def test_non_finite_mcdm_weights_rejected(tmp_path, weights):
    assert "mcdm.weights" in _message(tmp_path, _campaign(mcdm__weights=weights))


@pytest.mark.parametrize("row", [
    "gear1,involute-symmetric,14,2.5,0.0,3.0,3.15,20,25,0.4,0.4",
    "gear1,involute-symmetric,14,2.5,0.0,3.0,3.15,20,20,0.4,0.6",
])
def test_csv_symmetric_family_consistency(tmp_path, row):
    """An inconsistent symmetric row gets its reason; the good row beside it is evaluated."""
    (tmp_path / "d.csv").write_text(f"{CSV_HEAD}\n{CSV_GEAR1}\n{row}\n")
    d = read_designs(tmp_path / "d.csv")
    assert d["ok"].tolist() == [True, False]
    assert d["input_error"][1].startswith("involute-symmetric: ")


def test_n_jobs_zero_is_an_input_error(tmp_path):
    assert "n_jobs" in _message(tmp_path, _campaign(n_jobs=0))


@pytest.mark.parametrize("argv, part", [
    (["simulate", "ref2-spur", "--steps", "x", "--out", "o"], "argument --steps: invalid int"),
    (["simulate", "ref2-spur", "--bogus", "--out", "o"], "unrecognized arguments: --bogus"),
    (["map", "ref2-spur", "--speeds", "1500"], "required: --pressures"),
    (["no-such-command"], "invalid choice: 'no-such-command'"),
])
def test_a_usage_error_is_one_line_that_points_at_the_command_help(argv, part, tmp_path,
                                                                   monkeypatch, capsys):
    """argparse's own errors (a bad type, an unknown option, a missing one) are one line too,
    naming the command whose ``--help`` lists its options, not the usage block."""
    from gearopt.cli.main import main

    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as stop:
        main(argv)
    out, err = capsys.readouterr()
    assert stop.value.code == 2 and out == ""
    (line,) = err.splitlines()
    command = argv[0] if argv[0] != "no-such-command" else ""
    assert line.startswith(f"gearopt {command}".strip() + ": error: ") and part in line, line
    assert line.endswith(f"(the options: {('gearopt ' + command).strip()} --help)"), line
    assert not any(tmp_path.iterdir())


def test_a_usage_error_prints_one_line(tmp_path):
    out = subprocess.run([sys.executable, "-m", "gearopt", "simulate", "ref2-spur", "--bogus",
                          "--out", str(tmp_path / "o")], capture_output=True, text=True)
    assert out.returncode == 2 and out.stdout == ""
    assert out.stderr.splitlines() == ["gearopt simulate: error: unrecognized arguments: --bogus "
                                       "(the options: gearopt simulate --help)"]
