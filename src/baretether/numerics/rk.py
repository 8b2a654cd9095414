"""Runge–Kutta step formulas, one error norm and one step-size controller, as numba helpers.

A propagator evaluates its own right-hand side at the stage states these helpers build and
combines the stage rates with them; the helpers never receive the right-hand side (numba's cache
misses when a jitted function is passed as an argument: measured, docs/architecture.md).

- RK4: the classical fourth-order method (Kutta 1901; Hairer, Nørsett & Wanner, *Solving
  Ordinary Differential Equations I*, §II.1, Table 1.2): stages at 0, h/2, h/2, h, weights
  1/6, 1/3, 1/3, 1/6.
- DOPRI5: Dormand–Prince 5(4) (Dormand & Prince, J. Comput. Appl. Math. 6, 19–26, 1980),
  seven stages (FSAL), the fifth-order solution propagated, the fourth-order one for the error.
- BS3: Bogacki–Shampine 3(2) (Appl. Math. Lett. 2, 321–325, 1989; scipy's RK23), four stages
  (FSAL), the third-order solution propagated.
"""

from __future__ import annotations

import math

import numpy as np

from baretether.jit import njit

DOPRI5_C = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0])
DOPRI5_A = np.array(
    [
        [0, 0, 0, 0, 0, 0],
        [1 / 5, 0, 0, 0, 0, 0],
        [3 / 40, 9 / 40, 0, 0, 0, 0],
        [44 / 45, -56 / 15, 32 / 9, 0, 0, 0],
        [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0, 0],
        [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656, 0],
        [35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84],
    ]
)
DOPRI5_B5 = np.array([35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0])
DOPRI5_B4 = np.array(
    [5179 / 57600, 0, 7571 / 16695, 393 / 640, -92097 / 339200, 187 / 2100, 1 / 40]
)
DOPRI5_STAGES = 7

BS3_C = (0.0, 0.5, 0.75, 1.0)
"""BS3's stage times: k2 at y + h/2 k1, k3 at y + 3h/4 k2, k4 (FSAL) at the solution."""


@njit(refcount=False)
def stage_state(y: np.ndarray, a: float, k: np.ndarray, out: np.ndarray) -> None:
    """out = y + a k (a = the stage's coefficient times h), in place (nothing returned: a
    kernel without reference counts must not hand back an array it was lent)."""
    for i in range(y.size):
        out[i] = y[i] + a * k[i]


@njit(refcount=False)
def rk4_solution(
    y: np.ndarray,
    h: float,
    k1: np.ndarray,
    k2: np.ndarray,
    k3: np.ndarray,
    k4: np.ndarray,
    out: np.ndarray,
) -> None:
    """out = y + h/6 (k1 + 2 k2 + 2 k3 + k4), in place."""
    for i in range(y.size):
        out[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


@njit
def dopri5_stage_state(y: np.ndarray, h: float, k: np.ndarray, stage: int) -> np.ndarray:
    """The state of DOPRI5's stage ``stage``: y + h Σ_j a_ij k_j over the earlier stages (rows
    of k)."""
    yi = y.copy()
    for j in range(stage):
        yi += h * DOPRI5_A[stage, j] * k[j]
    return yi


@njit
def dopri5_solution(y: np.ndarray, h: float, k: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(the fifth-order solution, the error estimate y5 − y4) from the seven stage rates."""
    y5 = y.copy()
    err = np.zeros(y.size)
    for i in range(DOPRI5_STAGES):
        y5 += h * DOPRI5_B5[i] * k[i]
        err += h * (DOPRI5_B5[i] - DOPRI5_B4[i]) * k[i]
    return y5, err


@njit
def bs3_solution(
    y: np.ndarray, h: float, k1: np.ndarray, k2: np.ndarray, k3: np.ndarray
) -> np.ndarray:
    """BS3's third-order solution y + h (2/9 k1 + 1/3 k2 + 4/9 k3)."""
    return y + h * (2.0 / 9.0 * k1 + 1.0 / 3.0 * k2 + 4.0 / 9.0 * k3)


@njit
def bs3_error(
    h: float, k1: np.ndarray, k2: np.ndarray, k3: np.ndarray, k4: np.ndarray
) -> np.ndarray:
    """BS3's error estimate (third- minus second-order solution), k4 at the solution."""
    return h * (-5.0 / 72.0 * k1 + 1.0 / 12.0 * k2 + 1.0 / 9.0 * k3 - 0.125 * k4)


@njit
def error_ratio(err: np.ndarray, scale: np.ndarray, block: int, tolerance: float = 1.0) -> float:
    """The step's error against its tolerance, ≤ 1 to accept: the largest, over consecutive
    blocks of ``block`` components of ``err`` (as many blocks as ``scale`` has), of the block's
    Euclidean norm over its scale, divided by ``tolerance`` (block 1: the componentwise max norm
    of Hairer et al. §II.4; block 3: a vector's length, frame-independent). NaN when any block
    is NaN (a state gone bad must be rejected, not hidden by the max)."""
    ratio = 0.0
    for b in range(scale.size):
        s = 0.0
        for i in range(b * block, (b + 1) * block):
            s += err[i] * err[i]
        r = math.sqrt(s) / scale[b]
        if math.isnan(r):
            return math.nan
        ratio = max(ratio, r)
    return ratio / tolerance


@njit
def step_factor(ratio: float, exponent: float) -> float:
    """The factor on the next step: 0.9 ratio^exponent (exponent −1/(q+1) for an error of
    order q), kept within [0.2, 5] (Hairer et al., eq. II.4.13); 5 for an error of 0, 0.2 for a
    NaN error."""
    if math.isnan(ratio):
        return 0.2
    if ratio <= 0.0:
        return 5.0
    return min(5.0, max(0.2, 0.9 * ratio**exponent))
