"""The one batch engine of every study: a case, its plan, its seeds, running cases.

A case is the base mission plus the overrides that define it (a scan's grid values, a sample's
draws) and, when a study draws something that is no mission key, those draws (a compliance
sample's cuts). :func:`run_cases` runs them here or on any ``concurrent.futures.Executor`` (a
process pool, a Dask client's) and hands each outcome, in this process, to the caller as soon
as it finishes (the API writes it at once through :mod:`baretether.io.runs`, so an interrupted
batch resumes); :func:`prewarm` builds the base mission's environment caches once before the
cases start, so no worker rebuilds them.
"""

from __future__ import annotations

import json
import zlib
from collections.abc import Callable, Iterable
from concurrent.futures import Executor, as_completed
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from baretether.config import Mission, with_overrides

if TYPE_CHECKING:
    from baretether.mission.result import DeorbitResult

ROW_KEYS = (
    "deorbit_time_days",
    "reentry_time_days",
    "expected_cuts",
    "cut_probability",
    "survival_probability",
    "conductive_mass_ratio",
    "tether_system_mass_ratio",
    "max_current_A",
    "max_voltage_V",
    "status",
)
"""A deorbit case's numbers (a scan's and a Monte Carlo's table)."""


@dataclass(frozen=True)
class Case:
    """One case: its number, the overrides that define it, the input values (for the table)
    and the study's own draws that are no mission key, by name (a compliance sample's
    ``cuts``: (hazard, position) pairs, :class:`baretether.mission.cuts.TetherCut`)."""

    index: int
    overrides: tuple[str, ...]
    inputs: dict[str, Any]
    draws: dict[str, Any] = field(default_factory=dict)


def plan_of(cases: list[Case]) -> dict[str, Any]:
    """Everything that defines a batch: the number of cases, each one's overrides and each of
    the study's draws (written as ``plan.json`` in the folder; a resume must find the same
    plan)."""
    plan: dict[str, Any] = {"cases": len(cases), "overrides": [list(c.overrides) for c in cases]}
    for name in sorted({name for c in cases for name in c.draws if c.draws[name]}):
        plan[name] = [json.loads(json.dumps(c.draws.get(name, []))) for c in cases]
    return plan


def plan_difference(saved: dict[str, Any], cases: list[Case]) -> str | None:
    """Why ``cases`` is not the batch of a folder's ``plan.json`` (None when it is)."""
    plan = plan_of(cases)
    if saved.get("cases") != plan["cases"]:
        return f"the folder holds {saved.get('cases')} cases, this run asks for {plan['cases']}"
    overrides = saved.get("overrides", [])
    if not isinstance(overrides, list) or len(overrides) != len(plan["overrides"]):
        return "its plan.json does not list one set of overrides per case (damaged?)"
    for k, (old, new) in enumerate(zip(overrides, plan["overrides"], strict=True)):
        if old != new:
            shown = " ".join(map(str, old)) if isinstance(old, list) else repr(old)[:80]
            return f"case {k} differs ({shown} vs {' '.join(new)})"
    for name in sorted((set(saved) | set(plan)) - {"cases", "overrides"}):
        if saved.get(name) != plan.get(name):
            return f"the cases' drawn {name} differ"
    return None


def stream(seed: int, index: int, key: str) -> np.random.Generator:
    """The generator of one case's draw of one key (a stable CRC-32 of the key's name)."""
    return np.random.default_rng([seed, index, zlib.crc32(key.encode())])


@dataclass(frozen=True)
class CaseOutcome:
    """A finished case: its table row (inputs and key numbers) and, when kept, its history."""

    case: Case
    row: dict[str, Any]
    history: dict[str, np.ndarray] | None


def case_mission(mission: Mission, case: Case) -> Mission:
    """The mission of one case: the base mission with the case's overrides (validated)."""
    return with_overrides(mission, case.overrides, source=f"case {case.index}")


def check_cases(mission: Mission, cases: Iterable[Case]) -> None:
    """Validate the cases' missions (a MissionError names the first bad one) before any runs."""
    for case in cases:
        case_mission(mission, case)


def run_case(mission: Mission, case: Case, keep_history: bool = False) -> CaseOutcome:
    """Deorbit one case of the base ``mission``. A plain top-level function of picklable
    arguments, so it runs on process pools and Dask workers."""
    from baretether.mission.cadence import written_history
    from baretether.mission.deorbit import run_deorbit
    from baretether.mission.summary import deorbit_summary

    m = case_mission(mission, case)
    result = completed(run_deorbit(m))
    summary = deorbit_summary(m, result)
    row = {"case": case.index, **case.inputs}
    row.update({k: summary[k] for k in ROW_KEYS})
    rows_per_day = m.numerics.history_rows_per_day
    history = written_history(result.columns, rows_per_day) if keep_history else None
    return CaseOutcome(case, row, history)


def completed(result: DeorbitResult) -> DeorbitResult:
    """A case's deorbit, or KeyboardInterrupt when it was interrupted: a propagation stopped by
    Ctrl-C (or the web page's stop) returns what it computed as status "interrupted", which for
    a batch's case is not a finished case: the batch stops and keeps the cases before it
    (recorded as they were, a scan with one worker went on to the next case and wrote the
    interrupted one as if it had finished)."""
    if result.status == "interrupted":
        raise KeyboardInterrupt
    return result


CaseRunner = Callable[[Mission, Case, bool], CaseOutcome]
"""Runs one case (:func:`run_case`; a compliance sample's runner): a top-level function."""


def run_cases(
    mission: Mission,
    cases: Iterable[Case],
    executor: Executor | None,
    done: Callable[[CaseOutcome], None],
    keep_histories: bool = False,
    runner: CaseRunner | None = None,
) -> None:
    """Run ``cases`` with ``runner`` here (``executor`` None: one after the other) or on the
    executor, calling ``done`` in this process with each outcome as it finishes. A Ctrl-C
    cancels the cases not started and is re-raised: every case already handed to ``done`` is
    kept."""
    cases = list(cases)
    runner = runner or run_case
    if executor is None:
        for case in cases:
            done(runner(mission, case, keep_histories))
        return
    futures = [executor.submit(runner, mission, case, keep_histories) for case in cases]
    try:
        for future in as_completed(futures):
            done(future.result())
    except KeyboardInterrupt:
        for future in futures:
            future.cancel()
        raise


def prewarm(mission: Mission) -> None:
    """Build the base mission's environment caches (ionosphere, atmosphere, tables) once."""
    from baretether.mission.context import MissionContext

    MissionContext.build(mission, window_days=min(mission.numerics.max_days, 120.0) + 1.0)
