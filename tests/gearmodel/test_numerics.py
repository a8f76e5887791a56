"""The shared root finders against closed forms and each other."""

import numpy as np
import pytest

from gearmodel.numerics import bisect, newton_bisect


def test_newton_bisect_finds_closed_form_roots_to_machine_precision():
    # t = cos t (the Dottie number) and t^3 = 2 (the cube root), with brackets of both signs
    dottie = 0.7390851332151607
    r = newton_bisect(lambda t: t - np.cos(t), lambda t: 1 + np.sin(t),
                      np.array([0.0, -1.0]), np.array([1.0, 1.5]))
    assert np.allclose(r, dottie, rtol=0, atol=4e-16)
    r = newton_bisect(lambda t: t ** 3 - 2, lambda t: 3 * t * t, np.array([0.0]), np.array([5.0]))
    assert r[0] == pytest.approx(2 ** (1 / 3), abs=1e-15)


def test_newton_bisect_on_flat_ends_and_exact_zeros():
    """A root at a bracket end where the derivative vanishes (an extremum, as at the ends of
    the cosine rack's monotone branches: the Newton steps leave the bracket and bisection
    takes over), a root on the mid point, and a root at an end."""
    lo, hi = np.array([0.0]), np.array([np.pi])
    flat = lambda t: 1.0 - np.cos(t)       # noqa: E731  f = f' = 0 at t = 0
    r = newton_bisect(flat, np.sin, lo, hi)
    assert 0.0 <= r[0] < 1e-7 and r[0] == pytest.approx(bisect(flat, lo, hi)[0], abs=1e-7)
    ident = (lambda t: t), (lambda t: np.ones_like(t))
    assert newton_bisect(*ident, np.array([-1.0]), np.array([1.0]))[0] == 0.0
    assert 0.0 <= newton_bisect(*ident, np.array([0.0]), np.array([2.0]))[0] < 1e-15
