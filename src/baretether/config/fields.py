"""The schema's building blocks: a field with its unit and doc, and the strict section base."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field


def field(
    default: Any = ..., *, unit: str = "", doc: str = "", file: str = "", **constraints: Any
) -> Any:
    """A schema field with its unit (shown by ``baretether validate``) and its documentation;
    ``file``: the field names a file of that kind (a key of
    :data:`baretether.user_files.SIZE_LIMITS`), read only by the guarded reader and confined
    to the project on a server (:func:`file_fields`)."""
    extra: dict[str, Any] = {"unit": unit}
    if file:
        extra["file"] = file
    return Field(default, description=doc, json_schema_extra=extra, **constraints)


def file_fields(model: type[BaseModel]) -> list[tuple[str, str]]:
    """(dotted name, file kind) of every field of ``model`` (a Mission) that names a file: the
    one list the server confines and the hostile-input tests go through."""
    out = []
    for name, info in model.model_fields.items():
        extra = info.json_schema_extra if isinstance(info.json_schema_extra, dict) else {}
        if extra.get("file"):
            out.append((name, str(extra["file"])))
        section = section_model_of(info.annotation)
        if section is not None and section is not model:
            out += [(f"{name}.{key}", kind) for key, kind in file_fields(section)]
    return out


class Section(BaseModel):
    """A mission file section: unknown keys, wrong types and non-finite numbers are errors; the
    models are frozen (a validated mission cannot be changed behind its checks: derive a new one
    with ``model_copy(update=...)`` or :func:`baretether.config.with_overrides`)."""

    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=True)


def section_model_of(annotation: Any) -> type[BaseModel] | None:
    """The pydantic model (a mission section) inside a field's annotation (``X | None``,
    ``dict[str, X]``, ...), or None: the schema walk of error locations, ``show`` and the web
    form."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in getattr(annotation, "__args__", ()):
        found = section_model_of(arg)
        if found is not None:
            return found
    return None


def file_path(value: str | None, info: Any) -> str | None:
    """A file named in a mission, as an absolute path: relative to the mission file's folder
    (the validation context's ``base_dir``) when relative (a field validator's body)."""
    if value is None:
        return None
    base = (info.context or {}).get("base_dir")
    path = Path(value).expanduser()
    if not path.is_absolute() and base is not None:
        path = Path(base) / path
    return str(path.resolve())
