"""A mission's deorbit with its integrator (DROMO's driver, :mod:`baretether.mission.
dromo_driver`, or the averaged model's, :mod:`baretether.mission.averaged`), and the natural
decay of its satellite: every run goes to the final altitude and on to re-entry."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from baretether.config import Mission, with_overrides
from baretether.mission.context import MissionContext
from baretether.mission.dromo_driver import run_dromo
from baretether.mission.result import DeorbitResult, Progress
from baretether.names import AVERAGED_INTEGRATORS

if TYPE_CHECKING:
    from baretether.mission.cuts import TetherCut

__all__ = ["DeorbitResult", "Progress", "run_deorbit", "run_dromo", "run_natural"]


def run_deorbit(
    mission: Mission,
    progress: Progress | None = None,
    context: MissionContext | None = None,
    cuts: Sequence[TetherCut] = (),
    emitter_failures_days: Sequence[float] = (),
) -> DeorbitResult:
    """Simulate the whole deorbit with the mission's integrator; the history gets the dynamic
    stability columns (f̂, ε_i, Γ: :func:`baretether.mission.summary.stability_columns`).
    ``cuts``, ``emitter_failures_days``: a compliance sample's drawn cuts of the tape and
    failures of its hollow cathodes (the averaged integrators only)."""
    from baretether.mission.averaged import run_averaged
    from baretether.mission.summary import stability_columns

    integrator = mission.numerics.integrator
    if integrator in AVERAGED_INTEGRATORS:
        result = run_averaged(
            mission,
            progress=progress,
            context=context,
            circular=integrator == "circular",
            cuts=cuts,
            emitter_failures_days=emitter_failures_days,
        )
    else:
        if cuts or emitter_failures_days:
            raise ValueError("drawn cuts and failures go with the averaged integrators, not DROMO")
        result = run_dromo(mission, progress=progress, context=context)
    if mission.tether is not None:  # a satellite alone has no tape to librate
        result.columns.update(stability_columns(mission, result))
    return result


def natural_mission(mission: Mission) -> Mission:
    """The mission for the same satellite's natural decay: drag on (without it nothing decays)
    and the averaged model (decades of decay in seconds, DROMO below the hand-over), same span,
    final and re-entry altitudes."""
    overrides = ["models.drag=true", *mission.vertical_overrides()]
    if mission.numerics.integrator == "dromo":
        overrides.append('numerics.integrator="averaged"')
    return with_overrides(mission, overrides, source="natural decay")


def run_natural(mission: Mission, progress: Progress | None = None) -> DeorbitResult:
    """The natural decay of the mission's satellite without its tether (no current, no tether
    area): the comparison the lifetime rules and the collision ledger are weighed against."""
    m = natural_mission(mission)
    ctx = MissionContext.build(m, window_days=min(m.numerics.max_days, 60.0) + 1.0, natural=True)
    return run_deorbit(m, progress=progress, context=ctx)
