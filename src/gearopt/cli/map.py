"""``gearopt map DESIGN_OR_SIM_YAML --speeds A:B:N --pressures A:B:N --out DIR``: an operating
map, the simulator over a grid of speeds and pressure rises.

Every point is kept in ``points/`` as it finishes; ``--resume DIR`` continues a killed map
without re-running its finished points. Writes ``map.csv``, ``map.json``, ``geometry.npz`` and
``report.html`` (contour maps of volumetric efficiency, flow and pressure ripple, peak chamber
pressure, shaft torque and bearing load).
"""

from __future__ import annotations

import sys
from pathlib import Path



def add_parser(subparsers):
    p = subparsers.add_parser(
        "map", help="operating map: the simulator over speeds x pressure rises",
        description="Simulate a pump over a grid of speeds and pressure rises (every point in "
                    "parallel, kept as it finishes, resumable) and write map.csv and report.html.")
    p.add_argument("design", metavar="DESIGN_OR_SIM_YAML",
                   help="shipped design name, design YAML, or simulation YAML")
    p.add_argument("--speeds", required=True, metavar="A:B:N",
                   help="speeds [rpm]: N values from A to B, or a comma list")
    p.add_argument("--pressures", required=True, metavar="A:B:N",
                   help="pressure rises [bar]: N values from A to B, or a comma list")
    p.add_argument("--circuit", metavar="VT|RT", help="VT (default) or RT")
    p.add_argument("--steps", type=int, metavar="N", help="angular steps per revolution")
    p.add_argument("--grooves", metavar="NAME|FILE.yaml", help="relief grooves (as gearopt simulate)")
    p.add_argument("--max-revolutions", type=int, metavar="K",
                   help="revolution limit per point (default the file's, 40)")
    p.add_argument("--micromotion", action="store_true", default=None,
                   help="move the gears on their journal bearings (mechanics.micromotion)")
    p.add_argument("--casing", metavar="CASING.npz",
                   help="a worn casing (the casing.npz of a wear run; needs --micromotion)")
    p.add_argument("--n-jobs", type=int, default=2, metavar="J", help="processes (default 2)")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT|local",
                   help="run the points on a Dask cluster instead of local processes")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    where = p.add_mutually_exclusive_group(required=True)
    where.add_argument("--out", metavar="DIR", help="a new (or empty) folder")
    where.add_argument("--resume", metavar="DIR", help="continue the map in DIR")
    p.set_defaults(func=run)
    return p


def run(args):
    import json

    from gearopt.services.opmap import fmt_eta, parse_grid, run_map
    from gearopt.services.simulate import prepare_input

    speeds = parse_grid(args.speeds, "--speeds", 1e-6, 1e5)
    pressures = parse_grid(args.pressures, "--pressures", 0.0, 5000.0)
    values = {"circuit": args.circuit, "steps": args.steps, "grooves": args.grooves,
              "max_revolutions": args.max_revolutions, "micromotion": args.micromotion,
              "casing": args.casing and str(Path(args.casing).resolve())}
    prep = prepare_input(args.design, values)
    execution = None
    if args.scheduler is not None:
        from types import SimpleNamespace

        # run_map checks the scheduler and --n-jobs before it makes the folder
        execution = SimpleNamespace(backend="dask", scheduler=args.scheduler, workers=args.n_jobs)

    def progress(k, n, rec, eta):
        if not args.quiet:
            state = "ok" if rec["status"] == "ok" else f"failed: {rec['reason']}"
            print(f"map: point {k}/{n} ({rec['speed_rpm']:g} rpm, {rec['delta_p_bar']:g} bar) "
                  f"{rec['seconds']:.0f} s {state}; ETA {fmt_eta(eta)}", file=sys.stderr)

    out = args.resume or args.out
    _, info = run_map(prep, speeds, pressures, out, n_jobs=args.n_jobs, execution=execution,
                      resume=bool(args.resume), progress=progress)
    print(json.dumps({k: v for k, v in info.items() if k != "spec"}, indent=2))
    return 0
