"""The groove design space of Section 8.3 (Figure 212): a handful of continuous variables per
bushing, their bounds from the pump geometry, the layout they build, and the measures a
groove optimisation reports (short circuit through a tooth space, symmetry indices).

Variables (module units; the campaign file gives them in millimetres)
-------------------------------------------------------------------
Every groove is the rectangle of :func:`gearmodel.grooves.shapes.figure212_groove` without
tilt: its inner edge parallel to the line of centres, closed by the Section 4.4 outer edge at
the height ``h`` where the two addendum (casing) circles meet.

``<groove>_distance``
    Distance ``e`` of the inner edge from the line of centres (towards the groove's own port).
``<groove>_offset``
    Offset ``c`` of the groove's centre from the pitch point along the line of centres,
    positive towards gear 2.
``<groove>_width``
    Extent ``w`` along the line of centres.

``<groove>`` is ``delivery`` and ``suction``. ``symmetry: mirror`` keeps only the delivery
variables and mirrors the groove about the line of centres (the Section 8.3 dual-flank
layout); ``point`` keeps them and takes the point image about the pitch point (offset
``-c``, the single-flank layout); ``free`` (default) has both. ``faces: separate`` (helical
pumps, Figure 102) doubles the set with ``top_`` / ``bottom_`` prefixes. ``backflow: true``
adds ``backflow_lead`` [rad], the reach of a backflow groove (Figure 183, Table 6 HS) from the
casing edge onto the sealed arc, and ``backflow_depth``, its radial extent down from the
addendum radius, the same on both gears and plates. ``notch: true`` adds a pre-compression
notch to the delivery groove of each gear (:func:`delivery_notch`): ``notch_length`` [rad],
its reach from the delivery-side casing edge back onto the sealed arc, and ``notch_width``,
its radial width at the edge, tapering to a point; it joins a sealed space to the delivery
through an opening that grows as the space approaches the edge, so the space is pressurized
gradually instead of in the step of its radial opening.

Bounds from the geometry
------------------------
* ``e`` in ``[land, h / 2]``: ``land`` = 0.02 keeps the delivery and suction grooves apart
  (they never touch, so no groove connects delivery and suction directly); beyond ``h/2`` a
  groove no longer reaches a space before its radial passage does.
* ``c`` in ``[-(x_hi - x_lo)/2, (x_hi - x_lo)/2]`` and ``w`` in ``[0.1 W, x_hi - x_lo]``
  with ``W = a - r_f1 - r_f2`` (the root-circle window of the Section 4.4 rectangles) and the
  bushing window ``x_lo = r_s1 + 1``, ``x_hi = a - r_s2 - 1``: the groove keeps one module of
  land to each shaft bore (radius ``r_s``, the leakage model's journal radius, default
  ``0.6 r_f``). A groove outside the window is refused by :meth:`GrooveSpace.margins`
  before any simulation (the box allows it, the window does not).
* ``backflow_lead`` in ``[0.1, 1] 2 pi / z`` (up to one pitch: longer would join three
  spaces)
* ``notch_length`` in ``[0.05, 1.5] 2 pi / z`` and ``notch_width`` in ``[0.05, h_t]``: the
  notch stays on the delivery half of the sealed arc, between the root and addendum radii and ``backflow_depth`` in ``[0.1, h_t]`` with ``h_t = r_a - r_f``.

A tooth space that overlaps both grooves at once connects delivery and suction through the
space: :func:`short_circuit_area` measures it from the openings (Eq 191) so a campaign can
constrain it without a simulation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely import affinity

from gearmodel.grooves.shapes import GrooveLayout, backflow_sectors, figure212_groove
from gearmodel.profiles.involute import addendum_radius, root_radius

__all__ = ["GrooveSpace", "delivery_notch", "short_circuit_area", "symmetry_indices"]

GROOVES = ("delivery", "suction")
PARAMETERS = ("distance", "offset", "width")
#: smallest distance of an inner edge from the line of centres [module units]
LAND = 0.02
#: land between a groove and a shaft bore [module units]
SHAFT_LAND = 1.0


@dataclass(frozen=True)
class GrooveSpace:
    """Design space of the relief grooves of one pump (module units, radians).

    Build it with :meth:`create`; ``names``, ``lower`` and ``upper`` are the decision vector.

    Attributes
    ----------
    center_distance, outer : float
        ``a`` and the outer edge height ``h`` of every groove.
    window : (float, float)
        ``(x_lo, x_hi)``: the bushing's allowed ``x`` extent of a groove.
    symmetry : {"free", "mirror", "point"}
    faces : {"same", "separate"}
    backflow : bool
    root_radius, addendum_radius, tooth_pitch_angle, opening_angle : float
        What the backflow groove needs (``opening_angle``: the casing edge from the line of
        centres).
    names : tuple of str
    lower, upper : ndarray
    """

    center_distance: float
    outer: float
    window: tuple
    symmetry: str
    faces: str
    backflow: bool
    root_radius: float
    addendum_radius: float
    tooth_pitch_angle: float
    opening_angle: float
    notch: bool = False
    names: tuple = ()
    lower: np.ndarray = field(default=None, repr=False)
    upper: np.ndarray = field(default=None, repr=False)

    # ------------------------------------------------------------------------------------
    @classmethod
    def create(cls, center_distance, root_radius, addendum_radius, teeth, opening_angle,
               shaft_radius=None, symmetry="free", faces="same", backflow=False, notch=False):
        """The space of a pump with equal gears (all lengths in module units).

        Parameters
        ----------
        center_distance : float
            ``a``.
        root_radius, addendum_radius : float
            ``r_f`` and ``r_a`` (the casing bore) of either gear.
        teeth : int
        opening_angle : float
            Casing edge angle from the line of centres [rad] (where the radial passages open).
        shaft_radius : float, optional
            Journal radius ``r_s``; default ``0.6 r_f`` (the leakage model's default).
        symmetry, faces, backflow, notch
            See the module docstring.
        """
        if symmetry not in ("free", "mirror", "point"):
            raise ValueError(f"symmetry = {symmetry!r}: allowed 'free', 'mirror', 'point'")
        if faces not in ("same", "separate"):
            raise ValueError(f"faces = {faces!r}: allowed 'same' or 'separate'")
        a, rf, ra = float(center_distance), float(root_radius), float(addendum_radius)
        if not (0.0 < rf < ra and a < 2.0 * ra):
            raise ValueError(f"groove space: needs 0 < r_f < r_a and a < 2 r_a, got r_f={rf}, "
                             f"r_a={ra}, a={a}")
        rs = 0.6 * rf if shaft_radius is None else float(shaft_radius)
        h = math.sqrt(ra * ra - 0.25 * a * a)
        lo_x, hi_x = rs + SHAFT_LAND, a - rs - SHAFT_LAND
        span = hi_x - lo_x
        root_window = a - 2.0 * rf
        if not (span > 0.0 and root_window > 0.0):
            raise ValueError("groove space: no room for a groove between the shaft bores")
        one = {"distance": (LAND, 0.5 * h), "offset": (-0.5 * span, 0.5 * span),
               "width": (0.1 * root_window, span)}
        groove_names = GROOVES if symmetry == "free" else ("delivery",)
        names, lo, hi = [], [], []
        for face in (("",) if faces == "same" else ("top_", "bottom_")):
            for g in groove_names:
                for p in PARAMETERS:
                    names.append(f"{face}{g}_{p}")
                    lo.append(one[p][0])
                    hi.append(one[p][1])
        pitch = 2.0 * math.pi / int(teeth)
        if backflow:
            names += ["backflow_lead", "backflow_depth"]
            lo += [0.1 * pitch, 0.1]
            hi += [pitch, ra - rf]
        if notch:
            names += ["notch_length", "notch_width"]
            lo += [0.05 * pitch, 0.05]
            hi += [1.5 * pitch, ra - rf]
        return cls(a, h, (lo_x, hi_x), symmetry, faces, bool(backflow), rf, ra, pitch,
                   float(opening_angle), bool(notch), tuple(names), np.array(lo),
                   np.array(hi))

    @classmethod
    def for_pair(cls, pair, opening_angle, center_distance=None, shaft_radius=None, **kwargs):
        """The space of an involute :class:`gearmodel.GearPair` (module units): its root and
        addendum radii, tooth count, the casing edge ``opening_angle`` [rad] and the centre
        distance (default the pair's); ``shaft_radius`` in metres."""
        z = int(pair.teeth)
        rf = float(root_radius(z, pair.profile_shift, pair.dedendum))
        ra = float(addendum_radius(z, pair.profile_shift, pair.addendum))
        a = pair.center_distance_module_units() if center_distance is None else center_distance
        rs = None if shaft_radius is None else float(shaft_radius) / pair.module
        return cls.create(a, rf, ra, z, opening_angle, rs, **kwargs)

    # ------------------------------------------------------------------------------------
    def as_dict(self, x):
        x = np.asarray(x, dtype=float).ravel()
        if x.size != len(self.names):
            raise ValueError(f"groove space: {x.size} values for {len(self.names)} variables "
                             f"({', '.join(self.names)})")
        return dict(zip(self.names, x.tolist()))

    def _grooves(self, v, face):
        d = {p: v[f"{face}delivery_{p}"] for p in PARAMETERS}
        if self.symmetry == "free":
            s = {p: v[f"{face}suction_{p}"] for p in PARAMETERS}
        elif self.symmetry == "mirror":
            s = dict(d)
        else:
            s = {**d, "offset": -d["offset"]}
        return d, s

    def extents(self, x):
        """``{groove label: (x0, x1)}`` of every groove of the decision vector ``x``."""
        v = self.as_dict(x)
        out = {}
        for face in self._faces():
            for g, p in zip(GROOVES, self._grooves(v, face)):
                c = 0.5 * self.center_distance + p["offset"]
                out[f"{face}{g}"] = (c - 0.5 * p["width"], c + 0.5 * p["width"])
        return out

    def margins(self, x):
        """Geometric constraint margins (module units, <= 0 allowed): ``bushing_<groove>``,
        how far a groove reaches beyond the bushing window."""
        lo, hi = self.window
        return {f"bushing_{k}": max(lo - x0, x1 - hi) for k, (x0, x1) in self.extents(x).items()}

    def _faces(self):
        return ("",) if self.faces == "same" else ("top_", "bottom_")

    def layout(self, x, name="candidate", notches=True):
        """The :class:`GrooveLayout` of the decision vector ``x`` (``notches=False``: the mesh
        grooves alone, e.g. for :func:`symmetry_indices`)."""
        v = self.as_dict(x)
        built = {}
        for face in self._faces():
            d, s = self._grooves(v, face)
            built[face] = tuple(
                figure212_groove(self.center_distance, side, p["distance"], p["offset"],
                                 p["width"], 0.0, self.outer)
                for side, p in ((+1, d), (-1, s)))
        if self.notch and notches:
            cut = delivery_notch(self.center_distance, self.opening_angle, v["notch_length"],
                                 v["notch_width"], self.addendum_radius)
            built = {f: (shapely.union(d, cut), s) for f, (d, s) in built.items()}
        top = built["" if self.faces == "same" else "top_"]
        bottom = built["" if self.faces == "same" else "bottom_"]
        layout = GrooveLayout(top[0], bottom[0], top[1], bottom[1], name=name,
                              source="groove design space (Figure 212)",
                              parameters={"kind": "space", "variables": v})
        if self.backflow:
            geom = backflow_sectors(self.center_distance, self.opening_angle,
                                    v["backflow_lead"], 0.0,
                                    self.addendum_radius - v["backflow_depth"],
                                    self.addendum_radius)
            layout = layout.with_backflow(geom)
        return layout

    def point_of(self, layout):
        """The decision vector of a Section 4.4 layout (``parameters`` of
        :func:`gearmodel.grooves.section44_layout`: ``delivery_edge``, ``delivery_x``, ...).

        A stepped edge (an asymmetric dual-flank pair) becomes its mean distance; a ``mirror``
        or ``point`` space takes the delivery groove. Values are clipped to the bounds.

        Returns
        -------
        x : ndarray
        exact : bool
            Whether the layout is a point of the space (no step, no clipping, the symmetry
            holds).
        """
        p = layout.parameters
        if "delivery_edge" not in p:
            raise ValueError("groove space: point_of needs a Section 4.4 layout")
        a = self.center_distance
        groove = {}
        exact = True
        for g in GROOVES:
            e0, e1 = p[f"{g}_edge"]
            x0, x1 = p[f"{g}_x"]
            exact &= math.isclose(e0, e1, rel_tol=1e-12)
            groove[g] = {"distance": 0.5 * (e0 + e1), "offset": 0.5 * (x0 + x1) - 0.5 * a,
                         "width": x1 - x0}
        d, s = groove["delivery"], groove["suction"]
        if self.symmetry == "mirror":
            exact &= all(math.isclose(d[k], s[k], abs_tol=1e-9) for k in PARAMETERS)
        elif self.symmetry == "point":
            exact &= math.isclose(d["offset"], -s["offset"], abs_tol=1e-9)
        v = {}
        for face in self._faces():
            for g in (GROOVES if self.symmetry == "free" else ("delivery",)):
                for k in PARAMETERS:
                    v[f"{face}{g}_{k}"] = groove[g][k]
        for key in (("backflow_lead", "backflow_depth") if self.backflow else ()) + (
                ("notch_length", "notch_width") if self.notch else ()):
            v[key] = self.lower[self.names.index(key)]
            exact = False
        x = np.array([v[n] for n in self.names])
        clipped = np.clip(x, self.lower, self.upper)
        exact &= bool(np.allclose(clipped, x, rtol=0, atol=1e-12))
        return clipped, bool(exact)


def delivery_notch(center_distance, edge, length, width, outer, n_arc=24):
    """Pre-compression notches of both gears at the delivery-side casing edge (module units).

    Parameters
    ----------
    center_distance : float
        ``a``; gear 2 is centred at ``(a, 0)`` and gets the mirror image about ``x = a/2``.
    edge : float
        Casing edge angle [rad] from the line of centres, at each gear's centre (the delivery
        opening sector of gear 1 spans polar angles ``[0, edge]``).
    length : float
        Angular reach [rad] back from the edge onto the sealed arc.
    width : float
        Radial width at the edge, down from ``outer``; the notch tapers linearly to a point
        at ``edge + length``.
    outer : float
        Outer radius of the notch (the addendum radius: the notch lies over the tooth spaces).

    Returns
    -------
    shapely geometry
        Both notches (outlet side, ``y > 0``); each is a curved triangle whose opening to a
        tooth space grows roughly quadratically as the space's leading tooth nears the edge.
    """
    if not (length > 0.0 and 0.0 < width < outer):
        raise ValueError(f"delivery notch needs length > 0 and 0 < width < outer, got "
                         f"length={length}, width={width}, outer={outer}")
    t = np.linspace(0.0, 1.0, int(n_arc))
    ang = edge + length * t
    r_in = outer - width * (1.0 - t)
    arc = np.column_stack([outer * np.cos(ang), outer * np.sin(ang)])
    inner = np.column_stack([r_in * np.cos(ang), r_in * np.sin(ang)])[::-1]
    g1 = shapely.Polygon(np.vstack([arc, inner]))
    g2 = affinity.scale(g1, xfact=-1.0, yfact=1.0, origin=(0.5 * float(center_distance), 0.0))
    return shapely.union(shapely.make_valid(g1), shapely.make_valid(g2))


# ----------------------------------------------------------------------------------------
# measures
# ----------------------------------------------------------------------------------------
def short_circuit_area(hg, lg):
    """Largest opening through which one tooth space joins both grooves at once.

    Parameters
    ----------
    hg, lg : array_like, shape (n, N)
        Openings of the spaces of one gear to the delivery and the suction groove (Eq 191,
        ``HG`` and ``LG``) at ``n`` phases [any area unit].

    Returns
    -------
    float
        ``max over phases and spaces of min(HG, LG)``: zero when no space ever overlaps both
        grooves; otherwise the delivery leaks to the suction through the space (the flow
        through two orifices in series is limited by the smaller).
    """
    hg, lg = np.asarray(hg, dtype=float), np.asarray(lg, dtype=float)
    if hg.shape != lg.shape:
        raise ValueError(f"short_circuit_area: HG {hg.shape} and LG {lg.shape} differ")
    return float(np.max(np.minimum(hg, lg))) if hg.size else 0.0


def _jaccard_distance(a, b):
    union = shapely.area(shapely.union(a, b))
    if union <= 0.0:
        return 0.0
    return float(1.0 - shapely.area(shapely.intersection(a, b)) / union)


def symmetry_indices(layout, center_distance, face="top"):
    """Mirror and point symmetry of a layout's delivery and suction grooves (Section 8.3).

    Parameters
    ----------
    layout : GrooveLayout
    center_distance : float
        ``a`` [module units]; the pitch point is ``(a/2, 0)``.
    face : {"top", "bottom"}

    Returns
    -------
    dict
        ``mirror``: the Jaccard distance ``1 - |S & M(D)| / |S | M(D)|`` between the suction
        groove ``S`` and the mirror image ``M(D)`` of the delivery groove about the line of
        centres (``y -> -y``); ``point``: the same with ``D`` turned by 180 deg about the pitch
        point. 0 is an exact symmetry, 1 disjoint grooves. A rectangle centred on the pitch
        point is both.
    """
    d, s = layout.groove("delivery", face), layout.groove("suction", face)
    mirror = affinity.scale(d, xfact=1.0, yfact=-1.0, origin=(0.0, 0.0))
    point = affinity.rotate(d, 180.0, origin=(0.5 * float(center_distance), 0.0))
    return {"mirror": _jaccard_distance(s, mirror), "point": _jaccard_distance(s, point)}
