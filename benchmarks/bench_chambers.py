"""Chamber model timing and flow error vs the analytical Bonacini flow (Ref 2 spur, Ref 1).

python benchmarks/bench_chambers.py [--jobs 2] [--steps 500 1000 3600]

Prints the seconds per design at each step count (the 1000-step Ref 2 spur dual-flank line is
the speed target, <= 20 s on 2 cores) and the relative errors of the numerical mean flow and
peak-to-peak (sampled and refined between samples, see
:attr:`gearmodel.kinematics.numerical.FlowResult.peak_to_peak_refined`) against
:func:`gearmodel.kinematics.analytic.mean_flow` / :func:`~gearmodel.kinematics.analytic.flow_peak_to_peak`
(single flank at the operating pitch radius ``a/2``).

python benchmarks/bench_chambers.py --table [--steps 1452] [--repeat 3]

Issue 29: the geometry table of Ref 2 spur (:func:`gearmodel.chambers.table.involute_table`,
one core) with today's pipeline (``method="reference"``: :mod:`gearmodel.chambers.reference`,
the chamber model, force groups and outline packing as they were) and the fast one,
interleaved in one process (best of ``--repeat`` after a warm-up), the ratio, and the largest
difference of the table's variable volumes, volumes, rates, openings, relabel, hydraulic
diameters, force groups and tip profile (relative to each array's largest value, as the
golden-file test compares them).

Measured on the development machine (2 cores shared with other jobs, load 3.5, so both
numbers are inflated alike): ``ref2-spur table, 1452 steps, 1 core: reference 5.47 s, fast
2.14 s, ratio 2.56x (best of 3); largest difference 1.1e-11 of the array's largest value
(kinematic_flow)``. Before the change the same table took 8.4 s in a fresh process and 8.0 s
warm on a quieter machine (``chamber_areas`` 7.3 s of it: 3.0 s evaluating every window
phase, 3.5 s overlaying the variable areas and openings step by step, 0.6 s bisecting the
Rule 2 switches); the original code run in separate processes alongside took 5.8-6.9 s
against 2.3-2.9 s for the new one.
"""
import argparse
import time

import numpy as np

from gearmodel.chambers.revolution import chamber_areas
from gearmodel.chambers.table import involute_table
from gearmodel.data.design_files import load_design
from gearmodel.kinematics.analytic import flow_peak_to_peak, mean_flow
from gearmodel.kinematics.numerical import kinematic_flow, ripple_harmonic
from gearmodel.meshing.contact import dual_flank_pitch_radius
from gearmodel.profiles.involute import addendum_radius

CASES = [("ref2-spur", 31.79, True), ("ref2-spur", 32.01, False), ("ref1", 33.36, False)]


def _table_arrays(t):
    """The arrays of a geometry table that the golden-file test compares, and a few more."""
    out = {"var_in": t.var_in, "var_out": t.var_out, "kinematic_flow": t.kinematic_flow,
           "tip1": t.tip1, "tip2": t.tip2}
    for group in ("volumes", "rates", "openings", "relabel", "hydraulic", "forces",
                  "tip_profile"):
        out.update({f"{group}.{k}": np.asarray(v, dtype=float)
                    for k, v in getattr(t, group).items()})
    return out


def bench_table(steps, repeat, design="ref2-spur"):
    """Seconds of the geometry table of ``design`` at ``steps`` steps on one core with the
    reference and the fast chamber pipeline (interleaved, best of ``repeat``), their ratio
    and the largest relative difference of the tables."""
    p = load_design(design)
    for method in ("reference", "fast"):                   # warm-up: imports, caches
        involute_table(p, n_steps=2 * p.teeth * 6, n_jobs=1, method=method)
    best = {"reference": np.inf, "fast": np.inf}
    tables = {}
    for _ in range(repeat):
        for method in ("reference", "fast"):
            t = time.perf_counter()
            tables[method] = involute_table(p, n_steps=steps, n_jobs=1, method=method)
            best[method] = min(best[method], time.perf_counter() - t)
    ref, new = _table_arrays(tables["reference"]), _table_arrays(tables["fast"])
    worst = max(((float(np.nanmax(np.abs(new[k] - ref[k])))
                  / max(float(np.nanmax(np.abs(ref[k]))), 1e-300), k) for k in ref),
                default=(0.0, ""))
    print(f"{design} table, {steps} steps, 1 core: reference {best['reference']:.2f} s, "
          f"fast {best['fast']:.2f} s, ratio {best['reference'] / best['fast']:.2f}x "
          f"(best of {repeat}); largest difference {worst[0]:.1e} of the array's largest "
          f"value ({worst[1]})", flush=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--steps", type=int, nargs="*", default=None)
    ap.add_argument("--table", action="store_true",
                    help="time the Ref 2 spur geometry table, reference vs fast pipeline")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    if args.table:
        for n in args.steps or [1452]:
            bench_table(n, args.repeat)
        return
    args.steps = args.steps or [500, 1000, 3600]
    for name, a_mm, dual in CASES:
        p = load_design(name)
        a = a_mm / (p.module * 1e3)
        ra = float(addendum_radius(p.teeth, p.profile_shift, p.addendum))
        rw = (float(dual_flank_pitch_radius(p.teeth, p.profile_shift, p.alpha_d, p.alpha_c)[0])
              if dual else a / 2)
        qa = mean_flow(ra, rw, p.alpha_d, p.alpha_c, dual)
        pa = flow_peak_to_peak(p.alpha_d, p.alpha_c, dual)
        for n in args.steps:
            t = time.perf_counter()
            r = chamber_areas(p, n_steps=n, center_distance=a, n_jobs=args.jobs)
            el = time.perf_counter() - t
            f = kinematic_flow(r)
            print(f"{name} a={a_mm} mm {'dual' if dual else 'single'} steps={n}: "
                  f"{el:.1f} s/design, mean err {f.mean / qa - 1:+.2e}, "
                  f"p2p err {f.peak_to_peak / pa - 1:+.2e} "
                  f"(refined {f.peak_to_peak_refined / pa - 1:+.2e}), "
                  f"harmonic {ripple_harmonic(f.q_out)}, Rule5 {r.conservation_error:.1e}",
                  flush=True)


if __name__ == "__main__":
    main()
