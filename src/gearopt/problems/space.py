"""The Section 8.1 optimisation as a pymoo problem, one per tooth count."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gearmodel.design.constraints import explicit_margins

__all__ = ["DesignSpace", "TABLE14_BOUNDS"]

#: Table 14 bounds (module units; pressure angles in degrees at this edge)
from gearmodel.design.evaluation import USER_VARIABLES
from gearmodel.profiles import cosine

TABLE14_BOUNDS = {
    "x": (-1.0, 2.0),
    "ha": (0.0, 3.0),
    "hb": (0.0, 3.0),
    "alpha_d_deg": (0.0, 30.0),
    "alpha_c_deg": (0.0, 30.0),
    "rho_d": (0.0, 0.5),
    "rho_c": (0.0, 0.5),
}
ASYMMETRIC_VARS = USER_VARIABLES
SYMMETRIC_VARS = tuple(v for v in USER_VARIABLES if v not in ("alpha_c_deg", "rho_c"))
COSINE_VARS = ("beta",)
INVOLUTE_FAMILIES = ("involute-asymmetric", "involute-symmetric")


#: the families a design space is built for
FAMILIES = (*INVOLUTE_FAMILIES, "cosine")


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
    def create(cls, family="involute-asymmetric", bounds=None, teeth=None):
        """The space of ``family``; the cosine family's default ``beta`` bounds are Eqs 57 and
        49 for ``teeth`` (Section 8.2). An unknown family is refused (``ValueError``)."""
        if family not in FAMILIES:
            raise ValueError(f"family = {family!r}: allowed {', '.join(FAMILIES)}")
        if family == "cosine":
            b = {"beta": (cosine.beta_lower_bound(), float(cosine.beta_upper_bound(teeth)))}
            b.update({k: v for k, v in (bounds or {}).items() if k in COSINE_VARS and v})
            return cls(family, (("beta", tuple(map(float, b["beta"]))),))
        names = SYMMETRIC_VARS if family == "involute-symmetric" else ASYMMETRIC_VARS
        b = dict(TABLE14_BOUNDS)
        b.update({k: v for k, v in (bounds or {}).items() if k in TABLE14_BOUNDS})
        return cls(family, tuple((n, tuple(map(float, b[n]))) for n in names))

    @property
    def user_names(self):
        """Columns of a design in user units (pareto.csv, the evaluation log)."""
        return COSINE_VARS if self.family == "cosine" else ASYMMETRIC_VARS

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
        """``(n, 7)`` model variables from decision vectors ``(n, n_var)`` (cosine: ``beta``)."""
        X = np.atleast_2d(X)
        if self.family == "cosine":
            return X
        if self.symmetric:
            x, ha, hb, a, rho = X.T
            return np.column_stack([x, ha, hb, a, a, rho, rho])
        return X

    def to_user(self, X):
        """Decision vectors as a dict of columns in user units (degrees for the angles)."""
        M = self.to_model(X)
        if self.family == "cosine":
            return {"beta": M[:, 0]}
        return {"x": M[:, 0], "ha": M[:, 1], "hb": M[:, 2],
                "alpha_d_deg": np.degrees(M[:, 3]), "alpha_c_deg": np.degrees(M[:, 4]),
                "rho_d": M[:, 5], "rho_c": M[:, 6]}

    def explicit_ok(self, teeth, X):
        """Mask of decision vectors that satisfy the explicit constraints Eqs 291-297."""
        if self.family == "cosine":
            return np.ones(len(np.atleast_2d(X)), dtype=bool)
        M = self.to_model(X)
        return np.all(explicit_margins(teeth, *M.T) <= 0.0, axis=1)
