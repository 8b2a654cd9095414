"""The circular deorbiting model (manual §0.4.1.3): dH/dt from orbit- and day-averaged rates.

For a quasi-circular orbit of radius r = R_E + H, the orbital energy −μ/2r changes at the rate
a·v of the perturbing acceleration, so dr/dt = 2 r² (a·v)/μ; with the Lorentz force alone this is
the manual's eq. 16, −2 L σ w h E_m² i_av r²/(μ M_S). We tabulate the average

    G_av(H, t_k) = ⟨ 2 r² a·v / μ ⟩   over the argument of latitude u ∈ [0, 2π)  (24 points)
                                      and over one day of Earth rotation  (12 UT samples)

on altitude nodes every 10 km and date nodes every 5 days, with the orbit plane's RAAN at t_k
(carried by the J2 secular drift when J2 is on). Why both averages: E_m and n_e depend on where
the orbit is over the rotating Earth (the tilted, offset geomagnetic field; the ionosphere's
local-time and geographic structure), so an average over the orbit alone would depend on the
longitude where the run happens to start; a day of Earth rotation under the (nearly fixed) orbit
plane removes that, while the date nodes keep the slow changes (season, solar local time of the
orbit plane as the node precesses, secular variation). Then dH/dt = G_av(H, t), interpolated
linearly in H and t, is integrated with RK4 in time (``numerics.step`` seconds), and the cut
probability N_c = ∫ L ṅ_c(H, i₀, t) dt alongside. Eccentricity is taken as zero and the
inclination as constant (the manual's assumptions). Air drag enters the average when enabled;
J2 does not (its a·v averages to zero).

Node rows are computed lazily, only at the altitudes the integration is about to cross (a few
per date node: the decay is slow against 5 days), so a 25-year run costs a few thousand rows,
not the whole (date × altitude) table; they are not cached on disk, since every mission (mass,
epoch, solar scale) has its own.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from baretether.config import Mission
from baretether.constants import EARTH_RADIUS_M, J2_EARTH, MU_EARTH_M3_S2, SECONDS_PER_DAY
from baretether.environment.sun import in_sunlight
from baretether.mission import perturbations as pt
from baretether.mission.context import MissionContext, emitter_schedule
from baretether.mission.result import DeorbitResult, Progress, finished_result
from baretether.physics.survival import cut_rate_kernel

N_PHASE = 24
N_ROTATION = 12
DATE_STEP_DAYS = 5.0
ALTITUDE_STEP_M = 10e3
MAX_STEP_DROP_M = 1e3
"""The most one step of the circular model may lower the orbit: the density's scale height is
≥ 20 km above 150 km, so RK4 follows the decay to well below 0.1 % per step."""
NODES_PER_CHUNK = 6
"""Date nodes (30 days) integrated between two returns to Python."""
# averaged diagnostics kept per node (means, except the maxima of I_max and V_max)
NODE_FIELDS = (
    "dH_dt_m_s",
    "I_av_A",
    "I_max_A",
    "V_max_V",
    "i_av",
    "n_e_m3",
    "E_m_V_m",
    "L_star_m",
    "f_e",
    "air_density_kg_m3",
    "oml_efficiency",
    "current_fraction",
    "anodic_length_m",
    "B_nT",
    "emitter_current_A",
    "supply_power_W",
    "harvested_power_W",
    "sunlit",
    "emitter_on",
    "tape_temperature_K",
    "emitted_fraction",
)


def _raan_rate(mission: Mission) -> float:
    """Secular dΩ/dt of J2 (manual eq. 67) for the initial circular orbit, or 0 without J2."""
    if not mission.models.j2:
        return 0.0
    a = EARTH_RADIUS_M + mission.orbit.initial_altitude_km * 1e3
    n = math.sqrt(MU_EARTH_M3_S2 / a**3)
    return -1.5 * J2_EARTH * (EARTH_RADIUS_M / a) ** 2 * n * math.cos(mission.orbit.inclination_rad)


def _node_plane(ctx: MissionContext, t_node: float) -> tuple[float, float]:
    """(RAAN, inclination) of the orbit plane at ``t_node`` (RAAN carried by the J2 drift)."""
    m = ctx.mission
    raan = math.radians(m.orbit.raan_deg) + _raan_rate(m) * (t_node - ctx.t0)
    return raan, m.orbit.inclination_rad


@njit(cache=True)
def _plane_vectors(raan: float, incl: float) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors to the ascending node and 90° ahead of it in the orbit plane (GEI)."""
    cO, sO, ci, si = math.cos(raan), math.sin(raan), math.cos(incl), math.sin(incl)
    return np.array([cO, sO, 0.0]), np.array([-sO * ci, cO * ci, si])


@njit(cache=True)
def _sample(
    j: int,
    q: int,
    t_node: float,
    a: float,
    p_hat: np.ndarray,
    q_hat: np.ndarray,
    r: np.ndarray,
    v: np.ndarray,
) -> float:
    """Averaging sample (rotation j, phase q): fills r, v on the circular orbit of radius a and
    returns its time."""
    speed = math.sqrt(MU_EARTH_M3_S2 / a)
    u = 2.0 * math.pi * q / N_PHASE
    cu, su = math.cos(u), math.sin(u)
    for c in range(3):
        r[c] = a * (cu * p_hat[c] + su * q_hat[c])
        v[c] = speed * (-su * p_hat[c] + cu * q_hat[c])
    return t_node + j * (86400.0 / N_ROTATION)


@njit(cache=True)
def _day_samples(t_node, a, raan, incl, ts, rs, vs) -> None:
    p_hat, q_hat = _plane_vectors(raan, incl)
    for j in range(N_ROTATION):
        for q in range(N_PHASE):
            k = j * N_PHASE + q
            ts[k] = _sample(j, q, t_node, a, p_hat, q_hat, rs[k], vs[k])


def orbit_day_samples(
    ctx: MissionContext, t_node: float, altitude_m: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(times, r, v) of the averaging samples at one altitude: N_PHASE points around the
    circular orbit × N_ROTATION times across the day starting at ``t_node`` (module doc)."""
    n = N_PHASE * N_ROTATION
    ts, rs, vs = np.empty(n), np.empty((n, 3)), np.empty((n, 3))
    _day_samples(t_node, EARTH_RADIUS_M + altitude_m, *_node_plane(ctx, t_node), ts, rs, vs)
    return ts, rs, vs


def node_rows(ctx: MissionContext, t_node: float, altitudes_m: np.ndarray) -> np.ndarray:
    """Averaged rates and diagnostics at each altitude for the day starting at ``t_node``:
    array (len(altitudes), len(NODE_FIELDS)) (the samples of :func:`orbit_day_samples`)."""
    params = ctx.params.copy()
    params[pt.P_J2] = 0.0
    raan, incl = _node_plane(ctx, t_node)
    out = np.empty((altitudes_m.size, len(NODE_FIELDS)))
    altitudes = np.ascontiguousarray(altitudes_m, dtype=float)
    # the duty cycle enters as its fraction: the samples would alias with its period
    env = ctx.env._replace(schedule=emitter_schedule(ctx.mission, averaged=True))
    _node_averages(t_node, altitudes, raan, incl, params, env, out)
    return out


@njit(cache=True)
def _node_averages(t_node, altitudes, raan, incl, params, env, out) -> None:
    """The means (maxima for I_max, V_max) of NODE_FIELDS over N_PHASE points of the circular
    orbit × N_ROTATION times of the day, at each altitude (module doc)."""
    p_hat, q_hat = _plane_vectors(raan, incl)
    work = np.zeros((4, 14, 14))
    diag = np.zeros(pt.N_DIAG)
    r = np.empty(3)
    v = np.empty(3)
    n = N_PHASE * N_ROTATION
    for k in range(altitudes.size):
        a = EARTH_RADIUS_M + altitudes[k]
        sums = np.zeros(len(NODE_FIELDS))
        i_max = 0.0
        v_max = 0.0
        n_flow = 0
        flow_time = 0.0
        fe_sum = 0.0
        n_lstar = 0
        lstar_sum = 0.0
        for j in range(N_ROTATION):
            for q in range(N_PHASE):
                t = _sample(j, q, t_node, a, p_hat, q_hat, r, v)
                acc = pt.evaluate(t, r, v, params, work, env, diag)
                power = acc[0] * v[0] + acc[1] * v[1] + acc[2] * v[2]
                sums[0] += 2.0 * a * a * power / MU_EARTH_M3_S2
                sums[1] += abs(diag[pt.D_IAV])
                i_max = max(i_max, diag[pt.D_IMAX])
                v_max = max(v_max, diag[pt.D_VMAX])
                sums[4] += diag[pt.D_IAV_NORM]
                sums[5] += diag[pt.D_NE]
                sums[6] += diag[pt.D_EM]
                if math.isfinite(diag[pt.D_LSTAR]):
                    lstar_sum += diag[pt.D_LSTAR]
                    n_lstar += 1
                if diag[pt.D_IAV] != 0.0:
                    n_flow += 1
                    flow_time += diag[pt.D_EMITTER_ON]  # the averaged duty cycle's share
                    fe_sum += diag[pt.D_FE]
                sums[9] += diag[pt.D_RHO]
                sums[10] += diag[pt.D_G]
                sums[12] += diag[pt.D_LAB]
                sums[13] += math.sqrt(diag[pt.D_BX] ** 2 + diag[pt.D_BY] ** 2 + diag[pt.D_BZ] ** 2)
                sums[14] += diag[pt.D_EMITTER]
                sums[15] += diag[pt.D_SUPPLY]
                sums[16] += diag[pt.D_HARVEST]
                sums[17] += 1.0 if in_sunlight(r, t) else 0.0  # evaluate may skip the Sun
                sums[18] += diag[pt.D_EMITTER_ON]
                sums[19] += diag[pt.D_TAPE_T]
                sums[20] += diag[pt.D_EMITTED]
        for f in range(len(NODE_FIELDS)):
            out[k, f] = sums[f] / n
        out[k, 2] = i_max
        out[k, 3] = v_max
        out[k, 7] = lstar_sum / n_lstar if n_lstar > 0 else math.inf
        out[k, 8] = fe_sum / n_flow if n_flow > 0 else 0.5
        out[k, 11] = flow_time / n


class _NodeTable:
    """G_av rows on (date node, altitude), computed on demand (module doc)."""

    def __init__(self, ctx: MissionContext, altitudes: np.ndarray, n_nodes: int) -> None:
        self.ctx = ctx
        self.altitudes = altitudes
        self.values = np.full((n_nodes, altitudes.size, len(NODE_FIELDS)), np.nan)
        self.done = np.zeros((n_nodes, altitudes.size), dtype=bool)

    def ensure(self, k0: int, k1: int, i0: int, i1: int) -> None:
        """Rows of nodes k0..k1 at altitude indices i0..i1 (clamped to the table)."""
        ctx = self.ctx
        i0, i1 = max(i0, 0), min(i1, self.altitudes.size - 1)
        for k in range(max(k0, 0), min(k1, self.values.shape[0] - 1) + 1):
            missing = np.flatnonzero(~self.done[k, i0 : i1 + 1]) + i0
            if missing.size == 0:
                continue
            t_node = ctx.t0 + k * DATE_STEP_DAYS * SECONDS_PER_DAY
            if t_node + SECONDS_PER_DAY > ctx.window_end:
                ctx.extend_window(max(t_node + 30 * SECONDS_PER_DAY, 2.0 * ctx.window_end - ctx.t0))
            self.values[k, missing] = node_rows(ctx, t_node, self.altitudes[missing])
            self.done[k, missing] = True

    def index(self, height_m: float) -> int:
        """The altitude index just below ``height_m``."""
        return int(np.searchsorted(self.altitudes, height_m) - 1)


def run_circular(
    mission: Mission, progress: Progress | None = None, context: MissionContext | None = None
) -> DeorbitResult:
    """Integrate dH/dt = G_av(H, t) from the initial to the final altitude (module doc)."""
    m = mission
    ctx = context or MissionContext.build(m, window_days=min(m.numerics.max_days, 60.0) + 1.0)
    h0 = m.orbit.initial_altitude_km * 1e3
    hf = m.orbit.final_altitude_m
    altitudes = np.arange(hf - 2 * ALTITUDE_STEP_M, h0 + 2 * ALTITUDE_STEP_M, ALTITUDE_STEP_M)
    node_dt = DATE_STEP_DAYS * SECONDS_PER_DAY
    n_nodes = int(math.ceil(m.numerics.max_days / DATE_STEP_DAYS)) + NODES_PER_CHUNK + 3
    nodes = _NodeTable(ctx, altitudes, n_nodes)
    dt = m.numerics.step
    t = ctx.t0
    y = np.array([h0, 0.0])
    t_stop = ctx.t0 + m.numerics.max_days * SECONDS_PER_DAY
    saved: list[np.ndarray] = [np.array([[t, y[0], y[1]]])]
    status = "time-limit"
    steps = 0
    drop_m = 1e3  # how far below H rows are prepared: twice the last chunk's fall, at least 1 km
    try:
        while t < t_stop:
            h_start = y[0]
            k = int((t - ctx.t0) // node_dt)
            k_last = k + NODES_PER_CHUNK + 1
            i_top = nodes.index(y[0]) + 1
            i_floor = max(nodes.index(y[0] - drop_m), 0)
            nodes.ensure(k, k_last, i_floor, i_top)
            h_floor = altitudes[i_floor] if i_floor > 0 else -math.inf
            env = ctx.env
            t_limit = min(t_stop, ctx.t0 + (k_last - 1) * node_dt)
            rows = np.zeros((int((t_limit - t) / dt) // m.numerics.save_every + 3, 3))
            t, code, steps, n = _integrate(
                t,
                y,
                dt,
                t_limit,
                hf,
                h_floor,
                nodes.values,
                ctx.t0,
                node_dt,
                altitudes,
                env.cut_alts,
                env.cut_years,
                env.cut_log,
                float(ctx.params[pt.P_YEAR0]),
                m.tether.length_m,
                m.numerics.save_every,
                steps,
                rows,
            )
            saved.append(rows[:n])
            if progress:
                progress((t - ctx.t0) / SECONDS_PER_DAY)
            if code == 1:
                status = "final-altitude"
                break
            if code == 2:  # about to leave the prepared rows: prepare deeper
                drop_m = 2.0 * drop_m + ALTITUDE_STEP_M
            else:
                drop_m = max(2.0 * (h_start - y[0]), 1e3)
    except KeyboardInterrupt:
        status = "interrupted"
    history = np.vstack(saved)
    if history[-1, 0] != t:
        history = np.vstack([history, [[t, y[0], y[1]]]])

    def fields_at(times: np.ndarray, heights: np.ndarray) -> np.ndarray:
        """All NODE_FIELDS at the history's (t, H), bilinear in (node, altitude)."""
        x = (times - ctx.t0) / node_dt
        k = np.minimum(np.floor(x).astype(int), n_nodes - 2)
        w = (x - k)[:, None]
        i = np.clip(np.searchsorted(altitudes, heights) - 1, 0, altitudes.size - 2)
        for j in np.unique(k):
            sel = heights[k == j]
            nodes.ensure(j, j + 1, nodes.index(float(sel.min())), nodes.index(float(sel.max())) + 1)
        wa = ((heights - altitudes[i]) / (altitudes[i + 1] - altitudes[i]))[:, None]
        v = nodes.values

        def at(node: np.ndarray) -> np.ndarray:
            return (1.0 - wa) * v[node, i] + wa * v[node, i + 1]

        return (1.0 - w) * at(k) + w * at(k + 1)

    columns = _columns(history[:, 0], history[:, 1:], ctx, fields_at)
    return finished_result(ctx, columns, status, "circular")


@njit(cache=True)
def _rates(t, y, table, t0, node_dt, altitudes, cut_alts, cut_years, cut_log, year0, length):
    """(dH/dt, dN_c/dt): G_av interpolated in (t, H), and L ṅ_c(H, year)."""
    x = (t - t0) / node_dt
    k = min(int(math.floor(x)), table.shape[0] - 2)
    w = x - k
    h = y[0]
    low = np.interp(h, altitudes, table[k, :, 0])
    high = np.interp(h, altitudes, table[k + 1, :, 0])
    year = year0 + (t - t0) / (365.25 * 86400.0)
    out = np.empty(2)
    out[0] = (1.0 - w) * low + w * high
    out[1] = length * cut_rate_kernel(cut_alts, cut_years, cut_log, h, year) / (365.25 * 86400.0)
    return out


@njit(cache=True)
def _integrate(
    t,
    y,
    dt,
    t_limit,
    hf,
    h_floor,
    table,
    t0,
    node_dt,
    altitudes,
    cut_alts,
    cut_years,
    cut_log,
    year0,
    length,
    save_every,
    steps,
    rows,
):
    """RK4 in time until H ≤ H_f (code 1, crossing interpolated in the last step),
    t ≥ t_limit (code 0) or H < h_floor, below the rows prepared (code 2); y updated in place,
    rows (t, H, N_c) every ``save_every`` steps of ``dt`` (by time).

    The step is ``dt`` or shorter, so that no step falls more than :data:`MAX_STEP_DROP_M`: a
    fixed hour would cross a fast low-altitude decay in one step (issue 18, defect 3: 150 →
    100 km with drag in 76 s at a 1 h step, against DROMO's 1500 s)."""
    n = 0
    save_dt = dt * save_every
    saved_k = math.floor((t - t0) / save_dt + 1e-9)  # rows at t₀ + k save_dt, whatever the chunks
    while t < t_limit - 1e-9:
        k1 = _rates(
            t, y, table, t0, node_dt, altitudes, cut_alts, cut_years, cut_log, year0, length
        )
        h = min(dt, t_limit - t)
        if k1[0] < 0.0:
            h = min(h, MAX_STEP_DROP_M / -k1[0])
        if y[0] + 2.0 * h * min(k1[0], 0.0) < h_floor:  # the stages would leave the rows
            return t, 2, steps, n
        y2 = y + h / 2 * k1
        k2 = _rates(
            t + h / 2,
            y2,
            table,
            t0,
            node_dt,
            altitudes,
            cut_alts,
            cut_years,
            cut_log,
            year0,
            length,
        )
        y3 = y + h / 2 * k2
        k3 = _rates(
            t + h / 2,
            y3,
            table,
            t0,
            node_dt,
            altitudes,
            cut_alts,
            cut_years,
            cut_log,
            year0,
            length,
        )
        y4 = y + h * k3
        k4 = _rates(
            t + h, y4, table, t0, node_dt, altitudes, cut_alts, cut_years, cut_log, year0, length
        )
        y_new = y + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        steps += 1
        if y_new[0] <= hf:
            frac = (y[0] - hf) / (y[0] - y_new[0])
            t = t + frac * h
            y[:] = y + frac * (y_new - y)
            rows[n, 0], rows[n, 1], rows[n, 2] = t, y[0], y[1]
            return t, 1, steps, n + 1
        t += h
        y[:] = y_new
        k_now = math.floor((t - t0) / save_dt + 1e-9)
        if k_now > saved_k and n < rows.shape[0]:
            rows[n, 0], rows[n, 1], rows[n, 2] = t, y[0], y[1]
            n += 1
            saved_k = k_now
    return t, 0, steps, n


def _columns(t: np.ndarray, y: np.ndarray, ctx: MissionContext, fields_at) -> dict[str, np.ndarray]:
    m = ctx.mission
    h = y[:, 0]
    a = EARTH_RADIUS_M + h
    # argument of latitude from dν/dt = √(μ/r³) (manual eq. 17), trapezoid rule
    n = np.sqrt(MU_EARTH_M3_S2 / a**3)
    u = math.radians(m.orbit.arg_perigee_deg + m.orbit.true_anomaly_deg) + np.concatenate(
        [[0.0], np.cumsum(0.5 * (n[1:] + n[:-1]) * np.diff(t))]
    )
    values = fields_at(t, h)
    fields = {name: values[:, j] for j, name in enumerate(NODE_FIELDS)}
    cols = {
        "time_s": t - ctx.t0,
        "time_days": (t - ctx.t0) / SECONDS_PER_DAY,
        "semi_major_axis_km": a / 1e3,
        "eccentricity": np.zeros_like(h),
        "inclination_deg": np.full_like(h, m.orbit.inclination_deg),
        "raan_deg": (m.orbit.raan_deg + np.degrees(_raan_rate(m) * (t - ctx.t0))) % 360.0,
        "arg_perigee_deg": np.zeros_like(h),
        "true_anomaly_deg": np.degrees(u) % 360.0,
        "perigee_altitude_km": h / 1e3,
        "altitude_km": h / 1e3,
        "cut_probability": y[:, 1],
        "time_step_s": np.full_like(h, m.numerics.step),
        "dr_dt_m_s": fields.pop("dH_dt_m_s"),
    }
    cols.update(fields)
    return cols
