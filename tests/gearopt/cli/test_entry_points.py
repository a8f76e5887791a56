"""The command's entry points: ``gearopt --version``, ``python -m gearopt``, and a reader that
closes the pipe early (``gearopt evaluate gear1 --json | head -1``) ends the command quietly."""

from __future__ import annotations

import subprocess
import sys
from importlib.metadata import version


def _run(*args, **kwargs):
    return subprocess.run([sys.executable, "-m", *args], capture_output=True, text=True,
                          timeout=120, **kwargs)


def test_version_and_python_dash_m():
    out = _run("gearopt", "--version")
    assert out.returncode == 0 and out.stdout.strip() == f"gearopt {version('gearopt')}"
    helped = _run("gearopt", "--help")
    assert helped.returncode == 0 and "usage: gearopt" in helped.stdout


def test_a_closed_pipe_ends_the_command_without_a_traceback():
    """The reader is gone before the command writes (as ``| head -1`` once it has its line):
    the write fails with EPIPE, and the command must end quietly with status 0 instead of a
    BrokenPipeError traceback."""
    cmd = [sys.executable, "-m", "gearopt", "evaluate", "gear1", "--json"]
    with subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE) as proc:
        proc.stdout.close()                 # no reader left: every write gets EPIPE
        err = proc.stderr.read().decode()
        code = proc.wait(timeout=120)
    assert "Traceback" not in err and "BrokenPipeError" not in err, err
    assert code == 0
