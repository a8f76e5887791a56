"""Seconds per groove-campaign candidate against a cold ``gearopt
simulate`` of the same case.

python benchmarks/bench_grooves.py [CAMPAIGN.yaml] [--candidates 2] [--kernels]

Case: ``campaigns/grooves_gear1.yaml`` unless given. The baseline, in the same process, is
what a candidate would cost without the campaign's machinery: the simulation file with the
candidate's grooves, its chamber table built and the simulator started from the default
pressure field (``gearopt simulate``). A candidate reuses the campaign's tables (search and
check grids, built once), recomputes only its groove openings and starts from the baseline's
periodic state on the search grid. Prints both and their ratio.

``--kernels`` evaluates the same candidates with the simulator's numpy model
(``solver.kernel: numpy``, the code before the compiled kernels) and its compiled kernels,
one after the other in this process, and prints the seconds per candidate of each and their
ratio. Measured (``grooves_gear1.yaml``, 728-step search grid, warm start, two candidates, a
loaded machine): 57.7 s per candidate with the numpy model, 2.7 s compiled (21x), the flow
ripple RMS of each candidate the same to 2e-4 of its value.
"""
import argparse
import dataclasses
import tempfile
import time
from pathlib import Path

import numpy as np

from gearopt.campaign.grooves import preparations, with_steps
from gearopt.inputs.campaign import load_campaign
from gearopt.inputs.grooves import simulation_path
from gearopt.services import grooves as sg
from gearopt.services.simulate import build_table


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("campaign", nargs="?", default="campaigns/grooves_gear1.yaml")
    ap.add_argument("--candidates", type=int, default=2)
    ap.add_argument("--kernels", action="store_true")
    args = ap.parse_args()
    c = load_campaign(args.campaign)
    base, points = preparations(c, simulation_path(c, args.campaign))
    from gearmodel.grooves.space import GrooveSpace

    layout0 = base.layout
    # cold: table + simulation from the default field, as `gearopt simulate` runs it
    t0 = time.perf_counter()
    full = build_table(base)
    cold_table = time.perf_counter() - t0
    m, _ = sg.simulate_point(base, full, sg.openings_of(full, layout0))
    cold = time.perf_counter() - t0
    print(f"cold gearopt simulate ({base.steps} steps): {cold:.1f} s (table {cold_table:.1f} s, "
          f"{m['revolutions']} revolutions, RMS {m['flow_ripple_rms_lpm']:.4f} L/min)")
    # the campaign's one-off set-up: search table and the baseline's periodic state
    t0 = time.perf_counter()
    sprep = with_steps(points[0], c.search.steps)
    search = build_table(sprep) if sprep.steps != base.steps else full
    _, res = sg.simulate_point(sprep, search, sg.openings_of(search, layout0))
    setup = time.perf_counter() - t0
    space = GrooveSpace.for_pair(base.pair, search.opening_angle,
                                 center_distance=search.center_distance / base.pair.module,
                                 shaft_radius=base.leakage.shaft_radius,
                                 symmetry=c.variables.symmetry, faces=c.variables.faces,
                                 backflow=c.variables.backflow, notch=c.variables.notch)
    ctx = sg.GrooveContext(space=space, points=[sg.search_options(sprep, c.search)],
                           table=search, check_table=full, warm=[res.final_state],
                           module_mm=base.pair.module * 1e3)
    x0, _ = space.point_of(layout0)
    kernels = ("numpy", "compiled") if args.kernels else (None,)
    per = {}
    for kernel in kernels:
        if kernel is not None:
            for p in ctx.points:
                p.options = dataclasses.replace(p.options, kernel=kernel)
        per[kernel] = candidates(ctx, space, x0, args.candidates, kernel or "")
        print(f"campaign set-up (once): {setup:.1f} s; per candidate{' ' + kernel if kernel else ''}"
              f": {per[kernel]:.1f} s ({sprep.steps} steps, warm start)")
    if args.kernels:
        print(f"compiled / numpy kernel: {per['numpy'] / per['compiled']:.1f}x faster per "
              "candidate")
    per = per[kernels[-1]]
    print(f"ratio candidate / cold simulate: {per / cold:.2f}")


def candidates(ctx, space, x0, n, label):
    """Mean seconds of ``n`` candidates around ``x0`` (the same ones for every kernel)."""
    rng = np.random.default_rng(1)
    secs = []
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(n):
            x = np.clip(x0 + 0.05 * (space.upper - space.lower) * rng.standard_normal(x0.size),
                        space.lower, space.upper)
            rec = sg.evaluate_candidate(ctx, x, Path(tmp) / f"{k}.json", "bench", 0)
            secs.append(rec["seconds"])
            pt = rec["points"][0] if rec["points"] else {}
            print(f"candidate {k}{' ' + label if label else ''}: {rec['seconds']:.1f} s, "
                  f"{rec['status']}, {pt.get('revolutions')} revolutions, RMS "
                  f"{pt.get('flow_ripple_rms_lpm')}")
    return float(np.mean(secs))


if __name__ == "__main__":
    main()
