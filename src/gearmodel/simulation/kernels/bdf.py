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
    nfev = njev = nlu = nsteps = 0
    f = np.empty(n)
    _rhs(t0, y0, f, sysargs, motion)
    nfev += 1
    # the initial step (Hairer, Norsett, Wanner, Sec. II.4), as scipy selects it
    interval = abs(t_bound - t0)
    scale = atol + np.abs(y0) * rtol
    d0, d1 = rms(y0, scale), rms(f, scale)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, interval)
    f1 = np.empty(n)
    _rhs(t0 + h0, y0 + h0 * f, f1, sysargs, motion)
    nfev += 1
    d2 = rms(f1 - f, scale) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** 0.5
    h_abs = min(100.0 * h0, h1, interval)
    J = np.empty((n, n))
    _jac(t0, y0, J, mass_step, sysargs, motion)
    njev += 1
    D = np.zeros((MAX_ORDER + 3, n))
    D[0] = y0
    D[1] = f * h_abs
    order = 1
    n_equal = 0
    LU = np.empty((n, n))
    piv = np.zeros(n, dtype=np.int64)
    have_lu = False
    t = t0
    ie = 0
    ne = t_eval.shape[0]
    y = np.empty(n)
    d = np.empty(n)
    dy = np.empty(n)
    y_predict = np.empty(n)
    psi = np.empty(n)
    S = mass_step.shape[0]
    g_old = _margin(y0, S, motion)
    ye = np.empty(n)
    while True:
        if t == t_bound:
            break
        min_step = 10.0 * abs(np.nextafter(t, np.inf) - t)
        if h_abs < min_step:
            change_D(D, order, min_step / h_abs)
            h_abs = min_step
            n_equal = 0
        current_jac = False
        accepted = False
        n_iter = 0
        error_norm = 0.0
        t_new = t
        while not accepted:
            if h_abs < min_step:
                return TOO_SMALL_STEP, t, Y, (nfev, njev, nlu, nsteps)
            t_new = t + h_abs
            if t_new - t_bound > 0.0:
                t_new = t_bound
                change_D(D, order, abs(t_new - t) / h_abs)
                n_equal = 0
                have_lu = False
            h = t_new - t
            h_abs = abs(h)
            for i in range(n):
                s = 0.0
                for k in range(order + 1):
                    s += D[k, i]
                y_predict[i] = s
                scale[i] = atol[i] + rtol * abs(s)
                s = 0.0
                for k in range(1, order + 1):
                    s += D[k, i] * GAMMA[k]
                psi[i] = s / ALPHA[order]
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
                # the simplified Newton iteration
                y[:] = y_predict
                d[:] = 0.0
                dy_norm_old = -1.0
                converged = False
                k = 0
                for k in range(NEWTON_MAXITER):
                    if nfev + 2 * njev >= budget:
                        return BUDGET, t_new, Y, (nfev, njev, nlu, nsteps)
                    _rhs(t_new, y, f, sysargs, motion)
                    nfev += 1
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
                    if rate >= 0.0 and (rate >= 1.0 or rate ** (NEWTON_MAXITER - k)
                                        / (1.0 - rate) * dy_norm > newton_tol):
                        break
                    for i in range(n):
                        y[i] += dy[i]
                        d[i] += dy[i]
                    if dy_norm == 0.0 or (rate >= 0.0
                                          and rate / (1.0 - rate) * dy_norm < newton_tol):
                        converged = True
                        break
                    dy_norm_old = dy_norm
                n_iter = k + 1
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
        nsteps += 1
        n_equal += 1
        t_old = t
        t = t_new
        # the differences of the new interpolating polynomial
        D[order + 2] = d - D[order + 1]
        D[order + 1] = d
        for i in range(order, -1, -1):
            D[i] += D[i + 1]
        if n_equal >= order + 1:
            e_m = ERROR_CONST[order - 1] * rms(D[order], scale) if order > 1 else np.inf
            e_p = (ERROR_CONST[order + 1] * rms(D[order + 2], scale) if order < MAX_ORDER
                   else np.inf)
            best, delta = -1.0, 0
            for j, e in enumerate((e_m, error_norm, e_p)):
                fac = np.inf if e == 0.0 else e ** (-1.0 / (order + j))
                if fac > best:
                    best, delta = fac, j - 1
            order += delta
            factor = min(MAX_FACTOR, safety * best)
            h_abs *= factor
            change_D(D, order, factor)
            n_equal = 0
            have_lu = False
        # a terminal event in the step: its time by bisection on the step's polynomial
        g_new = _margin(D[0], S, motion)
        t_stop = t
        event = g_old > 0.0 and g_new <= 0.0
        if event:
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
            t_stop = hi
        g_old = g_new
        # dense output at the requested times up to t (the event) not yet given
        while ie < ne and t_eval[ie] <= t_stop:
            _dense(t_eval[ie], t, h_abs, order, D, Y[:, ie])
            ie += 1
        if event:
            _dense(t_stop, t, h_abs, order, D, ye)
            Y[:, min(ie, ne - 1)] = ye
            return EVENT, t_stop, Y, (nfev, njev, nlu, nsteps)
    return FINISHED, t, Y, (nfev, njev, nlu, nsteps)
