"""The result of a deorbit run (either integrator) and the notes every run carries: which solar
indices it used and the warnings a user must see beside its numbers."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import timedelta
from typing import NamedTuple

import numpy as np

from baretether.constants import EARTH_RADIUS_M, SECONDS_PER_DAY
from baretether.mission.context import MissionContext


class ProgressReport(NamedTuple):
    """Where a running deorbit is, reported after each chunk of the propagation."""

    days: float
    """Simulated days so far."""
    altitude_km: float
    """The altitude the stop watches: the perigee's (a falling orbit), else the radius's [km]."""
    fraction: float
    """How far the run is, 0–1: the larger of the fraction of the altitude change to the final
    (or target) altitude and the fraction of the time limit (an ETA's basis; the altitude part
    speeds up as the orbit decays, so an early ETA is an upper bound)."""
    run: str = "deorbit"
    """Which run: "deorbit", or "natural decay" (:func:`baretether.api.deorbit`'s
    comparison)."""


Progress = Callable[[ProgressReport], None]
"""Called with a :class:`ProgressReport` after each chunk of the propagation."""


class ProgressMeter:
    """Turns (time, altitude) of a driver into :class:`ProgressReport` for its ``progress``."""

    def __init__(self, ctx: MissionContext, progress: Progress | None, radius_m: float) -> None:
        m = ctx.mission
        self.progress = progress
        self.t0 = ctx.t0
        self.max_s = m.numerics.max_days * SECONDS_PER_DAY
        self.start_m = radius_m - EARTH_RADIUS_M
        target = m.orbit.target_altitude_km
        stop_km = target if target is not None else m.orbit.final_altitude_km
        self.stop_m = stop_km * 1e3

    def __call__(self, t: float, radius_m: float) -> None:
        """Report the state at time ``t`` [s since J2000], watched radius ``radius_m`` [m]."""
        if self.progress is None:
            return
        altitude = radius_m - EARTH_RADIUS_M
        span = self.stop_m - self.start_m
        by_altitude = (altitude - self.start_m) / span if span != 0.0 else 0.0
        by_time = (t - self.t0) / self.max_s if self.max_s > 0 else 0.0
        fraction = min(1.0, max(0.0, by_altitude, by_time))
        self.progress(ProgressReport((t - self.t0) / SECONDS_PER_DAY, altitude / 1e3, fraction))


@dataclass
class DeorbitResult:
    """A deorbit history (columns by name, SI-with-unit-in-name) and how it ended."""

    columns: dict[str, np.ndarray]
    status: str  # "final-altitude", "target-altitude" (reboost), "time-limit", "interrupted"
    integrator: str
    notes: list[str] = field(default_factory=list)
    solar: dict[str, object] = field(default_factory=dict)
    """Which solar indices the run used (SolarDrivers.summary over its days)."""
    warnings: list[str] = field(default_factory=list)
    """What a user must see beside the numbers (environment_notes)."""

    @property
    def deorbit_time_days(self) -> float:
        return float(self.columns["time_days"][-1])

    @property
    def cut_probability(self) -> float:
        return float(self.columns["cut_probability"][-1])


def finished_result(
    ctx: MissionContext,
    columns: dict[str, np.ndarray],
    status: str,
    integrator: str,
    notes: list[str] | None = None,
) -> DeorbitResult:
    """The result of a run, with its solar summary and warnings (the one place both integrators
    end)."""
    solar = solar_summary(ctx, columns)
    warnings = environment_notes(ctx, columns, solar)
    return DeorbitResult(columns, status, integrator, list(notes or []), solar, warnings)


def environment_notes(
    ctx: MissionContext, columns: dict[str, np.ndarray], solar: dict[str, object]
) -> list[str]:
    """Warnings a user must see beside the numbers: a history past the end of IGRF-14 (its
    secular variation extrapolated), days from the synthetic solar cycle (``solar``: the run's
    :func:`solar_summary`), a tether that never carried current."""
    notes = []
    t_end = ctx.t0 + float(columns["time_s"][-1])
    last_epoch = float(ctx.env.mag_epochs[-1])
    if ctx.mission.models.magnetic == "igrf" and t_end > last_epoch:
        years = (t_end - last_epoch) / (365.25 * SECONDS_PER_DAY)
        notes.append(
            f"the run goes {years:.1f} years past the end of IGRF-14 (2030-01-01): the field is "
            "extrapolated with its last secular variation"
        )
    synthetic = int(solar.get("solar_days_synthetic", 0) or 0)  # type: ignore[call-overload]
    if synthetic:
        notes.append(
            f"{synthetic} days use the synthetic solar cycle (beyond CelesTrak's predictions)"
        )
    if not np.any(columns["abs_I_av_A"] > 0):
        notes.append("the tether carried no current during the whole run")
    return notes


def solar_summary(ctx: MissionContext, columns: dict[str, np.ndarray]) -> dict[str, object]:
    """The solar indices over the days the history covers (for the run summary)."""
    start = ctx.mission.start
    end = start + timedelta(seconds=float(columns["time_s"][-1]))
    return ctx.drivers.summary(start.date(), end.date())
