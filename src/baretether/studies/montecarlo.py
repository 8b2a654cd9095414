"""The Monte Carlo: deorbits of samples drawn from the mission's ``[uncertainty]`` (and, when
asked, its future solar cycles), their percentiles and the probability of meeting the lifetime
rules."""

from __future__ import annotations

import math
from datetime import UTC, datetime, timedelta
from typing import Any

import numpy as np

from baretether.config import Mission
from baretether.constants import JULIAN_YEAR_DAYS
from baretether.mission.lifetime import LIFETIME_RULES_YEARS, end_years
from baretether.studies.engine import ROW_KEYS, Case, stream
from baretether.studies.study import (
    Prepared,
    Study,
    StudyFacts,
    StudyRequest,
    StudyTable,
    percent,
)

MAX_SAMPLES = 100_000
CHECKED_SAMPLES = 200
"""The first samples validated before any runs."""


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
            drawn, known = _cycles(mission, stream(seed, index, "solar_cycles"))
            overrides += (
                'models.solar_forecast="cycles"',
                f"models.solar_cycle_amplitudes_sfu={list(drawn.amplitudes_sfu)!r}",
                f"models.solar_cycle_lengths_years={list(drawn.lengths_years)!r}",
            )
            plain.update(cycle_columns(mission, drawn, known))
        cases.append(Case(index, overrides, plain))
    return cases


FIRST_DRAWN_CYCLE = 25
"""The cycle in progress at the record's last listed minimum (2019-12): the first drawn."""


def _cycles(mission: Mission, rng: np.random.Generator):
    """One case's future cycles, from the cycle in progress to the record's last day, and
    whether the cycle in progress kept its observed amplitude (the record saw its maximum)."""
    from baretether.environment.solar import (
        CYCLE_MINIMA,
        record_cycle_statistics,
        record_peak_in_progress,
    )
    from baretether.environment.solar_cycles import draw_cycles
    from baretether.environment.solar_levels import LAST_DAY

    path = mission.models.space_weather_file
    stats = record_cycle_statistics(path)
    known = record_peak_in_progress(path)
    years = (LAST_DAY - CYCLE_MINIMA[-1]).days / JULIAN_YEAR_DAYS
    return draw_cycles(stats, rng, years, known_amplitude_sfu=known), known is not None


def cycle_columns(mission: Mission, drawn: Any, known: bool) -> dict[str, float]:
    """A case's drawn cycles as table columns: the amplitude [sfu] and length [years] of each
    cycle that may overlap the run (from the cycle in progress to the one that starts by the run's
    end even at the shortest drawn length), the amplitude left out where it is the record's."""
    from baretether.environment.solar import CYCLE_MINIMA
    from baretether.environment.solar_cycles import LENGTH_MIN_YEARS

    end = mission.start.date() + timedelta(days=mission.numerics.max_days)
    span_years = max((end - CYCLE_MINIMA[-1]).days, 0) / JULIAN_YEAR_DAYS
    count = min(len(drawn.amplitudes_sfu), int(span_years // LENGTH_MIN_YEARS) + 1)
    out: dict[str, float] = {}
    for k in range(count):
        n = FIRST_DRAWN_CYCLE + k
        if not (k == 0 and known):
            out[f"cycle_{n}_amplitude_sfu"] = drawn.amplitudes_sfu[k]
        out[f"cycle_{n}_length_years"] = drawn.lengths_years[k]
    return out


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


def _override(key: str, value: Any) -> str:
    if isinstance(value, datetime):
        return f"{key}={value.strftime('%Y-%m-%dT%H:%M:%SZ')}"
    return f"{key}={float(value)!r}"


def _plain(value: Any) -> Any:
    return value.isoformat() if isinstance(value, datetime) else float(value)


def check_samples(samples: int) -> None:
    """A sample count a study accepts (ValueError naming it)."""
    if not 1 <= samples <= MAX_SAMPLES:
        raise ValueError(f"samples = {samples}: must be 1 to {MAX_SAMPLES}")


def drawn_keys(mission: Mission, cases: list[Case]) -> list[str]:
    """The table's input columns of a sample: what each case drew (the ``[uncertainty.vary]``
    keys, and the cycle amplitudes when cycles are drawn)."""
    return list(cases[0].inputs) if cases else list(mission.uncertainty.vary)


def prepare_montecarlo(mission: Mission, samples: int) -> Prepared:
    """``samples`` cases drawn from the mission's ``[uncertainty.vary]``."""
    check_samples(samples)
    if not mission.uncertainty.vary:
        raise ValueError(
            "[uncertainty.vary] is empty; declare distributions, e.g. "
            '"satellite.mass_kg" = {distribution = "normal", mean = 500, std = 20}'
        )
    cases = montecarlo_cases(mission, samples)
    return Prepared(mission, cases, drawn_keys(mission, cases), CHECKED_SAMPLES, [])


def statistics(rows: list[dict[str, Any]], deadline_years: float | None) -> dict[str, Any]:
    """Percentiles of the time to the final altitude (BETsMA's deorbit), of the time to
    re-entry (None: a percentile beyond the run, not re-entered) and of the cut probability;
    the probability of re-entering within each rule's span and the deadline."""
    t = np.array([r["deorbit_time_days"] for r in rows])
    within = end_years(rows)
    p_cut = np.array([r["cut_probability"] for r in rows])
    nc = np.array([r["expected_cuts"] for r in rows])
    pct = (5, 25, 50, 75, 95)
    reentry = np.percentile(within * JULIAN_YEAR_DAYS, pct, method="inverted_cdf")
    out: dict[str, Any] = {
        "cases": len(rows),
        "deorbit_time_days_percentiles": {f"p{p}": float(np.percentile(t, p)) for p in pct},
        "reentry_time_days_percentiles": {
            f"p{p}": float(v) if math.isfinite(v) else None
            for p, v in zip(pct, reentry, strict=True)
        },
        "cut_probability_percentiles": {f"p{p}": float(np.percentile(p_cut, p)) for p in pct},
        "mean_survival_probability": float(np.mean(np.exp(-nc))),
        "fraction_reentered": float(np.mean(np.isfinite(within))),
    }
    rules = {float(rule) for rule in LIFETIME_RULES_YEARS}
    for years in sorted(rules | ({deadline_years} if deadline_years else set())):
        out[f"probability_reentry_within_{years:g}_years"] = float(np.mean(within <= years))
    return out


def montecarlo_statistics(rows: list[dict[str, Any]], facts: StudyFacts) -> dict[str, Any]:
    """:func:`statistics` of the sample, with the facts' deadline."""
    return statistics(rows, facts.deadline_years) if rows else {"cases": 0}


def montecarlo_table(
    summary: dict[str, Any], rows: list[dict[str, Any]], keys: list[str]
) -> StudyTable:
    """The sample's statistics: medians and 5–95 % ranges, the rules' probabilities."""
    s = summary
    title = f"Monte Carlo: {len(rows)} of {s.get('total_cases', len(rows))} cases"
    cells: list[list[str]] = []
    if s.get("cases"):
        t = s["deorbit_time_days_percentiles"]
        r = {k: "later" if v is None else f"{v:.1f}"
             for k, v in s["reentry_time_days_percentiles"].items()}  # fmt: skip
        nc = {k: percent(v) for k, v in s["cut_probability_percentiles"].items()}
        cells += [
            [
                "time to the final altitude, median (5–95 %)",
                f"{t['p50']:.1f} ({t['p5']:.1f}–{t['p95']:.1f}) days",
            ],
            [
                "time to re-entry, median (5–95 %)",
                f"{r['p50']} ({r['p5']}–{r['p95']}) days",
            ],
            ["cut probability, median (5–95 %)", f"{nc['p50']} ({nc['p5']}–{nc['p95']}) %"],
            ["mean survival probability", f"{percent(s['mean_survival_probability'])} %"],
            ["re-entered within the run", f"{percent(s['fraction_reentered'], 1)} %"],
        ]
        for key, value in s.items():
            if key.startswith("probability_reentry_within_"):
                years = key.removeprefix("probability_reentry_within_").replace("_", " ")
                cells.append([f"re-entry within {years}", f"{percent(value, 1)} %"])
    return StudyTable(title, [("quantity", "left"), ("value", "right")], cells)


def montecarlo_listing(summary: dict[str, Any]) -> str:
    """The median time to re-entry."""
    times = summary.get("reentry_time_days_percentiles")
    if not times:
        return ""
    return f"re-entry median {'later' if times['p50'] is None else format(times['p50'], '.1f')}"


MONTECARLO = Study(
    prefix="mc",
    label="Monte Carlo",
    short_label="Monte Carlo",
    unit="cases",
    prepare=prepare_montecarlo,
    row_keys=ROW_KEYS,
    statistics=montecarlo_statistics,
    table=montecarlo_table,
    listing=montecarlo_listing,
    figures=("histograms",),
    request=StudyRequest(
        "samples",
        "samples",
        f"a whole number from 1 to {MAX_SAMPLES}, drawn from [uncertainty]",
        most=MAX_SAMPLES,
    ),
)
