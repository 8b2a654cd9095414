"""Loading, overrides and writing: TOML text or a file in, a validated and resolved Mission out,
and back."""

from __future__ import annotations

import tomllib
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import tomli_w
from pydantic import ValidationError

from baretether.config.fields import section_model_of
from baretether.config.messages import problem_of
from baretether.config.mission import Mission
from baretether.config.numerics import INTEGRATOR_DEFAULTS
from baretether.config.orbit import ORBIT_ELEMENT_FIELDS
from baretether.config.resolve import resolve
from baretether.errors import MissionError, Problem
from baretether.user_files import MAX_NESTING, UserFileError, nesting_depth, read_text


def load_mission(path: str | Path, overrides: Iterable[str] = ()) -> Mission:
    """Read, override and validate a mission file; any user error is a :class:`MissionError`.
    The file is read by the guarded reader (:mod:`baretether.user_files`: a regular file of at
    most 10 MiB, never a device or FIFO)."""
    path = Path(path)
    try:
        text = read_text(path, "mission file")
    except UserFileError as exc:
        raise MissionError(str(path), [Problem("", str(exc).removeprefix(f"{path}: "))]) from None
    return mission_from_toml(text, source=str(path), overrides=overrides, base_dir=path.parent)


def parse_toml(text: str, source: str) -> dict[str, Any]:
    """The tables of TOML ``text``, or a :class:`MissionError` naming ``source``: invalid TOML,
    or nested deeper than :data:`~baretether.user_files.MAX_NESTING` (tomllib recurses: a
    10 000-deep array would exhaust the stack)."""
    try:
        data = tomllib.loads(text.removeprefix("\ufeff"))
    except tomllib.TOMLDecodeError as exc:
        raise MissionError(source, [Problem("", f"is not valid TOML: {exc}")]) from None
    except RecursionError:
        data = None
    if data is None or nesting_depth(data) > MAX_NESTING:
        raise MissionError(
            source, [Problem("", f"is nested deeper than {MAX_NESTING} levels: not a mission")]
        )
    return data


def mission_from_toml(
    text: str,
    *,
    source: str = "<string>",
    overrides: Iterable[str] = (),
    base_dir: str | Path | None = None,
) -> Mission:
    """Validate a mission given as TOML text (see :func:`load_mission`)."""
    data = apply_overrides(parse_toml(text, source), overrides)
    return mission_from_dict(data, source=source, base_dir=base_dir)


def mission_from_dict(
    data: Mapping[str, Any], *, source: str = "<dict>", base_dir: str | Path | None = None
) -> Mission:
    """Validate a mission given as nested dictionaries (the parsed TOML), then resolve it
    (:func:`baretether.config.resolve`: TLEs, state vectors and files)."""
    context = {"base_dir": str(base_dir) if base_dir is not None else None}
    if nesting_depth(data) > MAX_NESTING:  # a JSON request or a Python dict: before any walk
        raise MissionError(
            source, [Problem("", f"is nested deeper than {MAX_NESTING} levels: not a mission")]
        )
    unknown = _unknown_keys(data)
    if len(unknown) > MAX_UNKNOWN_KEYS:  # refused before validating: cost bounded by the count
        problems = [Problem(key, "is not a mission key") for key in unknown[:MAX_UNKNOWN_KEYS]]
        problems.append(Problem("", f"and {len(unknown) - MAX_UNKNOWN_KEYS} more unknown keys"))
        raise MissionError(source, problems)
    try:
        mission = Mission.model_validate(data, context=context)
    except ValidationError as exc:
        raise MissionError(source, [problem_of(err) for err in exc.errors()]) from None
    return resolve(mission, source)


MAX_UNKNOWN_KEYS = 50
"""More unknown keys than this and a mission is refused unvalidated (the first 50 named)."""


def _unknown_keys(data: Mapping[str, Any]) -> list[str]:
    """The ``section`` and ``section.key`` names of ``data`` that the schema does not have."""
    if not isinstance(data, Mapping):
        return []
    out = []
    for section, value in data.items():
        info = Mission.model_fields.get(str(section))
        if info is None:
            out.append(str(section))
            continue
        model = section_model_of(info.annotation)
        if model is not None and isinstance(value, Mapping):
            out += [f"{section}.{k}" for k in value if str(k) not in model.model_fields]
    return out


def with_overrides(mission: Mission, overrides: Iterable[str], source: str = "--set") -> Mission:
    """A new mission: ``mission`` with each ``section.key=value`` override, validated and
    resolved again (the mission itself is not changed). No overrides: the mission itself."""
    overrides = list(overrides)
    if not overrides:
        return mission
    return mission_from_dict(apply_overrides(mission_to_dict(mission), overrides), source=source)


def parse_override(item: str) -> tuple[list[str], Any]:
    """Split ``section.key=value`` into its key path and a TOML-typed value.

    The value is read as a TOML value (``3.5``, ``true``, ``[\"length\"]``,
    ``2013-01-01T00:00:00Z``); anything that is not valid TOML is taken as a bare string
    (``models.debris=nasa91``).
    """
    key, sep, raw = item.partition("=")
    if "\n" in item or "\r" in item:  # TOML would read the rest as more tables, silently
        raise MissionError(
            "--set", [Problem(key.strip()[:60], "holds a line break: give one value per --set")]
        )
    path = [part.strip() for part in key.split(".")]
    if not sep or len(path) < 2 or not all(path):
        raise MissionError(
            "--set",
            [
                Problem(
                    key.strip(),
                    "must look like section.key=value (e.g. tether.length_km=3)",
                    item,
                    True,
                )
            ],
        )
    raw = raw.strip()
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    except RecursionError:
        value = None
    if value is None or nesting_depth(value) > MAX_NESTING:
        raise MissionError(
            "--set", [Problem(".".join(path), f"is nested deeper than {MAX_NESTING} levels")]
        )
    return path, value


def apply_overrides(data: Mapping[str, Any], overrides: Iterable[str]) -> dict[str, Any]:
    """A copy of ``data`` with each ``section.key=value`` override set (validated later)."""
    result = _deep_copy(data)
    for item in overrides:
        path, value = parse_override(item)
        node: dict[str, Any] = result
        for depth, part in enumerate(path[:-1]):
            child = node.setdefault(part, {})
            if not isinstance(child, dict):
                where = ".".join(path[: depth + 1])
                raise MissionError(
                    "--set", [Problem(where, "is a value, not a section", child, True)]
                )
            node = child
        node[path[-1]] = value
    return result


def mission_to_dict(mission: Mission) -> dict[str, Any]:
    """The resolved mission as plain TOML-ready dictionaries (None fields left out; an orbit
    given by a TLE or a state vector keeps it, not the elements derived from it)."""
    data = mission.model_dump(mode="python", exclude_none=True)
    for name in INTEGRATOR_DEFAULTS:  # a default follows the integrator (one override away)
        if mission.numerics.is_default(name):
            data["numerics"].pop(name, None)
    if mission.orbit.start_source is not None:
        for name in ORBIT_ELEMENT_FIELDS:
            data["orbit"].pop(name, None)
    if mission.orbit.start_source != "state":
        data["orbit"].pop("state_frame", None)
    return data


def mission_to_toml(mission: Mission) -> str:
    """The resolved mission as a TOML document that loads back to an equal mission; the keys it
    cannot write (unset, their default a rule: TOML has no null; or following the integrator)
    are listed at its end as comments, with what they mean."""
    header = "# baretether mission, resolved\n\n"
    return header + tomli_w.dumps(mission_to_dict(mission)) + _unwritten_keys(mission)


def _unwritten_keys(mission: Mission) -> str:
    """Comment lines for the keys :func:`mission_to_dict` leaves out, so that the document names
    every key of the schema."""
    lines = []
    data = mission_to_dict(mission)
    for section in type(mission).model_fields:
        model = getattr(mission, section)
        if not hasattr(type(model), "model_fields"):
            continue
        for name, field in type(model).model_fields.items():
            if name in data.get(section, {}):
                continue
            value = getattr(model, name)
            if section == "orbit" and mission.orbit.start_source is not None:
                continue  # the elements come from the TLE, OMM or state vector
            if value is None:
                shown = "unset"
            elif name in INTEGRATOR_DEFAULTS:
                shown = f"{value!r}: the integrator's default"
            else:
                shown = f"{value!r}: not used by this mission"
            doc = " ".join((field.description or "").split())
            lines.append(f"# {section}.{name} ({shown}): {doc}")
    if not lines:
        return ""
    return "\n# keys not written above (their defaults follow a rule):\n" + "\n".join(lines) + "\n"


def _deep_copy(data: Mapping[str, Any]) -> dict[str, Any]:
    return {k: _deep_copy(v) if isinstance(v, Mapping) else v for k, v in data.items()}
