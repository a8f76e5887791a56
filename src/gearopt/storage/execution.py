"""Where the tasks of a campaign run: local processes (loky) or a Dask cluster.

Both go through joblib, so the task code is the same: ``backend: dask`` activates joblib's
dask backend on a ``distributed`` client, either a LocalCluster started here
(``scheduler: local``, ``workers`` processes) or an existing scheduler
(``scheduler: tcp://HOST:PORT``). Island tasks write their evaluation parts and checkpoints
into the run folder, so remote workers need the run folder on a shared file system.
"""

from __future__ import annotations

import contextlib
import os
import re
import warnings

from joblib import Parallel, delayed, parallel_config

from gearopt.errors import InputError

#: the most processes ``n_jobs`` may ask for (a campaign file's ``n_jobs`` and every
#: command's ``--n-jobs``); -1 is every core
MAX_JOBS = 256
#: ``execution.scheduler`` and ``--scheduler``: a LocalCluster started here, or the address
#: of a running Dask scheduler
SCHEDULER_PATTERN = r"^(local|tcp://[^\s]+:\d+)$"


def check_n_jobs(n_jobs, where=""):
    """``n_jobs`` if it is a number of processes from 1 to :data:`MAX_JOBS` or -1 (all cores),
    the rule of a campaign file's ``n_jobs``; otherwise an :class:`InputError` that starts
    with ``where`` (``"simulate: --n-jobs: "``), so that a command refuses its ``--n-jobs``
    with the campaign's rule before it creates anything."""
    if (isinstance(n_jobs, bool) or not isinstance(n_jobs, int)
            or not (1 <= n_jobs <= MAX_JOBS or n_jobs == -1)):
        raise InputError(f"{where}n_jobs = {n_jobs!r}: allowed a positive number of processes, "
                         f"or -1 for all cores (at most {MAX_JOBS})")
    return n_jobs


def processes(n_jobs):
    """The number of processes of a checked ``n_jobs``: -1 is every core of this machine."""
    return (os.cpu_count() or 1) if n_jobs == -1 else n_jobs


def check_scheduler(address, where="execution.scheduler"):
    """``address`` if it is ``local`` or ``tcp://HOST:PORT`` (:data:`SCHEDULER_PATTERN`);
    otherwise an :class:`InputError` naming ``where``, before any folder is made or any
    connection tried."""
    if not isinstance(address, str) or re.fullmatch(SCHEDULER_PATTERN, address) is None:
        raise InputError(f"{where} {address!r}: allowed 'local' or a scheduler address "
                         "'tcp://HOST:PORT'")
    return address


@contextlib.contextmanager
def executor(execution, n_jobs):
    """Context yielding ``map_tasks(fn, iterable_of_arg_tuples)`` -> ordered result iterator.

    ``n_jobs`` other than a positive number of processes or -1 (all cores) is refused with an
    :class:`InputError` before any worker starts, so a caller that enters the context before
    it writes (the campaign drivers) leaves nothing behind.
    """
    check_n_jobs(n_jobs)
    backend = execution.backend if execution is not None else "loky"
    if backend == "dask":
        try:
            from dask.distributed import Client, LocalCluster
        except ImportError:
            raise InputError("execution.backend: 'dask' needs the dask extra "
                             "(pip install 'gearopt[dask]')") from None
        check_scheduler(execution.scheduler)
        if execution.scheduler == "local":
            cluster = LocalCluster(n_workers=execution.workers, threads_per_worker=1,
                                   processes=True, dashboard_address=None)
            client = Client(cluster)
        else:
            cluster = None
            try:
                client = Client(execution.scheduler, timeout="10s")
            except OSError as exc:
                raise InputError(f"execution.scheduler: cannot reach {execution.scheduler}: "
                                 f"{exc}") from None
        try:
            with parallel_config(backend="dask"):
                yield lambda fn, tasks: Parallel(n_jobs=-1, return_as="generator")(
                    delayed(fn)(*t) for t in tasks)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
        return
    if n_jobs == 1:
        yield lambda fn, tasks: (fn(*t) for t in tasks)
        return
    # loky recycles a worker whose memory grew by more than 300 MB since it started (a
    # simulation worker holds chamber tables of that size) and reports the recycling it chose
    # and handled with a generic "worker stopped" warning: noise in a campaign's log
    # (joblib/joblib#869 and #883; loky#641 gives it its own message)
    warnings.filterwarnings("ignore", category=UserWarning,
                            message="A worker stopped while some jobs were given to the executor")
    yield lambda fn, tasks: Parallel(n_jobs=n_jobs, backend="loky", return_as="generator")(
        delayed(fn)(*t) for t in tasks)
