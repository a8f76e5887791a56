"""Geometry tables: everything the lumped simulator needs from the chamber model, in SI units.

A :class:`GeometryTable` is the output of the displacement-chamber model (Chapter 3) over one
revolution of gear 1, on a uniform grid ``phi`` (radians), scaled to physical units with the
module and the face width: DC volumes and their derivatives (Eqs 71-77), the fluid-dynamic
opening areas of Tables 5 and 7 (from the Figure 57 lengths), the variable and fixed port
volumes, the tooth-tip sealing of the casing (Table 6 / 8, RL) and the DC outlines for the
relief-groove openings (Eq 191). Tables are built once (:func:`involute_table`,
:func:`cchgp_table`), saved as NPZ with the inputs that produced them (:meth:`GeometryTable.save`)
and reloaded without recomputation (:meth:`GeometryTable.load`).

Indexing (see :mod:`gearmodel.chambers`): column ``k`` of a ``(n, N)`` array is pair ``k``:
the gear-1 space ``k`` (DC1, cluster V1 of Figure 101) and the gear-2 space paired with it
(DC2, V2). Pair ``k`` at step ``i`` is pair 0 at the pair phase ``psi = phi_i + 2 pi k / N``.
For the CCHGP (Figure 106) V1/V3 are the upper/lower DCs of gear-1 space ``k`` and V2/V4 of
gear-2 space ``k``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field, fields

import numpy as np

from gearmodel.chambers.cchgp import (
    helical_volumes,
    opening_lengths,
    transverse_chambers,
    upper_fraction,
)
from gearmodel.chambers.cchgp import kinematic_flow as cchgp_kinematic_flow
from gearmodel.chambers.forces import cchgp_groups, radial_groups_for_pair
from gearmodel.chambers.helical import axial_average, helical_hydraulic_diameters, helical_result
from gearmodel.chambers.openings import interval_overlap
from gearmodel.chambers.placement import default_casing_radius
from gearmodel.chambers.revolution import chamber_areas
from gearmodel.hydraulics.tip_gap import outline_recession
from gearmodel.kinematics.numerical import central_difference, kinematic_flow
from gearmodel.numerics import wrap_angle
from gearmodel.profiles import cchgp as cchgp_profile
from gearmodel.profiles.helical import helix_rotation
from gearmodel.profiles.involute import addendum_radius

__all__ = ["GeometryTable", "cchgp_table", "cchgp_table_from_chambers", "default_steps",
    "involute_table", "involute_table_from_chambers",
    "relabel_rates", "simulation_steps", "tip_angles", "tip_sealing", "tooth_dimensions"]

#: format 2 adds ``tip_profile``; a format-1 file still loads (without it: the tip-gap law
#: then asks for the table to be rebuilt)
_FORMAT = 2
_READS = (1, 2)
#: the dict-valued fields saved as ``group__key`` arrays (a file without one loads it empty)
_GROUPS = ("volumes", "rates", "openings", "flags", "vl", "fractions", "relabel", "hydraulic",
           "extras", "forces", "tip_profile")


def default_steps(teeth, minimum=720):
    """Smallest multiple of ``2N`` not below ``minimum`` (one-pitch reuse, both gears' phases)."""
    step = 2 * int(teeth)
    return int(step * np.ceil(minimum / step))


def simulation_steps(teeth, family="involute"):
    """Default angular steps of a simulation's geometry table: :func:`default_steps` with at
    least 1440 steps for an involute pump, 720 for a CCHGP.

    The lumped simulator's ripple metrics need the finer grid, which costs the chamber model
    twice the time but the integrator almost nothing (its steps follow the flow, not the
    table). Ref 2 spur, 2000 rpm / 200 bar, VT, flow ripple peak-to-peak: 10.96 / 11.71 /
    11.94 L/min at 726 / 1452 / 2904 steps (6.8 % from 726 to 1452, 1.9 % from 1452 to 2904);
    the simulation took 170 s at 726 and 182 s at 1452 steps.
    """
    return default_steps(teeth, minimum=1440 if family != "cchgp" else 720)


def tip_sealing(centre_angle, half_width, opening_angle):
    """Fraction of a tooth tip land inside the casing-sealed arc (outside both port openings).

    Parameters
    ----------
    centre_angle : array_like
        Polar angle [rad] of the tip centre at its gear centre, measured from the line of
        centres towards the other gear (gear 1: from +x; gear 2: from -x, upwards positive).
    half_width : float
        Half the angular width [rad] of the tip land (``TW / (2 r_a)``); 0 for a point tip.
    opening_angle : float
        Port opening angle [rad] on either side of the line of centres.

    Returns
    -------
    ndarray
        In ``[0, 1]``: 1 with the whole land on the sealed arc ``oa <= |theta| <= pi``.
    """
    th = wrap_angle(np.asarray(centre_angle, dtype=float))
    oa = opening_angle
    if half_width <= 0.0:
        return (np.abs(th) >= oa).astype(float)
    # the land outside the two opening sectors [-oa, 0] and [0, oa] is on the sealed arc
    lo, hi = th - half_width, th + half_width
    open_ = interval_overlap(lo, hi, -oa, 0.0) + interval_overlap(lo, hi, 0.0, oa)
    return np.clip(1.0 - open_ / (2.0 * half_width), 0.0, 1.0)


def tip_angles(phi, teeth, gear2_phase=0.0):
    """Pump angles [rad] of every tooth tip centre of both gears at the driver angles ``phi``.

    A tip's pump angle is its polar angle from ``+x`` at its own gear centre (gear 1 at the
    origin, gear 2 on ``+x``; counter-clockwise positive, both gears), as the moving-gear model
    (:mod:`gearmodel.mechanics.casing`) takes it.

    Parameters
    ----------
    phi : array_like
        Driver rotation of the transverse section [rad] (clockwise positive).
    teeth : int
        ``N``; tooth ``k`` is the one between tooth spaces ``k`` and ``k + 1``.
    gear2_phase : float
        Phase of gear 2's spaces relative to gear 1's [rad] (the table's ``gear2_phase_rad``).

    Returns
    -------
    theta1, theta2 : ndarray, shape ``phi.shape + (N,)``
        ``theta1 = -psi_k - pi/N`` with ``psi_k = phi + 2 pi k / N`` (gear 1 turns clockwise)
        and gear 2 the mirror image about the mid-plane ``x = a/2`` of its own sealing angle:
        ``theta2 = pi + psi_k + phase + pi/N``
        (:func:`gearmodel.mechanics.casing.sealing_angle`).
    """
    z = int(teeth)
    psi = np.asarray(phi, dtype=float)[..., None] + 2.0 * np.pi * np.arange(z) / z
    th1 = -psi - np.pi / z
    th2 = np.pi - (-(psi + gear2_phase) - np.pi / z)
    return th1, th2


def tooth_dimensions(ring, teeth, radius):
    """Angular tip-land half width and the tooth thickness at ``radius`` of a gear outline.

    Parameters
    ----------
    ring : ndarray (N n, 2)
        Gear outline (any rotation), module units.
    radius : float
        Radius [module units] for the thickness (the pitch circle for Table 6).

    Returns
    -------
    tip_half_angle : float
        Half of the angular extent [rad] of the outline within ``1e-6`` of the largest
        radius (the tip land; 0 for a rounded tip).
    thickness : float
        Arc length of the tooth at ``radius`` [module units] (``pi r / N``-type value).
    """
    z = int(teeth)
    tooth = ring[: len(ring) // z]
    r = np.hypot(tooth[:, 0], tooth[:, 1])
    th = np.unwrap(np.arctan2(tooth[:, 1], tooth[:, 0]))
    ra = r.max()
    land = th[r >= ra - 1e-6]
    tip_half = 0.5 * float(np.ptp(land)) if land.size > 1 else 0.0
    # the tooth spans the angles where the outline lies beyond ``radius``
    beyond = np.nonzero(r >= radius)[0]
    if beyond.size < 2:
        return tip_half, 0.0
    i0, i1 = beyond.min(), beyond.max()

    def cross(i, j):
        t = (radius - r[i]) / (r[j] - r[i]) if r[j] != r[i] else 0.0
        return th[i] + t * (th[j] - th[i])

    a0 = cross(i0 - 1, i0) if i0 > 0 else th[i0]
    a1 = cross(i1, i1 + 1) if i1 + 1 < len(r) else th[i1]
    return tip_half, float(abs(a1 - a0) * radius)


@dataclass
class GeometryTable:
    """Chamber geometry over one revolution in SI units (see the module docstring).

    Attributes
    ----------
    family : {"involute", "cchgp"}
    teeth : int
    module, width : float
        Transverse module and face width [m].
    rotation : float
        Helix rotation ``Theta`` [rad] (0 for spur).
    center_distance, outer_radius, root_radius, casing_radius : float
        [m].
    opening_angle : float
        Port opening angle [rad].
    tip_half_angle : float
        Half angular width of the tip land [rad].
    tooth_thickness_pitch : float
        Tooth thickness on the operating pitch circle ``a/2`` [m] (Table 6, LL and DL).
    contact_mode : str
        "dual-flank", "single-flank" or "continuous-contact".
    phi : ndarray (n,)
        Gear-1 rotation grid [rad].
    volumes : dict of ndarray (n, N)
        ``V1``, ``V2`` (and ``V3``, ``V4`` for the CCHGP) [m^3].
    rates : dict of ndarray (n, N)
        ``dV/dphi`` of each volume [m^3/rad].
    openings : dict of ndarray (n, N)
        Opening areas [m^2]: ``HV1, LV1, HV2, LV2, FG, CL`` (involute, Table 5), or
        ``HV1..HV4, LV1..LV4, FG1..FG3, CL1..CL3`` (CCHGP, Table 7).
    flags : dict of ndarray (n, N) of bool
        CCHGP: ``FG3_drive_upper``, ``CL3_drive_upper`` (which DCs the cross ports join).
    vl : dict of ndarray (N,)
        CCHGP axial leakage areas ``VL1``, ``VL2`` [m^2].
    fractions : dict of ndarray (n, N)
        CCHGP: ``up1``, ``up2``, the face fraction of each space above its sealing surface
        (the upper DC's share of the space; 1 before the sealing phase reaches the face, 0
        after it has left).
    var_in, var_out : ndarray (n,)
        Variable inlet/outlet volumes [m^3]; ``dvar_in``, ``dvar_out`` their derivatives.
    fixed_in, fixed_out : float
        Fixed port volumes inside the casing [m^3].
    tip1, tip2 : ndarray (n, N)
        Face fraction of the tooth tip between spaces ``k`` and ``k + 1`` of gear 1 / gear 2
        that lies on the casing-sealed arc (RL1_k, RL2_k of Table 6).
    kinematic_flow : ndarray (n,)
        Numerical kinematic outlet flow [m^3/rad] of the chamber model (Section 4.1).
    relabel : dict of ndarray (n, N)
        Involute pumps: the part of ``rates`` [m^3/rad] that is the Rule 2 switch of a DC
        between its deformed and undeformed shape (``V1``, ``V2``), and on which port side it
        happens (``V1_side``, ``V2_side``: +1 outlet, -1 inlet). The switch moves fluid between
        the DC and the variable volume of that port without any flow; the simulator books it
        as a transfer at the donor's density (mass is conserved across the relabelling).
    hydraulic : dict of ndarray (n, N)
        Involute pumps: hydraulic diameter [m] of every opening of ``openings`` (Eq 194) with
        the helical perimeter of Eqs 195-198 (see :func:`helical_hydraulic_diameters`).
    extras : dict of ndarray
        The transverse (mid-section) model in module units, for plots and checks: ``area1``,
        ``area2``, ``top``, ``mid``, ``bot``, ``total``, ``cv_sum`` and the Figure 57 lengths
        ``hvd``, ``lvd``, ``hvs``, ``lvs``, ``fg``, ``cl``.
    forces : dict of ndarray
        Involute pumps: the radial-surface force groups of Eqs 211-214
        (:func:`gearmodel.chambers.forces.radial_groups`), ``A`` [m^2] and ``IM`` [m^3] of
        shape (n, 2, 2N + 2, 3): step, gear (driver, driven), control area
        (:func:`gearmodel.chambers.interfaces.control_labels`: ``V1_k``, ``V2_k``, ``in``,
        ``out``) and x, y, z; ``F = sum_c p_c A_c`` and ``M = sum_c p_c IM_c`` about each gear's
        centre at mid-face. CCHGP: (n, 2, 4N + 2, 3) with the tooth spaces split at the
        sealing surface (:func:`gearmodel.chambers.forces.cchgp_groups`, control areas
        :func:`gearmodel.chambers.interfaces.cchgp_control_labels`). Empty for older files.
    tip_profile : dict
        ``s``, ``delta`` (K,) [m]: the recession of one tooth's outline below the tip circle
        along the tip-circle arc from the tip (:func:`gearmodel.hydraulics.tip_gap.outline_recession`),
        the shape of the radial tip gap (:class:`gearmodel.hydraulics.tip_gap.TipGapLaw`).
    outlines : dict
        Pair-0 DC outlines at the pair phases ``phi`` (module units, pump frame) as ragged
        ``xy``/``offsets`` arrays per gear (``dc1``, ``dc2``; transverse mid-section).
    inputs : dict
        What produced the table.
    """

    family: str
    teeth: int
    module: float
    width: float
    rotation: float
    center_distance: float
    outer_radius: float
    root_radius: float
    casing_radius: float
    opening_angle: float
    tip_half_angle: float
    tooth_thickness_pitch: float
    contact_mode: str
    phi: np.ndarray
    volumes: dict
    rates: dict
    openings: dict
    var_in: np.ndarray
    var_out: np.ndarray
    dvar_in: np.ndarray
    dvar_out: np.ndarray
    fixed_in: float
    fixed_out: float
    tip1: np.ndarray
    tip2: np.ndarray
    kinematic_flow: np.ndarray
    flags: dict = field(default_factory=dict)
    vl: dict = field(default_factory=dict)
    fractions: dict = field(default_factory=dict)
    relabel: dict = field(default_factory=dict)
    hydraulic: dict = field(default_factory=dict)
    extras: dict = field(default_factory=dict)
    forces: dict = field(default_factory=dict)
    outlines: dict = field(default_factory=dict)
    inputs: dict = field(default_factory=dict)
    tip_profile: dict = field(default_factory=dict)

    # ---------------------------------------------------------------------------------
    @property
    def n_steps(self):
        return len(self.phi)

    @property
    def displacement(self):
        """Displacement [m^3/rev]: the mean kinematic flow times ``2 pi``."""
        return float(np.mean(self.kinematic_flow) * 2.0 * np.pi)

    def dc_polygons(self, which, psi):
        """Stored DC outlines (module units) at the grid phase nearest to each ``psi``.

        Same contract as :meth:`gearmodel.chambers.results.ChamberResult.dc_polygons`; exact when
        ``psi`` lies on the grid (always, for pair phases of grid steps when ``N`` divides
        the step count).
        """
        import shapely

        key = "dc1" if int(which) == 1 else "dc2"
        if key not in self.outlines:
            raise ValueError("this geometry table carries no chamber outlines")
        xy, off = self.outlines[key]["xy"], self.outlines[key]["offsets"]
        n = self.n_steps
        p = np.atleast_1d(np.asarray(psi, dtype=float))
        j = np.rint(np.mod(p, 2.0 * np.pi) / (2.0 * np.pi) * n).astype(int) % n
        rings = {int(u): shapely.Polygon(xy[off[u]:off[u + 1]]) for u in np.unique(j)}
        out = np.empty(p.shape, dtype=object)
        for idx, u in np.ndenumerate(j):
            out[idx] = rings[int(u)]
        return out

    # ---------------------------------------------------------------------------------
    def save(self, path):
        """Write the table as one NPZ file (written atomically by the caller's path)."""
        arrays = {"phi": self.phi, "var_in": self.var_in, "var_out": self.var_out,
                  "dvar_in": self.dvar_in, "dvar_out": self.dvar_out, "tip1": self.tip1,
                  "tip2": self.tip2, "kinematic_flow": self.kinematic_flow}
        for group in _GROUPS:
            for k, v in getattr(self, group).items():
                arrays[f"{group}__{k}"] = v
        for k, v in self.outlines.items():
            arrays[f"outlines__{k}__xy"] = v["xy"]
            arrays[f"outlines__{k}__offsets"] = v["offsets"]
        scalars = {f.name: getattr(self, f.name) for f in fields(self)
                   if f.name in ("family", "teeth", "module", "width", "rotation",
                                 "center_distance", "outer_radius", "root_radius",
                                 "casing_radius", "opening_angle", "tip_half_angle",
                                 "tooth_thickness_pitch", "contact_mode", "fixed_in",
                                 "fixed_out")}
        meta = {"format": _FORMAT, "scalars": scalars, "inputs": self.inputs}
        with open(path, "wb") as f:
            np.savez_compressed(f, meta=json.dumps(meta), **arrays)

    @classmethod
    def load(cls, path):
        """Read a table written by :meth:`save`."""
        with np.load(path, allow_pickle=False) as z:
            if "meta" not in z.files:
                raise ValueError(f"{path}: not a GearOpt geometry table (no 'meta' entry)")
            meta = json.loads(str(z["meta"]))
            if meta.get("format") not in _READS:
                raise ValueError(f"{path}: geometry table format {meta.get('format')} "
                                 f"(this version reads {' or '.join(map(str, _READS))})")
            groups = {g: {} for g in _GROUPS}
            outlines = {}
            plain = {}
            for k in z.files:
                if k == "meta":
                    continue
                parts = k.split("__")
                if parts[0] == "outlines":
                    outlines.setdefault(parts[1], {})[parts[2]] = z[k]
                elif parts[0] in groups:
                    groups[parts[0]][parts[1]] = z[k]
                else:
                    plain[k] = z[k]
        return cls(**meta["scalars"], **plain, **groups, outlines=outlines,
                   inputs=meta["inputs"])


def _ragged(polys):
    """The exterior ring of the largest part of each polygon (the first of equal ones) as
    one ``xy`` array with ``offsets`` (an empty polygon: no points)."""
    import shapely

    polys = np.asarray(polys, dtype=object)
    parts, idx = shapely.get_parts(polys, return_index=True)
    area = shapely.area(parts)
    # per polygon (in order) the first part of the largest area
    order = np.lexsort((np.arange(len(parts)), -area, idx))
    first = order[np.r_[True, idx[order][1:] != idx[order][:-1]]] if len(parts) else order
    xy, cidx = shapely.get_coordinates(shapely.get_exterior_ring(parts[first]),
                                       return_index=True)
    counts = np.zeros(len(polys), dtype=np.int64)
    counts[idx[first]] = np.bincount(cidx, minlength=len(first))
    out = xy.reshape(-1, 2)
    return {"xy": out, "offsets": np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)}


def _dc_outlines(result, which):
    """:func:`_ragged` of the pair-0 DC ``which`` outlines at the table's phases
    (:meth:`gearmodel.chambers.results.ChamberResult.dc_polygons`), the undeformed ones
    straight from their placed ring (the closed ring of that polygon, the same numbers)."""
    g, phi = result.geometry, result.phi
    deformed = result.deformed_at(which, phi)
    und = np.nonzero(~deformed)[0]
    ring = (g.gear1 if which == 1 else g.gear2)(phi[und], g.undeformed_coords())
    ring = np.concatenate([ring, ring[:, :1]], axis=1)                     # closed
    part = _ragged(result.dc_polygons(which, phi[deformed]))
    pieces = [None] * phi.size
    for k, i in enumerate(und):
        pieces[i] = ring[k]
    cut = part["offsets"]
    for k, i in enumerate(np.nonzero(deformed)[0]):
        pieces[i] = part["xy"][cut[k]:cut[k + 1]]
    counts = np.array([len(q) for q in pieces], dtype=np.int64)
    return {"xy": np.concatenate(pieces) if pieces else np.zeros((0, 2)),
            "offsets": np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)}


def _common(result, module, width):
    """Scalars and arrays shared by both families from a transverse ``ChamberResult``."""
    g = result.geometry
    z = g.teeth
    tip_half, thick = tooth_dimensions(g.ring, z, 0.5 * g.center_distance)
    s_tip, d_tip = outline_recession(g.ring, z)
    phi = result.phi
    k = np.arange(z)[None, :]
    psi = phi[:, None] + 2.0 * np.pi * k / z
    # gear 1: space k centred at -psi, the tooth between spaces k and k+1 at -psi - pi/N
    tip1 = tip_sealing(-psi - np.pi / z, tip_half, g.opening_angle)
    # gear 2: space k centred at -(psi + phase) from -x, the next tooth pi/N further on
    tip2 = tip_sealing(-(psi + g.phase) - np.pi / z, tip_half, g.opening_angle)
    return dict(teeth=z, module=float(module), width=float(width),
                center_distance=g.center_distance * module, outer_radius=g.outer_radius * module,
                root_radius=g.root_radius * module, casing_radius=g.casing_radius * module,
                opening_angle=g.opening_angle, tip_half_angle=tip_half,
                tooth_thickness_pitch=thick * module, tip1=tip1, tip2=tip2,
                tip_profile={"s": s_tip * module, "delta": d_tip * module})


def relabel_rates(area, deformed, h):
    """Rule 2 switch part of the central-difference rate of area curves (module units).

    A DC that switches between its deformed and undeformed shape between steps ``i`` and
    ``i + 1`` jumps by ``(A_i+1 - A_i) - (s_left + s_right)/2`` beyond its smooth change
    (``s`` the one-sided increments on either side); the central differences at steps ``i``
    and ``i + 1`` each carry half of it over ``2 h``. Returns the array of those parts.
    """
    a = np.asarray(area, dtype=float)
    d = np.asarray(deformed, dtype=bool)
    a_next = np.roll(a, -1, axis=0)
    switch = d != np.roll(d, -1, axis=0)
    left = a - np.roll(a, 1, axis=0)
    right = np.roll(a, -2, axis=0) - a_next
    jump = np.where(switch, (a_next - a) - 0.5 * (left + right), 0.0)
    return (jump + np.roll(jump, 1, axis=0)) / (2.0 * h)


def _relabel(transverse, rot, vol):
    """``GeometryTable.relabel`` of an involute pair (helical: face means, Eq 72)."""
    g = transverse.geometry
    phi = transverse.phi
    h = 2.0 * np.pi / len(phi)
    psi = phi[:, None] + 2.0 * np.pi * np.arange(g.teeth)[None, :] / g.teeth
    out = {}
    for name, area, deformed, mid in (("V1", transverse.area1, transverse.deformed1, 0.0),
                                      ("V2", transverse.area2, transverse.deformed2,
                                       g.dc2_mid_phase)):
        rate = relabel_rates(area, deformed, h)
        if rot:
            rate = axial_average(rate, phi, rot)
        out[name] = rate * vol
        rel = wrap_angle(psi - mid)
        out[name + "_side"] = np.where(rel < 0.0, 1, -1).astype(np.int8)
        if not rot:
            out[name + "_switch"] = switch_fractions(
                psi, deformed, transverse.transitions["dc" + name[1] + "_switch"], h)
    return out


def switch_fractions(psi, deformed, switch_phases, h):
    """Where in each grid cell a spur DC switches shape (Rule 2), as a fraction of the cell.

    Parameters
    ----------
    psi : ndarray (n, N)
        Pair phase of every DC at every step [rad].
    deformed : ndarray (n, N) of bool
    switch_phases : (float, float)
        The pair phases of the switches (:func:`gearmodel.chambers.revolution.rule2_switch_phases`).
    h : float
        Grid step [rad].

    Returns
    -------
    ndarray (n, N)
        ``(psi_s - psi_i) / h`` in ``[0, 1]`` for the cell from step ``i`` to ``i + 1`` in
        which the flag changes, NaN for every other cell.
    """
    d = np.asarray(deformed, dtype=bool)
    cell = d != np.roll(d, -1, axis=0)
    w = np.stack([wrap_angle(float(s) - psi) / h for s in switch_phases])      # (2, n, N)
    inside = (w >= -1e-9) & (w <= 1.0 + 1e-9)
    frac = np.where(inside[0], w[0], np.where(inside[1], w[1], np.nan))
    return np.where(cell, np.clip(frac, 0.0, 1.0), np.nan)


def _extras(result):
    """Module-unit transverse arrays of a ChamberResult (see ``GeometryTable.extras``)."""
    out = {k: np.asarray(getattr(result, k), dtype=float)
           for k in ("area1", "area2", "top", "mid", "bot", "total", "cv_sum")}
    for k, name in (("hv1", "hvd"), ("lv1", "lvd"), ("hv2", "hvs"), ("lv2", "lvs"),
                    ("fg", "fg"), ("cl", "cl")):
        out[name] = np.asarray(getattr(result, k), dtype=float)
    return out


def involute_table(pair, n_steps=None, center_distance=None, casing_radius=None,
                   opening_angle=np.pi / 3, n_jobs=1, outlines=True):
    """Geometry table of an involute spur or helical pair (Sections 3.2-3.3.1, Table 5).

    Parameters
    ----------
    pair : GearPair
        With ``module`` and ``width`` [m]; ``helix_angle`` [rad] for helical gears.
    n_steps : int, optional
        Angular steps per revolution; default :func:`default_steps`.
    center_distance, casing_radius : float, optional
        [m]; default the pair's centre distance (or dual flank) and
        :func:`gearmodel.chambers.placement.default_casing_radius`.
    opening_angle : float
        Port opening angle [rad].
    n_jobs : int
        Processes for the chamber model.
    outlines : bool
        Store the DC outlines (needed for relief grooves, Eq 191).
    """
    if pair.module is None or pair.width is None:
        raise ValueError("the pair needs 'module' and 'width' for a geometry table")
    m = float(pair.module)
    n = default_steps(pair.teeth) if n_steps is None else int(n_steps)
    a = None if center_distance is None else float(center_distance) / m
    if casing_radius is None:
        # the default in metres at 15 digits, as a resolved simulation.yaml gives it back, so
        # that a rerun of that file builds the same table bit for bit (an ulp of difference in
        # the casing radius changed the ripple RMS by 4e-5 through the adaptive steps)
        ra = float(addendum_radius(pair.teeth, pair.profile_shift, pair.addendum))
        casing_radius = float(f"{default_casing_radius(ra) * m:.15g}")
    rc = float(casing_radius) / m
    result = chamber_areas(pair, n_steps=n, center_distance=a, casing_radius=rc,
                           opening_angle=opening_angle, n_jobs=n_jobs)
    return involute_table_from_chambers(pair, result, outlines=outlines)


def involute_table_from_chambers(pair, transverse, outlines=True):
    """:class:`GeometryTable` of an involute pair from its transverse
    :class:`gearmodel.chambers.results.ChamberResult` (helical: integrated over the face, Eqs 71-75)."""
    m, H = float(pair.module), float(pair.width)
    n = len(transverse.phi)
    result = transverse
    rot = 0.0
    if pair.helix_angle:
        rot = float(helix_rotation(H, pair.helix_angle, pair.teeth, m))
        result = helical_result(transverse, rot)
    flow = kinematic_flow(result)
    # the contact mode is a property of the transverse pair (backlash, Eq 90)
    single = transverse.geometry.contact_mode == "single-flank"
    c = _common(transverse, m, H)
    if rot:
        c["tip1"] = axial_average(c["tip1"], result.phi, rot)
        c["tip2"] = axial_average(c["tip2"], result.phi, rot)
    h = 2.0 * np.pi / n
    vol = m * m * H
    volumes = {"V1": result.area1 * vol, "V2": result.area2 * vol}
    rates = {k: central_difference(v, h) for k, v in volumes.items()}
    lin = m * H
    openings = {"HV1": result.hv1 * lin, "LV1": result.lv1 * lin, "HV2": result.hv2 * lin,
                "LV2": result.lv2 * lin, "FG": result.fg * lin, "CL": result.cl * lin}
    var_in, var_out = result.var_in * vol, result.var_out * vol
    out = {}
    if outlines:
        out = {"dc1": _dc_outlines(transverse, 1), "dc2": _dc_outlines(transverse, 2)}
    groups = radial_groups_for_pair(pair, transverse)
    g = transverse.geometry
    inputs = {"design": pair.name, "n_steps": n, "gear2_phase_rad": g.phase,
              "center_distance_m": c["center_distance"],
              "casing_radius_m": c["casing_radius"], "opening_angle_rad": g.opening_angle,
              "helix_angle_rad": float(pair.helix_angle), "module_m": m, "width_m": H}
    return GeometryTable(family="involute", rotation=rot,
                         contact_mode="single-flank" if single else "dual-flank",
                         phi=result.phi, volumes=volumes, rates=rates, openings=openings,
                         var_in=var_in, var_out=var_out, dvar_in=central_difference(var_in, h),
                         dvar_out=central_difference(var_out, h),
                         fixed_in=float(np.mean(result.fixed_in)) * vol,
                         fixed_out=float(np.mean(result.fixed_out)) * vol,
                         kinematic_flow=flow.q_out * vol, relabel=_relabel(transverse, rot, vol),
                         hydraulic={name: helical_hydraulic_diameters(getattr(transverse, attr),
                                                                      transverse.phi, rot, m, H)
                                    for name, attr in (("HV1", "hv1"), ("LV1", "lv1"),
                                                       ("HV2", "hv2"), ("LV2", "lv2"),
                                                       ("FG", "fg"), ("CL", "cl"))},
                         extras=_extras(transverse),
                         forces={"A": groups.area, "IM": groups.moment},
                         outlines=out, inputs=inputs, **c)


def cchgp_table(teeth, pressure_angle, transverse_module, width, helix_angle, n_steps=None,
                casing_radius=None, opening_angle=np.pi / 3, n_jobs=1, outlines=True):
    """Geometry table of a continuous-contact helical pair (Sections 3.3.2, 5.5, Table 7).

    Parameters
    ----------
    teeth : int
    pressure_angle : float
        Transverse pressure angle [rad].
    transverse_module, width : float
        [m].
    helix_angle : float
        Helix angle at the pitch circle [rad] (``0 < Theta < 2 pi``).
    casing_radius : float, optional
        [m].
    """
    m, z = float(transverse_module), int(teeth)
    n = default_steps(z) if n_steps is None else int(n_steps)
    rc = None if casing_radius is None else float(casing_radius) / m
    tc = transverse_chambers(z, pressure_angle, n_steps=n, casing_radius=rc,
                             opening_angle=opening_angle, n_jobs=n_jobs)
    return cchgp_table_from_chambers(tc, pressure_angle, m, width, helix_angle,
                                     outlines=outlines)


def cchgp_table_from_chambers(tc, pressure_angle, transverse_module, width, helix_angle,
                              outlines=True):
    """:class:`GeometryTable` of a CCHGP from its transverse chambers
    (:func:`gearmodel.chambers.cchgp.transverse_chambers`)."""
    m, H, z = float(transverse_module), float(width), tc.teeth
    n = len(tc.phi)
    rot = float(cchgp_profile.helix_rotation(H, helix_angle, z, m))
    vol = helical_volumes(tc, rot)
    op = opening_lengths(tc, rot)
    flow = cchgp_kinematic_flow(vol)
    c = _common(tc.result, m, H)
    c["tip1"] = axial_average(c["tip1"], tc.phi, rot)
    c["tip2"] = axial_average(c["tip2"], tc.phi, rot)
    s = m * m * H
    lin = m * H
    volumes = {f"V{j}": getattr(vol, f"v{j}") * s for j in (1, 2, 3, 4)}
    rates = {f"V{j}": getattr(vol, f"d{j}") * s for j in (1, 2, 3, 4)}
    names = ["hv1", "hv2", "hv3", "hv4", "lv1", "lv2", "lv3", "lv4", "fg1", "fg2", "fg3",
             "cl1", "cl2", "cl3"]
    openings = {nm.upper(): getattr(op, nm) * lin for nm in names}
    flags = {"FG3_drive_upper": op.fg3_drive_upper, "CL3_drive_upper": op.cl3_drive_upper}
    fractions = {"up1": upper_fraction(tc.phi, tc.seal1, rot),
                 "up2": upper_fraction(tc.phi, tc.seal2, rot)}
    groups = cchgp_groups(tc, m, H, rot)
    h = 2.0 * np.pi / n
    var_in, var_out = vol.var_in * s, vol.var_out * s
    out = {}
    if outlines:
        out = {"dc1": _dc_outlines(tc.result, 1), "dc2": _dc_outlines(tc.result, 2)}
    g = tc.result.geometry
    inputs = {"teeth": z, "pressure_angle_rad": float(pressure_angle), "n_steps": n,
              "gear2_phase_rad": g.phase, "transverse_module_m": m, "width_m": H,
              "helix_angle_rad": float(helix_angle), "casing_radius_m": c["casing_radius"],
              "opening_angle_rad": g.opening_angle}
    return GeometryTable(family="cchgp", rotation=rot, contact_mode="continuous-contact",
                         phi=tc.phi, volumes=volumes, rates=rates, openings=openings,
                         var_in=var_in, var_out=var_out, dvar_in=central_difference(var_in, h),
                         dvar_out=central_difference(var_out, h),
                         fixed_in=float(np.mean(vol.fixed_in)) * s,
                         fixed_out=float(np.mean(vol.fixed_out)) * s,
                         kinematic_flow=flow.q_out * s, flags=flags,
                         vl={"VL1": op.vl1 * m * m, "VL2": op.vl2 * m * m},
                         fractions=fractions, extras=_extras(tc.result), outlines=out,
                         forces={"A": groups.area, "IM": groups.moment},
                         inputs=inputs, **c)
