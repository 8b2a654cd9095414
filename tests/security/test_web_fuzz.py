"""Fuzz (hypothesis) over the web API's JSON bodies: whatever arrives, never a 500 (issue 18).

The bodies are JSON values of any shape, and mission-shaped objects built from the form's own
section and field names with values of any JSON type, so that validation is reached deep inside
(a random object alone rarely gets past the first check). Jobs are not computed: the job queue
is replaced by a stub, this tests the request handling. The test client re-raises any server
exception, so a 500 fails the test with its traceback.
"""

from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("fastapi")
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from baretether.web.app import create_app, form_schema

SCHEMA = form_schema()
SECTIONS = sorted(SCHEMA["sections"])
FIELDS = sorted({f["name"] for fields in SCHEMA["sections"].values() for f in fields})

leaves = (
    st.none()
    | st.booleans()
    | st.integers(-(10**15), 10**15)
    | st.floats(allow_nan=False, allow_infinity=False)
    | st.text(max_size=12)
)
json_values = st.recursive(
    leaves,
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4)
    ),
    max_leaves=16,
)
sections = (
    st.dictionaries(st.sampled_from([*FIELDS, "unknown_key"]), json_values, max_size=6)
    | json_values
)
missions = st.dictionaries(st.sampled_from([*SECTIONS, "nonsense"]), sections, max_size=6)
bodies = missions | json_values


@pytest.fixture(scope="module")
def client(tmp_path_factory: pytest.TempPathFactory) -> TestClient:
    app = create_app(Path(tmp_path_factory.mktemp("fuzz")) / "project")
    app.state.jobs.submit = lambda kind, mission: "not-run"  # request handling only
    return TestClient(app, base_url="http://127.0.0.1")


FUZZ = settings(
    max_examples=120, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)


@FUZZ
@given(body=bodies)
def test_validate_and_toml_never_fail(client: TestClient, body) -> None:
    for url in ("/api/validate", "/api/toml"):
        assert client.post(url, json=body).status_code < 500


@FUZZ
@given(kind=st.sampled_from(["deorbit", "optimize", "other"]) | json_values, mission=bodies)
def test_jobs_never_fail(client: TestClient, kind, mission) -> None:
    assert client.post("/api/jobs", json={"kind": kind, "mission": mission}).status_code < 500


@FUZZ
@given(raw=st.binary(max_size=200))
def test_bodies_that_are_not_json(client: TestClient, raw: bytes) -> None:
    headers = {"Content-Type": "application/json"}
    for url in ("/api/validate", "/api/jobs", "/api/toml"):
        assert client.post(url, content=raw, headers=headers).status_code < 500
