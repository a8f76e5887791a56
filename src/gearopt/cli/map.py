"""``gearopt map DESIGN_OR_SIM_YAML --speeds A:B:N --pressures A:B:N --out DIR``: an operating
map, the simulator over a grid of speeds and pressure rises.

Every point is kept in ``points/`` as it finishes; ``--resume DIR`` continues a killed map
without re-running its finished points. Writes ``map.csv``, ``map.json``, ``geometry.npz`` and
``report.html`` (contour maps of volumetric efficiency, flow and pressure ripple, peak chamber
pressure, shaft torque and bearing load). Prints the volumetric efficiency over the grid (or
with ``--json`` map.json); progress is one line per finished point on stderr, with the time
elapsed and an estimate of the rest.
"""

from __future__ import annotations

from pathlib import Path


def add_parser(subparsers):
    """Add the ``map`` sub-command to an argparse ``subparsers`` object."""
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
    p.add_argument("--max-points", type=int, metavar="N",
                   help="allow a grid of up to N points (default 400: every point is a whole "
                        "simulation; the estimate of the time is printed before the start)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.add_argument("--json", action="store_true",
                   help="print map.json (counts and timings) instead of the grid summary")
    where = p.add_mutually_exclusive_group(required=True)
    where.add_argument("--out", metavar="DIR",
                       help="a new (or empty) folder for the map (never overwritten)")
    where.add_argument("--resume", metavar="DIR",
                       help="continue the map in DIR without re-running its finished points")
    p.set_defaults(func=run)
    return p


def run(args):
    """Run ``gearopt map``; returns the exit status (0)."""
    from gearopt.cli.summary import emit, map_lines, warn
    from gearopt.services.opmap import parse_grid, run_map
    from gearopt.services.simulate import grid_note, prepare_input
    from gearopt.storage.progress import LineLog

    speeds = parse_grid(args.speeds, "--speeds", 1e-6, 1e5)
    pressures = parse_grid(args.pressures, "--pressures", 0.0, 5000.0)
    values = {"circuit": args.circuit, "steps": args.steps, "grooves": args.grooves,
              "max_revolutions": args.max_revolutions, "micromotion": args.micromotion,
              "casing": args.casing and str(Path(args.casing).resolve())}
    prep = prepare_input(args.design, values, "map")
    # the grid warning waits for the first point: run_map checks the folder, the scheduler
    # and --n-jobs first, and an input error is one line
    pending = [grid_note(prep.steps, prep.teeth, prep.family)]
    execution = None
    if args.scheduler is not None:
        from types import SimpleNamespace

        # run_map checks the scheduler and --n-jobs before it makes the folder
        execution = SimpleNamespace(backend="dask", scheduler=args.scheduler, workers=args.n_jobs)
    log = LineLog("map")
    log.on = not args.quiet

    def warn_once():
        for note in filter(None, pending):
            warn(note)
        pending.clear()

    def progress(k, n, rec, eta):
        warn_once()
        state = "ok" if rec["status"] == "ok" else f"failed: {rec['reason']}"
        log.say(f"point {k}/{n} ({rec['speed_rpm']:g} rpm, {rec['delta_p_bar']:g} bar) "
                f"{state} in {rec['seconds']:.1f} s", eta)

    out = args.resume or args.out
    frame, info = run_map(prep, speeds, pressures, out, n_jobs=args.n_jobs,
                          execution=execution, resume=bool(args.resume), progress=progress,
                          max_points=args.max_points,
                          announce=lambda text: log.say(text, timed=False))
    warn_once()
    brief = {k: v for k, v in info.items() if k != "spec"}
    emit(map_lines(frame.to_dict("records"), brief, out), brief, args.json)
    return 0
