"""The web server's background jobs: a queue, one process per running job, their progress,
cancel, and the limits that keep one client from filling the machine or the disk."""

from __future__ import annotations

import shutil
import threading
import time
import uuid
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

from baretether.config import Mission
from baretether.web.worker import JobLimits, JobOutcome, run_job

MAX_QUEUED = 20
"""Jobs that may wait at once (``serve --max-queued``); one more gets a 429."""
KEPT_FINISHED = 100
"""Finished jobs whose records the server keeps (their run folders stay in the project)."""
PROJECT_BUDGET_MB = 4096
"""A new job is refused (429) while the project folder holds more than this (``serve
--max-project-mb``): a DROMO history is ~16 MB, so a client cannot fill the disk."""


def folder_megabytes(folder: Path) -> float:
    """The size of the regular files under ``folder`` [MB] (links not followed)."""
    total = 0
    for path in folder.rglob("*"):
        try:
            if path.is_file() and not path.is_symlink():
                total += path.stat().st_size
        except OSError:  # removed while counted (a job's temporary file)
            continue
    return total / 1e6


FINISHED = ("done", "failed", "cancelled")
FOLDER_PREFIXES = {"deorbit": "run", "optimize": "opt"}
"""A job's run folder prefix (a study's is its own: ``scan_NNNN``, ``mc_NNNN``, ``cmp_NNNN``)."""


class QueueFullError(RuntimeError):
    """Too many jobs wait, or the project is full: the message says how many and the limit."""


class Jobs:
    """Background computations, their progress and their results.

    A job is ``queued`` until a worker takes it, then ``running``, then ``done``, ``failed`` or
    ``cancelled``. Each running job computes in a process of its own
    (:func:`baretether.web.worker.run_job`, at most ``workers`` at once), never in the server's:
    whatever a job does, the server keeps answering. Cancelling a queued job means it never
    runs; a running deorbit stops at its next progress report (a chunk of the propagation:
    seconds) exactly as Ctrl-C stops the CLI's: what it computed is written as a run marked
    interrupted; a study (scan, Monte Carlo, compliance) stops within its running case and
    writes its tables from the finished ones; an optimization, or a job that does not stop in
    time, is terminated. A job
    beyond ``limits`` (time, address space) ends as "failed: time limit" / "failed: memory
    limit"; every file a job reads is inside ``roots`` (the project, the package's data).
    :meth:`shutdown` cancels everything (the server's Ctrl-C)."""

    def __init__(
        self,
        project: Path,
        workers: int = 1,
        max_queued: int = MAX_QUEUED,
        kept_finished: int = KEPT_FINISHED,
        limits: JobLimits | None = None,
        budget_mb: float = PROJECT_BUDGET_MB,
        roots: tuple[Path, ...] = (),
    ):
        self.project = project
        self.roots = roots or (project.resolve(),)
        self.budget_mb = budget_mb
        # threads that only wait for their job's process
        self.pool = ThreadPoolExecutor(max_workers=workers, thread_name_prefix="baretether-job")
        self.state: dict[str, dict[str, Any]] = {}
        self.stop: dict[str, threading.Event] = {}
        self.lock = threading.Lock()
        self.max_queued, self.kept_finished = max_queued, kept_finished
        self.limits = limits or JobLimits()

    def budget_problem(self) -> str | None:
        """What is wrong when the project holds more than its budget (None: within it)."""
        used = folder_megabytes(self.project)
        if used <= self.budget_mb:
            return None
        return (
            f"the project holds {used:.0f} MB of runs (at most {self.budget_mb:g} MB): "
            "delete old runs or give serve a larger --max-project-mb"
        )

    def submit(self, kind: str, mission: Mission, request: dict[str, Any] | None = None) -> str:
        """Queue a job (``request``: the API's keyword arguments for it, checked by
        :func:`baretether.web.requests.job_request`); QueueFullError when ``max_queued`` jobs
        already wait or the project is over its disk budget (the run folders of finished jobs
        are never touched: only their records here are pruned). A running job that takes the
        project past the budget is stopped (:func:`baretether.web.worker.run_job`'s
        ``over_budget``)."""
        job = uuid.uuid4().hex[:12]
        problem = self.budget_problem()
        if problem is not None:
            raise QueueFullError(problem)
        with self.lock:
            waiting = sum(1 for st in self.state.values() if st["status"] == "queued")
            if waiting >= self.max_queued:
                raise QueueFullError(
                    f"{waiting} jobs are waiting (at most {self.max_queued}): try again when "
                    "some have finished"
                )
            self._prune()
            self.state[job] = {"id": job, "kind": kind, "status": "queued", "days": 0.0}
            self.stop[job] = threading.Event()
        self.pool.submit(self._run, job, kind, mission, request or {})
        return job

    def _prune(self) -> None:
        """Forget the oldest finished jobs beyond ``kept_finished`` (the lock is held)."""
        finished = [j for j, st in self.state.items() if st["status"] in FINISHED]
        for job in finished[: max(0, len(finished) - self.kept_finished)]:
            del self.state[job]
            del self.stop[job]

    def _update(self, job: str, **values: Any) -> None:
        with self.lock:
            self.state[job].update(values)

    def cancel(self, job: str) -> dict[str, Any] | None:
        """Ask a job to stop; its state afterwards (None: no such job)."""
        with self.lock:
            state = self.state.get(job)
            if state is None:
                return None
            if state["status"] == "queued":
                state["status"] = "cancelled"
            elif state["status"] == "running":
                state["status"] = "cancelling"
            self.stop[job].set()
            return dict(state)

    def shutdown(self) -> None:
        """Cancel every job and wait for the running ones to stop (the server's shutdown)."""
        with self.lock:
            for job, state in self.state.items():
                self.stop[job].set()
                if state["status"] == "queued":
                    state["status"] = "cancelled"
        self.pool.shutdown(wait=True, cancel_futures=True)

    def _run(self, job: str, kind: str, mission: Mission, request: dict[str, Any]) -> None:
        from baretether.io import results

        with self.lock:
            if self.stop[job].is_set():
                return  # cancelled while queued
            self.state[job].update(status="running", started=time.time())
        stop = self.stop[job]
        folder = results.new_run_folder(self.project, FOLDER_PREFIXES.get(kind, kind))
        try:
            outcome = run_job(
                kind,
                mission,
                request,
                folder,
                on_progress=lambda report: self._update(job, **report),
                should_stop=stop.is_set,
                limits=self.limits,
                roots=self.roots,
                over_budget=self.budget_problem,
            )
        except Exception as exc:  # the process could not start: reported, the server runs on
            outcome = JobOutcome("failed", error=f"{type(exc).__name__}: {exc}")
        done = any((folder / name).exists() for name in ("summary.json", "optimum.json"))
        if not done:
            shutil.rmtree(folder, ignore_errors=True)  # no run folder without results
        values: dict[str, Any] = {"status": outcome.status, "worker_pid": outcome.pid}
        if outcome.error is not None:
            values["error"] = outcome.error
        if done:
            values["run"] = folder.name
        if outcome.result is not None:
            values["result"] = outcome.result
        self._update(job, **values)

    def get(self, job: str) -> dict[str, Any] | None:
        with self.lock:
            value = self.state.get(job)
            return dict(value) if value else None
