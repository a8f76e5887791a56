"""Seconds per revolution of the full coupled model: pressures, forces, journal bearings and the
four Reynolds lateral films on floating gears, against the same pump on
the same core with fixed lateral gaps.

python benchmarks/bench_films.py [SIM.yaml] [--revolutions 2] [--steps N] [--mesh medium]

Case: ``campaigns/simulations/ref2-helical-rt-films-dynamic.yaml`` (Ref 2 helical, RT, 2000
rpm / 200 bar, micro-motion, axial dynamic with the driver's piston, medium mesh: about 2300
triangles per face, 90 film steps per revolution) unless given. Run it on one core
(``OMP_NUM_THREADS=1``). The geometry table is built once; both runs start from the default
state and integrate the same number of revolutions in this process. Printed: the seconds per
revolution of each, their ratio (the baseline is the fixed-gap run with micro-motion), the
share of the film solves, and the issue's bound of 60 s per revolution (the seed's C++ model:
about one revolution per hour).
"""
import argparse
import time

from gearmodel.lubrication import reynolds
from gearopt.services.simulate import build_table, execute, prepare_input, variant


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("simulation", nargs="?",
                    default="campaigns/simulations/ref2-helical-rt-films-dynamic.yaml")
    ap.add_argument("--revolutions", type=int, default=2)
    ap.add_argument("--steps", type=int)
    ap.add_argument("--mesh", default=None)
    args = ap.parse_args()
    values = {"max_revolutions": args.revolutions, "steps": args.steps}
    films = prepare_input(args.simulation, {**values, "lateral": "reynolds"})
    data = films.spec.model_dump()
    if args.mesh:
        films = variant(data, films.where, None, lateral={"mesh": args.mesh})
        data = films.spec.model_dump()
    data["solver"]["min_revolutions"] = min(data["solver"]["min_revolutions"], args.revolutions)
    films = variant(data, films.where, None)
    fixed = variant(data, films.where, None, lateral={"model": "fixed"})
    t0 = time.perf_counter()
    table = build_table(films)
    print(f"table: {films.steps} steps, {time.perf_counter() - t0:.1f} s")
    # time spent in the film solves (wrapped, not changed)
    solve = reynolds.FilmSolver.solve
    spent = {"s": 0.0, "n": 0}

    def timed(self, *a, **k):
        t = time.perf_counter()
        out = solve(self, *a, **k)
        spent["s"] += time.perf_counter() - t
        spent["n"] += 1
        return out

    reynolds.FilmSolver.solve = timed
    rates = {}
    for name, prep in (("fixed lateral gaps", fixed), ("Reynolds films", films)):
        spent.update(s=0.0, n=0)
        try:
            res, seconds = execute(prep, table)
        except Exception as exc:          # a failed balance still timed what it ran
            print(f"{name}: {type(exc).__name__}: {exc}")
            return
        revs = len(res.history)
        rates[name] = seconds / revs
        lat = res.metrics.get("lateral")
        extra = ""
        if lat:
            extra = (f", {spent['n']} film solves ({spent['s'] / seconds:.0%} of the time), "
                     f"{res.lateral['triangles'].shape[0]} triangles per face, film_ok "
                     f"{lat['film_ok']}")
        print(f"{name}: {revs} revolutions in {seconds:.1f} s, {rates[name]:.2f} s per "
              f"revolution, eta_v {res.metrics['volumetric_efficiency']:.4f}{extra}")
    r = rates["Reynolds films"]
    print(f"ratio films / fixed gaps: {r / rates['fixed lateral gaps']:.2f}")
    print(f"full coupled model: {r:.1f} s per revolution (goal: at most 60 s; "
          f"{3600.0 / r:.0f} times the seed's one revolution per hour)")


if __name__ == "__main__":
    main()
