"""A compiled variable-order BDF integrator for the network's right-hand side.

The method and its error control are those of :class:`scipy.integrate.BDF` (the default
integrator of the simulator, which it replaces for the compiled model): the quasi-constant
step-size NDF formulas of orders 1-5 of Shampine and Reichelt [1] in the difference form of
[2] (backward differences ``D`` rescaled by ``R(factor) U`` on a step change), a simplified
Newton iteration on ``(I - c J) dy = c f - psi - d`` with at most four iterations and its
convergence-rate test, the local error ``C_k d`` in the RMS norm of ``atol + rtol |y|``, the
step and order selection of the orders ``k - 1, k, k + 1``, the Jacobian re-evaluated only
when Newton fails with an old one, the step halved when it fails with a current one, and the
dense output of the interpolating polynomial at the requested times. Same tolerances, same
steps, same answers up to round-off, without the Python overhead of a step (about 150 us,
which was the floor once the right-hand side was compiled).

The Jacobian is :func:`gearmodel.simulation.kernels.rhs.jacobian` and the linear algebra a
dense LU with partial pivoting (:func:`lu_factor`, :func:`lu_solve`): the systems have a
few dozen to a hundred and fifty states.

References
----------
.. [1] L. F. Shampine, M. W. Reichelt, "The MATLAB ODE Suite", SIAM J. Sci. Comput. 18
       (1997) 1-22.
.. [2] G. D. Byrne, A. C. Hindmarsh, "A Polyalgorithm for the Numerical Solution of
       Ordinary Differential Equations", ACM Trans. Math. Softw. 1 (1975) 71-96.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from gearmodel.simulation.kernels.motion import evaluate_motion, jacobian_motion, metal_margin
from gearmodel.simulation.kernels.rhs import PRESSURE, evaluate, jacobian

MAX_ORDER = 5
NEWTON_MAXITER = 4
MIN_FACTOR = 0.2
MAX_FACTOR = 10.0
#: status codes of :func:`integrate`
FINISHED, EVENT, TOO_SMALL_STEP, BUDGET = 0, 1, -1, -2

_KAPPA = np.array([0.0, -0.1850, -1.0 / 9.0, -0.0823, -0.0415, 0.0])
GAMMA = np.concatenate(([0.0], np.cumsum(1.0 / np.arange(1, MAX_ORDER + 1))))
ALPHA = (1.0 - _KAPPA) * GAMMA
ERROR_CONST = _KAPPA * GAMMA + 1.0 / np.arange(1, MAX_ORDER + 2)


@njit(cache=True, error_model="numpy")
def rms(x, scale):
    """``||x / scale|| / sqrt(n)``."""
    s = 0.0
    for i in range(x.shape[0]):
        v = x[i] / scale[i]
        s += v * v
    return math.sqrt(s) / math.sqrt(x.shape[0])


@njit(cache=True, error_model="numpy")
def lu_factor(A, piv):
    """In-place LU factorization with partial pivoting of ``A`` (n, n); ``piv`` the row swaps."""
    n = A.shape[0]
    for k in range(n):
        p = k
        big = abs(A[k, k])
        for i in range(k + 1, n):
            v = abs(A[i, k])
            if v > big:
                big, p = v, i
        piv[k] = p
        if p != k:
            for j in range(n):
                A[k, j], A[p, j] = A[p, j], A[k, j]
        d = A[k, k]
        if d == 0.0:
            continue
        for i in range(k + 1, n):
            A[i, k] /= d
            f = A[i, k]
            if f != 0.0:
                for j in range(k + 1, n):
                    A[i, j] -= f * A[k, j]


@njit(cache=True, error_model="numpy")
def lu_solve(A, piv, b):
    """Solve ``A x = b`` in place in ``b`` with the factors of :func:`lu_factor`."""
    n = A.shape[0]
    for k in range(n):
        p = piv[k]
        if p != k:
            b[k], b[p] = b[p], b[k]
    for i in range(n):
        s = b[i]
        for j in range(i):
            s -= A[i, j] * b[j]
        b[i] = s
    for i in range(n - 1, -1, -1):
        s = b[i]
        for j in range(i + 1, n):
            s -= A[i, j] * b[j]
        b[i] = s / A[i, i]


@njit(cache=True, error_model="numpy")
def compute_R(order, factor):
    """The matrix that rescales the differences to a step ``factor`` times the old one."""
    M = np.zeros((order + 1, order + 1))
    for j in range(order + 1):
        M[0, j] = 1.0
    for i in range(1, order + 1):
        for j in range(1, order + 1):
            M[i, j] = (i - 1 - factor * j) / i
    for i in range(1, order + 1):
        for j in range(order + 1):
            M[i, j] *= M[i - 1, j]
    return M


@njit(cache=True, error_model="numpy")
def change_D(D, order, factor):
    """Rescale the differences ``D`` in place for a step ``factor`` times the old one."""
    RU = compute_R(order, factor) @ compute_R(order, 1.0)
    new = RU.T @ D[:order + 1]
    D[:order + 1] = new


@njit(cache=True, error_model="numpy", inline="always")
def _rhs(t, y, f, sysargs, motion):
    (tabs, fl, topo, par, rho_ref, boundary, area_scale, hold, W, cells) = sysargs
    if motion is None:
        evaluate(t, y, tabs, fl, topo, par, rho_ref, boundary, area_scale, hold, W, cells)
    else:
        mot, MW, GW, _ = motion
        evaluate_motion(t, y, tabs, fl, topo, par, rho_ref, boundary, area_scale, hold, W,
                        cells, mot, MW, GW)
    f[:] = W[-1]


@njit(cache=True, error_model="numpy", inline="always")
def _jac(t, y, J, mass_step, sysargs, motion):
    (tabs, fl, topo, par, rho_ref, boundary, area_scale, hold, W, cells) = sysargs
    S = mass_step.shape[0]
    steps = mass_step.copy()
    if par[1] == PRESSURE:
        for s in range(S):
            steps[s] = 1e-6 * max(abs(y[s]), 1e5)
    if motion is None:
        jacobian(t, y, steps, tabs, fl, topo, par, rho_ref, boundary, area_scale, hold, W,
                 cells, J)
    else:
        mot, MW, GW, jsteps = motion
        jacobian_motion(t, y, steps, jsteps, tabs, fl, topo, par, rho_ref, boundary,
                        area_scale, hold, W, cells, mot, MW, GW, J)


@njit(cache=True, error_model="numpy", inline="always")
def _margin(y, S, motion):
    """The terminal event's function (metal contact of a journal), +1 without moving gears."""
    if motion is None:
        return 1.0
    return metal_margin(y, S, motion[0][3])


@njit(cache=True, error_model="numpy")
def _dense(te, t, h_abs, order, D, out):
    """The interpolating polynomial of the last step at ``te`` into ``out``."""
    n = out.shape[0]
    for i in range(n):
        out[i] = D[0, i]
    p = 1.0
    for k in range(order):
        p *= (te - (t - h_abs * k)) / (h_abs * (1 + k))
        for i in range(n):
            out[i] += D[k + 1, i] * p


@njit(cache=True, error_model="numpy", inline="always")
def _initial_step(t0, t_bound, y0, f, rtol, atol, sysargs, motion):
    """The first step [s] as scipy selects it (Hairer, Norsett, Wanner, Sec. II.4), from
    ``f = rhs(t0, y0)``; one more right-hand side."""
    interval = abs(t_bound - t0)
    scale = atol + np.abs(y0) * rtol
    d0, d1 = rms(y0, scale), rms(f, scale)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, interval)
    f1 = np.empty(y0.shape[0])
    _rhs(t0 + h0, y0 + h0 * f, f1, sysargs, motion)
    d2 = rms(f1 - f, scale) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** 0.5
    return min(100.0 * h0, h1, interval)


@njit(cache=True, error_model="numpy", inline="always")
def _newton(t_new, y_predict, c, psi, LU, piv, scale, tol, y, d, dy, f, sysargs, motion,
            calls_left):
    """The simplified Newton iteration of a step (scipy's ``solve_bdf_system``): ``y``, the
    corrector, and ``d``, its difference from the predictor, in place; returns
    ``(converged, iterations, right-hand sides, out of budget)``."""
    n = y.shape[0]
    y[:] = y_predict
    d[:] = 0.0
    dy_norm_old = -1.0
    converged = False
    calls = 0
    k = 0
    for k in range(NEWTON_MAXITER):
        if calls >= calls_left:
            return False, k + 1, calls, True
        _rhs(t_new, y, f, sysargs, motion)
        calls += 1
        finite = True
        for i in range(n):
            if not math.isfinite(f[i]):
                finite = False
                break
        if not finite:
            break
        for i in range(n):
            dy[i] = c * f[i] - psi[i] - d[i]
        lu_solve(LU, piv, dy)
        dy_norm = rms(dy, scale)
        rate = -1.0 if dy_norm_old < 0.0 else dy_norm / dy_norm_old
        if rate >= 0.0 and (rate >= 1.0 or rate ** (NEWTON_MAXITER - k) / (1.0 - rate)
                            * dy_norm > tol):
            break
        for i in range(n):
            y[i] += dy[i]
            d[i] += dy[i]
        if dy_norm == 0.0 or (rate >= 0.0 and rate / (1.0 - rate) * dy_norm < tol):
            converged = True
            break
        dy_norm_old = dy_norm
    return converged, k + 1, calls, False


@njit(cache=True, error_model="numpy", inline="always")
def _predict(D, order, atol, rtol, y_predict, scale, psi):
    """The predictor ``sum D[:order + 1]``, its error scale and ``psi`` of the NDF formula."""
    for i in range(y_predict.shape[0]):
        s = 0.0
        for k in range(order + 1):
            s += D[k, i]
        y_predict[i] = s
        scale[i] = atol[i] + rtol * abs(s)
        s = 0.0
        for k in range(1, order + 1):
            s += D[k, i] * GAMMA[k]
        psi[i] = s / ALPHA[order]


@njit(cache=True, error_model="numpy", inline="always")
def _next_order(order, D, scale, error_norm, safety):
    """``(order, factor)`` for the next steps from the error estimates of the orders
    ``order - 1``, ``order``, ``order + 1`` (scipy's choice: the largest step)."""
    e_m = ERROR_CONST[order - 1] * rms(D[order], scale) if order > 1 else np.inf
    e_p = ERROR_CONST[order + 1] * rms(D[order + 2], scale) if order < MAX_ORDER else np.inf
    best, delta = -1.0, 0
    j = 0
    for e in (e_m, error_norm, e_p):
        fac = np.inf if e == 0.0 else e ** (-1.0 / (order + j))
        if fac > best:
            best, delta = fac, j - 1
        j += 1
    return order + delta, min(MAX_FACTOR, safety * best)


@njit(cache=True, error_model="numpy", inline="always")
def _event_time(t_old, t, h_abs, order, D, S, motion, ye):
    """The time in ``(t_old, t]`` where the terminal event's function reaches zero, by
    bisection on the step's interpolating polynomial."""
    lo, hi = t_old, t
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            break
        _dense(mid, t, h_abs, order, D, ye)
        if _margin(ye, S, motion) > 0.0:
            lo = mid
        else:
            hi = mid
    return hi


@njit(cache=True, error_model="numpy", inline="always")
def _attempt(t, t_bound, h_abs, min_step, order, n_equal, have_lu, D, J, LU, piv, atol, rtol,
             newton_tol, y, d, dy, f, y_predict, psi, scale, mass_step, sysargs, motion, budget,
             nfev, njev, nlu):
    """One accepted step from ``t``: predictor, Newton (a fresh Jacobian once when it fails
    with an old one, the step halved when it fails with a fresh one), the error test (the step
    shrunk and retried above 1). Returns the status (:data:`FINISHED` for an accepted step,
    :data:`TOO_SMALL_STEP`, :data:`BUDGET`), the new time and step, the counters and the
    Newton iterations, error norm and safety factor of the accepted step."""
    n = y.shape[0]
    current_jac = accepted = False
    n_iter, error_norm, safety, t_new = 0, 0.0, 0.0, t
    while not accepted:
        if h_abs < min_step:
            return (TOO_SMALL_STEP, t, h_abs, n_equal, have_lu, n_iter, error_norm, safety,
                    nfev, njev, nlu)
        t_new = t + h_abs
        if t_new - t_bound > 0.0:
            t_new = t_bound
            change_D(D, order, abs(t_new - t) / h_abs)
            n_equal = 0
            have_lu = False
        h = t_new - t
        h_abs = abs(h)
        _predict(D, order, atol, rtol, y_predict, scale, psi)
        c = h / ALPHA[order]
        converged = False
        while not converged:
            if not have_lu:
                for i in range(n):
                    for j in range(n):
                        LU[i, j] = -c * J[i, j]
                    LU[i, i] += 1.0
                lu_factor(LU, piv)
                nlu += 1
                have_lu = True
            converged, n_iter, calls, over = _newton(
                t_new, y_predict, c, psi, LU, piv, scale, newton_tol, y, d, dy, f, sysargs,
                motion, budget - nfev - 2 * njev)
            nfev += calls
            if over:
                return (BUDGET, t_new, h_abs, n_equal, have_lu, n_iter, error_norm, safety,
                        nfev, njev, nlu)
            if not converged:
                if current_jac:
                    break
                _jac(t_new, y_predict, J, mass_step, sysargs, motion)
                njev += 1
                have_lu = False
                current_jac = True
        if not converged:
            h_abs *= 0.5
            change_D(D, order, 0.5)
            n_equal = 0
            have_lu = False
            continue
        safety = 0.9 * (2 * NEWTON_MAXITER + 1) / (2 * NEWTON_MAXITER + n_iter)
        for i in range(n):
            scale[i] = atol[i] + rtol * abs(y[i])
        error_norm = ERROR_CONST[order] * rms(d, scale)
        if error_norm > 1.0:
            factor = max(MIN_FACTOR, safety * error_norm ** (-1.0 / (order + 1)))
            h_abs *= factor
            change_D(D, order, factor)
            n_equal = 0
        else:
            accepted = True
    return FINISHED, t_new, h_abs, n_equal, have_lu, n_iter, error_norm, safety, nfev, njev, nlu


@njit(cache=True, error_model="numpy")
def integrate(t0, t_bound, y0, t_eval, rtol, atol, newton_tol, budget, mass_step, sysargs,
              motion=None):
    """Integrate the network from ``t0`` to ``t_bound`` [s] from ``y0``.

    ``motion`` is None (fixed gears) or ``(pack_motion tuple, its workspace, the gap tables,
    the journal steps of the Jacobian)``; with it, a journal at its metal-contact limit is a
    terminal event (:func:`gearmodel.simulation.motion.metal_contact_event`): located on the
    step's interpolating polynomial by bisection, it ends the integration with
    :data:`EVENT` at its time ``t`` (``Y`` holds the requested times before it and ``t``'s
    state last, in ``Y[:, -1]`` if no requested time remains).

    Returns ``(status, t, Y, counts)``: :data:`FINISHED`, :data:`EVENT`, :data:`TOO_SMALL_STEP` or
    :data:`BUDGET` (more than ``budget`` evaluations, a Jacobian counting as two as in
    :meth:`gearmodel.simulation.model._Model.jacobian`; ``t`` where it stopped), the states at
    ``t_eval`` (n, len(t_eval)) and ``(nfev, njev, nlu, nsteps)``: right-hand sides,
    Jacobians, LU factorizations and steps.
    ``mass_step`` are the Jacobian's state steps of the mass and density forms
    (:meth:`gearmodel.simulation.kernels.CompiledModel.steps`).
    """
    n = y0.shape[0]
    Y = np.full((n, t_eval.shape[0]), np.nan)
    f = np.empty(n)
    _rhs(t0, y0, f, sysargs, motion)
    h_abs = _initial_step(t0, t_bound, y0, f, rtol, atol, sysargs, motion)
    nfev, njev, nlu, nsteps = 2, 1, 0, 0
    J = np.empty((n, n))
    _jac(t0, y0, J, mass_step, sysargs, motion)
    D = np.zeros((MAX_ORDER + 3, n))
    D[0] = y0
    D[1] = f * h_abs
    order, n_equal, have_lu, t, ie, ne = 1, 0, False, t0, 0, t_eval.shape[0]
    LU = np.empty((n, n))
    piv = np.zeros(n, dtype=np.int64)
    y, d, dy, y_predict = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    psi, scale, ye = np.empty(n), np.empty(n), np.empty(n)
    S = mass_step.shape[0]
    g_old = _margin(y0, S, motion)
    while t != t_bound:
        min_step = 10.0 * abs(np.nextafter(t, np.inf) - t)
        if h_abs < min_step:
            change_D(D, order, min_step / h_abs)
            h_abs = min_step
            n_equal = 0
        status, t_new, h_abs, n_equal, have_lu, n_iter, error_norm, safety, nfev, njev, nlu = \
            _attempt(t, t_bound, h_abs, min_step, order, n_equal, have_lu, D, J, LU, piv, atol,
                     rtol, newton_tol, y, d, dy, f, y_predict, psi, scale, mass_step, sysargs,
                     motion, budget, nfev, njev, nlu)
        if status != FINISHED:
            return status, t_new, Y, (nfev, njev, nlu, nsteps)
        nsteps += 1
        n_equal += 1
        t_old, t = t, t_new
        # the differences of the new interpolating polynomial
        D[order + 2] = d - D[order + 1]
        D[order + 1] = d
        for i in range(order, -1, -1):
            D[i] += D[i + 1]
        if n_equal >= order + 1:
            order, factor = _next_order(order, D, scale, error_norm, safety)
            h_abs *= factor
            change_D(D, order, factor)
            n_equal = 0
            have_lu = False
        # a terminal event in the step, then the dense output up to it
        g_new = _margin(D[0], S, motion)
        event = g_old > 0.0 and g_new <= 0.0
        t_stop = _event_time(t_old, t, h_abs, order, D, S, motion, ye) if event else t
        g_old = g_new
        while ie < ne and t_eval[ie] <= t_stop:
            _dense(t_eval[ie], t, h_abs, order, D, Y[:, ie])
            ie += 1
        if event:
            _dense(t_stop, t, h_abs, order, D, ye)
            Y[:, min(ie, ne - 1)] = ye
            return EVENT, t_stop, Y, (nfev, njev, nlu, nsteps)
    return FINISHED, t, Y, (nfev, njev, nlu, nsteps)
