"""What a job of the page asks for besides its mission, checked before the job is queued: a
study's request (its :class:`~baretether.studies.study.StudyRequest`: a scan's ranges, a
sample count), an optimization's design grids, requirements and time model. A refused request
names its field (``request.params``, ``request.samples``, ``request.grids``, …), the value and
what is allowed, as a refused mission field does; the job then runs exactly what the Python API
is given (:func:`baretether.api.run_study`, :func:`baretether.api.optimize`)."""

from __future__ import annotations

from typing import Any

from baretether.config import Mission
from baretether.studies.registry import STUDIES, study_of


def job_kinds() -> tuple[str, ...]:
    """What the page runs: a deorbit, an optimization, and every study of the registry (by
    prefix; read at each request, so a study registered later is run too)."""
    return ("deorbit", "optimize", *STUDIES)


MAX_LIST_ITEMS = 8
"""The most design grids or requirements one optimization is given."""


class RequestError(ValueError):
    """A refused request: ``field`` (``request.<name>``) and the message."""

    def __init__(self, field: str, message: str):
        super().__init__(message)
        self.field = field


def job_request(kind: str, mission: Mission, payload: Any) -> dict[str, Any]:
    """The request of a job of ``kind`` on ``mission``, checked (RequestError otherwise) and as
    the API's keyword arguments: ``{}`` for a deorbit; ``grids``, ``require`` and ``time_model``
    for an optimization; ``request`` (as the study's ``prepare`` takes it) for a study."""
    if kind not in job_kinds():
        raise RequestError("kind", f"kind = {kind!r}: one of {', '.join(job_kinds())}")
    payload = payload if payload is not None else {}
    if not isinstance(payload, dict):
        raise RequestError("request", f"request = {payload!r}: an object of the job's inputs")
    if kind == "deorbit":
        return {}
    if kind == "optimize":
        return _design_request(mission, payload)
    return {"request": _study_request(kind, mission, payload)}


def _strings(payload: dict[str, Any], name: str, most: int) -> list[str]:
    """A list of non-empty strings (blank entries dropped), at most ``most``."""
    value = payload.get(name) or []
    if isinstance(value, str):
        value = [value]
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise RequestError(f"request.{name}", f"{name} = {value!r}: a list of texts")
    items = [v.strip() for v in value if v.strip()]
    if len(items) > most:
        raise RequestError(f"request.{name}", f"{len(items)} {name}: at most {most}")
    return items


def _design_request(mission: Mission, payload: dict[str, Any]) -> dict[str, Any]:
    """An optimization's design grids, requirements and time model, each checked as
    :func:`baretether.api.optimize` checks it."""
    from baretether.api import TIME_MODELS
    from baretether.design.grids import design_grid
    from baretether.design.requirements import parse_requirement

    grids = _strings(payload, "grids", MAX_LIST_ITEMS)
    require = _strings(payload, "require", MAX_LIST_ITEMS)
    time_model = payload.get("time_model") or "first-day"
    for grid in grids:
        try:
            design_grid(grid, mission)
        except ValueError as exc:
            raise RequestError("request.grids", str(exc)) from None
    for text in require:
        try:
            parse_requirement(text)
        except ValueError as exc:
            raise RequestError("request.require", str(exc)) from None
    if time_model not in TIME_MODELS:
        raise RequestError(
            "request.time_model", f"time_model = {time_model!r}: one of {', '.join(TIME_MODELS)}"
        )
    return {"grids": grids, "require": require, "time_model": time_model}


def _study_request(kind: str, mission: Mission, payload: dict[str, Any]) -> Any:
    """A study's request in its form (:class:`~baretether.studies.study.StudyRequest`),
    checked by preparing the study's cases (nothing runs)."""
    study = study_of(kind)
    form = study.request
    if form.kind == "ranges":
        field = "request.params"
        request: Any = _strings(payload, "params", form.most)
        if not request:
            raise RequestError(field, f"no {form.label}: {form.help}")
        checked: Any = request
    else:
        field = "request.samples"
        value = payload.get("samples")
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        if form.auto and value == "auto":
            request = "auto"
        elif isinstance(value, int) and not isinstance(value, bool) and 1 <= value <= form.most:
            request = value
        else:
            raise RequestError(field, f"samples = {value!r}: {form.help}")
        checked = 1  # the mission's side of the study (a sample of 10⁵ takes seconds to draw)
        field = "request"  # what a one-sample study refuses is the mission's ([uncertainty])
    try:
        study.prepare(mission, checked)
    except ValueError as exc:
        raise RequestError(field, str(exc)) from None
    return request
