"""A Dask cluster started the way a cluster user starts one: a ``dask scheduler`` and two
``dask worker`` processes on 127.0.0.1, apart from the campaign."""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import time

import pytest


def _free_port():
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def dask_apart():
    """The :func:`_dask_apart` context manager."""
    return _dask_apart


@contextlib.contextmanager
def _dask_apart(cwd, workers=2):
    """Yield the ``tcp://127.0.0.1:PORT`` address of a scheduler with ``workers`` workers
    (``dask scheduler`` / ``dask worker`` of this environment: the CLI modules behind them);
    every process is killed afterwards."""
    pytest.importorskip("dask.distributed")
    from dask.distributed import Client

    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    cli = [sys.executable, "-m", "distributed.cli.dask_scheduler"]
    procs = [subprocess.Popen([*cli, "--host", "127.0.0.1", "--port", str(port),
                               "--no-dashboard"], start_new_session=True,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        time.sleep(2.0)
        for _ in range(workers):
            procs.append(subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker",
                                           address, "--nworkers", "1", "--nthreads", "1",
                                           "--no-dashboard"],
                                          start_new_session=True, cwd=cwd,
                                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        with Client(address, timeout="30s") as client:
            client.wait_for_workers(workers, timeout=60)
        yield address
    finally:
        for p in procs:
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            p.wait(timeout=30)
