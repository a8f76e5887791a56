"""``gearopt designs``: list the shipped reference designs."""

from __future__ import annotations


def add_parser(subparsers):
    """Add ``gearopt designs`` to an argparse ``subparsers`` object."""
    d = subparsers.add_parser(
        "designs", help="list the shipped reference designs",
        description="List the names of the shipped reference designs, one a line; each can "
                    "stand for a design file in evaluate, profile, geometry, simulate, ripple "
                    "and map.")
    d.set_defaults(func=cmd_designs)
    return d


def cmd_designs(args):
    """Run ``gearopt designs``; returns the exit status (0)."""
    from gearmodel.data.design_files import parameter_set_names

    for name in parameter_set_names():
        print(name)
    return 0
