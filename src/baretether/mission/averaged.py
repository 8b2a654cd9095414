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
from baretether.mission.chunks import ChunkEnd, run_chunks
from baretether.mission.context import MissionContext
from baretether.mission.cuts import TetherCut
from baretether.mission.diagnostics import AVERAGED_COLUMNS, N_DIAG
from baretether.mission.result import DeorbitResult, Progress, ProgressMeter, finished_result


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
) -> DeorbitResult:
    """Integrate the averaged equations from the initial orbit to the final perigee altitude or
    the time limit (module doc); ``circular``: BETsMA's circular model (e = 0 at the start).
    ``cuts``: the tape is cut as each says, in turn (:meth:`MissionContext.cut_tether`), and the
    run goes on with the piece still attached; the result's ``cuts`` lists them."""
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
    r_stop = ctx.final_radius_m
    meter = ProgressMeter(ctx, progress, stop_gap(y, 0.0, False))
    save_every = int(m.numerics.save_every)
    control = AveragedControl(tolerance, max_step, save_every, j2)
    steps = 0
    saved: list[np.ndarray] = []
    notes: list[str] = []
    pending = list(cuts)
    cut_threshold = pending[0].hazard if pending else math.inf
    cut_events: list[dict[str, float]] = []

    def advance() -> ChunkEnd:
        """One chunk of BS3 steps into ``saved`` (the window covering it first); a drawn cut
        of the tape is made here, and the run goes on."""
        nonlocal t, h, steps, params, cut_threshold
        if t >= t_stop - 1e-6:
            return ChunkEnd(st.TIME, t, stop_gap(y, 0.0, False), mean_inclination(y))
        t_limit = min(t_stop, t + CHUNK_DAYS * SECONDS_PER_DAY)
        while t_limit + max_step + SECONDS_PER_DAY > ctx.window_end:
            ctx.extend_window(max(t_limit + 60 * SECONDS_PER_DAY, 2.0 * ctx.window_end - ctx.t0))
        env = ctx.env._replace(schedule=ctx.env.schedule._replace(averaged=True))
        rows = np.empty((_row_capacity(save_every), N_ROW))  # rows[:n] are written
        stop = AveragedStops(
            t_limit, ctx.window_end, r_stop, ctx.cut_inclination_rad, cut_threshold
        )
        t, h, status, steps, n = integrate(t, y, h, steps, control, params, env, stop, rows)
        saved.append(rows[:n].copy())
        if status == st.DIVERGED:
            notes.append(
                f"failed on day {(t - ctx.t0) / SECONDS_PER_DAY:.2f}: the mean orbit became "
                "unbound or not finite (forces beyond the averaged model)"
            )
        elif status == st.CUT:
            cut = pending.pop(0)
            kept_m = cut.position * ctx.params.length_m
            ctx.cut_tether(kept_m)
            params = ctx.params._replace(j2=False)
            cut_events.append(
                {"time_days": (t - ctx.t0) / SECONDS_PER_DAY, "kept_length_km": kept_m / 1e3}
            )
            notes.append(
                f"the tape was cut on day {(t - ctx.t0) / SECONDS_PER_DAY:.1f}: "
                f"{kept_m / 1e3:.3f} km stay attached"
                + ("" if ctx.collecting else " (no bare tape left: a natural decay from here)")
            )
            cut_threshold = y[N_Y - 1] + pending[0].hazard if pending else math.inf
        elif status == st.CHUNK and t >= t_stop - 1e-6:
            status = st.TIME
        return ChunkEnd(status, t, stop_gap(y, 0.0, False), mean_inclination(y))

    def extend_window(t_now: float) -> None:
        ctx.extend_window(max(t_now + 60 * SECONDS_PER_DAY, 2.0 * ctx.window_end - ctx.t0))

    label = st.ENDINGS[run_chunks(ctx, meter, advance, extend_window, notes)]
    if label != "failed":  # a diverged state has no averaged fields to compute
        saved.append(final_row(ctx, t, y, h, params, j2))
    columns = _columns(np.vstack(saved), ctx)
    result = finished_result(ctx, columns, label, "circular" if circular else "averaged", notes)
    result.cuts = cut_events
    return result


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
        "cut_probability": rows[:, ROW_Y + 6],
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
