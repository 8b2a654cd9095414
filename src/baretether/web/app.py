"""The web interface: BETsMA's control window (optimization and deorbiting modules) in a browser.

Why FastAPI with a small hand-written page: the computations are ordinary Python calls, so a thin
JSON API over them (FastAPI validates nothing itself: the mission schema does, exactly as the CLI
validates) plus one static page is all a browser needs; it adds no front-end build step, and
every asset is served from the installed packages (our page and Plotly's own bundled
``plotly.min.js``), never from the internet. Each job computes in a process of its own
(:mod:`baretether.web.worker`; a thread of the server only waits for it), so the server keeps
answering while they compute; each job writes an ordinary run folder in the project, the same as
the CLI's.
"""

from __future__ import annotations

import shutil
import threading
import time
import uuid
from concurrent.futures import ThreadPoolExecutor
from contextlib import asynccontextmanager
from importlib import resources
from pathlib import Path
from typing import Any

from baretether.config import Mission, mission_from_dict, mission_from_toml, mission_to_toml
from baretether.errors import MissionError, Problem
from baretether.io.results import ResultFileError, read_result
from baretether.user_files import UserFileError, confined_to, read_text
from baretether.web.form import form_schema
from baretether.web.worker import JobLimits, JobOutcome, run_job

DOWNLOADS = (
    "mission.toml",
    "history.csv",
    "summary.json",
    "optimum.json",
    "designs.csv",
    "report.html",
    "cases.csv",
    "reentry_cdf.png",
    "histograms.png",
    "scan_curve.png",
    "scan_map.png",
)


MAX_CASE_ROWS = 500
"""Cases a batch's table on the page shows (the whole table is cases.csv)."""


def _scalar(value: Any) -> bool:
    return value is None or isinstance(value, str | int | float | bool)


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
    interrupted; an optimization, or a deorbit that does not stop in time, is terminated. A job
    beyond ``limits`` (time, address space) ends as "failed: time limit" / "failed: memory
    limit". :meth:`shutdown` cancels everything (the server's Ctrl-C)."""

    def __init__(
        self,
        project: Path,
        workers: int = 1,
        max_queued: int = MAX_QUEUED,
        kept_finished: int = KEPT_FINISHED,
        limits: JobLimits | None = None,
        budget_mb: float = PROJECT_BUDGET_MB,
    ):
        self.project = project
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

    def submit(self, kind: str, mission: Mission) -> str:
        """Queue a job; QueueFullError when ``max_queued`` jobs already wait or the project is
        over its disk budget (the run folders of finished jobs are never touched: only their
        records here are pruned). A running job that takes the project past the budget is
        stopped (:func:`baretether.web.worker.run_job`'s ``over_budget``)."""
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
        self.pool.submit(self._run, job, kind, mission)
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

    def _run(self, job: str, kind: str, mission: Mission) -> None:
        from baretether.io import results

        with self.lock:
            if self.stop[job].is_set():
                return  # cancelled while queued
            self.state[job].update(status="running", started=time.time())
        stop = self.stop[job]
        folder = results.new_run_folder(self.project, "run" if kind == "deorbit" else "opt")
        try:
            outcome = run_job(
                kind,
                mission,
                folder,
                on_progress=lambda report: self._update(job, **report),
                should_stop=stop.is_set,
                limits=self.limits,
                roots=allowed_file_roots(self.project),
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


MAX_BODY_BYTES = 1 << 20
"""Largest request body (a mission is a few kB; this bounds what a request can make us parse)."""
MAX_PROBLEMS = 50
"""Problems reported for one request; the rest are counted."""
MAX_COMPARED_RUNS = 12
LOOPBACK_HOSTS = ("127.0.0.1", "localhost", "::1")


def _problems(exc: MissionError) -> list[dict[str, str]]:
    out = [{"field": p.field, "message": str(p.message)} for p in exc.problems[:MAX_PROBLEMS]]
    if len(exc.problems) > MAX_PROBLEMS:
        out.append({"field": "", "message": f"and {len(exc.problems) - MAX_PROBLEMS} more"})
    return out


class BodyLimit:
    """ASGI middleware: a request body longer than ``limit`` bytes gets 413, counted as it
    arrives (a missing or false Content-Length does not get around it)."""

    def __init__(self, app: Any, limit: int = MAX_BODY_BYTES) -> None:
        self.app, self.limit = app, limit

    async def __call__(self, scope: dict, receive: Any, send: Any) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        declared = dict(scope.get("headers") or []).get(b"content-length")
        if declared is not None and declared.isdigit() and int(declared) > self.limit:
            await _reply_413(send)
            return
        seen = 0

        async def counted() -> dict:
            nonlocal seen
            message = await receive()
            seen += len(message.get("body", b""))
            if seen > self.limit:
                raise _BodyTooLargeError
            return message

        try:
            await self.app(scope, counted, send)
        except _BodyTooLargeError:
            await _reply_413(send)


class _BodyTooLargeError(Exception):
    pass


async def _reply_413(send: Any) -> None:
    body = b'{"detail": "request body too large"}'
    headers = [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode())]
    await send({"type": "http.response.start", "status": 413, "headers": headers})
    await send({"type": "http.response.body", "body": body})


def allowed_hosts(bound: str) -> list[str]:
    """Host headers the server answers: the loopback names when bound to loopback (a page on
    another site cannot reach it by DNS rebinding), else the bound address too; "*" only for a
    wildcard bind (0.0.0.0, ::), which the user chose to expose."""
    if bound in ("0.0.0.0", "::"):
        return ["*"]
    return sorted({*LOOPBACK_HOSTS, bound})


def create_app(  # noqa: C901 (its routes, each small)
    project: Path,
    host: str = "127.0.0.1",
    token: str | None = None,
    max_queued: int = MAX_QUEUED,
    workers: int = 1,
    limits: JobLimits | None = None,
    budget_mb: float = PROJECT_BUDGET_MB,
):
    """The FastAPI application serving the page and the JSON API for one project folder, bound
    to ``host`` (which sets the Host headers it answers); with ``token``, every request but
    ``/health`` must carry it (:mod:`baretether.web.auth`; ``serve`` always gives one unless
    told not to)."""
    from fastapi import FastAPI, HTTPException
    from fastapi.responses import FileResponse, HTMLResponse, JSONResponse, PlainTextResponse
    from starlette.middleware.trustedhost import TrustedHostMiddleware

    # no generated API docs: the page is the interface (and the schema would expose nothing more)
    project.mkdir(parents=True, exist_ok=True)
    jobs = Jobs(project, workers=workers, max_queued=max_queued, limits=limits, budget_mb=budget_mb)

    @asynccontextmanager
    async def lifespan(_app):
        yield
        jobs.shutdown()  # Ctrl-C on the server: running deorbits stop and keep what they computed

    app = FastAPI(
        title="baretether", docs_url=None, redoc_url=None, openapi_url=None, lifespan=lifespan
    )
    app.add_middleware(TrustedHostMiddleware, allowed_hosts=allowed_hosts(host))
    app.add_middleware(BodyLimit)
    if token is not None:  # outermost: nothing is read before the token is checked
        from baretether.web.auth import TokenGate

        app.add_middleware(TokenGate, token=token)
    app.state.jobs = jobs

    @app.get("/health")
    def health() -> dict:
        """The one route without a token: is the server up."""
        return {"ok": True}

    @app.get("/", response_class=HTMLResponse)
    def index() -> str:
        return resources.files("baretether.web").joinpath("index.html").read_text("utf-8")

    @app.get("/static/plotly.min.js")
    def plotly_js() -> FileResponse:
        import plotly

        path = Path(plotly.__file__).parent / "package_data" / "plotly.min.js"
        return FileResponse(path, media_type="application/javascript")

    @app.get("/api/schema")
    def schema() -> dict:
        return form_schema()

    @app.get("/api/example")
    def example() -> dict:
        from baretether.examples import example_text

        return _mission_json(mission_from_toml(example_text("betsma_manual")))

    @app.post("/api/validate")
    def validate(payload: dict) -> JSONResponse:
        try:
            mission = web_mission(payload, project)
        except MissionError as exc:
            return JSONResponse({"ok": False, "problems": _problems(exc)})
        return JSONResponse({"ok": True, "mission": _mission_json(mission)})

    @app.post("/api/jobs")
    def start(payload: dict) -> JSONResponse:
        kind = payload.get("kind")
        if kind not in ("deorbit", "optimize"):
            raise HTTPException(400, "kind must be 'deorbit' or 'optimize'")
        try:
            mission = web_mission(payload.get("mission", {}), project)
        except MissionError as exc:
            return JSONResponse({"ok": False, "problems": _problems(exc)}, status_code=422)
        try:
            job = jobs.submit(kind, mission)
        except QueueFullError as exc:
            raise HTTPException(429, str(exc)) from None
        return JSONResponse({"ok": True, "job": job})

    @app.get("/api/jobs/{job}")
    def status(job: str) -> dict:
        state = jobs.get(job)
        if state is None:
            raise HTTPException(404, "no such job")
        return state

    @app.post("/api/jobs/{job}/cancel")
    def cancel(job: str) -> dict:
        try:
            state = jobs.cancel(job)
        except ValueError as exc:
            raise HTTPException(409, str(exc)) from None
        if state is None:
            raise HTTPException(404, "no such job")
        return state

    @app.get("/api/runs")
    def runs() -> list:
        from baretether.io.results import list_runs

        out = []
        for folder in list_runs(project):
            entry: dict[str, Any] = {"name": folder.name}
            try:
                entry["result"] = without_server_paths(read_result(folder)[1], project)
            except ResultFileError as exc:  # one broken run does not hide the others
                entry["problem"] = str(exc).replace(str(project), "<project>")
            out.append(entry)
        return out

    @app.get("/api/runs/{name}")
    def run(name: str) -> dict:
        folder = _folder(project, name)
        data: dict[str, Any] = {"name": name}
        try:
            data["result"] = without_server_paths(read_result(folder)[1], project)
        except ResultFileError as exc:
            data["problem"] = str(exc).replace(str(project), "<project>")
        try:
            with confined_to(allowed_file_roots(project)):  # the files it names: the project's
                text = read_text(folder / "mission.toml", "mission file")
                mission = mission_from_toml(text, source=f"{name}/mission.toml")
            data["mission"] = _mission_json(mission)
        except (UserFileError, MissionError) as exc:
            data["problem"] = str(exc).replace(str(project), "<project>")
        data["files"] = [f for f in DOWNLOADS if (folder / f).exists()]
        return data

    @app.get("/api/runs/{name}/cases")
    def cases(name: str) -> dict:
        """A batch folder's finished cases (scan, Monte Carlo, compliance) as a table: the
        columns (inputs first, then the key numbers) and the first MAX_CASE_ROWS rows."""
        from baretether.io.runs import batch_view

        folder = _folder(project, name)
        try:
            read_result(folder)  # a summary of its own (no link followed), then the batch
            view = batch_view(folder)
        except (OSError, ValueError, KeyError):  # ResultFileError and JSON errors: ValueErrors
            raise HTTPException(404, f"{name} is not a batch folder") from None
        rows = view.rows[:MAX_CASE_ROWS]
        columns = [k for k, v in (rows[0] if rows else {}).items() if _scalar(v)]
        return {
            "kind": view.kind,
            "columns": columns,
            "rows": [[r.get(c) for c in columns] for r in rows],
            "finished": len(view.rows),
            "total": view.total_cases,
        }

    @app.get("/api/runs/{name}/plot/{kind}")
    def plot(name: str, kind: str) -> dict:
        from baretether.web.figures import figure

        folder = _folder(project, name)
        try:
            return figure(folder, kind)
        except ValueError as exc:
            raise HTTPException(404, str(exc)) from None

    @app.get("/api/compare/{kind}")
    def compare(kind: str, runs: str) -> dict:
        """One figure with the given runs overlaid (comma-separated run names)."""
        from baretether.web.figures import figure

        names = [r for r in runs.split(",") if r]
        if len(names) > MAX_COMPARED_RUNS:
            raise HTTPException(400, f"at most {MAX_COMPARED_RUNS} runs can be compared")
        data, layout = [], {}
        for name in names:
            try:
                fig = figure(_folder(project, name), kind)
            except ValueError as exc:
                raise HTTPException(404, str(exc)) from None
            for trace in fig["data"]:
                trace["name"] = f"{name}: {trace.get('name', '')}"
                data.append(trace)
            layout = fig["layout"]
        layout["showlegend"] = True
        return {"data": data, "layout": layout}

    @app.get("/api/runs/{name}/file/{file}")
    def download(name: str, file: str):
        folder = _folder(project, name)
        if file == "report.html" and not (folder / file).exists():
            # a GET writes nothing into the project: the page of what the folder holds (its
            # own figures, no link followed), made in memory (`baretether report` writes one)
            from baretether.io.report import html_report

            figures = [p for p in sorted(folder.glob("*.png")) if _inside(project, p, True)]
            try:
                page = html_report(folder, figures)
            except ResultFileError:
                raise HTTPException(404, f"{name} has no result to report") from None
            disposition = f'attachment; filename="{name}_report.html"'
            return HTMLResponse(page, headers={"Content-Disposition": disposition})
        if file not in DOWNLOADS or not _inside(project, folder / file, regular_file=True):
            raise HTTPException(404, f"{file} is not in {name}")
        return FileResponse(folder / file, filename=f"{name}_{file}")

    @app.post("/api/toml", response_class=PlainTextResponse)
    def to_toml(payload: dict) -> PlainTextResponse:
        try:
            mission = web_mission(payload, project)
        except MissionError as exc:
            return PlainTextResponse(str(exc), status_code=422)
        return PlainTextResponse(mission_to_toml(mission))

    @app.post("/api/upload")
    def upload(payload: dict) -> JSONResponse:
        from baretether.config.toml_io import parse_toml

        try:
            mission = web_mission(parse_toml(str(payload.get("text", "")), "upload"), project)
        except MissionError as exc:
            return JSONResponse({"ok": False, "problems": _problems(exc)})
        return JSONResponse({"ok": True, "mission": _mission_json(mission)})

    return app


MAX_RUN_NAME = 64
"""Longest run name the routes look up (run folders are ``kind_NNNN`` or a user's ``--out``)."""


def _folder(project: Path, name: str) -> Path:
    from fastapi import HTTPException

    folder = project / name
    if (
        len(name) > MAX_RUN_NAME
        or "/" in name
        or "\x00" in name
        or ".." in name
        or not _inside(project, folder)
        or not _inside(project, folder / "mission.toml", regular_file=True)
    ):
        raise HTTPException(404, f"no run {name[:MAX_RUN_NAME]!r}")
    return folder


def _inside(project: Path, path: Path, regular_file: bool = False) -> bool:
    """Whether ``path`` exists, is no symlink and resolves inside the project (a regular file
    when asked): the server shows nothing a link in the project points to. A name the file
    system refuses (too long, a NUL byte) is not inside."""
    try:
        if path.is_symlink() or not path.exists():
            return False
        if not path.resolve().is_relative_to(project.resolve()):
            return False
        return path.is_file() if regular_file else True
    except (OSError, ValueError):
        return False


def without_server_paths(value: Any, project: Path, depth: int = 0) -> Any:
    """A run's result as the page may show it: a path on the server is shown as
    ``<project>/…`` inside the project, else by its file name alone (the server's folders are
    nobody's business)."""
    if depth > 32:
        return None
    if isinstance(value, dict):
        return {k: without_server_paths(v, project, depth + 1) for k, v in value.items()}
    if isinstance(value, list):
        return [without_server_paths(v, project, depth + 1) for v in value]
    if isinstance(value, str) and value.startswith("/") and "/" in value[1:]:
        root = str(project.resolve())
        if value.startswith(root + "/"):
            return "<project>" + value[len(root) :]
        return Path(value).name
    return value


def _mission_json(mission: Mission) -> dict:
    """The mission as JSON-able nested dicts (dates as ISO strings)."""
    from baretether.config import mission_to_dict
    from baretether.io.results import jsonable

    data = mission_to_dict(mission)
    data.pop("uncertainty", None)
    return jsonable(data)


def allowed_file_roots(project: Path) -> tuple[Path, Path]:
    """The folders a web request's mission may name files in: the project and the package's own
    data (the shipped space-weather record)."""
    import baretether

    return project.resolve(), (Path(baretether.__file__).parent / "data").resolve()


def web_mission(data: Any, project: Path) -> Mission:
    """The mission of a web request, validated as the CLI validates it, except that every file
    field (:func:`baretether.config.fields.file_fields`) must name a regular file inside the
    project folder (resolved: no link or ``..`` leads out), and every read is confined there
    (:func:`baretether.user_files.confined_to`): the server reads nothing else, and its answer
    is the same whether a path outside exists or not."""
    from baretether.config.fields import file_fields
    from baretether.user_files import confined_path

    if not isinstance(data, dict):
        raise MissionError("request", [Problem("", "the mission must be a JSON object")])
    cleaned = _clean(data)
    roots = allowed_file_roots(project)
    problems = []
    for dotted, _kind in file_fields(Mission):
        section, key = dotted.split(".")
        values = cleaned.get(section)
        if not isinstance(values, dict) or values.get(key) is None:
            continue
        given = str(values[key])
        inside = confined_path(_joined(roots[0], given), roots) if given else None
        if inside is not None:
            values[key] = str(inside)
        else:
            problems.append(
                Problem(
                    dotted,
                    "must name a file inside the project folder (put the file there); "
                    f"{given[:80]!r} is not one",
                )
            )
    if problems:
        raise MissionError("request", problems)
    with confined_to(roots):
        return mission_from_dict(cleaned, base_dir=roots[0])


def _joined(root: Path, given: str) -> str:
    """``given`` relative to ``root`` (an absolute path stays itself)."""
    return str(root / given)


def _clean(payload: dict) -> dict:
    """Form values as the mission schema expects them: empty fields left out."""
    out: dict[str, Any] = {}
    for section, values in (payload or {}).items():
        if not isinstance(values, dict):
            out[section] = values
            continue
        kept = {}
        for key, value in values.items():
            if value is None or value == "":
                continue
            if isinstance(value, dict):
                value = {k: v for k, v in value.items() if v not in (None, "")}
                if not value:
                    continue
            kept[key] = value
        out[section] = kept
    return out
