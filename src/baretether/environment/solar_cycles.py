"""Solar-cycle statistics from the record, and the forecast cycles at a percentile of activity.

**The statistic.** A cycle's amplitude is the peak of the 13-month smoothed adjusted F10.7
[sfu] between its minima (:data:`baretether.environment.solar.CYCLE_MINIMA`, SILSO's), the
quantity NASA Marshall's MSAFE forecasts bounds of (physics-notes §10); its length is the time
between its minima. A peak counts only where the record observed it with the 13-month window
inside the observations and at least six months from either end of that span: cycles 20–24
(measured with the shipped file: 156.3, 204.6, 213.0, 197.6, 145.6 sfu; lengths 11.41, 10.50,
9.92, 12.33, 11.00 years). Cycle 19's peak lies at the record's start (1958) and cycle 25's
(late 2024) less than six months before the end of the smoothed record: a later file adds 25.
With five amplitudes the percentiles come from a normal fit (mean 183.4, standard deviation
30.4 sfu; z = ±1.645 for 5 % and 95 %: 133.5, 183.4, 233.4 sfu), not from the empirical quantiles
of five numbers.

**The forecast cycles** (``models.solar_forecast``): from the day after the last observed day,
the mean recorded cycle's shape (:func:`baretether.environment.solar.mean_cycle`, in phase from
the 2019-12 minimum with the mean period) scaled about its minimum so that its peak is the
percentile's amplitude, F(φ) = F_min + (F̄(φ) − F_min)(A_q − F_min)/(max F̄ − F_min), joined to
the last observed value by the same one-year decaying offset as the synthetic cycle. CelesTrak's
predictions are not used by them. The p05 cycle (low activity: thin air, low n_e) gives the
*longest* deorbit. Length and Ap follow the mean cycle (the spread of the lengths is reported,
not drawn here). The scaling is about the minimum, so near a minimum the three cycles hardly
differ: a mission that starts at the 2030 minimum and ends within it is not bracketed by them
(docs/validation.md); what a minimum's level and timing leave open is not modelled here.

**Given cycles** (``solar_forecast = "cycles"``, :class:`FutureCycles`): a list of amplitudes
and lengths, from the cycle in progress (begun at the last listed minimum, 2019-12) on; cycle k
runs from the end of cycle k − 1 for its own length, in phase φ = (t − t_k)/T_k of the mean
shape scaled to its amplitude (the formula above); the last listed cycle repeats. The
percentile forecasts are the special case of one cycle of the percentile's amplitude and the
mean period. **Drawn cycles** (``[uncertainty] solar_cycles``, :func:`draw_cycles`): only what the
record does not know. The cycle in progress keeps its observed amplitude once the record saw its
maximum (:func:`peak_in_progress`: cycle 25's, 194.8 sfu, in the shipped file), and its length
is drawn; each later cycle's amplitude from the normal fit above, its length from a normal fit of
the recorded lengths (mean 11.03, standard deviation 0.92 years), independently, clipped to
[AMPLITUDE_MIN_SFU, AMPLITUDE_MAX_SFU] and [LENGTH_MIN_YEARS, LENGTH_MAX_YEARS] (about ±4σ:
the clip is a guard, not a model). The Waldmeier effect (strong cycles rise faster and are
shorter) and the correlation of consecutive cycles are not modelled: with five cycles neither
can be estimated from this record.
"""

from __future__ import annotations

from datetime import date
from itertools import pairwise
from typing import NamedTuple

import numpy as np

from baretether.constants import JULIAN_YEAR_DAYS

FORECAST_Z = {"p05": -1.6448536269514722, "p50": 0.0, "p95": 1.6448536269514722}
"""The standard normal quantiles of the forecast percentiles (scipy.stats.norm.ppf)."""
AMPLITUDE_MIN_SFU, AMPLITUDE_MAX_SFU = 90.0, 300.0
"""The drawn amplitudes' clip [sfu] (the normal fit's ±3.5σ ≈ 77–290 sfu)."""
LENGTH_MIN_YEARS, LENGTH_MAX_YEARS = 8.0, 15.0
"""The drawn lengths' clip [years] (the recorded cycles since 1755 lasted 9 to 14 years)."""
EDGE_DAYS = 180
"""A peak within this many days of the edge of the smoothed, observed span is not a peak yet."""
PEAKED_DAYS = 90
"""The cycle in progress has peaked (its amplitude is known, not drawn: :func:`peak_in_progress`)
when the trusted 13-month smoothed series has fallen from its maximum for at least 90 days (three
monthly values) by the end of that series. The shipped record: cycle 25's maximum, 194.8 sfu on
2024-10-15, 96 days before the trusted end (2025-01-19, 182.4 sfu). The statistics keep the
stricter EDGE_DAYS: a maximum this close to the end counts as known, not yet as a sample of the
spread."""


class FutureCycles(NamedTuple):
    """The cycles after the observed days (module doc): amplitudes [sfu] and lengths [years],
    from the cycle in progress on; the last one repeats."""

    amplitudes_sfu: tuple[float, ...]
    lengths_years: tuple[float, ...]


class CycleStatistics(NamedTuple):
    """The record's cycles: numbers, amplitudes [sfu] and the complete cycles' lengths [years]."""

    cycles: tuple[int, ...]
    amplitudes_sfu: tuple[float, ...]
    length_cycles: tuple[int, ...]
    lengths_years: tuple[float, ...]

    @property
    def amplitude_mean_sfu(self) -> float:
        return float(np.mean(self.amplitudes_sfu))

    @property
    def amplitude_std_sfu(self) -> float:
        return float(np.std(self.amplitudes_sfu, ddof=1))

    def amplitude(self, forecast: str) -> float:
        """The amplitude [sfu] at a forecast percentile (``p05``, ``p50``, ``p95``)."""
        return self.amplitude_mean_sfu + FORECAST_Z[forecast] * self.amplitude_std_sfu

    @property
    def length_mean_years(self) -> float:
        return float(np.mean(self.lengths_years))

    @property
    def length_std_years(self) -> float:
        return float(np.std(self.lengths_years, ddof=1))

    def percentile_cycles(self, forecast: str, period_years: float) -> FutureCycles:
        """The percentile forecast as given cycles: one of the percentile's amplitude and the
        mean period, repeated."""
        return FutureCycles((self.amplitude(forecast),), (period_years,))

    def as_dict(self) -> dict[str, object]:
        return {
            "cycles": list(self.cycles),
            "amplitudes_sfu": [round(a, 1) for a in self.amplitudes_sfu],
            "amplitude_mean_sfu": round(self.amplitude_mean_sfu, 1),
            "amplitude_std_sfu": round(self.amplitude_std_sfu, 1),
            "amplitude_p05_p50_p95_sfu": [round(self.amplitude(q), 1) for q in FORECAST_Z],
            "length_cycles": list(self.length_cycles),
            "lengths_years": [round(x, 2) for x in self.lengths_years],
        }


def cycle_statistics(
    first_day: date, smoothed_adj: np.ndarray, observed_days: int, minima: tuple[date, ...]
) -> CycleStatistics:
    """The statistics (module doc) of a smoothed adjusted F10.7 series from ``first_day``, of
    which the first ``observed_days`` are observed; ``minima`` are the cycle minima from cycle
    20's on. The smoothed value is trusted six months inside the observed span."""
    lo, hi = 183, observed_days - 183  # the 13-month window inside the observations
    bounds = [0, *[(m - first_day).days for m in minima], smoothed_adj.size]
    first_cycle = 20 - 1  # the days before the first listed minimum are cycle 19's
    cycles, amplitudes = [], []
    for k in range(len(bounds) - 1):
        a, b = max(bounds[k], lo), min(bounds[k + 1], hi)
        if b - a < 2 * EDGE_DAYS:
            continue
        peak = a + int(np.argmax(smoothed_adj[a:b]))
        if peak - a < EDGE_DAYS or b - peak < EDGE_DAYS:
            continue  # the series still rises (or fell from before) at an edge: no peak seen
        cycles.append(first_cycle + k)
        amplitudes.append(float(smoothed_adj[peak]))
    lengths = [(b - a).days / JULIAN_YEAR_DAYS for a, b in pairwise(minima)]
    return CycleStatistics(
        tuple(cycles),
        tuple(amplitudes),
        tuple(range(20, 20 + len(lengths))),
        tuple(lengths),
    )


def peak_in_progress(
    first_day: date, smoothed_adj: np.ndarray, observed_days: int, last_minimum: date
) -> float | None:
    """The amplitude [sfu] of the cycle in progress (begun at ``last_minimum``) when the
    record saw its maximum (:data:`PEAKED_DAYS`), else None: it is still to be drawn."""
    lo, hi = (last_minimum - first_day).days, observed_days - 183  # the trusted smoothed span
    if hi - lo < 2 * EDGE_DAYS:
        return None
    span = smoothed_adj[lo:hi]
    peak = int(np.argmax(span))
    if peak < EDGE_DAYS or span.size - 1 - peak < PEAKED_DAYS:
        return None  # still rising (or no maximum seen)
    return float(span[peak])


def draw_cycles(
    stats: CycleStatistics,
    rng: np.random.Generator,
    years: float,
    known_amplitude_sfu: float | None = None,
) -> FutureCycles:
    """Future cycles drawn from the record's spread (module doc) until they span ``years``
    from the start of the cycle in progress; ``known_amplitude_sfu``: the cycle in progress
    has peaked in the record (:func:`peak_in_progress`) and keeps its observed amplitude (its
    length, its end not yet seen, is drawn). The draws are made in the same order either way:
    a known amplitude replaces its draw, the other cycles' draws are unchanged."""
    amplitudes: list[float] = []
    lengths: list[float] = []
    while sum(lengths) < years:
        a = rng.normal(stats.amplitude_mean_sfu, stats.amplitude_std_sfu)
        t = rng.normal(stats.length_mean_years, stats.length_std_years)
        if not amplitudes and known_amplitude_sfu is not None:
            a = known_amplitude_sfu
        amplitudes.append(round(float(np.clip(a, AMPLITUDE_MIN_SFU, AMPLITUDE_MAX_SFU)), 2))
        lengths.append(round(float(np.clip(t, LENGTH_MIN_YEARS, LENGTH_MAX_YEARS)), 3))
    return FutureCycles(tuple(amplitudes), tuple(lengths))


def cycle_series(
    shape: np.ndarray, days_from_minimum: np.ndarray, cycles: FutureCycles
) -> tuple[np.ndarray, np.ndarray]:
    """(F10.7 of the given cycles, phase bin of ``shape``) on days counted from the minimum
    that began the first listed cycle (days before it get the first cycle, in phase from the
    minimum backwards: only their Ap phase matters, the record holds them)."""
    lengths = np.array(cycles.lengths_years) * JULIAN_YEAR_DAYS
    amplitudes = np.array(cycles.amplitudes_sfu)
    starts = np.concatenate([[0.0], np.cumsum(lengths)])
    # beyond the listed cycles the last repeats
    last_start, last_length = starts[-2], lengths[-1]
    k = np.searchsorted(starts[1:], days_from_minimum, side="right")
    beyond = k >= lengths.size
    k = np.minimum(k, lengths.size - 1)
    phase = (days_from_minimum - starts[k]) / lengths[k]
    phase = np.where(
        beyond,
        ((days_from_minimum - last_start) / last_length) % 1.0,
        np.where(days_from_minimum < 0.0, (days_from_minimum / lengths[0]) % 1.0, phase),
    )
    bins = (phase * shape.size).astype(int) % shape.size
    low, high = float(np.min(shape)), float(np.max(shape))
    gain = (amplitudes[k] - low) / (high - low)
    return low + (shape[bins] - low) * gain, bins
