"""Displacement chambers and numerical kinematic flow of continuous-contact helical gear pumps.

Section 3.3.2 (Eqs 76-77, Figures 60-62) and Section 4.1 (Eqs 91-92) of [1] for the
involute/circular-arc CCHGP of :mod:`gearmodel.profiles.cchgp` (Ref 3, Table 4), built on the
transverse chamber model of :mod:`gearmodel.chambers`.

Steps
-----
1. Transverse area curves (:func:`transverse_chambers`): the CCHGP gear outline
   (:func:`gearmodel.profiles.cchgp.gear_outline`, untruncated tip ``R + r``, ERRATA E19) goes through
   :meth:`gearmodel.chambers.placement.ChamberGeometry.from_outline` at the dual-flank centre distance
   ``2R`` with gear 2 turned by ``pi/N`` (a tooth of gear 2 centred in space 0 of gear 1 at
   ``phi = 0``; the numerical overlap scan of ``from_outline`` finds the same phase), and the
   rules of Sections 3.1-3.4 give per tooth space the DC area ``A(phi)``, the variable areas and
   the fixed port areas (:func:`gearmodel.chambers.revolution.chamber_areas`). Because the profiles are
   fully conjugate, the DC bounded by the contact on one flank and the gap segment on the other
   shrinks to zero area at the full engagement (tip arc on root arc, Section 3.3.2): that is the
   sealing phase of the space, found as the minimum of its area curve (:func:`sealing_phases`).
2. Axial integration with sealing surfaces (:func:`helical_volumes`): the section at height
   ``z`` (``0 <= z <= H``) is at the rotation ``phi_z = phi - Theta (z/H - 1/2)`` (Eq 73), so a
   space whose sealing phase ``s`` lies in ``[phi - Theta/2, phi + Theta/2]`` has its sealing
   surface at ``Z' = H (1/2 + (phi - s)/Theta)`` (Figure 62) and splits into the upper DC
   ``V1 = int_{Z'}^H A dz`` (sections before the full engagement, decreasing: outlet) and the
   lower DC ``V3 = int_0^{Z'} A dz`` (increasing: inlet), ``V2``/``V4`` likewise for the driven
   gear (Eq 76). A space without sealing surface is one DC, booked as ``V1`` before its
   sealing phase reaches the face and as ``V3`` after it has left (so that every volume is
   continuous in ``phi``). The variable volumes are the axial integrals of the variable areas
   (Eq 77).
3. Flow (:func:`kinematic_flow`): Eqs 91-92 with every one of the ``4N`` DCs booked by the sign
   of its own derivative (central differences, Section 4.2), the variable volumes on their own
   side; ``Q_out = -sum(dV < 0) - dV_var,out``, ``Q_in = sum(dV > 0) + dV_var,in``.

Units: module units (lengths over the transverse module ``m_t``), volumes per unit face width
(the axial mean of the areas), flows ``Q / (m_t^2 H omega)`` as in :mod:`gearmodel.kinematics.numerical`;
``FlowResult.displacement(m_t, H)`` gives the displacement per revolution.

Notes
-----
- Eq 91 of [1] books "``V1_i < 0``" (Eq 92) to the outlet; the conditions are on the volume
  derivatives and the outlet sum carries a minus sign (as Eqs 83-84); Eq 91 also swaps the
  inlet/outlet labels of the sums relative to Eqs 83-84. Implemented as in Eqs 83-84.
- The piston model is exact for the volume derivatives: the area vanishes on the sealing
  surface, so a sealed upper (lower) DC changes only through its end face,
  ``dV1/dphi = -A(phi - Theta/2)``, ``dV3/dphi = A(phi + Theta/2)`` (per unit width, over
  ``Theta``): the upper DC always decreases and the lower DC always increases (Section 3.3.2).
- The transverse DC exceeds the undeformed area before the undeformed shape is free of the
  other gear (``ChamberResult.needs_shift``: the parallel shift of Section 3.2.4 is not
  implemented); the area jumps at the Rule 2 transitions are balanced by the variable areas
  (Rule 5 holds) and smoothed by the axial integration.

References
----------
[1] The dissertation shipped as the project reference (``dissertation.txt``): Sections 3.3.2,
    4.1 and 4.6, Table 4; ERRATA E19, E23.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gearmodel.chambers.helical import axial_average
from gearmodel.chambers.placement import ChamberGeometry
from gearmodel.chambers.results import ChamberResult
from gearmodel.chambers.revolution import chamber_areas
from gearmodel.kinematics.numerical import FlowResult, central_difference
from gearmodel.numerics import wrap_angle
from gearmodel.profiles import cchgp

__all__ = ["CchgpOpenings", "HelicalVolumes", "TransverseChambers", "helical_volumes", "helix_rotation_for_contact_ratio", "kinematic_flow", "opening_lengths", "pair_geometry", "sealing_phases", "sealing_positions", "transverse_chambers", "upper_fraction"]


def pair_geometry(teeth, pressure_angle, casing_radius=None, opening_angle=np.pi / 3,
                  n_arc=41, n_involute=81, phase=None):
    """:class:`ChamberGeometry` of the CCHGP pair in module units (``R = N/2``, ``a = N``).

    Parameters
    ----------
    teeth : int
    pressure_angle : float
        Transverse pressure angle [rad].
    casing_radius : float, optional
        [module units]; default the tip radius ``R + r`` plus the default clearance.
    opening_angle : float
        Port opening angle [rad] (only used for the port flags).
    n_arc, n_involute : int
        Outline points per tip/root arc and per involute (:func:`gearmodel.profiles.cchgp.gear_outline`).
        41/81 give the tooth-space area within 3e-5 of the exact one.
    phase : float, optional
        Rotation of gear 2; default ``pi/N`` (tooth of gear 2 centred in space 0 of gear 1).
        ``"numerical"`` uses the overlap scan of :meth:`ChamberGeometry.from_outline`.
    """
    z = int(teeth)
    R = 0.5 * z
    outline = cchgp.gear_outline(R, z, pressure_angle, n_arc=n_arc, n_involute=n_involute)
    ph = np.pi / z if phase is None else (None if phase == "numerical" else float(phase))
    return ChamberGeometry.from_outline(outline, z, 2.0 * R, casing_radius=casing_radius,
                                        opening_angle=opening_angle, phase=ph)


def sealing_phases(area, phi):
    """Rotation of gear 1 at which each tooth space has its minimum (zero) area.

    Parameters
    ----------
    area : ndarray (n, N)
        Area curves (``ChamberResult.area1`` or ``area2``) on the uniform grid ``phi``.

    Returns
    -------
    phase : ndarray (N,)
        In ``[-pi, pi)``: the minimum sample, moved to the crossing of the lines through the two
        samples on either side (the area curve has a V-shaped zero: the contact switches
        flank there) when that lies within one step.
    minimum : ndarray (N,)
        Area at the minimum sample (zero up to the outline discretisation).
    """
    a = np.asarray(area, dtype=float)
    n = a.shape[0]
    h = 2.0 * np.pi / n
    out = np.empty(a.shape[1])
    mins = np.empty(a.shape[1])
    for k in range(a.shape[1]):
        i = int(np.argmin(a[:, k]))
        y = a[np.arange(i - 2, i + 3) % n, k]
        sl, sr = y[1] - y[0], y[4] - y[3]               # slopes left (< 0) and right (> 0)
        x = 0.0
        if sl < 0.0 < sr:
            # y1 + sl (x + 1) = y3 + sr (x - 1)
            x = (y[3] - y[1] - sr - sl) / (sl - sr)
            x = float(np.clip(x, -1.0, 1.0))
        out[k] = wrap_angle(phi[i] + x * h)
        mins[k] = a[i, k]
    return out, mins


@dataclass
class TransverseChambers:
    """Transverse (2-D) chamber data of the CCHGP pair (module units, radians).

    Attributes
    ----------
    result : ChamberResult
        Area curves of every tooth space, variable and fixed areas (Sections 3.2-3.4).
    seal1, seal2 : ndarray (N,)
        Sealing (zero-area) rotation of each space of gear 1 / gear 2 (:func:`sealing_phases`).
    min1, min2 : ndarray (N,)
        Area at the sealing phase.
    """

    result: ChamberResult
    seal1: np.ndarray
    seal2: np.ndarray
    min1: np.ndarray
    min2: np.ndarray

    @property
    def phi(self):
        return self.result.phi

    @property
    def teeth(self):
        return self.result.geometry.teeth


def transverse_chambers(teeth, pressure_angle, n_steps=480, geometry=None, n_jobs=1, **kwargs):
    """Transverse area curves of the CCHGP pair (Section 3.3.2) over one revolution.

    ``n_steps`` should be a multiple of ``2N`` (the zero-area phases of both gears on the grid,
    the variable areas computed over one pitch). ``kwargs`` go to :func:`pair_geometry`.
    """
    g = geometry or pair_geometry(teeth, pressure_angle, **kwargs)
    r = chamber_areas(None, n_steps=n_steps, geometry=g, n_jobs=n_jobs)
    s1, m1 = sealing_phases(r.area1, r.phi)
    s2, m2 = sealing_phases(r.area2, r.phi)
    return TransverseChambers(r, s1, s2, m1, m2)


def helix_rotation_for_contact_ratio(cr_helix, teeth):
    """Helix rotation ``Theta = CR_helix 2 pi / N`` [rad] (Eqs 39-40)."""
    return 2.0 * np.pi * float(cr_helix) / int(teeth)


def _antiderivatives(values, phi):
    """Periodic antiderivatives (trapezoidal, exact for the linear interpolant) of columns."""
    a = np.asarray(values, dtype=float)
    n = len(phi)
    h = 2.0 * np.pi / n
    ext = np.vstack([a, a[:1]])
    cum = np.vstack([np.zeros((1, a.shape[1])), np.cumsum(0.5 * (ext[1:] + ext[:-1]) * h, axis=0)])
    grid = np.append(phi, phi[0] + 2.0 * np.pi)

    def F(x, k):
        x = np.asarray(x, dtype=float)
        turns = np.floor((x - phi[0]) / (2.0 * np.pi))
        return np.interp(x - turns * 2.0 * np.pi, grid, cum[:, k]) + turns * cum[-1, k]

    return F


def sealing_positions(phi, seal, rotation):
    """Axial position ``Z'/H`` of the sealing surface of every space (Figure 62).

    ``Z'/H = 1/2 + (phi - s)/Theta`` with ``s`` the sealing phase (nearest periodic image);
    NaN where the sealing surface is outside the face (``Z' < 0`` or ``Z' > H``). Returns
    ``(n, N)``.
    """
    phi = np.asarray(phi, dtype=float)[:, None]
    s = np.asarray(seal, dtype=float)[None, :]
    d = wrap_angle(phi - s)
    z = 0.5 + d / float(rotation)
    return np.where((z >= 0.0) & (z <= 1.0), z, np.nan)


def _split_volumes(F, k, x, s, rotation):
    """Upper and lower DC volumes (per unit width) of column ``k`` at rotations ``x`` with the
    sealing-phase image ``s`` (arrays of equal shape)."""
    lo, hi = x - 0.5 * rotation, x + 0.5 * rotation
    sc = np.clip(s, lo, hi)
    Fs = F(sc, k)
    return (Fs - F(lo, k)) / rotation, (F(hi, k) - Fs) / rotation


@dataclass
class HelicalVolumes:
    """Four-chamber volumes of the CCHGP (Eqs 76-77), per unit face width (module units^2).

    Attributes
    ----------
    phi : ndarray (n,)
        Rotation of gear 1 at the middle section.
    rotation : float
        Helix rotation ``Theta`` [rad].
    v1, v3 : ndarray (n, N)
        Upper and lower DC of every space of gear 1 (driver); ``v2``, ``v4`` of gear 2.
    d1, d2, d3, d4 : ndarray (n, N)
        Their derivatives ``dV/dphi`` (central differences with the sealing image of the
        centre step).
    z_d, z_s : ndarray (n, N)
        Sealing-surface positions ``Z'/H`` (NaN: no sealing surface in the space).
    var_in, var_out : ndarray (n,)
        Variable volumes (Eq 77); ``fixed_in``, ``fixed_out`` the fixed ones (constant).
    total : ndarray (n,)
        Fluid volume (axial mean of the transverse fluid area).
    """

    phi: np.ndarray
    rotation: float
    v1: np.ndarray
    v2: np.ndarray
    v3: np.ndarray
    v4: np.ndarray
    d1: np.ndarray
    d2: np.ndarray
    d3: np.ndarray
    d4: np.ndarray
    z_d: np.ndarray
    z_s: np.ndarray
    var_in: np.ndarray
    var_out: np.ndarray
    fixed_in: np.ndarray
    fixed_out: np.ndarray
    total: np.ndarray

    @property
    def cv_sum(self):
        """Sum of all control volumes (Eq 78 with the split DCs)."""
        return (self.v1.sum(axis=1) + self.v2.sum(axis=1) + self.v3.sum(axis=1)
                + self.v4.sum(axis=1) + self.var_in + self.var_out + self.fixed_in
                + self.fixed_out)

    @property
    def conservation_error(self):
        """Max ``|sum CV - total| / total`` (volume analogue of Rule 5)."""
        return float(np.max(np.abs(self.cv_sum - self.total) / self.total))


def helical_volumes(chambers, rotation):
    """Volumes V1..V4 (Eq 76) and variable volumes (Eq 77) of the CCHGP with helix rotation
    ``Theta`` (``0 < Theta < 2 pi``) from the transverse chambers (see the module notes)."""
    th = float(rotation)
    if not 0.0 < th < 2.0 * np.pi:
        raise ValueError("helix rotation must be in (0, 2 pi)")
    r = chambers.result
    phi = r.phi
    n = len(phi)
    h = 2.0 * np.pi / n
    out = {}
    for area, seal, up, low in ((r.area1, chambers.seal1, "1", "3"),
                                (r.area2, chambers.seal2, "2", "4")):
        F = _antiderivatives(area, phi)
        z = area.shape[1]
        V_up, V_lo = np.empty((n, z)), np.empty((n, z))
        D_up, D_lo = np.empty((n, z)), np.empty((n, z))
        for k in range(z):
            s = _seal_image(seal[k], phi)
            V_up[:, k], V_lo[:, k] = _split_volumes(F, k, phi, s, th)
            u_p, l_p = _split_volumes(F, k, phi + h, s, th)
            u_m, l_m = _split_volumes(F, k, phi - h, s, th)
            D_up[:, k] = (u_p - u_m) / (2.0 * h)
            D_lo[:, k] = (l_p - l_m) / (2.0 * h)
        out["v" + up], out["v" + low] = V_up, V_lo
        out["d" + up], out["d" + low] = D_up, D_lo
    z_d = sealing_positions(phi, chambers.seal1, th)
    z_s = sealing_positions(phi, chambers.seal2, th)
    var_in = axial_average(r.var_in, phi, th)
    var_out = axial_average(r.var_out, phi, th)
    total = axial_average(r.total, phi, th)
    return HelicalVolumes(phi, th, out["v1"], out["v2"], out["v3"], out["v4"], out["d1"],
                          out["d2"], out["d3"], out["d4"], z_d, z_s, var_in, var_out,
                          axial_average(r.fixed_in, phi, th), axial_average(r.fixed_out, phi, th),
                          total)


def kinematic_flow(volumes):
    """Numerical kinematic flow of the CCHGP with the four-chamber bookkeeping (Eqs 91-92).

    Every DC (``V1..V4`` of every space) is booked by the sign of its own derivative:
    ``Q_out = -sum(dV <= 0) - dV_var,out``, ``Q_in = sum(dV > 0) + dV_var,in`` (per unit width
    and per radian: ``Q / (m_t^2 H omega)``). Returns a
    :class:`gearmodel.kinematics.numerical.FlowResult` (``single`` all False).
    """
    v = volumes
    h = 2.0 * np.pi / len(v.phi)
    d = np.concatenate([v.d1, v.d2, v.d3, v.d4], axis=1)
    dvin = central_difference(v.var_in, h)
    dvout = central_difference(v.var_out, h)
    q_in = np.maximum(d, 0.0).sum(axis=1) + dvin
    q_out = -np.minimum(d, 0.0).sum(axis=1) - dvout
    return FlowResult(v.phi, q_in, q_out, np.zeros(d.shape, dtype=bool))


@dataclass
class CchgpOpenings:
    """Fluid-dynamic openings of the CCHGP (Table 7) per unit face width (module units).

    Every entry is the face mean ``(1/H) int f(phi_z) dz`` of a Figure 57 length over the
    axial range of the connection (multiply by ``m_t`` and ``H`` for the area in m^2); arrays
    ``(n, N)`` indexed by the pair ``k`` of :mod:`gearmodel.chambers`.

    Attributes
    ----------
    hv1, hv3, lv1, lv3 : ndarray
        Upper (``Z'_d <= z <= H``) and lower (``0 <= z <= Z'_d``) parts of ``hvd`` / ``lvd`` of
        gear-1 space ``k``: V1_k / V3_k to the outlet / inlet.
    hv2, hv4, lv2, lv4 : ndarray
        The same for the gear-2 space ``k`` (``hvs``, ``lvs``, ``Z'_s``): V2_k / V4_k.
    fg1, fg2, fg3 : ndarray
        Backlash ``fg`` between the gear-1 and gear-2 spaces of pair ``k``: both upper
        (V1_k-V2_k), both lower (V3_k-V4_k), and the cross-port part between the two sealing
        surfaces (Figure 107).
    fg3_drive_upper : ndarray of bool
        True where FG3 joins V1_k and V4_k (the gear-1 space seals later), False where it joins
        V3_k and V2_k.
    cl1, cl2, cl3, cl3_drive_upper : ndarray
        The same for ``cl`` between gear-1 space ``k`` and gear-2 space ``k - 1`` (V1_k-V2_(k-1),
        V3_k-V4_(k-1), cross part).
    vl1, vl2 : ndarray (N,)
        Axial leakage through the sealing surface: the minimum of the transverse area curve of
        each space of gear 1 / gear 2 (module units squared; multiply by ``m_t^2``).

    Notes
    -----
    Table 7 of [1] writes CL2 (``0 .. min(Z'_d,i, Z'_s,i-1)``) "between V3_i and V2_(i-1)" and
    CL3 (the cross part) "between V3_i and V4_(i-1)". Below both sealing surfaces both spaces
    are lower DCs, so CL2 joins V3_i and V4_(i-1), and the cross part joins a lower and an upper
    DC (V1_i-V4_(i-1) or V3_i-V2_(i-1) by the order of the sealing surfaces, as FG3).
    """

    hv1: np.ndarray
    hv2: np.ndarray
    hv3: np.ndarray
    hv4: np.ndarray
    lv1: np.ndarray
    lv2: np.ndarray
    lv3: np.ndarray
    lv4: np.ndarray
    fg1: np.ndarray
    fg2: np.ndarray
    fg3: np.ndarray
    fg3_drive_upper: np.ndarray
    cl1: np.ndarray
    cl2: np.ndarray
    cl3: np.ndarray
    cl3_drive_upper: np.ndarray
    vl1: np.ndarray
    vl2: np.ndarray


def _seal_image(seal, phi):
    """Periodic image of the sealing phase ``seal`` nearest to each ``phi``.

    Half a revolution from the seal the two images are equally near; the tie goes to the
    later one for every space alike (a bias of 1e-9 of a revolution, far above round-off).
    With plain rounding the grid nodes on the tie were booked as the upper DC for some
    spaces and the lower for others (Ref 3, 160 steps: spaces 0-2 of gear 1), so the spaces
    were not pitch-shifted copies of each other.
    """
    return seal + 2.0 * np.pi * np.floor((phi - seal) / (2.0 * np.pi) + 0.5 + 1e-9)


def upper_fraction(phi, seal, rotation):
    """Face fraction of every space above its sealing surface (the upper DC's share), (n, N).

    ``(clip(s, phi - Theta/2, phi + Theta/2) - (phi - Theta/2)) / Theta`` with ``s`` the
    nearest sealing-phase image: 1 before the sealing phase reaches the top face, 0 after it
    has left the bottom face (the booking of :func:`helical_volumes`).
    """
    phi = np.asarray(phi, dtype=float)[:, None]
    s = _seal_image(np.asarray(seal, dtype=float)[None, :], phi)
    lo = phi - 0.5 * rotation
    return (np.clip(s, lo, phi + 0.5 * rotation) - lo) / rotation


def _three_way(F, k, x, s_a, s_b, rotation):
    """Face means of column ``k`` above both sealing phases' sections, below both, between."""
    lo, hi = x - 0.5 * rotation, x + 0.5 * rotation
    a = np.clip(np.minimum(s_a, s_b), lo, hi)
    b = np.clip(np.maximum(s_a, s_b), lo, hi)
    Fa, Fb = F(a, k), F(b, k)
    return ((Fa - F(lo, k)) / rotation, (F(hi, k) - Fb) / rotation, (Fb - Fa) / rotation,
            np.clip(s_a, lo, hi) > np.clip(s_b, lo, hi))


def opening_lengths(chambers, rotation):
    """Table 7 openings of the CCHGP with helix rotation ``Theta`` (``0 < Theta < 2 pi``).

    The Figure 57 lengths of the transverse model (``ChamberResult.hv1 .. cl``) are integrated
    over the face with the sealing-surface split of :func:`helical_volumes`: a section belongs
    to the upper DC of a space while its rotation is before the space's sealing phase (see the
    module notes), so every axial bound ``Z'`` of Table 7 is a phase bound of the same
    antiderivative. Returns :class:`CchgpOpenings`.
    """
    th = float(rotation)
    if not 0.0 < th < 2.0 * np.pi:
        raise ValueError("helix rotation must be in (0, 2 pi)")
    r = chambers.result
    if r.hv1 is None:
        raise ValueError("the transverse chambers carry no opening lengths (recompute them)")
    phi = r.phi
    z = r.area1.shape[1]
    n = len(phi)
    F = {name: _antiderivatives(getattr(r, name), phi)
         for name in ("hv1", "lv1", "hv2", "lv2", "fg", "cl")}
    out = {key: np.empty((n, z)) for key in ("hv1", "hv2", "hv3", "hv4", "lv1", "lv2", "lv3",
                                            "lv4", "fg1", "fg2", "fg3", "cl1", "cl2", "cl3")}
    out["fg3_drive_upper"] = np.empty((n, z), dtype=bool)
    out["cl3_drive_upper"] = np.empty((n, z), dtype=bool)
    for k in range(z):
        s_d = _seal_image(chambers.seal1[k], phi)
        s_s = _seal_image(chambers.seal2[k], phi)
        s_p = _seal_image(chambers.seal2[(k - 1) % z], phi)
        out["hv1"][:, k], out["hv3"][:, k] = _split_volumes(F["hv1"], k, phi, s_d, th)
        out["lv1"][:, k], out["lv3"][:, k] = _split_volumes(F["lv1"], k, phi, s_d, th)
        out["hv2"][:, k], out["hv4"][:, k] = _split_volumes(F["hv2"], k, phi, s_s, th)
        out["lv2"][:, k], out["lv4"][:, k] = _split_volumes(F["lv2"], k, phi, s_s, th)
        (out["fg1"][:, k], out["fg2"][:, k], out["fg3"][:, k],
         out["fg3_drive_upper"][:, k]) = _three_way(F["fg"], k, phi, s_d, s_s, th)
        (out["cl1"][:, k], out["cl2"][:, k], out["cl3"][:, k],
         out["cl3_drive_upper"][:, k]) = _three_way(F["cl"], k, phi, s_d, s_p, th)
    return CchgpOpenings(**out, vl1=r.area1.min(axis=0), vl2=r.area2.min(axis=0))
