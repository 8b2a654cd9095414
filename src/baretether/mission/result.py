"""The result of a deorbit run (either integrator) and the notes every run carries: which solar
indices it used and the warnings a user must see beside its numbers."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import timedelta
from typing import NamedTuple

import numpy as np

from baretether.constants import EARTH_RADIUS_M, SECONDS_PER_DAY
from baretether.environment.magnetic import beyond_coefficients
from baretether.mission.context import MissionContext
from baretether.mission.status import REENTERED
from baretether.physics.survival import cut_probability_of


class ProgressReport(NamedTuple):
    """Where a running deorbit is, reported after each chunk of the propagation."""

    days: float
    """Simulated days so far."""
    altitude_km: float
    """The altitude the stop watches: the perigee's (a falling orbit), else the radius's [km]."""
    fraction: float
    """How far the run is, 0–1: the larger of the fraction of the altitude change to the
    re-entry (or reboost target) altitude and the fraction of the time limit (an ETA's basis;
    the altitude part speeds up as the orbit decays, so an early ETA is an upper bound)."""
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
        stop_km = target if target is not None else m.orbit.reentry_km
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


class Passage(NamedTuple):
    """Where a run passed a stop on its way (the final altitude, on the way to re-entry)."""

    time_s: float
    """Since the start [s]."""
    expected_cuts: float
    """N_c accumulated to it."""


@dataclass
class DeorbitResult:
    """A deorbit history (columns by name, SI-with-unit-in-name) and how it ended."""

    columns: dict[str, np.ndarray]
    status: str  # "reentered", "target-altitude" (reboost), "time-limit", "failed", "interrupted"
    integrator: str
    notes: list[str] = field(default_factory=list)
    solar: dict[str, object] = field(default_factory=dict)
    """Which solar indices the run used (SolarDrivers.summary over its days)."""
    warnings: list[str] = field(default_factory=list)
    """What a user must see beside the numbers (environment_notes)."""
    magnetic_field: dict[str, object] = field(default_factory=dict)
    """Which field the run used (:func:`field_summary`)."""
    cuts: list[dict[str, float]] = field(default_factory=list)
    """The tape's cuts of a compliance sample: day and the conductive length kept [km]."""
    attitude: dict[str, object] = field(default_factory=dict)
    """The rigid tether's watch over every step (DROMO with models.attitude = 'rigid'): the
    largest libration angles [deg], whether and when it tumbled, the time with the contactor
    closed."""

    final_altitude: Passage | None = None
    """When the run passed ``orbit.final_altitude_km`` (the tape's target) and N_c to it; None:
    it did not (a reboost, or a run that ended above it)."""
    handover: dict[str, float] = field(default_factory=dict)
    """An averaged run's hand-over to DROMO: its day and perigee altitude [km]."""

    @property
    def deorbit_time_days(self) -> float:
        """BETsMA's deorbit time: to the final altitude (the tape's target), or the run's length
        when it did not get there."""
        if self.final_altitude is not None:
            return self.final_altitude.time_s / SECONDS_PER_DAY
        return float(self.columns["time_days"][-1])

    @property
    def reentry_time_days(self) -> float | None:
        """Time to re-entry (``orbit.reentry_altitude_km``) [days]; None if the run ended before."""
        if self.status != REENTERED:
            return None
        return float(self.columns["time_days"][-1])

    @property
    def expected_cuts(self) -> float:
        """N_c = ∫ṅ_c dt to the final altitude (BETsMA's, manual eq. 56; to the run's end when
        it did not get there): the expected number of fatal impacts."""
        if self.final_altitude is not None:
            return self.final_altitude.expected_cuts
        return self.expected_cuts_to_reentry

    @property
    def expected_cuts_to_reentry(self) -> float:
        """N_c over the whole run: to re-entry (or the run's end)."""
        return float(self.columns["expected_cuts"][-1])

    @property
    def cut_probability(self) -> float:
        """The probability of at least one cut, 1 − e^(−N_c) (Poisson impacts, physics-notes
        §11; ≈ N_c only while N_c ≪ 1)."""
        return cut_probability_of(self.expected_cuts)


TLE_AGE_WARNING_DAYS = 30.0
"""A start further than this from its TLE's epoch gets a warning (SGP4's errors grow by
kilometres a day in low orbits)."""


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
    magnetic = field_summary(ctx, columns)
    warnings = environment_notes(ctx, columns, solar, magnetic)
    return DeorbitResult(columns, status, integrator, list(notes or []), solar, warnings, magnetic)


def field_summary(ctx: MissionContext, columns: dict[str, np.ndarray]) -> dict[str, object]:
    """The geomagnetic field of the run: the model, its coefficients' source and the years of
    the run (for a dipole, of its epoch) on IGRF-14's continued secular variation and on the
    held 2035 field (:func:`baretether.environment.magnetic.field_time`)."""
    model = ctx.mission.models.magnetic
    t_end = ctx.t0 + float(columns["time_s"][-1])
    span_end = t_end if model == "igrf" else ctx.t0  # a dipole is the field of the start
    extrapolated, held = beyond_coefficients(ctx.t0, span_end, ctx.env.mag_epochs)
    return {
        "model": model,
        "coefficients": "IGRF-14 (ppigrf's IGRF14.shc, epochs 1900–2030)",
        "years_extrapolated": extrapolated,
        "years_held": held,
    }


def environment_notes(
    ctx: MissionContext,
    columns: dict[str, np.ndarray],
    solar: dict[str, object],
    magnetic: dict[str, object],
) -> list[str]:
    """Warnings a user must see beside the numbers: a history past the end of IGRF-14
    (``magnetic``: the run's :func:`field_summary`), days from the synthetic solar cycle
    (``solar``: the run's :func:`solar_summary`), a tether that never carried current."""
    notes = []
    extrapolated = float(magnetic["years_extrapolated"])  # type: ignore[arg-type]
    held = float(magnetic["years_held"])  # type: ignore[arg-type]
    if extrapolated > 0.0 or held > 0.0:
        parts = []
        if extrapolated > 0.0:
            parts.append(f"{extrapolated:.1f} years on its 2025–2030 secular variation continued")
        if held > 0.0:
            parts.append(f"{held:.1f} years on its 2035 field, held")
        notes.append("the run goes past the end of IGRF-14 (2030-01-01): " + " and ".join(parts))
    synthetic = int(solar.get("solar_days_synthetic", 0) or 0)  # type: ignore[call-overload]
    if synthetic:
        notes.append(
            f"{synthetic} days use the synthetic solar cycle (beyond CelesTrak's predictions)"
        )
    tle = ctx.mission.orbit.tle
    if tle:
        from baretether.tle import parse_tle

        days = (ctx.mission.start - parse_tle(tle).epoch).total_seconds() / SECONDS_PER_DAY
        if abs(days) > TLE_AGE_WARNING_DAYS:
            notes.append(
                f"the start is {abs(days):.0f} days {'after' if days > 0 else 'before'} the "
                "TLE's epoch: SGP4's state is good to a few days about it (give a TLE of the "
                "start's epoch)"
            )
    if not ctx.natural and not np.any(columns["abs_I_av_A"] > 0):
        notes.append("the tether carried no current during the whole run")
    return notes


def solar_summary(ctx: MissionContext, columns: dict[str, np.ndarray]) -> dict[str, object]:
    """The solar indices over the days the history covers (for the run summary)."""
    start = ctx.mission.start
    end = start + timedelta(seconds=float(columns["time_s"][-1]))
    return ctx.drivers.summary(start.date(), end.date())
