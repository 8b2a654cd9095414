"""The web API reads no server file outside the project (issue 18, defect 5).

Reproduction of the issue: `models.debris_table` / `models.space_weather_file` set to a server
path; /api/validate used to reveal whether it existed and a failed job echoed its first line.
"""

from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("fastapi")
from fastapi.testclient import TestClient

from baretether.web.app import create_app

SECRET = "root:x:0:0:secret-line"


@pytest.fixture
def setup(tmp_path: Path) -> tuple[TestClient, Path, Path]:
    project = tmp_path / "project"
    project.mkdir()
    outside = tmp_path / "passwd"
    outside.write_text(SECRET + "\n")
    (project / "link.txt").symlink_to(outside)
    return TestClient(create_app(project), base_url="http://127.0.0.1"), project, outside


def _mission(client: TestClient, **models: str) -> dict:
    mission = client.get("/api/example").json()
    mission["models"].update(models)
    return mission


@pytest.mark.parametrize("field", ["space_weather_file", "debris_table"])
@pytest.mark.parametrize("path", ["ABSOLUTE", "../passwd", "link.txt", "/nonexistent/x"])
def test_file_fields_outside_the_project_are_refused(setup, field: str, path: str) -> None:
    client, _, outside = setup
    value = str(outside) if path == "ABSOLUTE" else path
    extra = {"debris": "table"} if field == "debris_table" else {}
    mission = _mission(client, **{field: value}, **extra)
    for endpoint in ("/api/validate", "/api/toml"):
        reply = client.post(endpoint, json=mission)
        assert reply.status_code in (200, 422)
        assert SECRET not in reply.text
        assert "inside the project folder" in reply.text
    job = client.post("/api/jobs", json={"kind": "deorbit", "mission": mission})
    assert job.status_code == 422 and SECRET not in job.text
    # the same answer whether or not the file exists: nothing is revealed
    assert "inside the project folder" in job.text


def test_uploaded_toml_cannot_name_a_server_file(setup) -> None:
    client, _, outside = setup
    text = client.post("/api/toml", json=client.get("/api/example").json()).text
    text = text.replace("[models]", f'[models]\nspace_weather_file = "{outside}"', 1)
    reply = client.post("/api/upload", json={"text": text})
    assert not reply.json()["ok"] and SECRET not in reply.text


def test_a_file_inside_the_project_is_accepted(setup) -> None:
    client, project, _ = setup
    from importlib import resources

    record = resources.files("baretether.data").joinpath("SW-All.txt").read_text()
    (project / "sw.txt").write_text(record)
    reply = client.post("/api/validate", json=_mission(client, space_weather_file="sw.txt"))
    assert reply.json()["ok"], reply.text


@pytest.mark.parametrize("body", ["x", 5, [1], None])
def test_a_mission_that_is_not_an_object_is_a_422(setup, body) -> None:
    client, _, _ = setup
    reply = client.post("/api/jobs", json={"kind": "deorbit", "mission": body})
    assert reply.status_code == 422 and "JSON object" in reply.text


@pytest.mark.parametrize("name", ["..", "..%2F..%2Fetc", "%2E%2E", "run_0001%2F..%2F..", "x/../.."])
def test_run_names_cannot_traverse(setup, name: str) -> None:
    client, _, _ = setup
    for path in (f"/api/runs/{name}", f"/api/runs/{name}/file/summary.json"):
        reply = client.get(path)
        assert reply.status_code == 404 and SECRET not in reply.text


def test_no_generated_api_schema(setup) -> None:
    """Issue 18, defect 9: GET /openapi.json was a 500; the generated docs are off."""
    client, _, _ = setup
    assert client.get("/openapi.json").status_code == 404


def test_symlinks_in_the_project_are_not_followed(setup, tmp_path: Path) -> None:
    """Issue 18, defect 6: a run folder, or a summary.json, linked outside the project is
    neither listed nor served."""
    client, project, _ = setup
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "mission.toml").write_text(
        client.post("/api/toml", json=client.get("/api/example").json()).text
    )
    (elsewhere / "summary.json").write_text('{"status": "' + SECRET + '"}')
    (project / "run_0001").symlink_to(elsewhere, target_is_directory=True)
    real = project / "run_0002"
    real.mkdir()
    (real / "mission.toml").write_text((elsewhere / "mission.toml").read_text())
    secret_json = tmp_path / "secret.json"
    secret_json.write_text('{"status": "' + SECRET + '"}')
    (real / "summary.json").symlink_to(secret_json)
    listing = client.get("/api/runs")
    assert listing.status_code == 200 and SECRET not in listing.text
    assert "run_0001" not in listing.text
    for path in ("/api/runs/run_0001", "/api/runs/run_0002/file/summary.json"):
        reply = client.get(path)
        assert reply.status_code == 404 and SECRET not in reply.text
    # issue 31, item 4: the report route reads nothing through a link and writes nothing
    before = sorted(p.name for p in real.iterdir())
    reply = client.get("/api/runs/run_0002/file/report.html")
    assert reply.status_code == 404 and SECRET not in reply.text
    assert sorted(p.name for p in real.iterdir()) == before


def test_request_limits(setup) -> None:
    """Issue 18, defect 7: a body above 1 MiB is a 413 (declared or streamed); a mission with
    600k unknown keys cannot reach the parser; problems are capped; compare is capped."""
    client, _, _ = setup
    huge = {"satellite": {f"k{i}": 1 for i in range(600_000)}}
    reply = client.post("/api/validate", json=huge)
    assert reply.status_code == 413 and len(reply.content) < 1000
    many = {"satellite": {f"k{i}": 1 for i in range(500)}}
    problems = client.post("/api/validate", json=many).json()["problems"]
    assert len(problems) == 51 and problems[-1]["message"].startswith("and ")
    runs = ",".join(["run_0001"] * 300)
    assert client.get(f"/api/compare/elements?runs={runs}").status_code == 400


def test_unknown_host_header_is_refused(setup) -> None:
    """Issue 18, defect 7 (DNS rebinding): a loopback-bound server answers only loopback
    names."""
    client, _, _ = setup
    assert client.get("/api/schema").status_code == 200
    assert client.get("/api/schema", headers={"host": "evil.example:8050"}).status_code == 400
    assert client.get("/api/schema", headers={"host": "localhost:8050"}).status_code == 200
