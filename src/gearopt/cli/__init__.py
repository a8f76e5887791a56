"""The ``gearopt`` command: argparse and printing only, one module per command."""


def main(argv=None):
    """Entry point of the ``gearopt`` command (:func:`gearopt.cli.main.main`)."""
    from gearopt.cli.main import main as _main

    return _main(argv)
