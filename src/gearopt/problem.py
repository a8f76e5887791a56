"""The Section 8.1 optimisation as a pymoo problem, one per tooth count."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pymoo.core.problem import Problem

from gearmodel import ConstraintSettings, evaluate
from gearmodel.constraints import EXPLICIT, explicit_margins

#: Table 14 bounds (module units; pressure angles in degrees at this edge)
TABLE14_BOUNDS = {
    "x": (-1.0, 2.0),
    "ha": (0.0, 3.0),
    "hb": (0.0, 3.0),
    "alpha_d_deg": (0.0, 30.0),
    "alpha_c_deg": (0.0, 30.0),
    "rho_d": (0.0, 0.5),
    "rho_c": (0.0, 0.5),
}
ASYMMETRIC_VARS = ("x", "ha", "hb", "alpha_d_deg", "alpha_c_deg", "rho_d", "rho_c")
SYMMETRIC_VARS = ("x", "ha", "hb", "alpha_d_deg", "rho_d")


@dataclass(frozen=True)
class DesignSpace:
    """Decision variables of a family and their bounds (angles in degrees, as in Table 14).

    Decision vectors use radians for the angles; :meth:`to_model` maps them to the seven
    :data:`gearmodel.VARIABLES` (the symmetric family, Table 16, ties the coast angle and
    fillet radius to the drive ones).
    """

    family: str
    bounds: tuple

    @classmethod
    def create(cls, family="involute-asymmetric", bounds=None):
        names = SYMMETRIC_VARS if family == "involute-symmetric" else ASYMMETRIC_VARS
        b = dict(TABLE14_BOUNDS)
        b.update(bounds or {})
        return cls(family, tuple((n, tuple(map(float, b[n]))) for n in names))

    @property
    def names(self):
        return tuple(n for n, _ in self.bounds)

    @property
    def symmetric(self):
        return self.family == "involute-symmetric"

    def _scale(self):
        return np.array([math.pi / 180.0 if n.endswith("_deg") else 1.0 for n in self.names])

    @property
    def xl(self):
        return np.array([lo for _, (lo, _hi) in self.bounds]) * self._scale()

    @property
    def xu(self):
        return np.array([hi for _, (_lo, hi) in self.bounds]) * self._scale()

    def to_model(self, X):
        """``(n, 7)`` model variables from decision vectors ``(n, n_var)``."""
        X = np.atleast_2d(X)
        if self.symmetric:
            x, ha, hb, a, rho = X.T
            return np.column_stack([x, ha, hb, a, a, rho, rho])
        return X

    def to_user(self, X):
        """Decision vectors as a dict of columns in user units (degrees for the angles)."""
        M = self.to_model(X)
        return {"x": M[:, 0], "ha": M[:, 1], "hb": M[:, 2],
                "alpha_d_deg": np.degrees(M[:, 3]), "alpha_c_deg": np.degrees(M[:, 4]),
                "rho_d": M[:, 5], "rho_c": M[:, 6]}

    def explicit_ok(self, teeth, X):
        """Mask of decision vectors that satisfy the explicit constraints Eqs 291-297."""
        M = self.to_model(X)
        return np.all(explicit_margins(teeth, *M.T) <= 0.0, axis=1)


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


__all__ = ["DesignSpace", "InvolutePumpProblem", "TABLE14_BOUNDS", "EXPLICIT"]
