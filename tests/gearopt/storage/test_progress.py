"""``gearopt.storage.progress.CampaignProgress``: the bars follow the ``status.json`` files the
islands write (generations summed over islands, the largest front and hypervolume), the Sobol
feasible rate of ``done.json``; unreadable files are skipped; disabled progress does nothing."""

from __future__ import annotations

import json
from pathlib import Path
from types import SimpleNamespace

from gearopt.storage.progress import CampaignProgress


class _Case:
    def __init__(self, root, case_id, islands):
        self.spec = SimpleNamespace(case_id=case_id)
        self.label = case_id
        self.islands = islands
        self.root = Path(root) / case_id
        self.sobol_dir = self.root / "sobol"
        self.sobol_dir.mkdir(parents=True)

    def island_dir(self, k):
        d = self.root / f"island-{k:02d}"
        d.mkdir(exist_ok=True)
        return d


def _status(case, k, generation, front, hv):
    (case.island_dir(k) / "status.json").write_text(
        json.dumps({"generation": generation, "front": front, "hv": hv}))


def _task(progress, key):
    return next(t for t in progress._progress.tasks if t.id == progress._bars[key])


def test_bars_sum_generations_and_keep_the_best_front(tmp_path):
    a, b = _Case(tmp_path, "z12-tw0", 3), _Case(tmp_path, "z14-tw0", 2)
    (a.sobol_dir / "done.json").write_text(json.dumps({"kept": 800, "feasible": 3}))
    _status(a, 0, 5, 7, 0.25)
    _status(a, 1, 4, 9, 0.5)
    (a.island_dir(2) / "status.json").write_text("{not json")      # mid-write: skipped
    with CampaignProgress(tmp_path, enabled=True, poll=0.01, terminal=True) as p:
        p.sobol(a, 512, 1024)
        assert _task(p, ("sobol", "z12-tw0")).completed == 512
        p.islands([a, b], generations=10)
        ta = _task(p, ("ga", "z12-tw0"))
        assert ta.total == 30 and _task(p, ("ga", "z14-tw0")).total == 20
        _status(b, 1, 2, 4, 0.125)
    # __exit__ polls once more after the thread stops
    ta, tb = _task(p, ("ga", "z12-tw0")), _task(p, ("ga", "z14-tw0"))
    assert ta.completed == 9
    assert ta.fields["info"] == "feasible 0.38 %, front 9, HV 0.5000"     # 100 * 3 / 800
    assert tb.completed == 2 and tb.fields["info"] == "front 4, HV 0.1250"


def test_disabled_progress_does_nothing(tmp_path):
    a = _Case(tmp_path, "z12-tw0", 1)
    with CampaignProgress(tmp_path, enabled=False) as p:
        p.sobol(a, 1, 2)
        p.islands([a], 5)
        assert p._bars == {} and p._thread is None


def test_in_a_log_every_step_is_one_plain_line(tmp_path):
    """Not a terminal: a line per Sobol chunk and per change of a case's generations, with
    the time elapsed and an estimate of the rest; counts in full, no bar characters."""
    import io
    import re

    a, b = _Case(tmp_path, "z12-tw0", 2), _Case(tmp_path, "z14-tw0", 1)
    (a.sobol_dir / "done.json").write_text(json.dumps({"kept": 32768, "feasible": 512}))
    log = io.StringIO()
    with CampaignProgress(tmp_path, enabled=True, poll=60.0, terminal=False, stream=log) as p:
        p.sobol(a, 0, 32768)                    # the stage starts: no line
        p.sobol(b, 4096, 32768)                 # resumed with parts: one line, no estimate
        p.sobol(a, 8192, 32768)
        p.sobol(a, 32768, 32768)
        _status(a, 0, 3, 5, 0.25)               # already run (a resumed island): not progress
        p.islands([a, b], generations=200)
        p._poll_once()                          # nothing moved: no line
        _status(a, 1, 7, 6, 0.5)
        _status(b, 0, 200, 2, 0.125)
        p._poll_once()
    lines = log.getvalue().splitlines()
    assert lines[0] == "run: z14-tw0 Sobol 4096/32768 designs kept (resumed)"
    assert re.fullmatch(r"run: z12-tw0 Sobol 8192/32768 designs; [0-9.]+ s elapsed, about "
                        r"[0-9.]+ s left", lines[1])
    assert lines[2].startswith("run: z12-tw0 Sobol 32768/32768 designs;")
    assert lines[3] == "run: z12-tw0 Sobol done, feasible 1.56 %"
    ga = [ln for ln in lines if "NSGA-II" in ln]
    assert len(ga) == 2 and all("elapsed" in ln and "left" in ln for ln in ga), lines
    assert "z12-tw0 NSGA-II 10/400 generations (2 islands), front 6, HV 0.5000" in ga[0]
    assert "z14-tw0 NSGA-II 200/200 generations (1 island), front 2, HV 0.1250" in ga[1]
    assert "…" not in log.getvalue() and "━" not in log.getvalue()
    assert len(lines) == 6                      # __exit__'s last poll: nothing new


def test_a_closed_log_turns_the_lines_off(tmp_path):
    from gearopt.storage.progress import LineLog

    class Closed:
        def write(self, text):
            raise BrokenPipeError

        def flush(self):
            pass

    log = LineLog("run", Closed())
    log.say("one")
    assert log.on is False
    log.say("two")                              # silently nothing


def test_a_finished_bar_counts_what_ran(tmp_path):
    """An island that never ran (no Sobol design to seed it) leaves no false total."""
    a = _Case(tmp_path, "z12-tw0", 2)
    _status(a, 0, 10, 3, 0.5)                   # island 1 never runs
    with CampaignProgress(tmp_path, enabled=True, poll=60.0, terminal=True) as p:
        p.sobol(a, 700, 1024)                   # the box ran out of designs at 700
        p.islands([a], generations=10)
        assert _task(p, ("ga", "z12-tw0")).total == 20
    assert _task(p, ("ga", "z12-tw0")).total == _task(p, ("ga", "z12-tw0")).completed == 10
    assert _task(p, ("sobol", "z12-tw0")).total == 700
