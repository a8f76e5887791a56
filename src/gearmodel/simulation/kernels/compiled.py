"""The compiled model: :class:`CompiledModel` wraps a built
:class:`gearmodel.simulation.model._Model` in the kernels of this package (see the package
docstring)."""


from __future__ import annotations

import numpy as np
from scipy.integrate._ivp.ivp import OdeResult

from gearmodel.fluid.table import TabulatedFluid
from gearmodel.hydraulics.orifice import CHOKE_SHARPNESS
from gearmodel.simulation.kernels import bdf, rhs
from gearmodel.simulation.kernels import motion as mk
from gearmodel.simulation.kernels import network as nk
from gearmodel.simulation.model import EvaluationBudgetExceeded

__all__ = ["CompiledModel", "supported"]


def supported(model):
    """Whether the compiled right-hand side covers ``model``: fixed gears or moving ones
    (:func:`gearmodel.simulation.kernels.motion.pack_motion`: one centre-distance table, no
    casing profile or wear), no lateral films or films on gears held axially (``lateral.axial
    = static``: their flows are an affine map of the node pressures within a film step), the
    static fluid model from a :class:`TabulatedFluid`."""
    if model.dynamic or not isinstance(model.fluid, TabulatedFluid):
        return False
    if model.films is not None and model.n_axial:
        return False
    if model.mech is None:
        return True
    return mk.pack_motion(model.mech) is not None


class CompiledModel:
    """The compiled right-hand side and Jacobian of a built ``_Model`` (see :func:`supported`).

    Call it as ``solve_ivp``'s ``fun`` (one state vector, or columns of them) and pass
    :meth:`jacobian` as its ``jac``. The model's RT restriction scale and line hold
    (``area_scale``, ``hold_line``, changed by the solver between revolutions) and its
    evaluation budget are read and counted on every call.
    """

    def __init__(self, model):
        if not supported(model):
            raise ValueError("CompiledModel: the model has floating gears, dynamic cavitation or "
                             "a moving-gear option the kernels do not cover (run the numpy "
                             "model)")
        self.model = model

        net, f, opt = model.net, model.fluid, model.opt
        S = net.n_states
        self.S = S
        self.tabs = nk.pack_network(net)
        self.fl = tuple(np.ascontiguousarray(a, dtype=float) for a in (f.p, f.L, f.dL, f.nu))
        i64 = np.int64
        o_up, o_dn = np.asarray(net.o_up, dtype=i64), np.asarray(net.o_dn, dtype=i64)
        g_up, g_dn = np.asarray(net.g_up, dtype=i64), np.asarray(net.g_dn, dtype=i64)
        is_drain = np.zeros(len(g_up), dtype=np.bool_)
        is_drain[np.asarray(net.drains, dtype=i64)] = True
        o_ptr, o_idx = rhs.incidence(o_up, o_dn, S)
        g_ptr, g_idx = rhs.incidence(g_up, g_dn, S)
        self.topo = (o_up, o_dn, g_up, g_dn, is_drain,
                     np.ascontiguousarray(model.to_out, dtype=float),
                     np.ascontiguousarray(model.to_in, dtype=float),
                     int(net.inlet_port), int(net.outlet_port), o_ptr, o_idx, g_ptr, g_idx,
                     self._film_entry(model))
        form = rhs.MASS if model.mass_form else rhs.DENSITY if model.density_form else rhs.PRESSURE
        self.form = form
        self.par = (float(model.op.omega), int(form), float(opt.cq_max), float(opt.lambda_crit),
                    float(CHOKE_SHARPNESS), bool(opt.choking))
        self.rho_ref = np.ascontiguousarray(model.rho_ref, dtype=float)
        self.boundary = np.ascontiguousarray(model.boundary, dtype=float)
        self.motion = None
        extra = 0
        if model.mech is not None:
            mot = mk.pack_motion(model.mech)
            geo = mot[0]
            ns, N = mot[4], geo[2].shape[1]
            mw = mk.workspace(ns, N)
            gw = tuple(np.zeros(len(g_up)) for _ in range(3))
            self.motion = (mot, mw, gw, np.full(8, 1e-5 * model.mech.C))

            extra = mk.N_JOURNAL
        self.W, self.cells = rhs.workspace(S, len(o_up), len(g_up), extra)
        self.n = S + extra + rhs.N_MASS

    @staticmethod
    def _film_entry(model):
        """``topo``'s film arrays: the network's DC nodes (every node a face's boundary can
        take) with the film step's maps loaded by :meth:`load_films`, or none."""
        net = model.net
        if model.films is None:
            return rhs.no_films(net.n_states)
        nodes = np.concatenate([np.arange(sl.start, sl.stop) for sl in net.dc_slices.values()])
        return rhs.film_arrays(np.sort(nodes), net.n_states)

    def load_films(self):
        """Copy the film step's flow maps of the model's films
        (:meth:`gearmodel.lubrication.films.LateralFilms.flows`, after its ``update``) into
        the compiled right-hand side."""
        films = self.model.films
        nodes, _, L, q0, dl, d0 = self.topo[-1]
        rest = np.setdiff1d(np.arange(self.S), nodes)
        dln, d0n, _ = films.drain
        if (np.any(films.L[rest]) or np.any(films.L[:, rest]) or np.any(films.q0[rest])
                or np.any(dln[rest])):
            raise ValueError("CompiledModel.load_films: a film flow reaches a node that is "
                             "not a DC")
        L[:, :] = films.L[np.ix_(nodes, nodes)]
        q0[:] = films.q0[nodes]
        dl[:] = dln[nodes]
        d0[0] = d0n

    def _count(self, t, k=1):
        m = self.model
        m.evaluations_left -= k
        if m.evaluations_left < 0:
            raise EvaluationBudgetExceeded(t)

    def _scale(self):
        return np.ascontiguousarray(self.model.area_scale, dtype=float)

    def __call__(self, t, y):
        self._count(t)
        y = np.asarray(y, dtype=float)
        args = (self.tabs, self.fl, self.topo, self.par, self.rho_ref, self.boundary,
                self._scale(), bool(self.model.hold_line), self.W, self.cells)
        if y.ndim == 1:
            self._evaluate(float(t), y, args)
            return self.W[-1].copy()
        out = np.empty(y.shape)
        tt = np.broadcast_to(np.atleast_1d(np.asarray(t, dtype=float)), (y.shape[1],))
        for c in range(y.shape[1]):
            self._evaluate(float(tt[c]), np.ascontiguousarray(y[:, c]), args)
            out[:, c] = self.W[-1]
        return out

    def _evaluate(self, t, y, args):
        if self.motion is None:
            rhs.evaluate(t, y, *args)
        else:
            mot, mw, gw, _ = self.motion
            mk.evaluate_motion(t, y, *args, mot, mw, gw)

    def steps(self, y):
        """The Jacobian's node-state steps (:meth:`gearmodel.simulation.model._Model.state_steps`)."""
        return np.ascontiguousarray(self.model.state_steps(y), dtype=float)

    def integrate(self, start, end, y0, t_eval, rtol, atol, newton_tol=None):
        """``solve_ivp(self, (start, end), y0, method="BDF", t_eval=t_eval, rtol=rtol,
        atol=atol, jac=self.jacobian)`` by the compiled integrator
        (:func:`gearmodel.simulation.kernels.bdf.integrate`, scipy's BDF method and error
        control); returns a :class:`scipy.integrate.OdeResult` with ``t``, ``y``,
        ``status``, ``message``, ``success``, ``nfev``, ``njev``, ``nlu`` and ``t_events``
        (None). An exhausted evaluation budget raises ``EvaluationBudgetExceeded``."""
        m = self.model
        y0 = np.ascontiguousarray(y0, dtype=float)
        atol = np.ascontiguousarray(np.broadcast_to(atol, y0.shape), dtype=float)
        if newton_tol is None:
            newton_tol = max(10.0 * np.finfo(float).eps / rtol, min(0.03, rtol ** 0.5))
        sysargs = (self.tabs, self.fl, self.topo, self.par, self.rho_ref, self.boundary,
                   self._scale(), bool(m.hold_line), self.W, self.cells)
        budget = int(min(m.evaluations_left, 2 ** 62))
        t_eval = np.ascontiguousarray(t_eval, dtype=float)
        status, t, Y, (nfev, njev, nlu, nsteps) = bdf.integrate(
            float(start), float(end), y0, t_eval, float(rtol), atol, float(newton_tol),
            budget, self.steps(y0), sysargs, self.motion)
        m.evaluations_left -= nfev + 2 * njev
        if status == bdf.BUDGET:
            raise EvaluationBudgetExceeded(t)
        t_events = y_events = None
        if status == bdf.EVENT:
            # as solve_ivp ends at a terminal event: the requested times before it, then it
            keep = int(np.searchsorted(t_eval, t, side="right"))
            t_events, y_events = [np.array([t])], [Y[:, min(keep, len(t_eval) - 1)][None]]
            t_eval = np.append(t_eval[:keep], t)
            Y = np.concatenate([Y[:, :keep], y_events[0].T], axis=1)
        message = {bdf.FINISHED: "The solver successfully reached the end of the integration "
                                 "interval.",
                   bdf.EVENT: "A termination event occurred.",
                   bdf.TOO_SMALL_STEP: "Required step size is less than spacing between "
                                       "numbers."}[int(status)]
        return OdeResult(t=t_eval, y=Y, status=int(status), message=message,
                         success=status >= 0, nfev=nfev, njev=njev, nlu=nlu, n_steps=nsteps,
                         t_events=t_events, y_events=y_events, sol=None)

    def jacobian(self, t, y):
        self._count(t, 2)
        y = np.ascontiguousarray(y, dtype=float)
        J = np.empty((self.n, self.n))
        args = (self.tabs, self.fl, self.topo, self.par, self.rho_ref, self.boundary,
                self._scale(), bool(self.model.hold_line), self.W, self.cells)
        if self.motion is None:
            rhs.jacobian(float(t), y, self.steps(y), *args, J)
        else:
            mot, mw, gw, jsteps = self.motion
            mk.jacobian_motion(float(t), y, self.steps(y), jsteps, *args, mot, mw, gw, J)
        return J
