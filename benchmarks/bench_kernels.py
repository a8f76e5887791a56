"""The simulator's compiled kernels against today's numpy model, in one process on one core.

python benchmarks/bench_kernels.py [--cases ref2-helical-rt ref2-spur-vt] [--steps N]
    [--revolutions 3] [--micromotion] [--lateral-reynolds] [--judge]

Each case is a shipped simulation file (``campaigns/simulations/NAME.yaml``, Ref 2 at
2000 rpm / 200 bar) on its default grid (1452 steps for Ref 2) unless ``--steps``. Its
geometry table is built once (one process) and the same ``--revolutions`` revolutions
(``min_revolutions = max_revolutions``, so both kernels do the same work) are simulated with
``solver.kernel: numpy`` (the numpy right-hand side, its dense finite-difference Jacobian and
scipy's BDF: the code before the compiled kernels) and ``compiled`` (the compiled right-hand
side, its sparse finite difference and the compiled BDF of
:mod:`gearmodel.simulation.kernels`). Prints for each: seconds per revolution, the answers
(eta_v, ripple, peaks) and their differences, and where the time goes: right-hand sides,
Jacobians and LU factorizations per revolution (the integrator's counts), each times its cost
per call measured on the run's own final state, and the rest (the integrator's own work, the
sampling of the revolution, the periodicity test).

``--micromotion`` and ``--lateral-reynolds`` run every case again with that sub-model on
(``gearopt simulate``'s ``--micromotion`` and ``--lateral reynolds``: moving journals; the four
Reynolds films on gears held axially, whose split is printed as the film solves and the
lumped model between them). ``--judge`` times a new geometry judged end to end on the compiled
kernel: Ref 2 spur's chamber table on its grid plus its periodic state at 2000 rpm / 200 bar
from the default start (default solver settings), goal <= 15 s on a core.

Measured on the development machine (2 cores, the other core busy), 1452 steps, 3 revolutions
(session 17; the previous session's ratios were 23.3x, 29.0x, 10.9x, 16.6x, 5.5x, 13.0x):

==========================================  ===========  ==============  ======  ================
case                                        numpy s/rev  compiled s/rev  ratio   largest change
==========================================  ===========  ==============  ======  ================
ref2-helical-rt                             11.05        0.42            26.4x   eta_v 1.3e-7
ref2-spur-vt                                21.91        0.68            32.2x   eta_v 2.4e-9
ref2-helical-rt --micromotion               19.97        1.40            14.2x   eta_v 1.6e-7
ref2-spur-vt --micromotion                  30.33        2.09            14.5x   eta_v 8.4e-8
ref2-helical-rt --lateral reynolds          11.46        1.68             6.8x   eta_v 8.5e-8
ref2-spur-vt --lateral reynolds             19.35        2.02             9.6x   eta_v 7.8e-8
==========================================  ===========  ==============  ======  ================

(the largest relative change of the ripple, peak and flow metrics 0.35 % at most). Compiled, a
right-hand side costs 16-20 us (fixed gears) or 41-55 us (micro-motion) against 365-950 us;
the rest of a compiled revolution is the numpy sampling of the revolution's output (0.01-0.04 s
with fixed gears, 0.2-0.7 s with moving gears). With the films, the 91 film solves of a
revolution (four faces each, 21 ms against 40 ms with scikit-fem's assembly; half of it the
sparse LU of each face) are now 75 % of a compiled revolution. A new geometry judged end to
end: table 1.0 s + periodic state 1.9 s (3 revolutions) = 2.9 s (6.7 s before this session's
chamber-table round). Floating gears
(``lateral.axial: dynamic``) and dynamic cavitation run the numpy model with either kernel.
"""
import argparse
import dataclasses
import time
from pathlib import Path

import numpy as np

from gearopt.services.simulate import build_table, execute, groove_openings, prepare_with_options
from gearmodel.simulation import solver as sim
from gearmodel.simulation.inputs import Conditions, Physics, Pump

ROOT = Path(__file__).resolve().parents[1]
METRICS = ("flow_ripple_p2p_lpm", "flow_ripple_rms_lpm", "pressure_ripple_p2p_bar",
           "max_chamber_pressure_bar", "min_chamber_pressure_bar", "mean_outlet_flow_lpm")


def prepared(case, steps, revolutions=None, submodel=None):
    """The shipped simulation ``case`` at ``steps`` with ``revolutions`` fixed revolutions and
    one sub-model switched on (``"micromotion"``, ``"films"``: ``gearopt simulate``'s
    ``--micromotion``, ``--lateral reynolds``) or none."""
    values = {"steps": steps, "micromotion": True if submodel == "micromotion" else None,
              "lateral": "reynolds" if submodel == "films" else None}
    prep, _ = prepare_with_options(ROOT / "campaigns" / "simulations" / f"{case}.yaml", values)
    if revolutions is not None:
        prep = dataclasses.replace(prep, options=dataclasses.replace(
            prep.options, max_revolutions=revolutions, min_revolutions=revolutions))
    return prep


def with_kernel(prep, kernel):
    return dataclasses.replace(prep, options=dataclasses.replace(prep.options, kernel=kernel))


def call_costs(prep, table, y, reps=200):
    """Seconds per right-hand side, per Jacobian and per LU factorization of the model of
    ``prep`` at state ``y`` (its integrated form)."""
    from scipy.linalg import lu_factor

    from gearmodel.simulation.kernels import bdf

    run = sim._set_up(Pump(table, grooves=groove_openings(prep, table), pair=prep.pair),
                      Conditions(prep.operating_point, circuit=prep.circuit, fluid=prep.fluid,
                                 ports=prep.ports),
                      Physics(leakage=prep.leakage, mechanics=prep.mechanics,
                              lateral=prep.lateral), prep.options, None)
    f, m = run.model.rhs, run.model
    jac = run.ivp.get("jac", m.jacobian)
    y = np.asarray(y, dtype=float) if y is not None and len(y) == len(run.y0) else run.y0
    t = 0.37 * run.T
    m.evaluations_left = np.inf
    out = []
    for fun, k in ((lambda: f(t, y), reps), (lambda: jac(t, y), max(reps // 10, 5))):
        fun()
        t0 = time.perf_counter()
        for _ in range(k):
            fun()
        out.append((time.perf_counter() - t0) / k)
    A = np.eye(len(y)) - 1e-6 * jac(t, y)
    if f is not m:
        piv = np.zeros(len(y), dtype=np.int64)
        lu = lambda: bdf.lu_factor(A.copy(), piv)                 # noqa: E731
    else:
        lu = lambda: lu_factor(A.copy(), overwrite_a=True)       # noqa: E731
    lu()
    t0 = time.perf_counter()
    for _ in range(reps):
        lu()
    out.append((time.perf_counter() - t0) / reps)
    return out


def film_costs(prep, table, y, reps=5):
    """``(n, seconds)``: film solves per revolution (the film steps and the first state's pass)
    and the seconds of one (the four faces) at the state ``y``, with the kernel's assembly."""
    run = sim._set_up(Pump(table, grooves=groove_openings(prep, table), pair=prep.pair),
                      Conditions(prep.operating_point, circuit=prep.circuit, fluid=prep.fluid,
                                 ports=prep.ports),
                      Physics(leakage=prep.leakage, mechanics=prep.mechanics,
                              lateral=prep.lateral), prep.options, None)
    m, films = run.model, run.model.films
    y = np.asarray(y, dtype=float) if y is not None and len(y) == len(run.y0) else run.y0
    p = m.pressures(0.0, y[:, None], m.geometry(0.0, 1, y[m.j0:m.j0 + 8] if m.mech else None))
    films.update(0.0, p[:, 0])
    t0 = time.perf_counter()
    for _ in range(reps):
        films.update(0.0, p[:, 0])
    return films.s.steps + 1, (time.perf_counter() - t0) / reps


def simulate(prep, table, kernel):
    p = with_kernel(prep, kernel)
    res, seconds = execute(p, table)
    revs = max(int(res.metrics.get("revolutions", 1)), 1)
    h = res.history
    counts = {k: sum(e.get(k, 0) for e in h) / revs
              for k in ("ode_rhs_calls", "ode_jacobians", "ode_factorizations", "ode_steps")}
    return res, seconds / revs, counts


def report(label, prep, table, kernel, res, spr, counts):
    m = res.metrics
    print(f"  {label:>8}: {spr:7.2f} s/rev  eta_v {m['volumetric_efficiency']:.6f}  flow ripple "
          f"{m['flow_ripple_p2p_lpm']:.3f} L/min p2p  pressure ripple "
          f"{m['pressure_ripple_p2p_bar']:.4f} bar p2p  max {m['max_chamber_pressure_bar']:.1f} "
          f"bar")
    if prep.lateral is not None and prep.lateral.on:
        # the films integrate film step by film step: the film solves, then the lumped model
        # between them (gearmodel.simulation.lateral.integrate_with_films)
        n, cost = film_costs(with_kernel(prep, kernel), table, res.final_state)
        print(f"            per revolution: {n} film solves (4 faces) x {cost * 1e3:.1f} ms = "
              f"{n * cost:.2f} s, the lumped model between them and the sampling "
              f"{spr - n * cost:.2f} s ({counts['ode_rhs_calls']:.0f} rhs, "
              f"{counts['ode_jacobians']:.0f} Jacobians)")
        return
    rhs, jac, lu = call_costs(with_kernel(prep, kernel), table, res.final_state)
    parts = {"rhs": counts["ode_rhs_calls"] * rhs, "jacobian": counts["ode_jacobians"] * jac,
             "lu": counts["ode_factorizations"] * lu}
    rest = spr - sum(parts.values())
    steps = f"{counts['ode_steps']:.0f} steps, " if counts["ode_steps"] else ""
    print(f"            per revolution: {steps}{counts['ode_rhs_calls']:.0f} rhs x "
          f"{rhs * 1e6:.1f} us = {parts['rhs']:.2f} s, {counts['ode_jacobians']:.0f} Jacobians x "
          f"{jac * 1e6:.0f} us = {parts['jacobian']:.2f} s, {counts['ode_factorizations']:.0f} "
          f"LU x {lu * 1e6:.1f} us = {parts['lu']:.2f} s, integrator + sampling "
          + (f"{rest:.2f} s" if rest >= 0 else
             f"not resolved (the per-call costs, timed apart on the final state, sum to "
             f"{-rest:.2f} s more than the revolution: the machine's load changed)"))


def compare(case, steps, revolutions, submodel=None):
    prep = prepared(case, steps, revolutions, submodel)
    t0 = time.perf_counter()
    table = build_table(prep, n_jobs=1)
    label = case + (f" --{'micromotion' if submodel == 'micromotion' else 'lateral reynolds'}"
                    if submodel else "")
    print(f"{label}: table {time.perf_counter() - t0:.1f} s on one core, {table.n_steps} "
          f"steps, {revolutions} revolutions per kernel")
    out = {}
    for kernel in ("numpy", "compiled"):
        out[kernel] = simulate(prep, table, kernel)
        report(kernel, prep, table, kernel, *out[kernel])
    (a, sa, _), (b, sb, _) = out["numpy"], out["compiled"]
    ma, mb = a.metrics, b.metrics
    worst = max(abs(mb[k] - ma[k]) / max(abs(ma[k]), 1e-12) for k in METRICS)
    print(f"  compiled / numpy: {sa / sb:.1f}x faster per revolution; eta_v "
          f"{mb['volumetric_efficiency'] - ma['volumetric_efficiency']:+.2e}, largest relative "
          f"change of the ripple, peak and flow metrics {worst:.2e}")
    return sa / sb


def judge(steps):
    """A new geometry judged end to end on the compiled kernel: table + periodic state."""
    prep = prepared("ref2-spur-vt", steps)
    t0 = time.perf_counter()
    table = build_table(prep, n_jobs=1)
    t1 = time.perf_counter()
    res, _ = execute(with_kernel(prep, "compiled"), table)
    t2 = time.perf_counter()
    m = res.metrics
    print(f"new geometry judged (Ref 2 spur, {table.n_steps} steps, 2000 rpm / 200 bar, "
          f"compiled): table {t1 - t0:.1f} s + periodic state {t2 - t1:.1f} s "
          f"({m['revolutions']} revolutions) = {t2 - t0:.1f} s (goal <= 15 s); eta_v "
          f"{m['volumetric_efficiency']:.4f}, periodic {m['periodic']}")
    return t2 - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", nargs="+", default=["ref2-helical-rt", "ref2-spur-vt"])
    ap.add_argument("--steps", type=int, default=None)
    ap.add_argument("--revolutions", type=int, default=3)
    ap.add_argument("--micromotion", action="store_true")
    ap.add_argument("--lateral-reynolds", action="store_true")
    ap.add_argument("--judge", action="store_true")
    args = ap.parse_args()
    # the compiled kernels are loaded (or compiled, the first time) before any timing
    from gearmodel.simulation import kernels  # noqa: F401
    submodels = [None] + (["micromotion"] if args.micromotion else []) + (
        ["films"] if args.lateral_reynolds else [])
    t = time.perf_counter()
    for sub in submodels:
        warm = prepared("ref2-spur-vt", 88, 1, sub)
        execute(with_kernel(warm, "compiled"), build_table(warm))
    print(f"compiled kernels loaded (compiled once after an install) in "
          f"{time.perf_counter() - t:.1f} s (small runs)")
    ratios = {(case, sub): compare(case, args.steps, args.revolutions, sub)
              for sub in submodels for case in args.cases}
    print("seconds per revolution, numpy / compiled:")
    for (case, sub), r in ratios.items():
        print(f"  {case:<18} {sub or 'fixed gears':<12} {r:6.1f}x")
    if args.judge:
        judge(args.steps)
    return ratios


if __name__ == "__main__":
    main()
