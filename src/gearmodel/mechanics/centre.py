"""Chamber geometry at the instantaneous centre distance of moving gears (Sections 5.8, 5.10):
geometry tables built at a few centre distances, blended linearly in the centre distance that
the journals give at every right-hand-side call.

The networks of the tables (same design, grid, grooves and port settings) have the same nodes
and connections; only their angle tables differ. They are stacked side by side into one
:class:`gearmodel.network.network.Network` so that a single interpolation in the shaft angle
serves all of them (:func:`stack_networks`), and :class:`CentreBlend` takes the columns of the
two tables around the current centre distance. A chamber whose volume depends on the centre
distance changes it also by ``dV/da da/dt``, added to its rate, so that the pressure equation
keeps the mass balance while the gears move.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from gearmodel.errors import InputError

__all__ = ["CentreBlend", "stack_networks", "centre_distances"]


def centre_distances(nominal, dual_flank, clearance, count):
    """The centre distances [m] of the blended tables: ``count`` values from the smaller of
    ``nominal`` and the closest the journals allow (``nominal - 2 C``, not below the
    dual-flank distance) to ``nominal + 2 C`` (both journals at the far ends of their
    clearance)."""
    lo = max(dual_flank, nominal - 2.0 * clearance)
    return np.linspace(min(lo, nominal), nominal + 2.0 * clearance, int(count))


def stack_networks(nets):
    """One network whose angle tables are those of ``nets`` side by side (columns of the
    first, then the second, ...); ``at`` of it returns every table's values at once.

    Refused (``InputError``) when the networks differ in their nodes or connections.
    """
    first = nets[0]
    for other in nets[1:]:
        if (other.o_names != first.o_names or other.g_names != first.g_names
                or other.n_states != first.n_states or other.phi.shape != first.phi.shape):
            raise InputError("mechanics.center_distances: the geometry tables at the other "
                             "centre distances give another network (allowed: the same design, "
                             "grid and grooves)")

    def cat(name):
        parts = [getattr(n, name) for n in nets]
        if any(p is None for p in parts):
            if all(p is None for p in parts):
                return None
            if name == "g_inertia":         # laminar gaps beside short tip channels: X = 0
                parts = [np.zeros(first.g_cond.shape) if p is None else p for p in parts]
            else:
                # a table without Rule 2 jumps beside one with them: no jump in its columns
                parts = [np.full(first.o_area.shape, np.nan) if p is None else p for p in parts]
        return np.concatenate(parts, axis=1)

    return dataclasses.replace(
        first, volume=cat("volume"), rate=cat("rate"), o_area=cat("o_area"), o_dh=cat("o_dh"),
        o_switch=cat("o_switch"), g_cond=cat("g_cond"), g_couette=cat("g_couette"),
        g_inertia=cat("g_inertia"), relabel=cat("relabel"), relabel_port=cat("relabel_port"),
        flip=None)


class CentreBlend:
    """Linear blend of the stacked tables in the centre distance.

    Parameters
    ----------
    distances : array_like (K,)
        Increasing centre distances [m] of the tables (K >= 2).
    nets : sequence of Network
        Their networks, in the same order.
    """

    def __init__(self, distances, nets):
        self.a = np.asarray(distances, dtype=float)
        if len(self.a) < 2 or np.any(np.diff(self.a) <= 0.0):
            raise InputError("mechanics.center_distances: allowed >= 2 increasing distances")
        self.nets = list(nets)
        self.stacked = stack_networks(self.nets)
        self.K = len(self.a)

    def weights(self, a):
        """``(k0, w, inside)``: the table below ``a`` (m,), the weight of the one above, and
        whether ``a`` lies inside the tables' range (outside, the nearest end is taken)."""
        a = np.asarray(a, dtype=float)
        x = np.interp(a, self.a, np.arange(self.K))
        k0 = np.minimum(np.floor(x).astype(int), self.K - 2)
        inside = (a > self.a[0]) & (a < self.a[-1])
        return k0, x - k0, inside

    def at(self, phi, a, weights=None):
        """:meth:`blend` of the tables at shaft angles ``phi`` and centre distances ``a``
        (m,): where every column lies at or beyond one end of the range, that table alone
        (the same values, a third of the interpolation work)."""
        weights = self.weights(a) if weights is None else weights
        k0, w, inside = weights
        if not np.any(inside):
            end = a <= self.a[0]
            if np.all(end) or np.all(~end):
                net = self.nets[0] if end[0] else self.nets[-1]
                return net.at(phi), np.zeros((len(a), net.n_states))
        return self.blend(self.stacked.at(phi), a, weights)

    def blend(self, parts, a, weights=None):
        """The angle tables of one network at centre distances ``a`` (m,) from the stacked
        ``parts`` (``Network.at`` of :attr:`stacked`), and ``dV/da`` [m^3/m] (m, S) of the
        node volumes, zero outside the tables' range (where the nearest end is held);
        ``weights`` are :meth:`weights` of ``a`` if already known."""
        k0, w, inside = self.weights(a) if weights is None else weights
        m = len(a)
        rows = np.arange(m)
        out = []
        dvda = None
        for j, arr in enumerate(parts):
            if arr is None:                          # no inertia factors: laminar gaps only
                out.append(None)
                continue
            blocks = arr.reshape(m, self.K, -1)
            lo, hi = blocks[rows, k0], blocks[rows, k0 + 1]
            if j == 7:                               # Rule 2 port index: the nearer table
                out.append(np.where((w < 0.5)[:, None], lo, hi))
                continue
            out.append(lo + (hi - lo) * w[:, None])
            if j == 0:
                step = (self.a[k0 + 1] - self.a[k0])[:, None]
                dvda = np.where(inside[:, None], (hi - lo) / step, 0.0)
        return tuple(out), dvda

    def matrices(self, stack, weights):
        """Blend per-table arrays ``stack`` (K, m, ...) (already interpolated in the angle)
        with the :meth:`weights` of the centre distances."""
        k0, w, _ = weights
        rows = np.arange(len(k0))
        lo, hi = stack[k0, rows], stack[k0 + 1, rows]
        return lo + (hi - lo) * w.reshape((-1,) + (1,) * (lo.ndim - 1))
