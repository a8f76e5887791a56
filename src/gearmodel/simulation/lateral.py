"""Time integration, outputs and stop condition of a simulation with lateral films
(:mod:`gearmodel.lubrication.films`).

Hybrid integration (Section 5.9, with the films coupled implicitly): a revolution is split at
``lateral.steps`` fixed times; at each the four films are solved for the state there (gaps,
tilts, squeeze rates, fluid properties), and the stiff BDF integrator advances the pressures,
journals and axial positions to the next one with the films' affine maps in its right-hand
side and Jacobian. The films change slowly (their state follows the gear's position and the
pressure field, not the pressure waves), the rest is fast and stiff: one film solve per
degree costs 4 x 90 sparse factorisations per revolution.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
from scipy.integrate import solve_ivp

from gearmodel.errors import SolverError
from gearmodel.lubrication.films import FACES, FilmClosed
from gearmodel.mechanics.loads import rigid_body_motion

__all__ = ["BalanceFailed", "CCHGP_FILMS_ON_JOURNALS", "balance_failed_error",
           "film_drain_samples", "film_event", "integrate_with_films", "lateral_samples",
           "lateral_summary"]

#: the refusal of CCHGP films on moving journals (``where`` is the input's name). Each face's
#: boundary nodes keep their DC over a film step; on moving journals, whose tips close the
#: radial gaps on the casing, a CCHGP part that empties inside a step keeps taking the film's
#: flow into its floor volume: two Ref 3 runs (13.75 / 9.69 mm pistons, 8 revolutions) lost
#: 1.5 % and 3 % of a revolution's mass from their seventh revolution on (the journals
#: kicked from e/C 0.88 to 0.94-0.96)
CCHGP_FILMS_ON_JOURNALS = (
    "{where}: lateral.model = reynolds with mechanics.micromotion: true is not available for "
    "family cchgp (allowed: the films on centred journals, or micro-motion with the fixed "
    "lateral gaps): a CCHGP part that empties inside a film step on moving journals keeps "
    "taking the film's flow")

#: film steps whose pressure fields go to ``films.npz`` (fractions of the revolution)
FIELD_PHASES = (0.0, 0.25, 0.5, 0.75)


class BalanceFailed(SolverError):
    """A floating gear's film fell below ``lateral.min_film``: the axial balance failed."""


def film_event(model):
    """Terminal ``solve_ivp`` event (axial dynamic): zero when the thinnest film reaches
    ``lateral.min_film``."""
    films, a0 = model.films, model.a0

    def event(t, y):
        return float(np.min(films.min_gap(y[a0:a0 + 2, None]))) - films.s.min_film

    event.terminal = True
    event.direction = -1.0
    return event


def balance_failed_error(model, sol, start, revolution):
    """The :class:`BalanceFailed` of a run stopped by :func:`film_event`: which film, when."""
    films = model.films
    evs = [e for e in sol.t_events if len(e)]
    t = float(evs[-1][0])
    ys = [y for y in sol.y_events if len(y)][-1][0]
    gaps = films.min_gap(ys[model.a0:model.a0 + 2, None])[:, 0]
    gear, face, _ = FACES[int(np.argmin(gaps))]
    deg = np.degrees((t - start) * model.op.omega)
    return BalanceFailed(
        f"simulate: the axial balance failed: the {gear} gear reached its {face} bushing (film "
        f"{float(gaps.min()) * 1e6:.3g} um <= lateral.min_film_um = {films.s.min_film * 1e6:g}) "
        f"at t = {t:.6g} s (revolution {revolution}, {deg:.1f} deg)")


def _tilt(model, t, y, rates=True):
    """(2, 4) ``(dtheta_x, dtheta_y, omega_x, omega_y)`` of both gear axes from the journals
    (zero for gears at their nominal centres); the tilt rates from the journal velocities of
    the right-hand side (with the film maps in place), zero with ``rates=False``."""
    mech = model.mech
    if mech is None:
        return np.zeros((2, 4))
    j0 = model.j0
    J = y[j0:j0 + 8]
    rate = model(t, y[:, None])[j0:j0 + 8, 0] if rates else np.zeros(8)
    out = np.zeros((2, 4))
    for g in (0, 1):
        b, tp = J[4 * g:4 * g + 2], J[4 * g + 2:4 * g + 4]
        vb, vt = rate[4 * g:4 * g + 2], rate[4 * g + 2:4 * g + 4]
        pos, vel = rigid_body_motion(b, tp, vb, vt, mech.H, mech.ljb, mech.ljb)
        out[g] = (pos[2], pos[3], vel[2], vel[3])
    return out


def _record(model, t, y, p):
    """Film-step outputs at time ``t`` (with the maps just solved)."""
    films = model.films
    zpos = y[model.a0:model.a0 + 2] if model.n_axial else np.zeros(2)
    pc = p[:, None]
    w = (films.axial_velocity(t, pc, zpos[:, None])[:, 0] if model.n_axial else np.zeros(2))
    rho_in = float(model.fluid.density(model.op.inlet_pressure))
    force, torque, through, drain, hmin = (np.zeros(4) for _ in range(5))
    moment, shear = np.zeros((4, 2)), np.zeros((4, 2))
    for f, (gname, face, delta) in enumerate(FACES):
        g = 0 if gname == "driver" else 1
        fm, W = films.maps[f], films.W_step[f]
        gp = W @ p + films.gb
        we = delta * w[g]
        force[f] = delta * (fm.force @ gp + fm.force0 + fm.force_w * we)
        torque[f] = fm.torque @ gp + fm.torque0 + fm.torque_w * we
        Q = fm.flows(gp, we)
        through[f] = 0.5 * float(np.sum(np.abs(Q))) / rho_in
        drain[f] = float(Q[-1]) / rho_in
        hmin[f] = fm.h_min
        # Eq 220 in the pump frame: M_x = delta int p y, M_y = -delta int p x
        R, _ = films._frame(g, face, films.omega * t)
        ix = fm.mx[0] @ gp + fm.mx[1] + fm.mx[2] * we
        iy = fm.my[0] @ gp + fm.my[1] + fm.my[2] * we
        X, Y = R @ np.array([ix, iy])
        moment[f] = (delta * Y, -delta * X)
        shear[f] = R @ np.array([v @ gp + c0 + cw * we for v, c0, cw in fm.shear])
    ext = films.external_force(np.array([films.omega * t]), pc)[:, 0]
    piston = films.piston_force(pc)[:, 0]
    return {"t": t, "z": zpos.copy(), "w": w, "hbar": films.hbar_step.copy(), "h_min": hmin,
            "film_force": force, "film_moment": moment, "film_shear": shear, "torque": torque,
            "leakage": through, "drain": drain, "external": ext, "piston": piston,
            "fa": films.fa.copy(), "fb": films.fb.copy(),
            "drain_map": (films.drain[0].copy(), films.drain[1])}


def integrate_with_films(model, start, end, y0, ts, events, **ivp):
    """One revolution ``[start, end]`` of the hybrid scheme; returns a ``solve_ivp``-like
    result over the output times ``start + ts`` (and ``end``) with the film records of the
    revolution in ``model.films.record``."""
    films = model.films
    steps = films.s.steps
    T = end - start
    edges = start + T * np.arange(steps + 1) / steps
    t_out = np.clip(start + ts, start, end)
    ys, tt = [], []
    y = np.asarray(y0, dtype=float).copy()
    films.record = []
    films.snapshots = []
    snap_at = {int(round(f * steps)) for f in FIELD_PHASES}
    counts = dict.fromkeys(("nfev", "njev", "nlu", "n_steps"), 0)
    for j in range(steps):
        ta, tb = edges[j], edges[j + 1]
        p = model.pressures(ta, y[:, None], model.geometry(ta, 1, y[model.j0:model.j0 + 8]
                                                           if model.mech else None))[:, 0]
        zpos = y[model.a0:model.a0 + 2] if model.n_axial else np.zeros(2)
        try:
            if films.maps is None:
                # the first film state: the tilt rates need the right-hand side, which needs
                # film maps; a pass without them comes first
                films.update(ta, p, zpos, _tilt(model, ta, y, rates=False))
            films.update(ta, p, zpos, _tilt(model, ta, y))
        except FilmClosed as exc:
            raise BalanceFailed(f"simulate: the axial balance failed: {exc} at t = {ta:.6g} s"
                                ) from None
        films.record.append(_record(model, ta, y, p))
        if j in snap_at:
            angles = [films.frame_angle(0 if g == "driver" else 1, face, films.omega * ta)
                      for g, face, _ in FACES]
            films.snapshots.append((ta, [f.copy() for f in films.fields],
                                    [h.copy() for h in films.gaps], angles))
        last = j == steps - 1
        sel = (t_out >= ta) & ((t_out < tb) | (last & (t_out <= tb)))
        keep = t_out[sel]
        # the segment's end is always evaluated (the next segment starts from it)
        t_eval = keep if keep.size and keep[-1] == tb else np.append(keep, tb)
        if model.rhs is not model:
            model.rhs.load_films()
        sol = _segment(model, ta, tb, y, t_eval, events, ivp)
        for k in counts:
            counts[k] += getattr(sol, k, 0) or 0
        if sol.status == 1 or not sol.success:
            return sol
        ys.append(sol.y[:, :keep.size])
        tt.append(sol.t[:keep.size])
        y = sol.y[:, -1]
    Y = np.hstack(ys)
    return SimpleNamespace(t=np.concatenate(tt), y=Y, status=0, success=True, message="",
                           t_events=None, y_events=None, **counts)


def _segment(model, ta, tb, y, t_eval, events, ivp):
    """One film step ``[ta, tb]`` of the lumped model with the film maps in place: by the
    compiled right-hand side and BDF integrator when the model has them
    (:class:`gearmodel.simulation.kernels.CompiledModel`, whose one event is the metal
    contact), else ``solve_ivp``."""
    if model.rhs is not model and ivp["method"] == "BDF":
        return model.rhs.integrate(ta, tb, y, t_eval, ivp["rtol"], ivp["atol"])
    return solve_ivp(model.rhs, (ta, tb), y, t_eval=t_eval, events=events, **ivp)


def _film_step(films, t):
    """Index of the film step of the last revolution that holds each time ``t`` (m,) [s]
    (times of any revolution: taken modulo the period)."""
    rec = films.record
    T = 2.0 * np.pi / films.omega
    t = np.asarray(t, dtype=float)
    return np.floor(np.mod(t - rec[0]["t"] + 1e-9 * T, T) / T * len(rec)).astype(int) % len(rec)


def lateral_samples(films, t, p, z=None):
    """Outputs of the last revolution: per film step (``n``) and per output sample (``m``).

    Parameters
    ----------
    films : LateralFilms
        After the run (its ``record`` holds the last revolution's film steps).
    t, p : ndarray (m,), (S, m)
        Output times [s] and node pressures [Pa].
    z : ndarray (2, m), optional
        Axial positions [m] of a run with floating gears.

    Returns
    -------
    dict
        Per film step: ``t`` (n,) [s]; ``z``, ``w`` (n, 2) axial position [m] (up +) and
        velocity [m/s] of driver and driven gear; ``hbar``, ``h_min`` (n, 4) mean and smallest
        gap [m] of :data:`gearmodel.lubrication.films.FACES`; ``film_force`` (n, 4) axial force
        of each film on its gear [N] (Eq 220, up +); ``film_moment`` (n, 4, 2) its ``(M_x,
        M_y)`` [N m] and ``film_shear`` (n, 4, 2) its in-plane shear force [N], both in the
        pump frame; ``torque`` (n, 4) torque against the rotation [N m]; ``leakage`` (n, 4)
        throughflow (half the absolute sum of its boundary flows) and ``drain`` (n, 4) the
        flow into the shaft drain [m^3/s at the inlet density]; ``external``, ``piston`` (n,
        2). Per sample: ``sample_t`` (m,); ``sample_external`` (m, 2) the axial force of the
        radial surfaces and the contact [N]; ``sample_piston`` (m, 2) the balancing pistons';
        ``sample_piston_dp`` (m,) the pressure across a piston (delivery less inlet) [Pa];
        ``sample_film`` (m, 2) both films of each gear (with floating gears the balance of
        Eq 248: minus the other two); ``sample_z`` (m, 2) [m]. ``fields``: ``(t, [4 nodal
        pressure fields], [4 nodal gap fields], [4 frame angles])`` at :data:`FIELD_PHASES`
        (the angle turns the mesh frame into the pump frame about the gear's centre); ``points``,
        ``triangles``, ``outer``, ``inner`` (ring nodes) of the face mesh.
    """
    rec = films.record
    out = {k: np.array([r[k] for r in rec]) for k in rec[0]
           if k not in ("fa", "fb", "drain_map")}
    t = np.asarray(t, dtype=float)
    seg = _film_step(films, t)
    phi = films.omega * t
    ext = films.external_force(phi, p)
    pis = films.piston_force(p)
    if z is None:
        fa = np.array([r["fa"] for r in rec])[seg]                     # (m, 2, S)
        fb = np.array([r["fb"] for r in rec])[seg]                     # (m, 2)
        film = np.einsum("mgs,sm->gm", fa, p) + fb.T
        z = np.zeros((2, len(t)))
    else:
        film = -(ext + pis)
    out.update({"sample_t": t, "sample_external": ext.T, "sample_piston": pis.T,
                "sample_piston_dp": np.asarray(p[1], dtype=float) - films.op.inlet_pressure,
                "sample_film": film.T, "sample_z": np.asarray(z).T})
    out["fields"] = list(films.snapshots)
    out["center_distance"] = films.table.center_distance
    m = films.mesh
    out["points"], out["triangles"], out["outer"], out["inner"] = (m.points, m.triangles,
                                                                   m.outer, m.inner)
    return out


def film_drain_samples(films, t, p):
    """Mass flow [kg/s] (m,) of the four films into the shaft drains at the output times ``t``
    for node pressures ``p`` (S, m), each with the film map of its film step (the squeeze part
    of floating gears left out)."""
    rec = films.record
    seg = _film_step(films, t)
    dl = np.array([r["drain_map"][0] for r in rec])[seg]              # (m, S)
    d0 = np.array([r["drain_map"][1] for r in rec])[seg]
    return -(np.einsum("ms,sm->m", dl, p) + d0)


def lateral_summary(lat, settings):
    """The summary block ``lateral`` of a run with films (see the README's outputs)."""
    # the forces on the output samples (their film maps: the film step of each sample)
    gear_film, ext, pis = lat["sample_film"], lat["sample_external"], lat["sample_piston"]
    total = ext + gear_film + pis
    hmin = lat["h_min"].min(axis=0)
    names = [f"{g}_{f}" for g, f, _ in FACES]
    out = {
        "model": "reynolds", "axial": settings.axial, "film_steps": int(settings.steps),
        "gap_um": settings.gap * 1e6, "wedge": bool(settings.wedge),
        "axial_film_force_driver_N": float(np.mean(gear_film[:, 0])),
        "axial_film_force_driven_N": float(np.mean(gear_film[:, 1])),
        "axial_external_driver_N": float(np.mean(ext[:, 0])),
        "axial_external_driven_N": float(np.mean(ext[:, 1])),
        "axial_piston_driver_N": float(np.mean(pis[:, 0])),
        "axial_piston_driven_N": float(np.mean(pis[:, 1])),
        "axial_total_driver_N": float(np.mean(total[:, 0])),
        "axial_total_driven_N": float(np.mean(total[:, 1])),
        "axial_total_max_driver_N": float(np.max(np.abs(total[:, 0]))),
        "axial_total_max_driven_N": float(np.max(np.abs(total[:, 1]))),
        "min_film_um": {n: float(h * 1e6) for n, h in zip(names, hmin)},
        "min_film_limit_um": settings.min_film * 1e6,
        "film_torque_loss_Nm": float(np.mean(lat["torque"].sum(axis=1))),
        "film_leakage_lpm": float(np.mean(lat["leakage"].sum(axis=1)) * 6e4),
        "film_drain_lpm": float(np.mean(lat["drain"].sum(axis=1)) * 6e4),
        "film_ok": bool(np.all(hmin >= settings.min_film)),
    }
    if settings.axial == "static":
        # the thrust the axial balance must supply (opposite to the total load)
        out["balance_thrust_driver_N"] = -out["axial_total_driver_N"]
        out["balance_thrust_driven_N"] = -out["axial_total_driven_N"]
        # the piston at the delivery pressure that supplies it on the mean (Figure 156):
        # pi d^2 / 4 mean(p_d - p_in) = |thrust|, under the bottom shaft end when the thrust
        # is up, above the top one when it is down
        dp = float(np.mean(lat["sample_piston_dp"]))
        for g in ("driver", "driven"):
            thrust = abs(out[f"balance_thrust_{g}_N"])
            out[f"balance_piston_mm_{g}"] = (float(np.sqrt(4.0 * thrust / (np.pi * dp)) * 1e3)
                                             if dp > 0.0 else None)
    else:
        z = lat["sample_z"]
        out["axial_position_mean_um"] = {"driver": float(np.mean(z[:, 0]) * 1e6),
                                         "driven": float(np.mean(z[:, 1]) * 1e6)}
        out["axial_position_p2p_um"] = {"driver": float(np.ptp(z[:, 0]) * 1e6),
                                        "driven": float(np.ptp(z[:, 1]) * 1e6)}
    return out
