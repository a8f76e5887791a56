"""``gearopt designs``: list the shipped reference designs."""

from __future__ import annotations


def add_parser(subparsers):
    """Add ``gearopt designs`` to an argparse ``subparsers`` object."""
    d = subparsers.add_parser("designs", help="list the shipped reference designs")
    d.set_defaults(func=cmd_designs)
    return d

def cmd_designs(args):
    from gearmodel.data.design_files import parameter_set_names

    for name in parameter_set_names():
        print(name)
    return 0
