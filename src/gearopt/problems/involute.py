"""The involute pump problem of Section 8.1: one tooth count, a whole population per call."""

from __future__ import annotations

from pymoo.core.problem import Problem

from gearmodel import ConstraintSettings, evaluate
from gearopt.problems.space import DesignSpace

__all__ = ["InvolutePumpProblem"]


class InvolutePumpProblem(Problem):
    """Minimise OF1 (Eq 303) and OF2 (Eq 306) for one tooth count, subject to Eqs 291-302
    (and BC > 1, E10). Evaluates a whole population per call."""

    def __init__(self, teeth, space=None, settings=None):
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

    def _evaluate(self, X, out, *args, **kwargs):
        e = self.evaluate_model(X)
        out["F"] = e.F
        out["G"] = e.G

    def summary(self, X):
        """Columns of selected.csv besides the variables and objectives."""
        e = self.evaluate_model(X)
        return {"contact_ratio": e.contact_ratio, "tip_width": e.tip_width,
                "backlash_check": e.backlash_check,
                "pitch_radius_dual_flank": e.pitch_radius_dual_flank}, e.G
