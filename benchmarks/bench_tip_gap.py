"""The radial tip-gap law of the tooth's outline against Table 6's flat land, on the shipped
Ref 2 simulations: seconds per revolution and the answers of both laws, in one process.

python benchmarks/bench_tip_gap.py [--cases ref2-spur-vt ref2-helical-rt ...] [--steps N]
    [--revolutions K]

Each case is a shipped simulation file (``campaigns/simulations/NAME.yaml``), simulated to
``--revolutions`` (default: the file's own solver settings) on the same geometry table with ``leakage.radial_law: table6``
(the dissertation's law) and ``outline`` (the default law), one after the other on one core.
Prints s/rev of each, their ratio, and eta_v, the summed radial leakage and the ripple
metrics of both. Ref 2's tip land is wide (0.26 module), so the laws should agree within a
few per cent of the radial leakage.
"""
import argparse
import dataclasses
import time
from pathlib import Path

import numpy as np

from gearopt.services.simulate import build_table, execute, prepare_with_options

ROOT = Path(__file__).resolve().parents[1]


def run(prep, table, law):
    p = dataclasses.replace(prep, leakage=dataclasses.replace(prep.leakage, radial_law=law))
    res, seconds = execute(p, table)
    revs = max(int(res.metrics.get("revolutions", 1)), 1)
    return res.metrics, seconds / revs


def rl_total(metrics):
    return sum(v for k, v in metrics.items() if k.startswith("leakage_RL"))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", nargs="+", default=["ref2-spur-vt", "ref2-helical-rt"])
    ap.add_argument("--steps", type=int, default=None)
    ap.add_argument("--revolutions", type=int, default=None,
                    help="revolution limit (default: the shipped file's solver settings)")
    args = ap.parse_args()
    for case in args.cases:
        values = {"steps": args.steps}
        if args.revolutions is not None:
            values["max_revolutions"] = args.revolutions
        prep, _ = prepare_with_options(ROOT / "campaigns" / "simulations" / f"{case}.yaml",
                                       values)
        t0 = time.perf_counter()
        table = build_table(prep, n_jobs=1)
        print(f"{case}: table {time.perf_counter() - t0:.1f} s, {table.n_steps} steps, tip land "
              f"{2 * table.outer_radius * table.tip_half_angle * 1e3:.3f} mm")
        out = {law: run(prep, table, law) for law in ("table6", "outline")}
        for law, (m, spr) in out.items():
            print(f"  {law:>8}: {spr:6.2f} s/rev  eta_v {m['volumetric_efficiency']:.5f}  "
                  f"flow ripple {m['flow_ripple_p2p_lpm']:.3f} L/min p2p  pressure ripple "
                  f"{m['pressure_ripple_p2p_bar']:.3f} bar p2p  revolutions "
                  f"{m.get('revolutions')}")
        (m6, s6), (mo, so) = out["table6"], out["outline"]
        print(f"  outline / table6: {so / s6:.2f}x the time per revolution; eta_v "
              f"{mo['volumetric_efficiency'] - m6['volumetric_efficiency']:+.5f}")
    return np.isfinite(so)


if __name__ == "__main__":
    main()
