"""The integrator settings and their integrator-dependent defaults."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal

from pydantic import model_validator

from baretether.config.fields import Section, field
from baretether.names import INTEGRATORS

DEFAULT_STEP = {"dromo": 0.4, "averaged": 5 * 86400.0, "circular": 5 * 86400.0}
"""Default integration step. DROMO: Δσ = 0.4 rad (16 RK4 steps an orbit). The manual's 0.1
(§0.8.2) costs 4× more for nothing a mission sees: against Δσ = 0.0125 on five cases (circular,
e = 0.04, drag to 300 km, an emitter switching at every shadow crossing) the deorbit time moved
≤ 2e-5 and N_c ≤ 3e-4 (docs/validation.md, issue 19). The averaged model (and its e = 0 case,
BETsMA's circular model): the longest step, 5 days (its error control chooses shorter ones
where the state's rates need them)."""
STEP_RANGE = {"dromo": (1e-4, 1.0), "averaged": (60.0, 30 * 86400.0)}
STEP_RANGE["circular"] = STEP_RANGE["averaged"]
INTEGRATOR_DEFAULTS = ("step", "save_every")
"""Numerics whose defaults depend on the integrator: a resolved mission writes them only when
they differ from the integrator's default, so that it reloads, and switches integrator with one
override, without a stale step."""
DEFAULT_SAVE_EVERY = {"dromo": 1, "averaged": 1, "circular": 1}
"""Rows saved: every DROMO step (16 an orbit at Δσ = 0.4), every averaged step."""

DEFAULT_HISTORY_ROWS_PER_DAY = 24.0
"""Rows a day written (mission.cadence): an hour apart, ~4 MB a year of DROMO history.csv
(every saved row was ~100 kB a day: 35 MB for 327 days, issue 40)."""


DEFAULT_HANDOVER_ALTITUDE_KM = 200.0
"""Below about 200 km a revolution-averaged model is too coarse: the decay per orbit is no longer
small against the density scale height (physics-notes §11). The averaged runs' re-entry times
against DROMO's all the way: docs/validation.md (issue 38)."""


class Numerics(Section):
    """Integrator settings (manual §0.6.2.2, 'Numerical Parameters')."""

    integrator: Literal[INTEGRATORS] = field(  # type: ignore[valid-type]
        "dromo",
        doc="'dromo' (full perturbed motion), 'averaged' (mean elements under orbit-averaged "
        "forces) or 'circular' (the averaged model from BETsMA's circular orbit, e = 0)",
    )
    step: float = field(
        DEFAULT_STEP["dromo"],
        doc="Step: Δσ [rad] for dromo (default 0.4; the manual used 0.1); the longest Δt [s] "
        "for averaged and circular (default 432000, 5 days)",
        gt=0.0,
    )
    tolerance: float | None = field(
        None,
        doc="Relative tolerance: for dromo, when given, an adaptive embedded scheme replaces "
        "fixed RK4; the averaged model's error control (default 1e-6)",
        ge=1e-14,
        le=1e-2,
    )
    stop: Literal["perigee", "time"] = field(
        "perigee", doc="Stop at the final (perigee) altitude or after max_days"
    )
    max_days: float = field(
        9131.25, unit="days", doc="Longest simulated time (default 25 years)", gt=0.0, le=36525.0
    )
    handover_altitude_km: float = field(
        DEFAULT_HANDOVER_ALTITUDE_KM,
        unit="km",
        doc="The averaged and circular models hand over to DROMO when the perigee falls to this "
        "altitude, to resolve the last revolutions to re-entry (the decay per orbit is no longer "
        "small: physics-notes §11)",
        ge=100.0,
        le=2000.0,
    )
    save_every: int = field(
        DEFAULT_SAVE_EVERY["dromo"],
        doc="Save one point every N steps (default 1: every step)",
        ge=1,
        le=1_000_000,
    )
    history_rows_per_day: float = field(
        DEFAULT_HISTORY_ROWS_PER_DAY,
        unit="rows/day",
        doc="Rows a day written to history.csv (and the OEM made from it): the first saved row "
        "of each 1/N day, the first and last rows and both sides of each event (a contactor "
        "change, a hand-over between models); 0 writes every saved row. The summary is "
        "computed from every saved row whatever this is",
        ge=0.0,
        le=100_000.0,
    )

    @model_validator(mode="before")
    @classmethod
    def _integrator_defaults(cls, data: Any) -> Any:
        """step and save_every default by integrator: filled in the input, before validation,
        so that a validated model is never changed."""
        integrator = data.get("integrator", "dromo") if isinstance(data, Mapping) else None
        if isinstance(integrator, str) and integrator in DEFAULT_STEP:  # else: the schema says
            data = dict(data)
            if data.get("step") is None:
                data["step"] = DEFAULT_STEP[integrator]
            if data.get("save_every") is None:
                data["save_every"] = DEFAULT_SAVE_EVERY[integrator]
        return data

    @model_validator(mode="after")
    def _check(self) -> Numerics:
        low, high = STEP_RANGE[self.integrator]
        if not low <= self.step <= high:
            unit = "rad (Δσ)" if self.integrator == "dromo" else "s (Δt)"
            raise ValueError(
                f"step = {self.step} is out of range for integrator = {self.integrator!r}: "
                f"allowed {low:g} to {high:g} {unit}"
            )
        return self

    def is_default(self, name: str) -> bool:
        """Whether ``step`` or ``save_every`` is the integrator's default."""
        defaults: dict[str, float] = dict(DEFAULT_STEP if name == "step" else DEFAULT_SAVE_EVERY)
        return getattr(self, name) == defaults[self.integrator]
