"""``gearopt report``: rebuild a run folder's report."""

from __future__ import annotations


def add_parser(subparsers):
    """Add ``gearopt report`` to an argparse ``subparsers`` object."""
    rp = subparsers.add_parser("report", help="rebuild report.html of a run folder")
    rp.add_argument("run_dir")
    rp.set_defaults(func=cmd_report)
    return rp


def cmd_report(args):
    from gearopt.api import build_report

    print(build_report(args.run_dir))
    return 0
