"""Small numerical helpers shared by every stage: angle wrapping, bisection and bracketed Newton."""

from __future__ import annotations

import numpy as np

__all__ = ["wrap_angle", "bisect", "newton_bisect"]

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


def newton_bisect(f, df, lo, hi, steps=BISECT_STEPS):
    """Root of ``f`` in the brackets ``[lo, hi]`` by Newton steps kept inside the bracket.

    Parameters
    ----------
    f, df : callable
        ``f(t)`` and its derivative, called with arrays of the brackets' shape; ``f`` is
        monotone in each bracket with ``f(lo) <= 0 <= f(hi)``.
    lo, hi : ndarray
        Brackets, one root each.
    steps : int
        Iterations at the most.

    Returns
    -------
    ndarray
        The roots. Each iteration shrinks the bracket by the sign of ``f`` at the iterate; a
        Newton step that leaves the bracket (a flat ``df`` at a branch end) is replaced by the
        bracket's mid point, so the iteration converges whenever bisection does, and
        quadratically near a simple root. It stops where the Newton step is below four ulps of
        the bracket's ends, the bracket is exhausted or ``f`` is exactly zero: the same root as :func:`bisect` to machine
        precision in a few iterations instead of about fifty.
    """
    lo, hi = np.array(lo, dtype=float), np.array(hi, dtype=float)
    x = 0.5 * (lo + hi)
    done = np.zeros(x.shape, dtype=bool)
    for _ in range(steps):
        fx = np.asarray(f(x), dtype=float)
        lo = np.where(fx < 0.0, x, lo)
        hi = np.where(fx > 0.0, x, hi)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = fx / np.asarray(df(x), dtype=float)
        ulp = np.spacing(np.maximum(np.abs(lo), np.abs(hi)))
        done = done | (fx == 0.0) | (np.abs(step) <= 4.0 * ulp) | (hi - lo <= 2.0 * ulp)
        nx = x - step
        nx = np.where((nx > lo) & (nx < hi), nx, 0.5 * (lo + hi))     # nan steps fail too
        x = np.where(done, x, nx)
        if done.all():
            break
    return x
