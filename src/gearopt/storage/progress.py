"""Progress of long work on stderr: bars on a terminal, one plain line per step in a log.

On a terminal (``stderr.isatty()``) the campaign shows a rich bar per problem for its Sobol
chunks and NSGA-II generations. In a log or a pipe a bar cannot redraw (rich would print one
80-column frame at the end, its counts cut to ``32768…``), so every step is one plain line
instead, with the time elapsed and an estimate of the rest (:class:`LineLog`).

Island tasks may run in other processes or on Dask workers; each writes a small
``status.json`` per generation into its folder of the run store, and a thread here polls those
files, so the bars, the lines and the live summary (feasible rate, front size, hypervolume)
work the same for every backend.
"""

from __future__ import annotations

import json
import math
import sys
import threading
import time

from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TextColumn,
    TimeElapsedColumn,
)


def is_terminal(stream=None):
    """Whether ``stream`` (default ``sys.stderr``) is a terminal a bar can redraw on."""
    stream = sys.stderr if stream is None else stream
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError, OSError):      # closed or a plain object
        return False


def clock(seconds):
    """``12 s``, ``3.4 min``, ``1.2 h``: a duration for a progress line."""
    if seconds is None or not math.isfinite(seconds):
        return "?"
    seconds = max(float(seconds), 0.0)
    if seconds < 90.0:
        return f"{seconds:.0f} s" if seconds >= 10.0 else f"{seconds:.1f} s"
    if seconds < 5400.0:
        return f"{seconds / 60.0:.1f} min"
    return f"{seconds / 3600.0:.1f} h"


def rest_estimate(elapsed, done, total):
    """Seconds left at the mean rate so far (``None`` before the first step)."""
    if done <= 0 or total is None:
        return None
    return elapsed / done * max(total - done, 0)


class LineLog:
    """Plain progress lines for a log or a pipe: ``PREFIX: TEXT; 12 s elapsed, about 30 s
    left``, flushed at once. A write that fails (the reader of a pipe is gone) turns the log
    off instead of ending the work."""

    def __init__(self, prefix, stream=None, start=None):
        self.prefix = prefix
        self.stream = stream
        self.start = time.perf_counter() if start is None else start
        self.on = True

    def elapsed(self):
        return time.perf_counter() - self.start

    def say(self, text, rest=None, timed=True):
        """Write one line; ``rest`` adds the estimate of the time left: seconds, or a text
        of its own (``"at least 2 s left"``)."""
        if not self.on:
            return
        tail = ""
        if timed:
            tail = f"; {clock(self.elapsed())} elapsed"
            if isinstance(rest, str):
                tail += f", {rest}"
            elif rest is not None:
                tail += f", about {clock(rest)} left"
        stream = sys.stderr if self.stream is None else self.stream
        try:
            print(f"{self.prefix}: {text}{tail}", file=stream, flush=True)
        except (OSError, ValueError):                  # a closed pipe or stream
            self.on = False


class CampaignProgress:
    """The campaign's progress: bars on a terminal, lines in a log (``terminal=False``, the
    default when stderr is not a terminal), nothing when not ``enabled``."""

    def __init__(self, run_dir, enabled=True, poll=0.5, terminal=None, stream=None):
        self.enabled = enabled
        self.terminal = is_terminal(stream) if terminal is None else bool(terminal)
        self.poll = poll
        self._bars = {}
        self._cases = []
        self._feasible = {}
        self._stop = threading.Event()
        self._thread = None
        self._lines = LineLog("run", stream)
        self._sobol = {}                        # case id -> [kept at the start, kept, n]
        self._last = {}                         # case id -> generations of its last line
        self._ga_start = None
        self._first = {}
        if enabled and self.terminal:
            self._progress = Progress(
                TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                TextColumn("{task.fields[info]}"), TimeElapsedColumn(),
                console=Console(file=sys.stderr if stream is None else stream),
                transient=False)

    @property
    def _bars_on(self):
        return self.enabled and self.terminal

    def __enter__(self):
        if self._bars_on:
            self._progress.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
        if self.enabled:
            self._poll_once()
        if self._bars_on:
            if exc[0] is None:
                # a finished bar shows what ran (an island without a Sobol design to start
                # from does not run; a case whose box has too few designs stops early)
                for task in self._progress.tasks:
                    if task.total is not None and task.completed < task.total:
                        self._progress.update(task.id, total=task.completed)
            self._progress.stop()
        return False

    def _bar(self, key, description, total):
        if key not in self._bars:
            self._bars[key] = self._progress.add_task(description, total=total, info="")
        return self._bars[key]

    def sobol(self, case, kept, n):
        """``kept`` of the ``n`` Sobol designs of ``case`` are evaluated."""
        if not self.enabled:
            return
        if self._bars_on:
            bar = self._bar(("sobol", case.spec.case_id), f"{case.label:>12} Sobol", n)
            self._progress.update(bar, completed=kept)
            return
        cid = case.spec.case_id
        first = cid not in self._sobol
        state = self._sobol.setdefault(cid, [kept, kept, n])
        state[1] = kept
        if first:
            if kept:
                self._lines.say(f"{case.label} Sobol {kept}/{n} designs kept (resumed)",
                                timed=False)
            return
        new = sum(s[1] - s[0] for s in self._sobol.values())
        left = sum(max(s[2] - s[1], 0) for s in self._sobol.values())
        rest = rest_estimate(self._lines.elapsed(), new, new + left)
        self._lines.say(f"{case.label} Sobol {kept}/{n} designs", rest)

    def islands(self, cases, generations):
        """The NSGA-II stage starts: ``generations`` per island of every case."""
        if not self.enabled:
            return
        self._cases = list(cases)
        self._generations = generations
        self._ga_start = time.perf_counter()
        # generations already run (a resumed run) count neither as progress nor as a line
        self._first = {c.spec.case_id: self._island_state(c)[0] for c in cases}
        for c in cases:
            sob = c.sobol_dir / "done.json"
            info = ""
            if sob.exists():
                d = json.loads(sob.read_text())
                info = f"feasible {100 * d['feasible'] / max(d['kept'], 1):.2f} %"
            self._feasible[c.spec.case_id] = info
            if self._bars_on:
                bar = self._bar(("ga", c.spec.case_id), f"{c.label:>12} NSGA-II",
                                generations * c.islands)
                self._progress.update(bar, info=info)
            elif info:
                self._lines.say(f"{c.label} Sobol done, {info}", timed=False)
        self._thread = threading.Thread(target=self._loop, daemon=True)
        self._thread.start()

    def _loop(self):
        while not self._stop.wait(self.poll):
            self._poll_once()

    def _poll_once(self):
        states = [(c, *self._island_state(c)) for c in self._cases]
        if not self._bars_on:
            self._say_islands(states)
            return
        for c, gens, front, hv in states:
            bar = self._bars.get(("ga", c.spec.case_id))
            if bar is not None:
                sob = self._feasible.get(c.spec.case_id, "")
                self._progress.update(bar, completed=gens,
                                      info=f"{sob + ', ' if sob else ''}front {front}, HV {hv:.4f}")

    @staticmethod
    def _island_state(case):
        """``(generations summed over the islands, largest front, largest hypervolume)``."""
        gens, front, hv = 0, 0, 0.0
        for k in range(case.islands):
            f = case.island_dir(k) / "status.json"
            try:
                d = json.loads(f.read_text())
            except (OSError, ValueError):
                continue
            gens += d["generation"]
            front = max(front, d["front"])
            hv = max(hv, d["hv"])
        return gens, front, hv

    def _say_islands(self, states):
        """One line per case whose generations moved since its last line."""
        if self._ga_start is None:
            return
        total = sum(self._generations * c.islands for c, _, _, _ in states)
        done = sum(g for _, g, _, _ in states)
        new = done - sum(self._first.values())
        rest = rest_estimate(time.perf_counter() - self._ga_start, new, total - done + new)
        for c, gens, front, hv in states:
            cid = c.spec.case_id
            if gens == self._last.get(cid, self._first.get(cid, 0)):
                continue
            self._last[cid] = gens
            self._lines.say(f"{c.label} NSGA-II {gens}/{self._generations * c.islands} "
                            f"generations ({c.islands} island{'s' if c.islands != 1 else ''}),"
                            f" front {front}, HV {hv:.4f}",
                            rest)
