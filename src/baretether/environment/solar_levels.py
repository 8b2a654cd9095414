"""The numpy-free part of :mod:`baretether.environment.solar`: the named constant levels, the
record's span and its error type. The mission schema (``config``) needs only these, so
validating a mission does not import numpy (start-up, issue 19)."""

from __future__ import annotations

from dataclasses import dataclass
from datetime import date

LAST_DAY = date(2130, 12, 31)
"""The drivers are built to this day (a mission may start until 2100 and last 25 years)."""
LAST_START = date(2100, 12, 31)
FIRST_RECORD_DAY = date(1957, 10, 2)
"""The first day of CelesTrak's record (SW-All: 1957-10-01 observed; the day after, the first
with a previous day's F10.7)."""


@dataclass(frozen=True)
class SolarActivity:
    """Solar and geomagnetic indices used by the ionosphere, atmosphere and debris models."""

    f107: float
    f107a: float
    ap: float


SOLAR_LEVELS: dict[str, SolarActivity] = {
    "low": SolarActivity(f107=65.0, f107a=65.0, ap=0.0),
    "mean": SolarActivity(f107=140.0, f107a=140.0, ap=15.0),
    "high": SolarActivity(f107=250.0, f107a=250.0, ap=45.0),
}


class SpaceWeatherError(ValueError):
    """A malformed space-weather file: the message names the file, the line and what was
    expected."""


def record_span() -> tuple[date, date]:
    """The first and last start day a mission on the record may have."""
    return FIRST_RECORD_DAY, LAST_START
