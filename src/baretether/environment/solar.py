"""Solar and geomagnetic indices: the recorded history by default, or a named constant level.

**The record** (``models.solar_activity = "record"``, the default). CelesTrak's space-weather
file (SpaceWx format, https://celestrak.org/SpaceData/SpaceWx-format.php; the copy shipped in
``baretether/data/SW-All.txt`` was updated 2025-07-21, observed to 2025-07-20) gives, per day from
1957-10-01, the 3-hour and daily Ap, the observed and 1-AU-adjusted F10.7 and their 81-day centred
means; then 45 days of daily and ~16 years of monthly predictions. A newer download of the same
file (``SW-All.txt``, or its CSV twin ``SW-All.csv``) can replace it (``space_weather_file``).
The daily series used here is, in order:

1. the observed days (an F10.7 above 400 sfu or missing is a radio burst or a gap: it is replaced
   by its 81-day mean, as pymsis does);
2. the daily predictions;
3. the monthly predictions, taken at mid-month and interpolated linearly to days (from the last
   daily prediction, so the series is continuous); Ap is not predicted monthly: the mean cycle's
   Ap at that phase (below) is used;
4. beyond the last monthly prediction, a **synthetic cycle**: the mean of the five complete
   recorded cycles 20–24 (minima of the 13-month smoothed sunspot number, SILSO: 1964-10,
   1976-03, 1986-09, 1996-08, 2008-12, 2019-12), each folded onto its own phase [0, 1), averaged
   month by month and 13-month smoothed; continued in phase from the 2019-12 minimum with the mean
   period (11.04 years); joined continuously to the last prediction by an offset that decays
   with a one-year e-folding time. Ap follows the mean cycle's Ap; the observed F10.7 is the
   adjusted one divided by (r/1 AU)², r = 1 − 0.01672 cos(2π(d − 4)/365.25).

**Which index each model gets** (physics-notes §7):

- NRLMSIS 2.1: the *observed* F10.7 of the previous day, its 81-day centred mean and the daily Ap
  (the quantities NRLMSIS was fitted to; pymsis' own file reader takes F10.7_OBS and
  F10.7_OBS_CENTER81 the same way, pymsis/utils.py);
- PyIRI: the 13-month smoothed *adjusted* F10.7 (PyIRI turns it into the 12-month running indices
  IG12 and R12), smoothed as SILSO smooths sunspot numbers: monthly means, then
  (½ M₋₆ + M₋₅ + … + M₅ + ½ M₆)/12 at mid-month, interpolated to days;
- NASA-91: the same 13-month smoothed F10.7, one year before the day.

**Named levels** (``low``/``mean``/``high``) are the long-term levels of ECSS-E-ST-10-04C
(Table 8-1), values as recalled from that table (not re-checked against a printed copy here):

========  ======  =======  ====
level     F10.7   F10.7a   Ap
========  ======  =======  ====
low        65       65      0
mean      140      140     15
high      250      250     45
========  ======  =======  ====

They (or explicit ``f107``/``ap``) are constant over the mission. F10.7 in solar flux units
(1 sfu = 1e-22 W m⁻² Hz⁻¹). ``solar_flux_scale`` multiplies every F10.7 (never Ap).
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from datetime import date, timedelta
from functools import lru_cache
from importlib import resources
from itertools import pairwise
from pathlib import Path

import numpy as np

from baretether.constants import JULIAN_YEAR_DAYS
from baretether.environment.solar_cycles import (
    CycleStatistics,
    FutureCycles,
    cycle_series,
    cycle_statistics,
    peak_in_progress,
)
from baretether.environment.solar_levels import (
    FIRST_RECORD_DAY,
    LAST_DAY,
    SolarActivity,
    SpaceWeatherError,
)
from baretether.user_files import UserFileError, read_text

OBSERVED, DAILY_PREDICTED, MONTHLY_PREDICTED, SYNTHETIC = 0, 1, 2, 3
KIND_NAMES = ("observed", "daily predicted", "monthly predicted", "synthetic")
CYCLE_MINIMA = (
    date(1964, 10, 15),
    date(1976, 3, 15),
    date(1986, 9, 15),
    date(1996, 8, 15),
    date(2008, 12, 15),
    date(2019, 12, 15),
)
"""Minima of the 13-month smoothed sunspot number (SILSO, WDC-SILSO Royal Observatory of
Belgium), cycles 20 to 25; cycles 20–24 are complete in the record."""
BLEND_DAYS = JULIAN_YEAR_DAYS
BURST_SFU = 400.0


# ------------------------------------------------------------------------------------------------
# The daily record


@dataclass(frozen=True)
class DailyRecord:
    """Daily indices from ``first_day`` on, one entry per consecutive day (numpy arrays)."""

    first_day: date
    f107_obs: np.ndarray
    f107_adj: np.ndarray
    f107_obs_c81: np.ndarray
    ap: np.ndarray
    kind: np.ndarray  # int8: OBSERVED, DAILY_PREDICTED, MONTHLY_PREDICTED, SYNTHETIC
    source: str
    updated: str
    forecast: str = "predicted"  # what follows the observed days (SOLAR_FORECASTS)

    @property
    def last_day(self) -> date:
        return self.first_day + timedelta(days=len(self.kind) - 1)

    def index(self, day: date) -> int:
        return (day - self.first_day).days


@dataclass(frozen=True)
class _Knots:
    """What a file holds before it becomes a daily series."""

    first_day: date
    daily: list[tuple[float, float, float, float, int]]  # obs, adj, c81 obs, Ap, kind
    monthly: list[tuple[date, float, float, float]]  # month, obs, adj, c81 obs


def _float(text: str, path: Path, number: int, name: str, span: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise SpaceWeatherError(
            f"{path}, line {number}: {name} ({span}) must be a number, found {text.strip()!r}"
        ) from None


def _f107_columns(line: str, path: Path, number: int) -> tuple[float, float, float]:
    """(observed F10.7, adjusted F10.7, observed Ctr81) of a SpaceWx line."""
    adj = _float(line[92:98], path, number, "adjusted F10.7", "characters 93–98")
    obs = _float(line[112:118], path, number, "observed F10.7", "characters 113–118")
    c81 = _float(line[118:124], path, number, "observed F10.7 Ctr81", "characters 119–124")
    return obs, adj, c81


def _parse_txt(path: Path, lines: list[str]) -> tuple[_Knots, str]:  # noqa: C901 (fixed format)
    """CelesTrak's SpaceWx text format: FORMAT(I4,I3,I3,I5,I3,8I3,I4,8I4,I4,F4.1,I2,I4,F6.1,I2,
    5F6.1) inside BEGIN/END OBSERVED, DAILY_PREDICTED and MONTHLY_PREDICTED blocks."""
    if not lines or not lines[0].startswith("DATATYPE CssiSpaceWeather"):
        raise SpaceWeatherError(
            f"{path}, line 1: expected 'DATATYPE CssiSpaceWeather' (CelesTrak's SpaceWx format) "
            "or a CSV header starting with DATE"
        )
    updated = next((ln[8:].strip() for ln in lines[:10] if ln.startswith("UPDATED")), "unknown")
    blocks: dict[str, list[tuple[int, str]]] = {}
    counts: dict[str, int] = {}
    current: str | None = None
    for number, line in enumerate(lines, start=1):
        if line.startswith("NUM_") and "_POINTS" in line:
            name, _, value = line.partition(" ")
            try:
                counts[name[4:-7]] = int(value)
            except ValueError:
                raise SpaceWeatherError(f"{path}, line {number}: bad count {value!r}") from None
        elif line.startswith("BEGIN "):
            current = line[6:].strip()
            blocks[current] = []
        elif line.startswith("END "):
            if current is None or line[4:].strip() != current:
                raise SpaceWeatherError(f"{path}, line {number}: {line.strip()!r} without BEGIN")
            current = None
        elif current is not None and line.strip():
            blocks[current].append((number, line))
    if current is not None:
        raise SpaceWeatherError(f"{path}: truncated (no 'END {current}' after line {len(lines)})")
    for name in ("OBSERVED", "DAILY_PREDICTED", "MONTHLY_PREDICTED"):
        if name not in blocks:
            raise SpaceWeatherError(f"{path}: no 'BEGIN {name}' block")
    if len(blocks["OBSERVED"]) < 2:
        raise SpaceWeatherError(f"{path}: needs at least two observed days")

    def day_of(number: int, line: str) -> date:
        try:
            return date(int(line[0:4]), int(line[4:7]), int(line[7:10]))
        except ValueError:
            raise SpaceWeatherError(
                f"{path}, line {number}: expected a date 'yyyy mm dd' in characters 1–10, "
                f"found {line[0:10]!r}"
            ) from None

    daily: list[tuple[float, float, float, float, int]] = []
    first = day_of(*blocks["OBSERVED"][0])
    expected = first
    for kind, name in ((OBSERVED, "OBSERVED"), (DAILY_PREDICTED, "DAILY_PREDICTED")):
        for number, line in blocks[name]:
            if len(line.rstrip()) < 124:
                raise SpaceWeatherError(
                    f"{path}, line {number}: expected 130 characters (SpaceWx format), found "
                    f"{len(line.rstrip())}"
                )
            day = day_of(number, line)
            if day != expected:
                raise SpaceWeatherError(
                    f"{path}, line {number}: expected {expected.isoformat()} (days must follow "
                    f"each other), found {day.isoformat()}"
                )
            ap = _float(line[78:82], path, number, "Ap", "characters 79–82")
            obs, adj, c81 = _f107_columns(line, path, number)
            daily.append((obs, adj, c81, ap, kind))
            expected = day + timedelta(days=1)
    monthly: list[tuple[date, float, float, float]] = []
    for number, line in blocks["MONTHLY_PREDICTED"]:
        day = day_of(number, line)
        if monthly and (day.year * 12 + day.month) != (
            monthly[-1][0].year * 12 + monthly[-1][0].month + 1
        ):
            raise SpaceWeatherError(
                f"{path}, line {number}: monthly predictions must follow each other, "
                f"{day.isoformat()} after {monthly[-1][0].isoformat()}"
            )
        monthly.append((day, *_f107_columns(line, path, number)))
    for name, rows in blocks.items():
        if name in counts and counts[name] != len(rows):
            raise SpaceWeatherError(
                f"{path}: NUM_{name}_POINTS says {counts[name]}, the block has {len(rows)} "
                "lines (truncated?)"
            )
    return _Knots(first, daily, monthly), updated


def _parse_csv(path: Path, text: str) -> tuple[_Knots, str]:
    """CelesTrak's SW-All.csv: columns DATE, AP_AVG, F10.7_OBS, F10.7_ADJ, F10.7_DATA_TYPE
    (OBS, INT, PRD or PRM), F10.7_OBS_CENTER81."""
    reader = csv.reader(io.StringIO(text))
    try:
        header = [h.strip() for h in next(reader)]
    except StopIteration:
        raise SpaceWeatherError(f"{path}: empty") from None
    need = ("DATE", "AP_AVG", "F10.7_OBS", "F10.7_ADJ", "F10.7_DATA_TYPE", "F10.7_OBS_CENTER81")
    missing = [c for c in need if c not in header]
    if missing:
        raise SpaceWeatherError(f"{path}, line 1: header lacks {', '.join(missing)}")
    col = {c: header.index(c) for c in need}
    daily: list[tuple[float, float, float, float, int]] = []
    monthly: list[tuple[date, float, float, float]] = []
    first: date | None = None
    expected: date | None = None
    for number, row in enumerate(reader, start=2):
        if not row or not any(cell.strip() for cell in row):
            continue
        try:
            cells = {c: row[i].strip() for c, i in col.items()}
        except IndexError:
            raise SpaceWeatherError(
                f"{path}, line {number}: too few columns (expected {len(header)})"
            ) from None
        try:
            day = date.fromisoformat(cells["DATE"])
        except ValueError:
            raise SpaceWeatherError(
                f"{path}, line {number}: bad date {cells['DATE']!r} (expected YYYY-MM-DD)"
            ) from None
        kind_text = cells["F10.7_DATA_TYPE"]
        obs = _float(cells["F10.7_OBS"], path, number, "F10.7_OBS", "column")
        adj = _float(cells["F10.7_ADJ"], path, number, "F10.7_ADJ", "column")
        c81 = _float(cells["F10.7_OBS_CENTER81"], path, number, "F10.7_OBS_CENTER81", "column")
        if kind_text == "PRM":
            monthly.append((day, obs, adj, c81))
            continue
        if kind_text not in ("OBS", "INT", "PRD"):
            raise SpaceWeatherError(
                f"{path}, line {number}: F10.7_DATA_TYPE must be OBS, INT, PRD or PRM, found "
                f"{kind_text!r}"
            )
        if monthly:
            raise SpaceWeatherError(f"{path}, line {number}: a daily row after monthly ones")
        if expected is not None and day != expected:
            raise SpaceWeatherError(
                f"{path}, line {number}: expected {expected.isoformat()} (days must follow "
                f"each other), found {day.isoformat()}"
            )
        ap = _float(cells["AP_AVG"], path, number, "AP_AVG", "column")
        daily.append((obs, adj, c81, ap, DAILY_PREDICTED if kind_text == "PRD" else OBSERVED))
        first = first or day
        expected = day + timedelta(days=1)
    if first is None or len(daily) < 2:
        raise SpaceWeatherError(f"{path}: needs at least two complete days")
    return _Knots(first, daily, monthly), "unknown (CSV)"


def mean_cycle(
    first: date, adj: np.ndarray, ap: np.ndarray, bins: int = 132
) -> tuple[np.ndarray, np.ndarray]:
    """(F10.7_adj, Ap) of the mean recorded cycle on ``bins`` phase bins (module doc)."""
    f_sum, a_sum, count = np.zeros(bins), np.zeros(bins), np.zeros(bins)
    for start, end in pairwise(CYCLE_MINIMA):
        i0, i1 = (start - first).days, (end - first).days
        if i0 < 0 or i1 > adj.size:
            continue
        phase = (np.arange(i1 - i0) / (i1 - i0) * bins).astype(int)
        np.add.at(f_sum, phase, adj[i0:i1])
        np.add.at(a_sum, phase, ap[i0:i1])
        np.add.at(count, phase, 1.0)
    if not np.all(count > 0):
        raise SpaceWeatherError("the record does not cover the cycles 20–24 (1964–2019)")
    f, a = f_sum / count, a_sum / count
    w = np.array([0.5] + [1.0] * 11 + [0.5]) / 12.0  # 13-month smoothing, periodic
    smooth = lambda x: np.convolve(np.concatenate([x[-6:], x, x[:6]]), w, mode="valid")  # noqa: E731
    return smooth(f), smooth(a)


def _distance_factor(days: np.ndarray) -> np.ndarray:
    """(1 AU / r)², r = 1 − 0.01672 cos(2π(d − 4)/365.25), d the day of year."""
    return (1.0 - 0.01672 * np.cos(2.0 * np.pi * (days - 4.0) / JULIAN_YEAR_DAYS)) ** -2


def _daily_record(
    knots: _Knots,
    source: str,
    updated: str,
    last_day: date,
    forecast: str = "predicted",
    cycles: FutureCycles | None = None,
) -> DailyRecord:
    d = np.array(knots.daily, dtype=float)
    obs, adj, c81, ap, kind = d[:, 0], d[:, 1], d[:, 2], d[:, 3], d[:, 4].astype(np.int8)
    bad = ~(obs > 0.0) | (obs > BURST_SFU)
    obs = np.where(bad, c81, obs)
    adj = np.where(~(adj > 0.0) | (adj > BURST_SFU), c81, adj)
    first = knots.first_day
    if forecast != "predicted":  # a percentile cycle follows the observed days (solar_cycles)
        n_obs = int(np.sum(kind == OBSERVED))
        obs, adj, c81, ap, kind = obs[:n_obs], adj[:n_obs], c81[:n_obs], ap[:n_obs], kind[:n_obs]
        knots = _Knots(first, knots.daily[:n_obs], [])
    n_days = (last_day - first).days + 1
    if n_days <= len(obs):
        raise SpaceWeatherError(f"{source}: the file already reaches {last_day}")
    f_cycle, a_cycle = mean_cycle(first, adj, ap)
    period = (CYCLE_MINIMA[-1] - CYCLE_MINIMA[0]).days / (len(CYCLE_MINIMA) - 1)
    day_numbers = np.arange(n_days, dtype=float)
    from_minimum = day_numbers - (CYCLE_MINIMA[-1] - first).days
    if forecast == "predicted":
        bins = ((from_minimum / period) % 1.0 * f_cycle.size).astype(int) % f_cycle.size
        future_adj = f_cycle[bins]
    else:  # adj holds the observed days alone here
        if forecast != "cycles":
            cycles = _observed_statistics(first, adj).percentile_cycles(
                forecast, period / JULIAN_YEAR_DAYS
            )
        assert cycles is not None, "solar_forecast 'cycles' comes with its cycles"
        future_adj, bins = cycle_series(f_cycle, from_minimum, cycles)
    days = np.datetime64(first.isoformat(), "D") + np.arange(n_days)
    doy = (days - days.astype("datetime64[Y]")).astype(float) + 1.0
    dist = _distance_factor(doy)
    out = {
        "obs": np.empty(n_days),
        "adj": np.empty(n_days),
        "c81": np.empty(n_days),
        "ap": a_cycle[bins].copy(),
    }
    kinds = np.full(n_days, SYNTHETIC, dtype=np.int8)
    n = len(obs)
    out["obs"][:n], out["adj"][:n], out["c81"][:n], out["ap"][:n] = obs, adj, c81, ap
    kinds[:n] = kind
    # monthly predictions at mid-month, joined linearly to the last daily value
    last = n - 1
    if knots.monthly:
        x = [float(last)] + [
            float((date(m.year, m.month, 15) - first).days) for m, *_ in knots.monthly
        ]
        end = int(x[-1])
        span = np.arange(n, end + 1, dtype=float)
        for j, name in ((1, "obs"), (2, "adj"), (3, "c81")):
            y = [out[name][last]] + [row[j] for row in knots.monthly]
            out[name][n : end + 1] = np.interp(span, x, y)
        kinds[n : end + 1] = MONTHLY_PREDICTED
        last = end
    # the synthetic cycle, joined by a decaying offset
    rest = day_numbers[last + 1 :]
    synth_adj = future_adj[last + 1 :]
    offset = out["adj"][last] - future_adj[last]
    adj_rest = synth_adj + offset * np.exp(-(rest - last) / BLEND_DAYS)
    out["adj"][last + 1 :] = adj_rest
    ratio = out["obs"][last] / (out["adj"][last] * dist[last])  # continuity of the observed
    obs_rest = adj_rest * dist[last + 1 :] * (1.0 + (ratio - 1.0) * np.exp(-(rest - last) / 30.0))
    out["obs"][last + 1 :] = obs_rest
    # the 81-day centred mean of the observed series, the ends padded with their edge values
    centred = np.convolve(np.pad(out["obs"], 40, mode="edge"), np.ones(81) / 81.0, mode="valid")
    c81_rest = centred[last + 1 :]
    offset81 = out["c81"][last] - c81_rest[0] if c81_rest.size else 0.0
    out["c81"][last + 1 :] = c81_rest + offset81 * np.exp(-(rest - last) / 81.0)
    return DailyRecord(
        first, out["obs"], out["adj"], out["c81"], out["ap"], kinds, source, updated, forecast
    )


def record_cycle_statistics(path: str | Path | None = None) -> CycleStatistics:
    """The cycle statistics of a record's observed days (:mod:`.solar_cycles`)."""
    record = load_record(path)
    n_obs = int(np.sum(record.kind == OBSERVED))
    return _observed_statistics(record.first_day, record.f107_adj[:n_obs])


@lru_cache(maxsize=8)
def record_peak_in_progress(path: str | Path | None = None) -> float | None:
    """The amplitude [sfu] of the cycle in progress if a record's observed days saw its maximum
    (:func:`~.solar_cycles.peak_in_progress`), else None."""
    record = load_record(path)
    n_obs = int(np.sum(record.kind == OBSERVED))
    smooth = smoothed_13_month(record.first_day, record.f107_adj[:n_obs])
    return peak_in_progress(record.first_day, smooth, n_obs, CYCLE_MINIMA[-1])


def _observed_statistics(first: date, observed_adj: np.ndarray) -> CycleStatistics:
    """:func:`~.solar_cycles.cycle_statistics` of the observed adjusted F10.7 from ``first``."""
    smooth = smoothed_13_month(first, observed_adj)
    return cycle_statistics(first, smooth, observed_adj.size, CYCLE_MINIMA)


def read_space_weather(
    path: str | Path,
    last_day: date = LAST_DAY,
    forecast: str = "predicted",
    cycles: FutureCycles | None = None,
) -> DailyRecord:
    """A CelesTrak space-weather file (SpaceWx text or CSV), extended to ``last_day`` by its
    predictions and the synthetic cycle (module doc), or after its observed days by a forecast
    percentile's cycles (``forecast``: ``p05``, ``p50``, ``p95``) or by given ``cycles``
    (``forecast = "cycles"``; :mod:`.solar_cycles`). Malformed files raise
    :class:`SpaceWeatherError` naming the file, the line and what was expected."""
    knots, updated = _parsed_file(str(path))
    return _daily_record(knots, str(path), updated, last_day, forecast, cycles)


def _parsed_file(path: str | Path) -> tuple[_Knots, str]:
    """The file's knots and its update line (the parsing of :func:`read_space_weather`)."""
    path = Path(path)
    try:  # the guarded reader: a regular file ≤ 32 MiB, never a device or a FIFO
        text = read_text(path, "space-weather file")
    except UserFileError as exc:
        raise SpaceWeatherError(str(exc)) from None
    if not text.strip():
        raise SpaceWeatherError(f"{path}: empty")
    if text.lstrip().startswith("DATE"):
        return _parse_csv(path, text)
    return _parse_txt(path, text.splitlines())


@lru_cache(maxsize=4)
def _parsed_once(path: str, mtime: float) -> tuple[_Knots, str]:
    return _parsed_file(path)


def shipped_space_weather_path() -> Path:
    """The CelesTrak file shipped with the package (see ``baretether/data/README.md``)."""
    return Path(str(resources.files("baretether") / "data" / "SW-All.txt"))


RECORD_VERSION = "space-weather-1"


@lru_cache(maxsize=8)
def _cached_record(path: str, mtime: float, forecast: str = "predicted") -> DailyRecord:
    """The parsed record, also cached on disk (keyed by the file's path, size and time, and the
    forecast)."""
    from baretether.cache import cached_arrays

    def build() -> dict[str, np.ndarray]:
        r = read_space_weather(path, forecast=forecast)
        return {
            "first_day": np.array(r.first_day.toordinal()),
            "f107_obs": r.f107_obs,
            "f107_adj": r.f107_adj,
            "f107_obs_c81": r.f107_obs_c81,
            "ap": r.ap,
            "kind": r.kind,
            "updated": np.array(r.updated),
        }

    inputs = {"version": RECORD_VERSION, "path": path, "mtime": mtime, "size": _size(path)}
    if forecast != "predicted":  # the default keeps its key: caches of before stay valid
        inputs["forecast"] = forecast
    a = cached_arrays("space-weather", inputs, build)
    return DailyRecord(
        date.fromordinal(int(a["first_day"])),
        a["f107_obs"],
        a["f107_adj"],
        a["f107_obs_c81"],
        a["ap"],
        a["kind"],
        path,
        str(a["updated"]),
        forecast,
    )


def _size(path: str) -> int:
    return Path(path).stat().st_size


def load_record(path: str | Path | None = None, forecast: str = "predicted") -> DailyRecord:
    """The daily record of ``path`` (default: the shipped file), parsed once per process, its
    future after the observed days as ``forecast`` says."""
    p = Path(path) if path else shipped_space_weather_path()
    try:
        mtime = p.stat().st_mtime
    except OSError as exc:
        raise SpaceWeatherError(f"{p}: cannot be read ({exc})") from None
    return _cached_record(str(p), mtime, forecast)


# ------------------------------------------------------------------------------------------------
# The drivers each model gets


def smoothed_13_month(first: date, daily: np.ndarray) -> np.ndarray:
    """The 13-month smoothed series (SILSO's (½ M₋₆ + M₋₅ + … + M₅ + ½ M₆)/12 of monthly means,
    at mid-month; near the ends the available months with renormalized weights), interpolated
    linearly to each day."""
    days = np.datetime64(first.isoformat(), "D") + np.arange(daily.size)
    month_of_day = days.astype("datetime64[M]")
    months = (month_of_day - month_of_day[0]).astype(int)
    n_months = months[-1] + 1
    sums = np.bincount(months, weights=daily, minlength=n_months)
    counts = np.bincount(months, minlength=n_months)
    means = sums / np.maximum(counts, 1)
    w = np.array([0.5] + [1.0] * 11 + [0.5])
    num = np.convolve(means, w, mode="same")
    den = np.convolve(np.ones(n_months), w, mode="same")
    smooth = num / den
    month_starts = month_of_day[0] + np.arange(n_months)
    mid = (month_starts.astype("datetime64[D]") + 14 - days[0]).astype(float)
    return np.interp(np.arange(daily.size, dtype=float), mid, smooth)


@dataclass(frozen=True, eq=False)  # hashed by identity: models cache their per-day tables
class SolarDrivers:
    """Per-day indices for every model, from ``first_day`` on (arrays of equal length):

    - ``msis_f107``: F10.7 of the previous day (observed), ``msis_f107a``: its 81-day centred
      mean, ``msis_ap``: daily Ap — for NRLMSIS;
    - ``iri_f107``: 13-month smoothed adjusted F10.7 — for PyIRI;
    - ``nasa91_f107``: the same, one year before — NASA-91's S;
    - ``kind``: where each day's values come from (OBSERVED … SYNTHETIC; constant levels: −1).
    """

    first_day: date
    msis_f107: np.ndarray
    msis_f107a: np.ndarray
    msis_ap: np.ndarray
    iri_f107: np.ndarray
    nasa91_f107: np.ndarray
    kind: np.ndarray
    description: str
    source: str | None = None
    updated: str | None = None

    @property
    def last_day(self) -> date:
        return self.first_day + timedelta(days=self.kind.size - 1)

    def index(self, day: date) -> int:
        """The array index of ``day`` (clamped to the covered span)."""
        return min(max((day - self.first_day).days, 0), self.kind.size - 1)

    def at(self, day: date) -> SolarActivity:
        """NRLMSIS' indices for ``day``."""
        k = self.index(day)
        return SolarActivity(
            float(self.msis_f107[k]), float(self.msis_f107a[k]), float(self.msis_ap[k])
        )

    def iri_f107_at(self, day: date) -> float:
        return float(self.iri_f107[self.index(day)])

    def nasa91_f107_at_year(self, year: float) -> float:
        """NASA-91's S for a decimal year."""
        day = date(int(year), 1, 1) + timedelta(days=(year - int(year)) * JULIAN_YEAR_DAYS)
        return float(self.nasa91_f107[self.index(day)])

    def covers(self, day: date) -> bool:
        return self.first_day <= day <= self.last_day

    def summary(self, first: date, last: date) -> dict[str, object]:
        """Which indices a mission from ``first`` to ``last`` used (for the run summary)."""
        i, j = self.index(first), self.index(last)
        kinds = self.kind[i : j + 1]
        out: dict[str, object] = {
            "solar_indices": self.description,
            "solar_first_day": first.isoformat(),
            "solar_last_day": last.isoformat(),
            "iri_f107_range_sfu": [
                round(float(self.iri_f107[i : j + 1].min()), 1),
                round(float(self.iri_f107[i : j + 1].max()), 1),
            ],
        }
        if self.source is not None:
            out["solar_source_file"] = self.source
            out["solar_source_updated"] = self.updated
            for code, name in enumerate(KIND_NAMES):
                out[f"solar_days_{name.replace(' ', '_')}"] = int(np.sum(kinds == code))
        return out


def record_drivers(record: DailyRecord, scale: float = 1.0) -> SolarDrivers:
    """The per-model drivers of a daily record (module doc), F10.7 multiplied by ``scale``."""
    f_prev = np.concatenate([[record.f107_obs[0]], record.f107_obs[:-1]])
    smooth = smoothed_13_month(record.first_day, record.f107_adj)
    year_before = np.concatenate([np.full(365, smooth[0]), smooth[:-365]])
    first_used = record.first_day + timedelta(days=1)  # the day before is needed
    k = 1
    return SolarDrivers(
        first_used,
        scale * f_prev[k:],
        scale * record.f107_obs_c81[k:],
        record.ap[k:].copy(),
        scale * smooth[k:],
        scale * year_before[k:],
        record.kind[k:].copy(),
        "record" + _forecast_words(record.forecast) + (f" × {scale:g}" if scale != 1.0 else ""),
        record.source,
        record.updated,
    )


def _forecast_words(forecast: str) -> str:
    if forecast == "predicted":
        return ""
    return ", given cycles" if forecast == "cycles" else f", {forecast} cycles"


def constant_drivers(level: SolarActivity, description: str) -> SolarDrivers:
    """Drivers constant in time (a named level or explicit values) over 1957–2130."""
    first = FIRST_RECORD_DAY
    n = (LAST_DAY - first).days + 1
    full = lambda value: np.full(n, float(value))  # noqa: E731
    return SolarDrivers(
        first,
        full(level.f107),
        full(level.f107a),
        full(level.ap),
        full(level.f107a),
        full(level.f107a),
        np.full(n, -1, dtype=np.int8),
        description,
    )


@lru_cache(maxsize=16)
def _record_drivers_cached(
    path: str | None, mtime: float, scale: float, forecast: str
) -> SolarDrivers:
    return record_drivers(load_record(path, forecast), scale)


def drivers_from_record_file(
    path: str | Path | None = None,
    scale: float = 1.0,
    forecast: str = "predicted",
    cycles: FutureCycles | None = None,
) -> SolarDrivers:
    """Record drivers of ``path`` (default: the shipped file), built once per process; after
    the observed days as ``forecast`` says (``predicted``, a percentile's cycles, or the given
    ``cycles`` with ``forecast = "cycles"``: built each time, in memory, a few milliseconds
    once the file is parsed)."""
    p = Path(path) if path else shipped_space_weather_path()
    try:
        mtime = p.stat().st_mtime
    except OSError as exc:
        raise SpaceWeatherError(f"{p}: cannot be read ({exc})") from None
    if forecast == "cycles":
        if cycles is None:
            raise ValueError("solar forecast 'cycles' needs its cycles")
        knots, updated = _parsed_once(str(p), mtime)
        record = _daily_record(knots, str(p), updated, LAST_DAY, forecast, cycles)
        return record_drivers(record, float(scale))
    return _record_drivers_cached(str(p), mtime, float(scale), forecast)
