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
COSINE_VARS = ("beta",)
INVOLUTE_FAMILIES = ("involute-asymmetric", "involute-symmetric")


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
        49 for ``teeth`` (Section 8.2)."""
        if family == "cosine":
            from gearmodel import cosine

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

    def __init__(self, teeth, space=None):
        self.teeth = int(teeth)
        self.space = space or DesignSpace.create("cosine", None, teeth)
        self.settings = None
        super().__init__(n_var=1, n_obj=2, n_ieq_constr=2, xl=self.space.xl, xu=self.space.xu)

    @property
    def constraint_names(self):
        return self.NAMES

    def evaluate_model(self, X):
        from gearmodel import cosine
        from gearmodel.objectives import OBJECTIVE_CAP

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
        from gearmodel import cosine

        e = self.evaluate_model(X)
        beta = np.atleast_2d(X)[:, 0]
        return {"tip_radius": e.tip_radius,
                "equivalent_pressure_angle_deg": np.degrees(cosine.equivalent_pressure_angle(beta)),
                "beta_min": np.full(len(beta), cosine.beta_lower_bound()),
                "beta_max": np.full(len(beta), float(cosine.beta_upper_bound(self.teeth)))}, e.G


def make_problem(teeth, family="involute-asymmetric", bounds=None, settings=None):
    """The pymoo problem of ``family`` for one tooth count."""
    space = DesignSpace.create(family, bounds, teeth)
    if family == "cosine":
        return CosinePumpProblem(teeth, space)
    return InvolutePumpProblem(teeth, space, settings)


__all__ = ["make_problem", "CosinePumpProblem", "DesignSpace", "InvolutePumpProblem", "TABLE14_BOUNDS", "EXPLICIT"]
