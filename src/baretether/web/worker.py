"""A web job in its own process: the server's process only answers HTTP (issue 31, item 2).

:func:`run_job` starts one child process per job (``spawn``: the server has threads, a fork of
it is not safe), sends it the mission, the job's request (:mod:`baretether.web.requests`) and
its run folder, and relays what the child reports through a pipe: progress, then the result or
the failure. The child runs the same API workflows as the CLI (:func:`baretether.api.deorbit`,
:func:`baretether.api.optimize`, :func:`baretether.api.run_study`) under an address-space limit
(``resource.RLIMIT_AS``). A stop request reaches a running deorbit at its next progress report,
and a study as a SIGINT, exactly as Ctrl-C reaches the CLI's: a deorbit is written as an
interrupted run, a study keeps its finished cases and writes its tables from them; a job that
does not stop within :data:`STOP_GRACE_S` (an optimization is not stopped, only ended), or that
outlives its time limit, is terminated.
"""

from __future__ import annotations

import contextlib
import os
import signal
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

JOB_TIMEOUT_S = 3600.0
"""A job's default time limit (``serve --job-timeout``)."""
JOB_MEMORY_MB = 8192
"""A job's default address-space limit (``serve --job-memory-mb``): numba and the environment
tables reserve ~2 GB of address space before a run allocates anything."""
STOP_GRACE_S = 20.0
"""How long a stopped deorbit may take to its next progress report before it is terminated."""
POLL_S = 0.2


@dataclass(frozen=True)
class JobLimits:
    """The bounds of one job's process: wall time [s] and address space [MiB]."""

    timeout_s: float = JOB_TIMEOUT_S
    memory_mb: int = JOB_MEMORY_MB


@dataclass(frozen=True)
class JobOutcome:
    """How a job's process ended: ``status`` "done", "cancelled" or "failed", the result (the
    deorbit's summary, the optimum) or the error, and the process id it ran in."""

    status: str
    result: dict[str, Any] | None = None
    error: str | None = None
    pid: int | None = None


def _job_main(
    kind: str,
    mission: Any,
    request: dict[str, Any],
    folder: Path,
    conn: Any,
    memory_mb: int,
    roots: tuple[Path, ...],
) -> None:
    """The child: limit the address space, confine its reads to ``roots`` (the project and the
    package's data: a file the mission names, a drag history, is read nowhere else), run the
    workflow, report on ``conn`` (its progress and the one-off steps it takes)."""
    import resource

    from baretether.user_files import confined_to

    try:
        limit = int(memory_mb) * 2**20
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    except (ValueError, OSError):  # a hard limit below ours: keep the system's
        pass

    stopped = []  # a stop request received (a KeyboardInterrupt without one is a failure)

    def stop_here() -> None:
        if conn.poll() and conn.recv() == "stop":
            stopped.append(True)
            raise KeyboardInterrupt  # the propagators keep what they computed, as on Ctrl-C

    def progress(report: Any) -> None:
        stop_here()
        conn.send(("progress", {"days": report.days, "fraction": report.fraction}))

    def cases(finished: int, total: int) -> None:  # a study's or a design search's
        stop_here()
        fraction = finished / total if total else 0.0
        conn.send(("progress", {"cases": finished, "total": total, "fraction": fraction}))

    def interrupted(_signum: int, _frame: Any) -> None:  # the parent's stop of a study
        stopped.append(True)
        raise KeyboardInterrupt

    signal.signal(signal.SIGINT, interrupted)

    try:
        from baretether import api
        from baretether.io import results

        def stages(message: str) -> None:  # the one-off steps, named on the page
            conn.send(("stage", {"stage": message}))

        stages(f"starting the {_what(kind)}")
        confinement = confined_to(roots) if roots else contextlib.nullcontext()
        with confinement:
            _run_workflow(
                api, results, kind, mission, request, folder, conn, (progress, cases), stages
            )
    except (Exception, KeyboardInterrupt) as exc:  # reported to the page
        if isinstance(exc, KeyboardInterrupt) and stopped:
            conn.send(("cancelled", None))
        elif isinstance(exc, MemoryError) or _near_limit(int(memory_mb) * 2**20):
            # an allocation refused shows as MemoryError, or as whatever the library that
            # asked makes of it (OpenBLAS's threads, an ImportError)
            conn.send(("failed", f"failed: memory limit ({memory_mb} MiB of address space; "
                       f"{type(exc).__name__}: {exc})"))  # fmt: skip
        else:
            conn.send(("failed", f"{type(exc).__name__}: {exc}"))
    finally:
        conn.send(("pid", os.getpid()))
        conn.close()


def _run_workflow(
    api: Any, results: Any, kind: str, mission: Any, request: dict[str, Any], folder: Path,
    conn: Any, progress: tuple[Callable[[Any], None], Callable[[int, int], None]],
    stages: Callable[[str], None],
) -> None:  # fmt: skip
    """The job's API call (``request``: its keyword arguments, :func:`baretether.web.requests.
    job_request`), its result sent on ``conn``; ``progress``: (a deorbit's, a batch's)."""
    days, cases = progress
    if kind == "deorbit":
        run = api.deorbit(
            mission, progress=days, folder=folder, command="deorbit (web page)", stages=stages
        )
        status = "cancelled" if run.result.status == "interrupted" else "done"
        conn.send((status, results.jsonable(run.summary.record)))
    elif kind == "optimize":
        api.optimize(
            mission, folder=folder, command="optimize (web page)", stages=stages,
            progress=cases, **request,
        )  # fmt: skip
        conn.send(("done", results.read_result(folder)[1]))
    else:
        batch = api.run_study(
            kind, mission, request["request"], out=folder, progress=cases, stages=stages,
            command=f"{_what(kind)} (web page)",
        )  # fmt: skip
        summary = {k: v for k, v in batch.summary.items() if k != "cases"}  # cases.csv has them
        conn.send(("cancelled" if batch.interrupted else "done", results.jsonable(summary)))


def _what(kind: str) -> str:
    """A job's kind in words ("deorbit", "optimization", a study's label)."""
    from baretether.studies.registry import STUDIES

    return STUDIES[kind].label if kind in STUDIES else {"optimize": "optimization"}.get(kind, kind)


def _near_limit(limit_bytes: int) -> bool:
    """Whether this process's peak address space came within 10 % of ``limit_bytes`` (Linux's
    /proc/self/status VmPeak; False where it cannot be read)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmPeak:"):
                return int(line.split()[1]) * 1024 > 0.9 * limit_bytes
    except (OSError, ValueError, IndexError):
        pass
    return False


def run_job(
    kind: str,
    mission: Any,
    request: dict[str, Any],
    folder: Path,
    on_progress: Callable[[dict[str, float]], None],
    should_stop: Callable[[], bool],
    limits: JobLimits = JobLimits(),
    roots: tuple[Path, ...] = (),
    over_budget: Callable[[], str | None] | None = None,
) -> JobOutcome:
    """Run one job in a child process and wait for it (module doc); never raises for what the
    job does. ``request``: the API's keyword arguments for it (:mod:`baretether.web.requests`);
    ``roots``: the folders the job may read files from (all, when empty);
    ``over_budget``: asked every :data:`BUDGET_POLL_S` while the job runs, a message when the
    project has passed its disk budget (the job is then terminated and fails with it)."""
    import multiprocessing

    ctx = multiprocessing.get_context("spawn")
    parent, child = ctx.Pipe()
    proc = ctx.Process(
        target=_job_main,
        args=(kind, mission, request, folder, child, limits.memory_mb, tuple(roots)),
        daemon=True,
    )
    proc.start()
    child.close()
    grace = 0.0 if kind == "optimize" else STOP_GRACE_S  # an optimization is ended, not stopped
    watch = _Watch(should_stop, over_budget)
    interrupt = kind not in ("deorbit", "optimize")  # a study: SIGINT, as Ctrl-C
    try:
        outcome, pid = _relay(proc, parent, on_progress, watch, grace, limits.timeout_s, interrupt)
    finally:
        proc.join(10.0)
        if proc.is_alive():
            proc.kill()
            proc.join()
        parent.close()
    if outcome is None:
        code = proc.exitcode
        # numba's LLVM aborts (SIGABRT) when an allocation fails; the kernel's OOM killer kills
        # (SIGKILL); OpenBLAS refused its threads' memory can crash (SIGSEGV: "pthread_create
        # failed", seen on a cold first run under a 600 MiB limit)
        memory_signals = (-6, -9, -11) if limits.memory_mb else ()
        why = f" (over its {limits.memory_mb} MiB memory limit?)" if code in memory_signals else ""
        return JobOutcome("failed", error=f"failed: the job's process ended with exit code "
                          f"{code}{why}", pid=pid)  # fmt: skip
    status, value = outcome
    if status == "failed":
        return JobOutcome("failed", error=str(value), pid=pid)
    return JobOutcome(status, result=value if isinstance(value, dict) else None, pid=pid)


BUDGET_POLL_S = 2.0
"""How often a running job's project is measured against its disk budget [s]."""


@dataclass
class _Watch:
    """What ends a job from outside: a stop request, or the project over its disk budget
    (measured at most every :data:`BUDGET_POLL_S`)."""

    should_stop: Callable[[], bool]
    over_budget: Callable[[], str | None] | None
    last_check: float = 0.0

    def budget_problem(self, now: float) -> str | None:
        if self.over_budget is None or now - self.last_check < BUDGET_POLL_S:
            return None
        self.last_check = now
        return self.over_budget()


def _relay(
    proc: Any,
    conn: Any,
    on_progress: Callable[[dict[str, float]], None],
    watch: _Watch,
    grace_s: float,
    timeout_s: float,
    interrupt: bool = False,
) -> tuple[tuple[str, Any] | None, int | None]:
    """Relay the child's messages until it has reported its end, died, been stopped or run out
    of time (terminated then): (its outcome or None, its pid). A stop is sent on the pipe (read
    at the child's next progress report) and, ``interrupt``, also as SIGINT (a study's case
    stops within a chunk of its propagation)."""
    start = time.monotonic()
    stop_sent: float | None = None
    outcome: tuple[str, Any] | None = None
    while True:
        if conn.poll(POLL_S):
            try:
                message, value = conn.recv()
            except (EOFError, OSError):
                return outcome, proc.pid
            if message in ("progress", "stage"):
                on_progress(value)
            elif message == "pid":
                return outcome, value
            else:
                outcome = (message, value)
            continue
        if not proc.is_alive():
            return outcome, proc.pid
        now = time.monotonic()
        if outcome is None and (problem := watch.budget_problem(now)) is not None:
            proc.terminate()
            return ("failed", f"failed: {problem}"), proc.pid
        if stop_sent is None and watch.should_stop():
            stop_sent = now
            with contextlib.suppress(BrokenPipeError, OSError):
                conn.send("stop")
            if interrupt:
                with contextlib.suppress(OSError):
                    os.kill(proc.pid, signal.SIGINT)
        if outcome is None and stop_sent is not None and now - stop_sent > grace_s:
            proc.terminate()
            return ("cancelled", None), proc.pid
        if outcome is None and now - start > timeout_s:
            proc.terminate()
            return ("failed", f"failed: time limit ({timeout_s:g} s)"), proc.pid
