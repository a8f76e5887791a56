"""Groove placement of Section 4.4 (Eqs 137, 147-148, Figures 81, 87, 102): rectangular grooves
whose edges switch each tooth space where the porting model assumes, for spur and helical pairs.

Maximum-delivery porting and the porting overlap of :func:`section44_placement`: at
``eta = 0`` and no overlap the delivery groove reaches a space only through the cusp between
the two tangent flanks at its delimiting contact, so the lateral opening (the overlap area of
Eq 191) closes much faster than the contact reaches the edge: Ref 2 spur HG1 is 0.34, 0.054,
0.005, 0.0006 and 0 mm^2 at 1.5, 0.74, 0.50, 0.25 and 0 deg before the minimum volume, while
the volume still falls (0.56 mm^3/deg^2 about the minimum). The space is then nearly sealed
for the last half degree: at 0 bar without leakage it peaks at 94 bar at 100 rpm and the
outlet flow misses that space's last delivery, a notch that makes the outlet ripple 12-16 %
larger than the kinematic one at every speed from 100 to 2000 rpm. A porting overlap of 1 deg
(each groove 0.5 deg longer) keeps it within 1.0-4.7 %, as Figure 189 shows for
maximum-delivery porting.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gearmodel.design.evaluation import evaluate
from gearmodel.grooves.shapes import GrooveLayout, rectangular_groove
from gearmodel.kinematics.porting import (
    dual_flank_switch_parameters,
    secondary_contact_ratio,
)
from gearmodel.meshing.contact import (
    DUAL_FLANK_BACKLASH,
    backlash,
    base_pitch,
    contact_ratio,
    single_flank,
    working_pressure_angle,
)
from gearmodel.profiles.involute import addendum_radius, base_radius, root_radius

__all__ = ["GroovePlacement", "helical_section44_layout", "section44_layout",
    "section44_placement"]


# ----------------------------------------------------------------------------------------
# Section 4.4 placement
# ----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class GroovePlacement:
    """Section 4.4 groove edges of a pair (module units, radians; see the module docstring).

    Attributes
    ----------
    contact : {"dual", "single"}
    center_distance, module : float
        ``a`` [module units]; module [m] or None.
    eta1, eta2 : float
        Delivery-reduction ratios (single flank: ``eta2 = eta1``).
    cr_p, cr_s : float
        Contact ratios on the primary and secondary lines of action at ``r_w = a/2``
        (``cr_s`` NaN for single flank).
    c1, c2 : float
        Eq 148 parameters (single flank: ``1 + (CR_p - 1) eta`` and NaN).
    alpha_w_d, alpha_w_c : float
        Working pressure angles ``arccos(r_b / (a/2))`` of the drive and coast flanks.
    delivery_edge, suction_edge : (float, float)
        Inner-edge distances from the line of centres on the gear-1 side (``x < a/2``) and the
        gear-2 side (``x >= a/2``).
    delivery_contacts, suction_contacts : tuple of (x, y)
        Switching contact points: dual flank (DC1, DC2), single flank (combined space).
    delivery_x, suction_x : (float, float)
        ``x`` extent of the grooves.
    outer : float
        Outer edge distance from the line of centres.
    root_radius, outer_radius : float
    overlap : float
        Porting overlap [rad] (see :func:`section44_placement`).
    """

    contact: str
    center_distance: float
    module: float | None
    eta1: float
    eta2: float
    cr_p: float
    cr_s: float
    c1: float
    c2: float
    alpha_w_d: float
    alpha_w_c: float
    delivery_edge: tuple
    suction_edge: tuple
    delivery_contacts: tuple
    suction_contacts: tuple
    delivery_x: tuple
    suction_x: tuple
    outer: float
    root_radius: float
    outer_radius: float
    overlap: float = 0.0

    @property
    def symmetric(self):
        """Mirror symmetry of the two grooves about the line of centres."""
        return (np.allclose(self.delivery_edge, self.suction_edge, rtol=0, atol=1e-12)
                and np.allclose(self.delivery_x, self.suction_x, rtol=0, atol=1e-12))

    def grooves(self):
        """``(delivery, suction)`` polygons."""
        a2 = 0.5 * self.center_distance
        dg = rectangular_groove(+1, self.delivery_edge[0], *self.delivery_x, self.outer,
                                self.delivery_edge[1], a2)
        sg = rectangular_groove(-1, self.suction_edge[0], *self.suction_x, self.outer,
                                self.suction_edge[1], a2)
        return dg, sg

    def record(self):
        """Plain-number summary with lengths also in mm (when the module is known)."""
        out = {"contact": self.contact, "eta1": self.eta1, "eta2": self.eta2,
               "cr_p": self.cr_p, "cr_s": self.cr_s, "c1": self.c1, "c2": self.c2,
               "alpha_w_d_deg": math.degrees(self.alpha_w_d),
               "alpha_w_c_deg": math.degrees(self.alpha_w_c),
               "center_distance": self.center_distance,
               "delivery_edge": list(self.delivery_edge),
               "suction_edge": list(self.suction_edge),
               "delivery_x": list(self.delivery_x), "suction_x": list(self.suction_x),
               "outer": self.outer, "overlap_deg": math.degrees(self.overlap)}
        if self.module is not None:
            mm = self.module * 1e3
            for key in ("center_distance", "outer"):
                out[f"{key}_mm"] = out[key] * mm
            for key in ("delivery_edge", "suction_edge", "delivery_x", "suction_x"):
                out[f"{key}_mm"] = [v * mm for v in out[key]]
        return {k: (float(v) if isinstance(v, (float, np.floating)) else v)
                for k, v in out.items()}


def section44_placement(pair, eta=0.0, eta2=None, center_distance=None, contact="auto",
                        eps=DUAL_FLANK_BACKLASH, align="contacts", width=None, outer=None,
                        overlap=0.0):
    """Groove edges that switch every tooth space where Section 4.4 assumes (Eqs 137, 147-148).

    Parameters
    ----------
    pair : GearPair
    eta : float
        Delivery-reduction ratio in [0, 1] (0: maximum delivery, switch at the minimum
        volume; 1: minimum delivery, switch at the start of the tooth-flank sealing). For
        dual flank it is ``eta1`` (V1, the gear-1 spaces).
    eta2 : float, optional
        Dual flank: ``eta2`` (V2); default ``eta``. Ignored for single flank.
    center_distance : float, optional
        [module units]; default ``pair.center_distance / pair.module``, else dual flank.
    contact : {"auto", "dual", "single"}
        ``auto``: single flank when the backlash (ERRATA E8) exceeds ``eps`` [m] (module
        units without a module), as :meth:`gearmodel.chambers.placement.ChamberGeometry.from_pair`.
    align : {"contacts", "pitch"}
        ``x`` centre of each groove: the mean ``x`` of the switching contacts it serves, or
        the pitch point. Does not change the switching angles.
    width : float, optional
        ``x`` extent of each groove [module units]; default ``a - 2 r_r`` (between the root
        circles on the line of centres, Figures 81/87).
    outer : float, optional
        Outer edge distance [module units]; default the height of the addendum-circle
        intersection ``sqrt(r_a^2 - a^2/4)`` (where the port begins), at least the largest
        inner edge plus half the width.
    overlap : float
        Porting overlap [rad of gear rotation], at least 0: the delivery groove closes
        ``overlap / 2`` after the Section 4.4 switching angle and the suction groove opens
        ``overlap / 2`` before it, so each space sees both grooves for ``overlap`` (the "small
        overlapping porting designed to release internal pressure overshoot" of Section
        4.4.1, which the kinematic analysis treats as connected porting). Each inner edge
        moves towards the line of centres by the travel of its switching contact along its
        line of action, ``r_b (overlap / 2)``, projected on ``y`` (``cos alpha'``).

    Returns
    -------
    GroovePlacement

    Notes
    -----
    The edges follow Section 4.4 (Eqs 137, 147-148). ``CR_p`` and ``CR_s`` are evaluated at
    the operating pitch radius ``a/2`` (``r'_p`` in dual flank) with the working-involute start
    ``r_uc`` (:func:`gearmodel.meshing.contact.contact_ratio`,
    :func:`gearmodel.kinematics.porting.secondary_contact_ratio`); base pitches use the design
    angles (ERRATA E6). Dual flank requires ``|C1 - C2| < 1`` (Eq 148) and the coast sealing
    of Eq 142. Why maximum-delivery porting (``eta = 0``) wants an ``overlap``: see the
    module docstring.
    """
    eta1, eta2, overlap = _checked_ratios(pair, eta, eta2, overlap, align)
    z = int(pair.teeth)
    m = pair.module
    if center_distance is None:
        center_distance = pair.center_distance_module_units()
    a = float(center_distance)
    ra, rr, rbd, rbc, ruc_d, ruc_c = _pair_radii(pair, z)
    single = _single_flank_contact(pair, a, contact, eps)
    rw = 0.5 * a
    awd = float(working_pressure_angle(rw, rbd))
    awc = float(working_pressure_angle(rw, rbc))
    cr_p = float(contact_ratio(rw, rbd, ruc_d, ra, pair.alpha_d))
    h = 0.5 * a
    if single:
        eta2 = eta1
        cr_s, c1, c2, e_d, e_s, dcon, scon = _single_flank_edges(pair, eta1, cr_p, overlap, rbd,
                                                                 awd, h)
    else:
        cr_s, c1, c2, e_d, e_s, dcon, scon = _dual_flank_edges(pair, eta1, eta2, cr_p, overlap,
                                                               rw, rbd, rbc, ruc_c, ra, awd, awc,
                                                               h)
    w = float(a - 2.0 * rr) if width is None else float(width)
    if not w > 0.0:
        raise ValueError("groove width must be positive")
    xd, xs = _groove_centres(align, dcon, scon, h)
    if outer is None:
        outer = max(math.sqrt(max(ra * ra - h * h, 0.0)), max(*e_d, *e_s) + 0.5 * w)
    return GroovePlacement(
        contact="single" if single else "dual", center_distance=a, module=m, eta1=eta1,
        eta2=eta2, cr_p=cr_p, cr_s=cr_s, c1=float(c1), c2=float(c2), alpha_w_d=awd,
        alpha_w_c=awc, delivery_edge=tuple(float(v) for v in e_d),
        suction_edge=tuple(float(v) for v in e_s),
        delivery_contacts=tuple(tuple(float(c) for c in p) for p in dcon),
        suction_contacts=tuple(tuple(float(c) for c in p) for p in scon),
        delivery_x=(xd - 0.5 * w, xd + 0.5 * w), suction_x=(xs - 0.5 * w, xs + 0.5 * w),
        outer=float(outer), root_radius=rr, outer_radius=ra, overlap=overlap)


def _checked_ratios(pair, eta, eta2, overlap, align):
    """``(eta1, eta2, overlap)`` as floats, refused outside their ranges (Section 4.4)."""
    eta1 = float(eta)
    eta2 = eta1 if eta2 is None else float(eta2)
    for v in (eta1, eta2):
        if not 0.0 <= v <= 1.0:
            raise ValueError(f"delivery-reduction ratio {v} outside [0, 1] (Section 4.4)")
    overlap = float(overlap)
    if not 0.0 <= overlap < 2.0 * math.pi / float(pair.teeth):
        raise ValueError(f"overlap = {math.degrees(overlap):g} deg: allowed 0 <= overlap < one "
                         f"angular pitch ({360.0 / float(pair.teeth):g} deg)")
    if align not in ("contacts", "pitch"):
        raise ValueError(f"align = {align!r}: allowed 'contacts' or 'pitch'")
    return eta1, eta2, overlap


def _pair_radii(pair, z):
    """Outer, root and base radii (drive, coast) and the working-involute starts ``r_uc``
    (drive, coast) of the pair's gears [module units]."""
    ev = evaluate(z, np.asarray([pair.variables()]))
    ra = float(addendum_radius(z, pair.profile_shift, pair.addendum))
    rr = float(root_radius(z, pair.profile_shift, pair.dedendum))
    rbd, rbc = float(base_radius(z, pair.alpha_d)), float(base_radius(z, pair.alpha_c))
    ruc_d, ruc_c = float(ev.r_uc_drive[0]), float(ev.r_uc_coast[0])
    return ra, rr, rbd, rbc, ruc_d, ruc_c


def _single_flank_contact(pair, a, contact, eps):
    """Whether the grooves serve single-flank contact at the centre distance ``a``: forced by
    ``contact``, or (``"auto"``) the backlash (ERRATA E8) above ``eps`` (Eq 90)."""
    j = float(backlash(a, int(pair.teeth), pair.profile_shift, pair.alpha_d, pair.alpha_c))
    if contact not in ("auto", "dual", "single"):
        raise ValueError(f"contact = {contact!r}: allowed 'auto', 'dual' or 'single'")
    return contact == "single" or (contact == "auto" and bool(single_flank(j, pair.module, eps)))


def _single_flank_edges(pair, eta1, cr_p, overlap, rbd, awd, h):
    """Single flank: the Eq 148 parameter ``C1 = 1 + (CR_p - 1) eta`` and the inner edges and
    switching contacts of the combined space on the drive line of action.

    Returns
    -------
    cr_s, c1, c2, e_d, e_s, dcon, scon
        ``cr_s`` and ``c2`` NaN; edges ``(delivery, suction)`` pairs of the two gear sides;
        contacts as :class:`GroovePlacement`.
    """
    cr_s = c2 = float("nan")
    c1 = 1.0 + (cr_p - 1.0) * eta1
    shift = 0.5 * overlap * rbd                                    # contact travel
    ud = 0.5 * float(base_pitch(pair.alpha_d)) * c1 - shift      # |u| of the upper contact
    us = 0.5 * float(base_pitch(pair.alpha_d)) * (2.0 - c1) - shift  # u of the lower one
    e_d = (ud * math.cos(awd),) * 2
    e_s = (us * math.cos(awd),) * 2
    dcon = ((h - ud * math.sin(awd), ud * math.cos(awd)),)
    scon = ((h + us * math.sin(awd), -us * math.cos(awd)),)
    return cr_s, c1, c2, e_d, e_s, dcon, scon


def _dual_flank_edges(pair, eta1, eta2, cr_p, overlap, rw, rbd, rbc, ruc_c, ra, awd, awc, h):
    """Dual flank: the secondary contact ratio, the switch parameters ``C1``, ``C2`` of
    Eqs 147-148 and the inner edges and switching contacts of DC1 and DC2.

    Refuses a pair without coast sealing (Eq 142) or with ``|C1 - C2| >= 1``.

    Returns
    -------
    cr_s, c1, c2, e_d, e_s, dcon, scon
        As :func:`_single_flank_edges`, per DC (DC1, DC2).
    """
    cd, cc = math.cos(pair.alpha_d), math.cos(pair.alpha_c)
    cr_s = float(secondary_contact_ratio(rw, rbc, ruc_c, ra, pair.alpha_c))
    if not cr_s > cd / (cd + cc):
        raise ValueError(f"dual flank without coast sealing: CR_s = {cr_s:.4f} <= "
                         f"{cd / (cd + cc):.4f} (Eq 142); use contact='single'")
    c1, c2 = (float(v) for v in dual_flank_switch_parameters(
        pair.alpha_d, pair.alpha_c, cr_p, cr_s, eta1, eta2))
    if not abs(c1 - c2) < 1.0:
        raise ValueError(f"|C1 - C2| = {abs(c1 - c2):.3f} >= 1: Eq 147 does not apply")
    ed = (0.5 * np.pi * cd * c1, 0.5 * np.pi * cc * c2)             # DC1 drive, DC2 coast
    es = (0.5 * np.pi * cc * (1.0 - c1), 0.5 * np.pi * cd * (1.0 - c2))
    if overlap:                        # contact travel along each line of action
        ed = (ed[0] - 0.5 * overlap * rbd, ed[1] - 0.5 * overlap * rbc)
        es = (es[0] - 0.5 * overlap * rbc, es[1] - 0.5 * overlap * rbd)
    e_d = (ed[0] * math.cos(awd), ed[1] * math.cos(awc))
    e_s = (es[0] * math.cos(awc), es[1] * math.cos(awd))
    dcon = ((h - ed[0] * math.sin(awd), e_d[0]), (h + ed[1] * math.sin(awc), e_d[1]))
    scon = ((h - es[0] * math.sin(awc), -e_s[0]), (h + es[1] * math.sin(awd), -e_s[1]))
    return cr_s, c1, c2, e_d, e_s, dcon, scon


def _groove_centres(align, dcon, scon, h):
    """``x`` centres of the delivery and suction grooves: the mean ``x`` of their switching
    contacts (``align="contacts"``) or the pitch point ``h = a/2``."""
    if align == "contacts":
        xd = float(np.mean([p[0] for p in dcon]))
        xs = float(np.mean([p[0] for p in scon]))
    else:
        xd = xs = h
    return xd, xs


def section44_layout(pair, eta=0.0, eta2=None, name="", source="Section 4.4 (Eqs 137, 147-148)",
                     **kwargs):
    """Spur :class:`GrooveLayout` with the rectangular grooves of :func:`section44_placement`.

    Parameters
    ----------
    pair : GearPair
    eta, eta2 : float
        Delivery-reduction ratios (see :func:`section44_placement`).
    name, source : str
    **kwargs
        ``center_distance``, ``contact``, ``eps``, ``align``, ``width``, ``outer`` of
        :func:`section44_placement`.

    Returns
    -------
    GrooveLayout
        Same grooves on both plates; ``parameters`` holds :meth:`GroovePlacement.record` and
        the placement itself under ``"placement"``.
    """
    pl = section44_placement(pair, eta, eta2, **kwargs)
    dg, sg = pl.grooves()
    params = {"kind": "section4.4", **pl.record(), "align": kwargs.get("align", "contacts"),
              "placement": pl}
    return GrooveLayout.spur(dg, sg, name=name, source=source, parameters=params)


def helical_section44_layout(pair, rotation, eta=0.0, eta2=None, name="",
                             source="Section 4.4 placement for helical faces (Figure 102)",
                             **kwargs):
    """Top and bottom plate grooves of a helical pump that never join a space to both ports.

    A helical tooth space spans the rotations ``psi -/+ Theta/2`` from its top (``z = H``) to
    its bottom face (Eq 73), so with the spur grooves of :func:`section44_layout` on both
    plates the space would reach the suction groove at the bottom while its top still sees the
    delivery groove (an axial short circuit through the space, Figure 102: the two plates
    need different patterns). Here the space keeps its delivery connection through the top
    plate until its mid section reaches the Section 4.4 switching phase (for ``eta = 0`` the
    minimum of the helical volume, Eq 74) and gets its suction connection through the bottom
    plate from then on: the top delivery edge is advanced and the bottom suction edge delayed
    by ``Theta/2``, i.e. moved away from the line of centres by the travel of the delimiting
    contact along the line of action, ``r_b (Theta/2) cos(alpha')``. The bottom delivery and
    top suction grooves stay those of the spur layout (they close earlier / open later).

    Parameters
    ----------
    pair : GearPair
    rotation : float
        Helix rotation ``Theta`` [rad] (Eq 60); 0 gives :func:`section44_layout`.
    eta, eta2, name, source, **kwargs
        As :func:`section44_layout`.
    """
    import dataclasses

    pl = section44_placement(pair, eta, eta2, **kwargs)
    dg, sg = pl.grooves()
    th = 0.5 * float(rotation)               # the mid section switches: half the helix rotation
    z = int(pair.teeth)
    rbd, rbc = float(base_radius(z, pair.alpha_d)), float(base_radius(z, pair.alpha_c))
    cd, cc = math.cos(pl.alpha_w_d), math.cos(pl.alpha_w_c)
    if pl.contact == "single":
        adv_d = adv_s = (rbd * th * cd,) * 2
    else:
        adv_d = (rbd * th * cd, rbc * th * cc)          # DC1 drive, DC2 coast (delivery edges)
        adv_s = (rbc * th * cc, rbd * th * cd)          # DC1 coast, DC2 drive (suction edges)
    e_d = tuple(e + d for e, d in zip(pl.delivery_edge, adv_d, strict=True))
    e_s = tuple(e + d for e, d in zip(pl.suction_edge, adv_s, strict=True))
    half = 0.5 * (pl.delivery_x[1] - pl.delivery_x[0])
    outer = max(pl.outer, max(*e_d, *e_s) + half)
    dg_top, _ = dataclasses.replace(pl, delivery_edge=e_d, outer=outer).grooves()
    _, sg_bot = dataclasses.replace(pl, suction_edge=e_s, outer=outer).grooves()
    params = {"kind": "section4.4-helical", **pl.record(), "rotation_rad": 2.0 * th,
              "delivery_edge_top": e_d, "suction_edge_bottom": e_s, "placement": pl}
    return GrooveLayout(delivery_top=dg_top, delivery_bottom=dg, suction_top=sg,
                        suction_bottom=sg_bot, name=name, source=source, parameters=params)
