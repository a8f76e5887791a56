"""Peak memory of a 2^20-design Sobol search for one tooth count (goal <= 2 GB).

Runs the campaign (Sobol stage and outputs only: ``generations: 0``) in a child process on
one core and reads the child's peak resident set size. The Sobol designs are evaluated in
chunks of 2^16 points and streamed to the run folder, and the outputs are built part by part,
so the peak does not grow with the number of designs. Also prints the same for 2^17 designs
in the same way, as the baseline of the ratio.

Run: ``python benchmarks/bench_memory.py [--log2 20]``.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import textwrap
import time


def peak_mb(n_designs):
    code = textwrap.dedent(f"""
        import tempfile
        from gearopt.inputs.campaign import Campaign
        from gearopt.campaign.runner import run_campaign
        c = Campaign(name="mem", teeth=[14], sobol={{"n_designs": {n_designs}}},
                     nsga2={{"generations": 0}}, n_jobs=1)
        with tempfile.TemporaryDirectory() as d:
            run_campaign(c, out_dir=d, verbose=False, report=False)
        import resource
        print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
    """)
    t = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)
    dt = time.perf_counter() - t
    return int(out.stdout.split()[-1]) / 1024.0, dt     # ru_maxrss is in KiB on Linux


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--log2", type=int, default=20)
    args = ap.parse_args()
    base, t_base = peak_mb(1 << 17)
    big, t_big = peak_mb(1 << args.log2)
    print(f"Sobol 2^17 designs: peak RSS {base:,.0f} MB ({t_base:.1f} s)")
    print(f"Sobol 2^{args.log2} designs: peak RSS {big:,.0f} MB ({t_big:.1f} s) "
          f"(goal <= 2048 MB: {big / 2048:.2f} of it; {big / base:.2f}x the 2^17 peak for "
          f"{2 ** (args.log2 - 17)}x the designs)")


if __name__ == "__main__":
    main()
