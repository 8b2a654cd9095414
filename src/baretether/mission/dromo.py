"""DROMO: the perturbed two-body problem in DROMO variables, integrated in σ (numba).

Peláez, Hedo & Rodríguez de Andrés, Celest. Mech. Dyn. Astron. 97 (2007); Urrutxua,
Sanjurjo-Rivo & Peláez, CMDA 124 (2016); BETsMA manual eqs. 20–29; physics-notes §4.

Units: lengths in L_c = |r₀|, velocities in V_c = √(μ/L_c), time τ = ω_c t with ω_c = V_c/L_c,
accelerations in μ/L_c². State y = (τ, ζ₁, ζ₂, ζ₃, η₁, η₂, η₃, η₄, N_c, u, ω, κ) against σ:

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

The tether's attitude (physics.attitude) rides along too: with ``rigid`` the rod's unit axis u
(GEI) and angular velocity ω (GEI, in units of ω_c), du/dσ = (ω × u) dτ/dσ and
dω/dσ = (dω/dt)/ω_c² dτ/dσ, in the same steps as the orbit; u is renormalized (and ω made
perpendicular to it) after each step. The vertical tether leaves them at rest (u unused). κ is
the contactor's state (1 closed, 0 open), set between steps by the switch control and held
through a step (a discontinuity inside a Runge–Kutta step would cost it its order).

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
from baretether.mission import status as st
from baretether.mission.diagnostics import DIAG, N_DIAG
from baretether.mission.dromo_state import (
    HIST_CONTACTOR,
    HIST_DIAG,
    HIST_NC,
    HIST_R,
    HIST_SIGMA,
    HIST_STEP,
    HIST_T,
    HIST_U,
    HIST_V,
    HIST_W,
    N_STATE,
    Y_CONTACTOR,
    Y_NC,
    Y_U,
    Y_W,
    dromo_to_state,
    frame_columns,
    orbit_inclination,
)
from baretether.mission.perturbations import (
    ForceParameters,
    KernelEnvironment,
    evaluate_along,
)
from baretether.mission.rod_kernels import (
    attitude_rates,
    attitude_substeps,
    sample_torque,
    watch_attitude,
)
from baretether.numerics import rk, roots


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
    att = p.attitude
    if att.rigid:
        ux, uy, uz = y[Y_U], y[Y_U + 1], y[Y_U + 2]
    else:
        sign = 1.0 if p.upward else -1.0
        ux, uy, uz = sign * rx, sign * ry, sign * rz
    a = evaluate_along(t, r, v, ux, uy, uz, y[Y_CONTACTOR], p, work, env, diag)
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
    dy[Y_NC] = p.length_m * diag[DIAG.cut_rate_per_m_yr] / SECONDS_PER_YEAR * dtau / omega_c
    if att.rigid:
        attitude_rates(y, r, diag, att.inertia_kg_m2, dtau, omega_c, dy)
    return dy


@njit(cache=True)
def _rk4(sigma, y, h, L_c, V_c, t0, p, work, env, diag, perturbed):
    """One classical Runge–Kutta step (numerics.rk); the stage states in one scratch array.
    A rigid rod's attitude then takes :data:`ATTITUDE_SUBSTEPS` substeps of its own."""
    stage = np.empty(N_STATE)
    rigid = p.attitude.rigid and perturbed
    # B (GEI) [T] and the current moment [A m²] at the stages (the vertical tether needs none)
    samples = np.empty((4 if rigid else 0, 4))
    k1 = rhs(sigma, y, L_c, V_c, t0, p, work, env, diag, perturbed)
    if rigid:
        sample_torque(diag, samples[0])
    k2 = rhs(sigma + 0.5 * h, rk.stage_state(y, 0.5 * h, k1, stage), L_c, V_c, t0, p, work, env,
             diag, perturbed)  # fmt: skip
    if rigid:
        sample_torque(diag, samples[1])
    k3 = rhs(sigma + 0.5 * h, rk.stage_state(y, 0.5 * h, k2, stage), L_c, V_c, t0, p, work, env,
             diag, perturbed)  # fmt: skip
    if rigid:
        sample_torque(diag, samples[2])
    k4 = rhs(sigma + h, rk.stage_state(y, h, k3, stage), L_c, V_c, t0, p, work, env, diag,
             perturbed)  # fmt: skip
    out = rk.rk4_solution(y, h, k1, k2, k3, k4, stage)
    if rigid:
        sample_torque(diag, samples[3])
        attitude_substeps(sigma, y, h, L_c, V_c, p.attitude.inertia_kg_m2, samples, out)
    return out


@njit(cache=True)
def _dopri(sigma, y, h, L_c, V_c, t0, p, work, env, diag, perturbed):
    """One Dormand–Prince 5(4) step (numerics.rk): (5th-order solution, error estimate)."""
    k = np.zeros((rk.DOPRI5_STAGES, N_STATE))
    for i in range(rk.DOPRI5_STAGES):
        yi = rk.dopri5_stage_state(y, h, k, i)
        k[i] = rhs(sigma + rk.DOPRI5_C[i] * h, yi, L_c, V_c, t0, p, work, env, diag, perturbed)
    return rk.dopri5_solution(y, h, k)


CONTROLLED = (0, 1, 2, 3, 4, 5, 6, 7, 9, 10, 11, 12, 13, 14)
"""The adaptive step controls τ, z₁–z₃, η and the rod's u and ω (not N_c, not the contactor;
the vertical tether's u and ω do not move, so they add no error)."""


@njit(cache=True)
def _error_ratio(err: np.ndarray, y: np.ndarray, y_new: np.ndarray, tolerance: float) -> float:
    """The componentwise error over tolerance·(1 + |y|) of the controlled components."""
    n = len(CONTROLLED)
    e = np.empty(n)
    scale = np.empty(n)
    for j in range(n):
        i = CONTROLLED[j]
        e[j] = err[i]
        scale[j] = tolerance * (1.0 + max(abs(y[i]), abs(y_new[i])))
    return rk.error_ratio(e, scale, 1)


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


@njit(cache=True, nogil=True)  # long: other threads run meanwhile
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
    watch: np.ndarray,
) -> tuple[float, float, int, int, int]:
    """Advance up to ``control.max_steps`` accepted steps of Δσ = h (adapted when
    ``control.tolerance`` > 0); fill ``hist`` every ``control.save_every`` steps. ``y`` is
    updated in place, and with a rigid tether the attitude ``watch`` (WATCH_*: the largest
    angles, the tumble time, the time closed) after every step, where the switch control also
    sets the contactor. Returns (σ, h, status, steps_done, rows saved); status is one of the
    STATUS_* codes (``stop`` says which)."""
    tolerance, max_steps, save_every, perturbed = control
    L_c, V_c, t_origin = units
    t_stop, t_window = stop.t_stop, stop.t_window
    incl_ref, incl_tol = stop.inclination_ref_rad, stop.inclination_tolerance_rad
    work = synthesis_workspace()
    diag = np.zeros(N_DIAG)
    omega_c = V_c / L_c
    n_saved = 0
    status = st.CHUNK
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
        _normalize(y_new, p.attitude.rigid)
        new_gap = _stop_gap(sigma + taken, y_new, L_c, stop)
        reached = new_gap <= 0.0
        if reached and gap > 0.0:
            # end on the stop itself, not on the first step past it (the deorbit time is then
            # not quantized by the step: issue 19's error-per-cost measurement)
            taken, y_new = _step_to_stop(
                sigma, y, taken, gap, new_gap, tolerance, L_c, V_c, t_origin, p, work, env,
                diag, perturbed, stop,
            )  # fmt: skip
        t_before = t_origin + y[0] / omega_c
        sigma += taken
        y[:] = y_new
        gap = new_gap
        steps_done += 1
        t = t_origin + y[0] / omega_c
        watch_attitude(sigma, y, L_c, V_c, t_before, t, p, diag, watch)
        incl = orbit_inclination(y)
        if reached:
            status = st.TARGET_ALTITUDE if stop.rising else st.FINAL_ALTITUDE
        elif t >= t_stop:
            status = st.TIME
        elif t >= t_window:
            status = st.WINDOW
        elif abs(incl - incl_ref) > incl_tol:
            status = st.INCLINATION
        if (steps_done % save_every == 0 or status != st.CHUNK) and n_saved < hist.shape[0]:
            rhs(sigma, y, L_c, V_c, t_origin, p, work, env, diag, True)
            r, v = dromo_to_state(sigma, y, L_c, V_c)
            row = hist[n_saved]
            row[HIST_T] = t
            row[HIST_SIGMA] = sigma
            row[HIST_R : HIST_R + 3] = r
            row[HIST_V : HIST_V + 3] = v
            row[HIST_NC] = y[8]
            row[HIST_STEP] = h / omega_c * (dtau_dsigma(sigma, y))
            row[HIST_U : HIST_U + 3] = y[Y_U : Y_U + 3]
            row[HIST_W : HIST_W + 3] = y[Y_W : Y_W + 3] * omega_c
            row[HIST_CONTACTOR] = y[Y_CONTACTOR]
            row[HIST_DIAG : HIST_DIAG + N_DIAG] = diag
            n_saved += 1
        if status != st.CHUNK:
            break
    return sigma, h, status, steps_done, n_saved


@njit(cache=True)
def _normalize(y: np.ndarray, rigid: bool) -> None:
    """Keep η a unit quaternion and, for the rigid rod, u a unit vector with ω ⊥ u."""
    qn = math.sqrt(y[4] ** 2 + y[5] ** 2 + y[6] ** 2 + y[7] ** 2)
    y[4:8] /= qn
    if rigid:
        un = math.sqrt(y[Y_U] ** 2 + y[Y_U + 1] ** 2 + y[Y_U + 2] ** 2)
        y[Y_U : Y_U + 3] /= un
        wu = y[Y_W] * y[Y_U] + y[Y_W + 1] * y[Y_U + 1] + y[Y_W + 2] * y[Y_U + 2]
        for i in range(3):
            y[Y_W + i] -= wu * y[Y_U + i]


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
    b = roots.start_bracket(0.0, h, gap0, gap1)
    best = np.empty(0)
    for _ in range(30):
        if roots.on_the_stop(b, STOP_GAP_TOLERANCE_M, 1e-12 * h, False):
            break
        x = roots.next_trial(b)
        if tolerance > 0.0:
            y_x, _ = _dopri(sigma, y, x, L_c, V_c, t0, p, work, env, diag, perturbed)
        else:
            y_x = _rk4(sigma, y, x, L_c, V_c, t0, p, work, env, diag, perturbed)
        _normalize(y_x, p.attitude.rigid)
        g_x = _stop_gap(sigma + x, y_x, L_c, stop)
        b = roots.narrowed(b, x, g_x)
        if g_x <= 0.0:
            best = y_x
    if best.size == 0:  # never inside the tolerance: the full step (it has reached the stop)
        if tolerance > 0.0:
            best, _ = _dopri(sigma, y, h, L_c, V_c, t0, p, work, env, diag, perturbed)
        else:
            best = _rk4(sigma, y, h, L_c, V_c, t0, p, work, env, diag, perturbed)
        _normalize(best, p.attitude.rigid)
    return b.hi, best


@njit(cache=True)
def dtau_dsigma(sigma: float, y: np.ndarray) -> float:
    s = 1.0 + y[1] * math.cos(sigma) + y[2] * math.sin(sigma)
    return 1.0 / (y[3] ** 3 * s * s)
