"""Dask workers and nannies that end with the process that started their LocalCluster
(:mod:`baretether.pools` says why). Imported only when Dask is used (it imports distributed)."""

from __future__ import annotations

import os
from typing import Any

from distributed.diagnostics.plugin import NannyPlugin, WorkerPlugin

from baretether.pools import die_with_process


class _ParentWatch:
    """Ends the process the plugin is set up in once process ``pid`` (the main one) is gone."""

    def __init__(self, pid: int):
        self.pid = pid

    def setup(self, *_args: Any, **_kwargs: Any) -> None:  # worker=... or nanny=...
        die_with_process(self.pid)


class WorkerParentWatch(_ParentWatch, WorkerPlugin):
    """On every Dask worker (a grandchild of the main process, through its nanny)."""

    name = "baretether-parent-watch"


class NannyParentWatch(_ParentWatch, NannyPlugin):
    """On every Dask nanny (else it restarts the worker the watch ended)."""

    name = "baretether-parent-watch-nanny"


def register_parent_watch(client: Any) -> None:
    """Make the workers and nannies of ``client``'s LocalCluster end with this process."""
    client.register_plugin(NannyParentWatch(os.getpid()))
    client.register_plugin(WorkerParentWatch(os.getpid()))
