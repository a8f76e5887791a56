"""``gearopt evaluate``: one design (a short summary of its metrics, or every metric with
``--json``) or a CSV batch into a metrics CSV."""

from __future__ import annotations

import sys
import time

from gearopt.errors import InputError

#: the refused rows of a batch printed one per line (the rest are counted)
MAX_REFUSED_LINES = 10


def add_parser(subparsers):
    """Add ``gearopt evaluate`` to an argparse ``subparsers`` object."""
    e = subparsers.add_parser(
        "evaluate", help="evaluate a design (YAML or shipped name) or a CSV of designs",
        description="Evaluate the constraints and objectives of one design (a design YAML or a "
                    "shipped name, see gearopt designs) and print its metrics, or of every row "
                    "of a CSV of designs into a metrics CSV.")
    e.add_argument("design", metavar="DESIGN",
                   help="design YAML, shipped design name (gearopt designs), or DESIGNS.csv "
                        "(one design per row)")
    e.add_argument("--json", action="store_true",
                   help="print every metric and constraint margin as JSON instead of the "
                        "short summary")
    e.add_argument("--out", metavar="METRICS.csv",
                   help="metrics CSV of a DESIGNS.csv batch (one row per design)")
    e.add_argument("--overwrite", action="store_true", help="replace an existing --out file")
    e.set_defaults(func=cmd_evaluate)
    return e


def cmd_evaluate(args):
    """Run ``gearopt evaluate``; returns the exit status (0)."""
    from gearopt.cli.summary import emit, evaluate_lines

    target = str(args.design)
    if target.lower().endswith(".csv"):
        from gearopt.inputs.batch import evaluate_csv

        if not args.out:
            raise InputError("evaluate DESIGNS.csv needs --out METRICS.csv")
        t0 = time.perf_counter()
        out, n, refused = evaluate_csv(target, args.out, overwrite=args.overwrite)
        dt = time.perf_counter() - t0
        print(f"{n} designs -> {out} ({dt:.2f} s, {n / max(dt, 1e-9):,.0f} designs/s)",
              file=sys.stderr)
        for row, why in refused[:MAX_REFUSED_LINES]:
            print(f"gearopt: data row {row} not evaluated: {why}", file=sys.stderr)
        if len(refused) > MAX_REFUSED_LINES:
            print(f"gearopt: {len(refused) - MAX_REFUSED_LINES} more rows not evaluated (their "
                  f"reasons are in the reasons column of {out})", file=sys.stderr)
        return 0
    from gearopt.inputs.design import evaluate_any

    rec = evaluate_any(target)
    emit(evaluate_lines(rec), rec, args.json)
    return 0
