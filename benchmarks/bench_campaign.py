"""Wall time of the shipped table15 campaign (z = 12..19, 2^17 Sobol designs and 1000 NSGA-II
generations per tooth count) with n_jobs = 2, against the 2-minute goal, and the same
campaign on one core in the same process for the parallel speed-up.

Run: ``python benchmarks/bench_campaign.py [--serial]``.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from gearopt.campaign.runner import run_campaign
from gearopt.inputs.campaign import load_campaign

ROOT = Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--campaign", default=str(ROOT / "campaigns" / "table15_asymmetric.yaml"))
    ap.add_argument("--serial", action="store_true", help="also time n_jobs = 1")
    args = ap.parse_args()
    c = load_campaign(args.campaign)
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        run_campaign(c, out_dir=tmp, n_jobs=2, verbose=False)
        t2 = time.perf_counter() - t
        print(f"{c.name}: {len(c.cases)} problems, n_jobs=2: {t2:.1f} s "
              f"(goal <= 120 s: {t2 / 120:.2f} of it)")
        if args.serial:
            t = time.perf_counter()
            run_campaign(c, out_dir=tmp, n_jobs=1, verbose=False)
            t1 = time.perf_counter() - t
            print(f"n_jobs=1: {t1:.1f} s; speed-up {t1 / t2:.2f}x on 2 cores")


if __name__ == "__main__":
    main()
