"""Small numerical helpers shared by every stage: angle wrapping and bisection."""

from __future__ import annotations

import numpy as np

__all__ = ["wrap_angle", "bisect"]

#: bisection steps at the most (every root stops earlier, at machine precision)
BISECT_STEPS = 200


def wrap_angle(x):
    """Angle(s) ``x`` [rad] wrapped to ``[-pi, pi)``: ``(x + pi) mod 2 pi - pi``."""
    return (np.asarray(x) + np.pi) % (2.0 * np.pi) - np.pi


def bisect(f, lo, hi, steps=BISECT_STEPS):
    """Root of ``f`` between ``lo`` and ``hi`` by bisection, for scalars or arrays.

    Parameters
    ----------
    f : callable
        ``f(t)``; called with scalars when ``lo`` and ``hi`` are scalars, with arrays of their
        broadcast shape otherwise.
    lo, hi : float or array_like
        Brackets with ``f(lo)`` and ``f(hi)`` of opposite signs (or a zero).
    steps : int
        Halvings at the most.

    Returns
    -------
    float or ndarray
        The root: ``lo`` where ``f(lo) == 0``, the mid point where ``f`` is exactly zero there,
        and otherwise the mid point of the last bracket, which stops shrinking at machine
        precision (an interval of ``2 pi`` is below 1e-15 after 60 halvings).
    """
    if np.ndim(lo) == 0 and np.ndim(hi) == 0:
        flo = f(lo)
        if flo == 0.0:
            return lo
        for _ in range(steps):
            mid = 0.5 * (lo + hi)
            if mid <= lo or mid >= hi:
                break
            fm = f(mid)
            if fm == 0.0:
                return mid
            if (fm > 0.0) == (flo > 0.0):
                lo, flo = mid, fm
            else:
                hi = mid
        return 0.5 * (lo + hi)
    lo, hi = np.broadcast_arrays(np.array(lo, dtype=float), np.array(hi, dtype=float))
    lo, hi = lo.copy(), hi.copy()
    flo = np.asarray(f(lo), dtype=float)
    exact = flo == 0.0
    hi = np.where(exact, lo, hi)
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        active = (mid > lo) & (mid < hi)
        if not active.any():
            break
        fm = np.asarray(f(mid), dtype=float)
        zero = active & (fm == 0.0)
        lo = np.where(zero, mid, lo)
        hi = np.where(zero, mid, hi)
        same = active & ~zero & ((fm > 0.0) == (flo > 0.0))
        lo, flo = np.where(same, mid, lo), np.where(same, fm, flo)
        hi = np.where(active & ~zero & ~same, mid, hi)
    return 0.5 * (lo + hi)
