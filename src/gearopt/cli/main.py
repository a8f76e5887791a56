"""Command line: ``gearopt run | evaluate | report | profile | geometry | simulate | designs``.

Each command lives in its own module of :mod:`gearopt.cli` with an ``add_parser(subparsers)``;
the work is done by :mod:`gearopt.services` and the other packages, the command modules only
parse and print. Input errors print one line naming the key and exit with status 2; nothing is
written.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from gearopt.errors import GearModelError, InputError

#: command modules of :mod:`gearopt.cli`, in the order of ``gearopt --help``
COMMANDS = ("run", "evaluate", "report", "profile", "geometry", "simulate", "ripple", "map",
            "verify",
            "designs")


def build_parser():
    """The argparse parser of every ``gearopt`` command."""
    p = argparse.ArgumentParser(prog="gearopt", description="External gear pump design and optimisation")
    sub = p.add_subparsers(dest="command", required=True)
    for name in COMMANDS:
        importlib.import_module(f"gearopt.cli.{name}").add_parser(sub)
    return p


def main(argv=None):
    """Run ``gearopt`` with ``argv`` (default: ``sys.argv[1:]``); returns the exit status."""
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except InputError as exc:
        print(f"gearopt: error: {exc}", file=sys.stderr)
        return 2
    except GearModelError as exc:           # a geometry or a simulation that failed
        print(f"gearopt: failed: {str(exc).splitlines()[0]}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("gearopt: interrupted", file=sys.stderr)
        return 130
