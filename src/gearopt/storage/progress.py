"""Terminal progress of a campaign: a bar per problem for its Sobol chunks and generations.

Island tasks may run in other processes or on Dask workers; each writes a small
``status.json`` per generation into its folder of the run store, and a thread here polls those
files, so the bars and the live summary (feasible rate, front size, hypervolume) work the same
for every backend.
"""

from __future__ import annotations

import json
import sys
import threading

from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TextColumn,
    TimeElapsedColumn,
)


class CampaignProgress:
    def __init__(self, run_dir, enabled=True, poll=0.5):
        self.enabled = enabled
        self.poll = poll
        self._bars = {}
        self._cases = []
        self._feasible = {}
        self._stop = threading.Event()
        self._thread = None
        if enabled:
            self._progress = Progress(
                TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                TextColumn("{task.fields[info]}"), TimeElapsedColumn(),
                console=Console(file=sys.stderr), transient=False)

    def __enter__(self):
        if self.enabled:
            self._progress.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
        if self.enabled:
            self._poll_once()
            self._progress.stop()
        return False

    def _bar(self, key, description, total):
        if key not in self._bars:
            self._bars[key] = self._progress.add_task(description, total=total, info="")
        return self._bars[key]

    def sobol(self, case, kept, n):
        if not self.enabled:
            return
        bar = self._bar(("sobol", case.spec.case_id), f"{case.label:>12} Sobol", n)
        self._progress.update(bar, completed=kept)

    def islands(self, cases, generations):
        if not self.enabled:
            return
        self._cases = list(cases)
        self._generations = generations
        for c in cases:
            sob = c.sobol_dir / "done.json"
            info = ""
            if sob.exists():
                d = json.loads(sob.read_text())
                info = f"feasible {100 * d['feasible'] / max(d['kept'], 1):.2f} %"
            bar = self._bar(("ga", c.spec.case_id), f"{c.label:>12} NSGA-II",
                            generations * c.islands)
            self._feasible[c.spec.case_id] = info
            self._progress.update(bar, info=info)
        self._thread = threading.Thread(target=self._loop, daemon=True)
        self._thread.start()

    def _loop(self):
        while not self._stop.wait(self.poll):
            self._poll_once()

    def _poll_once(self):
        for c in self._cases:
            gens, front, hv = 0, 0, 0.0
            for k in range(c.islands):
                f = c.island_dir(k) / "status.json"
                try:
                    d = json.loads(f.read_text())
                except (OSError, ValueError):
                    continue
                gens += d["generation"]
                front = max(front, d["front"])
                hv = max(hv, d["hv"])
            bar = self._bars.get(("ga", c.spec.case_id))
            if bar is not None:
                sob = self._feasible.get(c.spec.case_id, "")
                self._progress.update(bar, completed=gens,
                                      info=f"{sob + ', ' if sob else ''}front {front}, HV {hv:.4f}")
