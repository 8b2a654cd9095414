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

Node rows are cached on disk (keyed by everything they depend on), so a second run is fast.
"""

from __future__ import annotations

import hashlib
import json
import math

import numpy as np
from numba import njit

from baretether.cache import cached_arrays
from baretether.config import Mission, mission_to_dict
from baretether.constants import EARTH_RADIUS_M, J2_EARTH, MU_EARTH_M3_S2, SECONDS_PER_DAY
from baretether.mission import perturbations as pt
from baretether.mission.context import MissionContext
from baretether.mission.deorbit import DeorbitResult, Progress
from baretether.physics.survival import cut_rate_kernel

N_PHASE = 24
N_ROTATION = 12
DATE_STEP_DAYS = 5.0
ALTITUDE_STEP_M = 10e3
CACHE_VERSION = "circular-2"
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
)


def _raan_rate(mission: Mission) -> float:
    """Secular dΩ/dt of J2 (manual eq. 67) for the initial circular orbit, or 0 without J2."""
    if not mission.models.j2:
        return 0.0
    a = EARTH_RADIUS_M + mission.orbit.initial_altitude_km * 1e3
    n = math.sqrt(MU_EARTH_M3_S2 / a**3)
    return -1.5 * J2_EARTH * (EARTH_RADIUS_M / a) ** 2 * n * math.cos(mission.orbit.inclination_rad)


def _node_key(mission: Mission) -> str:
    data = mission_to_dict(mission)
    data.pop("numerics", None)
    data.pop("optimization", None)
    text = json.dumps(data, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def orbit_day_samples(
    ctx: MissionContext, t_node: float, altitude_m: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(times, r, v) of the averaging samples at one altitude: N_PHASE points around the
    circular orbit × N_ROTATION times across the day starting at ``t_node`` (module doc)."""
    m = ctx.mission
    raan = math.radians(m.orbit.raan_deg) + _raan_rate(m) * (t_node - ctx.t0)
    i = m.orbit.inclination_rad
    u = np.linspace(0.0, 2.0 * math.pi, N_PHASE, endpoint=False)
    hours = np.arange(N_ROTATION) * (86400.0 / N_ROTATION)
    cO, sO, ci, si = math.cos(raan), math.sin(raan), math.cos(i), math.sin(i)
    p_hat = np.array([cO, sO, 0.0])  # ascending node
    q_hat = np.array([-sO * ci, cO * ci, si])  # 90° ahead in the orbit plane
    ts = np.repeat(t_node + hours, N_PHASE)
    uu = np.tile(u, N_ROTATION)
    a = EARTH_RADIUS_M + altitude_m
    speed = math.sqrt(MU_EARTH_M3_S2 / a)
    rs = a * (np.cos(uu)[:, None] * p_hat + np.sin(uu)[:, None] * q_hat)
    vs = speed * (-np.sin(uu)[:, None] * p_hat + np.cos(uu)[:, None] * q_hat)
    return ts, np.ascontiguousarray(rs), np.ascontiguousarray(vs)


def node_rows(ctx: MissionContext, t_node: float, altitudes_m: np.ndarray) -> np.ndarray:
    """Averaged rates and diagnostics at each altitude for the day starting at ``t_node``:
    array (len(altitudes), len(NODE_FIELDS))."""
    params = ctx.params.copy()
    params[pt.P_J2] = 0.0
    out = np.empty((altitudes_m.size, len(NODE_FIELDS)))
    n = N_PHASE * N_ROTATION
    acc = np.empty((n, 3))
    diag = np.empty((n, pt.N_DIAG))
    for k, h in enumerate(altitudes_m):
        a = EARTH_RADIUS_M + h
        ts, rs, vs = orbit_day_samples(ctx, t_node, h)
        pt.evaluate_batch(ts, rs, vs, params, ctx.env, acc, diag)
        power = np.einsum("ij,ij->i", acc, vs)
        flows = np.abs(diag[:, pt.D_IAV]) > 0
        finite_lstar = np.where(np.isfinite(diag[:, pt.D_LSTAR]), diag[:, pt.D_LSTAR], np.nan)
        out[k] = [
            float(np.mean(2.0 * a * a * power / MU_EARTH_M3_S2)),
            float(np.mean(np.abs(diag[:, pt.D_IAV]))),
            float(np.max(diag[:, pt.D_IMAX])),
            float(np.max(diag[:, pt.D_VMAX])),
            float(np.mean(diag[:, pt.D_IAV_NORM])),
            float(np.mean(diag[:, pt.D_NE])),
            float(np.mean(diag[:, pt.D_EM])),
            float(np.nanmean(finite_lstar)) if np.any(np.isfinite(finite_lstar)) else math.inf,
            float(np.mean(diag[flows, pt.D_FE])) if np.any(flows) else 0.5,
            float(np.mean(diag[:, pt.D_RHO])),
            float(np.mean(diag[:, pt.D_G])),
            float(np.mean(flows)),
            float(np.mean(diag[:, pt.D_LAB])),
            float(np.mean(np.linalg.norm(diag[:, pt.D_BX : pt.D_BZ + 1], axis=1))),
        ]
    return out


def run_circular(
    mission: Mission, progress: Progress | None = None, context: MissionContext | None = None
) -> DeorbitResult:
    """Integrate dH/dt = G_av(H, t) from the initial to the final altitude (module doc)."""
    m = mission
    ctx = context or MissionContext.build(m, window_days=min(m.numerics.max_days, 60.0) + 1.0)
    h0 = m.orbit.initial_altitude_km * 1e3
    hf = m.orbit.final_altitude_m
    altitudes = np.arange(hf - 2 * ALTITUDE_STEP_M, h0 + 2 * ALTITUDE_STEP_M, ALTITUDE_STEP_M)
    key = _node_key(m)
    nodes: list[np.ndarray] = []

    def node(k: int) -> np.ndarray:
        while len(nodes) <= k:
            j = len(nodes)
            t_node = ctx.t0 + j * DATE_STEP_DAYS * SECONDS_PER_DAY
            if t_node + SECONDS_PER_DAY > ctx.window_end:
                ctx.extend_window(ctx.t0 + 2.0 * (ctx.window_end - ctx.t0))
            inputs = {
                "version": CACHE_VERSION,
                "mission": key,
                "node": j,
                "altitudes": [float(altitudes[0]), float(altitudes[-1]), altitudes.size],
            }
            rows = cached_arrays(
                "circular",
                inputs,
                lambda t_node=t_node: {"rows": node_rows(ctx, t_node, altitudes)},
            )
            nodes.append(rows["rows"])
        return nodes[k]

    dt = m.numerics.step
    t = ctx.t0
    y = np.array([h0, 0.0])
    t_stop = ctx.t0 + m.numerics.max_days * SECONDS_PER_DAY
    node_dt = DATE_STEP_DAYS * SECONDS_PER_DAY
    saved: list[np.ndarray] = [np.array([[t, y[0], y[1]]])]
    status = "time-limit"
    steps = 0
    try:
        while t < t_stop:
            # date nodes covering the next 30 days (computed, or read from the cache, on demand)
            k_last = int((t - ctx.t0) // node_dt) + 7
            node(k_last)
            table = np.ascontiguousarray(np.stack(nodes[: k_last + 1]))
            cut_alts, cut_years, cut_log = ctx.env[12:15]
            t_limit = min(t_stop, ctx.t0 + (k_last - 1) * node_dt)
            rows = np.zeros((int((t_limit - t) / dt) // m.numerics.save_every + 3, 3))
            t, code, steps, n = _integrate(
                t,
                y,
                dt,
                t_limit,
                hf,
                table,
                ctx.t0,
                node_dt,
                altitudes,
                cut_alts,
                cut_years,
                cut_log,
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
    except KeyboardInterrupt:
        status = "interrupted"
    history = np.vstack(saved)
    if history[-1, 0] != t:
        history = np.vstack([history, [[t, y[0], y[1]]]])

    def field_at(times: np.ndarray, heights: np.ndarray, column: int) -> np.ndarray:
        x = (times - ctx.t0) / node_dt
        k = np.floor(x).astype(int)
        w = x - k
        out = np.empty(times.size)
        for j in np.unique(k):
            sel = k == j
            low = np.interp(heights[sel], altitudes, node(j)[:, column])
            high = np.interp(heights[sel], altitudes, node(j + 1)[:, column])
            out[sel] = (1.0 - w[sel]) * low + w[sel] * high
        return out

    return DeorbitResult(_columns(history[:, 0], history[:, 1:], ctx, field_at), status, "circular")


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
    """RK4 in time until H ≤ H_f (code 1, crossing interpolated in the last step) or
    t ≥ t_limit (code 0); y updated in place, rows (t, H, N_c) every ``save_every`` steps."""
    n = 0
    while t < t_limit - 1e-9:
        h = min(dt, t_limit - t)
        k1 = _rates(
            t, y, table, t0, node_dt, altitudes, cut_alts, cut_years, cut_log, year0, length
        )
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
        if steps % save_every == 0 and n < rows.shape[0]:
            rows[n, 0], rows[n, 1], rows[n, 2] = t, y[0], y[1]
            n += 1
    return t, 0, steps, n


def _columns(t: np.ndarray, y: np.ndarray, ctx: MissionContext, field_at) -> dict[str, np.ndarray]:
    m = ctx.mission
    h = y[:, 0]
    a = EARTH_RADIUS_M + h
    # argument of latitude from dν/dt = √(μ/r³) (manual eq. 17), trapezoid rule
    n = np.sqrt(MU_EARTH_M3_S2 / a**3)
    u = math.radians(m.orbit.arg_perigee_deg + m.orbit.true_anomaly_deg) + np.concatenate(
        [[0.0], np.cumsum(0.5 * (n[1:] + n[:-1]) * np.diff(t))]
    )
    fields = {name: field_at(t, h, j) for j, name in enumerate(NODE_FIELDS)}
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
