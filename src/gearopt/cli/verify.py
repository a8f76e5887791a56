"""``gearopt verify RUN_DIR [options]``: simulate the picks of a kinematic campaign.

The selected designs (or the global front with ``--front``) of a ``gearopt run`` folder are
sized to a common displacement, given Section 4.4 grooves (by default with Section 4.4.1's
1 deg porting overlap, the practical layout; ``--grooves section4.4`` for the exact eta = 0
placement) and simulated at the operating
points (every combination of ``--speed-rpm``, ``--delta-p-bar`` and ``--circuit``, each a
comma list). Writes ``verified.csv`` (one row per design and operating point; a design the
simulator cannot run is a row with its reason) and rebuilds ``report.html`` with a ranking.
The printed summary puts each design's tip-width bound TW (``tip_width_min``), tip width
w_tip/m (``tip_width``, module units) and in mm beside its simulated volumetric efficiency and
flow-ripple RMS and peak-to-peak (at most 20 rows; ``--json`` prints every row as JSON).
Progress is one line per design on stderr, with the time elapsed and an estimate of the rest.
"""

from __future__ import annotations


from gearopt.errors import InputError


#: the rows of verified.csv the summary prints
MAX_ROWS = 20


def add_parser(subparsers):
    """Add the ``verify`` sub-command to an argparse ``subparsers`` object."""
    p = subparsers.add_parser(
        "verify", help="simulate the picks of a kinematic campaign run",
        description="Simulate the selected designs (or the global front) of a run folder with "
                    "Section 4.4 grooves (default with a 1 deg porting overlap) and write "
                    "verified.csv; the report ranks them.")
    p.add_argument("run_dir", metavar="RUN_DIR", help="a gearopt run folder")
    p.add_argument("--speed-rpm", default="2000", metavar="S[,S..]", help="speeds [rpm] (default 2000)")
    p.add_argument("--delta-p-bar", default="200", metavar="P[,P..]",
                   help="pressure rises [bar] (default 200)")
    p.add_argument("--circuit", default="VT", metavar="VT|RT[,..]", help="circuits (default VT)")
    p.add_argument("--front", action="store_true", help="the whole global front, not the picks")
    p.add_argument("--displacement-cc", type=float, default=20.0, metavar="V",
                   help="size every design to this displacement [cm^3/rev] (default 20)")
    p.add_argument("--width-modules", type=float, default=10.0, metavar="K",
                   help="face width in modules (default 10)")
    p.add_argument("--module-mm", type=float, metavar="M", help="a fixed module instead")
    p.add_argument("--width-mm", type=float, metavar="B", help="with --module-mm: the face width")
    p.add_argument("--steps", type=int, metavar="N", help="angular steps per revolution, rounded up to a multiple of 2N per design "
                        "(default the simulator's)")
    p.add_argument("--max-revolutions", type=int, metavar="K", help="revolution limit (default 40)")
    p.add_argument("--n-jobs", type=int, default=2, metavar="J", help="processes (default 2)")
    p.add_argument("--grooves", default="section4.4-overlap",
                   choices=("section4.4-overlap", "section4.4", "none"),
                   help="relief grooves made for each design: Section 4.4 at maximum delivery "
                        "with Section 4.4.1's 1 deg porting overlap (default), the exact "
                        "eta = 0 placement, or none")
    p.add_argument("--out", metavar="FILE.csv", help="default RUN_DIR/verified.csv")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.add_argument("--json", action="store_true",
                   help="print every row of verified.csv as JSON instead of the table")
    p.set_defaults(func=run)
    return p


def _values(text, option, cast, low=None, high=None):
    out = []
    for item in str(text).split(","):
        item = item.strip()
        try:
            v = cast(item)
        except ValueError:
            raise InputError(f"verify: {option} {item!r}: not a number") from None
        if low is not None and not (low <= v <= high):
            raise InputError(f"verify: {option} {v:g}: allowed [{low:g}, {high:g}]")
        out.append(v)
    return out


def run(args):
    """Run ``gearopt verify``; returns the exit status (0)."""
    from gearopt.services.verify import verify_run
    from gearopt.storage.progress import LineLog

    for opt, v, lo in (("--displacement-cc", args.displacement_cc, 0.0),
                       ("--width-modules", args.width_modules, 0.0)):
        if not v > lo:
            raise InputError(f"verify: {opt} {v:g}: allowed > 0")
    speeds = _values(args.speed_rpm, "--speed-rpm", float, 1e-6, 1e5)
    dps = _values(args.delta_p_bar, "--delta-p-bar", float, 0.0, 5000.0)
    circuits = [c.upper() for c in _values(args.circuit, "--circuit", str)]
    bad = [c for c in circuits if c not in ("VT", "RT")]
    if bad:
        raise InputError(f"verify: --circuit {bad[0]}: allowed VT or RT")
    ops = [(s, p, c) for s in speeds for p in dps for c in circuits]
    sizing = ({"module_mm": args.module_mm, "width_mm": args.width_mm}
              if args.module_mm is not None else
              {"displacement_cc": args.displacement_cc, "width_modules": args.width_modules})

    log = LineLog("verify")
    log.on = not args.quiet
    warned = [args.steps is None]

    def progress(k, n, rows, eta):
        if not warned[0]:                   # the input checks have passed by now
            warned[0] = True
            _grid_warning(args)
        bad = [r["reason"] for r in rows if r["status"] != "ok"]
        log.say(f"design {k}/{n} done ({len(rows)} points"
                + (f", failed: {bad[0]}" if bad else "") + ")", eta)

    frame = verify_run(args.run_dir, ops, front=args.front, sizing=sizing, steps=args.steps,
                       max_revolutions=args.max_revolutions, n_jobs=args.n_jobs, out=args.out,
                       progress=progress, grooves=args.grooves)
    _print(frame, args)
    return 0


def _grid_warning(args):
    """The grid warning of ``--steps``, once the run is under way (after the input checks)."""
    from gearopt.cli.summary import warn
    from gearopt.services.simulate import grid_note
    from gearopt.services.verify import design_steps, load_picks

    _, picks = load_picks(args.run_dir, args.front)
    for z in sorted({int(t) for t in picks["teeth"]}):
        note = grid_note(design_steps(args.steps, z), z)
        if note:
            warn(f"z = {z}: {note}")
            return


def _print(frame, args):
    """The table of the designs and points (or every row as JSON with ``--json``)."""
    import json

    if args.json:
        print(json.dumps(json.loads(frame.to_json(orient="records")), indent=2))
        return
    cols = [c for c in ("teeth", "tip_width_min", "tip_width", "tip_width_mm", "speed_rpm",
                        "delta_p_bar", "circuit", "status", "volumetric_efficiency",
                        "flow_ripple_rms_lpm", "flow_ripple_p2p_lpm", "reason")
            if c in frame.columns]
    print(frame[cols].head(MAX_ROWS).to_string(index=False))
    out = args.out or f"{args.run_dir}/verified.csv"
    more = f"{len(frame) - MAX_ROWS} more rows; " if len(frame) > MAX_ROWS else ""
    print(f"-> {out} ({more}every column), report.html ranks them")
