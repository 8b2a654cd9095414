"""Solar and geomagnetic indices (baretether.environment.solar).

Sources: the shipped CelesTrak file (src/baretether/data/SW-All.txt, updated 2025-07-21), lines
read by eye and copied here (2005-01-01, 2013-01-01/02, 2025-07-20/21); CelesTrak's SpaceWx and
CSV layouts (celestrak.org/SpaceData/SpaceWx-format.php); SILSO's 13-month smoothing formula;
the minima of the sunspot cycles 20–25 (SILSO) for the synthetic cycle's period.
"""

from __future__ import annotations

from datetime import date, timedelta
from pathlib import Path

import numpy as np
import pytest

from baretether.environment.solar import (
    DAILY_PREDICTED,
    MONTHLY_PREDICTED,
    OBSERVED,
    SYNTHETIC,
    constant_drivers,
    drivers_from_record_file,
    load_record,
    read_space_weather,
    shipped_space_weather_path,
    smoothed_13_month,
)
from baretether.environment.solar_levels import SOLAR_LEVELS, SolarActivity, SpaceWeatherError


@pytest.fixture(scope="module")
def record():
    return load_record()


@pytest.fixture(scope="module")
def drivers():
    return drivers_from_record_file()


def test_levels_ordered() -> None:
    assert SOLAR_LEVELS["low"].f107 < SOLAR_LEVELS["mean"].f107 < SOLAR_LEVELS["high"].f107


# hand-read from the shipped file: day → (daily Ap, adjusted F10.7, observed F10.7, obs. Ctr81)
HAND_CHECKED = {
    date(2005, 1, 1): (18.0, 95.6, 98.9, 99.5),
    date(2013, 1, 1): (1.0, 113.9, 117.8, 116.5),
    date(2013, 1, 2): (4.0, 115.0, 119.0, 116.2),
    date(2025, 7, 20): (4.0, 155.1, 150.3, 128.9),
    date(2025, 7, 21): (4.0, 120.0, 116.2, 129.3),  # the first daily prediction
}


@pytest.mark.parametrize("day", sorted(HAND_CHECKED))
def test_reader_against_hand_checked_lines(record, day: date) -> None:
    ap, adj, obs, c81 = HAND_CHECKED[day]
    k = record.index(day)
    assert (record.ap[k], record.f107_adj[k], record.f107_obs[k], record.f107_obs_c81[k]) == (
        ap,
        adj,
        obs,
        c81,
    )
    assert record.first_day == date(1957, 10, 1)
    assert record.updated.startswith("2025 Jul 21")


def test_kinds_switch_where_the_file_says(record) -> None:
    k = record.index
    assert record.kind[k(date(2025, 7, 20))] == OBSERVED
    assert record.kind[k(date(2025, 7, 21))] == DAILY_PREDICTED
    assert record.kind[k(date(2025, 8, 28))] == DAILY_PREDICTED
    assert record.kind[k(date(2025, 8, 29))] == MONTHLY_PREDICTED
    assert record.kind[k(date(2041, 10, 15))] == MONTHLY_PREDICTED  # last monthly, mid-month
    assert record.kind[k(date(2041, 10, 16))] == SYNTHETIC
    assert record.last_day >= date(2125, 12, 31)


def test_each_model_gets_its_index(record, drivers) -> None:
    """NRLMSIS: observed F10.7 of the day before, observed Ctr81 and Ap of the day (physics-notes
    §7; pymsis/utils.py does the same with the CSV); PyIRI and NASA-91: 13-month smoothed."""
    day = date(2013, 1, 2)
    msis = drivers.at(day)
    assert msis == SolarActivity(f107=117.8, f107a=116.2, ap=4.0)
    assert drivers.iri_f107_at(day) != msis.f107
    year_before = drivers.nasa91_f107[drivers.index(day)]
    assert year_before == pytest.approx(drivers.iri_f107[drivers.index(day - timedelta(365))])


def test_thirteen_month_smoothing_by_hand() -> None:
    """SILSO: S = (½M₋₆ + M₋₅ + … + M₅ + ½M₆)/12 at mid-month, from monthly means."""
    first = date(2000, 1, 1)
    n = (date(2003, 12, 31) - first).days + 1
    days = [first + timedelta(days=k) for k in range(n)]
    month_no = np.array([(d.year - 2000) * 12 + d.month - 1 for d in days])
    values = (month_no**2).astype(float)  # constant within each month: M_k = k²
    smooth = smoothed_13_month(first, values)
    k = 20  # 2001-09
    inner = sum(j**2 for j in range(k - 5, k + 6))
    by_hand = (0.5 * (k - 6) ** 2 + inner + 0.5 * (k + 6) ** 2) / 12
    assert smooth[(date(2001, 9, 15) - first).days] == pytest.approx(by_hand)
    ramp = np.arange(n, dtype=float)
    assert np.allclose(smoothed_13_month(first, np.full(n, 7.0)), 7.0)
    interior = slice(200, n - 200)
    # a ramp is kept, within the ≤ 2 days between a month's mean day and its 15th
    assert np.allclose(smoothed_13_month(first, ramp)[interior], ramp[interior], atol=2.0)


def test_switches_are_continuous(record, drivers) -> None:
    """Record → daily predictions → monthly predictions → synthetic cycle: the smoothed index
    moves less than 1 sfu a day everywhere, and at the joins with the monthly predictions and
    with the synthetic cycle the daily F10.7 steps no more than the interpolation's own slope
    on the following days (< 2 sfu; recorded days jump by tens of sfu)."""
    assert np.max(np.abs(np.diff(drivers.iri_f107))) < 1.0
    kinds = record.kind
    joins = [k for k in np.flatnonzero(np.diff(kinds) != 0) if kinds[k + 1] != DAILY_PREDICTED]
    assert [kinds[k + 1] for k in joins] == [MONTHLY_PREDICTED, SYNTHETIC]
    for k in joins:
        for series in (record.f107_obs, record.f107_adj, record.f107_obs_c81):
            step = abs(series[k + 1] - series[k])
            after = np.max(np.abs(np.diff(series[k + 1 : k + 11])))
            assert step < 2.0 and step <= after + 0.05, (k, step, after)


def test_synthetic_cycle_is_a_solar_cycle(drivers) -> None:
    """Beyond 2041 the synthetic mean cycle goes on: maxima about 11 years apart (SILSO's mean
    cycle 20–24 length, 11.0 years), minima near 70 and maxima 140–220 sfu like the record."""
    i0 = drivers.index(date(2045, 1, 1))
    smooth = drivers.iri_f107[i0 : drivers.index(date(2100, 1, 1))]
    peaks = [
        k for k in range(365, smooth.size - 365) if smooth[k] == smooth[k - 365 : k + 366].max()
    ]
    gaps = np.diff(peaks) / 365.25
    assert np.all(np.abs(gaps - 11.04) < 0.2), gaps
    assert 60.0 < smooth.min() < 80.0 and 140.0 < smooth.max() < 220.0


def test_a_long_mission_sees_the_cycle(drivers) -> None:
    """1990–2030: the smoothed index of cycle 23's maximum (2001) against its minimum (2008)."""
    f = drivers.iri_f107_at
    assert f(date(2001, 6, 1)) > 2.0 * f(date(2008, 12, 1))
    assert 65.0 < f(date(2008, 12, 1)) < 75.0


def test_constant_drivers_and_scale() -> None:
    level = SolarActivity(140.0, 140.0, 15.0)
    drv = constant_drivers(level, "constant")
    assert drv.at(date(2013, 1, 1)) == level
    assert drv.iri_f107_at(date(2070, 1, 1)) == 140.0
    scaled = drivers_from_record_file(None, 1.2)
    plain = drivers_from_record_file(None, 1.0)
    day = date(2013, 1, 2)
    assert scaled.at(day).f107 == pytest.approx(1.2 * plain.at(day).f107)
    assert scaled.at(day).ap == plain.at(day).ap


def test_summary_counts_where_days_came_from(drivers) -> None:
    out = drivers.summary(date(2025, 7, 1), date(2042, 1, 1))
    assert out["solar_days_observed"] == 20
    assert out["solar_days_daily_predicted"] == 39
    assert out["solar_days_synthetic"] == (date(2042, 1, 1) - date(2041, 10, 15)).days
    assert str(out["solar_source_file"]).endswith("SW-All.txt")


# -- bad files: each names the file, the line and what was expected -------------------------------


def _shipped_lines() -> list[str]:
    return shipped_space_weather_path().read_text().splitlines()


def _write(tmp_path: Path, lines: list[str]) -> Path:
    path = tmp_path / "SW-All.txt"
    path.write_text("\n".join(lines) + "\n")
    return path


def test_truncated_file(tmp_path: Path) -> None:
    lines = _shipped_lines()
    path = _write(tmp_path, lines[:20000])
    with pytest.raises(SpaceWeatherError, match="truncated"):
        read_space_weather(path)


def test_gap_in_days(tmp_path: Path) -> None:
    lines = _shipped_lines()
    del lines[20199]  # 2013-01-02 (file line 20200)
    path = _write(tmp_path, lines)
    with pytest.raises(SpaceWeatherError, match=r"line 20200: expected 2013-01-02.*2013-01-03"):
        read_space_weather(path)


def test_bad_column(tmp_path: Path) -> None:
    lines = _shipped_lines()
    row = lines[20198]  # 2013-01-01
    lines[20198] = row[:92] + "  abc " + row[98:]
    path = _write(tmp_path, lines)
    with pytest.raises(SpaceWeatherError, match=r"line 20199: adjusted F10.7.*'abc'"):
        read_space_weather(path)


def test_wrong_format(tmp_path: Path) -> None:
    path = tmp_path / "notes.txt"
    path.write_text("hello\nworld\n")
    with pytest.raises(SpaceWeatherError, match="line 1: expected 'DATATYPE CssiSpaceWeather'"):
        read_space_weather(path)


CSV_HEADER = (
    "DATE,BSRN,ND,KP1,KP2,KP3,KP4,KP5,KP6,KP7,KP8,KP_SUM,AP1,AP2,AP3,AP4,AP5,AP6,AP7,AP8,"
    "AP_AVG,CP,C9,ISN,F10.7_OBS,F10.7_ADJ,F10.7_DATA_TYPE,F10.7_OBS_CENTER81,"
    "F10.7_OBS_LAST81,F10.7_ADJ_CENTER81,F10.7_ADJ_LAST81"
)


def _csv_row(day: date, ap: float, f107: float, kind: str = "OBS") -> str:
    return (
        f"{day.isoformat()},2440,1,3,3,3,3,3,3,3,3,24,{ap},{ap},{ap},{ap},{ap},{ap},{ap},{ap},"
        f"{ap},0.1,0,50,{f107},{f107},{kind},{f107},{f107},{f107},{f107}"
    )


def test_csv_twin_of_the_shipped_file(tmp_path: Path, record) -> None:
    """CelesTrak's CSV layout gives the same daily series as the text file."""
    first = date(1957, 10, 1)
    n = (date(1990, 1, 1) - first).days
    rows = [
        _csv_row(first + timedelta(k), record.ap[k], record.f107_obs[k]).replace(
            f",{record.f107_obs[k]},{record.f107_obs[k]},OBS,",
            f",{record.f107_obs[k]},{record.f107_adj[k]},OBS,",
        )
        for k in range(n)
    ]
    path = tmp_path / "SW-All.csv"
    path.write_text("\n".join([CSV_HEADER, *rows]) + "\n")
    csv_record = read_space_weather(path)
    assert np.array_equal(csv_record.f107_adj[:n], record.f107_adj[:n])
    assert np.array_equal(csv_record.ap[:n], record.ap[:n])
    assert csv_record.kind[n] == SYNTHETIC


@pytest.mark.parametrize(
    ("rows", "words"),
    [
        (["DATE,AP_AVG", "2013-01-01,3"], "line 1: header lacks"),
        (
            [CSV_HEADER, _csv_row(date(2013, 1, 1), 5, 110).replace("2013-01-01", "2013-13-01")],
            "line 2: bad date",
        ),
        ([CSV_HEADER, _csv_row(date(2013, 1, 1), 5, 110).replace(",110,", ",abc,", 1)], "line 2"),
        ([CSV_HEADER, "2013-01-01,1"], "line 2: too few columns"),
        (
            [CSV_HEADER, _csv_row(date(2013, 1, 1), 5, 110), _csv_row(date(2013, 1, 3), 5, 110)],
            "line 3: expected 2013-01-02",
        ),
        ([CSV_HEADER, _csv_row(date(2013, 1, 1), 5, 110, "XYZ")], "F10.7_DATA_TYPE"),
    ],
)
def test_csv_errors(tmp_path: Path, rows: list[str], words: str) -> None:
    path = tmp_path / "sw.csv"
    path.write_text("\n".join(rows) + "\n")
    with pytest.raises(SpaceWeatherError, match=words):
        read_space_weather(path)
