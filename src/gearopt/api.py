"""Python API: everything the CLI does, without the CLI.

>>> from gearopt import api
>>> pair = api.load_design("gear1")
>>> api.evaluate_design(pair)["displacement_cc_rev"]          # doctest: +ELLIPSIS
24.82...
>>> campaign = api.load_campaign("campaigns/quickstart.yaml")  # doctest: +SKIP
>>> run_dir = api.run_campaign(campaign)                       # doctest: +SKIP
"""

from __future__ import annotations

from .batch import evaluate_csv as evaluate_designs
from .campaign import Campaign, load_campaign
from .design_io import evaluate_any, evaluate_design, load_design, parameter_set_names
from .runner import run_campaign


def build_report(run_dir):
    """Rebuild ``run_dir/report.html`` from the files of a finished run."""
    from .report import build_report as _build

    return _build(run_dir)


__all__ = ["Campaign", "load_campaign", "run_campaign", "load_design", "evaluate_design",
           "evaluate_any",
           "evaluate_designs", "parameter_set_names", "build_report"]
