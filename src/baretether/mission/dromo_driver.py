"""DROMO's deorbit driver: a mission's whole run from its initial orbit, or the descent of an
averaged run from its hand-over state, in chunks, to each stop in turn (the final altitude,
then the re-entry), into a history.

Chunks let the driver show progress in simulated days, extend the environment window, rebuild
the cut-rate table when the inclination drifts by 0.5°, and stop cleanly on Ctrl-C keeping what
was computed (the result is then marked ``interrupted``).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from baretether.config import Mission
from baretether.config.numerics import DEFAULT_STEP
from baretether.constants import EARTH_RADIUS_M, SECONDS_PER_DAY
from baretether.environment.sun import sunlit_many
from baretether.environment.time import elements_of_states
from baretether.mission import dromo as dr
from baretether.mission import dromo_state as ds
from baretether.mission import status as st
from baretether.mission.chunks import ChunkEnd, run_to_stops
from baretether.mission.context import INCLINATION_UPDATE_RAD, MissionContext
from baretether.mission.diagnostics import NAMES
from baretether.mission.result import (
    DeorbitResult,
    Passage,
    Progress,
    ProgressMeter,
    finished_result,
)
from baretether.physics.attitude import initial_attitude, libration_many

CHUNK_STEPS = 20_000
MAX_HISTORY_ROWS = 200_000
"""A longer DROMO history is thinned (every other row kept, then saved half as often): memory
stays bounded whatever the mission's length."""
DESCENT_SAVE_EVERY = 4
"""The descent after an averaged run's hand-over saves every 4th step (4 rows an orbit at
DROMO's default Δσ = 0.4): the averaged history's rows are days apart, the descent takes days."""


class DromoStart(NamedTuple):
    """Where a DROMO run starts: the time [s since J2000], the GEI state [m, m/s], N_c so far,
    and how it steps (Δσ [rad], the tolerance, 0: fixed RK4; rows saved every N steps)."""

    t: float
    r: np.ndarray
    v: np.ndarray
    expected_cuts: float
    step: float
    tolerance: float
    save_every: int


class DromoRun(NamedTuple):
    """A DROMO run: its history rows (ds.HIST_*), the code that ended it, the rigid tether's
    watch, and where it passed each stop before the last."""

    rows: np.ndarray
    code: int
    watch: np.ndarray
    passages: list[Passage]


def run_dromo(
    mission: Mission, progress: Progress | None = None, context: MissionContext | None = None
) -> DeorbitResult:
    """The non-averaged deorbit (manual §0.4.1.4) with DROMO: to the final altitude, then on to
    re-entry (a reboost: to its target)."""
    m = mission
    ctx = context or MissionContext.build(m, window_days=_first_window_days(m))
    r0, v0 = ctx.initial_state()
    tolerance = m.numerics.tolerance or 0.0
    start = DromoStart(
        ctx.t0, r0, v0, 0.0, m.numerics.step if tolerance == 0.0 else 0.05, tolerance,
        m.numerics.save_every,
    )  # fmt: skip
    stops = [ctx.stop_radius_m]
    if not ctx.stop_rising and ctx.reentry_radius_m < ctx.final_radius_m:
        stops.append(ctx.reentry_radius_m)
    meter = ProgressMeter(ctx, progress, _watched_radius_of(r0, v0, m.orbit.e > 0.0))
    notes: list[str] = []
    run = propagate_dromo(ctx, start, stops, meter, notes, rigid_start=True)
    label = st.ENDINGS[run.code]
    if run.code == st.FINAL_ALTITUDE and len(stops) == 1:  # the target was the re-entry too
        run.passages.append(Passage(float(run.rows[-1, ds.HIST_T] - ctx.t0),
                                    float(run.rows[-1, ds.HIST_NC])))  # fmt: skip
    columns = dromo_columns(run.rows, ctx)
    result = finished_result(ctx, columns, label, "dromo", notes)
    result.final_altitude = run.passages[0] if run.passages else None
    if ctx.params.attitude.rigid:
        result.attitude = _attitude_watch(run.watch, ctx, columns)
        tumble = result.attitude["tumble_time_days"]
        if tumble is not None:
            result.warnings.insert(
                0,
                f"the tether TUMBLED at day {tumble:.2f} (it passed the local horizontal): "
                "from then on it no longer deorbits as a gravity-gradient-stable tether "
                "(attitude.control = 'switch' bounds the libration)",
            )
    return result


def descend_with_dromo(
    ctx: MissionContext,
    t: float,
    r: np.ndarray,
    v: np.ndarray,
    expected_cuts: float,
    meter: ProgressMeter,
    notes: list[str],
) -> tuple[dict[str, np.ndarray], int]:
    """An averaged run's descent from its hand-over state (t, r, v, N_c so far) to re-entry
    with DROMO at its default step (fixed RK4, Δσ = 0.4 rad, the accuracy measured in issue 19),
    on the run's context (its environment, cut table, tape and time limit). Returns the history
    columns (:func:`_dromo_columns`) and the code that ended it."""
    start = DromoStart(t, r, v, expected_cuts, DEFAULT_STEP["dromo"], 0.0, DESCENT_SAVE_EVERY)
    run = propagate_dromo(ctx, start, [ctx.reentry_radius_m], meter, notes, rigid_start=False)
    return dromo_columns(run.rows, ctx), run.code


def propagate_dromo(
    ctx: MissionContext,
    start: DromoStart,
    stops: list[float],
    meter: ProgressMeter,
    notes: list[str],
    rigid_start: bool,
) -> DromoRun:
    """DROMO from ``start`` to each radius of ``stops`` in turn (below the first, the descent:
    :meth:`MissionContext.begin_descent`), or the time limit. ``rigid_start``: a rigid tether
    starts at the mission's initial libration (else on the vertical, at rest)."""
    m = ctx.mission
    sigma, y, L_c, V_c = ds.state_to_dromo(start.r, start.v)
    y[ds.Y_NC] = start.expected_cuts
    if ctx.params.attitude.rigid and rigid_start:
        a = m.attitude
        u0, w0 = initial_attitude(
            start.r, start.v, 1.0 if ctx.params.upward else -1.0,
            math.radians(a.initial_inplane_deg), math.radians(a.initial_outofplane_deg),
            a.initial_inplane_rate, a.initial_outofplane_rate,
        )  # fmt: skip
        y[ds.Y_U : ds.Y_U + 3] = u0
        y[ds.Y_W : ds.Y_W + 3] = w0 * (L_c / V_c)  # in units of ω_c
    watch = ds.new_watch()
    units = dr.DromoUnits(L_c, V_c, start.t)
    tolerance = start.tolerance
    h = start.step
    t_stop = ctx.t0 + m.numerics.max_days * SECONDS_PER_DAY
    stop_on_perigee = m.orbit.e > 0.0
    rows: list[np.ndarray] = [_initial_row(ctx, sigma, y, L_c, V_c, start.t)]
    save_every, kept, steps = start.save_every, 1, 0
    passages: list[Passage] = []
    stop_index = 0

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
            radius_m=stops[stop_index],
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
        t_now = start.t + y[0] * L_c / V_c
        radius = dr.watched_radius(sigma, y, L_c, stop_on_perigee)
        return ChunkEnd(status, t_now, radius, ds.orbit_inclination(y))

    def extend_window(_t: float) -> None:
        ctx.extend_window(ctx.t0 + 2.0 * (ctx.window_end - ctx.t0))

    def on_stop(k: int) -> None:
        """Stop k passed: where, N_c so far; below the first stop the descent begins."""
        nonlocal stop_index
        t_now = start.t + y[0] * L_c / V_c
        passages.append(Passage(t_now - ctx.t0, float(y[ds.Y_NC])))
        if k == 0:
            notes.extend(ctx.begin_descent())
        stop_index = k + 1

    code = run_to_stops(ctx, meter, advance, extend_window, notes, len(stops), on_stop)
    return DromoRun(np.vstack(rows), code, watch, passages)


def _watched_radius_of(r: np.ndarray, v: np.ndarray, on_perigee: bool) -> float:
    """The radius the stop watches at a GEI state [m] (:func:`dromo.watched_radius`)."""
    sigma, y, L_c, _ = ds.state_to_dromo(r, v)
    return dr.watched_radius(sigma, y, L_c, on_perigee)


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
    ctx: MissionContext, sigma: float, y: np.ndarray, L_c: float, V_c: float, t: float
) -> np.ndarray:
    """The history row at the start t [s since J2000] (the kernel saves only after steps)."""
    row = np.zeros((1, ds.N_HIST))
    r, v = ds.dromo_to_state(sigma, y, L_c, V_c)
    work = dr.step_work()
    dr.rhs(sigma, y, L_c, V_c, t, ctx.params, ctx.env, work, True, work.stage)
    diag = work.diag
    row[0, ds.HIST_T] = t
    row[0, ds.HIST_SIGMA] = sigma
    row[0, ds.HIST_R : ds.HIST_R + 3] = r
    row[0, ds.HIST_V : ds.HIST_V + 3] = v
    row[0, ds.HIST_U : ds.HIST_U + 3] = y[ds.Y_U : ds.Y_U + 3]
    row[0, ds.HIST_W : ds.HIST_W + 3] = y[ds.Y_W : ds.Y_W + 3] * (V_c / L_c)
    row[0, ds.HIST_NC] = y[ds.Y_NC]
    row[0, ds.HIST_CONTACTOR] = y[ds.Y_CONTACTOR]
    row[0, ds.HIST_DIAG :] = diag
    return row


def dromo_columns(hist: np.ndarray, ctx: MissionContext) -> dict[str, np.ndarray]:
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
        "expected_cuts": hist[:, ds.HIST_NC],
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
