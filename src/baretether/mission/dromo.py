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
from baretether.mission.diagnostics import DIAG, N_DIAG
from baretether.mission.perturbations import (
    ForceParameters,
    KernelEnvironment,
    evaluate_along,
)
from baretether.numerics import rk, roots
from baretether.physics.attitude import (
    angular_acceleration,
    libration_angles,
    libration_energy,
    orbit_frame,
)

N_STATE = 16
Y_NC, Y_U, Y_W, Y_CONTACTOR = 8, 9, 12, 15
"""Positions in y: the cut probability, the rod's axis u and angular velocity ω, the contactor."""
HIST_T, HIST_SIGMA, HIST_R, HIST_V, HIST_NC, HIST_STEP = 0, 1, 2, 5, 8, 9
HIST_U, HIST_W, HIST_CONTACTOR, HIST_DIAG = 10, 13, 16, 17
N_HIST = HIST_DIAG + N_DIAG
WATCH_MAX_INPLANE, WATCH_MAX_OUTOFPLANE, WATCH_TUMBLE_T, WATCH_CLOSED_S = range(4)
WATCH_LEVER, WATCH_HIGH = 4, 5
"""The attitude watch of :func:`propagate` (largest |θ|, |φ| [rad], the first time [s since
J2000] the tether passed the horizontal (NaN: never), the time with the contactor closed [s];
for the switch control the last lever M_I/I_av [m] and whether the energy is high (1/0))."""
N_WATCH = 6


def new_watch() -> np.ndarray:
    """An attitude watch before the first step (nothing seen, never tumbled)."""
    watch = np.zeros(N_WATCH)
    watch[WATCH_TUMBLE_T] = math.nan
    return watch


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
    y[Y_U : Y_U + 3] = r_hat  # the rod on the vertical, at rest (run_dromo sets the attitude)
    y[Y_CONTACTOR] = 1.0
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
        _attitude_rates(y, r, diag, att.inertia_kg_m2, dtau, omega_c, dy)
    return dy


@njit(cache=True)
def _attitude_rates(
    y: np.ndarray,
    r: np.ndarray,
    diag: np.ndarray,
    inertia: float,
    dtau: float,
    omega_c: float,
    dy: np.ndarray,
) -> None:
    """du/dσ and dω/dσ of the rod (module doc) into ``dy``: gravity gradient and the Lorentz
    torque of the current's first moment about G (``diag``, filled by the force kernel)."""
    torque = np.empty(4)
    _sample_torque(diag, torque)
    u = y[Y_U : Y_U + 3]
    g = angular_acceleration(r, u, torque[:3], torque[3], inertia)
    rates = _rod_rates(u, y[Y_W : Y_W + 3], g, dtau, omega_c)
    for i in range(6):
        dy[Y_U + i] = rates[i]


@njit(cache=True)
def _rod_rates(u: np.ndarray, w: np.ndarray, g: tuple, dtau: float, omega_c: float):
    """(du/dσ, dω/dσ) as six scalars: du/dt = ω × u and dω/dt = g [rad/s²], ω in units of ω_c
    (module doc)."""
    k = dtau / (omega_c * omega_c)
    return (
        dtau * (w[1] * u[2] - w[2] * u[1]),
        dtau * (w[2] * u[0] - w[0] * u[2]),
        dtau * (w[0] * u[1] - w[1] * u[0]),
        k * g[0],
        k * g[1],
        k * g[2],
    )


ATTITUDE_SUBSTEPS = 8
"""RK4 substeps of the rigid rod's attitude inside each fixed RK4 step of the orbit. The
libration (√3 n in-plane, 2 n out-of-plane) needs a step ~8× shorter than the orbit's Δσ = 0.4:
RK4 at Δσ = 0.4 damps a free libration's energy by 99 % in ten days, at 0.05 by 0.02 %. The
force model (field, plasma, current: the cost of a step) is evaluated at the orbit's four
stages only; the substeps use the exact Kepler position of the step's elements for the gravity
gradient and the field and current moment of the four stages, interpolated (multirate
integration; the orbit's stages see the attitude the coarse step predicts)."""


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
        _sample_torque(diag, samples[0])
    k2 = rhs(sigma + 0.5 * h, rk.stage_state(y, 0.5 * h, k1, stage), L_c, V_c, t0, p, work, env,
             diag, perturbed)  # fmt: skip
    if rigid:
        _sample_torque(diag, samples[1])
    k3 = rhs(sigma + 0.5 * h, rk.stage_state(y, 0.5 * h, k2, stage), L_c, V_c, t0, p, work, env,
             diag, perturbed)  # fmt: skip
    if rigid:
        _sample_torque(diag, samples[2])
    k4 = rhs(sigma + h, rk.stage_state(y, h, k3, stage), L_c, V_c, t0, p, work, env, diag,
             perturbed)  # fmt: skip
    out = rk.rk4_solution(y, h, k1, k2, k3, k4, stage)
    if rigid:
        _sample_torque(diag, samples[3])
        _attitude_substeps(sigma, y, h, L_c, V_c, p.attitude.inertia_kg_m2, samples, out)
    return out


@njit(cache=True)
def _sample_torque(diag: np.ndarray, out: np.ndarray) -> None:
    """B [T] (GEI) and the current's first moment from the force kernel's diagnostics (zero
    when no field was computed: no Lorentz force)."""
    out[0] = diag[DIAG.B_x_nT] * 1e-9
    out[1] = diag[DIAG.B_y_nT] * 1e-9
    out[2] = diag[DIAG.B_z_nT] * 1e-9
    out[3] = diag[DIAG.current_moment_A_m2]
    if not math.isfinite(out[0]):
        out[:] = 0.0


@njit(cache=True)
def _attitude_substeps(
    sigma: float,
    y: np.ndarray,
    h: float,
    L_c: float,
    V_c: float,
    inertia: float,
    samples: np.ndarray,
    out: np.ndarray,
) -> None:
    """The rod's u, ω over [σ, σ + h] by RK4 substeps (:data:`ATTITUDE_SUBSTEPS`) into ``out``:
    the position on the Kepler orbit of the step's initial elements, the field and the current
    moment by the quadratic through the stages' values at 0, h/2 (mean of stages 2 and 3), h."""
    omega_c = V_c / L_c
    z1, z2, z3 = y[1], y[2], y[3]
    u1x, u1y, u1z, u2x, u2y, u2z, _, _, _ = frame_columns(y[4], y[5], y[6], y[7])
    mid = np.empty(4)
    for i in range(4):
        mid[i] = 0.5 * (samples[1, i] + samples[2, i])
    att = np.empty(6)
    att[:3] = y[Y_U : Y_U + 3]
    att[3:] = y[Y_W : Y_W + 3]
    n = ATTITUDE_SUBSTEPS
    dh = h / n
    k = np.empty((4, 6))
    tmp = np.empty(6)
    r = np.empty(3)
    b = np.empty(3)
    for j in range(n):
        for st in range(4):
            c_st = 0.0 if st == 0 else (0.5 if st < 3 else 1.0)
            x = (j + c_st) / n  # fraction of the step
            sg = sigma + x * h
            # the quadratic through (0, s0), (1/2, s_mid), (1, s1): Lagrange weights
            w0 = 2.0 * (x - 0.5) * (x - 1.0)
            wm = -4.0 * x * (x - 1.0)
            w1 = 2.0 * x * (x - 0.5)
            for i in range(3):
                b[i] = w0 * samples[0, i] + wm * mid[i] + w1 * samples[3, i]
            moment = w0 * samples[0, 3] + wm * mid[3] + w1 * samples[3, 3]
            c, s_ = math.cos(sg), math.sin(sg)
            s = 1.0 + z1 * c + z2 * s_
            rn = L_c / (z3 * z3 * s)
            r[0] = rn * (c * u1x + s_ * u2x)
            r[1] = rn * (c * u1y + s_ * u2y)
            r[2] = rn * (c * u1z + s_ * u2z)
            dtau = 1.0 / (z3 * z3 * z3 * s * s)
            if st == 0:
                tmp[:] = att
            else:
                a = 0.5 * dh if st < 3 else dh
                for i in range(6):
                    tmp[i] = att[i] + a * k[st - 1, i]
            g = angular_acceleration(r, tmp[:3], b, moment, inertia)
            rates = _rod_rates(tmp[:3], tmp[3:], g, dtau, omega_c)
            for i in range(6):
                k[st, i] = rates[i]
        for i in range(6):
            att[i] += dh / 6.0 * (k[0, i] + 2.0 * k[1, i] + 2.0 * k[2, i] + k[3, i])
    out[Y_U : Y_U + 3] = att[:3]
    out[Y_W : Y_W + 3] = att[3:]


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
        _watch_attitude(sigma, y, L_c, V_c, t_before, t, p, diag, watch)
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
            row[HIST_U : HIST_U + 3] = y[Y_U : Y_U + 3]
            row[HIST_W : HIST_W + 3] = y[Y_W : Y_W + 3] * omega_c
            row[HIST_CONTACTOR] = y[Y_CONTACTOR]
            row[HIST_DIAG : HIST_DIAG + N_DIAG] = diag
            n_saved += 1
        if status != STATUS_CHUNK:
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
def _watch_attitude(
    sigma: float,
    y: np.ndarray,
    L_c: float,
    V_c: float,
    t_before: float,
    t: float,
    p: ForceParameters,
    diag: np.ndarray,
    watch: np.ndarray,
) -> None:
    """After a step of a rigid rod (nothing for the vertical tether): the largest angles, the
    first passage of the horizontal (the tether tumbles), the time closed; then the switch
    control's contactor for the next step (``diag``: the force kernel's last evaluation, at
    the step's end).

    The switch control (in the spirit of Corsi & Iess, Acta Astronautica 48, 2001): the
    libration energy is *high* from above ``switch_off_J`` until it falls below
    ``switch_on_J``; while high, the contactor closes only where the Lorentz torque takes
    energy out of the libration, P = τ_L·(ω − Ω ĥ) < 0 (τ_L = M_I u × (u × B), M_I predicted
    from the current's last lever and the sign of E_m). Opening the contactor alone cannot
    lower the energy of an undamped rod (with no current its libration energy is conserved),
    so a pure on/off-by-energy switch never closes again once open."""
    att = p.attitude
    if not att.rigid:
        return
    r, v = dromo_to_state(sigma, y, L_c, V_c)
    u = y[Y_U : Y_U + 3]
    theta, phi = libration_angles(r, v, u, 1.0 if p.upward else -1.0)
    watch[WATCH_MAX_INPLANE] = max(watch[WATCH_MAX_INPLANE], abs(theta))
    watch[WATCH_MAX_OUTOFPLANE] = max(watch[WATCH_MAX_OUTOFPLANE], abs(phi))
    if abs(theta) >= 0.5 * math.pi and math.isnan(watch[WATCH_TUMBLE_T]):
        watch[WATCH_TUMBLE_T] = t
    watch[WATCH_CLOSED_S] += (t - t_before) * y[Y_CONTACTOR]
    if not att.switch:
        return
    current = diag[DIAG.I_av_A]
    if current != 0.0:
        watch[WATCH_LEVER] = diag[DIAG.current_moment_A_m2] / current
    w = y[Y_W : Y_W + 3] * (V_c / L_c)
    energy = libration_energy(r, v, u, w, att.inertia_kg_m2)
    if energy > att.switch_off_J:
        watch[WATCH_HIGH] = 1.0
    elif energy < att.switch_on_J:
        watch[WATCH_HIGH] = 0.0
    if watch[WATCH_HIGH] < 0.5:
        y[Y_CONTACTOR] = 1.0
        return
    _, _, _, _, _, _, hx, hy, hz, omega = orbit_frame(r, v)
    bx, by, bz = diag[DIAG.B_x_nT], diag[DIAG.B_y_nT], diag[DIAG.B_z_nT]
    ub = u[0] * bx + u[1] * by + u[2] * bz
    # τ_L/M_I ∝ u(u·B) − B; the relative angular velocity ω − Ω ĥ
    power = (
        (u[0] * ub - bx) * (w[0] - omega * hx)
        + (u[1] * ub - by) * (w[1] - omega * hy)
        + (u[2] * ub - bz) * (w[2] - omega * hz)
    )
    lever = watch[WATCH_LEVER] * (1.0 if diag[DIAG.E_m_V_m] > 0.0 else -1.0)
    y[Y_CONTACTOR] = 1.0 if lever * power < 0.0 else 0.0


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
        _normalize(y_x, p.attitude.rigid)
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
        _normalize(best, p.attitude.rigid)
        best_h = h
    return best_h, best


@njit(cache=True)
def dtau_dsigma(sigma: float, y: np.ndarray) -> float:
    s = 1.0 + y[1] * math.cos(sigma) + y[2] * math.sin(sigma)
    return 1.0 / (y[3] ** 3 * s * s)
