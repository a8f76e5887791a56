"""The ``gearopt`` command, one module per command: its argparse parser, the checks of its
options and the printing; the work is done by :mod:`gearopt.services` and the campaign
drivers."""


def main(argv=None):
    """Entry point of the ``gearopt`` command (:func:`gearopt.cli.main.main`)."""
    from gearopt.cli.main import main as _main

    return _main(argv)
