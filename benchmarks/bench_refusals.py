"""How long a refusal takes: the bad inputs of issue 27, each in a fresh ``gearopt`` process.

    python benchmarks/bench_refusals.py [--repeats 3] [--limit 2.0]

A user who gives a bad input waits for the interpreter, the imports of the command and the
checks; the tests run the same cases in-process (``tests/gearopt/cli/test_bad_input_*.py``),
where the imports are paid once, so they cannot say how long a user waits. Here every case
runs as ``python -m gearopt ...`` in a scratch folder; printed: the best of ``--repeats``
wall times, the exit status, the error line, and the slowest case against ``--limit``
(issue 27: under 2 s). The machine's load is printed too: the seconds grow with it.

A case fails the run (exit status 1) when it does not end with status 2 and one
``gearopt...: error:`` line, when it leaves anything in its scratch folder, or when it is
slower than ``--limit``.

Measured on the development machine (2 cores, load average 1.3, ``--repeats 2``): all 26
cases refused in one line, the slowest ``map --scheduler bogus`` 1.54 s and ``map`` of
40,000 points 1.52 s (the simulation inputs' imports: about 0.9 s of each), ``simulate``
refusals 1.1-1.2 s, ``run`` refusals 0.4 s (the campaign's checks before its modules load),
``evaluate`` and ``profile`` 0.3-0.4 s.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
DESIGNS = ROOT / "src" / "gearmodel" / "data" / "designs"
CSV = ("name,family,teeth,module_mm,profile_shift,addendum_mm,dedendum_mm,"
       "pressure_angle_drive_deg,pressure_angle_coast_deg,fillet_radius_drive_mm,"
       "fillet_radius_coast_mm\ngear1,involute-symmetric,14,2.5,0.0,3.0,3.15,20,20,0.4,0.4\n")


def _files(folder):
    """The input files of the cases, written into ``folder``; returns their paths."""
    f = Path(folder)
    f.mkdir()
    (f / "binary.yaml").write_bytes(b"\x89PNG\r\n\x1a\n\x00\xff" * 50)
    (f / "designs.csv").write_text(CSV)
    (f / "taken").mkdir()
    (f / "taken" / "keep.txt").write_text("an earlier result\n")
    (f / "a-file").write_text("not a folder\n")
    gear1 = yaml.safe_load((DESIGNS / "gear1.yaml").read_text())
    ref3 = yaml.safe_load((DESIGNS / "ref3.yaml").read_text())
    cases = {"three-teeth.yaml": {**gear1, "teeth": 3},
             "bool.yaml": {**gear1, "addendum_mm": True},
             "nan.yaml": {**gear1, "addendum_mm": float("nan")},
             "cchgp3.yaml": {**ref3, "teeth": 3},
             "opening.yaml": {**ref3, "casing_opening_end_deg": 10.0}}
    for name, data in cases.items():
        (f / name).write_text(yaml.safe_dump(data))
    (f / "dup.yaml").write_text((DESIGNS / "gear1.yaml").read_text() + "teeth: 15\n")
    camp = yaml.safe_load((ROOT / "campaigns" / "quickstart.yaml").read_text())
    (f / "camp-out-file.yaml").write_text(yaml.safe_dump({**camp, "output": str(f / "a-file")}))
    return f


def cases(f):
    """``(label, argv)`` of each bad input (``f`` the folder of :func:`_files`)."""
    q = str(ROOT / "campaigns" / "quickstart.yaml")
    return [
        ("binary design file", ["evaluate", f / "binary.yaml"]),
        ("binary simulation file", ["simulate", f / "binary.yaml", "--out", f / "o"]),
        ("binary campaign file", ["run", f / "binary.yaml"]),
        ("evaluate --out unwritable", ["evaluate", f / "designs.csv", "--out", "/sys/x.csv"]),
        ("evaluate --out a folder", ["evaluate", f / "designs.csv", "--out", f / "taken",
                                     "--overwrite"]),
        ("profile --out unwritable", ["profile", "gear1", "--out", "/sys/x.csv"]),
        ("geometry --out unwritable", ["geometry", "ref2-spur", "--out", "/sys/x"]),
        ("simulate --out unwritable", ["simulate", "ref2-spur", "--out", "/sys/x"]),
        ("simulate --out taken", ["simulate", "ref2-spur", "--out", f / "taken"]),
        ("geometry --steps 1e7", ["geometry", "ref2-spur", "--steps", "10000000", "--out",
                                  f / "o"]),
        ("profile cutting --steps 1e7", ["profile", "gear1", "--generator", "cutting",
                                         "--steps", "10000000", "--out", f / "o.csv"]),
        ("3-tooth geometry", ["geometry", f / "three-teeth.yaml", "--out", f / "o"]),
        ("3-tooth cutting profile", ["profile", f / "three-teeth.yaml", "--generator",
                                     "cutting", "--out", f / "o.csv"]),
        ("map --scheduler bogus", ["map", "ref2-spur", "--speeds", "1500", "--pressures", "100",
                                   "--scheduler", "bogus", "--out", f / "o"]),
        ("map of 40,000 points", ["map", "ref2-spur", "--speeds", "1000:2000:200",
                                  "--pressures", "20:250:200", "--out", f / "o"]),
        ("campaign output is a file", ["run", f / "camp-out-file.yaml"]),
        ("run --n-jobs 0", ["run", q, "--n-jobs", "0", "--out", f / "o"]),
        ("run --n-jobs -5", ["run", q, "--n-jobs", "-5", "--out", f / "o"]),
        ("YAML boolean as a number", ["evaluate", f / "bool.yaml"]),
        ("NaN as a number", ["evaluate", f / "nan.yaml"]),
        ("duplicate key", ["evaluate", f / "dup.yaml"]),
        ("CCHGP with 3 teeth", ["simulate", f / "cchgp3.yaml", "--out", f / "o"]),
        ("casing_opening_end_deg 10", ["evaluate", f / "opening.yaml"]),
        ("a folder as a design", ["evaluate", f / "taken"]),
        ("ripple --n-jobs 0", ["ripple", "ref2-spur", "--n-jobs", "0", "--out", f / "o"]),
        ("unknown option", ["simulate", "ref2-spur", "--bogus", "--out", f / "o"]),
    ]


def run_case(argv, cwd):
    t0 = time.perf_counter()
    p = subprocess.run([sys.executable, "-m", "gearopt", *map(str, argv)], cwd=cwd,
                       capture_output=True, text=True, timeout=600)
    return time.perf_counter() - t0, p


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--limit", type=float, default=2.0, help="seconds allowed a refusal")
    args = ap.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    bad, worst = [], 0.0
    with tempfile.TemporaryDirectory() as tmp:
        f = _files(Path(tmp) / "inputs")
        for label, argv in cases(f):
            before = sorted(p.name for p in f.rglob("*"))
            best, p = min((run_case(argv, tmp) for _ in range(args.repeats)),
                          key=lambda r: r[0])
            lines = p.stderr.splitlines()
            ok = (p.returncode == 2 and len(lines) == 1 and ": error: " in lines[0]
                  and sorted(q.name for q in f.rglob("*")) == before
                  and not (f / "o").exists() and not (f / "o.csv").exists())
            worst = max(worst, best)
            if not ok or best > args.limit:
                bad.append(label)
            line = lines[-1] if lines else "(no message)"
            print(f"{best:5.2f} s  {'ok ' if ok else 'BAD'} {label:28s} {line[:110]}")
    print(f"slowest refusal {worst:.2f} s (limit {args.limit:g} s); "
          f"{'all refused in one line' if not bad else 'failed: ' + ', '.join(bad)}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
