"""``gearopt report``: rebuild a run folder's report."""

from __future__ import annotations


def add_parser(subparsers):
    """Add ``gearopt report`` to an argparse ``subparsers`` object."""
    rp = subparsers.add_parser(
        "report", help="rebuild report.html of a run folder",
        description="Rebuild report.html of a gearopt run folder from its files (pareto.csv, "
                    "selected.csv, evaluations.parquet, ...) and print its path.")
    rp.add_argument("run_dir", metavar="RUN_DIR", help="a gearopt run folder")
    rp.set_defaults(func=cmd_report)
    return rp


def cmd_report(args):
    """Run ``gearopt report``; returns the exit status (0)."""
    from gearopt.api import build_report

    print(build_report(args.run_dir))
    return 0
