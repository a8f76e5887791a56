"""Every ```python block of README.md runs as written, and the README says how long it takes.

Each block runs in a fresh interpreter (the working tree's ``src`` first on the path) in an
empty folder that sees the repository's ``campaigns/``, as a reader who copies it into a
file and runs it from the repository would. The time the README states for a block (its own
first comment, or the paragraph just before it: "about 15 s", "under a second") decides its
suite: over a minute is ``slow``.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
BLOCK = re.compile(r"^```python\n(.*?)^```", re.M | re.S)
TIME = re.compile(r"(?:about|under)\s+(\d+(?:\.\d+)?)\s*(s|seconds?|min|minutes?)\b"
                  r"|under\s+a\s+second")
#: a block the README says takes longer than this runs in the slow suite
FAST_LIMIT_S = 60.0


def _seconds(text, last=True):
    """The time stated in ``text`` [s] (the last statement, or the first), else ``None``."""
    found = list(TIME.finditer(text))
    if not found:
        return None
    m = found[-1] if last else found[0]
    if m.group(1) is None:                      # "under a second"
        return 1.0
    return float(m.group(1)) * (60.0 if m.group(2).startswith("min") else 1.0)


def _blocks():
    """``(index, first code line, code, stated seconds)`` of every python block."""
    text = README.read_text(encoding="utf-8")
    out = []
    for i, m in enumerate(BLOCK.finditer(text)):
        code = m.group(1)
        head = code.split("\n", 1)[0] if code.startswith("#") else ""
        before = text[:m.start()].rstrip().rsplit("\n\n", 1)[-1]
        stated = _seconds(head, last=False) if _seconds(head) is not None else _seconds(before)
        first = next(line for line in code.splitlines() if line and not line.startswith("#"))
        out.append((i, first, code, stated))
    return out


BLOCKS = _blocks()


def _param(block):
    i, first, _, stated = block
    marks = [pytest.mark.slow] if stated is not None and stated > FAST_LIMIT_S else []
    return pytest.param(block, id=f"block{i}", marks=marks)


def test_the_readme_has_python_blocks_and_says_how_long_each_takes():
    assert len(BLOCKS) >= 3
    missing = [f"block {i} ({first})" for i, first, _, stated in BLOCKS if stated is None]
    assert not missing, f"README.md: no stated time before {missing}"


@pytest.mark.parametrize("block", [_param(b) for b in BLOCKS])
def test_the_readme_block_runs_as_written(block, tmp_path):
    i, first, code, stated = block
    (tmp_path / "campaigns").symlink_to(ROOT / "campaigns", target_is_directory=True)
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "src"), env.get("PYTHONPATH", "")])
    env.pop("PYTHONSTARTUP", None)
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=max(600.0, 20 * stated))
    assert proc.returncode == 0, (f"README.md python block {i} ({first}) failed:\n"
                                  f"{proc.stderr[-3000:]}")
