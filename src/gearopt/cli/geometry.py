"""``gearopt geometry DESIGN --out DIR``: the displacement-chamber model (Chapter 3) and the
numerical kinematic flow (Section 4.1) of a design, into a new folder (``geometry.npz``,
``flow.csv``, ``summary.json``, ``geometry.html``); prints a short summary, or with
``--json`` summary.json."""

from __future__ import annotations


def add_parser(subparsers):
    """Add the ``geometry`` sub-command to an argparse ``subparsers`` object."""
    p = subparsers.add_parser(
        "geometry", help="displacement-chamber geometry and kinematic flow (Chapter 3)",
        description="Run the displacement-chamber model of Chapter 3 for a design at its centre "
                    "distance in the casing and the numerical kinematic flow of Section 4.1, "
                    "and write geometry.npz (reusable by gearopt simulate --geometry), "
                    "flow.csv, summary.json and geometry.html into a new folder.")
    p.add_argument("design", help="design YAML or shipped name (gearopt designs)")
    p.add_argument("--steps", type=int, default=1000, metavar="N",
                   help="angular steps per revolution (default 1000)")
    p.add_argument("--center-distance-mm", type=float, default=None, metavar="A",
                   help="operating centre distance [mm] (default the design's, else dual flank)")
    p.add_argument("--casing-radius-mm", type=float, default=None, metavar="R",
                   help="casing radius [mm] (default the tip radius plus Ref 2's radial gap)")
    p.add_argument("--n-jobs", type=int, default=2, metavar="J",
                   help="processes for the chamber model (default 2)")
    p.add_argument("--out", required=True, metavar="DIR",
                   help="a new (or empty) folder for the results (never overwritten)")
    p.add_argument("--json", action="store_true",
                   help="print summary.json instead of the short summary")
    p.set_defaults(func=run)
    return p


def run(args):
    """Run ``gearopt geometry``: the chamber model into a new folder; prints its summary."""
    from gearopt.cli.summary import emit, geometry_lines
    from gearopt.services.geometry import run_geometry

    summary = run_geometry(args.design, args.out, steps=args.steps,
                           center_distance_mm=args.center_distance_mm,
                           casing_radius_mm=args.casing_radius_mm, n_jobs=args.n_jobs)
    emit(geometry_lines(summary, args.out), summary, getattr(args, "json", False))
    return 0
