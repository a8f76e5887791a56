"""The bounds of the design variables and the tooth counts of a campaign file (kinematic and
pump campaigns): allowed ranges named in every error."""

from __future__ import annotations

import math

from pydantic import field_validator

from gearopt.inputs.common import Strict
from gearopt.problems.space import TABLE14_BOUNDS

__all__ = ["BOUND_LIMITS", "TEETH_LIMITS", "Bounds", "check_teeth", "tooth_range"]

#: allowed range of each variable bound (module units, degrees)
BOUND_LIMITS = {"x": (-3, 5), "ha": (0, 5), "hb": (0, 5), "alpha_d_deg": (0, 45),
                "alpha_c_deg": (0, 45), "rho_d": (0, 1.5), "rho_c": (0, 1.5), "beta": (0.5, 5)}
TEETH_LIMITS = (3, 200)


def _check_bound(value, info):
    if value is None:
        return value
    lo, hi = value
    amin, amax = BOUND_LIMITS[info.field_name]
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise ValueError(f"bounds must be finite numbers within [{amin}, {amax}], got [{lo}, {hi}]")
    if not lo < hi:
        raise ValueError(f"lower bound {lo} must be below upper bound {hi}")
    if lo < amin or hi > amax:
        raise ValueError(f"bounds [{lo}, {hi}] must lie within [{amin}, {amax}]")
    return value



class Bounds(Strict):
    x: tuple[float, float] | None = None
    ha: tuple[float, float] | None = None
    hb: tuple[float, float] | None = None
    alpha_d_deg: tuple[float, float] | None = None
    alpha_c_deg: tuple[float, float] | None = None
    rho_d: tuple[float, float] | None = None
    rho_c: tuple[float, float] | None = None
    #: cosine family: beta = A/m (default: Eq 57 to Eq 49 for each tooth count)
    beta: tuple[float, float] | None = None

    _bounds = field_validator(*BOUND_LIMITS)(_check_bound)

    def resolved(self, family="involute-asymmetric"):
        given = {k: tuple(v) for k, v in self.model_dump().items() if v is not None}
        if family == "cosine":
            return {k: v for k, v in given.items() if k == "beta"}
        out = dict(TABLE14_BOUNDS)
        out.update({k: v for k, v in given.items() if k != "beta"})
        return out



def tooth_range(v):
    """A tooth-count list, or a range ``{from: A, to: B}`` expanded to ``A .. B``."""
    lo, hi = TEETH_LIMITS
    if isinstance(v, dict):
        extra = sorted(map(str, set(v) - {"from", "to"}))
        if extra or not {"from", "to"} <= set(v):
            raise ValueError("a range needs exactly the keys 'from' and 'to' "
                             f"(whole numbers within [{lo}, {hi}])")
        a, b = v["from"], v["to"]
        if not all(isinstance(t, int) and not isinstance(t, bool) for t in (a, b)):
            raise ValueError(f"'from' and 'to' must be whole numbers within [{lo}, {hi}]")
        if b < a:
            raise ValueError(f"'to' ({b}) must be >= 'from' ({a})")
        return list(range(a, b + 1))
    return v


def check_teeth(v):
    """At least one tooth count, each within :data:`TEETH_LIMITS`, none repeated."""
    lo, hi = TEETH_LIMITS
    if not v:
        raise ValueError(f"needs at least one tooth count (whole numbers within [{lo}, {hi}])")
    bad = [z for z in v if not lo <= z <= hi]
    if bad:
        raise ValueError(f"tooth counts must lie within [{lo}, {hi}], got {bad}")
    if len(set(v)) != len(v):
        raise ValueError("tooth counts must not repeat")
    return v
