"""Chamber model timing and flow error vs the analytical Bonacini flow (Ref 2 spur, Ref 1).

python benchmarks/bench_chambers.py [--jobs 2] [--steps 500 1000 3600]

Prints the seconds per design at each step count (the 1000-step Ref 2 spur dual-flank line is
the speed target, <= 20 s on 2 cores) and the relative errors of the numerical mean flow and
peak-to-peak (sampled and refined between samples, see
:attr:`gearmodel.kinematics.numerical.FlowResult.peak_to_peak_refined`) against
:func:`gearmodel.kinematics.analytic.mean_flow` / :func:`~gearmodel.kinematics.analytic.flow_peak_to_peak`
(single flank at the operating pitch radius ``a/2``).
"""
import argparse
import time

from gearmodel.chambers.revolution import chamber_areas
from gearmodel.data.design_files import load_design
from gearmodel.kinematics.analytic import flow_peak_to_peak, mean_flow
from gearmodel.kinematics.numerical import kinematic_flow, ripple_harmonic
from gearmodel.meshing.contact import dual_flank_pitch_radius
from gearmodel.profiles.involute import addendum_radius

CASES = [("ref2-spur", 31.79, True), ("ref2-spur", 32.01, False), ("ref1", 33.36, False)]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--steps", type=int, nargs="*", default=[500, 1000, 3600])
    args = ap.parse_args()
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
