"""Perturbing accelerations (numba, GEI, SI): J2, air drag, Lorentz drag on the tether.

- J2 (manual eq. 13): a = μ J2 R_E² / r⁷ · (x(6z² − 3/2(x²+y²)), y(6z² − 3/2(x²+y²)),
  z(3z² − 9/2(x²+y²))).
- Air drag (manual eqs. 10–12): a = −½ ρ C_D (A_sat + A_tether)/M v_rel |v_rel|,
  v_rel = v − ω_E × r, A_tether = 2wL/π (the mean frontal area of a tape of random attitude about
  the vertical), C_D = 2.2.
- Lorentz drag (manual eqs. 7–9): a = I_av L (u_t × B)/M with u_t = ±r̂ the fixed tether
  direction (or the librating rod's axis, physics.attitude) and I_av signed along u_t (see
  :mod:`baretether.physics.current`).

Each returns its three GEI components as a tuple: no array is allocated in the force evaluation,
which runs four times per DROMO step (issue 19).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from baretether.constants import (
    DRAG_COEFFICIENT,
    EARTH_RADIUS_M,
    EARTH_ROTATION_RAD_S,
    J2_EARTH,
    MU_EARTH_M3_S2,
)
from baretether.jit import njit


@njit(cache=True, refcount=False)
def j2_acceleration(r: np.ndarray) -> tuple[float, float, float]:
    """J2 acceleration [m/s²] at GEI position r [m] (manual eq. 13)."""
    x, y, z = r[0], r[1], r[2]
    rho2 = x * x + y * y
    r2 = rho2 + z * z
    rn = math.sqrt(r2)
    k = MU_EARTH_M3_S2 * J2_EARTH * EARTH_RADIUS_M**2 / (r2 * r2 * r2 * rn)
    c = 6.0 * z * z - 1.5 * rho2
    return k * x * c, k * y * c, k * z * (3.0 * z * z - 4.5 * rho2)


@njit(cache=True, refcount=False)
def drag_acceleration(
    r: np.ndarray, v: np.ndarray, rho: float, area_over_mass: float
) -> tuple[float, float, float]:
    """Air-drag acceleration [m/s²] for density ρ and (A_sat + A_tether)/M [m²/kg]."""
    rel0 = v[0] + EARTH_ROTATION_RAD_S * r[1]
    rel1 = v[1] - EARTH_ROTATION_RAD_S * r[0]
    rel2 = v[2]
    speed = math.sqrt(rel0 * rel0 + rel1 * rel1 + rel2 * rel2)
    k = -0.5 * rho * DRAG_COEFFICIENT * area_over_mass * speed
    return k * rel0, k * rel1, k * rel2


@njit(cache=True, refcount=False)
def lorentz_acceleration(
    ux: float,
    uy: float,
    uz: float,
    bx: float,
    by: float,
    bz: float,
    signed_current_A: float,
    length_m: float,
    mass_kg: float,
) -> tuple[float, float, float]:
    """I_av L (u × B)/M [m/s²] along the tether's unit axis u (GEI): ±r̂ for the vertical
    tether (upward or downward deployment), the rod's direction when it librates."""
    k = signed_current_A * length_m / mass_kg
    return (
        k * (uy * bz - uz * by),
        k * (uz * bx - ux * bz),
        k * (ux * by - uy * bx),
    )


def tether_frontal_area_m2(width_m: float, length_m: Any) -> Any:
    """2wL/π (manual eq. 12); ``length_m`` a number or an array of lengths."""
    return 2.0 * width_m * length_m / math.pi
