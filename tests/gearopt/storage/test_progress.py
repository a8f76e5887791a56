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
    with CampaignProgress(tmp_path, enabled=True, poll=0.01) as p:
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
