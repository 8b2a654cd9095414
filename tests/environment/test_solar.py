"""Solar activity levels and the CelesTrak space-weather reader (baretether.environment.solar).

Source for the file layout: CelesTrak's SW-All.csv column names (DATE, ..., AP_AVG, ...,
F10.7_OBS, F10.7_ADJ, F10.7_DATA_TYPE, F10.7_OBS_CENTER81, ...); the files here are written by
the tests.
"""

from __future__ import annotations

from datetime import date
from pathlib import Path

import pytest

from baretether.environment.solar import (
    SOLAR_LEVELS,
    SpaceWeatherError,
    read_space_weather_csv,
)

HEADER = (
    "DATE,BSRN,ND,KP1,KP2,KP3,KP4,KP5,KP6,KP7,KP8,KP_SUM,AP1,AP2,AP3,AP4,AP5,AP6,AP7,AP8,"
    "AP_AVG,CP,C9,ISN,F10.7_OBS,F10.7_ADJ,F10.7_DATA_TYPE,F10.7_OBS_CENTER81,"
    "F10.7_OBS_LAST81,F10.7_ADJ_CENTER81,F10.7_ADJ_LAST81"
)


def _row(day: str, ap: str, f107: str, c81: str) -> str:
    return (
        f"{day},2440,1,3,3,3,3,3,3,3,3,24,{ap},{ap},{ap},{ap},{ap},{ap},{ap},{ap},{ap},"
        f"0.1,0,50,{f107},{f107},OBS,{c81},{c81},{c81},{c81}"
    )


def test_levels_ordered() -> None:
    assert SOLAR_LEVELS["low"].f107 < SOLAR_LEVELS["mean"].f107 < SOLAR_LEVELS["high"].f107


def test_reader(tmp_path: Path) -> None:
    path = tmp_path / "sw.csv"
    path.write_text(
        "\n".join(
            [
                HEADER,
                _row("2013-01-01", "5", "110.0", "115.0"),
                _row("2013-01-02", "7", "120.0", "116.0"),
                _row("2013-01-03", "", "125.0", "117.0"),
            ]
        )
        + "\n"
    )
    sw = read_space_weather_csv(path)
    today = sw.at(date(2013, 1, 2))
    assert (today.f107, today.f107a, today.ap) == (110.0, 116.0, 7.0)
    assert len(sw.days) == 2  # the row without Ap is a prediction: skipped


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("DATE,AP_AVG\n2013-01-01,3\n", "line 1: header lacks"),
        (HEADER + "\n" + _row("2013-13-01", "5", "110", "115") + "\n", "line 2: bad date"),
        (HEADER + "\n" + _row("2013-01-01", "5", "abc", "115") + "\n", "line 2"),
        (HEADER + "\n2013-01-01,1\n", "line 2: too few columns"),
        (HEADER + "\n" + _row("2013-01-01", "5", "110", "115") + "\n", "at least two"),
    ],
)
def test_reader_errors(tmp_path: Path, text: str, words: str) -> None:
    path = tmp_path / "sw.csv"
    path.write_text(text)
    with pytest.raises(SpaceWeatherError, match=words):
        read_space_weather_csv(path)
