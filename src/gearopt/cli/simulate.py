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
``summary.json`` (every number; ``--json`` prints it, otherwise a summary of at most 25
lines), ``history.csv`` (per revolution), ``simulation.yaml`` (the fully resolved input:
``gearopt simulate DIR/simulation.yaml`` repeats the run) and ``report.html``. Progress per
revolution goes to stderr: a bar on a terminal, one line per revolution in a log or a pipe.
A grid coarser than the recommended one (:func:`gearmodel.chambers.table.simulation_steps`)
is a one-line warning.

Wiring (cli.py): ``simulate_cmd.add_parser(sub)``; the parser sets ``func=run``.
"""

from __future__ import annotations

import math
import sys
import time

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
    p.add_argument("--out", required=True, metavar="DIR",
                   help="a new (or empty) folder for the results (never overwritten)")
    p.add_argument("--json", action="store_true",
                   help="print summary.json instead of the short summary")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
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
    """The revolutions on stderr. On a terminal a bar that counts to the minimum revolutions
    and then one at a time while the periodic test runs (never against the revolution
    limit, which a periodic run does not reach); in a log or a pipe one line per revolution
    with the time elapsed and an estimate of the rest; nothing when not ``enabled``.

    What is said before the simulator has accepted every input waits for the first
    revolution (:meth:`later`): an input error the simulator finds (a journal past the root,
    a casing of another design) stays the only line on stderr."""

    def __init__(self, options, enabled=True, terminal=None, stream=None):
        from gearopt.storage.progress import LineLog, is_terminal

        self.enabled = enabled
        self.terminal = is_terminal(stream) if terminal is None else bool(terminal)
        self.stream = stream
        self.min, self.max = options.min_revolutions, options.max_revolutions
        self.tol = options.periodic_tol
        self._log = LineLog("simulate", stream)
        self._ends, self._changes = [], []
        self._later = []
        self._p = None

    def __enter__(self):
        if self.enabled and self.terminal:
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
                               TimeElapsedColumn(),
                               console=Console(file=self.stream or sys.stderr),
                               transient=False)
            self._p.start()
            self._task = self._p.add_task(f"revolutions (at least {self.min})",
                                          total=self.min, info="")
        return self

    def note(self, text):
        """A line now: on a terminal only (a log waits for the first revolution, see
        :meth:`later`)."""
        if self.enabled and self._p is not None:
            self._p.console.print(text)

    def log(self, text):
        """A line in a log (not on a terminal, not when disabled)."""
        if self.enabled and self._p is None:
            self._log.say(text, timed=False)

    def later(self, say):
        """Call ``say()`` at the first revolution (warnings, the chamber model's time in a
        log): by then the simulator has accepted the input."""
        self._later.append(say)

    def _rest(self, k, change):
        """The estimate of the time left after revolution ``k``: to the minimum
        revolutions, then from the decay of the cycle-to-cycle change to the tolerance."""
        self._ends.append(time.perf_counter())
        per = ((self._ends[-1] - self._ends[0]) / (len(self._ends) - 1)
               if len(self._ends) > 1 else None)
        if per is None:
            return None
        if k < self.min:
            return f"at least {(self.min - k) * per:.1f} s left (revolution {self.min})"
        prev = self._changes[-2] if len(self._changes) > 1 else None
        if not (math.isfinite(change) and prev and math.isfinite(prev)) or change < self.tol:
            return None
        ratio = change / prev
        if not 0.0 < ratio < 1.0:
            return "no estimate yet (the change does not fall)"
        more = min(math.ceil(math.log(self.tol / change) / math.log(ratio)), self.max - k)
        if more <= 0:                           # the last revolution the limit allows
            return None
        return (f"about {more} more revolution{'s' if more != 1 else ''}, {more * per:.1f} s "
                f"(the change falls {ratio:.2f}x a revolution)")

    def __call__(self, entry):
        for say in self._later:
            say()
        self._later.clear()
        if not self.enabled:
            return
        k = entry["revolution"]
        change = entry.get("pressure_change", float("inf"))
        self._changes.append(change)
        flow = f"Q {entry['mean_outlet_flow'] * LPM:.4g} L/min"
        if "line_pressure_mean" in entry:           # RT: the restriction is being sized
            flow += f", line {entry['line_pressure_mean'] / 1e5:.4g} bar abs"
        shown = f"change {change:.2e}" if math.isfinite(change) else "change -"
        if self._p is not None:
            what = (f"revolution {k} (periodic test)" if k >= self.min
                    else f"revolutions (at least {self.min})")
            self._p.update(self._task, completed=k, total=max(self.min, k + (k >= self.min)),
                           description=what, info=f"{shown}  {flow}")
            return
        stage = (f"revolution {k} of at least {self.min}" if k < self.min else
                 f"revolution {k} (periodic test: change < {self.tol:g}, limit {self.max})")
        self._log.say(f"{stage}: {shown}, {flow}", self._rest(k, change))

    def __exit__(self, *exc):
        if self._p is not None:
            if exc[0] is None and self._changes:
                done = len(self._changes)
                self._p.update(self._task, completed=done, total=done)
            self._p.stop()
        return False


def run(args):
    """Run ``gearopt simulate``; returns the exit status (0)."""
    from gearopt.cli.summary import emit, simulate_lines, warn
    from gearopt.inputs.simulation_si import resolved_dict
    from gearopt.services.simulate import (
        checked_table,
        grid_note,
        run_warnings,
        simulate_prepared,
        summary_record,
        write_folder,
    )
    from gearopt.storage.atomic import check_out
    from gearopt.storage.execution import check_n_jobs, processes

    out = check_out(args.out)
    prep, table = prepare_from_args(args)
    reused = args.geometry if table is not None else None
    n_jobs = processes(check_n_jobs(args.n_jobs, "simulate: --n-jobs: "))
    coarse = grid_note(prep.steps, prep.teeth, prep.family)
    gsec = 0.0
    with _Progress(prep.options, enabled=not getattr(args, "quiet", False)) as bar:
        if coarse:
            bar.later(lambda: warn(coarse))
        if table is None:
            what = f"chamber model of {prep.design_name}, {prep.steps} steps per revolution"
            bar.note(what)
            t0 = time.perf_counter()
            table = checked_table(prep, n_jobs)
            gsec = time.perf_counter() - t0
            bar.later(lambda: bar.log(f"{what}: {gsec:.1f} s"))
        result, table, _, ssec, loads = simulate_prepared(prep, table, n_jobs, progress=bar)
    resolved = resolved_dict(prep, table)
    summary = summary_record(prep, table, result, resolved, gsec, ssec, reused)
    write_folder(out, prep, table, result, summary, resolved, loads)
    for note in prep.warnings + run_warnings(prep, result):
        warn(note)
    emit(simulate_lines(summary, out), summary, getattr(args, "json", False))
    return 0
