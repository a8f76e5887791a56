"""Half-turn symmetry of a pump of two identical gears (module units, radians).

Gear 2 is gear 1 turned by a half turn about the pitch point and then by its phase about its
own centre (:func:`gearmodel.profiles.outline.mesh_phase`): the placements of
:meth:`ChamberGeometry.gear1 <gearmodel.chambers.placement.ChamberGeometry.gear1>` and
``gear2`` satisfy, point by point of any gear-frame ring,
``(a, 0) - gear1(psi) = gear2(psi*)`` and ``(a, 0) - gear2(psi) = gear1(psi*)`` with
``psi* = -psi - phase``. The half turn ``H(x, y) = (a - x, -y)`` about ``(a/2, 0)`` therefore
maps the whole pump at the pair phase ``psi`` onto the pump at ``psi*`` with the two gears
exchanged and the outlet side (``y > 0``) exchanged with the inlet side:

- DC1 of pair 0 at ``psi`` is DC2 of pair 0 at ``psi*``, vertex by vertex as
  :meth:`~gearmodel.chambers.placement.ChamberGeometry.pair_chambers` builds the rings (the
  top segment becomes the bot segment, the mid segment stays the mid one), and the
  undeformed DCs likewise;
- pair ``k`` at the gear-1 rotation ``phi`` is pair ``-k`` at ``phi* = -phi - phase``: the
  variable inlet area at ``phi`` is the outlet one at ``phi*``, DC1's outlet opening is DC2's
  inlet opening, and gear 1's outline at ``phi`` is gear 2's at ``phi*``.

Where the phase is a whole number ``M`` of grid steps ``h = 2 pi / n`` (the dual-flank phase
``pi / N`` of a symmetric tooth on a grid of a multiple of ``2N`` steps: Ref 2), ``psi*`` and
``phi*`` are grid phases. The chamber model then takes through ``H`` DC2's Rule 2 flags and
switch phases (DC1's), the variable parts and fixed port areas of half the steps of a pitch,
the openings of the DCs kept as built and the force groups of the outlines; those numbers are
the ones computed directly to rounding (``H`` is exact in the coordinates up to one rounding
of ``a - x``). The deformed DC polygons themselves are built and overlaid as before: GEOS's
overlays leave hairline parts (area 1e-17, perimeter up to 0.1 module units) that differ
between a chamber and the image of its partner, and the openings count their perimeter; the
sectors' leftover pieces are overlaid too (an image runs within rounding of the other DC's
edges, which GEOS cannot always node).
"""

from __future__ import annotations

import numpy as np
import shapely

from gearmodel.chambers.openings import phase_index

__all__ = ["half_turn", "half_turn_partners", "half_turn_shift", "half_turn_steps"]

#: largest distance [grid steps] of the phase from a whole number of steps for the symmetry
_ON_GRID = 1e-9


def half_turn_shift(geometry, n_steps):
    """``M`` with ``phase = M h`` (``h = 2 pi / n_steps``) when the gear-2 phase lies on the
    step grid (within ``1e-9`` of a step), else None: the pump at grid step ``i`` is then the
    half-turn image of the pump at step ``-(i + M) mod n``."""
    m = float(geometry.phase) * n_steps / (2.0 * np.pi)
    k = int(np.rint(m))
    return k if abs(m - k) <= _ON_GRID else None


def half_turn(geoms, center_distance):
    """The half-turn images ``(a - x, -y)`` of shapely geometries (object array, None kept),
    vertex order and ring orientation unchanged."""
    shift = np.array([float(center_distance), 0.0])
    return shapely.transform(geoms, lambda xy: shift - xy)


def half_turn_partners(psi, geometry):
    """Index into the sorted phase list ``psi`` of the half-turn partner ``-psi - phase`` of
    every entry, or None when some partner is not in the list (within 1e-9 rad)."""
    j, hit = phase_index(psi, -np.asarray(psi, dtype=float) - geometry.phase)
    return j if hit.all() else None


def half_turn_steps(n_var, n_steps, shift):
    """Partner of each of the first ``n_var`` steps (one pitch, or the whole revolution) under
    the half turn: step ``i`` is the image of step ``-(i + shift) mod n_steps``, which is step
    ``r`` with its pairs moved on by ``q`` (pair ``k`` at step ``q n_var + r`` is pair ``k + q``
    at step ``r``).

    Returns
    -------
    partner, pairs : ndarray (n_var,) of int
        ``r`` and ``q`` of each step (``q = 0`` when ``n_var == n_steps``).
    canonical : ndarray (n_var,) of bool
        The steps computed directly: one of each pair ``{i, r(i)}`` (``i <= r(i)``).
    """
    i = np.arange(n_var)
    s = (-(i + int(shift))) % int(n_steps)
    pairs, partner = np.divmod(s, n_var)
    return partner, pairs, i <= partner
