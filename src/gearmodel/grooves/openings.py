"""Lateral openings of the tooth spaces to the relief grooves (Eq 191, Figures 102-103, Table 5
rows HG/LG, Table 6 row HS), per face and phase step."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

from gearmodel.grooves.shapes import EMPTY, FACES, as_area
from gearmodel.numerics import wrap_angle

__all__ = ["LateralOpenings", "backflow_openings", "lateral_openings", "overlap_areas"]


# ----------------------------------------------------------------------------------------
# overlaps (Eq 191)
# ----------------------------------------------------------------------------------------
def _clean(polys):
    """Object array of polygons with missing entries empty and invalid ones made valid."""
    p = np.array(np.asarray(polys, dtype=object).ravel(), dtype=object)
    missing = shapely.is_missing(p)
    if missing.any():
        p[missing] = EMPTY
    bad = ~shapely.is_valid(p)
    if bad.any():
        p[bad] = shapely.make_valid(p[bad])
    return p


def _safe_area_of_intersection(polys, groove):
    try:
        return shapely.area(shapely.intersection(polys, groove))
    except shapely.errors.GEOSException:
        out = np.zeros(len(polys))
        for i, q in enumerate(polys):
            for cand in (q, shapely.make_valid(q), q.buffer(0)):
                try:
                    out[i] = shapely.area(shapely.intersection(cand, groove))
                    break
                except shapely.errors.GEOSException:
                    continue
        return out


def overlap_areas(polys, groove):
    """``Area[groove & polygon]`` for an array of polygons [module units squared].

    Parameters
    ----------
    polys : array_like of shapely geometries
        Chamber outlines; ``None`` counts as empty, invalid (self-intersecting) outlines are
        repaired with ``make_valid`` first.
    groove : shapely geometry

    Returns
    -------
    ndarray of float, shape of ``polys``
        Finite and non-negative; never raises for degenerate outlines (a GEOS failure on one
        outline falls back to its ``make_valid`` / ``buffer(0)`` repairs, else 0).
    """
    shape = np.shape(np.asarray(polys, dtype=object))
    p = _clean(polys)
    out = np.zeros(p.size)
    g = as_area(groove)
    if g.is_empty or p.size == 0:
        return out.reshape(shape)
    gb = g.bounds
    with np.errstate(invalid="ignore"):
        b = shapely.bounds(p)
        near = (b[:, 0] <= gb[2]) & (b[:, 2] >= gb[0]) & (b[:, 1] <= gb[3]) & (b[:, 3] >= gb[1])
    if near.any():
        shapely.prepare(g)
        a = _safe_area_of_intersection(p[near], g)
        out[near] = np.clip(np.nan_to_num(a, nan=0.0, posinf=0.0, neginf=0.0), 0.0, None)
    return out.reshape(shape)



def _source_info(source):
    phi = np.asarray(source.phi, dtype=float)
    teeth = getattr(source, "teeth", None)
    if teeth is None:
        teeth = source.geometry.teeth
    n = phi.size
    if n < 2 or not np.allclose(phi, 2.0 * np.pi * np.arange(n) / n, rtol=0.0, atol=1e-9):
        raise ValueError("lateral openings need the uniform grid phi_i = 2 pi i / n of "
                         "gearmodel.chambers.revolution.chamber_areas")
    return phi, n, int(teeth)


def _phase_grid(n, z):
    """Distinct pair phases (as :func:`gearmodel.chambers.revolution.chamber_areas` builds them) and the
    ``(n, N)`` index into them."""
    g = math.gcd(n, z)
    M = n * z // g
    num = (np.arange(n)[:, None] * z + np.arange(z)[None, :] * n) % (n * z)
    psi = wrap_angle(2.0 * np.pi * (np.arange(M) * g) / (n * z))
    return psi, num // g, M, g


def _shift_curve(f, steps):
    """Periodic curve ``f`` (uniform grid) evaluated at ``j + steps`` (linear interpolation)."""
    M = f.shape[0]
    k = math.floor(steps)
    t = steps - k
    if t < 1e-9:
        t = 0.0
    elif t > 1.0 - 1e-9:
        k, t = k + 1, 0.0
    i0 = (np.arange(M) + k) % M
    if t == 0.0:
        return f[i0]
    return (1.0 - t) * f[i0] + t * f[(i0 + 1) % M]


def _curves(source, geoms, psi):
    """Overlap curves ``{(key, gear): (M,)}`` of the pair-0 DCs at ``psi`` with ``geoms``."""
    polys = {1: _clean(source.dc_polygons(1, psi)), 2: _clean(source.dc_polygons(2, psi))}
    cache = {}
    out = {}
    for key, geom in geoms.items():
        wkb = None if geom.is_empty else shapely.to_wkb(geom)
        for gear in (1, 2):
            if wkb is None:
                out[key, gear] = np.zeros(psi.size)
                continue
            if (wkb, gear) not in cache:
                cache[wkb, gear] = overlap_areas(polys[gear], geom)
            out[key, gear] = cache[wkb, gear]
    return out


def _face_overlaps(source, geoms, rotation, method):
    """Per face the ``(n, N)`` overlaps of every space with each groove of ``geoms``.

    ``geoms`` maps ``(kind, face)`` to a geometry. Returns ``(phi, out, psi, curves)`` with
    ``out[(kind, face, gear)]`` of shape ``(n, N)`` and ``curves`` the unshifted overlap
    curves on the distinct pair phases ``psi``.
    """
    phi, n, z = _source_info(source)
    psi, idx, M, g = _phase_grid(n, z)
    theta = float(rotation)
    if not np.isfinite(theta):
        raise ValueError("rotation must be finite")
    if method not in ("interp", "exact"):
        raise ValueError(f"method = {method!r}: allowed 'interp' or 'exact'")
    base = _curves(source, geoms, psi)
    h = 2.0 * np.pi / M
    shifts = {"top": -0.5 * theta / h, "bottom": +0.5 * theta / h}      # in grid steps
    out = {}
    for face in FACES:
        s = shifts[face]
        keys = {k: v for k, v in geoms.items() if k[1] == face}
        aligned = abs(s - round(s)) < 1e-9
        if theta == 0.0:
            cur = {(k, gear): base[k, gear] for k in keys for gear in (1, 2)}
        elif aligned or method == "interp":
            cur = {(k, gear): _shift_curve(base[k, gear], s) for k in keys for gear in (1, 2)}
        else:
            # exact: chamber outlines at the shifted phases themselves
            psi_f = wrap_angle(2.0 * np.pi * (np.arange(M) * g) / (n * z) + s * h)
            cur = _curves(source, keys, psi_f)
        for (k, gear), c in cur.items():
            out[k[0], face, gear] = c[idx]
    return phi, out, psi, base


@dataclass
class LateralOpenings:
    """Relief-groove openings of every tooth space (Eq 191, Table 5), module units squared.

    Attributes
    ----------
    phi : ndarray (n,)
        Gear-1 rotation grid [rad].
    HG1, LG1, HG2, LG2 : ndarray (n, N)
        Openings of the gear-1 space ``k`` (DC1) and the gear-2 space paired with it (DC2) to
        the delivery (H) and suction (L) grooves, top + bottom plate.
    faces : dict
        ``(kind, face, gear) -> (n, N)`` single-face overlaps (``kind`` delivery/suction,
        ``face`` top/bottom, ``gear`` 1/2).
    psi : ndarray (M,)
        Distinct pair phases of the grid [rad] on which the overlap curves are computed.
    curves : dict
        ``((kind, face), gear) -> (M,)`` overlap curves at the unshifted phases ``psi``.
    rotation : float
        Helix rotation ``Theta`` [rad].
    method : str
    """

    phi: np.ndarray
    HG1: np.ndarray
    LG1: np.ndarray
    HG2: np.ndarray
    LG2: np.ndarray
    faces: dict
    psi: np.ndarray
    curves: dict
    rotation: float
    method: str

    def as_dict(self, module=None):
        """``{"HG1", "LG1", "HG2", "LG2"}``; in m^2 when ``module`` [m] is given (the form
        :func:`gearmodel.network.builder.build_network` takes)."""
        f = 1.0 if module is None else float(module) ** 2
        return {k: getattr(self, k) * f for k in ("HG1", "LG1", "HG2", "LG2")}


def lateral_openings(result, layout, rotation=None, method="interp"):
    """Lateral openings ``HG1, LG1, HG2, LG2`` of every tooth space and step (Eq 191).

    Parameters
    ----------
    result : ChamberResult or GeometryTable
        The transverse (spur) chamber model on the uniform grid ``phi_i = 2 pi i / n``
        (anything with ``phi``, ``dc_polygons(which, psi)`` and the tooth count); for a
        helical pump the spur result, not :func:`gearmodel.chambers.helical.helical_result`
        (whose areas are axial averages). A :class:`gearmodel.chambers.table.GeometryTable`
        snaps to its stored outlines, exact only when ``N`` divides ``n``.
    layout : GrooveLayout
    rotation : float, optional
        Helix rotation ``Theta`` [rad] (Eq 60); default ``result.rotation`` if present, else 0.
        The top plate sees the section at ``psi - Theta/2``, the bottom plate at
        ``psi + Theta/2`` (see the module docstring for the sign).
    method : {"interp", "exact"}
        Shifted faces (``Theta`` not a multiple of the phase-grid step): periodic linear
        interpolation of the overlap curves on the grid of distinct pair phases, or the chamber
        outlines re-evaluated at the shifted phases.

    Returns
    -------
    LateralOpenings
        Areas in module units squared; ``as_dict(module)`` for m^2.

    Notes
    -----
    The overlap of a space with a groove depends only on its pair phase, so each curve is
    computed once on the ``M = n N / gcd(n, N)`` distinct phases (``M = n`` when ``N | n``) with
    vectorized shapely (``shapely.intersection``/``shapely.area`` on object arrays, only for
    outlines whose bounding box meets the groove) and mapped onto ``(n, N)``. Outlines are
    repaired with ``make_valid`` where invalid; the result is always finite.

    Accuracy of ``interp``: a shift that is a multiple of the grid step ``h = 2 pi / M`` is
    exact (no interpolation). Otherwise the error is that of linear interpolation: at most
    ``h^2/8 max|f''|`` where the overlap curve is smooth, and up to the change of ``f`` over
    one grid step where it is not: the kinks where a space starts or stops overlapping a
    groove and, dominant, the jump of the Rule 2 switch of a space between its deformed and
    undeformed outline (a grid-dependent step of the chamber model itself). Measured for Ref 2
    spur with its Section 4.4 layout at ``Theta = 28.976 deg`` against ``method="exact"``:
    99th percentile of the error 4.2e-2, 8.8e-3, 1.9e-3 module units squared at
    ``n = 132, 264, 528`` (O(h^2); openings up to 2.03), maximum 0.12, 0.22, 0.09 in the step
    next to a Rule 2 jump of 0.73, 0.53, 0.43. The revolution mean of every curve is kept
    exactly (the interpolation weights are the same at every point of a uniform periodic
    grid), and a switching phase moves by at most one grid step. ``exact`` costs the chamber
    outlines at ``2 M`` more phases (about 15-20x the time of ``interp``).
    """
    if rotation is None:
        rotation = float(getattr(result, "rotation", 0.0) or 0.0)
    geoms = {(k, f): layout.groove(k, f) for k in ("delivery", "suction") for f in FACES}
    phi, out, psi, base = _face_overlaps(result, geoms, rotation, method)

    def tot(kind, gear):
        return out[kind, "top", gear] + out[kind, "bottom", gear]

    return LateralOpenings(phi=phi, HG1=tot("delivery", 1), LG1=tot("suction", 1),
                           HG2=tot("delivery", 2), LG2=tot("suction", 2), faces=out, psi=psi,
                           curves=base, rotation=float(rotation), method=method)


def backflow_openings(result, layout, rotation=None, method="interp"):
    """Backflow-groove overlaps and connection openings HS1, HS2 (Table 6).

    Parameters
    ----------
    result, layout, rotation, method
        As :func:`lateral_openings`; uses ``layout.backflow_top`` / ``backflow_bottom``.

    Returns
    -------
    dict of ndarray (n, N)
        ``O1``, ``O2``: overlap of the backflow groove(s) with gear-1 space ``k`` / the gear-2
        space of pair ``k`` (top + bottom) [module units squared]; ``HS1``, ``HS2``: opening of
        the connection between space ``k`` and space ``k + 1`` of the same gear (the space one
        pitch further along the rotation), taken per face as the smaller of the two overlaps
        (the groove is a series path through both) and summed over the faces. How the
        simulator turns these into a flow (Table 6: modified orifice) is its choice.
    """
    if rotation is None:
        rotation = float(getattr(result, "rotation", 0.0) or 0.0)
    geoms = {("backflow", f): layout.groove("backflow", f) for f in FACES}
    _, out, _, _ = _face_overlaps(result, geoms, rotation, method)
    res = {}
    for gear in (1, 2):
        top, bot = out["backflow", "top", gear], out["backflow", "bottom", gear]
        res[f"O{gear}"] = top + bot
        res[f"HS{gear}"] = (np.minimum(top, np.roll(top, -1, axis=1))
                            + np.minimum(bot, np.roll(bot, -1, axis=1)))
    return res
