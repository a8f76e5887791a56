"""``gearopt profile``: argument parsing and printing."""

from __future__ import annotations

from gearopt.errors import InputError
from gearopt.inputs.profile import DEFAULT_STEPS, GENERATORS, MAX_STEPS, MIN_STEPS, PARTS


def add_parser(subparsers):
    """Add the ``profile`` sub-command to an argparse ``subparsers`` object."""
    p = subparsers.add_parser(
        "profile", help="write the gear or tooth outline (mm) as CSV or DXF",
        description="Write the transverse outline of a design in mm: CSV (x_mm, y_mm) or DXF "
                    "(LWPOLYLINE), chosen by the --out extension.")
    p.add_argument("design", help="design YAML or shipped name (gearopt designs)")
    p.add_argument("--generator", choices=GENERATORS, default="analytic",
                   help="analytic involute + fillet (default) or virtual cutting by the rack cutter")
    p.add_argument("--steps", type=int, default=DEFAULT_STEPS,
                   help=f"cutter positions of the cutting generator ({MIN_STEPS} .. {MAX_STEPS}, "
                        f"default {DEFAULT_STEPS})")
    p.add_argument("--part", choices=PARTS, default="gear",
                   help="whole gear (closed, default) or one tooth (open, half pitch to half pitch)")
    p.add_argument("--out", required=True, help="output file, .csv or .dxf")
    p.add_argument("--overwrite", action="store_true", help="replace an existing --out file")
    p.set_defaults(func=run)
    return p


def run(args):
    """Run ``gearopt profile``; returns the exit status (0).

    ``args`` has ``design``, ``out`` and optionally ``generator``, ``steps``, ``part``,
    ``overwrite`` (argparse Namespace).
    """
    import sys

    from gearopt.services.profile import write_profile

    generator = getattr(args, "generator", "analytic") or "analytic"
    steps = getattr(args, "steps", DEFAULT_STEPS)
    part = getattr(args, "part", "gear") or "gear"
    if not getattr(args, "out", None):
        raise InputError("profile: --out FILE (.csv or .dxf) is required")
    path, pts, closed = write_profile(args.design, args.out, generator=generator, steps=steps,
                                      part=part, overwrite=bool(getattr(args, "overwrite", False)))
    n = len(pts) - (1 if closed else 0)
    print(f"{part} outline ({generator}, {n} points, mm) -> {path}", file=sys.stderr)
    return 0
