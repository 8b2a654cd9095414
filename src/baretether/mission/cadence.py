"""The rows of a history that are written: a cadence in time, events kept (issue 40, item 5).

A DROMO run saves a row at every step (16 an orbit at Δσ = 0.4: ~235 rows and ~100 kB a day
of history.csv; a 327-day run was 35 MB). The summary is computed from every saved row; the
files people open (history.csv, history.parquet, the OEM made from them, a study's case
histories) hold ``numerics.history_rows_per_day`` rows a day:

- the first saved row of every interval of 1/N day from the start;
- the first and the last rows;
- both rows around each event: a change of the rod's contactor (``contactor_closed``) and a
  hand-over between models (a column that turns from a number to NaN or back, e.g.
  ``mean_altitude_km`` when the averaged model hands over to DROMO).

N = 0 keeps every saved row (the dense history). A history already sparser than the cadence
(an averaged run's steps of days) is written whole.
"""

from __future__ import annotations

import numpy as np

from baretether.constants import SECONDS_PER_DAY

EVENT_COLUMNS = ("contactor_closed",)
"""Discrete columns whose every change is kept, on both sides."""


def written_rows(columns: dict[str, np.ndarray], rows_per_day: float) -> np.ndarray:
    """Indices of the rows written at ``rows_per_day`` (module doc), increasing."""
    t = np.asarray(columns["time_s"], dtype=float)
    n = t.size
    if rows_per_day <= 0.0 or n <= 2:
        return np.arange(n)
    interval = np.floor((t - t[0]) * rows_per_day / SECONDS_PER_DAY)
    keep = np.zeros(n, dtype=bool)
    keep[0] = keep[-1] = True
    keep[1:] |= interval[1:] != interval[:-1]
    changed = np.zeros(n - 1, dtype=bool)
    for name, values in columns.items():
        x = np.asarray(values, dtype=float)
        if x.shape != t.shape:
            continue
        finite = np.isfinite(x)
        changed |= finite[1:] != finite[:-1]
        if name in EVENT_COLUMNS:
            changed |= finite[1:] & finite[:-1] & (x[1:] != x[:-1])
    keep[:-1] |= changed
    keep[1:] |= changed
    return np.flatnonzero(keep)


def written_history(columns: dict[str, np.ndarray], rows_per_day: float) -> dict[str, np.ndarray]:
    """The columns at the rows :func:`written_rows` keeps (the same dict when all are kept)."""
    rows = written_rows(columns, rows_per_day)
    if rows.size == np.size(columns["time_s"]):
        return columns
    return {name: np.asarray(values)[rows] for name, values in columns.items()}
