"""Checks every campaign kind makes before it starts anything (no worker, no run folder):
the processes asked for on the command line and where the run folder will go."""

from __future__ import annotations

from gearopt.storage.atomic import check_writable
from gearopt.storage.execution import check_n_jobs

__all__ = ["check_output", "run_jobs"]


def run_jobs(campaign, n_jobs=None):
    """The processes of a run: the campaign's ``n_jobs``, or ``n_jobs`` (``run --n-jobs``)
    checked with the campaign file's rule (-1, or 1 .. 256 processes)."""
    if n_jobs is None:
        return campaign.n_jobs
    return check_n_jobs(n_jobs, "run: --n-jobs: ")


def check_output(campaign, out_dir=None):
    """Refuse a parent of the new run folder that is a file or cannot be written:
    ``out_dir`` (``run --out``) or, without it, the campaign's ``output``."""
    if out_dir is not None:
        check_writable(out_dir, "run: --out", folder=True)
    else:
        check_writable(campaign.output, "output", folder=True)
