"""The radial tip gap from the tooth's real outline (replacing Table 6's flat-land law).

The gap between a tooth and the casing arc is a converging-diverging channel: the land (if
any) at the clearance ``h0``, then the flanks receding from the casing. Its leakage is the
lubrication integral of the Reynolds equation along the channel (pressure and Couette
flow), with the entrance and exit losses of a short channel added to the viscous drop.
One tooth's outline gives a *recession profile* ``delta(s)`` (how far the outline lies
below the tip circle at the casing arc length ``s`` from the tip); the gap is
``h(s) = h0 + delta(s)`` and every coefficient of the law follows from two integrals of it,
precomputed per design on a grid of clearances (:class:`TipGapLaw`), so that the
time-stepping stays table look-ups and array arithmetic.

References
----------
.. [1] The dissertation (``../shared/seed/dissertation.txt``), Table 6 (RL: ``h^3 b / (12 mu L)``
   with the tip-land width ``L``), Table 8 and Eq 177 (the CCHGP's rounded tips as modified
   orifices), Eq 180 (Couette-Poiseuille gap flow).
.. [2] I. E. Idelchik, *Handbook of Hydraulic Resistance*, 3rd ed., Diagram 3-1 (sharp-edged
   entrance from a large volume, ``zeta = 0.5``) and Diagram 4-1 (exit into a large volume,
   ``zeta = 1``).
.. [3] H. E. Merritt, *Hydraulic Control Systems*, Wiley, 1967, Section 3.2: the discharge
   coefficient of short passages, about 0.8.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["TipGapLaw", "gap_integrals", "outline_recession", "tip_gap_flow"]

#: entrance (sharp edge, 0.5) plus exit (1.0) loss coefficient of the tip channel [2]
TIP_LOSS = 1.5


def outline_recession(xy, teeth, depth=None):
    """Recession profile of one tooth of a gear outline below its tip circle.

    Parameters
    ----------
    xy : ndarray (M, 2)
        Closed gear outline (any rotation, any length unit) about the gear centre; the first
        ``M // teeth`` points are taken as one tooth pitch.
    teeth : int
        ``N``.
    depth : float, optional
        Keep the outline down to this depth below the tip circle (default: half the tooth
        height), where the gap is so wide that it adds nothing to the integrals.

    Returns
    -------
    s : ndarray (K,)
        Arc length on the tip circle from the highest point of the tooth (the land's middle),
        increasing in the outline's angle [length unit].
    delta : ndarray (K,)
        ``r_a - r(s)`` >= 0, the outline's depth below the tip circle [length unit].

    Notes
    -----
    The tooth is the part of the outline nearest the tip whose angle is monotone; ``r(theta)``
    of a tooth top is single-valued (the involute, cosine and circular-arc tips all are).
    The outline's own polygon is refined eight times by a cubic spline on every smooth piece
    between its corners (the land's edges, a pointed tip's apex: vertices where the slope
    turns at least three times more than at both neighbours), which keeps the corners sharp
    and puts the curved parts back on their curves: the chords of a rounded tip lie inside
    it by ``ds^2 / (8 R)``, and for Ref 3 (``R`` = 3.2 mm, 75 um points, 6 um clearance) that
    alone gave a pressure flow 5.5 % too high; refined, the cylinder-plane closed form is
    met within 0.2 %. :func:`gap_integrals` integrates the refined polygon exactly.
    """
    z = int(teeth)
    pts = np.asarray(xy, dtype=float)
    n = len(pts) // z
    # one pitch centred on the tooth with the largest radius
    r_all = np.hypot(pts[:, 0], pts[:, 1])
    top = int(np.argmax(r_all[:n]))
    idx = (np.arange(n) + top - n // 2) % len(pts)
    p = pts[idx]
    r = np.hypot(p[:, 0], p[:, 1])
    th = np.unwrap(np.arctan2(p[:, 1], p[:, 0]))
    ra = float(r.max())
    d = ra - r
    keep_depth = 0.5 * (ra - r.min()) if depth is None else float(depth)
    # grow the window from the top while the outline stays above the depth and monotone
    i = j = int(np.argmax(r))
    sign = np.sign(th[-1] - th[0]) or 1.0
    while i > 0 and d[i - 1] <= keep_depth and sign * (th[i] - th[i - 1]) >= 0.0:
        i -= 1
    while j < len(r) - 1 and d[j + 1] <= keep_depth and sign * (th[j + 1] - th[j]) >= 0.0:
        j += 1
    th, d = sign * th[i:j + 1], d[i:j + 1]
    land = th[d <= 1e-9 * ra]
    centre = 0.5 * (land.min() + land.max()) if land.size else th[np.argmin(d)]
    return _refine(ra * (th - centre), np.maximum(d, 0.0), 1e-9 * ra)


def _refine(s, d, tol, factor=8):
    """The polygon ``(s, d)`` refined ``factor`` times: cubic splines through the points of
    every smooth piece between corners, straight segments on the land and where a piece has
    fewer than four points (see :func:`outline_recession`)."""
    from scipy.interpolate import CubicSpline

    keep = np.concatenate([[True], np.diff(s) > 0.0])
    s, d = s[keep], d[keep]
    if len(s) < 4:
        return s, d
    m = np.diff(d) / np.diff(s)
    turn = np.abs(np.diff(m))                              # at the interior vertices
    nb = np.maximum(np.concatenate([[0.0], turn[:-1]]), np.concatenate([turn[1:], [0.0]]))
    corner = (turn > 3.0 * nb) & (turn > 1e-6)
    on_land = d <= tol
    cuts = {0, len(s) - 1}
    cuts.update(int(i) + 1 for i in np.flatnonzero(corner))
    cuts.update(int(i) for i in np.flatnonzero(on_land))
    cuts = sorted(cuts)
    out_s, out_d = [s[:1]], [d[:1]]
    t = np.linspace(0.0, 1.0, factor + 1)[1:]
    for a, b in zip(cuts[:-1], cuts[1:]):
        ss, dd = s[a:b + 1], d[a:b + 1]
        if b - a >= 3:
            sp = CubicSpline(ss, dd)
            fine = (ss[:-1, None] + np.diff(ss)[:, None] * t[None, :]).ravel()
            out_s.append(fine)
            out_d.append(np.maximum(sp(fine), 0.0))
        else:
            out_s.append(ss[1:])
            out_d.append(dd[1:])
    return np.concatenate(out_s), np.concatenate(out_d)


def gap_integrals(s, delta, h0, power):
    """``I_n(h0) = integral ds / (h0 + delta(s))^n`` of a piecewise-linear recession.

    Parameters
    ----------
    s, delta : ndarray (K,)
        Recession profile (:func:`outline_recession`) [m].
    h0 : array_like
        Clearance(s) at the tip [m], > 0.
    power : int
        ``n`` >= 2.

    Returns
    -------
    ndarray, shape of ``h0``
        ``I_n`` [m^(1 - n)].

    Notes
    -----
    Exact for the polygon: on a segment where ``delta`` rises linearly by ``d2 - d1`` over
    ``ds``, ``int ds / (h0 + delta)^n = ds [(h0 + d1)^(1-n) - (h0 + d2)^(1-n)] / ((n - 1)
    (d2 - d1))``, and ``ds / (h0 + d)^n`` on a flat segment.
    """
    h = np.asarray(h0, dtype=float)[..., None]
    ds = np.diff(s)
    d1, d2 = delta[:-1], delta[1:]
    dd = d2 - d1
    n = float(power)
    flat = np.abs(dd) <= 1e-9 * np.maximum(h, 1e-30)
    safe = np.where(flat, 1.0, dd)
    sloped = ds * ((h + d1) ** (1.0 - n) - (h + d2) ** (1.0 - n)) / ((n - 1.0) * safe)
    level = ds / (h + 0.5 * (d1 + d2)) ** n
    return np.sum(np.where(flat, level, sloped), axis=-1)


def tip_gap_flow(p_up, p_down, h0, s, delta, width, wall_speed, dynamic_viscosity, density,
                 loss=TIP_LOSS):
    """Leakage over one tooth tip [m^3/s]: Reynolds lubrication integral, Couette flow and
    the entrance / exit losses of the channel.

    Parameters
    ----------
    p_up, p_down : array_like
        Pressures before and after the tooth [Pa]; positive flow from ``p_up``.
    h0 : array_like
        Clearance at the tip [m] (<= 0: the tip touches the casing and seals).
    s, delta : ndarray
        Recession profile of the tooth [m] (:func:`outline_recession`), along the flow.
    width : array_like
        Channel width across the flow [m] (the face width over the tip).
    wall_speed : array_like
        Tip speed [m/s], positive from ``p_up`` to ``p_down`` (the casing is at rest).
    dynamic_viscosity, density : array_like
        ``mu`` [Pa s] and ``rho`` [kg/m^3].
    loss : float
        Entrance plus exit loss coefficient ``K`` (default 1.5: a sharp-edged entrance from
        the tooth space, 0.5, and the jet's kinetic energy lost in the next space, 1.0 [2]).

    Returns
    -------
    ndarray
        ``Q`` [m^3/s].

    Notes
    -----
    With ``q`` the flow per unit width, mass conservation along the channel and the
    Couette-Poiseuille profile (Eq 180 of [1], corrected) give
    ``dp/ds = 12 mu (U h / 2 - q) / h^3``; integrated over the tooth,
    ``Q = b [U I_2 / (2 I_3) + dp / (12 mu I_3)]`` with ``I_n = int ds / h^n``. For a flat land
    of length ``L`` between radial walls ``I_3 = L / h^3`` and ``I_2 / I_3 = h``: Table 6's
    ``h^3 b dp / (12 mu L)`` and the Couette flow ``U h b / 2``. The entrance and exit losses
    ``K rho v^2 / 2`` at the narrowest section (``v = Q_p / (b h0)``) are added to the viscous
    drop ``Q_p / C`` of the pressure flow ``Q_p`` (``C = b / (12 mu I_3)``) and the quadratic
    solved in its stable form

    ``Q_p = 2 C dp / (1 + sqrt(1 + 2 K rho C^2 |dp| / (b h0)^2))``.

    The combined law reduces to Table 6 where ``Re h / L`` is small (a wide land) and to an
    orifice of area ``b h0`` with discharge coefficient ``1 / sqrt(K) = 0.82`` (the classic
    short-tube value [3]) where the channel is short: a pointed tooth leaks through the wedge
    between its flanks, finitely, however small its land.
    """
    h0 = np.asarray(h0, dtype=float)
    open_ = h0 > 0.0
    h = np.where(open_, h0, 1.0)
    i3 = gap_integrals(s, delta, h, 3)
    i2 = gap_integrals(s, delta, h, 2)
    b = np.asarray(width, dtype=float)
    mu = np.asarray(dynamic_viscosity, dtype=float)
    dp = np.asarray(p_up, dtype=float) - np.asarray(p_down, dtype=float)
    C = b / (12.0 * mu * i3)
    area = b * h
    root = np.sqrt(1.0 + 2.0 * loss * np.asarray(density, dtype=float) * C ** 2 * np.abs(dp)
                   / np.where(area > 0.0, area, 1.0) ** 2)
    q = 2.0 * C * dp / (1.0 + root) + 0.5 * np.asarray(wall_speed, dtype=float) * b * i2 / i3
    return np.where(open_ & (b > 0.0), q, 0.0)


@dataclass(frozen=True)
class TipGapLaw:
    """The tip-gap law of one tooth precomputed on a grid of clearances.

    The network evaluates a gap as ``Q = 2 G dp / (mu (1 + sqrt(1 + rho X |dp| / mu^2)))
    + Cou omega`` (:func:`gearmodel.hydraulics.gap.conductance_flow`); this law gives, per
    unit width of the channel and for any clearance, ``G`` [m^3 per m of width], the
    Couette height ``I_2 / I_3`` [m] and the inertia factor ``X`` [m^2] (independent of the
    width), log-log interpolated between grid clearances.

    Parameters
    ----------
    s, delta : ndarray
        Recession profile of the tooth [m] (:func:`outline_recession`).
    cos_helix : float
        ``cos(beta_a)`` of the tip helix: the flow crosses the tip normal to the helix, so
        the channel's length element is ``ds cos(beta_a)`` (Eqs 192-193 of [1]).
    loss : float
        Entrance plus exit loss coefficient ``K`` (:func:`tip_gap_flow`).
    """

    s: np.ndarray
    delta: np.ndarray
    cos_helix: float = 1.0
    loss: float = TIP_LOSS

    #: clearances of the precomputed grid [m]: 1 nm to 5 mm, 48 per decade (log-log
    #: interpolation within 3e-5 of the direct integrals)
    GRID = np.logspace(-9.0, np.log10(5e-3), 323)

    def __post_init__(self):
        h = self.GRID
        sn = np.asarray(self.s, dtype=float) * self.cos_helix
        i3 = gap_integrals(sn, np.asarray(self.delta, dtype=float), h, 3)
        i2 = gap_integrals(sn, np.asarray(self.delta, dtype=float), h, 2)
        object.__setattr__(self, "_log", (np.log(h), np.log(1.0 / (12.0 * i3)),
                                          np.log(i2 / i3),
                                          np.log(self.loss / (72.0 * i3 ** 2 * h ** 2)
                                                 if self.loss > 0.0 else np.ones_like(h))))

    def coefficients(self, h0):
        """``(G, H_c, X)`` per unit width at clearances ``h0`` [m] (any shape): conductance
        ``1 / (12 I_3)`` [m^3/m], Couette height ``I_2 / I_3`` [m] and inertia factor
        ``K / (72 I_3^2 h0^2)`` [m^2]; all zero where ``h0 <= 0`` (a sealed tip)."""
        h0 = np.asarray(h0, dtype=float)
        lh, lg, lc, lx = self._log
        x = np.log(np.clip(h0, self.GRID[0], self.GRID[-1]))
        open_ = h0 > 0.0
        G = np.where(open_, np.exp(np.interp(x, lh, lg)), 0.0)
        Hc = np.where(open_, np.exp(np.interp(x, lh, lc)), 0.0)
        X = np.where(open_ & (self.loss > 0.0), np.exp(np.interp(x, lh, lx)), 0.0)
        return G, Hc, X

    @property
    def land(self):
        """Length of the flat land [m] (0 for a pointed or rounded tip)."""
        flat = np.asarray(self.delta) <= 1e-12
        return float(np.ptp(np.asarray(self.s)[flat])) if np.count_nonzero(flat) > 1 else 0.0
