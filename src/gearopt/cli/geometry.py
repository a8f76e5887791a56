"""``gearopt geometry``: argument parsing and printing."""

from __future__ import annotations

import json


def add_parser(subparsers):
    p = subparsers.add_parser("geometry", help="displacement-chamber geometry and kinematic flow")
    p.add_argument("design")
    p.add_argument("--steps", type=int, default=1000, help="angular steps per revolution")
    p.add_argument("--center-distance-mm", type=float, default=None)
    p.add_argument("--casing-radius-mm", type=float, default=None)
    p.add_argument("--n-jobs", type=int, default=2)
    p.add_argument("--out", required=True, help="a new (or empty) folder")
    p.set_defaults(func=run)
    return p


def run(args):
    """Run ``gearopt geometry``: the chamber model into a new folder; prints summary.json."""
    from gearopt.services.geometry import run_geometry

    summary = run_geometry(args.design, args.out, steps=args.steps,
                           center_distance_mm=args.center_distance_mm,
                           casing_radius_mm=args.casing_radius_mm, n_jobs=args.n_jobs)
    print(json.dumps(summary, indent=2))
    return 0
