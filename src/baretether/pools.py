"""Worker processes that never outlive the process that started them, and how many to start.

A batch (scan, Monte Carlo, compliance) runs its cases on a local process pool or on a Dask
LocalCluster. When the main process is killed (``kill -9``, the OOM killer, a closed terminal),
nothing tells those workers: a pool worker blocks on its pipe forever (each holds ~440 MB of
kernels and tables), a Dask nanny keeps restarting its worker. So every worker watches its
parent: a daemon thread polls the parent's pid every :data:`WATCH_PERIOD_S` and ends the worker
(``os._exit``) once the parent is gone (POSIX reparents an orphan: ``getppid`` changes). For a
Dask LocalCluster, whose worker processes are children of their nannies, the nannies and the
workers watch the main process's pid itself (:mod:`baretether.dask_watch`).

This module is the lowest layer beside :mod:`baretether._fs` (it imports nothing of the
package).
"""

from __future__ import annotations

import os
import threading
import time
from concurrent.futures import ProcessPoolExecutor
from typing import Any

WATCH_PERIOD_S = 0.5
"""How often a worker checks that its parent lives [s]: an orphan ends within about this."""
WORKERS_PER_CORE = 2
"""At most this many workers per core (:func:`capped_workers`): the kernels are CPU-bound, so
more than one per core buys nothing; two leave room for a worker waiting on its disk writes."""


def capped_workers(requested: int, cases: int, cores: int | None = None) -> tuple[int, str | None]:
    """(workers to start, a one-line note when fewer than asked): at most one per case and
    :data:`WORKERS_PER_CORE` per core (16 workers for 2 samples on 2 cores start 2)."""
    cores = cores or os.cpu_count() or 1
    limit = max(1, min(cases, WORKERS_PER_CORE * cores))
    if requested <= limit:
        return requested, None
    why = (
        f"{cases} case{'s' if cases != 1 else ''}"
        if limit == max(1, cases)
        else f"{WORKERS_PER_CORE} per core on {cores} cores"
    )
    return limit, f"--workers {requested}: {limit} started ({why})"


def _watch(alive: Any) -> None:
    """Start the daemon thread that ends this process once ``alive()`` is False."""

    def loop() -> None:
        while alive():
            time.sleep(WATCH_PERIOD_S)
        os._exit(1)  # the parent is gone: nothing will read this worker's results

    threading.Thread(target=loop, name="baretether-parent-watch", daemon=True).start()


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # exists, owned by another user (a reused pid): treat as gone
        return False
    return True


def die_with_parent(parent_pid: int) -> None:
    """A pool worker's initializer: end this process when ``parent_pid`` is no longer its
    parent (the parent died and the worker was reparented)."""
    _watch(lambda: os.getppid() == parent_pid)


def die_with_process(pid: int) -> None:
    """End this process when process ``pid`` no longer exists (a Dask worker, grandchild of the
    main process through its nanny)."""
    _watch(lambda: _pid_alive(pid))


def process_pool(workers: int) -> ProcessPoolExecutor:
    """A local process pool whose workers end with this process (module doc)."""
    return ProcessPoolExecutor(
        max_workers=workers, initializer=die_with_parent, initargs=(os.getpid(),)
    )
