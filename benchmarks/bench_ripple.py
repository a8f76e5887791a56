"""Cost of the ripple-source model against a full simulation.

python benchmarks/bench_ripple.py [SIM.yaml] [--revolutions 1]

Case: the shipped Ref 2 helical RT file (2000 rpm / 200 bar) unless given. Goal: the model
(S1 through the load and the closed-form S2, on the quick chamber table) in under 5 s without a
full simulation. Prints the model's seconds (its chamber table separately) and, as the
baseline in the same process, the seconds of the simulator's own table and of simulated
revolutions of the same case, with the ratio of a converged simulation (revolutions as the
run needed) to the model.
"""
import argparse
import time

from gearopt.services.ripple import estimate, prepare_input
from gearopt.services.simulate import build_table, execute


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("target", nargs="?", default="campaigns/simulations/ref2-helical-rt.yaml")
    ap.add_argument("--revolutions", type=int, default=None,
                    help="limit the baseline simulation (default: to its periodic state)")
    args = ap.parse_args()
    values = {} if args.revolutions is None else {"max_revolutions": args.revolutions}
    prep = prepare_input(args.target, values)
    t0 = time.perf_counter()
    summary, *_ = estimate(prep)
    model = time.perf_counter() - t0
    print(f"ripple model (quick table included): {model:.2f} s "
          f"(S1 p2p {summary['s1_p2p_lpm']:.3f}, S2 p2p {summary['s2_p2p_lpm']:.3f} L/min)")
    t0 = time.perf_counter()
    table = build_table(prep, n_jobs=1)
    geo = time.perf_counter() - t0
    res, sim = execute(prep, table)
    revs = res.metrics["revolutions"]
    print(f"baseline: simulator table {geo:.2f} s, {revs} revolutions {sim:.2f} s "
          f"({sim / max(revs, 1):.2f} s/rev)")
    print(f"ratio full simulation / ripple model: {(geo + sim) / model:.1f}")


if __name__ == "__main__":
    main()
