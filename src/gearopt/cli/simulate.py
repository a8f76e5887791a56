"""``gearopt simulate DESIGN_OR_SIM_YAML [options] --out DIR``: the lumped simulator (Chapter 5).

``DESIGN_OR_SIM_YAML`` is a shipped design name (``gearopt designs``), a design YAML, or a
simulation YAML (a mapping with a top-level ``design:`` key, see
:mod:`gearopt.inputs.simulation`); the options override the file's values. The chamber model
(Chapter 3) builds the geometry table unless ``--geometry`` gives a saved one (a
``geometry.npz`` of an earlier ``gearopt simulate`` or ``gearopt geometry``), then
:func:`gearmodel.simulation.solver.simulate` runs revolutions to the periodic steady state.

Into a new (or empty) folder, every file written atomically, nothing overwritten:
``geometry.npz`` (the table used), ``timeseries.parquet`` (the last revolution: SI columns of
:meth:`SimulationResult.to_frame` plus ``phi_deg``, ``*_lpm`` and ``*_bar`` columns),
``summary.json`` (printed to stdout too), ``history.csv`` (per revolution),
``simulation.yaml`` (the fully resolved input: ``gearopt simulate DIR/simulation.yaml`` repeats
the run) and ``report.html``. Progress per revolution goes to stderr when it is a terminal.

Wiring (cli.py): ``simulate_cmd.add_parser(sub)``; the parser sets ``func=run``.
"""

from __future__ import annotations

import json
import math
import sys

from gearmodel.units import LPM_PER_M3S as LPM


def add_parser(subparsers):
    """Add the ``simulate`` sub-command to an argparse ``subparsers`` object."""
    p = subparsers.add_parser(
        "simulate", help="lumped-parameter pressure and flow simulation (Chapter 5)",
        description="Simulate a pump at an operating point to its periodic steady state and "
                    "write geometry.npz, timeseries.parquet, summary.json, history.csv, "
                    "simulation.yaml and report.html into a new folder. Defaults: 2000 rpm, "
                    "200 bar, inlet 1 bar, VT, iso-vg46-table11, leakage on, Section 4.4 "
                    "relief grooves (involute pumps).")
    p.add_argument("design", metavar="DESIGN_OR_SIM_YAML",
                   help="shipped design name, design YAML, or simulation YAML (top-level "
                        "'design:' key)")
    p.add_argument("--speed-rpm", type=float, metavar="S", help="shaft speed [rpm] (default 2000)")
    p.add_argument("--delta-p-bar", type=float, metavar="P", help="pressure rise [bar] (default 200)")
    p.add_argument("--inlet-bar", type=float, metavar="B", help="inlet pressure [bar abs] (default 1)")
    p.add_argument("--circuit", metavar="VT|RT", help="VT (volume termination, default) or RT (restriction)")
    p.add_argument("--center-distance-mm", type=float, metavar="A",
                   help="operating centre distance [mm] (involute; default the design's)")
    p.add_argument("--casing-radius-mm", type=float, metavar="R", help="casing radius [mm]")
    p.add_argument("--steps", type=int, metavar="N",
                   help="angular steps per revolution, a multiple of 2N (default: at least 1440 for "
                        "involute pumps, 720 for CCHGP)")
    p.add_argument("--grooves", metavar="NAME|none|FILE.yaml",
                   help="relief grooves: section4.4 (involute default), none, a shipped "
                        "layout, or a groove-layout file (kind: section4.4 with eta1, eta2, "
                        "overlap_deg; figure212; polygons)")
    p.add_argument("--no-leakage", action="store_true", help="remove RL, LL and DL")
    p.add_argument("--fluid", metavar="NAME", help="iso-vg46-table11 (default), iso-vg46-50c, stiff")
    p.add_argument("--geometry", metavar="GEOMETRY.npz",
                   help="reuse a saved geometry table instead of running the chamber model")
    p.add_argument("--max-revolutions", type=int, metavar="K", help="revolution limit (default 40)")
    p.add_argument("--micromotion", action="store_true", default=None,
                   help="move the gears on their journal bearings (mechanics.micromotion)")
    p.add_argument("--casing", metavar="CASING.npz",
                   help="a worn casing (the casing.npz of a wear run; needs --micromotion)")
    p.add_argument("--lateral", choices=("fixed", "reynolds"),
                   help="lateral gaps: fixed-height LL/DL connections (default) or the four "
                        "Reynolds films (lateral.model)")
    p.add_argument("--n-jobs", type=int, default=2, metavar="J", help="processes for the chamber model (default 2)")
    p.add_argument("--out", required=True, metavar="DIR", help="a new (or empty) folder")
    p.set_defaults(func=run)
    return p


def prepare_from_args(args):
    """``(Prepared, table or None)`` from the parsed command line."""
    from gearopt.services.simulate import OVERRIDES, prepare_with_options

    values = {k: getattr(args, k, None) for k in OVERRIDES}
    values["no_leakage"] = getattr(args, "no_leakage", False)
    return prepare_with_options(args.design, values, getattr(args, "geometry", None))


# ----------------------------------------------------------------------------------------
# progress
# ----------------------------------------------------------------------------------------
class _Progress:
    """A rich bar over the revolutions on stderr; silent when stderr is not a terminal."""

    def __init__(self, total, enabled=None):
        self.enabled = sys.stderr.isatty() if enabled is None else enabled
        self.total = total
        self._p = None

    def __enter__(self):
        if self.enabled:
            from rich.console import Console
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                Progress,
                TextColumn,
                TimeElapsedColumn,
            )

            self._p = Progress(TextColumn("{task.description}"), BarColumn(),
                               MofNCompleteColumn(), TextColumn("{task.fields[info]}"),
                               TimeElapsedColumn(), console=Console(file=sys.stderr),
                               transient=False)
            self._p.start()
            self._task = self._p.add_task("revolutions", total=self.total, info="")
        return self

    def note(self, text):
        if self.enabled:
            self._p.console.print(text)

    def __call__(self, entry):
        if not self.enabled:
            return
        change = entry.get("pressure_change", float("inf"))
        info = (f"change {change:.2e}  " if math.isfinite(change) else "") + \
            f"Q {entry['mean_outlet_flow'] * LPM:.3f} L/min"
        self._p.update(self._task, completed=entry["revolution"], info=info)

    def __exit__(self, *exc):
        if self._p is not None:
            self._p.stop()
        return False


def run(args):
    """Run ``gearopt simulate``; returns the exit status (0)."""
    from gearopt.inputs.simulation_si import resolved_dict
    from gearopt.services.simulate import (
        check_out,
        run_warnings,
        simulate_prepared,
        summary_record,
        write_folder,
    )

    out = check_out(args.out)
    prep, table = prepare_from_args(args)
    reused = args.geometry if table is not None else None
    with _Progress(prep.options.max_revolutions) as bar:
        if table is None:
            bar.note(f"chamber model: {prep.design_name}, {prep.steps} steps per revolution")
        result, table, gsec, ssec, loads = simulate_prepared(prep, table, args.n_jobs,
                                                               progress=bar)
    resolved = resolved_dict(prep, table)
    summary = summary_record(prep, table, result, resolved, gsec, ssec, reused)
    write_folder(out, prep, table, result, summary, resolved, loads)
    for note in prep.warnings + run_warnings(prep, result):
        print(f"gearopt: warning: {note}", file=sys.stderr)
    print(json.dumps(summary, indent=2))
    return 0
