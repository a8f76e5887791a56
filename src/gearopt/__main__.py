"""``python -m gearopt``: the ``gearopt`` command."""

import sys

from gearopt.cli.main import main

sys.exit(main())
