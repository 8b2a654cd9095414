"""Solar-cycle statistics and the forecast cycles (environment.solar_cycles, issue 26 item 2).

Sources: the shipped CelesTrak record (F10.7 since 1957) and SILSO's cycle minima; physics-notes
§10: amplitudes of the 13-month smoothed F10.7 maxima vary by about 2× between cycles, lengths
9–14 years, and NASA Marshall's MSAFE bounds for cycle 24 from January 2012 (95/50/5 %:
158.2/124.7/93.9 sfu), which cycle 24's observed amplitude must lie within.
"""

from __future__ import annotations

from datetime import date

import numpy as np
import pytest

from baretether.config import mission_from_toml
from baretether.environment.solar import (
    OBSERVED,
    load_record,
    record_cycle_statistics,
    smoothed_13_month,
)
from baretether.examples import example_text
from baretether.mission.deorbit import run_deorbit


@pytest.fixture(scope="module")
def stats():
    return record_cycle_statistics()


def test_cycle_statistics_against_the_record(stats) -> None:
    assert stats.cycles == (20, 21, 22, 23, 24)  # 19's and 25's peaks sit at the record's ends
    amplitudes = dict(zip(stats.cycles, stats.amplitudes_sfu, strict=True))
    assert 1.3 < max(amplitudes.values()) / min(amplitudes.values()) < 2.5  # "about 2×"
    assert 93.9 <= amplitudes[24] <= 158.2  # within MSAFE's 2012 5–95 % band for cycle 24
    assert amplitudes[22] > amplitudes[24]  # cycle 24 was the weak one
    assert all(9.0 <= x <= 14.0 for x in stats.lengths_years)
    # each amplitude is the smoothed record's peak between the cycle's minima (recomputed here)
    record = load_record()
    n_obs = int(np.sum(record.kind == OBSERVED))
    smooth = smoothed_13_month(record.first_day, record.f107_adj[:n_obs])
    i0, i1 = record.index(date(1986, 9, 15)), record.index(date(1996, 8, 15))
    assert amplitudes[22] == pytest.approx(float(np.max(smooth[i0:i1])), rel=1e-12)
    low, mid, high = (stats.amplitude(q) for q in ("p05", "p50", "p95"))
    assert low < mid < high and mid == pytest.approx(np.mean(stats.amplitudes_sfu))


def test_forecast_cycles_follow_the_observed_days() -> None:
    """The observed days are the same in every forecast; the future starts continuously from
    the last observed day; at the next maximum (2035–2036) p05 < p50 < p95."""
    base = load_record()
    n_obs = int(np.sum(base.kind == OBSERVED))
    around_max = slice(base.index(date(2035, 7, 1)), base.index(date(2036, 7, 1)))
    means = {}
    for forecast in ("p05", "p50", "p95"):
        r = load_record(None, forecast)
        assert np.array_equal(r.f107_adj[:n_obs], base.f107_adj[:n_obs])
        assert abs(r.f107_adj[n_obs] - r.f107_adj[n_obs - 1]) < 1.0
        assert np.all(r.kind[n_obs:] == 3)  # synthetic: no prediction is used
        means[forecast] = float(np.mean(r.f107_adj[around_max]))
    assert means["p05"] < means["p50"] < means["p95"]


@pytest.mark.parametrize("example", ["betsma_manual", "cryosat"])
@pytest.mark.parametrize("start", ["2033-01-01", "2036-01-01"])
def test_p05_and_p95_bracket_the_predicted_deorbit(example: str, start: str) -> None:
    """A low-activity future gives the longest deorbit. Measured (docs/validation.md): on the
    rising phase and the maximum of cycle 26 the 5 and 95 % cycles bracket CelesTrak's
    prediction; at the 2030 minimum they do not (the amplitude spread does not move a minimum)."""

    def days(forecast: str) -> float:
        mission = mission_from_toml(
            example_text(example),
            overrides=[
                'numerics.integrator="averaged"',
                f"epoch.start={start}T00:00:00Z",
                f'models.solar_forecast="{forecast}"',
            ],
        )
        return run_deorbit(mission).deorbit_time_days

    assert days("p95") < days("predicted") < days("p05")


def test_a_forecast_needs_the_record() -> None:
    from baretether.errors import MissionError

    with pytest.raises(MissionError, match="solar_forecast"):
        mission_from_toml(
            example_text("betsma_manual"),
            overrides=['models.solar_activity="mean"', 'models.solar_forecast="p05"'],
        )


def test_drawn_cycles_follow_the_record_spread(stats) -> None:
    """20 000 draws: amplitude and length means and standard deviations are the record's (the
    normal fits of the module doc; the clip at about ±3.5σ barely moves them), within 4 standard
    errors."""
    from baretether.environment.solar_cycles import draw_cycles

    rng = np.random.default_rng(7)
    drawn = [draw_cycles(stats, rng, 1.0) for _ in range(20_000)]  # one cycle each
    a = np.array([c.amplitudes_sfu[0] for c in drawn])
    t = np.array([c.lengths_years[0] for c in drawn])
    n = a.size
    assert abs(a.mean() - stats.amplitude_mean_sfu) < 4 * stats.amplitude_std_sfu / np.sqrt(n)
    assert a.std(ddof=1) == pytest.approx(stats.amplitude_std_sfu, rel=0.03)
    assert abs(t.mean() - stats.length_mean_years) < 4 * stats.length_std_years / np.sqrt(n)
    assert t.std(ddof=1) == pytest.approx(stats.length_std_years, rel=0.03)
    # enough cycles to span the years asked for
    assert sum(draw_cycles(stats, rng, 111.0).lengths_years) >= 111.0


def test_a_cycle_that_peaked_in_the_record_keeps_its_amplitude(stats) -> None:
    """Issue 38, item 5: cycles are drawn only where the record does not know them. Cycle 25's
    13-month smoothed maximum is in the shipped record (CelesTrak's SW-All, observed to
    2025-07-20: 194.8 sfu on 2024-10-15, three months before the trusted end); every draw keeps
    it, while its length and the later cycles are drawn exactly as before (same stream). A
    synthetic series still rising at its end has no known peak; one that fell for 120 days has."""
    from baretether.environment.solar import CYCLE_MINIMA, record_peak_in_progress
    from baretether.environment.solar_cycles import draw_cycles, peak_in_progress

    known = record_peak_in_progress()
    assert known == pytest.approx(194.8, abs=0.1)
    drawn = draw_cycles(stats, np.random.default_rng(3), 40.0, known_amplitude_sfu=known)
    free = draw_cycles(stats, np.random.default_rng(3), 40.0)
    assert drawn.amplitudes_sfu[0] == round(known, 2) != free.amplitudes_sfu[0]
    assert drawn.amplitudes_sfu[1:] == free.amplitudes_sfu[1:]
    assert drawn.lengths_years == free.lengths_years
    first = CYCLE_MINIMA[-1]
    days = np.arange(2000.0)
    rising = 100.0 + 0.05 * days
    assert peak_in_progress(first, rising, days.size + 183, first) is None
    peaked = 100.0 + 80.0 * np.exp(-(((days - 1880.0) / 400.0) ** 2))  # its top 120 days early
    assert peak_in_progress(first, peaked, days.size + 183, first) == pytest.approx(180.0)


def test_given_cycles_have_their_amplitudes_and_lengths() -> None:
    """cycle_series: each listed cycle peaks at its amplitude, and its minimum (the shape's) is
    at its start, so the cycles follow each other at their lengths; beyond them the last
    repeats."""
    from baretether.environment.solar import mean_cycle
    from baretether.environment.solar_cycles import FutureCycles, cycle_series

    record = load_record()
    n_obs = int(np.sum(record.kind == OBSERVED))
    shape, _ = mean_cycle(record.first_day, record.f107_adj[:n_obs], record.ap[:n_obs])
    cycles = FutureCycles((120.0, 240.0), (9.0, 13.0))
    days = np.arange(0, int(40 * 365.25), dtype=float)
    series, _ = cycle_series(shape, days, cycles)
    first, second = days < 9 * 365.25, (days >= 9 * 365.25) & (days < 22 * 365.25)
    assert series[first].max() == pytest.approx(120.0, abs=1e-9)
    assert series[second].max() == pytest.approx(240.0, abs=1e-9)
    assert series[days >= 22 * 365.25].max() == pytest.approx(240.0, abs=1e-9)  # repeats
    low = float(np.min(shape))
    k = int(np.ceil(9 * 365.25))
    assert series[k] - low < 0.05 * (240.0 - low)  # the second cycle starts at a minimum


def test_percentile_forecast_is_one_repeated_cycle(stats) -> None:
    """solar_forecast = 'p05' and 'cycles' with the p05 amplitude and the mean period give the
    same drivers (the percentile forecasts are the special case of the module doc)."""
    from baretether.environment.solar import CYCLE_MINIMA, drivers_from_record_file

    period = (CYCLE_MINIMA[-1] - CYCLE_MINIMA[0]).days / (len(CYCLE_MINIMA) - 1) / 365.25
    p05 = drivers_from_record_file(None, 1.0, "p05")
    given = drivers_from_record_file(None, 1.0, "cycles", stats.percentile_cycles("p05", period))
    assert np.allclose(given.iri_f107, p05.iri_f107, rtol=1e-12)
    assert np.allclose(given.msis_f107, p05.msis_f107, rtol=1e-12)
    assert np.array_equal(given.msis_ap, p05.msis_ap)


def test_given_cycles_are_checked() -> None:
    from baretether.errors import MissionError

    with pytest.raises(MissionError, match="solar_cycle_lengths_years"):
        mission_from_toml(
            example_text("betsma_manual"),
            overrides=[
                'models.solar_forecast="cycles"',
                "models.solar_cycle_amplitudes_sfu=[150.0, 160.0]",
                "models.solar_cycle_lengths_years=[11.0]",
            ],
        )
    with pytest.raises(MissionError, match="go with"):
        mission_from_toml(
            example_text("betsma_manual"), overrides=["models.solar_cycle_lengths_years=[11.0]"]
        )
