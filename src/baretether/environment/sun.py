"""The Sun's direction and the Earth's shadow, for emission schedules and tape temperature.

Solar position: the low-precision formulas of the Astronomical Almanac (section C, "Low precision
formulas for the Sun"; also Meeus, *Astronomical Algorithms*, ch. 25, simplified), good to 0.01°
between 1950 and 2050, with n = t/86400 days from J2000 (UTC for TT: < 70 s, 0.0008°):

    L = 280.460° + 0.9856474° n,   g = 357.528° + 0.9856003° n
    λ = L + 1.915° sin g + 0.020° sin 2g,   ε = 23.439° − 0.0000004° n
    ŝ = (cos λ, cos ε sin λ, sin ε sin λ)  (mean equator and equinox of date ≈ GEI)
    R = 1.00014 − 0.01671 cos g − 0.00014 cos 2g  [AU]

Shadow: a cylinder of the Earth's radius behind the Earth (the penumbra, ~10 s of a LEO
eclipse, is ignored): the point r is in eclipse when r·ŝ < 0 and |r − (r·ŝ)ŝ| < R_E.
"""

from __future__ import annotations

import math

import numpy as np

from baretether.constants import EARTH_RADIUS_M, SECONDS_PER_DAY
from baretether.jit import njit


@njit(cache=True, refcount=False)
def sun_direction(t: float) -> tuple[float, float, float, float]:
    """(ŝ_x, ŝ_y, ŝ_z, distance [AU]) of the Sun at t [s since J2000], GEI."""
    n = t / SECONDS_PER_DAY
    L = math.radians((280.460 + 0.9856474 * n) % 360.0)
    g = math.radians((357.528 + 0.9856003 * n) % 360.0)
    lam = L + math.radians(1.915) * math.sin(g) + math.radians(0.020) * math.sin(2.0 * g)
    eps = math.radians(23.439 - 0.0000004 * n)
    distance = 1.00014 - 0.01671 * math.cos(g) - 0.00014 * math.cos(2.0 * g)
    s = math.sin(lam)
    return math.cos(lam), math.cos(eps) * s, math.sin(eps) * s, distance


@njit(cache=True, refcount=False)
def in_sunlight(r: np.ndarray, t: float) -> bool:
    """True unless the GEI position r [m] is inside the Earth's cylindrical shadow at t."""
    sx, sy, sz, _ = sun_direction(t)
    along = r[0] * sx + r[1] * sy + r[2] * sz
    if along >= 0.0:
        return True
    px, py, pz = r[0] - along * sx, r[1] - along * sy, r[2] - along * sz
    return px * px + py * py + pz * pz >= EARTH_RADIUS_M * EARTH_RADIUS_M


@njit(cache=True)
def sunlit_many(rs: np.ndarray, ts: np.ndarray) -> np.ndarray:
    """1.0 where the GEI positions ``rs[k]`` [m] are in sunlight at ``ts[k]``, else 0.0."""
    out = np.empty(ts.size)
    for k in range(ts.size):
        out[k] = 1.0 if in_sunlight(rs[k], ts[k]) else 0.0
    return out
