"""Deorbit drivers: run DROMO or the averaged model for a mission, in chunks, into a history.

Chunks let the driver show progress in simulated days, extend the environment window, rebuild
the cut-rate table when the inclination drifts by 0.5°, and stop cleanly on Ctrl-C keeping what was
computed (the result is then marked ``interrupted``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from baretether.config import Mission, with_overrides
from baretether.constants import EARTH_RADIUS_M, SECONDS_PER_DAY
from baretether.environment.magnetic import synthesis_workspace
from baretether.environment.sun import sunlit_many
from baretether.environment.time import elements_of_states
from baretether.mission import dromo as dr
from baretether.mission import dromo_state as ds
from baretether.mission import status as st
from baretether.mission.chunks import ChunkEnd, run_chunks
from baretether.mission.context import INCLINATION_UPDATE_RAD, MissionContext
from baretether.mission.diagnostics import N_DIAG, NAMES
from baretether.mission.result import DeorbitResult, Progress, ProgressMeter, finished_result
from baretether.names import AVERAGED_INTEGRATORS
from baretether.physics.attitude import initial_attitude, libration_many

if TYPE_CHECKING:
    from baretether.mission.cuts import TetherCut

__all__ = ["DeorbitResult", "Progress", "run_deorbit", "run_dromo", "run_natural"]

CHUNK_STEPS = 20_000
MAX_HISTORY_ROWS = 200_000
"""A longer DROMO history is thinned (every other row kept, then saved half as often): memory
stays bounded whatever the mission's length."""


def run_deorbit(
    mission: Mission,
    progress: Progress | None = None,
    context: MissionContext | None = None,
    cuts: Sequence[TetherCut] = (),
) -> DeorbitResult:
    """Simulate the whole deorbit with the mission's integrator; the history gets the dynamic
    stability columns (f̂, ε_i, Γ: :func:`baretether.mission.summary.stability_columns`).
    ``cuts``: the tape's drawn cuts (the averaged integrators only)."""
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
        )
    else:
        if cuts:
            raise ValueError("drawn tape cuts go with the averaged integrators, not DROMO")
        result = run_dromo(mission, progress=progress, context=context)
    result.columns.update(stability_columns(mission, result))
    return result


def natural_mission(mission: Mission) -> Mission:
    """The mission for the same satellite's natural decay: drag on (without it nothing decays)
    and the averaged model (decades of decay in seconds), same span and final altitude."""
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


def run_dromo(
    mission: Mission, progress: Progress | None = None, context: MissionContext | None = None
) -> DeorbitResult:
    """The non-averaged deorbit (manual §0.4.1.4) with DROMO."""
    m = mission
    ctx = context or MissionContext.build(m, window_days=_first_window_days(m))
    r0, v0 = ctx.initial_state()
    sigma, y, L_c, V_c = ds.state_to_dromo(r0, v0)
    rigid = ctx.params.attitude.rigid
    if rigid:
        a = m.attitude
        u0, w0 = initial_attitude(
            r0, v0, 1.0 if ctx.params.upward else -1.0,
            math.radians(a.initial_inplane_deg), math.radians(a.initial_outofplane_deg),
            a.initial_inplane_rate, a.initial_outofplane_rate,
        )  # fmt: skip
        y[ds.Y_U : ds.Y_U + 3] = u0
        y[ds.Y_W : ds.Y_W + 3] = w0 * (L_c / V_c)  # in units of ω_c
    watch = ds.new_watch()
    units = dr.DromoUnits(L_c, V_c, ctx.t0)
    tolerance = m.numerics.tolerance or 0.0
    h = m.numerics.step if tolerance == 0.0 else 0.05
    t_stop = ctx.t0 + m.numerics.max_days * SECONDS_PER_DAY
    stop_on_perigee = m.orbit.e > 0.0
    meter = ProgressMeter(ctx, progress, dr.watched_radius(sigma, y, L_c, stop_on_perigee))
    rows: list[np.ndarray] = [_initial_row(ctx, sigma, y, L_c, V_c)]
    notes: list[str] = []
    save_every, kept, steps = m.numerics.save_every, 1, 0

    def advance() -> ChunkEnd:
        """One chunk of DROMO steps into ``rows`` (the history thinned first when long)."""
        nonlocal sigma, h, steps, save_every, kept
        if kept > MAX_HISTORY_ROWS:
            rows[1:] = _thin(rows[1:])
            kept = sum(len(r) for r in rows)
            save_every *= 2
            notes.append(f"history thinned to one row every {save_every} steps")
        hist = np.zeros((CHUNK_STEPS // save_every + 2, ds.N_HIST))
        stop = dr.StopRules(
            on_perigee=stop_on_perigee,
            radius_m=ctx.stop_radius_m,
            rising=ctx.stop_rising,
            t_stop=t_stop,
            t_window=ctx.window_end,
            inclination_ref_rad=ctx.cut_inclination_rad,
            inclination_tolerance_rad=INCLINATION_UPDATE_RAD,
        )
        control = dr.StepControl(tolerance, CHUNK_STEPS, save_every, True)
        sigma, h, status, steps, n = dr.propagate(
            sigma, y, h, steps, control, units, ctx.params, ctx.env, stop, hist, watch
        )
        rows.append(hist[:n].copy())
        kept += n
        t_now = ctx.t0 + y[0] * L_c / V_c
        radius = dr.watched_radius(sigma, y, L_c, stop_on_perigee)
        return ChunkEnd(status, t_now, radius, ds.orbit_inclination(y))

    def extend_window(_t: float) -> None:
        ctx.extend_window(ctx.t0 + 2.0 * (ctx.window_end - ctx.t0))

    status = run_chunks(ctx, meter, advance, extend_window, notes)
    label = st.ENDINGS[status]
    columns = _dromo_columns(np.vstack(rows), ctx)
    result = finished_result(ctx, columns, label, "dromo", notes)
    if rigid:
        result.attitude = _attitude_watch(watch, ctx, columns)
        tumble = result.attitude["tumble_time_days"]
        if tumble is not None:
            result.warnings.insert(
                0,
                f"the tether TUMBLED at day {tumble:.2f} (it passed the local horizontal): "
                "from then on it no longer deorbits as a gravity-gradient-stable tether "
                "(attitude.control = 'switch' bounds the libration)",
            )
    return result


def _attitude_watch(
    watch: np.ndarray, ctx: MissionContext, columns: dict[str, np.ndarray]
) -> dict[str, object]:
    """The rigid tether's record of every step (the kernel's watch), for the summary."""
    tumble = float(watch[ds.WATCH_TUMBLE_T])
    span = float(columns["time_s"][-1])
    return {
        "max_inplane_deg": math.degrees(float(watch[ds.WATCH_MAX_INPLANE])),
        "max_outofplane_deg": math.degrees(float(watch[ds.WATCH_MAX_OUTOFPLANE])),
        "tumbled": not math.isnan(tumble),
        "tumble_time_days": None if math.isnan(tumble) else (tumble - ctx.t0) / SECONDS_PER_DAY,
        "contactor_closed_fraction": float(watch[ds.WATCH_CLOSED_S]) / span if span > 0 else 1.0,
    }


def _libration_columns(hist: np.ndarray, ctx: MissionContext) -> dict[str, np.ndarray]:
    """The rigid tether's history columns: its angles from the deployment's vertical, its
    libration energy (physics.attitude) and the contactor's state."""
    state = [
        np.ascontiguousarray(hist[:, k : k + 3])
        for k in (ds.HIST_R, ds.HIST_V, ds.HIST_U, ds.HIST_W)
    ]
    sign = 1.0 if ctx.params.upward else -1.0
    theta, phi, energy = libration_many(*state, ctx.params.attitude.inertia_kg_m2, sign)
    return {
        "inplane_angle_deg": np.degrees(theta),
        "outofplane_angle_deg": np.degrees(phi),
        "libration_energy_J": energy,
        "contactor_closed": hist[:, ds.HIST_CONTACTOR],
    }


def _thin(chunks: list[np.ndarray]) -> list[np.ndarray]:
    """Every other row of the concatenated chunks, keeping the last row."""
    if not chunks:
        return []
    whole = np.vstack(chunks)
    keep = np.zeros(len(whole), dtype=bool)
    keep[1::2] = True
    keep[-1] = True
    return [whole[keep]]


def _first_window_days(m: Mission) -> float:
    return min(m.numerics.max_days, 120.0) + 1.0


def _initial_row(
    ctx: MissionContext, sigma: float, y: np.ndarray, L_c: float, V_c: float
) -> np.ndarray:
    """The history row at t₀ (the kernel saves only after steps)."""
    row = np.zeros((1, ds.N_HIST))
    r, v = ds.dromo_to_state(sigma, y, L_c, V_c)
    diag = np.zeros(N_DIAG)
    dr.rhs(sigma, y, L_c, V_c, ctx.t0, ctx.params, synthesis_workspace(), ctx.env, diag, True)
    row[0, ds.HIST_T] = ctx.t0
    row[0, ds.HIST_SIGMA] = sigma
    row[0, ds.HIST_R : ds.HIST_R + 3] = r
    row[0, ds.HIST_V : ds.HIST_V + 3] = v
    row[0, ds.HIST_U : ds.HIST_U + 3] = y[ds.Y_U : ds.Y_U + 3]
    row[0, ds.HIST_W : ds.HIST_W + 3] = y[ds.Y_W : ds.Y_W + 3] * (V_c / L_c)
    row[0, ds.HIST_CONTACTOR] = y[ds.Y_CONTACTOR]
    row[0, ds.HIST_DIAG :] = diag
    return row


def _dromo_columns(hist: np.ndarray, ctx: MissionContext) -> dict[str, np.ndarray]:
    """Named history columns from the kernel's rows (elements computed here, in Python)."""
    t = hist[:, ds.HIST_T]
    r = hist[:, ds.HIST_R : ds.HIST_R + 3]
    v = hist[:, ds.HIST_V : ds.HIST_V + 3]
    elements = elements_of_states(np.ascontiguousarray(r), np.ascontiguousarray(v))
    radius = np.linalg.norm(r, axis=1)
    radial_speed = np.einsum("ij,ij->i", r, v) / radius
    cols: dict[str, np.ndarray] = {
        "time_s": t - ctx.t0,
        "time_days": (t - ctx.t0) / SECONDS_PER_DAY,
        "semi_major_axis_km": elements[:, 0] / 1e3,
        "eccentricity": elements[:, 1],
        "inclination_deg": np.degrees(elements[:, 2]),
        "raan_deg": np.degrees(elements[:, 3]),
        "arg_perigee_deg": np.degrees(elements[:, 4]),
        "true_anomaly_deg": np.degrees(elements[:, 5]),
        "perigee_altitude_km": (elements[:, 0] * (1 - elements[:, 1]) - EARTH_RADIUS_M) / 1e3,
        "cut_probability": hist[:, ds.HIST_NC],
        "time_step_s": hist[:, ds.HIST_STEP],
        "radial_speed_m_s": radial_speed,
    }
    for k, name in enumerate(NAMES):
        cols[name] = hist[:, ds.HIST_DIAG + k]
    cols["altitude_km"] = (radius - EARTH_RADIUS_M) / 1e3
    if ctx.params.attitude.rigid:
        cols.update(_libration_columns(hist, ctx))
    # the kernel skips the Sun when nothing depends on it: the saved states give the column
    cols["sunlit"] = sunlit_many(np.ascontiguousarray(r), np.ascontiguousarray(t))
    return cols
