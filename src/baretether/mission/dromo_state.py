"""DROMO's variables (:mod:`baretether.mission.dromo` gives the equations): the state's layout,
the saved history's and the attitude watch's, the propagation's status codes, the ideal frame
from its quaternion, and Cartesian ↔ DROMO."""

from __future__ import annotations

import math

import numpy as np

from baretether.constants import MU_EARTH_M3_S2
from baretether.environment.time import inclination_of
from baretether.jit import njit
from baretether.mission.diagnostics import N_DIAG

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


@njit(cache=True, refcount=False)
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


@njit(cache=True, refcount=False)
def orbit_inclination(y: np.ndarray) -> float:
    """The osculating inclination [rad] of a DROMO state: from k = ĥ of the ideal frame,
    k_z = 1 − 2(η₁² + η₂²)."""
    return inclination_of(1.0 - 2.0 * (y[4] ** 2 + y[5] ** 2))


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
