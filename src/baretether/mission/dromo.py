"""DROMO: the perturbed two-body problem in DROMO variables, integrated in σ (numba).

Peláez, Hedo & Rodríguez de Andrés, Celest. Mech. Dyn. Astron. 97 (2007); Urrutxua,
Sanjurjo-Rivo & Peláez, CMDA 124 (2016); BETsMA manual eqs. 20–29; physics-notes §4.

Units: lengths in L_c = |r₀|, velocities in V_c = √(μ/L_c), time τ = ω_c t with ω_c = V_c/L_c,
accelerations in μ/L_c². State y = (τ, ζ₁, ζ₂, ζ₃, η₁, η₂, η₃, η₄, N_c) against σ:

    dτ/dσ = 1/(ζ₃³ s²),  s = 1 + ζ₁ cos σ + ζ₂ sin σ,  ã = a/(s³ ζ₃⁴)
    dζ₁/dσ = s ã_x sin σ + ã_y (ζ₁ + (1 + s) cos σ)
    dζ₂/dσ = −s ã_x cos σ + ã_y (ζ₂ + (1 + s) sin σ)
    dζ₃/dσ = −ζ₃ ã_y
    dη₁/dσ = ½ ã_z (η₄ cos σ − η₃ sin σ),   dη₂/dσ = ½ ã_z (η₃ cos σ + η₄ sin σ)
    dη₃/dσ = −½ ã_z (η₂ cos σ − η₁ sin σ),  dη₄/dσ = −½ ã_z (η₁ cos σ + η₂ sin σ)

with (x, y, z) the radial, transverse and normal directions. η is the (Hamilton, scalar-last)
quaternion of the ideal frame [u₁ u₂ k] (these η equations are q̇ = ½ q ⊗ (ã_z r̂ in the ideal
frame), which fixes the convention). Back to Cartesian: r = 1/(ζ₃² s), r̂ = cos σ u₁ + sin σ u₂,
v = ζ₃(ζ₁ sin σ − ζ₂ cos σ) r̂ + ζ₃ s ĵ, ĵ = −sin σ u₁ + cos σ u₂. N_c, the accumulated cut
probability, rides along: dN_c/dσ = L ṅ_c dt/dσ.

Integrators: fixed-step RK4 in σ (BETsMA's, ``step`` = Δσ) and adaptive Dormand–Prince 5(4) with
a mixed tolerance (absolute = relative = ``tolerance``) on the DROMO elements.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from baretether.constants import MU_EARTH_M3_S2, SECONDS_PER_YEAR
from baretether.environment.magnetic import synthesis_workspace
from baretether.jit import njit
from baretether.mission.diagnostics import DIAG, N_DIAG
from baretether.mission.perturbations import (
    ForceParameters,
    KernelEnvironment,
    evaluate,
)
from baretether.numerics import rk, roots

N_STATE = 9
HIST_T, HIST_SIGMA, HIST_R, HIST_V, HIST_NC, HIST_STEP, HIST_DIAG = 0, 1, 2, 5, 8, 9, 10
N_HIST = HIST_DIAG + N_DIAG
(
    STATUS_CHUNK,
    STATUS_FINAL_ALTITUDE,
    STATUS_TIME,
    STATUS_INCLINATION,
    STATUS_WINDOW,
    STATUS_TARGET_ALTITUDE,
) = range(6)


@njit(cache=True)
def frame_columns(e1: float, e2: float, e3: float, e4: float):
    """u₁, u₂, k of the ideal frame from the quaternion η = (e1, e2, e3, e4) (scalar e4), as nine
    scalars (x, y, z of each column in turn): the allocation-free form of :func:`frame`."""
    return (
        1.0 - 2.0 * (e2 * e2 + e3 * e3),
        2.0 * (e1 * e2 + e3 * e4),
        2.0 * (e1 * e3 - e2 * e4),
        2.0 * (e1 * e2 - e3 * e4),
        1.0 - 2.0 * (e1 * e1 + e3 * e3),
        2.0 * (e2 * e3 + e1 * e4),
        2.0 * (e1 * e3 + e2 * e4),
        2.0 * (e2 * e3 - e1 * e4),
        1.0 - 2.0 * (e1 * e1 + e2 * e2),
    )


@njit(cache=True)
def frame(eta: np.ndarray) -> np.ndarray:
    """Columns u₁, u₂, k of the ideal frame from the quaternion η (scalar η₄)."""
    c = frame_columns(eta[0], eta[1], eta[2], eta[3])
    R = np.empty((3, 3))
    for j in range(3):
        for i in range(3):
            R[i, j] = c[3 * j + i]
    return R


def quaternion_of(R: np.ndarray) -> np.ndarray:
    """Unit quaternion (x, y, z, w) of a rotation matrix (Shepperd's method)."""
    tr = np.trace(R)
    if tr > 0:
        s = 2.0 * math.sqrt(tr + 1.0)
        q = [(R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s, 0.25 * s]
    elif R[0, 0] > R[1, 1] and R[0, 0] > R[2, 2]:
        s = 2.0 * math.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2])
        q = [0.25 * s, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s, (R[2, 1] - R[1, 2]) / s]
    elif R[1, 1] > R[2, 2]:
        s = 2.0 * math.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2])
        q = [(R[0, 1] + R[1, 0]) / s, 0.25 * s, (R[1, 2] + R[2, 1]) / s, (R[0, 2] - R[2, 0]) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1])
        q = [(R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, 0.25 * s, (R[1, 0] - R[0, 1]) / s]
    quaternion = np.array(q)
    return quaternion / np.linalg.norm(quaternion)


def state_to_dromo(r: np.ndarray, v: np.ndarray) -> tuple[float, np.ndarray, float, float]:
    """(σ₀, y₀, L_c, V_c) from a GEI state [m, m/s] (physics-notes §4); τ₀ = 0, N_c = 0."""
    L_c = float(np.linalg.norm(r))
    V_c = math.sqrt(MU_EARTH_M3_S2 / L_c)
    rr, vv = np.asarray(r) / L_c, np.asarray(v) / V_c
    h = np.cross(rr, vv)
    k = h / np.linalg.norm(h)
    r_hat = rr / np.linalg.norm(rr)
    e = np.cross(vv, h) - r_hat
    ecc = float(np.linalg.norm(e))
    u1 = e / ecc if ecc > 1e-12 else r_hat
    if ecc <= 1e-12:
        ecc = 0.0
    u2 = np.cross(k, u1)
    sigma0 = math.atan2(float(np.dot(r_hat, u2)), float(np.dot(r_hat, u1)))
    y = np.zeros(N_STATE)
    y[1], y[2], y[3] = ecc, 0.0, 1.0 / float(np.linalg.norm(h))
    y[4:8] = quaternion_of(np.column_stack([u1, u2, k]))
    return sigma0, y, L_c, V_c


@njit(cache=True)
def dromo_to_state(
    sigma: float, y: np.ndarray, L_c: float, V_c: float
) -> tuple[np.ndarray, np.ndarray]:
    """GEI (r [m], v [m/s]) from DROMO variables."""
    R = frame(y[4:8])
    c, s_ = math.cos(sigma), math.sin(sigma)
    s = 1.0 + y[1] * c + y[2] * s_
    r_hat = c * R[:, 0] + s_ * R[:, 1]
    j_hat = -s_ * R[:, 0] + c * R[:, 1]
    rn = 1.0 / (y[3] * y[3] * s)
    radial = y[3] * (y[1] * s_ - y[2] * c)
    transverse = y[3] * s
    return rn * L_c * r_hat, V_c * (radial * r_hat + transverse * j_hat)


@njit(cache=True)
def rhs(
    sigma: float,
    y: np.ndarray,
    L_c: float,
    V_c: float,
    t_origin: float,
    p: ForceParameters,
    work: np.ndarray,
    env,
    diag: np.ndarray,
    perturbed: bool,
) -> np.ndarray:
    """dy/dσ (module doc); also fills ``diag`` at this state.

    The ideal frame (:func:`frame_columns`), r̂ and ĵ are scalars here: only the state arrays
    handed to the force model are allocated (issue 19)."""
    z1, z2, z3 = y[1], y[2], y[3]
    c, s_ = math.cos(sigma), math.sin(sigma)
    s = 1.0 + z1 * c + z2 * s_
    dy = np.zeros(N_STATE)
    dtau = 1.0 / (z3 * z3 * z3 * s * s)
    dy[0] = dtau
    if not perturbed:
        return dy
    omega_c = V_c / L_c
    t = t_origin + y[0] / omega_c
    e1, e2, e3, e4 = y[4], y[5], y[6], y[7]
    u1x, u1y, u1z, u2x, u2y, u2z, kx, ky, kz = frame_columns(e1, e2, e3, e4)
    rx, ry, rz = c * u1x + s_ * u2x, c * u1y + s_ * u2y, c * u1z + s_ * u2z
    jx, jy, jz = -s_ * u1x + c * u2x, -s_ * u1y + c * u2y, -s_ * u1z + c * u2z
    rn = L_c / (z3 * z3 * s)
    radial = V_c * z3 * (z1 * s_ - z2 * c)
    transverse = V_c * z3 * s
    r = np.empty(3)
    v = np.empty(3)
    r[0], r[1], r[2] = rn * rx, rn * ry, rn * rz
    v[0] = radial * rx + transverse * jx
    v[1] = radial * ry + transverse * jy
    v[2] = radial * rz + transverse * jz
    a = evaluate(t, r, v, p, work, env, diag)
    scale = L_c * L_c / MU_EARTH_M3_S2 / (s * s * s * z3 * z3 * z3 * z3)
    ax = (a[0] * rx + a[1] * ry + a[2] * rz) * scale
    ay = (a[0] * jx + a[1] * jy + a[2] * jz) * scale
    az = (a[0] * kx + a[1] * ky + a[2] * kz) * scale
    dy[1] = s * ax * s_ + ay * (z1 + (1.0 + s) * c)
    dy[2] = -s * ax * c + ay * (z2 + (1.0 + s) * s_)
    dy[3] = -z3 * ay
    dy[4] = 0.5 * az * (e4 * c - e3 * s_)
    dy[5] = 0.5 * az * (e3 * c + e4 * s_)
    dy[6] = -0.5 * az * (e2 * c - e1 * s_)
    dy[7] = -0.5 * az * (e1 * c + e2 * s_)
    dy[8] = p.length_m * diag[DIAG.cut_rate_per_m_yr] / SECONDS_PER_YEAR * dtau / omega_c
    return dy


@njit(cache=True)
def _rk4(sigma, y, h, L_c, V_c, t0, p, work, env, diag, perturbed):
    """One classical Runge–Kutta step (numerics.rk); the stage states in one scratch array."""
    stage = np.empty(N_STATE)
    k1 = rhs(sigma, y, L_c, V_c, t0, p, work, env, diag, perturbed)
    k2 = rhs(sigma + 0.5 * h, rk.stage_state(y, 0.5 * h, k1, stage), L_c, V_c, t0, p, work, env,
             diag, perturbed)  # fmt: skip
    k3 = rhs(sigma + 0.5 * h, rk.stage_state(y, 0.5 * h, k2, stage), L_c, V_c, t0, p, work, env,
             diag, perturbed)  # fmt: skip
    k4 = rhs(sigma + h, rk.stage_state(y, h, k3, stage), L_c, V_c, t0, p, work, env, diag,
             perturbed)  # fmt: skip
    return rk.rk4_solution(y, h, k1, k2, k3, k4, stage)


@njit(cache=True)
def _dopri(sigma, y, h, L_c, V_c, t0, p, work, env, diag, perturbed):
    """One Dormand–Prince 5(4) step (numerics.rk): (5th-order solution, error estimate)."""
    k = np.zeros((rk.DOPRI5_STAGES, N_STATE))
    for i in range(rk.DOPRI5_STAGES):
        yi = rk.dopri5_stage_state(y, h, k, i)
        k[i] = rhs(sigma + rk.DOPRI5_C[i] * h, yi, L_c, V_c, t0, p, work, env, diag, perturbed)
    return rk.dopri5_solution(y, h, k)


N_CONTROLLED = 8
"""The adaptive step controls τ, z₁–z₃ and η (not N_c)."""


@njit(cache=True)
def _error_ratio(err: np.ndarray, y: np.ndarray, y_new: np.ndarray, tolerance: float) -> float:
    """The componentwise error over tolerance·(1 + |y|) of the controlled components."""
    scale = np.empty(N_CONTROLLED)
    for i in range(N_CONTROLLED):
        scale[i] = tolerance * (1.0 + max(abs(y[i]), abs(y_new[i])))
    return rk.error_ratio(err, scale, 1)


class DromoUnits(NamedTuple):
    """DROMO's units and time origin (manual §0.4.1.4): lengths in L_c, speeds in V_c, time
    τ = t·V_c/L_c from ``t_origin`` [s since J2000]."""

    length_m: float
    speed_m_s: float
    t_origin: float


class StepControl(NamedTuple):
    """How :func:`propagate` steps: fixed RK4 (``tolerance`` ≤ 0) or adaptive Dormand–Prince,
    at most ``max_steps`` accepted steps a call, a history row every ``save_every`` steps;
    ``perturbed``: with the forces of ``perturbations.evaluate`` (else Kepler)."""

    tolerance: float
    max_steps: int
    save_every: int
    perturbed: bool


class StopRules(NamedTuple):
    """When :func:`propagate` returns before ``max_steps``: the final altitude (the radius, or
    the osculating perigee's with ``on_perigee``, falling to ``radius_m``; or, ``rising``, a
    reboost target reached when a ≥ ``radius_m``), the time limit, the end of the environment
    window, or an inclination change beyond ``inclination_tolerance_rad`` from
    ``inclination_ref_rad`` (the cut-rate table's)."""

    on_perigee: bool
    radius_m: float
    rising: bool
    t_stop: float
    t_window: float
    inclination_ref_rad: float
    inclination_tolerance_rad: float


@njit(cache=True)
def propagate(
    sigma: float,
    y: np.ndarray,
    h: float,
    steps_done: int,
    control: StepControl,
    units: DromoUnits,
    p: ForceParameters,
    env: KernelEnvironment,
    stop: StopRules,
    hist: np.ndarray,
) -> tuple[float, float, int, int, int]:
    """Advance up to ``control.max_steps`` accepted steps of Δσ = h (adapted when
    ``control.tolerance`` > 0); fill ``hist`` every ``control.save_every`` steps. ``y`` is
    updated in place. Returns (σ, h, status, steps_done, rows saved); status is one of the
    STATUS_* codes (``stop`` says which)."""
    tolerance, max_steps, save_every, perturbed = control
    L_c, V_c, t_origin = units
    t_stop, t_window = stop.t_stop, stop.t_window
    incl_ref, incl_tol = stop.inclination_ref_rad, stop.inclination_tolerance_rad
    work = synthesis_workspace()
    diag = np.zeros(N_DIAG)
    omega_c = V_c / L_c
    n_saved = 0
    status = STATUS_CHUNK
    gap = _stop_gap(sigma, y, L_c, stop)
    for _ in range(max_steps):
        if tolerance > 0.0:
            while True:
                y_new, err = _dopri(sigma, y, h, L_c, V_c, t_origin, p, work, env, diag, perturbed)
                norm = _error_ratio(err, y, y_new, tolerance)
                if norm <= 1.0:
                    taken = h
                    h *= rk.step_factor(norm, -0.2)
                    break
                h *= rk.step_factor(norm, -0.25)
        else:
            taken = h
            y_new = _rk4(sigma, y, h, L_c, V_c, t_origin, p, work, env, diag, perturbed)
        _normalize(y_new)
        new_gap = _stop_gap(sigma + taken, y_new, L_c, stop)
        reached = new_gap <= 0.0
        if reached and gap > 0.0:
            # end on the stop itself, not on the first step past it (the deorbit time is then
            # not quantized by the step: issue 19's error-per-cost measurement)
            taken, y_new = _step_to_stop(
                sigma, y, taken, gap, new_gap, tolerance, L_c, V_c, t_origin, p, work, env,
                diag, perturbed, stop,
            )  # fmt: skip
        sigma += taken
        y[:] = y_new
        gap = new_gap
        steps_done += 1
        t = t_origin + y[0] / omega_c
        incl = math.acos(min(1.0, max(-1.0, 1.0 - 2.0 * (y[4] ** 2 + y[5] ** 2))))
        if reached:
            status = STATUS_TARGET_ALTITUDE if stop.rising else STATUS_FINAL_ALTITUDE
        elif t >= t_stop:
            status = STATUS_TIME
        elif t >= t_window:
            status = STATUS_WINDOW
        elif abs(incl - incl_ref) > incl_tol:
            status = STATUS_INCLINATION
        if (steps_done % save_every == 0 or status != STATUS_CHUNK) and n_saved < hist.shape[0]:
            rhs(sigma, y, L_c, V_c, t_origin, p, work, env, diag, True)
            r, v = dromo_to_state(sigma, y, L_c, V_c)
            row = hist[n_saved]
            row[HIST_T] = t
            row[HIST_SIGMA] = sigma
            row[HIST_R : HIST_R + 3] = r
            row[HIST_V : HIST_V + 3] = v
            row[HIST_NC] = y[8]
            row[HIST_STEP] = h / omega_c * (dtau_dsigma(sigma, y))
            row[HIST_DIAG : HIST_DIAG + N_DIAG] = diag
            n_saved += 1
        if status != STATUS_CHUNK:
            break
    return sigma, h, status, steps_done, n_saved


@njit(cache=True)
def _normalize(y: np.ndarray) -> None:
    """Keep η a unit quaternion."""
    qn = math.sqrt(y[4] ** 2 + y[5] ** 2 + y[6] ** 2 + y[7] ** 2)
    y[4:8] /= qn


@njit(cache=True)
def _stop_gap(sigma: float, y: np.ndarray, L_c: float, stop: StopRules) -> float:
    """How far the state is from the stop [m], ≤ 0 once reached: the radius (the perigee radius
    for an eccentric orbit) above ``stop.radius_m``, or for a reboost (``stop.rising``) the
    semi-major axis still missing to it."""
    if stop.rising:
        return stop.radius_m - L_c / (y[3] ** 2 * (1.0 - y[1] ** 2 - y[2] ** 2))
    return watched_radius(sigma, y, L_c, stop.on_perigee) - stop.radius_m


@njit(cache=True)
def watched_radius(sigma: float, y: np.ndarray, L_c: float, on_perigee: bool) -> float:
    """The radius a falling orbit's stop watches [m]: the osculating perigee's, p/(1 + e), with
    ``on_perigee`` (eccentric orbits), else the satellite's, p/(1 + e cos ν)."""
    if on_perigee:
        return L_c / (y[3] ** 2 * (1.0 + math.sqrt(y[1] ** 2 + y[2] ** 2)))
    s = 1.0 + y[1] * math.cos(sigma) + y[2] * math.sin(sigma)
    return L_c / (y[3] ** 2 * s)


STOP_GAP_TOLERANCE_M = 1.0
"""The stop is located to 1 m of radius (about 0.1 s at a decay of 1 km/day)."""


@njit(cache=True)
def _step_to_stop(
    sigma, y, h, gap0, gap1, tolerance, L_c, V_c, t0, p, work, env, diag, perturbed,
    stop,
):  # fmt: skip
    """(Δσ, state) of the partial step from (σ, y) that ends on the stop, inside a step of Δσ = h
    whose start is above it (gap0 > 0) and whose end is not (gap1 ≤ 0): regula falsi with the
    Illinois modification on the length of one step of the same integrator (RK4, or the
    Dormand–Prince 5th-order solution), started from σ each time. The state returned has
    reached the stop (gap ≤ 0, within :data:`STOP_GAP_TOLERANCE_M`)."""
    lo, hi = 0.0, h
    g_lo, g_hi = gap0, gap1
    best = np.empty(0)
    best_h = h
    side = 0
    for _ in range(30):
        x = roots.false_position(lo, hi, g_lo, g_hi)
        if tolerance > 0.0:
            y_x, _ = _dopri(sigma, y, x, L_c, V_c, t0, p, work, env, diag, perturbed)
        else:
            y_x = _rk4(sigma, y, x, L_c, V_c, t0, p, work, env, diag, perturbed)
        _normalize(y_x)
        g_x = _stop_gap(sigma + x, y_x, L_c, stop)
        lo, hi, g_lo, g_hi, side = roots.illinois_keep(lo, hi, g_lo, g_hi, side, x, g_x, g_x > 0.0)
        if g_x <= 0.0:
            best, best_h = y_x, x
            if g_x > -STOP_GAP_TOLERANCE_M:
                break
        if hi - lo < 1e-12 * h:
            break
    if best.size == 0:  # never inside the tolerance: the full step (it has reached the stop)
        if tolerance > 0.0:
            best, _ = _dopri(sigma, y, h, L_c, V_c, t0, p, work, env, diag, perturbed)
        else:
            best = _rk4(sigma, y, h, L_c, V_c, t0, p, work, env, diag, perturbed)
        _normalize(best)
        best_h = h
    return best_h, best


@njit(cache=True)
def dtau_dsigma(sigma: float, y: np.ndarray) -> float:
    s = 1.0 + y[1] * math.cos(sigma) + y[2] * math.sin(sigma)
    return 1.0 / (y[3] ** 3 * s * s)
