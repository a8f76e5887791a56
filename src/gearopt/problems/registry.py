"""The problem of a family and tooth count."""

from __future__ import annotations

from gearopt.problems.cosine import CosinePumpProblem
from gearopt.problems.involute import InvolutePumpProblem
from gearopt.problems.space import DesignSpace

__all__ = ["make_problem"]


def make_problem(teeth, family="involute-asymmetric", bounds=None, settings=None, robust=()):
    """The pymoo problem of ``family`` for one tooth count (``robust``: see
    :class:`gearopt.problems.involute.InvolutePumpProblem`)."""
    space = DesignSpace.create(family, bounds, teeth)
    if family == "cosine":
        return CosinePumpProblem(teeth, space)
    return InvolutePumpProblem(teeth, space, settings, robust=robust)
