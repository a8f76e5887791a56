"""``gearopt ripple DESIGN_OR_SIM_YAML [options] --out DIR``: the ripple-source model (Chapter 7).

The kinematic source S1 through the linearized load and the closed-form pressurization source
S2 of a design or simulation file (:mod:`gearopt.services.ripple`), in a few seconds without a
full simulation. ``--validate`` runs the full simulation and its ``dp = 0`` kinematic solution
beside the model (superposition error, fitted ``R1``); ``--impedance`` the numerical impedance
study of Section 7.3.3 (configurations C1-C4, twelve simulations).

Into a new (or empty) folder, every file written atomically: ``summary.json`` (every number;
``--json`` prints it without the Figure 195 curves, otherwise a summary of at most 25 lines),
``harmonics.csv``, ``series.parquet`` and ``report.html``.
"""

from __future__ import annotations


def add_parser(subparsers):
    """Add the ``ripple`` sub-command to an argparse ``subparsers`` object."""
    p = subparsers.add_parser(
        "ripple", help="ripple-source model: kinematic and pressurization sources (Chapter 7)",
        description="Delivered flow ripple as the kinematic source S1 through the load plus "
                    "the pressurization source S2 (Chapter 7), without a full simulation; "
                    "--validate and --impedance run the simulator beside it.")
    p.add_argument("design", metavar="DESIGN_OR_SIM_YAML",
                   help="shipped design name, design YAML, or simulation YAML")
    p.add_argument("--speed-rpm", type=float, metavar="S", help="shaft speed [rpm] (default 2000)")
    p.add_argument("--delta-p-bar", type=float, metavar="P", help="pressure rise [bar] (default 200)")
    p.add_argument("--circuit", metavar="VT|RT", help="VT (default) or RT")
    p.add_argument("--grooves", metavar="NAME|FILE.yaml", help="relief grooves (as gearopt simulate)")
    p.add_argument("--steps", type=int, metavar="N",
                   help="angular steps of the simulations (--validate, --impedance)")
    p.add_argument("--s2", choices=("orifice", "linear"), default="orifice",
                   help="S2 of the total: orifice pressurization through the opening "
                        "(default) or the linear single DC of Eqs 282-285")
    p.add_argument("--validate", action="store_true",
                   help="run the full simulation and its dp = 0 kinematic solution beside it")
    p.add_argument("--impedance", action="store_true",
                   help="numerical impedance of S2 for the configurations C1-C4 (Section 7.3.3)")
    p.add_argument("--n-jobs", type=int, default=2, metavar="J", help="processes (default 2)")
    p.add_argument("--out", required=True, metavar="DIR",
                   help="a new (or empty) folder for the results (never overwritten)")
    p.add_argument("--json", action="store_true",
                   help="print summary.json (without the Figure 195 curves) instead of the "
                        "short summary")
    p.set_defaults(func=run)
    return p


def run(args):
    """Run ``gearopt ripple``; returns the exit status (0)."""
    from gearmodel.data.validation import json_ready
    from gearopt.cli.summary import emit, ripple_lines, warn
    from gearopt.services.ripple import run_ripple, write_ripple_folder
    from gearopt.services.simulate import grid_note, prepare_input
    from gearopt.storage.atomic import check_out

    out = check_out(args.out, "ripple")
    values = {"speed_rpm": args.speed_rpm, "delta_p_bar": args.delta_p_bar,
              "circuit": args.circuit, "grooves": args.grooves, "steps": args.steps}
    prep = prepare_input(args.design, values, "ripple")
    for note in prep.warnings:
        warn(note, "note")
    if args.validate or args.impedance:             # the simulations run on prep's grid
        coarse = grid_note(prep.steps, prep.teeth, prep.family)
        if coarse:
            warn(coarse)
    summary, series, harm, study = run_ripple(prep, validate=args.validate,
                                              impedance=args.impedance, s2_form=args.s2,
                                              out=out, n_jobs=args.n_jobs)
    write_ripple_folder(out, summary, series, harm, study)
    brief = {k: v for k, v in json_ready(summary).items() if k != "figure195"}
    emit(ripple_lines(brief, out), brief, args.json)
    return 0
