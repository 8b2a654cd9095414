"""A token on every request (issue 31, item 1): the server answers 401 without it, takes it as
a Bearer header or as the cookie the page's ``/?token=`` link sets, refuses a cookie-only
request that changes state from another origin, and keeps ``/health`` open. ``serve`` refuses
``--no-token`` on a non-loopback address and prints the URL with a token."""

from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("fastapi")
from fastapi.testclient import TestClient
from typer.testing import CliRunner

from baretether.web.app import create_app

TOKEN = "t0ken-for-the-tests-0123456789"


@pytest.fixture
def client(tmp_path: Path) -> TestClient:
    app = create_app(tmp_path / "project", token=TOKEN)
    return TestClient(app, base_url="http://127.0.0.1", follow_redirects=False)


def test_every_route_but_health_needs_the_token(client: TestClient) -> None:
    assert client.get("/health").status_code == 200
    for path in ("/", "/api/runs", "/api/schema", "/static/plotly.min.js"):
        answer = client.get(path)
        assert answer.status_code == 401 and "token" in answer.json()["detail"]
    assert client.get("/api/runs", headers={"Authorization": "Bearer wrong"}).status_code == 401
    assert client.get("/?token=wrong").status_code == 401
    ok = client.get("/api/runs", headers={"Authorization": f"Bearer {TOKEN}"})
    assert ok.status_code == 200 and ok.json() == []


def test_the_link_sets_a_strict_cookie(client: TestClient) -> None:
    answer = client.get(f"/?token={TOKEN}")
    assert answer.status_code == 303 and answer.headers["location"] == "/"
    cookie = answer.headers["set-cookie"]
    assert "HttpOnly" in cookie and "SameSite=Strict" in cookie
    assert client.get("/").status_code == 200  # the client keeps the cookie
    assert client.get("/api/runs").status_code == 200


def test_a_cookie_only_change_from_another_origin_is_refused(client: TestClient) -> None:
    client.get(f"/?token={TOKEN}")
    body = {"satellite": {"mass_kg": 500}}
    foreign = client.post("/api/validate", json=body, headers={"Origin": "http://127.0.0.1:9999"})
    assert foreign.status_code == 403
    assert client.post("/api/validate", json=body).status_code == 403  # no Origin at all
    own = client.post("/api/validate", json=body, headers={"Origin": "http://127.0.0.1"})
    assert own.status_code == 200
    bearer = TestClient(client.app, base_url="http://127.0.0.1")
    with_header = bearer.post("/api/validate", json=body,
                              headers={"Authorization": f"Bearer {TOKEN}"})  # fmt: skip
    assert with_header.status_code == 200  # an API client: the header is enough


def test_serve_prints_a_token_and_refuses_no_token_off_loopback(monkeypatch) -> None:
    import uvicorn

    from baretether.cli import app

    seen = {}
    monkeypatch.setattr(uvicorn, "run", lambda application, **kw: seen.update(kw, app=application))
    runner = CliRunner()
    result = runner.invoke(app, ["serve", "--port", "8123"])
    assert result.exit_code == 0, result.output
    assert "http://127.0.0.1:8123/?token=" in result.output
    printed = result.output.split("?token=")[1].split()[0]
    assert len(printed) >= 32  # 24 random bytes, URL-safe
    refused = runner.invoke(app, ["serve", "--host", "0.0.0.0", "--no-token"])
    assert refused.exit_code == 2 and "--no-token" in refused.output
    given = runner.invoke(app, ["serve", "--host", "0.0.0.0"], env={"BARETETHER_TOKEN": TOKEN})
    assert given.exit_code == 0 and f"?token={TOKEN}" in given.output
    assert "reachable from other machines" in given.output


def test_no_route_is_forgotten(client: TestClient) -> None:
    """Every route the app has (enumerated, so a new one cannot be missed) answers 401 without
    the token, whatever its method; /health alone answers."""
    import re

    checked = 0
    for route in client.app.routes:
        path = getattr(route, "path", None)
        methods = getattr(route, "methods", None) or {"GET"}
        if path is None:
            continue
        concrete = re.sub(r"\{[^}]+\}", "x", path)
        for method in methods - {"HEAD"}:
            answer = client.request(method, concrete)
            expected = 200 if path == "/health" else 401
            assert answer.status_code == expected, (method, path, answer.status_code)
            checked += 1
    assert checked >= 15


def test_the_queue_is_bounded_and_finished_records_pruned(tmp_path: Path, monkeypatch) -> None:
    """Issue 31, item 3 (part): beyond ``max_queued`` waiting jobs a POST gets a 429 with the
    numbers; finished job records beyond ``kept_finished`` are forgotten, oldest first (their
    run folders are not touched). The pool is stubbed: no job computes here."""
    import threading

    from baretether.web.jobs import Jobs

    jobs = Jobs(tmp_path / "p", workers=1, max_queued=2, kept_finished=2)
    monkeypatch.setattr(jobs.pool, "submit", lambda *a, **k: None)
    for k in range(5):
        jobs.state[f"old{k}"] = {"id": f"old{k}", "kind": "deorbit", "status": "done"}
        jobs.stop[f"old{k}"] = threading.Event()
    first = jobs.submit("deorbit", None)  # type: ignore[arg-type]
    assert [j for j in jobs.state if j.startswith("old")] == ["old3", "old4"]
    jobs.submit("deorbit", None)  # type: ignore[arg-type]
    with pytest.raises(RuntimeError, match="2 jobs are waiting"):
        jobs.submit("deorbit", None)  # type: ignore[arg-type]
    assert jobs.get(first)["status"] == "queued"

    app = create_app(tmp_path / "web", token=TOKEN, max_queued=1)
    monkeypatch.setattr(app.state.jobs.pool, "submit", lambda *a, **k: None)
    web = TestClient(app, base_url="http://127.0.0.1")
    auth = {"Authorization": f"Bearer {TOKEN}"}
    mission = web.get("/api/example", headers=auth).json()
    body = {"kind": "deorbit", "mission": mission}
    assert web.post("/api/jobs", json=body, headers=auth).status_code == 200
    full = web.post("/api/jobs", json=body, headers=auth)
    assert full.status_code == 429 and "at most 1" in full.json()["detail"]
    # a disk budget for the project's runs: past it, no new job (the runs are not touched)
    small = create_app(tmp_path / "small", token=TOKEN, budget_mb=0.001)
    monkeypatch.setattr(small.state.jobs.pool, "submit", lambda *a, **k: None)
    (tmp_path / "small" / "run_0001").mkdir()
    (tmp_path / "small" / "run_0001" / "history.csv").write_bytes(b"0" * 2000)
    client = TestClient(small, base_url="http://127.0.0.1")
    over = client.post("/api/jobs", json=body, headers=auth)
    assert over.status_code == 429 and "at most 0.001 MB" in over.json()["detail"]
    assert (tmp_path / "small" / "run_0001" / "history.csv").exists()


def test_a_busy_worker_does_not_slow_the_server(tmp_path: Path) -> None:
    """Issue 31, item 5: 30 jobs submitted to a one-worker server (loopback, in-process client):
    all are accepted, one computes in its own process, the others wait; the page answers
    throughout (each of 50 GET / answered while the worker computes; the p99 is printed, and
    benchmarks/bench_web.py measures it on a real socket: ~1–2 ms); Cancel and the shutdown end
    them all."""
    import time

    app = create_app(tmp_path / "web", token=TOKEN, max_queued=30)
    auth = {"Authorization": f"Bearer {TOKEN}"}
    with TestClient(app, base_url="http://127.0.0.1") as web:
        mission = web.get("/api/example", headers=auth).json()
        mission["numerics"].update(max_days=3650.0, stop="time")
        mission["orbit"]["apogee_altitude_km"] = 1400.0
        body = {"kind": "deorbit", "mission": mission}
        jobs = [web.post("/api/jobs", json=body, headers=auth).json()["job"] for _ in range(30)]
        latencies = []
        for _ in range(50):
            t0 = time.perf_counter()
            assert web.get("/", headers=auth).status_code == 200
            latencies.append(time.perf_counter() - t0)
            time.sleep(0.05)
        states = [web.get(f"/api/jobs/{j}", headers=auth).json()["status"] for j in jobs]
        assert states.count("running") <= 1 and states.count("queued") >= 29
        print(f"GET / p99 {1e3 * sorted(latencies)[48]:.1f} ms with 30 jobs and a busy worker")
        for j in jobs[1:]:
            assert web.post(f"/api/jobs/{j}/cancel", headers=auth).json()["status"] == "cancelled"
    assert app.state.jobs.get(jobs[0])["status"] in ("cancelled", "done", "failed")
