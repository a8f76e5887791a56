"""Seconds per revolution of the simulator with and without micro-motion on the same case and
core.

python benchmarks/bench_micromotion.py [SIM.yaml] [--revolutions 2] [--steps N]

Case: ``campaigns/simulations/ref2-helical-rt-micromotion.yaml`` (Ref 2 helical, RT, 2000 rpm /
200 bar, 25 um tip clearance) unless given. The geometry table is built once; both runs start
from the default pressure field (and centred journals), integrate the same number of
revolutions in this process, and the seconds per revolution of each and their ratio are
printed (the baseline is the fixed-gear run).
"""
import argparse
import time

from gearopt.services.simulate import build_table, execute, prepare_input, variant


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("simulation", nargs="?",
                    default="campaigns/simulations/ref2-helical-rt-micromotion.yaml")
    ap.add_argument("--revolutions", type=int, default=2)
    ap.add_argument("--steps", type=int)
    args = ap.parse_args()
    values = {"max_revolutions": args.revolutions, "steps": args.steps}
    moving = prepare_input(args.simulation, {**values, "micromotion": True})
    data = moving.spec.model_dump()
    fixed = variant(data, moving.where, None, mechanics={"micromotion": False})
    t0 = time.perf_counter()
    table = build_table(moving)
    print(f"table: {moving.steps} steps, {time.perf_counter() - t0:.1f} s")
    rates = {}
    for name, prep in (("fixed gears", fixed), ("micro-motion", moving)):
        res, seconds = execute(prep, table)
        revs = len(res.history)
        rates[name] = seconds / revs
        print(f"{name}: {revs} revolutions in {seconds:.1f} s, {rates[name]:.2f} s per "
              f"revolution, eta_v {res.metrics['volumetric_efficiency']:.4f}")
    print(f"ratio micro-motion / fixed gears: {rates['micro-motion'] / rates['fixed gears']:.2f} "
          "(goal: at most 2)")


if __name__ == "__main__":
    main()
