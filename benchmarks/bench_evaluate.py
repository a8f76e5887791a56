"""Design-evaluation speed: vectorized population call vs a per-design loop, and the batch CLI.

Run: ``python benchmarks/bench_evaluate.py [--n 100000] [--loop 2000]``. Prints the
vectorized rate (all constraints and objectives of Eqs 291-306, one tooth count, one core),
the per-design loop rate over the same model in the same process, their ratio, and the
end-to-end rate of ``gearopt evaluate DESIGNS.csv --out METRICS.csv`` (a fresh process:
interpreter start, CSV read, evaluation, CSV write). Goals on the 2-core CI machine:
>= 200k designs/s, >= 50x the loop, CLI >= 50k designs/s.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from gearmodel import evaluate
from gearopt.problems.involute import InvolutePumpProblem
from gearopt.search.sobol import explicit_sobol


def best_of(fn, repeats):
    best = np.inf
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=100_000)
    ap.add_argument("--loop", type=int, default=2000)
    ap.add_argument("--teeth", type=int, default=14)
    ap.add_argument("--cli-rows", type=int, default=200_000)
    args = ap.parse_args()

    problem = InvolutePumpProblem(args.teeth)
    X, _ = explicit_sobol(problem, args.n, seed=1)       # Table 14 box, Eqs 291-297 hold
    M = problem.space.to_model(X)
    t_vec = best_of(lambda: evaluate(args.teeth, M), 3)
    rate_vec = len(M) / t_vec
    rows = M[: args.loop]
    t_loop = best_of(lambda: [evaluate(args.teeth, r[None, :]) for r in rows], 1)
    rate_loop = len(rows) / t_loop
    print(f"vectorized: {len(M)} designs in {t_vec:.3f} s = {rate_vec:,.0f} designs/s (goal >= 200,000)")
    print(f"per-design loop: {len(rows)} designs in {t_loop:.3f} s = {rate_loop:,.0f} designs/s")
    print(f"ratio vectorized / loop: {rate_vec / rate_loop:.0f}x (goal >= 50x)")

    # batch CLI end to end, in a fresh process
    rng = np.random.default_rng(2)
    n = args.cli_rows
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / "designs.csv"
        teeth = rng.integers(12, 20, n)
        cols = {
            "teeth": teeth, "module_mm": np.full(n, 2.5),
            "profile_shift": rng.uniform(-1, 2, n), "addendum": rng.uniform(0.5, 2.0, n),
            "dedendum": rng.uniform(0.5, 2.0, n),
            "pressure_angle_drive_deg": rng.uniform(15, 30, n),
            "pressure_angle_coast_deg": rng.uniform(10, 15, n),
            "fillet_radius_drive": rng.uniform(0, 0.5, n),
            "fillet_radius_coast": rng.uniform(0, 0.5, n), "width_mm": np.full(n, 30.0),
        }
        with open(src, "w") as f:
            f.write(",".join(cols) + "\n")
            np.savetxt(f, np.column_stack(list(cols.values())), delimiter=",", fmt="%.10g")
        out = Path(tmp) / "metrics.csv"
        env = dict(os.environ)
        t = time.perf_counter()
        subprocess.run([sys.executable, "-m", "gearopt.cli", "evaluate", str(src), "--out", str(out)],
                       check=True, env=env, capture_output=True)
        t_cli = time.perf_counter() - t
        t = time.perf_counter()
        subprocess.run([sys.executable, "-c", "import gearopt.cli, gearopt.inputs.batch"], check=True)
        t_start = time.perf_counter() - t
    print(f"batch CLI: {n} designs end to end in {t_cli:.2f} s = {n / t_cli:,.0f} designs/s "
          f"(goal >= 50,000; of which {t_start:.2f} s interpreter start and imports)")


if __name__ == "__main__":
    main()
