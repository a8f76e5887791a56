"""Where the tasks of a campaign run: local processes (loky) or a Dask cluster.

Both go through joblib, so the task code is the same: ``backend: dask`` activates joblib's
dask backend on a ``distributed`` client, either a LocalCluster started here
(``scheduler: local``, ``workers`` processes) or an existing scheduler
(``scheduler: tcp://HOST:PORT``). Island tasks write their evaluation parts and checkpoints
into the run folder, so remote workers need the run folder on a shared file system.
"""

from __future__ import annotations

import contextlib

from joblib import Parallel, delayed, parallel_config

from gearopt.errors import InputError


@contextlib.contextmanager
def executor(execution, n_jobs):
    """Context yielding ``map_tasks(fn, iterable_of_arg_tuples)`` -> ordered result iterator.

    ``n_jobs`` other than a positive number of processes or -1 (all cores) is refused with an
    :class:`InputError` before any worker starts, so a caller that enters the context before
    it writes (the campaign drivers) leaves nothing behind.
    """
    if isinstance(n_jobs, bool) or not isinstance(n_jobs, int) or not (n_jobs >= 1 or n_jobs == -1):
        raise InputError(f"n_jobs = {n_jobs!r}: allowed a positive number of processes, or -1 "
                         "for all cores")
    backend = execution.backend if execution is not None else "loky"
    if backend == "dask":
        try:
            from dask.distributed import Client, LocalCluster
        except ImportError:
            raise InputError("execution.backend: 'dask' needs the dask extra "
                             "(pip install 'gearopt[dask]')") from None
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
    yield lambda fn, tasks: Parallel(n_jobs=n_jobs, backend="loky", return_as="generator")(
        delayed(fn)(*t) for t in tasks)
