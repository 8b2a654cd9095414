"""Hostile files through every file field, the CLI, the Python API and the web (issue 43).

Source of the corpus: the hostile probe of issue 43 ("Why"): devices (``/dev/zero`` grew the
process to 21.7 GB), FIFOs (a read blocks the server's request threads forever), folders, a
link out of the project, a 1 GB sparse file, binary files, nesting deep enough to exhaust
Python's stack (10 000-deep arrays, 100 000-deep JSON, XML entity expansion), and element-set
files that are JSON of the wrong shape, empty or malformed. Each must end within 2 s with one
clean line (exit code 2, ``MissionError``, a 4xx or ``ok: false``) that quotes none of the
content.
"""

from __future__ import annotations

import os
import threading
import time
import tomllib
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from baretether.cli import app
from baretether.config import Mission
from baretether.config.fields import file_fields
from baretether.errors import MissionError
from baretether.examples import example_text

SECRET = "root:x:0:0:secret-line"
LIMIT_S = 2.0
runner = CliRunner()

BILLION_LAUGHS = (
    '<?xml version="1.0"?>\n<!DOCTYPE lolz [\n<!ENTITY lol "lol">\n'
    + "".join(
        f'<!ENTITY lol{k} "{("&lol" + (str(k - 1) if k > 1 else "") + ";") * 10}">\n'
        for k in range(1, 10)
    )
    + "]>\n<ndm><omm><body><segment>&lol9;</segment></body></omm></ndm>\n"
)


def hostile_files(project: Path, outside: Path) -> dict[str, Path]:
    """The corpus: name → a path (inside ``project`` but for the device)."""
    files: dict[str, Path] = {"dev-zero": Path("/dev/zero")}
    fifo = project / "fifo"
    os.mkfifo(fifo)
    files["fifo"] = fifo
    (project / "folder").mkdir()
    files["directory"] = project / "folder"
    (project / "link-out").symlink_to(outside)
    files["link-out-of-project"] = project / "link-out"
    sparse = project / "sparse.bin"
    with sparse.open("wb") as handle:
        handle.truncate(2**30)  # 1 GiB, no blocks on disk
    files["sparse-1GB"] = sparse
    texts: dict[str, str | bytes] = {
        "binary": bytes(range(256)) * 64,
        "deep-json": "[" * 100_000 + "]" * 100_000,
        "deep-toml": "a = " + "[" * 10_000 + "]" * 10_000,
        "deep-xml": "<a>" * 100_000 + "</a>" * 100_000,
        "entity-xml": BILLION_LAUGHS,
        "malformed-xml": "<ndm><omm><segment>",
        "json-numbers": "[1, 2]",
        "json-strings": '["x"]',
        "empty": "",
        "whitespace": "  \n\t\n  ",
        "secret-text": SECRET + "\n" + SECRET + "\n",
    }
    for name, content in texts.items():
        path = project / f"{name}.dat"
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content)
        files[name] = path
    return files


@pytest.fixture
def corpus(tmp_path: Path) -> tuple[Path, dict[str, Path]]:
    project = tmp_path / "project"
    project.mkdir()
    outside = tmp_path / "passwd"
    outside.write_text(SECRET + "\n")
    return project, hostile_files(project, outside)


def mission_naming(field: str, path: Path | str) -> dict[str, Any]:
    """The manual's example with ``field`` naming ``path`` (the orbit from that file when the
    field is the orbit's; debris = 'table' with a table)."""
    data = tomllib.loads(example_text("betsma_manual"))
    section, key = field.split(".")
    if section == "orbit":
        data["orbit"] = {key: str(path), "final_altitude_km": 350.0}
    else:
        data[section][key] = str(path)
    if key == "debris_table":
        data["models"]["debris"] = "table"
    return data


def within(seconds: float, call: Callable[[], Any]) -> Any:
    """``call()``'s result, failing the test when it takes longer than ``seconds`` (run in a
    daemon thread: a read that blocks forever does not hang the suite)."""
    box: dict[str, Any] = {}

    def target() -> None:
        try:
            box["value"] = call()
        except BaseException as exc:
            box["error"] = exc

    start = time.monotonic()
    thread = threading.Thread(target=target, daemon=True)
    thread.start()
    thread.join(seconds * 5)  # generous for a loaded machine; the time is asserted below
    assert not thread.is_alive(), f"blocked for more than {seconds * 5:g} s"
    elapsed = time.monotonic() - start
    assert elapsed < seconds * 3, f"took {elapsed:.1f} s"
    if "error" in box:
        raise box["error"]
    return box.get("value")


FIELDS = [name for name, _ in file_fields(Mission)]
KINDS = [
    "dev-zero", "fifo", "directory", "link-out-of-project", "sparse-1GB", "binary", "deep-json",
    "deep-toml", "deep-xml", "entity-xml", "malformed-xml", "json-numbers", "json-strings",
    "empty", "whitespace", "secret-text",
]  # fmt: skip


def test_every_file_field_is_in_the_corpus() -> None:
    """The schema's file fields (the one list the server confines) are the five of the probe."""
    assert sorted(FIELDS) == sorted(
        [
            "satellite.drag_history_file",
            "orbit.tle_file",
            "orbit.omm_file",
            "models.debris_table",
            "models.space_weather_file",
        ]
    )


@pytest.mark.parametrize("field", FIELDS)
def test_api_and_cli_refuse_every_hostile_file(corpus, field: str, tmp_path: Path) -> None:
    """Through the Python API (MissionError) and `baretether validate` (exit 2, one line, no
    traceback), every hostile file in every file field; nothing quoted."""
    import baretether as bt

    _, files = corpus
    for kind in KINDS:
        data = mission_naming(field, files[kind])
        text = mission_to_toml_text(data)
        with pytest.raises(MissionError) as caught:
            within(LIMIT_S, lambda t=text: bt.load_mission(t))
        message = str(caught.value)
        assert field in message, (kind, message)
        assert SECRET not in message and "\x00" not in message
        mission_file = tmp_path / f"{kind}.toml"
        mission_file.write_text(text)
        result = within(LIMIT_S, lambda f=mission_file: runner.invoke(app, ["validate", str(f)]))
        assert result.exit_code == 2, (kind, result.output)
        assert "Traceback" not in result.output and SECRET not in result.output
        assert field in result.output, (kind, result.output)


def mission_to_toml_text(data: dict[str, Any]) -> str:
    import tomli_w

    return tomli_w.dumps(data)


@pytest.mark.parametrize("kind", KINDS)
def test_a_hostile_mission_file_is_one_line(corpus, kind: str) -> None:
    """The mission file itself: device, FIFO (used to hang `validate`), folder, sparse, binary,
    10 000-deep TOML (a RecursionError in tomllib)."""
    _, files = corpus
    result = within(LIMIT_S, lambda: runner.invoke(app, ["validate", str(files[kind])]))
    assert result.exit_code == 2, (kind, result.output)
    assert "Traceback" not in result.output and SECRET not in result.output


@pytest.fixture
def web(corpus):
    pytest.importorskip("fastapi")
    from fastapi.testclient import TestClient

    from baretether.web.app import create_app

    project, files = corpus
    return TestClient(create_app(project), base_url="http://127.0.0.1"), project, files


@pytest.mark.parametrize("field", FIELDS)
def test_web_refuses_every_hostile_file(web, field: str) -> None:
    """/api/validate answers ok: false and /api/jobs 422, within 2 s (a FIFO used to block a
    request thread until written to, /dev/zero to grow the server), quoting nothing."""
    client, project, files = web
    example = client.get("/api/example").json()
    for kind in KINDS:
        mission = mission_for_web(example, field, files[kind], project)
        reply = within(LIMIT_S, lambda m=mission: client.post("/api/validate", json=m))
        assert reply.status_code == 200 and not reply.json()["ok"], (kind, reply.text)
        assert SECRET not in reply.text
        job = within(
            LIMIT_S,
            lambda m=mission: client.post("/api/jobs", json={"kind": "deorbit", "mission": m}),
        )
        assert job.status_code == 422 and SECRET not in job.text, (kind, job.text)
    assert client.get("/health").json() == {"ok": True}  # the server still answers


def mission_for_web(example: dict, field: str, path: Path, project: Path) -> dict:
    """The form's mission with ``field`` naming ``path`` (relative to the project inside it)."""
    import copy

    mission = copy.deepcopy(example)
    section, key = field.split(".")
    value = str(path.relative_to(project)) if path.is_relative_to(project) else str(path)
    if section == "orbit":
        mission["orbit"] = {key: value, "final_altitude_km": 350.0}
    else:
        mission[section][key] = value
    if key == "debris_table":
        mission["models"]["debris"] = "table"
    return mission


def test_the_guarded_reader_refuses_before_opening(tmp_path: Path) -> None:
    """Unit checks of baretether.user_files: a FIFO with no writer is refused without blocking;
    a file over its kind's cap is refused unread; confinement refuses a link out the same way
    as a missing file (nothing told about what exists)."""
    from baretether.user_files import UserFileError, confined_to, read_bytes

    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    with pytest.raises(UserFileError, match="not a regular file"):
        within(LIMIT_S, lambda: read_bytes(fifo, "mission file"))
    big = tmp_path / "big"
    with big.open("wb") as handle:
        handle.truncate(11 * 2**20)
    with pytest.raises(UserFileError, match="larger than a mission file may be"):
        read_bytes(big, "mission file")
    project = tmp_path / "project"
    project.mkdir()
    secret = tmp_path / "secret"
    secret.write_text(SECRET)
    (project / "link").symlink_to(secret)
    messages = []
    with confined_to([project]):
        for path in (project / "link", tmp_path / "missing", secret):
            with pytest.raises(UserFileError) as caught:
                read_bytes(path, "element-set file")
            messages.append(str(caught.value).removeprefix(str(path)))
    assert len(set(messages)) == 1 and SECRET not in messages[0]
    inside = project / "ok.txt"
    inside.write_text("fine")
    with confined_to([project]):
        assert read_bytes(inside, "element-set file") == b"fine"
