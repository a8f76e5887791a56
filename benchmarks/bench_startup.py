"""Start-up time of ``gearopt --help``: this tree against a baseline commit, in one run.

    python benchmarks/bench_startup.py [--baseline REF] [--repeats N]

The baseline's ``src/`` is exported from git (``git archive REF src``) into a temporary folder
and put first on ``PYTHONPATH``; both are timed in alternation (fresh interpreters, the median
of ``--repeats`` runs), and the ratio is printed. Then, for this tree, the cost of importing
what each command's ``run`` imports when it runs (the services), which the command modules
keep out of ``gearopt --help``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: the commit before the layering of gearopt (the storage layer, the lazy top-level face)
DEFAULT_BASELINE = "041d900"
HELP = "import sys; sys.argv = ['gearopt', '--help']; from gearopt.cli.main import main; main()"
PARSER = "from gearopt.cli.main import build_parser; build_parser()"
#: what the commands import when they run, kept out of start-up
DEFERRED = ("gearopt.services.simulate", "gearopt.services.ripple", "gearopt.services.geometry",
            "gearopt.services.opmap", "gearopt.services.verify", "gearopt.campaign.runner",
            "gearopt.campaign.grooves", "gearopt.inputs.batch")


def _seconds(code, src):
    env = {**os.environ, "PYTHONPATH": str(src)}
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], env=env, check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def _export(ref, into):
    archive = into / "src.tar"
    with archive.open("wb") as fh:
        subprocess.run(["git", "-C", str(ROOT), "archive", ref, "src"], stdout=fh, check=True)
    with tarfile.open(archive) as tar:
        tar.extractall(into, filter="data")
    return into / "src"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--baseline", default=DEFAULT_BASELINE, help="git ref of the baseline")
    p.add_argument("--repeats", type=int, default=15)
    args = p.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        base_src = _export(args.baseline, Path(tmp))
        new_src = ROOT / "src"
        _seconds(HELP, base_src), _seconds(HELP, new_src)          # warm the file cache
        base, new = [], []
        for _ in range(args.repeats):
            base.append(_seconds(HELP, base_src))
            new.append(_seconds(HELP, new_src))
    b, n = statistics.median(base), statistics.median(new)
    empty = statistics.median(_seconds("pass", new_src) for _ in range(args.repeats))
    print(f"gearopt --help: baseline {args.baseline} {b * 1e3:.0f} ms, this tree {n * 1e3:.0f} ms "
          f"(ratio {b / n:.2f}; a bare interpreter {empty * 1e3:.0f} ms)")
    print("imports the commands defer until they run (this tree, on top of the parser):")
    k = max(3, args.repeats // 3)
    parser = statistics.median(_seconds(PARSER, new_src) for _ in range(k))
    for module in DEFERRED:
        t = statistics.median(_seconds(f"{PARSER}; import {module}", new_src) for _ in range(k))
        print(f"  {module:32s} +{(t - parser) * 1e3:6.0f} ms")


if __name__ == "__main__":
    main()
