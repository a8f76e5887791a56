"""The cosine-rack pump problem of Section 8.2 (Eq 307): beta per tooth count."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pymoo.core.problem import Problem

from gearmodel.design.objectives import OBJECTIVE_CAP
from gearmodel.profiles import cosine
from gearopt.problems.space import DesignSpace

__all__ = ["CosinePumpProblem"]


@dataclass
class CosineEvaluation:
    F: np.ndarray
    G: np.ndarray
    tip_radius: np.ndarray


class CosinePumpProblem(Problem):
    """Section 8.2: cosine-rack gears, one variable ``beta`` per tooth count.

    Objectives: OF1, the flow non-uniformity of Eq 308 (from Eq 307 over one pitch), and OF2,
    the bounding-box volume per mean flow as Eq 306 (``4 r_a (r_p + r_a) / Q_mean`` with the
    cosine tip radius). Constraints: ``beta >= `` Eq 57 (contact ratio) and ``beta <=`` Eq 49
    (no cusp), as margins named ``eq57`` and ``eq49``.
    """

    NAMES = ("eq57", "eq49")
    #: designs per block of the flow evaluation (bounds memory)
    BLOCK = 64

    def extra_columns(self, X):
        """No columns besides the objectives."""
        return {}

    def __init__(self, teeth, space=None):
        self.teeth = int(teeth)
        self.space = space or DesignSpace.create("cosine", None, teeth)
        self.settings = None
        super().__init__(n_var=1, n_obj=2, n_ieq_constr=2, xl=self.space.xl, xu=self.space.xu)

    @property
    def constraint_names(self):
        return self.NAMES

    def evaluate_model(self, X):
        beta = np.atleast_2d(X)[:, 0]
        z = self.teeth
        G = np.column_stack([cosine.beta_lower_bound() - beta,
                             beta - cosine.beta_upper_bound(z)])
        ok = np.isfinite(beta) & (beta > 0)
        b = np.where(ok, beta, 1.0)
        q, ptp, ra = np.empty_like(b), np.empty_like(b), np.empty_like(b)
        with np.errstate(all="ignore"):
            for lo in range(0, len(b), self.BLOCK):      # the flow grid is (designs, angles)
                sl = slice(lo, lo + self.BLOCK)
                q[sl] = cosine.mean_flow(z, b[sl])
                ptp[sl] = cosine.flow_peak_to_peak(z, b[sl])
                ra[sl] = cosine.tip_radius(z, b[sl])
            of1 = ptp / q
            of2 = 4.0 * ra * (z / 2.0 + ra) / q
        F = np.column_stack([of1, of2])
        F = np.where(np.isfinite(F) & (F > 0) & ok[:, None], np.minimum(F, OBJECTIVE_CAP),
                     OBJECTIVE_CAP)
        G = np.where(np.isfinite(G), G, 1.0)
        return CosineEvaluation(F=F, G=G, tip_radius=np.where(ok, ra, 0.0))

    def _evaluate(self, X, out, *args, **kwargs):
        e = self.evaluate_model(X)
        out["F"], out["G"] = e.F, e.G

    def summary(self, X):
        e = self.evaluate_model(X)
        beta = np.atleast_2d(X)[:, 0]
        return {"tip_radius": e.tip_radius,
                "equivalent_pressure_angle_deg": np.degrees(cosine.equivalent_pressure_angle(beta)),
                "beta_min": np.full(len(beta), cosine.beta_lower_bound()),
                "beta_max": np.full(len(beta), float(cosine.beta_upper_bound(self.teeth)))}, e.G
