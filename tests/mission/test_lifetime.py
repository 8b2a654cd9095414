"""The lifetime rules' one home (issue 41, item 1): a run against a rule, the cases' times.

Source: the rules as the summaries state them (IADC §5.3.2 / ISO 24113: 25 years; FCC 2022 and
ESA's Zero Debris: 5 years), judged on the time to the run's end point in Julian years."""

from __future__ import annotations

import math

import numpy as np

from baretether.constants import JULIAN_YEAR_DAYS
from baretether.mission.lifetime import LIFETIME_RULES_YEARS, end_years, rule_met


def test_the_rules() -> None:
    assert LIFETIME_RULES_YEARS == (5, 25)


def test_a_run_against_a_rule() -> None:
    assert rule_met(4.9, True, 5) is True
    assert rule_met(5.1, True, 5) is False
    assert rule_met(5.0, False, 5) is False  # the span is over without the end point
    assert rule_met(3.0, False, 5) is None  # the run stopped early: undecided


def test_the_cases_times_in_years() -> None:
    """Issue 38: the years to re-entry, not to the final altitude (a row's deorbit time)."""
    rows = [
        {"deorbit_time_days": 300.0, "reentry_time_days": JULIAN_YEAR_DAYS,
         "status": "reentered", "natural_deorbit_time_days": 10.0,
         "natural_reentry_time_days": None, "natural_status": "time-limit"},
        {"deorbit_time_days": 2 * JULIAN_YEAR_DAYS, "reentry_time_days": None,
         "status": "time-limit", "natural_deorbit_time_days": 700.0,
         "natural_reentry_time_days": 730.5, "natural_status": "reentered"},
    ]  # fmt: skip
    assert np.array_equal(end_years(rows), [1.0, math.inf])
    assert np.array_equal(end_years(rows, "natural_"), [math.inf, 2.0])
