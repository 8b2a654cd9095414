"""The result of a deorbit run (either integrator) and the notes every run carries: which solar
indices it used and the warnings a user must see beside its numbers."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import timedelta

import numpy as np

from baretether.constants import SECONDS_PER_DAY
from baretether.mission.context import MissionContext

Progress = Callable[[float], None]
"""Called with the simulated days so far."""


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
    if not np.any(np.abs(columns["I_av_A"]) > 0):
        notes.append("the tether carried no current during the whole run")
    return notes


def solar_summary(ctx: MissionContext, columns: dict[str, np.ndarray]) -> dict[str, object]:
    """The solar indices over the days the history covers (for the run summary)."""
    start = ctx.mission.epoch.start
    end = start + timedelta(seconds=float(columns["time_s"][-1]))
    return ctx.drivers.summary(start.date(), end.date())
