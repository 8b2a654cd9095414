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
    RodWork,
    attitude_rates,
    attitude_substeps,
    rod_work,
    sample_torque,
    watch_attitude,
)
from baretether.numerics import rk, roots


class StepWork(NamedTuple):
    """The scratch arrays of DROMO's steps, allocated once a :func:`propagate` call
    (:func:`step_work`) and lent to the right-hand side and the steps, which allocate nothing
    and count no references (jit module doc): the IGRF synthesis' workspace, the force model's
    diagnostics (and a copy of those of a step's first stage, at its initial state), the state
    handed to it (r, v GEI), a stage state, the stage rates (one row a
    stage, as many as Dormand–Prince's), the step's result, a second result (the stop's best
    trial), the rod's torque samples (B and the current moment at the four RK4 stages), one
    torque's scratch and the rod's substeps' scratch."""

    work: np.ndarray
    diag: np.ndarray
    diag0: np.ndarray
    r: np.ndarray
    v: np.ndarray
    stage: np.ndarray
    k: np.ndarray
    out: np.ndarray
    best: np.ndarray
    samples: np.ndarray
    torque: np.ndarray
    rod: RodWork


@njit(cache=True)
def step_work() -> StepWork:
    """Fresh :class:`StepWork` (the diagnostics zero)."""
    return StepWork(
        synthesis_workspace(),
        np.zeros(N_DIAG),
        np.zeros(N_DIAG),
        np.empty(3),
        np.empty(3),
        np.empty(N_STATE),
        np.zeros((rk.DOPRI5_STAGES, N_STATE)),
        np.empty(N_STATE),
        np.empty(N_STATE),
        np.zeros((4, 4)),
        np.empty(4),
        rod_work(),
    )


@njit(cache=True, refcount=False)
def rhs(
    sigma: float,
    y: np.ndarray,
    L_c: float,
    V_c: float,
    t_origin: float,
    p: ForceParameters,
    env,
    w: StepWork,
    perturbed: bool,
    dy: np.ndarray,
) -> None:
    """dy/dσ (module doc) into ``dy``; also fills ``w.diag`` at this state.

    The ideal frame (:func:`frame_columns`), r̂ and ĵ are scalars; the state handed to the
    force model goes through ``w.r`` and ``w.v``: nothing is allocated (issues 19 and 40)."""
    for i in range(N_STATE):
        dy[i] = 0.0
    z1, z2, z3 = y[1], y[2], y[3]
    c, s_ = math.cos(sigma), math.sin(sigma)
    s = 1.0 + z1 * c + z2 * s_
    dtau = 1.0 / (z3 * z3 * z3 * s * s)
    dy[0] = dtau
    if not perturbed:
        return
    omega_c = V_c / L_c
    t = t_origin + y[0] / omega_c
    e1, e2, e3, e4 = y[4], y[5], y[6], y[7]
    u1x, u1y, u1z, u2x, u2y, u2z, kx, ky, kz = frame_columns(e1, e2, e3, e4)
    rx, ry, rz = c * u1x + s_ * u2x, c * u1y + s_ * u2y, c * u1z + s_ * u2z
    jx, jy, jz = -s_ * u1x + c * u2x, -s_ * u1y + c * u2y, -s_ * u1z + c * u2z
    rn = L_c / (z3 * z3 * s)
    radial = V_c * z3 * (z1 * s_ - z2 * c)
    transverse = V_c * z3 * s
    r, v = w.r, w.v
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
    a0, a1, a2 = evaluate_along(t, r, v, ux, uy, uz, y[Y_CONTACTOR], p, w.work, env, w.diag)
    scale = L_c * L_c / MU_EARTH_M3_S2 / (s * s * s * z3 * z3 * z3 * z3)
    ax = (a0 * rx + a1 * ry + a2 * rz) * scale
    ay = (a0 * jx + a1 * jy + a2 * jz) * scale
    az = (a0 * kx + a1 * ky + a2 * kz) * scale
    dy[1] = s * ax * s_ + ay * (z1 + (1.0 + s) * c)
    dy[2] = -s * ax * c + ay * (z2 + (1.0 + s) * s_)
    dy[3] = -z3 * ay
    dy[4] = 0.5 * az * (e4 * c - e3 * s_)
    dy[5] = 0.5 * az * (e3 * c + e4 * s_)
    dy[6] = -0.5 * az * (e2 * c - e1 * s_)
    dy[7] = -0.5 * az * (e1 * c + e2 * s_)
    dy[Y_NC] = p.length_m * w.diag[DIAG.cut_rate_per_m_yr] / SECONDS_PER_YEAR * dtau / omega_c
    if att.rigid:
        attitude_rates(y, r, w.diag, att.inertia_kg_m2, dtau, omega_c, w.torque, dy)


RK4_NODES = (0.0, 0.5, 0.5, 1.0)
"""RK4's stage nodes c_i: stage i is at σ + c_i h, from y + c_i h k_{i−1} (numerics.rk)."""


@njit(cache=True, refcount=False)
def _rk4(sigma, y, h, L_c, V_c, t0, p, env, w, perturbed, out) -> None:
    """One classical Runge–Kutta step (numerics.rk) into ``out``; the stages in ``w`` (one
    right-hand side call site: the force model is compiled into this step once). A rigid
    rod's attitude then takes :data:`ATTITUDE_SUBSTEPS` substeps of its own, from B and the
    current moment at the stages (the vertical tether needs none)."""
    rigid = p.attitude.rigid and perturbed
    k = w.k
    for i in range(4):
        if i == 0:
            rhs(sigma, y, L_c, V_c, t0, p, env, w, perturbed, k[0])
            for j in range(N_DIAG):
                w.diag0[j] = w.diag[j]
        else:
            rk.stage_state(y, RK4_NODES[i] * h, k[i - 1], w.stage)
            rhs(sigma + RK4_NODES[i] * h, w.stage, L_c, V_c, t0, p, env, w, perturbed, k[i])
        if rigid:
            sample_torque(w.diag, w.samples[i])
    rk.rk4_solution(y, h, k[0], k[1], k[2], k[3], out)
    if rigid:
        attitude_substeps(sigma, y, h, L_c, V_c, p.attitude.inertia_kg_m2, w.samples, w.rod, out)


@njit(cache=True)
def _dopri(sigma, y, h, L_c, V_c, t0, p, env, w, perturbed, out) -> np.ndarray:
    """One Dormand–Prince 5(4) step (numerics.rk): the 5th-order solution into ``out``,
    the error estimate returned."""
    k = w.k
    for i in range(rk.DOPRI5_STAGES):
        yi = rk.dopri5_stage_state(y, h, k, i)
        rhs(sigma + rk.DOPRI5_C[i] * h, yi, L_c, V_c, t0, p, env, w, perturbed, k[i])
        if i == 0:
            w.diag0[:] = w.diag  # (counted here: Dormand–Prince allocates its stages)
    y5, err = rk.dopri5_solution(y, h, k)
    out[:] = y5
    return err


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
    w = step_work()
    y_new = w.out
    omega_c = V_c / L_c
    n_saved = 0
    # a saved row's diagnostics are those of the next step's first stage, evaluated at the
    # saved state itself (one force evaluation of five saved a step; bit-identical): the row
    # waits for them here (-1: none waits)
    waiting = -1
    status = st.CHUNK
    gap = _stop_gap(sigma, y, L_c, stop)
    for _ in range(max_steps):
        if tolerance > 0.0:
            while True:
                err = _dopri(sigma, y, h, L_c, V_c, t_origin, p, env, w, perturbed, y_new)
                norm = _error_ratio(err, y, y_new, tolerance)
                if norm <= 1.0:
                    taken = h
                    h *= rk.step_factor(norm, -0.2)
                    break
                h *= rk.step_factor(norm, -0.25)
        else:
            taken = h
            _rk4(sigma, y, h, L_c, V_c, t_origin, p, env, w, perturbed, y_new)
        if waiting >= 0:
            hist[waiting, HIST_DIAG : HIST_DIAG + N_DIAG] = w.diag0
            waiting = -1
        _normalize(y_new, p.attitude.rigid)
        new_gap = _stop_gap(sigma + taken, y_new, L_c, stop)
        reached = new_gap <= 0.0
        if reached and gap > 0.0:
            # end on the stop itself, not on the first step past it (the deorbit time is then
            # not quantized by the step: issue 19's error-per-cost measurement)
            taken = _step_to_stop(
                sigma, y, taken, gap, new_gap, tolerance, L_c, V_c, t_origin, p, env, w,
                perturbed, stop,
            )  # fmt: skip
        t_before = t_origin + y[0] / omega_c
        sigma += taken
        y[:] = y_new
        gap = new_gap
        steps_done += 1
        t = t_origin + y[0] / omega_c
        watch_attitude(sigma, y, L_c, V_c, t_before, t, p, w.diag, watch)
        status = _status_after_step(reached, t, orbit_inclination(y), stop)
        if (steps_done % save_every == 0 or status != st.CHUNK) and n_saved < hist.shape[0]:
            if perturbed and status == st.CHUNK:
                waiting = n_saved
            else:
                rhs(sigma, y, L_c, V_c, t_origin, p, env, w, True, w.stage)
                hist[n_saved, HIST_DIAG : HIST_DIAG + N_DIAG] = w.diag
            _save_row(hist[n_saved], sigma, y, t, h, L_c, V_c)
            n_saved += 1
        if status != st.CHUNK:
            break
    if waiting >= 0:  # the call's last step saved a row: no next step evaluates its state
        rhs(sigma, y, L_c, V_c, t_origin, p, env, w, True, w.stage)
        hist[waiting, HIST_DIAG : HIST_DIAG + N_DIAG] = w.diag
    return sigma, h, status, steps_done, n_saved


@njit(cache=True, refcount=False)
def _status_after_step(reached: bool, t: float, inclination: float, stop: StopRules) -> int:
    """The STATUS_* code after a step ending at t [s since J2000]: the stop reached (falling
    to the final altitude, or a reboost's target), the time limit, the environment window's
    end, the inclination beyond its tolerance (the cut-rate table's), else st.CHUNK."""
    if reached:
        return st.TARGET_ALTITUDE if stop.rising else st.FINAL_ALTITUDE
    if t >= stop.t_stop:
        return st.TIME
    if t >= stop.t_window:
        return st.WINDOW
    if abs(inclination - stop.inclination_ref_rad) > stop.inclination_tolerance_rad:
        return st.INCLINATION
    return st.CHUNK


@njit(cache=True)
def _save_row(row: np.ndarray, sigma: float, y: np.ndarray, t: float, h: float, L_c: float,
              V_c: float) -> None:  # fmt: skip
    """The history row of the state (σ, y) at t, but for its diagnostics (:func:`propagate`
    fills those); h the step's Δσ (the row's step in seconds)."""
    omega_c = V_c / L_c
    r, v = dromo_to_state(sigma, y, L_c, V_c)
    row[HIST_T] = t
    row[HIST_SIGMA] = sigma
    row[HIST_R : HIST_R + 3] = r
    row[HIST_V : HIST_V + 3] = v
    row[HIST_NC] = y[8]
    row[HIST_STEP] = h / omega_c * (dtau_dsigma(sigma, y))
    row[HIST_U : HIST_U + 3] = y[Y_U : Y_U + 3]
    row[HIST_W : HIST_W + 3] = y[Y_W : Y_W + 3] * omega_c
    row[HIST_CONTACTOR] = y[Y_CONTACTOR]


@njit(cache=True, refcount=False)
def _normalize(y: np.ndarray, rigid: bool) -> None:
    """Keep η a unit quaternion and, for the rigid rod, u a unit vector with ω ⊥ u."""
    qn = math.sqrt(y[4] ** 2 + y[5] ** 2 + y[6] ** 2 + y[7] ** 2)
    for i in range(4, 8):
        y[i] /= qn
    if rigid:
        un = math.sqrt(y[Y_U] ** 2 + y[Y_U + 1] ** 2 + y[Y_U + 2] ** 2)
        for i in range(3):
            y[Y_U + i] /= un
        wu = y[Y_W] * y[Y_U] + y[Y_W + 1] * y[Y_U + 1] + y[Y_W + 2] * y[Y_U + 2]
        for i in range(3):
            y[Y_W + i] -= wu * y[Y_U + i]


@njit(cache=True, refcount=False)
def _stop_gap(sigma: float, y: np.ndarray, L_c: float, stop: StopRules) -> float:
    """How far the state is from the stop [m], ≤ 0 once reached: the radius (the perigee radius
    for an eccentric orbit) above ``stop.radius_m``, or for a reboost (``stop.rising``) the
    semi-major axis still missing to it."""
    if stop.rising:
        return stop.radius_m - L_c / (y[3] ** 2 * (1.0 - y[1] ** 2 - y[2] ** 2))
    return watched_radius(sigma, y, L_c, stop.on_perigee) - stop.radius_m


@njit(cache=True, refcount=False)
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
    sigma, y, h, gap0, gap1, tolerance, L_c, V_c, t0, p, env, w, perturbed, stop,
) -> float:  # fmt: skip
    """Δσ of the partial step from (σ, y) that ends on the stop, inside a step of Δσ = h
    whose start is above it (gap0 > 0) and whose end is not (gap1 ≤ 0), its state left in
    ``w.out``: regula falsi with the Illinois modification on the length of one step of the
    same integrator (RK4, or the Dormand–Prince 5th-order solution), started from σ each
    time. The state left has reached the stop (gap ≤ 0, within :data:`STOP_GAP_TOLERANCE_M`)."""
    b = roots.start_bracket(0.0, h, gap0, gap1)
    found = False
    for _ in range(30):
        if roots.on_the_stop(b, STOP_GAP_TOLERANCE_M, 1e-12 * h, False):
            break
        x = roots.next_trial(b)
        _one_step(sigma, y, x, tolerance, L_c, V_c, t0, p, env, w, perturbed, w.out)
        g_x = _stop_gap(sigma + x, w.out, L_c, stop)
        b = roots.narrowed(b, x, g_x)
        if g_x <= 0.0:
            w.best[:] = w.out
            found = True
    if found:
        w.out[:] = w.best
    else:  # never inside the tolerance: the full step (it has reached the stop)
        _one_step(sigma, y, h, tolerance, L_c, V_c, t0, p, env, w, perturbed, w.out)
    return b.hi


@njit(cache=True)
def _one_step(sigma, y, h, tolerance, L_c, V_c, t0, p, env, w, perturbed, out) -> None:
    """One step of Δσ = h of the integrator the tolerance selects into ``out``, normalized."""
    if tolerance > 0.0:
        _dopri(sigma, y, h, L_c, V_c, t0, p, env, w, perturbed, out)
    else:
        _rk4(sigma, y, h, L_c, V_c, t0, p, env, w, perturbed, out)
    _normalize(out, p.attitude.rigid)


@njit(cache=True, refcount=False)
def dtau_dsigma(sigma: float, y: np.ndarray) -> float:
    s = 1.0 + y[1] * math.cos(sigma) + y[2] * math.sin(sigma)
    return 1.0 / (y[3] ** 3 * s * s)
