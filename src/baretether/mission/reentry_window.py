"""The 90 % re-entry window of a run whose drag is fitted (issue 44, item 2).

Re-entry predictions are published as a date ± an interval that shrinks as re-entry nears. Here
the interval has two independent parts, each found by propagating its 5 % and 95 % ends (the
re-entry time is monotonic in each), combined in quadrature in ln t:

- **the drag**: the fitted C_D A/M's lognormal σ (``satellite.frontal_area_sigma``: the fit's own
  uncertainty and the arc-to-arc scatter the thermosphere model leaves on this object, which is
  its model error after calibration) and, when the mission states one,
  ``uncertainty.air_density_sigma`` on top. For a natural decay the time depends on the product
  area × density only, so the 5 % and 95 % runs at A e^(±1.645 σ) are exact quantiles;
- **the solar forecast**: only when the decay runs past the record's last observed day (a
  hindcast inside the record has no solar uncertainty): the runs with the 95 % and 5 % cycles
  (``models.solar_forecast = "p95"``/``"p05"``, :mod:`baretether.environment.solar_cycles`).

t_low = t exp(−√(d_A,low² + d_S,low²)), likewise t_high (d: the ln-distances of each part's ends
from the central run). A DROMO run's window is found with the averaged model and scaled to the
DROMO time (the same relative window).
"""

from __future__ import annotations

import math
from datetime import timedelta
from typing import Any

from baretether.config import Mission, with_overrides
from baretether.names import AVERAGED_INTEGRATORS

QUANTILE_Z = 1.645
"""The two-sided 90 % normal quantile."""


def _reentry_days(mission: Mission, natural: bool) -> float | None:
    from baretether.mission.deorbit import run_deorbit, run_natural
    from baretether.mission.lifetime import reached_end

    result = run_natural(mission) if natural else run_deorbit(mission)
    return result.reentry_time_days if reached_end(result.status) else None


def _passes_record(mission: Mission, days: float) -> bool:
    """Whether a run of ``days`` from the start leaves the record's observed days."""
    if not mission.models.uses_record or mission.models.solar_forecast != "predicted":
        return False
    from baretether.environment.solar import OBSERVED
    from baretether.mission.context import solar_drivers

    drivers = solar_drivers(mission)
    observed = [k for k, kind in enumerate(drivers.kind) if kind == OBSERVED]
    if not observed:
        return True
    last = drivers.first_day + timedelta(days=observed[-1])
    return (mission.start + timedelta(days=days)).date() > last


def reentry_window(
    mission: Mission, reentry_days: float, area_sigma: float, natural: bool = True
) -> dict[str, Any]:
    """The window of the module doc around ``reentry_days`` (the central run's time to
    re-entry): ``reentry_time_days_interval`` [low, high], the dates, and what it holds."""
    density_sigma = mission.uncertainty.air_density_sigma or 0.0
    sigma = math.hypot(area_sigma, density_sigma)
    m = mission
    if mission.numerics.integrator not in AVERAGED_INTEGRATORS:
        m = with_overrides(mission, ['numerics.integrator="averaged"'], source="window")
    central = reentry_days if m is mission else _reentry_days(m, natural)
    out: dict[str, Any] = {
        "reentry_time_days": reentry_days,
        "reentry_date": (mission.start + timedelta(days=reentry_days)).isoformat(),
        "reentry_window": {
            "area_sigma": area_sigma,
            "air_density_sigma": density_sigma,
            "solar": "the observed record (no forecast inside it)",
            "method": "5 % and 95 % runs of each part, combined in quadrature in ln t",
        },
    }
    if central is None or central <= 0.0:
        return out
    low_sq = high_sq = 0.0
    if sigma > 0.0:
        area = m.satellite.area_m2
        ends = []
        for sign in (1.0, -1.0):  # more drag: the early end
            # the product A ρ at its quantile z σ, shared in proportion to each part's variance
            factor_a = math.exp(sign * QUANTILE_Z * area_sigma**2 / sigma)
            factor_r = math.exp(sign * QUANTILE_Z * density_sigma**2 / sigma)
            scale = m.models.air_density_scale * factor_r
            overrides = [
                f"satellite.frontal_area_m2={area * factor_a!r}",
                f"models.air_density_scale={scale!r}",
            ]
            run = with_overrides(m, overrides, source="window")
            ends.append(_reentry_days(run, natural))
        early, late = ends
        low_sq += math.log(central / early) ** 2 if early else 0.0
        high_sq += math.log(late / central) ** 2 if late else math.inf
    late_end = central * math.exp(math.sqrt(high_sq)) if math.isfinite(high_sq) else central
    if _passes_record(m, late_end):
        active = _reentry_days(with_overrides(m, ['models.solar_forecast="p95"']), natural)
        quiet = _reentry_days(with_overrides(m, ['models.solar_forecast="p05"']), natural)
        low_sq += math.log(central / active) ** 2 if active else 0.0
        high_sq += math.log(quiet / central) ** 2 if quiet else math.inf
        out["reentry_window"]["solar"] = "the record, then the 5 % and 95 % cycles"
    scale = reentry_days / central
    low = central * math.exp(-math.sqrt(low_sq)) * scale
    high = central * math.exp(math.sqrt(high_sq)) * scale if math.isfinite(high_sq) else None
    out["reentry_time_days_interval"] = [low, high]
    out["reentry_date_interval"] = [
        (mission.start + timedelta(days=low)).isoformat(),
        None if high is None else (mission.start + timedelta(days=high)).isoformat(),
    ]
    out["reentry_date_window"] = window_text(out)
    return out


def window_text(window: dict[str, Any]) -> str:
    """The date and its 90 % window in words, e.g. "2023-10-12 (2023-09-01 to 2023-11-30;
    160–230 days)"."""
    low, high = window["reentry_time_days_interval"]
    first, last = window["reentry_date_interval"]
    late = last[:10] if last else "beyond the run"
    high_days = f"{high:.0f}" if high is not None else "…"
    return f"{window['reentry_date'][:10]} ({first[:10]} to {late}; {low:.0f}–{high_days} days)"
