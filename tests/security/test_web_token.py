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
