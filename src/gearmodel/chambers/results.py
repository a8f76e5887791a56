"""Results of the chamber model over one revolution (Chapter 3): areas, variable areas, openings."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import shapely

from gearmodel.chambers.openings import phase_index
from gearmodel.chambers.placement import ChamberGeometry
from gearmodel.numerics import wrap_angle

__all__ = ["ChamberResult"]


@dataclass
class ChamberResult:
    """Areas over one revolution (module units squared, radians).

    Attributes
    ----------
    phi : ndarray (n,)
        Gear-1 rotation.
    area1, area2 : ndarray (n, N)
        DC area of every space of gear 1 (space ``k``) and gear 2 (the space paired with
        space ``k``).
    deformed1, deformed2 : ndarray (n, N) of bool
    var_in, var_out : ndarray (n,)
        Inlet/outlet variable areas (Section 3.2.3).
    top, mid, bot : ndarray (n, N)
        Segment lengths of pair ``k`` (NaN outside the mesh window).
    fixed_in, fixed_out : float
        Constant port areas inside the casing circles (annulus and cusps, split at ``y = 0``).
    total : ndarray (n,)
        Fluid area: casing discs minus the gears (Rule 5 reference).
    cv_sum : ndarray (n,)
        Sum of all control-volume areas.
    undeformed1, undeformed2 : float
        Undeformed DC areas.
    port1, port2 : ndarray (n, N) of int
        +1 space centre in the outlet opening, -1 inlet opening, 0 sealed by the casing.
    hv1, lv1 : ndarray (n, N)
        Segment lengths ``hvd``, ``lvd`` of Figure 57: the part of the boundary of the gear-1
        DC of pair ``k`` open to the delivery (outlet) and suction (inlet) volumes.
    hv2, lv2 : ndarray (n, N)
        ``hvs``, ``lvs``: the same for the gear-2 DC of pair ``k``.
    fg : ndarray (n, N)
        ``fg``: boundary shared by DC1 and DC2 of pair ``k`` (the backlash segment, FG_k
        between V1_k and V2_k).
    cl : ndarray (n, N)
        ``cl``: boundary shared by DC1 of pair ``k`` and DC2 of pair ``k - 1`` (the segment
        between the meshing drive flanks, CL_k between V1_k and V2_(k-1)).

    Notes
    -----
    The opening lengths (module units) come from the control-volume partition itself: every
    DC boundary edge is assigned to the control volume on its outer side (a gear: wall; a DC;
    a variable area: its port; the annulus outside the addendum discs: the port whose opening
    sector (``opening_angle`` from the line of centres, at either gear centre) contains it,
    casing-sealed otherwise). Multiply by ``m`` and the face width for the spur opening areas
    of Table 5; :func:`gearmodel.chambers.helical.helical_result` and :func:`gearmodel.chambers.cchgp.opening_lengths`
    integrate them over helical faces (Tables 5, 7).
    """

    geometry: ChamberGeometry
    phi: np.ndarray
    area1: np.ndarray
    area2: np.ndarray
    deformed1: np.ndarray
    deformed2: np.ndarray
    var_in: np.ndarray
    var_out: np.ndarray
    top: np.ndarray
    mid: np.ndarray
    bot: np.ndarray
    fixed_in: float
    fixed_out: float
    total: np.ndarray
    cv_sum: np.ndarray
    undeformed1: float
    undeformed2: float
    port1: np.ndarray
    port2: np.ndarray
    transitions: dict
    needs_shift: bool
    hv1: np.ndarray = None
    lv1: np.ndarray = None
    hv2: np.ndarray = None
    lv2: np.ndarray = None
    fg: np.ndarray = None
    cl: np.ndarray = None
    #: deformed pair-0 chambers at the window phases of the run (reused by :meth:`dc_polygons`)
    cache: dict = field(default=None, repr=False, compare=False)

    @property
    def conservation_error(self):
        """Max relative difference ``|sum CV - total| / total`` over the steps (Rule 5)."""
        return float(np.max(np.abs(self.cv_sum - self.total) / self.total))

    def deformed_at(self, which, psi):
        """Whether the pair-0 DC ``which`` (1: gear-1 space, 2: gear-2 space) is deformed at the
        pair phases ``psi`` [rad] (strictly between its two Rule 2 transitions)."""
        lo, hi = self.transitions["dc1" if int(which) == 1 else "dc2"]
        p = wrap_angle(np.asarray(psi, dtype=float))
        return (p > lo) & (p < hi)

    def dc_polygons(self, which, psi):
        """Pair-0 DC outlines at pair phases ``psi`` (module units, pump frame).

        Pair ``k`` at gear rotation ``phi`` is pair 0 at ``psi = phi + 2 pi k / N`` in the same
        coordinates, so these are the chamber outlines of every space at every step. The DC is
        the deformed one between the Rule 2 transitions and the undeformed (rotated) space
        otherwise, as in :attr:`area1` / :attr:`area2`.

        Parameters
        ----------
        which : {1, 2}
            1: the gear-1 space (DC1), 2: the gear-2 space paired with it (DC2).
        psi : array_like
            Pair phases [rad].

        Returns
        -------
        ndarray of shapely.Polygon, shape of ``psi``
        """
        g = self.geometry
        p = np.atleast_1d(np.asarray(psi, dtype=float))
        flat = p.ravel()
        out = np.empty(flat.size, dtype=object)
        deformed = self.deformed_at(which, flat)
        place = g.gear1 if int(which) == 1 else g.gear2
        und = ~deformed
        if und.any():
            out[und] = shapely.polygons(place(flat[und], g.undeformed_coords()))
        if deformed.any():
            key = "dc1" if int(which) == 1 else "dc2"
            ids = np.nonzero(deformed)[0]
            todo = ids
            if self.cache is not None:
                j, hit = phase_index(self.cache["psi"], flat[ids])
                out[ids[hit]] = self.cache[key][j[hit]]
                todo = ids[~hit]
            if todo.size:
                out[todo] = g.evaluate_pair(flat[todo], which=(int(which),))[key]
        return out.reshape(p.shape)
