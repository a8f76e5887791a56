"""``gearopt report``: rebuild a run folder's report."""

from __future__ import annotations

from pathlib import Path

from gearopt.errors import InputError


def add_parser(subparsers):
    """Add ``gearopt report`` to an argparse ``subparsers`` object."""
    rp = subparsers.add_parser("report", help="rebuild report.html of a run folder")
    rp.add_argument("run_dir")
    rp.set_defaults(func=cmd_report)
    return rp

def cmd_report(args):
    from gearopt.api import build_report

    run_dir = Path(args.run_dir)
    for name in ("campaign.yaml", "pareto.csv", "selected.csv", "evaluations.parquet"):
        if not (run_dir / name).is_file():
            raise InputError(f"{run_dir}: not a run folder ({name} missing)")
    print(build_report(run_dir))
    return 0
