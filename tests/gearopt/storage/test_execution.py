"""``gearopt.storage.execution.executor``: results in task order for one process (inline) and
for loky worker processes; a task's exception reaches the caller."""

from __future__ import annotations

import operator
import os
from types import SimpleNamespace

import pytest

from gearopt.errors import InputError
from gearopt.storage.execution import executor

LOKY = SimpleNamespace(backend="loky", scheduler="local", workers=2)
TASKS = [(k, k + 3) for k in range(12)]


@pytest.mark.parametrize("execution", [None, LOKY], ids=["default", "loky"])
@pytest.mark.parametrize("n_jobs", [1, 2])
def test_results_in_task_order(execution, n_jobs):
    with executor(execution, n_jobs) as map_tasks:
        out = list(map_tasks(operator.mul, TASKS))
    assert out == [a * b for a, b in TASKS]


def test_one_job_runs_in_this_process_lazily():
    seen = []
    with executor(None, 1) as map_tasks:
        results = map_tasks(lambda k: seen.append(k) or os.getpid(), [(1,), (2,)])
        assert seen == []                              # a generator: nothing ran yet
        assert list(results) == [os.getpid()] * 2
    assert seen == [1, 2]


def test_two_jobs_run_in_worker_processes():
    with executor(LOKY, 2) as map_tasks:
        pids = list(map_tasks(os.getpid, [()] * 4))
    assert os.getpid() not in pids


def test_a_failing_task_raises_in_the_caller():
    with pytest.raises(ZeroDivisionError):
        with executor(LOKY, 2) as map_tasks:
            list(map_tasks(operator.truediv, [(1, 1), (1, 0)]))


@pytest.mark.parametrize("n_jobs", [0, -5, 2.5, True, None])
def test_a_bad_number_of_processes_is_refused_before_any_worker_starts(n_jobs):
    with pytest.raises(InputError, match="allowed a positive number of processes, or -1"):
        with executor(None, n_jobs):
            pass


def test_a_recycled_loky_worker_is_not_reported_as_a_stopped_one():
    """loky recycles a worker grown past 300 MB (a simulation worker with its tables) and
    warns "A worker stopped while some jobs were given to the executor" for it; the campaign
    logs leave that out, and only that."""
    import warnings

    from gearopt.storage.execution import executor

    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        with executor(None, 2) as run:
            assert list(run(pow, [(2, 3), (3, 2)])) == [8, 9]
            warnings.warn("A worker stopped while some jobs were given to the executor. This "
                          "can be caused by a too short worker timeout or by a memory leak.",
                          UserWarning)
            warnings.warn("another warning", UserWarning)
    assert [str(w.message) for w in seen] == ["another warning"]
