"""``gearopt run``: run a campaign and print the selected designs.

The table of the selected designs goes to stderr (at most :data:`MAX_ROWS` rows; every one is
in ``selected.csv``) and the new run folder to stdout; with ``--json`` stdout gets the run
folder and every selected design as JSON instead. Progress goes to stderr: bars on a terminal,
one line per Sobol chunk and per polled NSGA-II step in a log
(:class:`gearopt.storage.progress.CampaignProgress`).
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

#: the selected designs the table shows
MAX_ROWS = 18


def add_parser(subparsers):
    """Add ``gearopt run`` to an argparse ``subparsers`` object."""
    r = subparsers.add_parser(
        "run", help="run an optimisation campaign (YAML)",
        description="Run a campaign file (kinematic: Sobol feasibility search, NSGA-II islands and "
                    "MCDM per tooth count; problem: grooves: the relief grooves of one design by "
                    "simulation; problem: pump: requirements to a pump, the kinematic search "
                    "re-ranked and searched by simulation at the duty points, grooves, loads "
                    "and a map per pick) into a new run folder, and print the selected designs.")
    r.add_argument("campaign", metavar="CAMPAIGN.yaml",
                   help="campaign YAML file (see campaigns/ and the README's campaign files)")
    r.add_argument("--out", metavar="DIR",
                   help="parent folder of the new run folder (default: the campaign's 'output')")
    r.add_argument("--n-jobs", type=int, default=None, metavar="N",
                   help="processes (default: the campaign's n_jobs; -1: every core)")
    r.add_argument("--resume", metavar="RUN_DIR",
                   help="continue an interrupted run of the same campaign in RUN_DIR")
    r.add_argument("--quiet", action="store_true",
                   help="no progress output (bars or lines) on stderr")
    r.add_argument("--json", action="store_true",
                   help="print the run folder and the selected designs as JSON on stdout "
                        "instead of the table")
    r.set_defaults(func=cmd_run)
    return r


def cmd_run(args):
    """Run ``gearopt run``; returns the exit status (0)."""
    from gearopt.campaign.checks import check_output, run_jobs
    from gearopt.inputs.campaign import load_campaign

    campaign = load_campaign(args.campaign)
    run_jobs(campaign, args.n_jobs)         # refused before the campaign's modules load
    if args.resume is None:
        check_output(campaign, args.out)
    t0 = time.perf_counter()
    if getattr(campaign, "problem", None) == "grooves":
        from gearopt.campaign.grooves import run_groove_campaign

        run_dir = run_groove_campaign(campaign, args.campaign, out_dir=args.out,
                                      n_jobs=args.n_jobs, verbose=not args.quiet,
                                      resume=args.resume)
        summary = _groove_summary
    elif getattr(campaign, "problem", None) == "pump":
        from gearopt.campaign.pump import run_pump_campaign

        run_dir = run_pump_campaign(campaign, args.campaign, out_dir=args.out,
                                    n_jobs=args.n_jobs, verbose=not args.quiet,
                                    resume=args.resume)
        summary = _pump_summary
    else:
        from gearopt.campaign.runner import run_campaign

        run_dir = run_campaign(campaign, out_dir=args.out, n_jobs=args.n_jobs,
                               verbose=not args.quiet, resume=args.resume)
        summary = _summary
    if getattr(args, "json", False):
        _print_json(run_dir)
    else:
        summary(run_dir, time.perf_counter() - t0)
    for w in json.loads((Path(run_dir) / "meta.json").read_text()).get("warnings", []):
        print(f"gearopt: warning: {w}", file=sys.stderr)
    return 0


def _print_json(run_dir):
    """``{"run_dir": ..., "selected": [every row of selected.csv]}`` on stdout."""
    import pandas as pd

    path = Path(run_dir) / "selected.csv"
    rows = []
    if path.is_file() and path.stat().st_size > 1:
        rows = json.loads(pd.read_csv(path).to_json(orient="records"))
    print(json.dumps({"run_dir": str(run_dir), "selected": rows}, indent=2))


def _summary(run_dir, seconds):
    import pandas as pd
    from rich.table import Table

    sel = pd.read_csv(Path(run_dir) / "selected.csv", keep_default_na=False,
                      na_values={"of1": [""], "of2": [""]})
    if sel.empty:
        print(f"no feasible design found; see {run_dir}/meta.json", file=sys.stderr)
        print(run_dir)
        return
    more = len(sel) - MAX_ROWS
    sel = sel.head(MAX_ROWS)
    table = Table(title=f"selected designs ({seconds:.1f} s) -> {run_dir}",
                  caption=f"... {more} more in selected.csv" if more > 0 else None)
    skip = {"mcdm_method", "extreme", "tip_width_min", "pitch_radius_dual_flank"}
    cols = [c for c in sel.columns if c not in skip]
    labels = {"of1": "OF1 [%]", "of2": "OF2", "alpha_d_deg": "a_d [deg]", "alpha_c_deg": "a_c [deg]",
              "contact_ratio": "CR", "tip_width": "TW", "backlash_check": "BC",
              "active_constraints": "active", "ha": "h_a", "hb": "h_b"}
    for col in cols:
        table.add_column(labels.get(col, col))
    for _, r in sel.iterrows():
        cells = []
        for col in cols:
            v = r[col]
            if col == "of1":
                cells.append(f"{100 * v:.4f}")
            elif col == "active_constraints":
                cells.append(str(v).replace(";", " ") or "-")
            elif isinstance(v, float):
                cells.append(f"{v:.4f}")
            else:
                cells.append(str(v))
        table.add_row(*cells)
    _show(table)
    print(run_dir)


def _show(table):
    """The table on stderr: a terminal wraps it to its width; a pipe or a CI log gets every
    number in full (rich would otherwise cut the cells to an 80-column guess). A closed
    stderr loses the table, not the run folder's line on stdout."""
    from rich.console import Console

    wide = None if sys.stderr.isatty() else 100_000
    try:
        Console(stderr=True, width=wide).print(table)
    except OSError:
        pass


def _groove_summary(run_dir, seconds):
    """The selected layout(s) of a groove campaign against the baseline."""
    import pandas as pd
    from rich.table import Table

    meta = json.loads((Path(run_dir) / "meta.json").read_text())
    sel = pd.read_csv(Path(run_dir) / "selected.csv") if (Path(run_dir) / "selected.csv").stat().st_size > 1 else pd.DataFrame()
    table = Table(title=f"groove campaign ({seconds:.0f} s, {meta['evaluated']} candidates) -> "
                        f"{run_dir}")
    keys = list(meta["objectives"]) + ["volumetric_efficiency", "min_chamber_pressure_bar"]
    keys = list(dict.fromkeys(keys))
    table.add_column("layout")
    for k in keys:
        table.add_column(k)
    table.add_column("mirror / point")
    base = meta["baseline_full"][0]
    sym = meta["baseline_symmetry"]
    table.add_row("baseline", *[f"{base[k]:.4g}" for k in keys],
                  f"{sym['mirror']:.3f} / {sym['point']:.3f}")
    for _, r in sel.iterrows():
        table.add_row(str(r["label"]), *[f"{r[k]:.4g}" if k in r and r[k] == r[k] else "-"
                                         for k in keys],
                      f"{r['symmetry_mirror']:.3f} / {r['symmetry_point']:.3f}")
    _show(table)
    if meta.get("selected_change_pct") is not None:
        print(f"{meta['objectives'][0]}: {meta['selected_change_pct']:+.1f} % against the "
              f"baseline (full grid, {'constraints met' if meta['selected_confirmed'] else 'constraints NOT met'})",
              file=sys.stderr)
    print(run_dir)


def _pump_summary(run_dir, seconds):
    """The picks of a pump campaign against its requirements, and the stage split."""
    import pandas as pd
    from rich.table import Table

    meta = json.loads((Path(run_dir) / "meta.json").read_text())
    path = Path(run_dir) / "selected.csv"
    sel = pd.read_csv(path) if path.stat().st_size > 1 else pd.DataFrame()
    table = Table(title=f"pump campaign ({seconds:.0f} s, {meta['judged']} designs judged) -> "
                        f"{run_dir}")
    cols = [("label", "pick", "{}"), ("teeth", "z", "{:.0f}"), ("module_mm", "m [mm]", "{:.3f}"),
            ("width_mm", "b [mm]", "{:.1f}"), ("tip_land_mm", "tip land [mm]", "{:.3f}"),
            ("leakage", "1 - eta_v (weighted)", "{:.4f}"),
            ("flow_ripple_rms_lpm", "ripple RMS [L/min]", "{:.3f}"),
            ("max_chamber_pressure_bar", "peak [bar]", "{:.1f}"),
            ("bearing_load_max_N", "bearing [N]", "{:.0f}"),
            ("meets_requirements", "meets", "{}"), ("unmet", "unmet", "{}")]
    for _, label, _ in cols:
        table.add_column(label)
    for _, r in sel.iterrows():
        table.add_row(*[("-" if pd.isna(r.get(k)) else fmt.format(r[k])) for k, _, fmt in cols])
    _show(table)                       # the stage split is the campaign's last progress line
    print(run_dir)
