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
