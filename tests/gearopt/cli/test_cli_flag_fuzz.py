"""Hypothesis fuzz of the command-line flags of every command (issue 27, "must show" 2).

Each example starts from a small valid command line of one command (a coarse grid, one
revolution, one process) and mutates it one to three times: a flag's value replaced by a
token (zero, negative, huge, NaN, infinity, empty, a word, a range, a path that cannot be
written, an existing file or folder, a binary file, a scheduler address), a flag dropped or
given twice, an unknown flag, a switch added, the positional argument replaced. The command
runs in-process and must either succeed (status 0) or end with one line naming what was
wrong: ``gearopt ...: error:`` (status 2, and then nothing on stdout and nothing written
or changed in the fixture folder) or ``gearopt: failed:`` (status 1, a simulation or a
geometry that could not be done). Never a traceback, never a hang (an example that runs
for more than :data:`HANG_SECONDS` fails).

200 examples per command family in CI (``CI=1``, derandomized so that a failure there
reproduces here): the commands that only read and draw (``designs``, ``evaluate``,
``profile``, ``geometry``, ``report``) and the commands that simulate or optimise
(``simulate``, ``map``, ``ripple``, ``verify``, ``run``); a handful locally.
"""

from __future__ import annotations

import contextlib
import io
import itertools
import os
import signal
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from gearopt.cli.main import build_parser, main

pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("cli-flag-fuzz")]

CI = bool(os.environ.get("CI"))
EXAMPLES = 200 if CI else 12
HANG_SECONDS = 240
#: switches that only make a valid run longer (more simulations), not a different input
LONG_SWITCHES = {"--impedance", "--validate", "--front", "--micromotion"}
INTS = ["0", "-0", "-1", "-5", "1", "2", "3", "7", "1.5", "1e9", "99999999999", "0x10",
        "1_0", "", "x"]
FLOATS = ["0", "-0", "-1", "1", "1.5", "700", "1e9", "1e-300", "nan", "inf", "-inf", "",
          "x", "1,2"]
TEXTS = ["", " ", "x", "1", "-1", "nan", "inf", "1,2", "1,,2", "1:2:3", "1000:2000:3",
         "1000:2000:500", "5:1:2", "-3:5:2", "1500:1500:1", "VT", "RT", "vt", "VT,RT", "none",
         "section4.4", "section4.4-overlap", "local", "bogus", "tcp://127.0.0.1:9", "tcp://"]
WORDS = ["gear1", "ref2-spur", "ref3", "cosine-z10", "no-such-design", "fixed", "reynolds",
         "orifice", "analytic", "tooth"]
PATHS = ["{exists}", "{binary}", "{empty_dir}", "{full_dir}", "{missing}", "/sys/nope/out",
         "/proc/version", "{out}/x.csv", "{out}/x.dxf", "{out}/x.npz", ".", "", "0"]
ANY = sorted(set(INTS + FLOATS + TEXTS + WORDS + PATHS))
#: options that name files or folders
PATH_OPTIONS = {"--out", "--resume", "--geometry", "--casing"}


class Hang(Exception):
    """An example ran for more than :data:`HANG_SECONDS`."""


@pytest.fixture(scope="module")
def world(tmp_path_factory, repo_root, tree):
    """The fixture folder every example may name: files to read, folders to refuse, a
    geometry table, a tiny campaign and its run folder, and a counter for fresh outputs.
    The examples run in a temporary working folder: a relative ``--out 0`` or a dropped
    ``--out`` of a campaign (its ``runs/``) lands there."""
    root = tmp_path_factory.mktemp("flag-fuzz")
    (root / "cwd").mkdir()
    home = os.getcwd()
    os.chdir(root / "cwd")
    fix = root / "fixtures"
    fix.mkdir()
    (fix / "exists.txt").write_text("an earlier result\n")
    (fix / "binary.yaml").write_bytes(b"\x89PNG\r\n\x1a\n\x00\xff\xfe" * 20)
    (fix / "empty").mkdir()
    (fix / "full").mkdir()
    (fix / "full" / "keep.txt").write_text("keep me\n")
    camp = yaml.safe_load((repo_root / "campaigns" / "quickstart.yaml").read_text())
    camp.update(teeth=[12], sobol={"n_designs": 256},
                nsga2={"pop_size": 8, "generations": 1, "islands": 1}, n_jobs=1)
    camp.pop("output", None)
    (fix / "camp.yaml").write_text(yaml.safe_dump(camp))
    quiet = io.StringIO()
    with contextlib.redirect_stdout(quiet), contextlib.redirect_stderr(quiet):
        assert main(["geometry", "ref2-spur", "--steps", "110", "--n-jobs", "1",
                     "--out", str(fix / "geo")]) == 0, quiet.getvalue()
        assert main(["run", str(fix / "camp.yaml"), "--out", str(fix / "runs"), "--n-jobs",
                     "1", "--quiet"]) == 0, quiet.getvalue()
    (run,) = [p for p in (fix / "runs").iterdir() if p.is_dir()]
    yield {"root": root, "fix": fix, "run": run, "counter": itertools.count(),
           "geometry": fix / "geo" / "geometry.npz", "tree": tree}
    os.chdir(home)


def _bases(w, out):
    """The valid starting command line of each command (``{out}`` a fresh folder)."""
    f = w["fix"]
    sim = ["--steps", "110", "--max-revolutions", "1", "--n-jobs", "1"]
    return {
        "designs": ["designs"],
        "evaluate": ["evaluate", "gear1", "--json"],
        "profile": ["profile", "gear1", "--steps", "60", "--out", f"{out}.csv"],
        "geometry": ["geometry", "ref2-spur", "--steps", "110", "--n-jobs", "1", "--out", out],
        "report": ["report", str(w["run"])],
        "simulate": ["simulate", "ref2-spur", *sim, "--geometry", str(w["geometry"]),
                     "--quiet", "--out", out],
        "map": ["map", "ref2-spur", "--speeds", "1500", "--pressures", "100", *sim,
                "--quiet", "--out", out],
        "ripple": ["ripple", "ref2-spur", "--steps", "110", "--n-jobs", "1", "--out", out],
        "verify": ["verify", str(w["run"]), *sim, "--quiet", "--out", f"{out}.csv"],
        "run": ["run", str(f / "camp.yaml"), "--n-jobs", "1", "--quiet", "--out", out],
    }


def _options(command):
    """``{flag: pool}`` of a command's parser (``-h`` left out): the tokens of its kind (a
    number, a choice, a path, a text), ``None`` for a switch."""
    sub = next(a for a in build_parser()._subparsers._group_actions
               if getattr(a, "choices", None))
    parser = sub.choices[command]
    out = {}
    for action in parser._actions:
        for opt in action.option_strings:
            if not opt.startswith("--") or opt == "--help":
                continue
            if action.nargs == 0:
                out[opt] = None
            elif action.choices:
                out[opt] = [*action.choices, "bogus", "", "VT "]
            else:
                out[opt] = {int: INTS, float: FLOATS}.get(
                    action.type, PATHS if opt in PATH_OPTIONS else TEXTS)
    return out


def _fill(token, w, out):
    f = w["fix"]
    return token.format(exists=f / "exists.txt", binary=f / "binary.yaml", empty_dir=f / "empty",
                        full_dir=f / "full", missing=f / "missing" / "nothing.yaml", out=out)


@st.composite
def command_lines(draw, commands, w):
    out = str(w["root"] / "outs" / f"o{next(w['counter'])}")
    command = draw(st.sampled_from(commands))
    argv = _bases(w, out)[command]
    options = _options(command)

    def token(pool):            # mostly a token of the flag's kind, sometimes any token
        return _fill(draw(st.sampled_from(pool if draw(st.integers(0, 4)) else ANY)), w, out)

    for _ in range(draw(st.integers(1, 3))):
        flags = [i for i, a in enumerate(argv) if a in options and options[a]
                 and i + 1 < len(argv)]
        op = draw(st.sampled_from(["value", "value", "value", "drop", "twice", "unknown",
                                   "switch", "positional"]))
        if op == "value" and flags:
            i = draw(st.sampled_from(flags))
            argv = argv[:i + 1] + [token(options[argv[i]])] + argv[i + 2:]
        elif op == "drop" and flags:
            i = draw(st.sampled_from(flags))
            argv = argv[:i] + argv[i + 2:]
        elif op == "twice" and flags:
            i = draw(st.sampled_from(flags))
            argv = argv + [argv[i], token(options[argv[i]])]
        elif op == "unknown":
            argv = argv + [draw(st.sampled_from(["--bogus", "-x", "--steps=", "--"]))]
        elif op == "switch" and set(options) - LONG_SWITCHES:
            flag = draw(st.sampled_from(sorted(set(options) - LONG_SWITCHES)))
            argv = argv + ([flag, token(options[flag])] if options[flag] else [flag])
        elif op == "positional" and len(argv) > 1 and not argv[1].startswith("--"):
            argv = [argv[0], token(PATHS + WORDS)] + argv[2:]
    return argv


def _alarm(signum, frame):
    raise Hang(f"no answer after {HANG_SECONDS} s")


def _run(argv):
    out, err = io.StringIO(), io.StringIO()
    old = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(HANG_SECONDS)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = main(argv)
            except SystemExit as stop:           # argparse: --help, or a usage error
                code = stop.code
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    return code, out.getvalue(), err.getvalue()


def _check(w, argv):
    before = w["tree"](w["fix"])
    code, out, err = _run(argv)
    lines = [line for line in err.splitlines() if line.strip()]
    assert "Traceback" not in err and "Traceback" not in out, (argv, err)
    assert code in (0, 1, 2), (argv, code, err)
    if code == 2:
        assert len(lines) == 1, (argv, err)
        assert lines[0].startswith("gearopt") and ": error: " in lines[0], (argv, err)
        assert out == "", (argv, out[:200])
        assert w["tree"](w["fix"]) == before, (argv, "the refusal wrote or changed a file")
    elif code == 1:
        assert lines and lines[-1].startswith("gearopt: failed: "), (argv, err)
    if code != 0:
        assert not any(len(line) > 2000 for line in lines), (argv, "a message of a page")


_SETTINGS = settings(max_examples=EXAMPLES, deadline=None, derandomize=CI, database=None,
                     suppress_health_check=list(HealthCheck))


@_SETTINGS
@given(data=st.data())
def test_reading_and_drawing_commands_run_or_refuse_in_one_line(world, data):
    argv = data.draw(command_lines(["designs", "evaluate", "profile", "geometry", "report"],
                                   world))
    _check(world, argv)


@_SETTINGS
@given(data=st.data())
def test_simulating_commands_run_or_refuse_in_one_line(world, data):
    argv = data.draw(command_lines(["simulate", "map", "ripple", "verify", "run"], world))
    _check(world, argv)


def test_the_bases_run(world):
    """Every starting command line is valid: the fuzz starts from commands that work."""
    for command, argv in _bases(world, str(world["root"] / "outs" / "base")).items():
        argv = [a.replace("/base", f"/base-{command}") for a in argv]
        code, _, err = _run(argv)
        assert code == 0, (command, err)
    assert Path(world["geometry"]).is_file()
