"""The one batch engine (scans, Monte Carlo): the cases, their seeds, running them, statistics.

A case is the base mission plus the overrides that define it: a grid (:func:`grid_cases`, from
ranges read by :func:`parse_range`) or draws from the mission's ``[uncertainty]``
(:func:`montecarlo_cases`). :func:`run_cases` runs them here or on any
``concurrent.futures.Executor`` (a process pool, a Dask client's) and hands each outcome, in
this process, to the caller as soon as it finishes (the API writes it at once through
:mod:`baretether.io.runs`, so an interrupted batch resumes); :func:`prewarm` builds the base
mission's environment caches once before the cases start, so no worker rebuilds them.
"""

from __future__ import annotations

import itertools
import math
import zlib
from collections.abc import Callable, Iterable
from concurrent.futures import Executor, as_completed
from dataclasses import dataclass
from datetime import UTC, datetime, timedelta
from typing import Any

import numpy as np

from baretether.config import Mission, with_overrides
from baretether.mission.lifetime import LIFETIME_RULES_YEARS, end_years, reached_end

ROW_KEYS = (
    "deorbit_time_days",
    "cut_probability",
    "survival_probability",
    "conductive_mass_ratio",
    "tether_system_mass_ratio",
    "max_current_A",
    "max_voltage_V",
    "status",
)


@dataclass(frozen=True)
class Case:
    """One case: its number, the overrides that define it, the input values (for the table)
    and, in a compliance study, the tape's drawn cuts ((hazard, position) pairs:
    :class:`baretether.mission.averaged.TetherCut`)."""

    index: int
    overrides: tuple[str, ...]
    inputs: dict[str, Any]
    cuts: tuple[tuple[float, float], ...] = ()


MAX_RANGE_VALUES = 1000


def parse_range(spec: str) -> tuple[str, list[float]]:
    """``section.key=START:STOP:STEP`` → (key, values), inclusive of STOP. Raises ValueError
    naming the spec and what it must look like."""
    key, sep, rng = spec.partition("=")
    try:
        start, stop, step = (float(x) for x in rng.split(":"))
    except ValueError:
        raise ValueError(f"{spec!r}: must look like section.key=START:STOP:STEP") from None
    if not all(math.isfinite(x) for x in (start, stop, step)):
        raise ValueError(f"{spec!r}: START, STOP and STEP must be finite numbers")
    if not sep or "." not in key or step <= 0 or stop < start:
        raise ValueError(
            f"{spec!r}: must look like section.key=START:STOP:STEP with STEP > 0 and STOP ≥ START"
        )
    n = int((stop - start) / step + 1e-9) + 1
    if n > MAX_RANGE_VALUES:
        raise ValueError(f"{spec!r}: {n} values; at most {MAX_RANGE_VALUES}")
    return key.strip(), [start + k * step for k in range(n)]


def grid_cases(params: list[tuple[str, list[float]]]) -> list[Case]:
    """The one- or two-parameter grid (cartesian product) of ``params``; each case's overrides
    are its grid values only (the base mission carries the rest)."""
    keys = [k for k, _ in params]
    cases = []
    for index, values in enumerate(itertools.product(*(v for _, v in params))):
        overrides = tuple(f"{k}={v!r}" for k, v in zip(keys, values, strict=True))
        cases.append(Case(index, overrides, dict(zip(keys, values, strict=True))))
    return cases


def montecarlo_cases(mission: Mission, samples: int, cycles: bool | None = None) -> list[Case]:
    """``samples`` cases drawn from the mission's ``[uncertainty]`` with its seed, and (with
    ``cycles``, default ``uncertainty.solar_cycles``) each case's future solar cycles
    (:func:`~baretether.environment.solar_cycles.draw_cycles`, to the record's last day) as
    ``models.solar_forecast = "cycles"`` overrides.

    Each (case, key) pair has its own stream, seeded by (seed, case index, a hash of the key):
    case k's draw does not depend on how many cases there are, nor on the other keys, so a
    sample of 20 extends a sample of 12 and a resumed folder never mixes two samples.
    """
    vary = mission.uncertainty.vary
    seed = mission.uncertainty.seed
    if cycles is None:
        cycles = bool(mission.uncertainty.solar_cycles)
    if cycles and not mission.models.uses_record:
        raise ValueError(
            "uncertainty.solar_cycles draws the record's future cycles: it needs "
            "models.solar_activity = 'record' (the default), not a constant level"
        )
    cases = []
    for index in range(samples):
        inputs = {key: _draw(dist, stream(seed, index, key)) for key, dist in vary.items()}
        overrides = tuple(_override(k, v) for k, v in inputs.items())
        plain = {k: _plain(v) for k, v in inputs.items()}
        if cycles:
            drawn = _cycles(mission, stream(seed, index, "solar_cycles"))
            overrides += (
                'models.solar_forecast="cycles"',
                f"models.solar_cycle_amplitudes_sfu={list(drawn.amplitudes_sfu)!r}",
                f"models.solar_cycle_lengths_years={list(drawn.lengths_years)!r}",
            )
            plain["cycle_25_amplitude_sfu"] = drawn.amplitudes_sfu[0]
            plain["cycle_26_amplitude_sfu"] = drawn.amplitudes_sfu[1]
        cases.append(Case(index, overrides, plain))
    return cases


def _cycles(mission: Mission, rng: np.random.Generator):
    """One case's future cycles, from the cycle in progress to the record's last day."""
    from baretether.constants import JULIAN_YEAR_DAYS
    from baretether.environment.solar import CYCLE_MINIMA, record_cycle_statistics
    from baretether.environment.solar_cycles import draw_cycles
    from baretether.environment.solar_levels import LAST_DAY

    stats = record_cycle_statistics(mission.models.space_weather_file)
    return draw_cycles(stats, rng, (LAST_DAY - CYCLE_MINIMA[-1]).days / JULIAN_YEAR_DAYS)


def stream(seed: int, index: int, key: str) -> np.random.Generator:
    """The generator of one case's draw of one key (a stable CRC-32 of the key's name)."""
    return np.random.default_rng([seed, index, zlib.crc32(key.encode())])


def _draw(dist: Any, rng: np.random.Generator) -> Any:
    """One value of a ``[uncertainty]`` distribution."""
    if dist.distribution == "uniform":
        return float(rng.uniform(dist.min, dist.max))
    if dist.distribution == "loguniform":
        return float(math.exp(rng.uniform(math.log(dist.min), math.log(dist.max))))
    if dist.distribution == "normal":
        return float(rng.normal(dist.mean, dist.std))
    lo = datetime.fromisoformat(str(dist.min).replace("z", "Z"))
    hi = datetime.fromisoformat(str(dist.max).replace("z", "Z"))
    seconds = float(rng.uniform(0.0, (hi - lo).total_seconds()))
    return (lo + timedelta(seconds=seconds)).astimezone(UTC).replace(microsecond=0)


def plan_of(cases: list[Case]) -> dict[str, Any]:
    """Everything that defines a batch: the number of cases and each one's overrides (written
    as ``plan.json`` in the folder; a resume must find the same plan)."""
    plan: dict[str, Any] = {"cases": len(cases), "overrides": [list(c.overrides) for c in cases]}
    if any(c.cuts for c in cases):
        plan["cuts"] = [[list(cut) for cut in c.cuts] for c in cases]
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
    if saved.get("cuts") != plan.get("cuts"):
        return "the cases' drawn cuts differ"
    return None


def _override(key: str, value: Any) -> str:
    if isinstance(value, datetime):
        return f"{key}={value.strftime('%Y-%m-%dT%H:%M:%SZ')}"
    return f"{key}={float(value)!r}"


def _plain(value: Any) -> Any:
    return value.isoformat() if isinstance(value, datetime) else float(value)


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
    from baretether.mission.deorbit import run_deorbit
    from baretether.mission.summary import deorbit_summary

    m = case_mission(mission, case)
    result = run_deorbit(m)
    summary = deorbit_summary(m, result)
    row = {"case": case.index, **case.inputs}
    row.update({k: summary[k] for k in ROW_KEYS})
    return CaseOutcome(case, row, result.columns if keep_history else None)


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


def statistics(rows: list[dict[str, Any]], deadline_years: float | None) -> dict[str, Any]:
    """Percentiles of deorbit time and cut probability; the probability of meeting deadlines."""
    t = np.array([r["deorbit_time_days"] for r in rows])
    reached = np.array([reached_end(r["status"]) for r in rows])
    nc = np.array([r["cut_probability"] for r in rows])
    pct = (5, 25, 50, 75, 95)
    out: dict[str, Any] = {
        "cases": len(rows),
        "deorbit_time_days_percentiles": {f"p{p}": float(np.percentile(t, p)) for p in pct},
        "cut_probability_percentiles": {f"p{p}": float(np.percentile(nc, p)) for p in pct},
        "mean_survival_probability": float(np.mean(np.exp(-nc))),
        "fraction_reaching_final_altitude": float(np.mean(reached)),
    }
    within = end_years(rows)
    rules = {float(rule) for rule in LIFETIME_RULES_YEARS}
    for years in sorted(rules | ({deadline_years} if deadline_years else set())):
        out[f"probability_deorbit_within_{years:g}_years"] = float(np.mean(within <= years))
    return out
