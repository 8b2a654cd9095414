"""The averaged model's driver (issue 15): the initial mean state (with J2, the mean of one J2
orbit), the run in chunks with its progress, stop and environment window, and the history
columns. The equations, the averages and the numba kernels are
:mod:`baretether.mission.averaged_kernels` (its doc has the model)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from baretether.config import Mission
from baretether.constants import (
    EARTH_RADIUS_M,
    MU_EARTH_M3_S2,
    SECONDS_PER_DAY,
)
from baretether.environment.magnetic import synthesis_workspace
from baretether.mission import perturbations as pt
from baretether.mission import status as st
from baretether.mission.averaged_kernels import (
    CHUNK_DAYS,
    MIN_STEP_S,
    N_FIELDS,
    N_ROW,
    N_Y,
    ROW_DIAG,
    ROW_STEP,
    ROW_T,
    ROW_Y,
    AveragedControl,
    AveragedStops,
    averaged_rates,
    integrate,
    mean_inclination,
    stop_gap,
)
from baretether.mission.chunks import ChunkEnd, run_to_stops
from baretether.mission.context import MissionContext
from baretether.mission.cuts import TetherCut
from baretether.mission.diagnostics import AVERAGED_COLUMNS, N_DIAG
from baretether.mission.dromo_driver import descend_with_dromo
from baretether.mission.result import (
    DeorbitResult,
    Passage,
    Progress,
    ProgressMeter,
    finished_result,
)


def initial_state(ctx: MissionContext, circular: bool) -> np.ndarray:
    """y₀ = (h, e, 0) of the mean orbit at the start: BETsMA's circular orbit at the initial
    altitude (``circular``), else the mean elements of the mission's osculating orbit (with J2:
    averaged over one J2-only orbit centred on the start, module doc)."""
    m = ctx.mission
    if circular:
        from baretether.environment.time import elements_to_state

        o = m.orbit
        r, v = elements_to_state(
            EARTH_RADIUS_M + o.initial_altitude_km * 1e3,
            0.0,
            o.inclination_rad,
            math.radians(o.raan_deg),
            0.0,
            math.radians(o.arg_perigee_deg + o.true_anomaly_deg),
        )
        h = np.cross(r, v)
        return np.array([*h, 0.0, 0.0, 0.0, 0.0])
    r, v = ctx.initial_state()
    if m.models.j2:
        return np.array([*mean_vectors_j2(r, v), 0.0])
    return np.array([*np.cross(r, v), *_laplace(r, v), 0.0])


def _laplace(r: np.ndarray, v: np.ndarray) -> np.ndarray:
    """e = v × h/μ − r̂ (rows or a single state)."""
    h = np.cross(r, v)
    return np.cross(v, h) / MU_EARTH_M3_S2 - r / np.linalg.norm(r, axis=-1, keepdims=True)


def mean_vectors_j2(r0: np.ndarray, v0: np.ndarray, samples: int = 256) -> np.ndarray:
    """(h, e) of the mean orbit: the time average of the osculating h and e over one orbit of
    the J2-only motion centred on the state (r0, v0) (first-order mean elements; integrated with
    scipy's DOP853 to 1e-11)."""
    from scipy.integrate import solve_ivp

    from baretether.physics.forces import j2_acceleration

    def rhs(_t: float, s: np.ndarray) -> np.ndarray:
        r = s[:3]
        a = -MU_EARTH_M3_S2 * r / np.linalg.norm(r) ** 3 + np.array(j2_acceleration(r))
        return np.concatenate([s[3:], a])

    a = 1.0 / (2.0 / np.linalg.norm(r0) - v0 @ v0 / MU_EARTH_M3_S2)
    period = 2.0 * math.pi * math.sqrt(a**3 / MU_EARTH_M3_S2)
    # uniform samples over [−T/2, T/2) (the trapezoid rule of a periodic mean)
    times = (np.arange(samples) / samples - 0.5) * period
    states = np.empty((samples, 6))
    s0 = np.concatenate([r0, v0])
    back, ahead = times < 0.0, times >= 0.0
    for sel, end in ((back, times[0]), (ahead, times[-1])):
        # backwards, solve_ivp wants the output times in decreasing order
        order = np.flatnonzero(sel)[::-1] if end < 0.0 else np.flatnonzero(sel)
        sol = solve_ivp(rhs, (0.0, end), s0, method="DOP853", rtol=1e-11, atol=1e-6,
                        t_eval=times[order])  # fmt: skip
        states[order] = sol.y.T
    h = np.cross(states[:, :3], states[:, 3:])
    e = _laplace(states[:, :3], states[:, 3:])
    return np.concatenate([h.mean(axis=0), e.mean(axis=0)])


def run_averaged(
    mission: Mission,
    progress: Progress | None = None,
    context: MissionContext | None = None,
    circular: bool = False,
    cuts: Sequence[TetherCut] = (),
    emitter_failures_days: Sequence[float] = (),
) -> DeorbitResult:
    """Integrate the averaged equations from the initial orbit to the final perigee altitude,
    then on to the hand-over altitude, from where DROMO flies the last revolutions to re-entry
    (:func:`descend_with_dromo`), or to the time limit (module doc); ``circular``: BETsMA's
    circular model (e = 0 at the start). ``cuts``: the tape is cut as each says, in turn
    (:meth:`MissionContext.cut_tether`), and the run goes on with the piece still attached; the
    result's ``cuts`` lists them. ``emitter_failures_days``: a hollow cathode fails on each of
    these days (:meth:`MissionContext.lose_emitter`: with two the tape goes on with one, with
    none left it carries no current); the descent after the hand-over to DROMO (days long)
    keeps the cathodes it has."""
    m = mission
    ctx = context or MissionContext.build(m, window_days=min(m.numerics.max_days, 60.0) + 1.0)
    params = ctx.params._replace(j2=False)
    j2 = bool(m.models.j2)
    y = initial_state(ctx, circular)
    t = ctx.t0
    t_stop = ctx.t0 + m.numerics.max_days * SECONDS_PER_DAY
    max_step = float(m.numerics.step)
    h = min(max_step, SECONDS_PER_DAY)
    tolerance = float(m.numerics.tolerance or DEFAULT_TOLERANCE)
    stops = descent_stops(ctx)
    r_stop = stops[0]
    meter = ProgressMeter(ctx, progress, stop_gap(y, 0.0, False))
    save_every = int(m.numerics.save_every)
    control = AveragedControl(tolerance, max_step, save_every, j2)
    steps = 0
    saved: list[np.ndarray] = []
    notes: list[str] = []
    pending = list(cuts)
    cut_threshold = pending[0].hazard if pending else math.inf
    cut_events: list[dict[str, float]] = []
    failures = sorted(ctx.t0 + d * SECONDS_PER_DAY for d in emitter_failures_days)

    def advance() -> ChunkEnd:
        """One chunk of BS3 steps into ``saved`` (the window covering it first); a drawn cut
        of the tape is made here, and the run goes on."""
        nonlocal t, h, steps, params, cut_threshold
        if t >= t_stop - 1e-6:
            return ChunkEnd(st.TIME, t, stop_gap(y, 0.0, False), mean_inclination(y))
        t_limit = min(t_stop, t + CHUNK_DAYS * SECONDS_PER_DAY, *failures[:1])
        while t_limit + max_step + SECONDS_PER_DAY > ctx.window_end:
            ctx.extend_window(max(t_limit + 60 * SECONDS_PER_DAY, 2.0 * ctx.window_end - ctx.t0))
        env = ctx.env._replace(schedule=ctx.env.schedule._replace(averaged=True))
        rows = np.empty((_row_capacity(save_every), N_ROW))  # rows[:n] are written
        stop = AveragedStops(
            t_limit, ctx.window_end, r_stop, ctx.cut_inclination_rad, cut_threshold
        )
        t, h, status, steps, n = integrate(t, y, h, steps, control, params, env, stop, rows)
        # the state at a stop passed is saved by ``passed``: not again as the next step's start
        first = 1 if n and rows[0, ROW_T] <= last_saved_t(saved) else 0
        saved.append(rows[first:n].copy())
        if status == st.CUT:
            cut_events.append(_cut_the_tape(ctx, pending.pop(0), t, notes))
            cut_threshold = y[N_Y - 1] + pending[0].hazard if pending else math.inf
        while failures and t >= failures[0] - 1e-6:  # a drawn emitter failure, now
            notes.append(ctx.lose_emitter(failures.pop(0)))
        params = ctx.params._replace(j2=False)
        time_up = status == st.CHUNK and t >= t_stop - 1e-6
        return ChunkEnd(st.TIME if time_up else status, t, stop_gap(y, 0.0, False),
                        mean_inclination(y))  # fmt: skip

    def extend_window(t_now: float) -> None:
        ctx.extend_window(max(t_now + 60 * SECONDS_PER_DAY, 2.0 * ctx.window_end - ctx.t0))

    passages: list[Passage] = []

    def passed(k: int) -> None:
        """Stop k reached: its row saved; past the final altitude (k = 0), the descent."""
        nonlocal params, r_stop
        saved.append(final_row(ctx, t, y, h, params, j2))
        if k == 0:
            passages.append(Passage(t - ctx.t0, float(y[N_Y - 1])))
            notes.extend(ctx.begin_descent())
            params = ctx.params._replace(j2=False)
        r_stop = stops[min(k + 1, len(stops) - 1)]

    code = run_to_stops(ctx, meter, advance, extend_window, notes, len(stops), passed)
    if code == st.FINAL_ALTITUDE:
        passed(len(stops) - 1)
    elif code == st.DIVERGED:  # a diverged state has no averaged fields to compute
        notes.append(
            f"failed on day {(t - ctx.t0) / SECONDS_PER_DAY:.2f}: the mean orbit became "
            "unbound or not finite (forces beyond the averaged model)"
        )
    else:
        saved.append(final_row(ctx, t, y, h, params, j2))
    columns = _columns(np.vstack(saved), ctx)
    handover: dict[str, float] = {}
    if code == st.FINAL_ALTITUDE and r_stop > ctx.reentry_radius_m:
        # DROMO flies the last revolutions
        columns, code, handover = _hand_over(ctx, t, y, columns, meter, notes)
    label = st.ENDINGS[code]
    result = finished_result(ctx, columns, label, "circular" if circular else "averaged", notes)
    result.cuts = cut_events
    result.final_altitude = passages[0] if passages else None
    result.handover = handover
    return result


def last_saved_t(saved: list[np.ndarray]) -> float:
    """The time of the last row saved so far [s since J2000] (−∞ before any)."""
    for chunk in reversed(saved):
        if len(chunk):
            return float(chunk[-1, ROW_T])
    return -math.inf


def _cut_the_tape(
    ctx: MissionContext, cut: TetherCut, t: float, notes: list[str]
) -> dict[str, float]:
    """Make a drawn cut at time t (:meth:`MissionContext.cut_tether`): where and what is kept."""
    kept_m = cut.position * ctx.params.length_m
    ctx.cut_tether(kept_m)
    day = (t - ctx.t0) / SECONDS_PER_DAY
    notes.append(
        f"the tape was cut on day {day:.1f}: {kept_m / 1e3:.3f} km stay attached"
        + ("" if ctx.collecting else " (no bare tape left: a natural decay from here)")
    )
    return {"time_days": day, "kept_length_km": kept_m / 1e3}


def _hand_over(
    ctx: MissionContext,
    t: float,
    y: np.ndarray,
    columns: dict[str, np.ndarray],
    meter: ProgressMeter,
    notes: list[str],
) -> tuple[dict[str, np.ndarray], int, dict[str, float]]:
    """DROMO from the mean orbit y at t (its osculating state) to re-entry: the history joined,
    the code that ended the run, and where the hand-over was."""
    handover = {
        "time_days": (t - ctx.t0) / SECONDS_PER_DAY,
        "perigee_altitude_km": float(columns["perigee_altitude_km"][-1]),
    }
    notes.append(
        f"handed over to DROMO on day {handover['time_days']:.2f} at perigee "
        f"{handover['perigee_altitude_km']:.0f} km, to re-entry"
    )
    r, v = osculating_state(ctx, y, math.radians(float(columns["true_anomaly_deg"][-1])))
    tail, code = descend_with_dromo(ctx, t, r, v, float(y[N_Y - 1]), meter, notes)
    return _joined(columns, tail), code, handover


def descent_stops(ctx: MissionContext) -> list[float]:
    """The averaged model's stop radii in turn: the final altitude, then the hand-over to DROMO
    (``numerics.handover_altitude_km``) when it is below; a reboost: its target alone."""
    if ctx.stop_rising:
        return [ctx.stop_radius_m]
    handover = EARTH_RADIUS_M + ctx.mission.numerics.handover_altitude_km * 1e3
    handover = max(handover, ctx.reentry_radius_m)
    if handover < ctx.final_radius_m:
        return [ctx.final_radius_m, handover]
    return [ctx.final_radius_m]


def osculating_state(
    ctx: MissionContext, y: np.ndarray, true_anomaly_rad: float, iterations: int = 4
) -> tuple[np.ndarray, np.ndarray]:
    """The GEI state (r, v) at the true anomaly ν of the mean orbit y = (h, e): with J2, the
    osculating state whose one-orbit mean (:func:`mean_vectors_j2`) is y's, by fixed-point
    iteration on (h, e) (the mean differs from the osculating by J2's short-period terms, up to
    ~10 km in a: at 200 km, a quarter of a density scale height); without J2 the mean orbit
    itself."""
    target = np.array(y[:6], dtype=float)
    guess = target.copy()
    r, v = _state_of(guess, true_anomaly_rad)
    if not ctx.mission.models.j2:
        return r, v
    for _ in range(iterations):
        guess += target - mean_vectors_j2(r, v)
        r, v = _state_of(guess, true_anomaly_rad)
    return r, v


def _state_of(he: np.ndarray, true_anomaly_rad: float) -> tuple[np.ndarray, np.ndarray]:
    """(r, v) at true anomaly ν on the orbit of angular momentum h and Laplace vector e."""
    from baretether.environment.time import elements_to_state

    hv, ev = he[:3], he[3:6]
    hn = float(np.linalg.norm(hv))
    e = float(np.linalg.norm(ev))
    a = hn**2 / (MU_EARTH_M3_S2 * (1.0 - e**2))
    w = hv / hn
    incl = math.acos(max(-1.0, min(1.0, w[2])))
    raan = math.atan2(w[0], -w[1]) % (2.0 * math.pi)
    node = np.array([math.cos(raan), math.sin(raan), 0.0])
    if e > 1e-12:
        p_hat = ev / e
        argp = math.atan2(float(np.cross(node, p_hat) @ w), float(node @ p_hat))
    else:
        argp = 0.0
    return elements_to_state(a, e, incl, raan, argp % (2.0 * math.pi), true_anomaly_rad)


def _joined(columns: dict[str, np.ndarray], tail: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The averaged history followed by DROMO's descent (its first row, the hand-over state,
    dropped): the averaged columns only, NaN where the descent has no such quantity (the mean
    altitude, the averaged fields)."""
    n = len(tail["time_s"]) - 1
    return {
        name: np.concatenate([values, tail[name][1:] if name in tail else np.full(n, np.nan)])
        for name, values in columns.items()
    }


DEFAULT_TOLERANCE = 1e-6
"""The error control's default tolerance (relative on |h|, i.e. half that on a)."""


def _row_capacity(save_every: int) -> int:
    """Rows one chunk may save: one per ``save_every`` steps of at least MIN_STEP_S (the kernel
    stops saving rather than overrun)."""
    return int(CHUNK_DAYS * SECONDS_PER_DAY / MIN_STEP_S) // save_every + 2


def final_row(
    ctx: MissionContext, t: float, y: np.ndarray, h: float, params: pt.ForceParameters, j2: bool
) -> np.ndarray:
    """The history row of the final state (its averaged fields computed here)."""
    env = ctx.env._replace(schedule=ctx.env.schedule._replace(averaged=True))
    fields = np.zeros(N_FIELDS)
    averaged_rates(t, y, params, j2, env, synthesis_workspace(), np.zeros(N_DIAG), fields, True)
    row = np.zeros((1, N_ROW))
    row[0, ROW_T] = t
    row[0, ROW_Y : ROW_Y + N_Y] = y
    row[0, ROW_STEP] = h
    row[0, ROW_DIAG:] = fields
    return row


def _columns(rows: np.ndarray, ctx: MissionContext) -> dict[str, np.ndarray]:
    """Named history columns (mean elements) from the kernel's rows."""
    t = rows[:, ROW_T]
    hv = rows[:, ROW_Y : ROW_Y + 3]
    ev = rows[:, ROW_Y + 3 : ROW_Y + 6]
    hn = np.linalg.norm(hv, axis=1)
    e = np.linalg.norm(ev, axis=1)
    a = hn**2 / (MU_EARTH_M3_S2 * (1.0 - e**2))
    w = hv / hn[:, None]
    incl = np.arccos(np.clip(w[:, 2], -1.0, 1.0))
    raan = np.arctan2(w[:, 0], -w[:, 1]) % (2.0 * math.pi)
    node = np.column_stack([np.cos(raan), np.sin(raan), np.zeros_like(raan)])
    with np.errstate(invalid="ignore", divide="ignore"):
        p_hat = np.where(e[:, None] > 1e-12, ev / e[:, None], node)
    cos_w = np.einsum("ij,ij->i", node, p_hat)
    sin_w = np.einsum("ij,ij->i", np.cross(node, p_hat), w)
    argp = np.arctan2(sin_w, cos_w) % (2.0 * math.pi)
    # the mean anomaly from dM/dt = n (the averaged model has no phase of its own), then ν
    n = np.sqrt(MU_EARTH_M3_S2 / a**3)
    o = ctx.mission.orbit
    M = math.radians(o.true_anomaly_deg) + np.concatenate(
        [[0.0], np.cumsum(0.5 * (n[1:] + n[:-1]) * np.diff(t))]
    )
    nu = _true_anomaly(M, e)
    fields = {name: rows[:, ROW_DIAG + k] for name, k in AVERAGED_COLUMNS}
    cols = {
        "time_s": t - ctx.t0,
        "time_days": (t - ctx.t0) / SECONDS_PER_DAY,
        "semi_major_axis_km": a / 1e3,
        "eccentricity": e,
        "inclination_deg": np.degrees(incl),
        "raan_deg": np.degrees(raan),
        "arg_perigee_deg": np.degrees(argp),
        "true_anomaly_deg": np.degrees(nu) % 360.0,
        "perigee_altitude_km": (a * (1.0 - e) - EARTH_RADIUS_M) / 1e3,
        "mean_altitude_km": (a - EARTH_RADIUS_M) / 1e3,
        "expected_cuts": rows[:, ROW_Y + 6],
        "time_step_s": rows[:, ROW_STEP],
    }
    cols.update(fields)
    return cols


def _true_anomaly(M: np.ndarray, e: np.ndarray) -> np.ndarray:
    """ν from the mean anomaly (Kepler's equation by Newton's method, e < 1)."""
    E = M.copy()
    for _ in range(8):
        E -= (E - e * np.sin(E) - M) / (1.0 - e * np.cos(E))
    return 2.0 * np.arctan2(np.sqrt(1.0 + e) * np.sin(E / 2), np.sqrt(1.0 - e) * np.cos(E / 2))
