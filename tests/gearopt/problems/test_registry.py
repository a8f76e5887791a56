"""``gearopt.problems.registry.make_problem``: the problem class, variables and constraints of
each family, bounds passed through to the design space."""

from __future__ import annotations

import math

import pytest

from gearmodel import ConstraintSettings
from gearopt.problems.cosine import CosinePumpProblem
from gearopt.problems.involute import InvolutePumpProblem
from gearopt.problems.registry import make_problem


@pytest.mark.parametrize("family, cls, n_var, n_constr", [
    ("involute-asymmetric", InvolutePumpProblem, 7, 15),
    ("involute-symmetric", InvolutePumpProblem, 5, 15),
    ("cosine", CosinePumpProblem, 1, 2),
])
def test_problem_of_each_family(family, cls, n_var, n_constr):
    p = make_problem(12, family)
    assert type(p) is cls and p.teeth == 12 and p.space.family == family
    assert (p.n_var, p.n_obj, p.n_ieq_constr) == (n_var, 2, n_constr)
    assert len(p.constraint_names) == n_constr
    assert list(p.xl) == list(p.space.xl) and list(p.xu) == list(p.space.xu)


def test_default_family_is_asymmetric():
    p = make_problem(16)
    assert isinstance(p, InvolutePumpProblem) and p.space.family == "involute-asymmetric"


def test_bounds_settings_and_robust_reach_the_problem():
    p = make_problem(13, "involute-symmetric", bounds={"alpha_d_deg": (15, 25)},
                     settings=ConstraintSettings(backlash_check=False), robust=(1e-5, 2e-3, 3))
    assert p.xl[3] == math.radians(15) and p.xu[3] == math.radians(25)
    assert "bc" not in p.constraint_names and p.n_ieq_constr == 14
    assert p.robust == (1e-5, 2e-3, 3)
    c = make_problem(9, "cosine", bounds={"beta": (1.08, 1.1)})
    assert (c.xl[0], c.xu[0]) == (1.08, 1.1)


def test_an_unknown_family_is_refused():
    """A family without a design space is refused with the allowed ones, not built as the
    asymmetric involute family under another name."""
    with pytest.raises(ValueError, match="allowed involute-asymmetric, involute-symmetric, cosine"):
        make_problem(12, "bogus")
