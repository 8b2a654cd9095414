"""The rigid rod's kernels inside DROMO (physics.attitude's rod; :mod:`baretether.mission.dromo`
gives the state): the attitude's rates, its substeps inside an orbit step, the torque samples
the force kernel leaves, and the watch after each step with the switch control."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from baretether.jit import njit
from baretether.mission.diagnostics import DIAG
from baretether.mission.dromo_state import (
    WATCH_CLOSED_S,
    WATCH_HIGH,
    WATCH_LEVER,
    WATCH_MAX_INPLANE,
    WATCH_MAX_OUTOFPLANE,
    WATCH_TUMBLE_T,
    Y_CONTACTOR,
    Y_U,
    Y_W,
    dromo_to_state,
    frame_columns,
)
from baretether.mission.perturbations import ForceParameters
from baretether.physics.attitude import (
    angular_acceleration,
    libration_angles,
    libration_energy,
    orbit_frame,
)


@njit(cache=True, refcount=False)
def attitude_rates(
    y: np.ndarray,
    r: np.ndarray,
    diag: np.ndarray,
    inertia: float,
    dtau: float,
    omega_c: float,
    torque: np.ndarray,
    dy: np.ndarray,
) -> None:
    """du/dσ and dω/dσ of the rod (module doc) into ``dy``: gravity gradient and the Lorentz
    torque of the current's first moment about G (``diag``, filled by the force kernel;
    ``torque``: four entries of scratch, so nothing is allocated)."""
    sample_torque(diag, torque)
    u = y[Y_U : Y_U + 3]
    g = angular_acceleration(r, u, torque[:3], torque[3], inertia)
    rates = rod_rates(u, y[Y_W : Y_W + 3], g, dtau, omega_c)
    for i in range(6):
        dy[Y_U + i] = rates[i]


@njit(cache=True, refcount=False)
def rod_rates(u: np.ndarray, w: np.ndarray, g: tuple, dtau: float, omega_c: float):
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


@njit(cache=True, refcount=False)
def sample_torque(diag: np.ndarray, out: np.ndarray) -> None:
    """B [T] (GEI) and the current's first moment from the force kernel's diagnostics (zero
    when no field was computed: no Lorentz force)."""
    out[0] = diag[DIAG.B_x_nT] * 1e-9
    out[1] = diag[DIAG.B_y_nT] * 1e-9
    out[2] = diag[DIAG.B_z_nT] * 1e-9
    out[3] = diag[DIAG.current_moment_A_m2]
    if not math.isfinite(out[0]):
        out[:] = 0.0


class RodWork(NamedTuple):
    """Scratch of :func:`attitude_substeps` (allocated once a propagation, so the step
    allocates nothing): the stages' mean sample, the attitude (u, ω), its stage rates, a stage
    attitude, the position and the field."""

    mid: np.ndarray
    att: np.ndarray
    k: np.ndarray
    tmp: np.ndarray
    r: np.ndarray
    b: np.ndarray


@njit(cache=True)
def rod_work() -> RodWork:
    """Fresh :class:`RodWork`."""
    return RodWork(
        np.empty(4), np.empty(6), np.empty((4, 6)), np.empty(6), np.empty(3), np.empty(3)
    )


@njit(cache=True, refcount=False)
def attitude_substeps(
    sigma: float,
    y: np.ndarray,
    h: float,
    L_c: float,
    V_c: float,
    inertia: float,
    samples: np.ndarray,
    rw: RodWork,
    out: np.ndarray,
) -> None:
    """The rod's u, ω over [σ, σ + h] by RK4 substeps (:data:`ATTITUDE_SUBSTEPS`) into ``out``:
    the position on the Kepler orbit of the step's initial elements, the field and the current
    moment by the quadratic through the stages' values at 0, h/2 (mean of stages 2 and 3), h."""
    omega_c = V_c / L_c
    z1, z2, z3 = y[1], y[2], y[3]
    u1x, u1y, u1z, u2x, u2y, u2z, _, _, _ = frame_columns(y[4], y[5], y[6], y[7])
    mid, att, k, tmp, r, b = rw
    for i in range(4):
        mid[i] = 0.5 * (samples[1, i] + samples[2, i])
    for i in range(3):
        att[i] = y[Y_U + i]
        att[3 + i] = y[Y_W + i]
    n = ATTITUDE_SUBSTEPS
    dh = h / n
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
                for i in range(6):
                    tmp[i] = att[i]
            else:
                a = 0.5 * dh if st < 3 else dh
                for i in range(6):
                    tmp[i] = att[i] + a * k[st - 1, i]
            g = angular_acceleration(r, tmp[:3], b, moment, inertia)
            rates = rod_rates(tmp[:3], tmp[3:], g, dtau, omega_c)
            for i in range(6):
                k[st, i] = rates[i]
        for i in range(6):
            att[i] += dh / 6.0 * (k[0, i] + 2.0 * k[1, i] + 2.0 * k[2, i] + k[3, i])
    for i in range(3):
        out[Y_U + i] = att[i]
        out[Y_W + i] = att[3 + i]


@njit(cache=True)
def watch_attitude(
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
