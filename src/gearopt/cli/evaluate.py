"""``gearopt evaluate``: one design or a CSV batch."""

from __future__ import annotations

import json
import sys
import time

from gearopt.errors import InputError


def add_parser(subparsers):
    """Add ``gearopt evaluate`` to an argparse ``subparsers`` object."""
    e = subparsers.add_parser(
        "evaluate", help="evaluate a design (YAML or shipped name) or a CSV of designs",
        description="Evaluate the constraints and objectives of one design (a design YAML or a "
                    "shipped name, see gearopt designs) and print its metrics, or of every row "
                    "of a CSV of designs into a metrics CSV.")
    e.add_argument("design", help="design YAML, shipped design name, or DESIGNS.csv")
    e.add_argument("--json", action="store_true", help="print the metrics as JSON")
    e.add_argument("--out", help="metrics CSV for a batch")
    e.add_argument("--overwrite", action="store_true", help="replace an existing --out file")
    e.set_defaults(func=cmd_evaluate)
    return e


def cmd_evaluate(args):
    target = str(args.design)
    if target.lower().endswith(".csv"):
        from gearopt.inputs.batch import evaluate_csv

        if not args.out:
            raise InputError("evaluate DESIGNS.csv needs --out METRICS.csv")
        t0 = time.perf_counter()
        out, n = evaluate_csv(target, args.out, overwrite=args.overwrite)
        dt = time.perf_counter() - t0
        print(f"{n} designs -> {out} ({dt:.2f} s, {n / max(dt, 1e-9):,.0f} designs/s)",
              file=sys.stderr)
        return 0
    from gearopt.inputs.design import evaluate_any

    rec = evaluate_any(target)
    if args.json:
        print(json.dumps(rec, indent=2))
    else:
        width = max(len(k) for k in rec)
        for k, v in rec.items():
            if isinstance(v, float):
                v = f"{v:.6g}"
            print(f"{k:<{width}}  {v}")
    return 0
