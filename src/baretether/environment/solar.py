"""Named solar-activity levels and the indices they stand for.

The three levels are the long-term solar and geomagnetic activity levels that ECSS-E-ST-10-04C
(Space environment, 2008, Table 8-1, "long-term solar and geomagnetic activity levels") gives
for thermosphere models; values as recalled from that table (not re-checked against a printed
copy here):

========  ======  =======  ====
level     F10.7   F10.7a   Ap
========  ======  =======  ====
low        65       65      0
mean      140      140     15
high      250      250     45
========  ======  =======  ====

F10.7 in solar flux units (1 sfu = 1e-22 W m⁻² Hz⁻¹), F10.7a its 81-day average, Ap the daily
planetary geomagnetic index. A named level is constant over the whole mission; give ``f107``/``ap``
in the mission file for a specific value.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from datetime import date
from pathlib import Path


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


@dataclass(frozen=True)
class SpaceWeather:
    """Daily indices from a CelesTrak space-weather CSV (``SW-All.csv`` layout: columns DATE,
    AP_AVG, F10.7_OBS, F10.7_OBS_CENTER81, ...). For a day: F10.7 of the day before (as NRLMSIS
    wants it), the 81-day centred average, and the daily Ap."""

    days: tuple[date, ...]
    f107_obs: tuple[float, ...]
    f107_center81: tuple[float, ...]
    ap_avg: tuple[float, ...]

    def at(self, day: date) -> SolarActivity:
        """The indices for ``day`` (clamped to the file's first and last days)."""
        import bisect

        k = min(max(bisect.bisect_left(self.days, day), 1), len(self.days) - 1)
        return SolarActivity(
            f107=self.f107_obs[k - 1], f107a=self.f107_center81[k], ap=self.ap_avg[k]
        )


class SpaceWeatherError(ValueError):
    """A malformed space-weather file: the message names the file and the line."""


def read_space_weather_csv(path: str | Path) -> SpaceWeather:
    """Read a CelesTrak space-weather CSV; rows with missing values are skipped (predictions
    at the end of the file lack Ap); a malformed row is an error naming its line."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise SpaceWeatherError(f"{path}: cannot be read ({exc})") from None
    reader = csv.reader(io.StringIO(text))
    try:
        header = [h.strip() for h in next(reader)]
    except StopIteration:
        raise SpaceWeatherError(f"{path}: empty") from None
    need = ("DATE", "AP_AVG", "F10.7_OBS", "F10.7_OBS_CENTER81")
    missing = [c for c in need if c not in header]
    if missing:
        raise SpaceWeatherError(f"{path}, line 1: header lacks {', '.join(missing)}")
    idx = [header.index(c) for c in need]
    days, obs, c81, aps = [], [], [], []
    for number, row in enumerate(reader, start=2):
        if not row or not any(cell.strip() for cell in row):
            continue
        try:
            fields = [row[i].strip() for i in idx]
        except IndexError:
            raise SpaceWeatherError(f"{path}, line {number}: too few columns") from None
        if any(f == "" for f in fields):
            continue
        try:
            day = date.fromisoformat(fields[0])
            ap, f, fa = float(fields[1]), float(fields[2]), float(fields[3])
        except ValueError:
            raise SpaceWeatherError(
                f"{path}, line {number}: bad date or number in {','.join(fields)!r}"
            ) from None
        days.append(day)
        aps.append(ap)
        obs.append(f)
        c81.append(fa)
    if len(days) < 2:
        raise SpaceWeatherError(f"{path}: needs at least two complete days")
    return SpaceWeather(tuple(days), tuple(obs), tuple(c81), tuple(aps))
