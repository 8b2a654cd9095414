"""The history's written cadence (mission.cadence, issue 40 item 5): rows a day, events kept,
the summary of every saved row."""

from __future__ import annotations

import json

import numpy as np
import pytest

from baretether.config import mission_from_toml
from baretether.constants import SECONDS_PER_DAY
from baretether.io.runs import write_deorbit_results
from baretether.mission.cadence import written_history, written_rows
from baretether.mission.deorbit import run_deorbit


def _columns(days: float = 3.0, step_s: float = 360.0) -> dict[str, np.ndarray]:
    t = np.arange(0.0, days * SECONDS_PER_DAY + 1.0, step_s)
    contactor = np.ones(t.size)
    contactor[400:403] = 0.0  # open for three rows
    mean_alt = np.where(t < 2.5 * SECONDS_PER_DAY, 600.0, np.nan)  # hand-over at 2.5 days
    return {"time_s": t, "contactor_closed": contactor, "mean_altitude_km": mean_alt}


def test_rows_a_day_with_the_ends_and_events() -> None:
    """Counted by hand: 3 days at 360 s is 721 rows; 24 a day keeps the first row of each hour
    of 0–72 h, every 10th row: 73 rows, the last among them), and both sides of the
    contactor's two changes and of the hand-over (rows 399–400, 402–403, 599–600; 400 and 600
    start an hour already): 73 + 6 − 2 = 77 rows."""
    c = _columns()
    rows = written_rows(c, 24.0)
    assert rows[0] == 0 and rows[-1] == c["time_s"].size - 1
    hours = np.floor(c["time_s"][rows] / 3600.0)
    assert set(np.unique(np.floor(c["time_s"] / 3600.0))) <= set(hours)  # every hour has a row
    for i in (399, 400, 402, 403, 599, 600):
        assert i in rows
    assert rows.size == 77
    assert np.all(np.diff(rows) > 0)


def test_zero_keeps_every_row_and_sparse_histories_are_whole() -> None:
    c = _columns()
    assert written_history(c, 0.0) is c
    sparse = _columns(days=30.0, step_s=2 * SECONDS_PER_DAY)  # an averaged run's steps
    assert written_history(sparse, 24.0) is sparse


@pytest.fixture(scope="module")
def dromo_run():
    from baretether.examples import example_text

    m = mission_from_toml(
        example_text("betsma_manual"), overrides=["numerics.max_days=4.0", 'numerics.stop="time"']
    )
    return m, run_deorbit(m)


def test_a_year_of_dromo_is_under_5_mb_and_the_summary_is_unchanged(tmp_path, dromo_run) -> None:
    """Issue 40's goal: a year of DROMO's history.csv ≤ 5 MB at the default cadence (scaled from
    4 days); the summary is computed from every saved row, so it equals the dense run's."""
    from baretether.config import with_overrides

    m, result = dromo_run
    thin = write_deorbit_results(tmp_path / "thin", m, result)
    dense_m = with_overrides(m, ["numerics.history_rows_per_day=0"])
    dense = write_deorbit_results(tmp_path / "dense", dense_m, result)
    assert (
        thin.pop("history_rows_written")
        < dense.pop("history_rows_written")
        == len(result.columns["time_s"])
    )
    thin.pop("versions"), dense.pop("versions")
    assert json.dumps(thin, default=str) == json.dumps(dense, default=str)
    size = (tmp_path / "thin" / "history.csv").stat().st_size
    dense_size = (tmp_path / "dense" / "history.csv").stat().st_size
    days = result.deorbit_time_days
    assert size / days * 365.25 <= 5e6
    assert dense_size > 5 * size  # 16 rows an orbit against 24 a day
    lines = (tmp_path / "thin" / "history.csv").read_text().splitlines()
    assert abs((len(lines) - 1) - 24 * days) <= 3  # the header; the last row and the ends
