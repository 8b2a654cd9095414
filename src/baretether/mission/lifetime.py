"""The post-mission disposal rules, in one place: which rules, what counts as the end of a run
(re-entry), and how long a run (or each case of a batch) took to get there, in years.

Every judge of a lifetime uses these: a deorbit's summary (:func:`baretether.mission.summary.
lifetime_verdict`), a Monte Carlo's statistics (:func:`baretether.studies.montecarlo.
statistics`) and a compliance study (:mod:`baretether.studies.compliance`). A year is the
Julian year (:data:`baretether.constants.JULIAN_YEAR_DAYS`, 365.25 days), as in the rules.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from baretether.constants import JULIAN_YEAR_DAYS
from baretether.mission.status import REENTERED

LIFETIME_RULES_YEARS = (5, 25)
"""The post-mission disposal rules a deorbit is judged by: 25 years (IADC Space Debris
Mitigation Guidelines §5.3.2, ISO 24113) and 5 years (US FCC, 47 CFR §25.114(d)(14)(vii), 2022;
ESA's Zero Debris approach)."""
END_STATUS = REENTERED
"""The status of a run that reached its end point, re-entry (``orbit.reentry_altitude_km``):
the rules count the years to it (physics-notes §11), not to the tape's target altitude."""


def reached_end(status: str) -> bool:
    """Whether a run of this status re-entered."""
    return status == END_STATUS


def years_of(days: float) -> float:
    """A span in days as Julian years."""
    return days / JULIAN_YEAR_DAYS


def end_years(rows: Sequence[dict[str, Any]], prefix: str = "") -> np.ndarray:
    """Each case's time to re-entry [years], tethered (``prefix`` "") or its natural decay
    ("natural_", a compliance sample's row); ∞ where it did not re-enter within its run."""
    days = np.array(
        [
            r[f"{prefix}reentry_time_days"] if reached_end(r[f"{prefix}status"]) else math.inf
            for r in rows
        ],
        float,
    )
    return days / JULIAN_YEAR_DAYS


def rule_met(years: float, reached: bool, rule: float) -> bool | None:
    """One run against a rule of ``rule`` years: True (it re-entered within it), False (it did
    not, and the span is over), None (the run ended before the span was over without
    re-entering: undecided)."""
    if reached:
        return years <= rule
    return False if years >= rule else None
