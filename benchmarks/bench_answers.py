"""The compiled kernels give today's answers: every shipped simulation file run with the numpy
model and with the compiled kernels on the same geometry table, their summary metrics compared.

python benchmarks/bench_answers.py [--files NAME ...] [--steps N] [--n-jobs 2]

For each file of ``campaigns/simulations`` (all by default) the table is built once, then the
run is simulated with ``solver.kernel: numpy`` and ``compiled`` (the file's own solver
settings); the files with floating gears (``lateral.axial: dynamic``) or the dynamic
cavitation model run the numpy model with either setting and are listed, not run (the films on
gears held axially run compiled, and their assembly differs too: scikit-fem's with
``kernel: numpy``); a file the compiled model does not cover once it is set up (a casing
profile or recorded wear, e.g. ``ref2-helical-breakin``) runs the numpy model twice and is
marked identical. Prints per file: the seconds of each, the
difference in eta_v and the largest relative difference in each group of the summary: ripple
(flow and pressure, peak-to-peak and RMS), chamber peaks (maximum and minimum chamber
pressure), flows (mean outlet, inlet, drained), forces (the ``mechanics`` block: axial forces,
torques, bearing loads and eccentricities). The goal: eta_v within 1e-4 and every group within
0.5 %. Exits non-zero if a file misses it.
"""
import argparse
import dataclasses
import sys
import time
from pathlib import Path

from joblib import Parallel, delayed

ROOT = Path(__file__).resolve().parents[1]
GROUPS = {
    "ripple": ("flow_ripple_p2p_lpm", "flow_ripple_rms_lpm", "pressure_ripple_p2p_bar",
               "pressure_ripple_raw_p2p_bar"),
    "peaks": ("max_chamber_pressure_bar", "min_chamber_pressure_bar"),
    "flows": ("mean_outlet_flow_lpm", "mean_inlet_flow_lpm", "drained_leakage_lpm"),
}


def flat(d, prefix=""):
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(flat(v, f"{prefix}{k}."))
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            out[prefix + k] = float(v)
    return out


def one(path, steps):
    from gearopt.services.simulate import build_table, prepare_with_options, simulate_prepared

    prep, _ = prepare_with_options(path, {"steps": steps})
    floating = prep.lateral is not None and prep.lateral.on and prep.lateral.axial == "dynamic"
    if floating or prep.options.cavitation != "static":
        # floating gears and the dynamic cavitation model run the numpy model with either
        # setting: the same code, nothing to compare
        return path.stem, None
    table = build_table(prep)
    out = {}
    for kernel in ("numpy", "compiled"):
        p = dataclasses.replace(prep, options=dataclasses.replace(prep.options, kernel=kernel))
        t0 = time.perf_counter()
        res = simulate_prepared(p, table)[0]
        out[kernel] = (flat(res.metrics), time.perf_counter() - t0)
    return path.stem, out


def compare(a, b):
    """``(d_eta, {group: largest relative difference})`` of metrics ``b`` against ``a``."""
    d_eta = abs(b["volumetric_efficiency"] - a["volumetric_efficiency"])
    worst = {}
    for g, keys in GROUPS.items():
        worst[g] = max((abs(b[k] - a[k]) / max(abs(a[k]), 1e-12) for k in keys if k in a),
                       default=0.0)
    for g, prefix in (("forces", "mechanics."), ("films", "lateral.")):
        keys = [k for k in a if k.startswith(prefix) and abs(a[k]) > 1e-6]
        worst[g] = max((abs(b[k] - a[k]) / abs(a[k]) for k in keys if k in b), default=0.0)
    return d_eta, worst


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--files", nargs="*", default=None)
    ap.add_argument("--steps", type=int, default=None)
    ap.add_argument("--n-jobs", type=int, default=2)
    args = ap.parse_args()
    folder = ROOT / "campaigns" / "simulations"
    paths = ([folder / f"{n}.yaml" for n in args.files] if args.files
             else sorted(folder.glob("*.yaml")))
    rows = Parallel(n_jobs=args.n_jobs)(delayed(one)(p, args.steps) for p in paths)
    ok = True
    for name, out in rows:
        if out is None:
            print(f"{name:32s} numpy model with either kernel (floating gears or dynamic "
                  "cavitation): not compared")
            continue
        (a, sa), (b, sb) = out["numpy"], out["compiled"]
        d_eta, worst = compare(a, b)
        good = d_eta <= 1e-4 and all(v <= 5e-3 for v in worst.values())
        ok &= good
        # a casing profile or wear: the numpy model under either setting (times apart)
        same = all(b.get(k) == v for k, v in a.items() if "second" not in k)
        print(f"{name:32s} numpy {sa:6.1f} s  "
              f"compiled {sb:6.1f} s  eta_v {d_eta:.1e}  "
              + "  ".join(f"{g} {v:.1e}" for g, v in worst.items())
              + ("" if good else "  MISSED")
              + ("  (identical: the numpy model with either kernel)" if same else ""))
    print("all within eta_v 1e-4 and 0.5 %" if ok else "some file missed the goal")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
