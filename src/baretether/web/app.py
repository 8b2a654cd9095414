"""The web interface: BETsMA's control window (optimization and deorbiting modules) in a browser.

Why FastAPI with a small hand-written page: the computations are ordinary Python calls, so a thin
JSON API over them (FastAPI validates nothing itself: the mission schema does, exactly as the CLI
validates) plus one static page is all a browser needs; it adds no front-end build step, and
every asset is served from the installed packages (our page and Plotly's own bundled
``plotly.min.js``), never from the internet. Each job computes in a process of its own
(:mod:`baretether.web.jobs`, :mod:`baretether.web.worker`; a thread of the server only waits
for it), so the server keeps answering while they compute; each job writes an ordinary run
folder in the project, the same as the CLI's. The page's lists (figures, studies, downloads)
come from their registries through ``/api/catalogue``.
"""

from __future__ import annotations

from contextlib import asynccontextmanager
from importlib import resources
from pathlib import Path
from typing import Any

from baretether.config import mission_from_toml, mission_to_toml
from baretether.errors import MissionError
from baretether.io.results import ResultFileError, read_result
from baretether.user_files import UserFileError, confined_to, read_text
from baretether.web.form import form_schema
from baretether.web.jobs import MAX_QUEUED, PROJECT_BUDGET_MB, Jobs, QueueFullError
from baretether.web.middleware import BodyLimit, allowed_hosts
from baretether.web.paths import (
    allowed_file_roots,
    inside,
    mission_json,
    run_folder,
    web_mission,
    without_server_paths,
)
from baretether.web.requests import RequestError, job_kinds, job_request
from baretether.web.worker import JobLimits

__all__ = ["create_app", "form_schema"]

RUN_FILES = (
    "mission.toml",
    "history.csv",
    "summary.json",
    "optimum.json",
    "designs.csv",
    "report.html",
    "cases.csv",
)
"""A run's files the page offers (with its study's figures: :func:`downloads`)."""
MAX_CASE_ROWS = 500
"""Cases a batch's table on the page shows (the whole table is cases.csv)."""
MAX_PROBLEMS = 50
"""Problems reported for one request; the rest are counted."""
MAX_COMPARED_RUNS = 12
RESULT_NUMBERS: dict[str, list[tuple[str, str, float]]] = {
    "deorbit": [
        ("status", "status", 1.0),
        ("deorbit_time_days", "time to the final altitude [days]", 1.0),
        ("reentry_time_days", "time to re-entry [days]", 1.0),
        ("reentry_date_window", "re-entry date (90 % window, fitted drag)", 1.0),
        ("lifetime.meets_5_year_rule", "5-year rule (re-entry)", 1.0),
        ("lifetime.meets_25_year_rule", "25-year rule (re-entry)", 1.0),
        ("cut_probability", "cut probability 1 − e^(−N_c) [%]", 100.0),
        ("expected_cuts", "expected cuts N_c", 1.0),
        ("conductive_mass_ratio", "m_c/M_s [%]", 100.0),
        ("max_current_A", "I_max [A]", 1.0),
        ("max_voltage_V", "V_max [V]", 1.0),
        ("tether_system_mass_ratio", "m_T/M_s [%]", 100.0),
        ("stability.max_abs_growth_rate_1_s", "largest |Γ|, eq. 64's indicator [1/s]", 1.0),
        ("stability.shortest_e_folding_days", "its e-folding time 1/|Γ| [days]", 1.0),
        ("attitude.max_inplane_deg", "max in-plane libration [deg]", 1.0),
        ("attitude.max_outofplane_deg", "max out-of-plane libration [deg]", 1.0),
        ("attitude.contactor_closed_fraction", "contactor closed [%]", 100.0),
    ],
    "optimize": [
        ("optimal_L_over_h23", "optimal L/h^(2/3) [m^(1/3)]", 1.0),
        ("length_km", "length [km]", 1.0),
        ("width_cm", "width [cm]", 1.0),
        ("thickness_um", "thickness [µm]", 1.0),
        ("deorbit_time_days", "time to the final altitude (estimate) [days]", 1.0),
        ("cut_probability", "cut probability 1 − e^(−N_c) [%]", 100.0),
        ("expected_cuts", "expected cuts N_c", 1.0),
        ("conductive_mass_ratio", "m_c/M_s [%]", 100.0),
        ("system_mass_ratio", "m_T/M_s [%]", 100.0),
        ("energy_harvested_kWh", "energy harvested [kWh]", 1.0),
        ("energy_drawn_kWh", "energy drawn [kWh]", 1.0),
        ("requirement.status", "requirements, flown (averaged model)", 1.0),
        ("requirement.design.overrides", "lightest design meeting them", 1.0),
        ("requirement.design.tether_system_mass_kg", "its tether system mass [kg]", 1.0),
    ],
}
"""The numbers the page shows beside a run, by its kind: (the summary's key, dotted into a
nested one; label with unit; factor to that unit); a key the run's summary lacks is not shown
(an optimization's requirement, without requirements). A test checks each key against the
summaries a deorbit and an optimization with a requirement write."""


def downloads() -> tuple[str, ...]:
    """Every file a run folder may offer: :data:`RUN_FILES` and each study's figures."""
    from baretether.studies.registry import STUDIES

    figures = {f"{name}.png" for study in STUDIES.values() for name in study.figures}
    return RUN_FILES + tuple(sorted(figures))


def catalogue() -> dict[str, Any]:
    """The page's lists from their registries: a deorbit's figures (``io.plots.PLOT_TYPES``;
    ``rigid``: the rigid tether's own), an optimization's (``web.figures.DESIGN_TYPES``), every
    study (prefix, label, unit, figures), the files a run may offer, the numbers shown beside a
    run (:data:`RESULT_NUMBERS`), every history column (name, unit, meaning, label, which
    histories: ``mission.columns``) and an optimization's design inputs (the grids' fields,
    the requirements' keys, the time models)."""
    from baretether.api import TIME_MODELS
    from baretether.design.grids import DESIGN_FIELDS
    from baretether.design.requirements import KEYS
    from baretether.io.plots import PLOT_TYPES, plot_types_of
    from baretether.mission.columns import COLUMNS
    from baretether.studies.registry import STUDIES
    from baretether.web.figures import DESIGN_TYPES

    every_run = plot_types_of({})  # what any history draws; the rest needs a rigid tether's
    return {
        "plots": {
            "deorbit": list(every_run),
            "rigid": [k for k in PLOT_TYPES if k not in every_run],
            "optimize": list(DESIGN_TYPES),
        },
        "studies": [
            {
                "prefix": s.prefix,
                "label": s.label,
                "unit": s.unit,
                "figures": list(s.figures),
                "statement": s.statement,
                "request": {"kind": s.request.kind, "label": s.request.label,
                            "help": s.request.help, "most": s.request.most,
                            "auto": s.request.auto},
            }
            for s in STUDIES.values()
        ],
        "design": {
            "grid_fields": [{"name": k, "element": v} for k, v in DESIGN_FIELDS.items()],
            "requirements": [{"key": k, "meaning": v} for k, v in KEYS.items()],
            "time_models": list(TIME_MODELS),
        },
        "downloads": list(downloads()),
        "numbers": RESULT_NUMBERS,
        "columns": [
            {"name": c.name, "unit": c.unit, "meaning": c.meaning, "label": c.label,
             "histories": c.histories}
            for c in COLUMNS.values()
        ],
    }  # fmt: skip


def _scalar(value: Any) -> bool:
    return value is None or isinstance(value, str | int | float | bool)


def _problems(exc: MissionError) -> list[dict[str, str]]:
    out = [{"field": p.field, "message": str(p.message)} for p in exc.problems[:MAX_PROBLEMS]]
    if len(exc.problems) > MAX_PROBLEMS:
        out.append({"field": "", "message": f"and {len(exc.problems) - MAX_PROBLEMS} more"})
    return out


def create_app(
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
    from fastapi import FastAPI
    from starlette.middleware.trustedhost import TrustedHostMiddleware

    # no generated API docs: the page is the interface (and the schema would expose nothing more)
    project.mkdir(parents=True, exist_ok=True)
    jobs = Jobs(
        project, workers=workers, max_queued=max_queued, limits=limits, budget_mb=budget_mb,
        roots=allowed_file_roots(project),
    )  # fmt: skip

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
    _page_routes(app)
    _mission_routes(app, project)
    _job_routes(app, jobs, project)
    _run_routes(app, project)
    _file_routes(app, project)
    _figure_routes(app, project)
    return app


def _page_routes(app: Any) -> None:
    """The page, its script, the form's schema, the example mission and the page's lists."""
    from fastapi.responses import FileResponse, HTMLResponse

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

    @app.get("/api/catalogue")
    def lists() -> dict:
        return catalogue()

    @app.get("/api/example")
    def example() -> dict:
        from baretether.examples import example_text

        return mission_json(mission_from_toml(example_text("betsma_manual")))


def _mission_routes(app: Any, project: Path) -> None:
    """A mission from the form or a file: validated, as TOML, uploaded."""
    from fastapi.responses import JSONResponse, PlainTextResponse

    @app.post("/api/validate")
    def validate(payload: dict) -> JSONResponse:
        try:
            mission = web_mission(payload, project)
        except MissionError as exc:
            return JSONResponse({"ok": False, "problems": _problems(exc)})
        return JSONResponse({"ok": True, "mission": mission_json(mission)})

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
        return JSONResponse({"ok": True, "mission": mission_json(mission)})


def _job_routes(app: Any, jobs: Jobs, project: Path) -> None:
    """Start a job, follow it, cancel it."""
    from fastapi import HTTPException
    from fastapi.responses import JSONResponse

    @app.post("/api/jobs")
    def start(payload: dict) -> JSONResponse:
        kind = payload.get("kind")
        if kind not in job_kinds():
            raise HTTPException(400, f"kind = {kind!r}: one of {', '.join(job_kinds())}")
        try:
            mission = web_mission(payload.get("mission", {}), project)
        except MissionError as exc:
            return JSONResponse({"ok": False, "problems": _problems(exc)}, status_code=422)
        try:
            request = job_request(kind, mission, payload.get("request"))
        except RequestError as exc:
            problem = {"field": exc.field, "message": _problem_text(exc, project)}
            return JSONResponse({"ok": False, "problems": [problem]}, status_code=422)
        try:
            job = jobs.submit(kind, mission, request)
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


def _study_table(study: Any, view: Any) -> dict[str, Any] | None:
    """The study's own table as JSON (None when its summary or rows are not what the study
    wrote: edited or damaged, the cases are still shown)."""
    try:
        table = study.table(view.summary, view.rows, view.keys)
    except (KeyError, TypeError, ValueError):
        return None
    return {
        "title": table.title,
        "columns": [header for header, _ in table.columns],
        "rows": table.rows,
        "notes": table.notes,
        "wide": table.wide,
    }


def _problem_text(exc: Exception, project: Path) -> str:
    return str(exc).replace(str(project), "<project>")


def _run_routes(app: Any, project: Path) -> None:
    """The project's runs: the list, one run's numbers and files, a batch's cases, a file."""
    from fastapi import HTTPException

    @app.get("/api/runs")
    def runs() -> list:
        from baretether.io.results import list_runs

        out = []
        for folder in list_runs(project):
            entry: dict[str, Any] = {"name": folder.name}
            try:
                entry["result"] = without_server_paths(read_result(folder)[1], project)
            except ResultFileError as exc:  # one broken run does not hide the others
                entry["problem"] = _problem_text(exc, project)
            out.append(entry)
        return out

    @app.get("/api/runs/{name}")
    def run(name: str) -> dict:
        folder = run_folder(project, name)
        data: dict[str, Any] = {"name": name}
        try:
            data["result"] = without_server_paths(read_result(folder)[1], project)
        except ResultFileError as exc:
            data["problem"] = _problem_text(exc, project)
        try:
            with confined_to(allowed_file_roots(project)):  # the files it names: the project's
                text = read_text(folder / "mission.toml", "mission file")
                mission = mission_from_toml(text, source=f"{name}/mission.toml")
            data["mission"] = mission_json(mission)
        except (UserFileError, MissionError) as exc:
            data["problem"] = _problem_text(exc, project)
        data["files"] = [f for f in downloads() if (folder / f).exists()]
        return data

    @app.get("/api/runs/{name}/cases")
    def cases(name: str) -> dict:
        """A study's finished cases as a table (the columns: inputs first, then the key
        numbers; the first MAX_CASE_ROWS rows) and its study's own table."""
        from baretether.io.runs import batch_view

        folder = run_folder(project, name)
        try:
            read_result(folder)  # a summary of its own (no link followed), then the batch
            view = batch_view(folder)
            study = view.study
        except (OSError, ValueError, KeyError):  # ResultFileError and JSON errors: ValueErrors
            raise HTTPException(404, f"{name} is not a batch folder") from None
        rows = view.rows[:MAX_CASE_ROWS]
        columns = [k for k, v in (rows[0] if rows else {}).items() if _scalar(v)]
        return {
            "kind": view.kind,
            "label": study.label,
            "columns": columns,
            "rows": [[r.get(c) for c in columns] for r in rows],
            "finished": len(view.rows),
            "total": view.total_cases,
            "table": _study_table(study, view),
        }


def _file_routes(app: Any, project: Path) -> None:
    """A run's file (of :func:`downloads`), or its report made in memory."""
    from fastapi import HTTPException

    @app.get("/api/runs/{name}/file/{file}")
    def download(name: str, file: str, view: bool = False):
        from fastapi.responses import FileResponse, HTMLResponse

        folder = run_folder(project, name)
        if file == "report.html" and not (folder / file).exists():
            # a GET writes nothing into the project: the page of what the folder holds (its
            # own figures, no link followed), made in memory (`baretether report` writes one)
            from baretether.io.report import report_page

            figures = [p for p in sorted(folder.glob("*.png")) if inside(project, p, True)]
            try:
                page = report_page(folder, figures)
            except ResultFileError:
                raise HTTPException(404, f"{name} has no result to report") from None
            kind = "inline" if view else "attachment"  # ?view=1: shown in the page's frame
            disposition = f'{kind}; filename="{name}_report.html"'
            return HTMLResponse(page, headers={"Content-Disposition": disposition})
        if file not in downloads() or not inside(project, folder / file, regular_file=True):
            raise HTTPException(404, f"{file} is not in {name}")
        shown = "inline" if view and file == "report.html" else "attachment"
        return FileResponse(
            folder / file, filename=f"{name}_{file}", content_disposition_type=shown
        )


def _figure_routes(app: Any, project: Path) -> None:
    """A run's figure as Plotly JSON; several runs' overlaid."""
    from fastapi import HTTPException

    @app.get("/api/runs/{name}/plot/{kind}")
    def plot(name: str, kind: str) -> dict:
        from baretether.web.figures import figure

        folder = run_folder(project, name)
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
                fig = figure(run_folder(project, name), kind)
            except ValueError as exc:
                raise HTTPException(404, str(exc)) from None
            for trace in fig["data"]:
                trace["name"] = f"{name}: {trace.get('name', '')}"
                data.append(trace)
            layout = fig["layout"]
        layout["showlegend"] = True
        return {"data": data, "layout": layout}
