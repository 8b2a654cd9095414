"""What a web request may name: a run folder of the project, a file inside it, a mission whose
files are all inside it; and the project's results as the page may show them."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from baretether.config import Mission, mission_from_dict
from baretether.errors import MissionError, Problem
from baretether.user_files import confined_to

MAX_RUN_NAME = 64
"""Longest run name the routes look up (run folders are ``kind_NNNN`` or a user's ``--out``)."""


def run_folder(project: Path, name: str) -> Path:
    """The project's run folder ``name`` (HTTP 404 unless it is one: a plain name, no link, a
    mission.toml of its own)."""
    from fastapi import HTTPException

    folder = project / name
    if (
        len(name) > MAX_RUN_NAME
        or "/" in name
        or "\x00" in name
        or ".." in name
        or not inside(project, folder)
        or not inside(project, folder / "mission.toml", regular_file=True)
    ):
        raise HTTPException(404, f"no run {name[:MAX_RUN_NAME]!r}")
    return folder


def inside(project: Path, path: Path, regular_file: bool = False) -> bool:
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


def mission_json(mission: Mission) -> dict:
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
    cleaned = _without_empty_tape(_clean(data))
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


TAPE_DIMENSIONS = ("length_km", "width_cm", "thickness_um")
"""The tape's required fields: a form's [tether] with none of them is no tape."""


def _without_empty_tape(mission: dict) -> dict:
    """The form always sends [tether] (its defaults filled in): with none of the tape's
    dimensions given, the mission is the satellite alone (an uploaded file without [tether],
    whose deorbit is its natural decay), not a tape missing its length."""
    tether = mission.get("tether")
    if isinstance(tether, dict) and not any(k in tether for k in TAPE_DIMENSIONS):
        return {k: v for k, v in mission.items() if k != "tether"}
    return mission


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
