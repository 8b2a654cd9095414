"""Lifetime predictions checked on real re-entries (issue 44, item 3).

A set of real natural re-entries in the format of the development set shipped with the tests
(``tests/data/reentries/dev_set.json``: per object its published TLEs, all at least 90 days before
its catalogued decay date, and that date; README beside it). For each object: the drag fit on its
whole history (:func:`baretether.studies.drag_fit.fit_drag`) in the given mission's environment,
then the natural decay from its last element set with its 90 % window
(:mod:`baretether.mission.reentry_window`), against the catalogued decay. The decay date has a
one-day resolution: the real re-entry is taken at its noon (±0.5 day). The relative error is
(predicted − real)/real of the time from the last element set to re-entry.

Masses only set the area printed (the decay depends on C_D A/M alone): the record's mass, else
:data:`DEFAULT_MASS_KG`.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from datetime import UTC, datetime, timedelta
from pathlib import Path
from typing import Any

from baretether.config import Mission, with_overrides
from baretether.tle import tle_history

DEFAULT_MASS_KG = 100.0
"""The mass of an object whose record gives none [kg] (the prediction does not depend on it)."""


@dataclass(frozen=True)
class ReentryCase:
    """One real re-entry: the object, its element sets and its catalogued decay day."""

    norad_id: int
    name: str
    category: str
    lines: tuple[str, ...]
    decay_day: str
    """The catalogued decay date (UTC day, ISO)."""
    mass_kg: float | None


def read_reentry_set(path: str | Path) -> list[ReentryCase]:
    """The objects of a re-entry set file (the development set's JSON format)."""
    data = json.loads(Path(path).read_text(encoding="utf-8"))
    cases = []
    for o in data["objects"]:
        lines = tuple(x for t in o["tles"] for x in (t["line1"], t["line2"]))
        mass = (o.get("mass") or {}).get("kg")
        decay = o["decay"]["date_utc"]
        weight = None if mass is None else float(mass)
        case = ReentryCase(int(o["norad_id"]), o["name"], o.get("category", ""), lines, decay,
                           weight)  # fmt: skip
        cases.append(case)
    return cases


def check_case(base: Mission, case: ReentryCase) -> dict[str, Any]:
    """The fit and prediction of one case against its real decay (module doc)."""
    from baretether.studies.drag_fit import DragFitError, fit_drag

    history = tle_history(case.lines, f"object {case.norad_id}")
    mass = case.mass_kg or DEFAULT_MASS_KG
    mission = with_overrides(base, [f"satellite.mass_kg={mass!r}"], source="re-entry check")
    real = datetime.fromisoformat(case.decay_day).replace(tzinfo=UTC) + timedelta(hours=12)
    row: dict[str, Any] = {"norad_id": case.norad_id, "name": case.name,
                           "category": case.category, "element_sets": len(history),
                           "real_decay": case.decay_day}  # fmt: skip
    try:
        fit = fit_drag(mission, history)
    except DragFitError as exc:
        return {**row, "error": str(exc)}
    last = datetime.fromisoformat(fit.last_epoch)
    real_days = (real - last).total_seconds() / 86400.0
    p = fit.predicted_reentry
    days = p.get("reentry_time_days")
    low, high = p.get("reentry_time_days_interval") or (None, None)
    return {
        **row,
        "last_epoch": fit.last_epoch,
        "ballistic_coefficient_m2_kg": fit.ballistic_coefficient_m2_kg,
        "solar_exponent": fit.solar_exponent,
        "left_out": len(fit.outliers),
        "changes": len(fit.change_epochs),
        "real_days": real_days,
        "predicted_days": days,
        "predicted_date": p.get("reentry_date"),
        "interval_days": [low, high],
        "relative_error": None if days is None else (days - real_days) / real_days,
        "covered": low is not None and low <= real_days and (high is None or real_days <= high),
    }


def check_reentries(
    base: Mission, cases: list[ReentryCase], progress: Callable[[int, int], None] | None = None
) -> Iterator[dict[str, Any]]:
    """:func:`check_case` for each case, in order (``progress(done, total)`` after each)."""
    for k, case in enumerate(cases):
        yield check_case(base, case)
        if progress is not None:
            progress(k + 1, len(cases))


def score(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """The set's figures: mean and largest |error|, how many within 10 % and 15 %, the bias
    (mean signed error), how many predicted late, and the windows' coverage."""
    errors = [r["relative_error"] for r in rows if r.get("relative_error") is not None]
    size = [abs(e) for e in errors]
    return {
        "objects": len(rows),
        "predicted": len(errors),
        "mean_abs_error": sum(size) / len(size) if size else math.nan,
        "max_abs_error": max(size) if size else math.nan,
        "within_10_percent": sum(e <= 0.10 for e in size),
        "within_15_percent": sum(e <= 0.15 for e in size),
        "bias": sum(errors) / len(errors) if errors else math.nan,
        "predicted_late": sum(e > 0 for e in errors),
        "covered": sum(bool(r.get("covered")) for r in rows),
    }
