"""The involute pump problem of Section 8.1: one tooth count, a whole population per call."""

from __future__ import annotations

import numpy as np
from pymoo.core.problem import Problem

from gearmodel import ConstraintSettings, evaluate
from gearmodel.design.objectives import robust_of1
from gearopt.problems.space import DesignSpace

__all__ = ["InvolutePumpProblem"]


class InvolutePumpProblem(Problem):
    """Minimise OF1 (Eq 303) and OF2 (Eq 306) for one tooth count, subject to Eqs 291-302
    (and BC > 1, E10). Evaluates a whole population per call."""

    def __init__(self, teeth, space=None, settings=None, robust=()):
        #: ``(tolerance [m], module [m], samples)``: OF1 is the worst case over the centre
        #: distances from dual flank to dual flank + tolerance
        self.robust = tuple(robust or ())
        self.teeth = int(teeth)
        self.space = space or DesignSpace.create()
        self.settings = settings or ConstraintSettings()
        super().__init__(n_var=len(self.space.names), n_obj=2,
                         n_ieq_constr=len(self.settings.names()),
                         xl=self.space.xl, xu=self.space.xu)

    @property
    def constraint_names(self):
        return self.settings.names()

    def evaluate_model(self, X):
        """The full :class:`gearmodel.InvoluteEvaluation` of decision vectors ``X``."""
        return evaluate(self.teeth, self.space.to_model(X), self.settings)

    def _robust_of1(self, e):
        tol, module, samples = self.robust
        worst, single = robust_of1(e.outer_radius, e.pitch_radius_dual_flank, self.teeth,
                                   e.X[:, 0], e.X[:, 3], e.X[:, 4], tol, module, samples)
        worst = np.where(e.finite, np.maximum(worst, e.F[:, 0]), e.F[:, 0])
        return worst, single

    def _evaluate(self, X, out, *args, **kwargs):
        e = self.evaluate_model(X)
        F = e.F
        if self.robust:
            F = F.copy()
            F[:, 0], _ = self._robust_of1(e)
        out["F"] = F
        out["G"] = e.G

    def extra_columns(self, X):
        """Columns of the evaluation log besides the objectives: with ``robust``, the nominal
        OF1 (``of1_nominal``) and whether the contact mode changes within the tolerance band
        (``mode_change``)."""
        if not self.robust or len(X) == 0:
            return {}
        e = self.evaluate_model(X)
        _, single = self._robust_of1(e)
        return {"of1_nominal": e.F[:, 0], "mode_change": single & e.finite}

    def summary(self, X):
        """Columns of selected.csv besides the variables and objectives."""
        e = self.evaluate_model(X)
        return {"contact_ratio": e.contact_ratio, "tip_width": e.tip_width,
                "backlash_check": e.backlash_check,
                "pitch_radius_dual_flank": e.pitch_radius_dual_flank}, e.G
