"""Displacement-chamber geometric model of spur external gear pumps (Chapter 3, Sections 3.1-3.4).

For two identical gears at a centre distance inside a casing, at every angular step of one
revolution of gear 1 this module computes, per tooth space of gear 1 and of gear 2, the
displacement-chamber (DC) area ``A(phi)`` following the five rules of Section 3.1, the
inlet/outlet variable areas ``A_var`` (Section 3.2.3) and the top/mid/bot segment lengths
(Figures 47, 57, 58). The numerical kinematic flow of Section 4.1 is in
:mod:`gearmodel.kinematics.numerical`.

Lengths are in module units (areas in module units squared; multiply by ``m^2`` and the width
for volumes), angles in radians.

Frame and kinematics (Figure 55)
--------------------------------
Gear 1 (driver) is centred at the origin and turns clockwise by ``phi``; gear 2 is centred at
``(a, 0)`` and turns counter-clockwise by the same angle. The outlet is on ``y > 0``, the inlet
on ``y < 0``; tooth spaces travel through the mesh from the outlet to the inlet side. At
``phi = 0`` the space 0 of gear 1 is centred on the line of centres. Gear 2 is the point
reflection of gear 1 about the pitch point, rotated by the interlocking phase of
:func:`gearmodel.profiles.outline.mesh_phase`; in single flank (backlash above ``eps``) it is rotated back
by half the angular backlash so that the drive flanks touch (gear 2 is driven and lags). Where
that rotation would make the drive flanks penetrate (E8's backlash assumes meshing involute
coast flanks; Ref 1 at 33.36 mm runs with ``r_w < r_b,c``) gear 2 lags instead until the drive
flanks touch, found numerically over one pitch (see ``ChamberGeometry._drive_contact_lag``).

Chambers (Sections 3.2.1-3.2.4)
-------------------------------
A *pair* ``k`` is DC1 = space ``k`` of gear 1 (between teeth 1A and 1B, holding tooth 2A of
gear 2) and DC2 = the space of gear 2 between 2A and 2B that holds 1B (Figure 47). The *top*
segment joins the drive flanks of 1A and 2A, the *mid* segment the coast flanks of 2A and 1B
(its length is the backlash when the coast flanks are near contact) and the *bot* segment the
drive flanks of 1B and 2B; the bot segment of pair ``k`` is the top segment of pair ``k + 1``.
Each segment is the shortest line (shapely) between the working profiles (Section 3.2.2,
found from the profile slope with Conditions 1-2) of the two facing flanks. The deformed DC1
is bounded by the top segment, gear 1's outline from 1A to 1B through the root, the mid
segment and gear 2's outline over the tip of 2A; DC2 likewise. The undeformed DC is the part
of the addendum disc outside the gear within the sector between two tooth centrelines.

Since the configuration repeats every pitch, pair ``k`` at ``phi`` is pair 0 at the pair phase
``psi = phi + 2 pi k / N`` (same coordinates). The deformed/undeformed choice follows Rules 1-3
and Section 3.4: starting from the middle of the mesh (``psi = 0`` for DC1, ``psi = -phase``
for DC2, where the space is centred on the line of centres) and moving outwards in either
direction, the DC is deformed until the first phase where its deformed area exceeds the
undeformed area *and* the undeformed shape does not intersect the other gear (Figure 48);
from there on it stays undeformed. The transitions are searched on the union of all pair
phases that occur on the angular grid (Rule 3: one shape per angular position), which is the
same for every tooth space.

Variable areas (Section 3.2.3): every point of the fluid domain inside the addendum discs
belongs to the sector of a gear-1 or gear-2 space; where that DC is undeformed it covers the
point. The variable areas are therefore the parts of the sectors of the pairs in the mesh
window not covered by any DC; components with centroid ``y > 0`` form ``A_var,out``, the
others ``A_var,in``. Since an undeformed DC covers its own sector, only the sectors of the
deformed DCs are overlaid (with the gears clipped to their bounding box). The variable and fixed
areas repeat every pitch; when ``N`` divides the step count they are computed for the first
``n/N`` steps only, and the pair phases (built from integer numerators) repeat exactly, so the
DC pair is evaluated once per distinct phase. The annulus between the addendum and casing circles and the casing cusps
are the fixed inlet/outlet areas (split at ``y = 0``). Rule 5 is checked at every step: the sum
of all control-volume areas must equal the fluid area (casing discs minus the gears).

Notes
-----
Resolved from first principles where the text is silent (reported in the docstrings):

- Segments are computed between the *facing* flanks' working profiles (the drive flank of one
  tooth and the drive flank of its mate, or the two coast flanks), the involute parts
  identified with the slope conditions of Section 3.2.2.
- The undeformed DC is bounded by the addendum circle (Figure 45); the gap to the casing is part
  of the fixed port areas (or the radial gap over the sealed arc).
- The parallel-shift modification of Section 3.2.4 is implemented only as a check: the
  result reports ``needs_shift`` if a DC would be forced deformed with an area above the
  undeformed one (does not occur for the shipped designs).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import shapely
from shapely.geometry import Polygon

from gearmodel.chambers.polylines import (
    clip_outlines,
    clip_to_domain,
    drop_overlap_lobes,
    line_locate,
    nearest_points,
    placed_near_rect,
    segment_leaves_discs,
)
from gearmodel.chambers.probes import outline_index
from gearmodel.design.constraints import check_chamber_geometry
from gearmodel.errors import GeometryError
from gearmodel.meshing.contact import DUAL_FLANK_BACKLASH, backlash, single_flank
from gearmodel.profiles.involute import addendum_radius, root_radius
from gearmodel.profiles.outline import interlock_phase, mesh_phase, tooth_outline
from gearmodel.profiles.planar import repeat_teeth, rotate

__all__ = ["ChamberGeometry", "default_casing_radius", "working_profile_indices"]

OVERLAY_GRID = None                      # snapping grid of the overlay operations [module units]
#: offset [module units] of the outlines of the fast, area-only clipping (:meth:`pair_areas`)
_CLIP_OFFSET = 1e-12
_TIP_CLEARANCE = 0.065 / 2.89      # Ref 2: casing 19.36 mm over r_a = 19.295 mm [module units]


def default_casing_radius(outer_radius):
    """Casing radius used when none is given: ``r_a`` plus Ref 2's radial gap in module units."""
    return float(outer_radius) + _TIP_CLEARANCE


def working_profile_indices(tooth, tol=1e-9):
    """Working-profile index ranges of a tooth outline by the slope rule of Section 3.2.2.

    Parameters
    ----------
    tooth : ndarray, shape (n, 2)
        :func:`gearmodel.profiles.outline.tooth_outline` (centreline on +y, coast flank first).

    Returns
    -------
    (c0, c1), (d0, d1) : tuple of int
        Coast and drive working profiles as inclusive index ranges in ring order
        (``c0 < c1``: root to tip; ``d0 < d1``: tip to root).

    Notes
    -----
    The slope angle ``phi`` between the profile direction (tip towards root) and the inward
    radial direction is ``atan2(r dpsi, -dr)`` with ``psi`` the polar angle measured away from
    the centreline; on an involute it is the pressure angle at the radius. From the tip corner
    towards the root the working profile continues while ``phi > 0`` (Condition 1, undercut)
    and ``phi`` does not increase (Condition 2, base circle or large fillet).
    """
    r = np.hypot(tooth[:, 0], tooth[:, 1])
    psi = np.arctan2(tooth[:, 0], tooth[:, 1])
    r_tip = r.max()
    on_tip = np.nonzero(r >= r_tip - 1e-7)[0]

    def walk(start, step):
        j = start
        prev = np.inf
        while 0 <= j + step < len(r):
            k = j + step
            dr = r[k] - r[j]
            dpsi = (psi[k] - psi[j]) * (1.0 if step > 0 else -1.0)
            phi = np.arctan2(0.5 * (r[k] + r[j]) * dpsi, -dr)
            if phi <= 0.0 or phi > prev + 1e-3 * max(abs(prev), 1e-3):
                break
            prev = phi
            j = k
        return j

    d_tip = int(on_tip.max())
    c_tip = int(on_tip.min())
    d_end = walk(d_tip, +1)
    c_end = walk(c_tip, -1)
    return (c_end, c_tip), (d_tip, d_end)


@dataclass
class ChamberGeometry:
    """Outlines and pair-0 geometry of a gear pair in a casing (module units, radians).

    Build with :meth:`from_pair`; :meth:`evaluate_pair` gives pair-0 chambers at pair phases.
    """

    teeth: int
    center_distance: float
    outer_radius: float
    root_radius: float
    casing_radius: float
    opening_angle: float
    phase: float
    backlash: float
    module: float | None
    ring: np.ndarray               # gear-1 outline, clockwise, space 0 centred on +x at phi = 0
    tooth_points: int
    coast: tuple
    drive: tuple
    s_ring: np.ndarray = field(repr=False, default=None)
    #: repair invalid (degenerate) deformed DCs before the variable-area overlay; set by
    #: :meth:`from_outline` (a fully conjugate pair has zero-area DCs at the full engagement)
    repair_invalid: bool = False

    @property
    def contact_mode(self):
        """``"single-flank"`` or ``"dual-flank"``: the backlash at this centre distance against
        the 3 um of Eq 90 (:func:`gearmodel.meshing.contact.single_flank`)."""
        return "single-flank" if bool(single_flank(self.backlash, self.module)) else "dual-flank"

    # construction ---------------------------------------------------------------------
    @classmethod
    def from_pair(cls, pair, center_distance=None, casing_radius=None, opening_angle=np.pi / 3,
                  n_involute=150, n_fillet=40, contact="auto", eps=DUAL_FLANK_BACKLASH):
        """Geometry of a :class:`gearmodel.GearPair`.

        Parameters
        ----------
        pair : GearPair
        center_distance : float, optional
            [module units]; default ``pair.center_distance / pair.module`` or dual flank.
        casing_radius : float, optional
            [module units]; default :func:`default_casing_radius`.
        opening_angle : float
            Angle [rad] of each port opening measured at each gear centre from the line of
            centres (Ref 2: 60 deg). Only used to flag which spaces face a port.
        n_involute, n_fillet : int
            Points per involute and per fillet of :func:`gearmodel.profiles.outline.tooth_outline`.
        contact : {"auto", "dual", "single"}
            Placement of gear 2: ``auto`` takes single flank when the backlash (ERRATA E8)
            exceeds ``eps`` [m] (needs ``pair.module``; module units otherwise).
        """
        z = int(pair.teeth)
        args = (pair.profile_shift, pair.addendum, pair.dedendum, pair.alpha_d, pair.alpha_c,
                pair.rho_d, pair.rho_c)
        m = pair.module
        if center_distance is None:
            center_distance = pair.center_distance_module_units()
        a = float(center_distance)
        # a pair the chamber model cannot build is refused by name before any polygon
        check_chamber_geometry(z, pair.profile_shift, pair.addendum, pair.dedendum, a,
                               where=pair.name or "design", module=pair.module)
        ra = float(addendum_radius(z, pair.profile_shift, pair.addendum))
        rr = float(root_radius(z, pair.profile_shift, pair.dedendum))
        rc = default_casing_radius(ra) if casing_radius is None else float(casing_radius)
        tooth = tooth_outline(z, *args, n_involute=n_involute, n_fillet=n_fillet)[:-1]
        coast, drive = working_profile_indices(tooth)
        nt = len(tooth)
        beta0 = -(np.pi / 2.0 - np.pi / z)
        ring = rotate(repeat_teeth(tooth, z), beta0)
        reason = shapely.is_valid_reason(Polygon(ring))
        if reason != "Valid Geometry":
            raise GeometryError(f"{pair.name or 'design'}: the gear outline is not a simple "
                                f"ring ({reason}); the chamber model needs one")
        closed = np.vstack([ring, ring[:1]])
        phase_mid, _ = mesh_phase(z, *args, a, poly1=closed)
        j = float(backlash(a, z, pair.profile_shift, pair.alpha_d, pair.alpha_c))
        single = (contact == "single") or (contact == "auto" and bool(single_flank(j, m, eps)))
        s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(closed, axis=0).T))])
        g = cls(z, a, ra, rr, rc, float(opening_angle), float(phase_mid), j, m, ring, nt,
                coast, drive, s)
        if single:
            # gear 2 lags by half the angular backlash (E8) unless that makes the drive flanks
            # penetrate; then it lags until the drive flanks touch (numerical edge)
            lag = 0.5 * j / (0.5 * a)
            edge, spread = g._drive_contact_lag()
            if lag > edge:
                lag = edge - spread
            g.phase = float(phase_mid - lag)
        return g

    @classmethod
    def from_outline(cls, outline, teeth, center_distance, casing_radius=None,
                     opening_angle=np.pi / 3, phase=None, module=None, contact="auto",
                     eps=DUAL_FLANK_BACKLASH):
        """Geometry of two identical gears of a generic transverse profile given as a polygon.

        Parameters
        ----------
        outline : ndarray, shape (N * n, 2)
            Closed gear outline (first point not repeated) made of ``teeth`` copies of one
            tooth of ``n`` points, clockwise, tooth 0 centred on +y and each tooth starting at
            its left (coast-side) space centreline, as :func:`gearmodel.profiles.cchgp.gear_outline`
            (or :func:`gearmodel.profiles.outline.tooth_outline` repeated). Any length unit; the
            results are in that unit (module units if ``module`` is given in metres).
        teeth : int
        center_distance : float
            Same unit as ``outline``.
        casing_radius : float, optional
            Default :func:`default_casing_radius` of the largest outline radius.
        opening_angle : float
            Port opening angle [rad] (see :meth:`from_pair`).
        phase : float, optional
            Interlocking rotation of gear 2 (see the module notes); default the middle of the
            zero-overlap interval found numerically (:func:`gearmodel.profiles.outline.interlock_phase`), i.e. the
            dual-flank phase for a conjugate pair without backlash.
        module : float, optional
            [m]; only used to convert ``eps`` into outline units (taken as outline units
            otherwise).
        contact : {"auto", "dual", "single"}
            ``single`` (or ``auto`` with a free interval wider than ``eps`` at the pitch
            radius ``a/2``) lags gear 2 until the drive flanks touch; ignored when ``phase``
            is given.

        Notes
        -----
        The outer and root radii are the largest and smallest outline radii; the working
        profiles follow the slope rule of :func:`working_profile_indices` (on the
        involute/circular-arc CCHGP tooth: tip arc and involute, the root arc excluded). The
        involute path :meth:`from_pair` is unchanged.
        """
        z = int(teeth)
        pts = np.asarray(outline, dtype=float)
        if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) % z:
            raise ValueError("outline must be (teeth * n, 2) with n points per tooth")
        nt = len(pts) // z
        tooth = pts[:nt]
        coast, drive = working_profile_indices(tooth)
        rad = np.hypot(pts[:, 0], pts[:, 1])
        ra, rr = float(rad.max()), float(rad.min())
        a = float(center_distance)
        rc = default_casing_radius(ra) if casing_radius is None else float(casing_radius)
        beta0 = -(np.pi / 2.0 - np.pi / z)
        ring = rotate(pts, beta0)
        closed = np.vstack([ring, ring[:1]])
        s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(closed, axis=0).T))])
        if phase is not None:
            return cls(z, a, ra, rr, rc, float(opening_angle), float(phase), 0.0, module, ring,
                       nt, coast, drive, s, repair_invalid=True)
        phase_mid, _, width = interlock_phase(ring, z, a, ra)
        j = width * 0.5 * a                       # free interval as an arc at radius a/2
        g = cls(z, a, ra, rr, rc, float(opening_angle), float(phase_mid), j, module, ring, nt,
                coast, drive, s, repair_invalid=True)
        if contact == "single" or (contact == "auto" and bool(single_flank(j, module, eps))):
            edge, spread = g._drive_contact_lag()
            g.phase = float(phase_mid - max(min(0.5 * width, edge - spread), 0.0))
        return g

    def _drive_contact_lag(self, n_psi=64, n_iter=42):
        """Largest lag of gear 2 behind the mid phase with the gears free over one pitch.

        Gear 2 is turned back from the middle of the free interval (``self.phase`` must be the
        mesh-phase mid point) until the drive flanks touch, by bisection of the outline
        overlap (shapely ``intersects``) at ``n_psi`` pair phases of one pitch. Returns the
        smallest contact lag over the phases and their spread (a margin for the phases in
        between, of the order of the outline discretisation, 3e-6 rad for Ref 1).

        Notes
        -----
        E8's backlash assumes involute coast flanks in mesh; at Ref 1's 33.36 mm
        (``r_w < r_b,c``: the coast flanks have no line of action) the free interval is set
        by non-conjugate parts of the profiles, the half-backlash rotation overshoots by
        1.5e-3 rad and the drive flanks penetrate (overlap 5e-3 module units squared, which
        made the deformed chambers self-intersecting).
        """
        a, ra, z = self.center_distance, self.outer_radius, self.teeth
        pitch = 2.0 * np.pi / z
        psi = np.arange(n_psi) * pitch / n_psi
        rect = (a - ra - 1e-6, -ra, ra + 1e-6, ra)
        rects = np.tile(rect, (n_psi, 1))

        def lens(which, phase):
            # the gear placed as gear1 / gear2 at ``phase``, clipped to the lens box (only
            # the vertices the clip needs: the same clipped polygons, placed_near_rect)
            t = -phase if which == 1 else phase + self.phase + np.pi
            return shapely.clip_by_rect(placed_near_rect(
                self.ring, np.cos(t), np.sin(t), 0.0 if which == 1 else a, rects), *rect)

        G1 = lens(1, psi)
        lo = np.full(n_psi, 0.5 * pitch)     # overlapping lag (teeth on teeth)
        hi = np.zeros(n_psi)                # free lag (mid of the free interval)
        if np.any(shapely.intersects(G1, lens(2, psi))):
            return 0.0, 0.0                 # no free interval (dual flank or interference)
        for _ in range(n_iter):
            mid = 0.5 * (lo + hi)
            G2 = lens(2, psi - mid)
            hit = shapely.intersects(G1, G2)
            lo = np.where(hit, mid, lo)
            hi = np.where(hit, hi, mid)
        return float(hi.min()), float(np.ptp(hi))

    # placement ------------------------------------------------------------------------
    def gear1(self, psi, coords=None):
        """Gear-1 outline(s) (or gear-frame ``coords``) at rotation ``psi``: ``(..., M, 2)``."""
        pts = self.ring if coords is None else coords
        psi = np.asarray(psi, dtype=float)
        c, s = np.cos(-psi)[..., None], np.sin(-psi)[..., None]
        x, y = pts[:, 0], pts[:, 1]
        return np.stack([c * x - s * y, s * x + c * y], axis=-1)

    def gear2(self, psi, coords=None):
        """Gear-2 outline(s) (or gear-frame ``coords``) at rotation ``psi``: ``(..., M, 2)``."""
        pts = self.ring if coords is None else coords
        psi = np.asarray(psi, dtype=float)
        t = psi + self.phase + np.pi
        c, s = np.cos(t)[..., None], np.sin(t)[..., None]
        x, y = pts[:, 0], pts[:, 1]
        return np.stack([c * x - s * y + self.center_distance, s * x + c * y], axis=-1)

    def _idx(self, tooth, flank):
        lo, hi = self.coast if flank == "coast" else self.drive
        off = (tooth % self.teeth) * self.tooth_points
        return np.arange(lo, hi + 1) + off

    @cached_property
    def outline_polygon(self):
        """The gear outline :attr:`ring` as one prepared polygon in its own gear frame (either
        gear's: both are the same outline), for predicates and clips against many shapes."""
        poly = Polygon(self.ring)
        shapely.prepare(poly)
        return poly

    @cached_property
    def _clip_outlines(self):
        """The outlines of :func:`gearmodel.chambers.polylines.clip_to_domain`: as they are
        (exact) and moved ``_CLIP_OFFSET`` off the chambers' edges (for areas only)."""
        return {True: clip_outlines(self, 0.0), False: clip_outlines(self, _CLIP_OFFSET)}

    @cached_property
    def outline_index(self):
        """The gear outline :attr:`ring` in its own gear frame indexed for point location
        (:func:`gearmodel.chambers.probes.outline_index`); place it with :meth:`gear_index`."""
        return outline_index(self.ring, encloses_origin=True)

    def gear_index(self, which, psi):
        """:attr:`outline_index` placed as gear ``which`` (1 or 2) at the pair phase ``psi``
        (as :meth:`gear1` / :meth:`gear2` place the outline)."""
        if which == 1:
            return self.outline_index.placed(-float(psi))
        return self.outline_index.placed(float(psi) + self.phase + np.pi, self.center_distance)

    @cached_property
    def undeformed_area(self):
        """Area of the undeformed DC (module units squared)."""
        return float(shapely.area(Polygon(self.undeformed_coords())))

    @property
    def dc2_mid_phase(self):
        """Pair phase at which the DC2 space is centred on the line of centres."""
        return -self.phase

    # undeformed chambers ---------------------------------------------------------------
    def undeformed_coords(self, n_arc=120):
        """Gear-frame ring of the undeformed space between ring teeth 0 and 1.

        Gear 1's outline from the drive tip corner of tooth 0 through the root space to the
        coast tip corner of tooth 1, closed by the addendum arc (Figure 45). Placed with
        :meth:`gear1` it is DC1 of pair 0, with :meth:`gear2` DC2 of pair 0.
        """
        if n_arc == 120:
            return self._undeformed_ring
        return self._undeformed_ring_of(n_arc)

    @cached_property
    def _undeformed_ring(self):
        """:meth:`undeformed_coords` at its default arc resolution (computed once; read
        only)."""
        ring = self._undeformed_ring_of(120)
        ring.flags.writeable = False
        return ring

    def _undeformed_ring_of(self, n_arc):
        """:meth:`undeformed_coords` with ``n_arc`` points on the addendum arc."""
        nt = self.tooth_points
        d_tip, c_tip = self.drive[0], nt + self.coast[1]
        body = self.ring[d_tip:c_tip + 1]
        t0 = np.arctan2(body[0, 1], body[0, 0])
        t1 = np.arctan2(body[-1, 1], body[-1, 0])
        t = np.linspace(t1, t0, n_arc)[1:-1]
        arc = self.outer_radius * np.column_stack([np.cos(t), np.sin(t)])
        return np.vstack([body, arc])

    def addendum_coords(self, n_arc=120):
        """Gear-frame ring of the gear closed by addendum arcs over every space (``A_i``)."""
        nt = self.tooth_points
        tip = self.ring[self.coast[1]:self.drive[0] + 1]        # tooth 0 tip land and corners
        c1 = self.ring[nt + self.coast[1]]
        t0 = np.arctan2(tip[-1, 1], tip[-1, 0])
        t1 = np.arctan2(c1[1], c1[0])
        t = np.linspace(t0, t1, n_arc)[1:-1]
        arc = self.outer_radius * np.column_stack([np.cos(t), np.sin(t)])
        unit = np.vstack([tip, arc])
        return repeat_teeth(unit, self.teeth)

    # pair-0 evaluation -----------------------------------------------------------------
    def turns(self, psi):
        """Cosines and sines of the rotations of gear 1 and gear 2 at the pair phases ``psi``
        (as :meth:`gear1` and :meth:`gear2` place them): ``(c1, s1, c2, s2)``, arrays of the
        shape of ``psi``. Computed once per batch of phases and indexed by the placements
        below, so that every subset of a batch gets the same coordinates bit for bit."""
        psi = np.asarray(psi, dtype=float)
        t = psi + self.phase + np.pi
        return np.cos(-psi), np.sin(-psi), np.cos(t), np.sin(t)

    def placed(self, turns, which, rows, coords=None):
        """Outline(s) of gear ``which`` (1 or 2), or the gear-frame ``coords``, at the phases
        ``rows`` of a batch with :meth:`turns` ``turns``: ``(len(rows), M, 2)``, the numbers
        of ``gear1(psi[rows], coords)`` / ``gear2``."""
        pts = self.ring if coords is None else coords
        c, s = (turns[0], turns[1]) if which == 1 else (turns[2], turns[3])
        c, s = c[rows][:, None], s[rows][:, None]
        x, y = pts[:, 0], pts[:, 1]
        if which == 1:
            return np.stack([c * x - s * y, s * x + c * y], axis=-1)
        return np.stack([c * x - s * y + self.center_distance, s * x + c * y], axis=-1)

    def _placed_points(self, turns, which, rows, cols):
        """Ring points ``cols`` of gear ``which`` at the phases ``rows`` (paired, (K,)):
        ``(K, 2)``, the numbers of :meth:`placed`."""
        c, s = (turns[0], turns[1]) if which == 1 else (turns[2], turns[3])
        c, s = c[rows], s[rows]
        x, y = self.ring[cols, 0], self.ring[cols, 1]
        if which == 1:
            return np.column_stack([c * x - s * y, s * x + c * y])
        return np.column_stack([c * x - s * y + self.center_distance, s * x + c * y])

    def evaluate_pair(self, psi, which=(1, 2)):
        """Deformed pair-0 chambers at pair phases ``psi`` (array).

        Parameters
        ----------
        psi : array_like
            Pair phases [rad].
        which : tuple of int
            The DCs to build (1: the gear-1 space, 2: the gear-2 space); the segments are
            always returned.

        Returns
        -------
        dict
            ``dc1``, ``dc2`` (valid shapely polygons, multi-part where an overlap of the
            gears splits a DC, or the ring as built when it cannot be repaired), ``area1``,
            ``area2``, ``valid1``, ``valid2`` (whether the ring as built is a simple polygon;
            Rule 2 takes one that is not as a DC that cannot be formed), ``top``, ``mid``,
            ``bot`` (segment lengths [module units]); only the keys of the DCs in ``which``.
        """
        psi = np.atleast_1d(np.asarray(psi, dtype=float))
        turns = self.turns(psi)
        segs = self.pair_segments(psi, turns)
        out = dict(psi=psi, top=segs["top"]["length"], mid=segs["mid"]["length"],
                   bot=segs["bot"]["length"])
        out.update(self.pair_chambers(psi, segs, which, turns))
        return out

    def pair_segments(self, psi, turns=None, names=("top", "mid", "bot")):
        """Top, mid and bot segments of pair 0 at the pair phases ``psi`` (Figure 47).

        Each is the shortest line between the working profiles of two facing flanks: top
        between the drive flanks of 1A (gear-1 ring tooth 0) and 2A (gear-2 ring tooth 1), mid
        between the coast flanks of 2A and 1B (gear-1 ring tooth 1), bot between the drive
        flanks of 1B and 2B (gear-2 ring tooth 0).

        ``names`` selects the segments (DC1 needs top and mid, DC2 mid and bot).

        Returns
        -------
        dict
            Per segment name a dict of ``p1``, ``p2`` (end points on gear 1 and gear 2,
            (n, 2), module units), ``t1``, ``t2`` (their arc-length positions along each
            gear's ring, :attr:`s_ring`) and ``length`` (n,).
        """
        psi = np.atleast_1d(np.asarray(psi, dtype=float))
        turns = self.turns(psi) if turns is None else turns
        rows = np.arange(psi.size)
        s = self.s_ring
        segs = {}
        for name, (ta, fa), (tb, fb) in (("top", (0, "drive"), (1, "drive")),
                                         ("mid", (1, "coast"), (1, "coast")),
                                         ("bot", (1, "drive"), (0, "drive"))):
            if name not in names:
                continue
            ia, ib = self._idx(ta, fa), self._idx(tb, fb)
            A = self.placed(turns, 1, rows, self.ring[ia])
            B = self.placed(turns, 2, rows, self.ring[ib])
            pts = nearest_points(A, B)
            pa, pb = np.ascontiguousarray(pts[:, 0]), np.ascontiguousarray(pts[:, 1])
            segs[name] = dict(p1=pts[:, 0], p2=pts[:, 1],
                              t1=s[ia[0]] + line_locate(A, pa), t2=s[ib[0]] + line_locate(B, pb),
                              length=np.hypot(*(pts[:, 1] - pts[:, 0]).T))
        return segs

    def pair_areas(self, psi, which, clip_above=None, exact=True):
        """Area [module units squared] and simplicity of DC ``which`` of pair 0 at the pair
        phases ``psi``, built from its two segments only (:meth:`pair_chambers`): ``(area,
        valid)``. With ``clip_above`` an area at or below it is that of the DC before its
        clipping to the domain (:meth:`pair_chambers`): the clipped one is not larger. Not
        ``exact``: the clipped areas within 1e-11 module units squared (faster)."""
        psi = np.atleast_1d(np.asarray(psi, dtype=float))
        turns = self.turns(psi)
        segs = self.pair_segments(psi, turns, ("top", "mid") if which == 1 else ("mid", "bot"))
        r = self.pair_chambers(psi, segs, (which,), turns, clip_above, exact)
        return r[f"area{which}"], r[f"valid{which}"]

    def pair_chambers(self, psi, segs, which=(1, 2), turns=None, clip_above=None, exact=True):
        """Deformed pair-0 DCs at the pair phases ``psi`` from their :meth:`pair_segments`.

        DC1 runs from the top segment along gear 1's outline through the root of space 0 to
        the mid segment and back over the tip of 2A along gear 2's outline; DC2 from the bot
        segment along gear 2's outline to the mid segment and back over the tip of 1B. A ring
        that is not simple loses the faces inside both gears (:func:`gearmodel.chambers.polylines.drop_overlap_lobes`);
        a simple one whose segments may leave the addendum discs or cut a tooth corner is
        clipped to the discs and cut by the gears (:func:`gearmodel.chambers.polylines.clip_to_domain`).

        Parameters
        ----------
        psi : ndarray (n,)
        segs : dict
            :meth:`pair_segments` at ``psi``.
        which : tuple of int
            DCs to build (1, 2).
        turns : tuple, optional
            :meth:`turns` at ``psi``.
        clip_above : float, optional
            Clip only the DCs whose area as built exceeds this [module units squared] (for a
            comparison of the area with it: clipping only removes area); the others are
            returned as built.
        exact : bool
            False: clip to the outlines moved ``_CLIP_OFFSET`` off the chambers' edges, whose
            overlays GEOS nodes without snapping (several times faster; the areas within
            1e-11, for comparisons of areas only).

        Returns
        -------
        dict
            ``dc<w>`` (object array of polygons), ``area<w>`` [module units squared],
            ``valid<w>`` (the ring as built is simple) and ``walls<w>`` (the runs of outline
            vertices of a ring kept as built, else None) for each ``w`` in ``which``.
        """
        psi = np.atleast_1d(np.asarray(psi, dtype=float))
        turns = self.turns(psi) if turns is None else turns
        sv = self.s_ring[:-1]
        top, mid, bot = segs.get("top"), segs["mid"], segs.get("bot")
        a_u = self.undeformed_area
        out = {}
        for w in which:
            if w == 1:
                # top(g1) -> g1 outline -> mid(g1) -> mid(g2) -> g2 over the tip of 2A -> top(g2)
                pieces = [top["p1"], (1, top["t1"], mid["t1"]), mid["p1"], mid["p2"],
                          (2, mid["t2"], top["t2"]), top["p2"]]
                ends = (top, mid)
            else:
                # bot(g2) -> g2 outline -> mid(g2) -> mid(g1) -> g1 over the tip of 1B -> bot(g1)
                pieces = [bot["p2"], (2, bot["t2"], mid["t2"]), mid["p2"], mid["p1"],
                          (1, mid["t1"], bot["t1"]), bot["p1"]]
                ends = (mid, bot)
            dc, counts = self._rings(turns, sv, pieces)
            # whether each ring is simple as built: Rule 2 and the clipping below keep reading
            # an invalid ring as a DC that cannot be formed; its polygon loses the faces
            # inside both gears so that the overlays downstream get a valid one
            ok = shapely.is_valid(dc)
            bad = np.nonzero(~ok)[0]
            if bad.size:
                dc[bad] = drop_overlap_lobes(dc[bad], self.placed(turns, 1, bad),
                                              self.placed(turns, 2, bad))
            # the mobile domain ends at the addendum circles (Figure 52): clip the chambers
            # whose segments leave both addendum discs (long segments near the transitions);
            # the outline chords stay inside the addendum discs: only the segments can leave
            leaves = np.zeros(psi.size, dtype=bool)
            for sg in ends:
                leaves |= segment_leaves_discs(sg["p1"], sg["p2"], self.center_distance,
                                                self.outer_radius)
            # near the transitions (large chambers) a segment may also cut a tooth corner
            area = shapely.area(dc)
            clip = ((area > 0.5 * a_u) | leaves) & ok
            if clip_above is not None:
                clip &= area > clip_above
            ids = np.nonzero(clip)[0]
            if ids.size:
                dc[ids] = clip_to_domain(self, dc[ids], turns, ids, self._clip_outlines[exact])
            # the outline chains of the rings kept as built (vertices 1.. and after the two
            # mid points): their edges are walls (:func:`gearmodel.chambers.openings.classify_openings`)
            runs = np.full(psi.size, None, dtype=object)
            kept = ok.copy()
            kept[ids] = False
            n1, n2 = counts[1], counts[4]
            for i in np.nonzero(kept)[0]:
                runs[i] = ((1, int(n1[i])), (int(n1[i]) + 3, int(n2[i])))
            out[f"dc{w}"] = dc
            out[f"area{w}"] = shapely.area(dc)
            out[f"valid{w}"] = ok
            out[f"walls{w}"] = runs
        return out

    def _rings(self, turns, sv, pieces):
        """Polygons of rings made of ``pieces`` per phase: end points ``(n, 2)`` and outline
        chains ``(gear, t_from, t_to)`` (the ring vertices of that gear strictly between the
        arc-length positions, placed at each phase); and the vertex count of each piece
        (list of (n,) arrays)."""
        n = len(turns[0])
        counts, spans = [], []
        for pc in pieces:
            if isinstance(pc, tuple):
                lo = np.searchsorted(sv, pc[1], side="right")      # first vertex beyond t_from
                hi = np.searchsorted(sv, pc[2], side="left")       # first vertex from t_to on
                cnt = np.maximum(hi - lo, 0)
                counts.append(cnt)
                spans.append((pc[0], lo))
            else:
                counts.append(np.ones(n, dtype=int))
                spans.append(None)
        lens = np.sum(counts, axis=0)
        coords = np.empty((int(lens.sum()), 2))
        at = np.cumsum(lens) - lens                                    # ring starts
        for pc, cnt, span in zip(pieces, counts, spans):
            if span is None:
                coords[at] = pc
            else:
                rows = np.repeat(np.arange(n), cnt)
                k = np.arange(rows.size) - np.repeat(np.cumsum(cnt) - cnt, cnt)
                coords[at[rows] + k] = self._placed_points(turns, span[0], rows, span[1][rows] + k)
            at = at + cnt
        index = np.repeat(np.arange(n), lens)
        return shapely.polygons(shapely.linearrings(coords, indices=index)), counts
