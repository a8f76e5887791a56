"""Command line: ``gearopt run | evaluate | report | profile | geometry | simulate | ripple |
map | verify | designs``.

Each command lives in its own module of :mod:`gearopt.cli` with an ``add_parser(subparsers)``;
the work is done by :mod:`gearopt.services` and the other packages, the command modules only
parse and print (a short summary, or the JSON with ``--json``: :mod:`gearopt.cli.summary`).
Input errors print one line naming the key and exit with status 2; nothing is written. A
reader that goes away (``gearopt ... | head``) ends the command quietly with status 0.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

from gearopt.errors import GearModelError, InputError

#: command modules of :mod:`gearopt.cli`, in the order of ``gearopt --help``
COMMANDS = ("run", "evaluate", "report", "profile", "geometry", "simulate", "ripple", "map",
            "verify",
            "designs")


class _Version(argparse.Action):
    """``--version``: the installed distribution's version, looked up only when asked."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS,
                 help="print the version and exit"):
        super().__init__(option_strings, dest=dest, default=default, nargs=0, help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        from importlib.metadata import version

        print(f"gearopt {version('gearopt')}")
        parser.exit()


class _Parser(argparse.ArgumentParser):
    """argparse's parser with a one-line error: what was wrong and where the options are
    listed (argparse prints its whole usage block first; the sub-commands inherit this)."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (the options: {self.prog} --help)\n")


def build_parser():
    """The argparse parser of every ``gearopt`` command."""
    p = _Parser(prog="gearopt", description="External gear pump design and optimisation")
    p.add_argument("--version", action=_Version)
    sub = p.add_subparsers(dest="command", required=True,
                           help="the command; gearopt COMMAND --help describes its options")
    for name in COMMANDS:
        importlib.import_module(f"gearopt.cli.{name}").add_parser(sub)
    p.commands = sub.choices                # each command's parser, by name
    return p


def parse(argv=None):
    """The parsed ``argv``; an unknown option is refused by its command's parser, so that
    the one-line error points at ``gearopt COMMAND --help``."""
    parser = build_parser()
    args, extra = parser.parse_known_args(argv)
    if extra:
        parser.commands[args.command].error(f"unrecognized arguments: {' '.join(extra)}")
    return args


def main(argv=None):
    """Run ``gearopt`` with ``argv`` (default: ``sys.argv[1:]``); returns the exit status."""
    try:
        args = parse(argv)
        status = args.func(args)
        sys.stdout.flush()                  # a closed pipe fails here, not at the exit
        return status
    except InputError as exc:
        print(f"gearopt: error: {exc}", file=sys.stderr)
        return 2
    except GearModelError as exc:           # a geometry or a simulation that failed
        print(f"gearopt: failed: {str(exc).splitlines()[0]}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("gearopt: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:                 # the reader went away (gearopt ... | head)
        _silence()
        return 0


def _silence():
    """Point stdout and stderr at /dev/null, so that the interpreter's final flush of a closed
    pipe writes nothing and raises nothing (the reader is gone: nothing is lost)."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    for stream in (sys.stdout, sys.stderr):
        try:
            os.dup2(devnull, stream.fileno())
        except (AttributeError, OSError, ValueError):   # not a file (a test's StringIO)
            pass
    os.close(devnull)
