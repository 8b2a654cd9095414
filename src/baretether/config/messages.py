"""Turning pydantic's errors into short user messages (field, value, what is allowed), and the
schema walk behind them."""

from __future__ import annotations

import difflib
from collections.abc import Mapping
from typing import Any

from pydantic import BaseModel

from baretether.config.fields import section_model_of
from baretether.config.mission import Mission
from baretether.errors import Problem


def problem_of(err: Mapping[str, Any]) -> Problem:
    """A pydantic error as the user's :class:`~baretether.errors.Problem` (words, not codes)."""
    loc = tuple(str(part) for part in err.get("loc", ()))
    kind = err.get("type", "")
    ctx = err.get("ctx") or {}
    has_value = kind != "missing" and "input" in err
    value = err.get("input")
    unit = unit_of(loc)
    suffix = f" ({unit})" if unit and unit != "UTC" else ""
    bounds = {
        "greater_than": ("must be >", "gt"),
        "greater_than_equal": ("must be ≥", "ge"),
        "less_than": ("must be <", "lt"),
        "less_than_equal": ("must be ≤", "le"),
    }
    if kind in bounds:
        words, key = bounds[kind]
        message = f"{words} {ctx.get(key)}{suffix}"
    elif kind == "missing":
        message = "is required" + (f" ({unit})" if unit else "")
    elif kind == "extra_forbidden":
        allowed = allowed_keys(loc[:-1])
        close = difflib.get_close_matches(loc[-1], allowed, n=1) if loc else []
        hint = f"; did you mean {close[0]!r}?" if close else ""
        message = f"unknown key{hint}. Allowed here: {', '.join(allowed)}"
    elif kind == "literal_error":
        message = "must be one of " + str(ctx.get("expected", ""))
    elif kind in ("float_type", "float_parsing", "finite_number"):
        message = f"must be a finite number{suffix}"
    elif kind in ("int_type", "int_parsing", "int_from_float"):
        message = "must be an integer"
    elif kind in ("bool_type", "bool_parsing"):
        message = "must be true or false"
    elif kind in ("string_type",):
        message = "must be a string"
    elif kind in ("model_type", "model_attributes_type", "dict_type"):
        message = "must be a table (a [section] or {key = value, ...})"
    elif kind in ("list_type",):
        message = "must be a list"
    elif kind == "value_error":
        message = str(ctx.get("error", err.get("msg", "")))
        has_value = False  # our own messages quote the values they talk about
    else:
        message = str(err.get("msg", kind))
    return Problem(".".join(loc), message, value, has_value)


def model_at(loc: tuple[str, ...]) -> type[BaseModel] | None:
    """The section model at an error location (None past a leaf)."""
    model: type[BaseModel] | None = Mission
    for part in loc:
        if model is None or part not in model.model_fields:
            return None
        annotation = model.model_fields[part].annotation
        model = section_model_of(annotation)
    return model


def allowed_keys(loc: tuple[str, ...]) -> list[str]:
    """The keys a section accepts."""
    model = model_at(loc)
    return list(model.model_fields) if model is not None else []


def unit_of(loc: tuple[str, ...]) -> str:
    """The unit of the field at ``loc`` ('' when it has none)."""
    if not loc:
        return ""
    model = model_at(loc[:-1])
    if model is None or loc[-1] not in model.model_fields:
        return ""
    extra = model.model_fields[loc[-1]].json_schema_extra
    return str(extra.get("unit", "")) if isinstance(extra, dict) else ""
