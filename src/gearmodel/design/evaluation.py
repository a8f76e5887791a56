"""Vectorized evaluation of asymmetric involute pump designs for one tooth count.

The pipeline of Section 8.1: profile (Eqs 1-18) -> meshing (Eqs 19-28, 68-70) -> constraints
(Eqs 291-302) and objectives (Eqs 303-306). One call evaluates an ``(n, 7)`` array of designs
in module units; nothing loops over designs.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from gearmodel.design import constraints as con
from gearmodel.design.objectives import (
    OBJECTIVE_CAP,
    of1_non_uniformity,
    of2_volume_per_displacement,
)
from gearmodel.kinematics.analytic import flow_peak_to_peak, mean_flow
from gearmodel.meshing.contact import (
    backlash_check,
    contact_ratio,
    dual_flank_pitch_radius,
    tip_width,
)
from gearmodel.profiles.involute import addendum_radius, base_radius, root_radius
from gearmodel.profiles.undercut import undercut_radius

#: design variables in column order (module units, radians)
VARIABLES = ("x", "ha", "hb", "alpha_d", "alpha_c", "rho_d", "rho_c")
#: the same variables as files and reports name them (pressure angles in degrees)
USER_VARIABLES = tuple(f"{v}_deg" if v.startswith("alpha") else v for v in VARIABLES)

#: value written in place of a non-finite intermediate (the design is then infeasible)
_SENTINEL = 1e6


@dataclass
class InvoluteEvaluation:
    """Derived quantities, constraint margins and objectives of ``n`` designs.

    All lengths in module units, angles in radians. ``G`` has one column per name in
    ``constraint_names`` (``G <= 0`` satisfied); ``F`` holds OF1 and OF2.
    """

    teeth: int
    X: np.ndarray
    outer_radius: np.ndarray
    root_radius: np.ndarray
    base_radius_drive: np.ndarray
    base_radius_coast: np.ndarray
    r_uc_drive: np.ndarray
    r_uc_coast: np.ndarray
    g_drive: np.ndarray
    g_coast: np.ndarray
    undercut_drive: np.ndarray
    undercut_coast: np.ndarray
    pitch_radius_dual_flank: np.ndarray
    dual_flank_exists: np.ndarray
    contact_ratio: np.ndarray
    backlash_check: np.ndarray
    tip_width: np.ndarray
    root_clearance: np.ndarray
    mean_flow: np.ndarray
    peak_to_peak: np.ndarray
    F: np.ndarray
    G: np.ndarray
    constraint_names: tuple
    finite: np.ndarray = field(repr=False)

    @property
    def of1(self):
        return self.F[:, 0]

    @property
    def of2(self):
        return self.F[:, 1]

    @property
    def cv(self):
        """Constraint violation: sum of the positive margins."""
        return np.maximum(self.G, 0.0).sum(axis=1)

    @property
    def feasible(self):
        return np.all(self.G <= 0.0, axis=1) & self.finite

    def reasons(self, i):
        """Names of the violated constraints of design ``i`` (empty when feasible)."""
        return reason_lists(self.constraint_names, self.G[i:i + 1] > 0.0, ~self.finite[i:i + 1])[0]


def reason_lists(names, violated, nonfinite, extra=()):
    """Reasons per design: the names of its violated constraints (in column order), then
    "non-finite geometry" and any ``extra`` ``(label, mask)`` that applies.

    Built once per distinct violation pattern, so a large batch costs little more than its
    number of distinct patterns.
    """
    labels = list(names) + ["non-finite geometry"] + [lab for lab, _ in extra]
    flags = np.column_stack([np.asarray(violated, dtype=bool), np.asarray(nonfinite, dtype=bool)]
                            + [np.asarray(m, dtype=bool) for _, m in extra])
    if flags.shape[0] == 0:
        return []
    # one integer code per pattern (bit k = label k): a 1-D unique is far cheaper than rows
    codes = flags.astype(np.int64) @ (np.int64(1) << np.arange(flags.shape[1], dtype=np.int64))
    patterns, inverse = np.unique(codes, return_inverse=True)
    texts = [[lab for k, lab in enumerate(labels) if (int(c) >> k) & 1] for c in patterns]
    return [list(texts[k]) for k in inverse.ravel()]


def as_design_matrix(X):
    """``(n, 7)`` float array from an array or a mapping of the :data:`VARIABLES`."""
    if isinstance(X, dict):
        X = np.column_stack([np.asarray(X[k], dtype=float).ravel() for k in VARIABLES])
    X = np.atleast_2d(np.asarray(X, dtype=float))
    if X.shape[-1] != len(VARIABLES):
        raise ValueError(f"design matrix needs {len(VARIABLES)} columns {VARIABLES}, got {X.shape[-1]}")
    return X


def evaluate(teeth, X, settings=None):
    """Evaluate designs of one tooth count.

    Parameters
    ----------
    teeth : int
        Number of teeth ``z`` of both gears (>= 3).
    X : array_like, shape (n, 7), or mapping
        Columns :data:`VARIABLES`: ``x``, ``h_a``, ``h_b`` [module units], ``alpha_d``,
        ``alpha_c`` [rad], ``rho_d``, ``rho_c`` [module units].
    settings : ConstraintSettings, optional

    Returns
    -------
    InvoluteEvaluation
        Never raises for finite or non-finite input values: whatever cannot be built is
        infeasible, and every output array is finite.
    """
    settings = settings or con.ConstraintSettings()
    z = int(teeth)
    if z < 3:
        raise ValueError(f"teeth must be an integer >= 3, got {teeth}")
    X = as_design_matrix(X)
    finite_in = np.all(np.isfinite(X), axis=1)
    Xs = np.where(finite_in[:, None], X, 0.0)
    x, ha, hb, ad, ac, rd, rc = Xs.T
    with np.errstate(all="ignore"):
        ra = addendum_radius(z, x, ha)
        rr = root_radius(z, x, hb)
        rbd = base_radius(z, ad)
        rbc = base_radius(z, ac)
        r_uc_d, g_d, uc_d = undercut_radius(z, x, hb, ad, rd, ra)
        r_uc_c, g_c, uc_c = undercut_radius(z, x, hb, ac, rc, ra)
        rw, exists, residual = dual_flank_pitch_radius(z, x, ad, ac)
        cr = contact_ratio(rw, rbd, r_uc_d, ra, ad)
        bc = backlash_check(rw, rbc, r_uc_c, ra, ad, ac)
        tw = tip_width(ra, z, x, ad, ac)
        q = mean_flow(ra, rw, ad, ac)
        delta = flow_peak_to_peak(ad, ac)
        F = np.column_stack([of1_non_uniformity(ra, rw, ad, ac),
                             of2_volume_per_displacement(ra, rw, ad, ac)])
        G = np.concatenate([
            con.explicit_margins(z, x, ha, hb, ad, ac, rd, rc),
            con.implicit_margins(settings, dual_residual=residual, tip_width=tw,
                                 contact_ratio=cr, pitch_radius=rw, root_radius=rr,
                                 outer_radius=ra, r_uc_d=r_uc_d, r_uc_c=r_uc_c, g_d=g_d,
                                 g_c=g_c, backlash_check=bc),
        ], axis=1)
    arrays = dict(outer_radius=ra, root_radius=rr, base_radius_drive=rbd, base_radius_coast=rbc,
                  r_uc_drive=r_uc_d, r_uc_coast=r_uc_c, g_drive=g_d, g_coast=g_c,
                  pitch_radius_dual_flank=rw, contact_ratio=cr, backlash_check=bc,
                  tip_width=tw, root_clearance=2.0 * rw - rr - ra, mean_flow=q,
                  peak_to_peak=delta)
    finite = finite_in & np.all(np.isfinite(G), axis=1) & np.all(np.isfinite(F), axis=1)
    for k, v in arrays.items():
        v = np.broadcast_to(v, (X.shape[0],)).astype(float)
        finite &= np.isfinite(v)
        arrays[k] = v
    for k, v in arrays.items():
        arrays[k] = np.where(finite, v, np.where(np.isfinite(v), v, _SENTINEL))
    F = np.where(finite[:, None] & np.isfinite(F), F, OBJECTIVE_CAP)
    G = np.where(np.isfinite(G), G, _SENTINEL)
    G[~finite, :] = np.maximum(G[~finite, :], 0.0)
    G[~finite, 0] = np.maximum(G[~finite, 0], 1.0)   # never feasible
    return InvoluteEvaluation(
        teeth=z, X=X, undercut_drive=uc_d, undercut_coast=uc_c,
        dual_flank_exists=exists & finite, F=F, G=G, constraint_names=settings.names(),
        finite=finite, **arrays)
