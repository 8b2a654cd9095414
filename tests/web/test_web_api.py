"""Web API (baretether.web.app) without a browser: schema, validation errors by field, a job."""

from __future__ import annotations

import re
import time
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("fastapi")
from fastapi.testclient import TestClient

from baretether.examples import example_text
from baretether.studies.registry import STUDIES
from baretether.web.app import create_app


@pytest.fixture
def client(tmp_path: Path) -> TestClient:
    return TestClient(create_app(tmp_path / "project"), base_url="http://127.0.0.1")


def test_page_and_assets_are_local(client: TestClient) -> None:
    page = client.get("/").text
    assert "/static/plotly.min.js" in page and "http://" not in page and "https://" not in page
    assert client.get("/static/plotly.min.js").status_code == 200


def test_schema_covers_the_mission(client: TestClient) -> None:
    schema = client.get("/api/schema").json()
    names = {f["name"] for f in schema["sections"]["tether"]}
    assert {"length_km", "width_cm", "thickness_um", "hollow_cathodes"} <= names
    units = {f["name"]: f["unit"] for f in schema["sections"]["orbit"]}
    assert units["inclination_deg"] == "deg"
    allowed = {f["name"]: f["allowed"] for f in schema["sections"]["orbit"]}
    assert allowed["inclination_deg"] == "≥ 0, ≤ 180"
    # the electrical architectures of issue 16, by the names scripts rely on
    circuit = {f["name"] for f in schema["sections"]["circuit"]}
    assert {
        "element",
        "mode",
        "supply_voltage_V",
        "supply_power_W",
        "resistance_ohm",
        "max_current_A",
        "emitter_duty_cycle",
        "emitter_period_s",
        "emitter_sunlight_only",
    } <= circuit
    coating = {f["name"] for f in schema["sections"]["coating"]}
    assert {"work_function_eV", "richardson_factor", "photoemission_A_m2"} <= coating
    assert "circuit" in schema["deorbit"] and "coating" in schema["deorbit"]


def test_a_tle_orbit_through_the_form(client: TestClient) -> None:
    """The TLE and the state vector are free lists in the form (JSON); a mission given by a
    TLE validates, and elements beside it are refused by name."""
    schema = client.get("/api/schema").json()
    kinds = {f["name"]: f["kind"] for f in schema["sections"]["orbit"]}
    assert kinds["tle"] == kinds["position_km"] == "list"
    mission = client.get("/api/example").json()
    for name in ("apogee_altitude_km", "eccentricity", "inclination_deg"):
        mission["orbit"].pop(name)
    mission["orbit"]["tle"] = [
        "1 28057U 03049A   06177.78615833  .00000060  00000-0  35940-4 0  1836",
        "2 28057  98.4283 247.6961 0000884  88.1964 271.9322 14.35478080140550",
    ]
    mission["epoch"]["start"] = "2006-07-01T00:00:00Z"
    assert client.post("/api/validate", json=mission).json()["ok"]
    mission["orbit"]["inclination_deg"] = 50.0
    result = client.post("/api/validate", json=mission).json()
    assert not result["ok"] and "orbit.tle" in result["problems"][0]["message"]


def test_validation_names_the_field(client: TestClient) -> None:
    mission = client.get("/api/example").json()
    mission["tether"]["width_cm"] = -1
    result = client.post("/api/validate", json=mission).json()
    assert not result["ok"]
    assert result["problems"][0]["field"] == "tether.width_cm"
    assert "> 0" in result["problems"][0]["message"]


def test_a_satellite_alone_through_the_form(client: TestClient) -> None:
    """Issue 44, item 5: a file without [tether] uploads; the form sends back its [tether] with
    the defaults and no dimension, which is still the satellite alone; one dimension given is
    a tape missing the others (named)."""
    text = example_text("betsma_manual")
    start = text.index("[tether]")
    bare = text[:start] + text[text.index("\n[", start + 1) + 1 :]
    uploaded = client.post("/api/upload", json={"text": bare}).json()
    assert uploaded["ok"], uploaded
    assert "tether" not in uploaded["mission"]
    form = dict(uploaded["mission"], tether={"material": "aluminium", "hollow_cathodes": 1,
                                             "length_km": None, "width_cm": ""})  # fmt: skip
    result = client.post("/api/validate", json=form).json()
    assert result["ok"] and "tether" not in result["mission"], result
    form["tether"]["length_km"] = 2.5
    result = client.post("/api/validate", json=form).json()
    fields = {p["field"] for p in result["problems"]}
    assert not result["ok"] and {"tether.width_cm", "tether.thickness_um"} <= fields


def test_job_runs_and_reopens(client: TestClient, tmp_path: Path) -> None:
    mission = client.get("/api/example").json()
    mission["numerics"].update(integrator="circular")
    job = client.post("/api/jobs", json={"kind": "deorbit", "mission": mission}).json()["job"]
    for _ in range(1500):  # up to 5 min: a cold cache is built first when run alone
        state = client.get(f"/api/jobs/{job}").json()
        if state["status"] not in ("queued", "running"):
            break
        time.sleep(0.2)
    assert state["status"] == "done", state
    run = client.get(f"/api/runs/{state['run']}").json()
    assert run["result"]["deorbit_time_days"] > 10
    figure = client.get(f"/api/runs/{state['run']}/plot/electrical").json()
    assert figure["data"] and "layout" in figure
    assert client.get(f"/api/runs/{state['run']}/file/history.csv").status_code == 200
    # the report of a folder without one is made in memory: a GET writes nothing (issue 31)
    folder = tmp_path / "project" / state["run"]
    before = sorted(p.name for p in folder.iterdir())
    report = client.get(f"/api/runs/{state['run']}/file/report.html")
    assert report.status_code == 200 and "deorbit_time_days" in report.text
    assert sorted(p.name for p in folder.iterdir()) == before
    toml = client.post("/api/toml", json=mission)
    assert toml.status_code == 200 and "[tether]" in toml.text


def test_a_broken_summary_does_not_break_the_run_list(tmp_path: Path) -> None:
    """Issue 18, defect 9: /api/runs lists the other runs and names the broken one's problem
    (with the project path hidden), never a 500."""
    project = tmp_path / "project"
    (project / "run_0001").mkdir(parents=True)
    (project / "run_0001" / "summary.json").write_text("[1, 2")
    (project / "run_0002").mkdir()
    (project / "run_0002" / "summary.json").write_text('{"status": "final-altitude"}')
    client = TestClient(create_app(project), base_url="http://127.0.0.1")
    reply = client.get("/api/runs")
    assert reply.status_code == 200
    runs = {r["name"]: r for r in reply.json()}
    assert runs["run_0002"]["result"]["status"] == "final-altitude"
    assert "not readable JSON" in runs["run_0001"]["problem"]
    assert str(tmp_path) not in reply.text


def _wait(client: TestClient, job: str, until, tries: int = 3000) -> dict:
    for _ in range(tries):  # up to 10 min: a cold cache is built first when run alone
        state = client.get(f"/api/jobs/{job}").json()
        if until(state):
            return state
        time.sleep(0.2)
    raise AssertionError(state)


def test_jobs_queue_cancel_and_stop_with_the_server(tmp_path: Path) -> None:
    """Issue 18, defect 10, and issue 31, item 2: with one worker a second job is "queued";
    cancelling it means it never runs; a job computes in a process of its own, not the server's;
    cancelling a running deorbit stops it at its next progress report, keeping what it computed
    (a run marked interrupted, as Ctrl-C in the CLI); a running optimization is cancelled too
    (its process terminated, no folder left); the server's shutdown cancels the rest."""
    import os

    app = create_app(tmp_path / "project")
    with TestClient(app, base_url="http://127.0.0.1") as client:  # with the app's lifespan
        mission = client.get("/api/example").json()
        # a slow decay (a short tape, a high orbit) for ten years: it runs until cancelled
        mission["orbit"].update(apogee_altitude_km=1400.0)
        mission["tether"].update(length_km=0.5)
        mission["numerics"].update(max_days=3650.0, stop="time")
        body = {"kind": "deorbit", "mission": mission}
        first, second = (client.post("/api/jobs", json=body).json()["job"] for _ in "12")
        assert client.get(f"/api/jobs/{second}").json()["status"] == "queued"
        assert client.post(f"/api/jobs/{second}/cancel").json()["status"] == "cancelled"
        running = _wait(client, first, lambda s: s["status"] == "running" and s["days"] > 0.0)
        assert running["stage"] and running["started"] > 0  # the page names what it does
        assert client.post(f"/api/jobs/{first}/cancel").json()["status"] == "cancelling"
        state = _wait(client, first, lambda s: s["status"] not in ("running", "cancelling"))
        assert state["status"] == "cancelled" and state["result"]["status"] == "interrupted"
        assert 0.0 < state["result"]["deorbit_time_days"] < 3650.0
        assert state["worker_pid"] != os.getpid()
        assert (tmp_path / "project" / state["run"]).is_dir()
        assert client.post("/api/jobs/nope/cancel").status_code == 404
        optimization = client.post("/api/jobs", json={"kind": "optimize", "mission": mission})
        job = optimization.json()["job"]
        _wait(client, job, lambda s: s["status"] == "running")
        assert client.post(f"/api/jobs/{job}/cancel").json()["status"] == "cancelling"
        assert _wait(client, job, lambda s: s["status"] != "cancelling")["status"] == "cancelled"
        assert not list((tmp_path / "project").glob("opt_*"))
        third = client.post("/api/jobs", json=body).json()["job"]
        _wait(client, third, lambda s: s["status"] == "running")
    # leaving the client ran the shutdown: the third job was stopped, the second never ran
    jobs = app.state.jobs
    assert jobs.get(third)["status"] in ("cancelled", "done")
    assert jobs.get(second)["status"] == "cancelled" and "run" not in jobs.get(second)


def test_a_job_beyond_its_limits_fails_and_leaves_no_run_folder(tmp_path: Path) -> None:
    """Issue 18, defect 5, and issue 31, item 3: a job over its time limit, or over its memory
    limit, is ended as failed, says which, and leaves no run folder (it would hold a mission and
    no results)."""
    from baretether.web.worker import JobLimits

    for limits, words in ((JobLimits(timeout_s=1.0), "time limit"),
                          (JobLimits(memory_mb=600), "memory limit")):  # fmt: skip
        project = tmp_path / words.replace(" ", "_")
        client = TestClient(create_app(project, limits=limits), base_url="http://127.0.0.1")
        mission = client.get("/api/example").json()
        job = client.post("/api/jobs", json={"kind": "deorbit", "mission": mission}).json()["job"]
        state = _wait(client, job, lambda s: s["status"] not in ("queued", "running"))
        assert state["status"] == "failed" and words in state["error"], state
        assert not list(project.glob("run_*"))


def test_web_and_cli_write_the_same_run_folder(tmp_path: Path) -> None:
    """Issue 17: one workflow and one folder writer (baretether.api, io.runs) under both shells:
    a deorbit from the web page and the same mission from the CLI give the same files, the same
    mission, history and summary; run.log differs only in its time stamps and command line."""
    from typer.testing import CliRunner

    from baretether.cli import app

    web = TestClient(create_app(tmp_path / "web"), base_url="http://127.0.0.1")
    mission = web.get("/api/example").json()
    mission["numerics"].update(integrator="circular", max_days=30.0)
    job = web.post("/api/jobs", json={"kind": "deorbit", "mission": mission}).json()["job"]
    for _ in range(1500):
        state = web.get(f"/api/jobs/{job}").json()
        if state["status"] not in ("queued", "running"):
            break
        time.sleep(0.2)
    assert state["status"] == "done", state
    web_folder = tmp_path / "web" / state["run"]
    cli_folder = tmp_path / "cli" / "run_0001"
    result = CliRunner().invoke(
        app, ["deorbit", str(web_folder / "mission.toml"), "--project", str(tmp_path / "cli")]
    )
    assert result.exit_code == 0, result.output
    names = sorted(p.name for p in web_folder.iterdir())
    assert names == sorted(p.name for p in cli_folder.iterdir())
    for name in names:
        if name not in ("run.log", ".claim"):  # the log's times, the claimant's pid
            assert (web_folder / name).read_bytes() == (cli_folder / name).read_bytes(), name

    def log(folder: Path) -> list[str]:
        return [line.split(" ", 1)[1] for line in (folder / "run.log").read_text().splitlines()]

    web_log, cli_log = log(web_folder), log(cli_folder)
    assert web_log[0] == "deorbit (web page)" and cli_log[0].startswith("deorbit ")
    assert web_log[1:] == cli_log[1:]


def test_form_labels_and_advanced_fields(client: TestClient) -> None:
    """Issue 30, item 7: every field has a label for people (from its doc, with the unit), the
    advanced ones are marked (folded on the page), and the deorbit form has the rigid tether's
    [attitude] section."""
    schema = client.get("/api/schema").json()
    fields = {f"{s}.{f['name']}": f for s, fs in schema["sections"].items() for f in fs}
    assert fields["tether.hc_potential_drop_V"]["label"] == (
        "Hollow-cathode potential drop |ΔV_HC| [V]"
    )
    assert fields["tether.length_km"]["label"] == "Conductive length L [km]"
    assert fields["masses.hc_flow_sccm"]["label"] == "Hollow-cathode flow [sccm]"
    # no label is a raw key ("hc_potential_drop_V"): words, and the unit in brackets
    assert not [k for k, f in fields.items() if re.fullmatch(r"[a-z0-9_]+", f["label"])]
    advanced = {k for k, f in fields.items() if f["advanced"]}
    assert {"tether.inert_length_ratio", "tether.density_kg_m3", "numerics.integrator",
            "tether.insulation_thickness_um", "masses.shell_mass_kg"} <= advanced  # fmt: skip
    assert not {"tether.length_km", "tether.width_cm", "orbit.altitude_km"} & advanced
    assert "attitude" in schema["deorbit"]


def test_axis_ranges_fit_their_data() -> None:
    """Issue 30, item 7: Plotly's autorange draws a constant series on its value ± 1 (an
    eccentricity of 0.005 on −1…1); the figures give each panel a range around its data."""
    from baretether.web.figures import fitted_range

    lo, hi = fitted_range([0.005] * 10)
    assert 0.004 < lo < 0.005 < hi < 0.006
    lo, hi = fitted_range([700.0, 800.0, float("nan")])
    assert lo == pytest.approx(695.0) and hi == pytest.approx(805.0)
    assert fitted_range([0.0, 0.0]) == [-1.0, 1.0]
    assert fitted_range([float("nan")]) is None


def test_a_batch_folders_cases(client: TestClient, tmp_path: Path) -> None:
    """GET /api/runs/NAME/cases: a batch folder's cases as columns and rows (inputs, numbers);
    a run folder is not a batch (404)."""
    import json

    from baretether.config import mission_from_toml
    from baretether.examples import example_text
    from baretether.io import results, runs

    project = tmp_path / "project"
    folder = results.new_run_folder(project, "scan")
    results.write_mission(folder, mission_from_toml(example_text("betsma_manual")))
    rows = [{"case": k, "tether.length_km": 2.0 + k, "status": "reentered",
             "deorbit_time_days": 100.0 / (k + 1), "reentry_time_days": 110.0 / (k + 1),
             "cut_probability": 0.01, "notes": ["x"]}
            for k in range(3)]  # fmt: skip
    (folder / "cases").mkdir()
    for row in rows:
        (folder / "cases" / f"case_{row['case']:04d}.json").write_text(json.dumps(row))
    runs.write_batch_results(folder, STUDIES["scan"], ["tether.length_km"], rows, 4, False)
    table = client.get(f"/api/runs/{folder.name}/cases").json()
    assert table["columns"] == ["case", "tether.length_km", "status", "deorbit_time_days",
                                "reentry_time_days", "cut_probability"]  # fmt: skip
    assert table["rows"][1] == [1, 3.0, "reentered", 50.0, 55.0, 0.01]
    assert (table["finished"], table["total"], table["kind"]) == (3, 4, "scan")
    run = results.new_run_folder(project, "run")
    results.write_mission(run, mission_from_toml(example_text("betsma_manual")))
    assert client.get(f"/api/runs/{run.name}/cases").status_code == 404


def test_the_page_lists_come_from_their_registries(client: TestClient) -> None:
    """Issue 41, items 2 and 5: /api/catalogue serves the figure kinds (io.plots.PLOT_TYPES,
    web.figures.DESIGN_TYPES), every study of the registry with its figures (each one a
    function of io.plots.BATCH_FIGURES, each one downloadable) and the page holds no copy of
    those lists (a new figure or study reaches the page with no edit of it)."""
    from importlib import resources

    from baretether.io.plots import BATCH_FIGURES, PLOT_TYPES
    from baretether.web.figures import DESIGN_TYPES

    lists = client.get("/api/catalogue").json()
    plots = lists["plots"]
    assert sorted(plots["deorbit"] + plots["rigid"]) == sorted(PLOT_TYPES)
    assert "power" in plots["deorbit"] and plots["rigid"] == ["libration"]
    assert plots["optimize"] == list(DESIGN_TYPES)
    assert [s["prefix"] for s in lists["studies"]] == list(STUDIES)
    for study in lists["studies"]:
        assert study["label"] == STUDIES[study["prefix"]].label
        for name in study["figures"]:
            assert name in BATCH_FIGURES and f"{name}.png" in lists["downloads"]
    page = resources.files("baretether.web").joinpath("index.html").read_text("utf-8")
    for name in [*PLOT_TYPES, *DESIGN_TYPES, *BATCH_FIGURES]:
        assert f'"{name}"' not in page and f"{name}.png" not in page, name
    for prefix in STUDIES:
        assert f'"{prefix}_"' not in page, prefix


def test_the_numbers_beside_a_run_are_in_its_summary() -> None:
    """Issue 41, item 5: every number the page shows beside a run (web.app.RESULT_NUMBERS,
    served in /api/catalogue) is a key of what a deorbit (a rigid tether's, for the attitude's
    numbers) and an optimization write: a number, or (issue 38) the status and the rules'
    verdicts (a word, True/False, None: undecided) and a time to re-entry (None: not within)."""
    import baretether as bt
    from baretether.io.runs import deorbit_record
    from baretether.mission.deorbit import run_deorbit
    from baretether.web.app import RESULT_NUMBERS

    m = bt.load_mission(bt.example(), ['models.attitude="rigid"', "numerics.max_days=0.2",
                                       'numerics.stop="time"'])  # fmt: skip
    deorbit = deorbit_record(m, run_deorbit(m))
    optimum = bt.optimize(bt.example(), require=["reentry_years<=5"]).optimum
    for kind, summary in (("deorbit", deorbit), ("optimize", optimum)):
        for key, label, scale in RESULT_NUMBERS[kind]:
            value: Any = summary
            for part in key.split("."):
                value = value[part]
            words = key in ("status", "reentry_time_days", "reentry_date_window") or (
                key.startswith("lifetime.") or key == "requirement.status"
            )
            allowed = (float, int, str, bool, type(None)) if words else (float, int)
            if key.endswith(".overrides"):  # the design as the mission keys it sets
                allowed = (list,)
            assert isinstance(value, allowed) and label and scale > 0, (kind, key)


def test_a_study_job_refused_by_field_and_stopped_midway(tmp_path: Path) -> None:
    """Issue 42, item 1: POST /api/jobs runs every study of the registry (the previous main
    answered 400 "kind must be 'deorbit' or 'optimize'"). A refused request names its field,
    the value and what is allowed, before anything is queued; a study stopped while its first
    case propagates (a ten-year DROMO case: the stop reaches it as a SIGINT, as Ctrl-C reaches
    the CLI's) ends "cancelled" within the grace, with its folder, summary and no case written
    as finished."""
    import json

    app = create_app(tmp_path / "project")
    with TestClient(app, base_url="http://127.0.0.1") as client:
        mission = client.get("/api/example").json()
        refused = {
            "scan": ({"params": ["tether.length_km=2:3"]}, "request.params", "START:STOP:STEP"),
            "mc": ({"samples": 3}, "request", "[uncertainty.vary] is empty"),
            "cmp": ({"samples": 0}, "request.samples", "or auto"),
            "optimize": ({"require": ["lifetime<5"]}, "request.require", "reentry_years"),
        }
        for kind, (request, field, words) in refused.items():
            reply = client.post("/api/jobs", json={"kind": kind, "mission": mission,
                                                   "request": request})  # fmt: skip
            assert reply.status_code == 422, (kind, reply.text)
            (problem,) = reply.json()["problems"]
            assert problem["field"] == field and words in problem["message"], (kind, problem)
        assert not list((tmp_path / "project").iterdir())  # nothing queued, no folder
        wrong = client.post("/api/jobs", json={"kind": "sweep", "mission": mission})
        assert wrong.status_code == 400 and "scan, mc, cmp" in wrong.json()["detail"]
        mission["orbit"].update(apogee_altitude_km=1400.0)
        mission["tether"].update(length_km=0.5)
        mission["numerics"].update(max_days=3650.0, stop="time")
        body = {"kind": "scan", "mission": mission,
                "request": {"params": ["tether.length_km=0.5:1.0:0.5"]}}  # fmt: skip
        job = client.post("/api/jobs", json=body).json()["job"]
        _wait(client, job, lambda s: s["status"] == "running" and s.get("total") == 2)
        time.sleep(3.0)  # into the first case's propagation
        assert client.post(f"/api/jobs/{job}/cancel").json()["status"] == "cancelling"
        state = _wait(client, job, lambda s: s["status"] not in ("running", "cancelling"))
        assert state["status"] == "cancelled", state
        folder = tmp_path / "project" / state["run"]
        summary = json.loads((folder / "summary.json").read_text())
        assert summary["kind"] == "scan" and summary["complete"] is False
        assert summary["finished_cases"] == 0 and summary["total_cases"] == 2
        assert not list((folder / "cases").glob("case_*.json"))
