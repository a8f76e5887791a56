"""Chamber model timing and flow error vs the analytical Bonacini flow (Ref 2 spur, Ref 1).

python benchmarks/bench_chambers.py [--jobs 2] [--steps 500 1000 3600]

Prints the seconds per design at each step count (the 1000-step Ref 2 spur dual-flank line is
the speed target, <= 20 s on 2 cores) and the relative errors of the numerical mean flow and
peak-to-peak (sampled and refined between samples, see
:attr:`gearmodel.kinematics.numerical.FlowResult.peak_to_peak_refined`) against
:func:`gearmodel.kinematics.analytic.mean_flow` / :func:`~gearmodel.kinematics.analytic.flow_peak_to_peak`
(single flank at the operating pitch radius ``a/2``).

python benchmarks/bench_chambers.py --table [--steps 1452] [--repeat 3] [--baseline REF]

Issue 29: the geometry table of Ref 2 spur (:func:`gearmodel.chambers.table.involute_table`,
one core) built by the pipeline before the chamber speed-up and by this tree. The baseline's
``src/`` (default ``ae308ce^``, the commit before the speed-up) is exported from git
(``git archive REF src``) into a temporary folder; each repeat runs one build there in a fresh
interpreter with ``PYTHONPATH=<tmp>/src`` (after a small warm-up build in the same process),
which prints its seconds and saves its table (:meth:`GeometryTable.save`), interleaved with the
same build in this process (after a warm-up). Printed: the best of ``--repeat`` of each, wall
and processor time (``time.process_time``: the machine's other jobs stretch the wall time of
either build, and not by the same factor), the ratios, and the largest difference between the
two tables of the arrays the golden-file test compares
(``tests/gearmodel/chambers/test_golden_table.py``: phi, variable volumes, kinematic flow,
displacement, volumes, openings), relative to each array's largest value.

Measured on the development machine (2 cores shared with other jobs, load 2-5 throughout),
``--repeat 3``, after the second round of issue 29, nine runs: the best ``baseline ae308ce^
5.49 s, this tree 0.93 s, ratio 5.94x (best of 3; processor time 5.28 s against 0.84 s,
6.30x); largest difference 1.7e-10 of the array's largest value (opening_LV1)`` at load
4.2-4.9, the others 4.3x-5.8x wall and 4.6x-6.1x processor time. On the quiet machine
(load 0.7-1.0, nothing else running): ``baseline ae308ce^ 6.20 s, this tree 1.08 s, ratio
5.72x`` (``--repeat 3``) and ``6.17 s against 1.13 s, 5.46x`` (``--repeat 5``), processor
time the same ratios. The tree's own processor time
ran from 0.84 s to 1.27 s as the other jobs came and went (the baseline's 5.3-6.5 s): its
one-second builds stretch more than the baseline's six-second ones (the caches the two cores
share, presumably). The round leaves every array of the saved
table (``GeometryTable.save``: volumes, openings, variable areas, outlines, force groups, ...)
bit for bit as it was; the 1.7e-10 are the located changes of neighbour of the openings
(bisected to 6e-10 module units, a last step that rounding turns the other way) where a DC's
openings are taken from its half-turn partner; the golden-file tolerance is 1e-9.
Where the tree's time goes (processor time, the best of 5 in one process, load 3-4, 0.89 s):
the deformed DCs clipped to the domain 0.26 s (about 240 chambers; nearly all of it the GEOS
difference with the gears, 1.1 ms a chamber, which falls back to GEOS's snapping noder: its
hairline parts count in the openings, so the overlay stays as it is), the step overlays and
Figure 57 openings 0.225 s, the sectors' leftover pieces 0.10 s (GEOS), the rest of the window
(segments, rings, the Rule 2 walk) 0.085 s, the force groups 0.064 s, the Rule 2 bisection
0.061 s (of it the clipping 0.042 s), ``ChamberGeometry.from_pair`` 0.029 s (the interlocking
phase, all scan phases in one overlay), the fixed port areas 0.020 s. The gain of the round:
the outlines that are clipped to a rectangle (the chambers' clipping, the sectors' other gear,
the lens of the port areas and of the drive-contact lag) are placed with only the vertices the
clip needs (:func:`gearmodel.chambers.polylines.placed_near_rect`, the same clipped polygons),
the interlocking phase scans and bisects in vectorized overlays, and the per-step sums of the
openings and force groups, the edges of the undeformed DCs and the force groups' DC outlines
are built in fewer, larger array operations.

The first round (ae308ce): ``baseline ae308ce^ 6.80 s, this tree 1.35 s, ratio 5.02x``
(processor time 6.65 s against 1.33 s, 4.99x, load 1.6-1.9; 4.1x-4.9x wall at load 4-6). The
session before it: ``baseline ae308ce^ 7.38 s, this tree 2.72 s, ratio 2.71x`` (load 6.5-7.5).
Before ae308ce the same table took 8.4 s in a fresh process and 8.0 s warm on a quieter machine
(``chamber_areas`` 7.3 s of it: 3.0 s evaluating every window phase, 3.5 s overlaying the
variable areas and openings step by step, 0.6 s bisecting the Rule 2 switches).
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from gearmodel.chambers.revolution import chamber_areas
from gearmodel.chambers.table import GeometryTable, involute_table
from gearmodel.data.design_files import load_design
from gearmodel.kinematics.analytic import flow_peak_to_peak, mean_flow
from gearmodel.kinematics.numerical import kinematic_flow, ripple_harmonic
from gearmodel.meshing.contact import dual_flank_pitch_radius
from gearmodel.profiles.involute import addendum_radius

# the baseline's src exported with git archive, as for the start-up time (this folder is on
# sys.path when the script runs)
from bench_startup import _export

CASES = [("ref2-spur", 31.79, True), ("ref2-spur", 32.01, False), ("ref1", 33.36, False)]
#: the commit before the chamber speed-up (ae308ce)
DEFAULT_BASELINE = "ae308ce^"
#: one table build in the baseline's interpreter: warm-up, timed build, seconds, saved table
BASELINE_BUILD = """
import os, sys, time
import gearmodel
assert gearmodel.__file__.startswith(os.environ["PYTHONPATH"]), gearmodel.__file__
from gearmodel.chambers.table import involute_table
from gearmodel.data.design_files import load_design
design, steps, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
p = load_design(design)
involute_table(p, n_steps=2 * p.teeth * 6, n_jobs=1)
t, c = time.perf_counter(), time.process_time()
table = involute_table(p, n_steps=steps, n_jobs=1)
print(time.perf_counter() - t, time.process_time() - c)
table.save(out)
"""


def _table_arrays(t):
    """The arrays of a geometry table that the golden-file test compares
    (``tests/gearmodel/chambers/test_golden_table.py``)."""
    out = {"phi": t.phi, "var_in": t.var_in, "var_out": t.var_out,
           "kinematic_flow": t.kinematic_flow, "displacement": np.array(t.displacement)}
    out.update({f"volume_{k}": v for k, v in t.volumes.items()})
    out.update({f"opening_{k}": v for k, v in t.openings.items()})
    return out


def _baseline_build(src, design, steps, out):
    """Seconds (wall, processor) of one table build by the baseline ``src`` (a fresh
    interpreter), table saved to ``out``."""
    env = {**os.environ, "PYTHONPATH": str(src)}
    run = subprocess.run([sys.executable, "-c", BASELINE_BUILD, design, str(steps), str(out)],
                         env=env, capture_output=True, text=True)
    if run.returncode:
        raise RuntimeError(f"the baseline build failed:\n{run.stderr}")
    wall, cpu = run.stdout.split()[-2:]
    return np.array([float(wall), float(cpu)])


def bench_table(steps, repeat, baseline=DEFAULT_BASELINE, design="ref2-spur"):
    """Seconds of the geometry table of ``design`` at ``steps`` steps on one core by the
    ``baseline`` commit's pipeline (fresh interpreters) and this tree's (this process),
    interleaved, best of ``repeat``; their ratio and the largest relative difference of the
    tables."""
    p = load_design(design)
    involute_table(p, n_steps=2 * p.teeth * 6, n_jobs=1)         # warm-up: imports, caches
    best = {"baseline": np.full(2, np.inf), "tree": np.full(2, np.inf)}
    with tempfile.TemporaryDirectory() as tmp:
        src = _export(baseline, Path(tmp))
        saved = Path(tmp) / "baseline-table.npz"
        for _ in range(repeat):
            best["baseline"] = np.minimum(best["baseline"],
                                          _baseline_build(src, design, steps, saved))
            t, c = time.perf_counter(), time.process_time()
            table = involute_table(p, n_steps=steps, n_jobs=1)
            best["tree"] = np.minimum(best["tree"], [time.perf_counter() - t,
                                                     time.process_time() - c])
        old = _table_arrays(GeometryTable.load(saved))
    new = _table_arrays(table)
    worst = max(((float(np.nanmax(np.abs(new[k] - old[k])))
                  / max(float(np.nanmax(np.abs(old[k]))), 1e-300), k) for k in old),
                default=(0.0, ""))
    (bw, bc), (tw, tc) = best["baseline"], best["tree"]
    print(f"{design} table, {steps} steps, 1 core: baseline {baseline} {bw:.2f} s, "
          f"this tree {tw:.2f} s, ratio {bw / tw:.2f}x (best of {repeat}; processor time "
          f"{bc:.2f} s against {tc:.2f} s, {bc / tc:.2f}x); largest difference "
          f"{worst[0]:.1e} of the array's largest value ({worst[1]})", flush=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--steps", type=int, nargs="*", default=None)
    ap.add_argument("--table", action="store_true",
                    help="time the Ref 2 spur geometry table, baseline commit vs this tree")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--baseline", default=DEFAULT_BASELINE,
                    help="git ref of the baseline pipeline (--table)")
    args = ap.parse_args()
    if args.table:
        for n in args.steps or [1452]:
            bench_table(n, args.repeat, args.baseline)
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
