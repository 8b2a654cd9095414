"""The optimization module's samples of a circular orbit: PROFILE_ANOMALY points around it ×
PROFILE_ROTATION times, placed as the averaged model places its own at e = 0
(:mod:`baretether.mission.averaged_kernels`): across the first day (BETsMA's profiles), or at
given times with the orbit's plane turned by the node's J2 drift (the deorbit window's)."""

from __future__ import annotations

import math

import numpy as np

from baretether.constants import EARTH_RADIUS_M, MU_EARTH_M3_S2, SECONDS_PER_DAY
from baretether.jit import njit
from baretether.mission.averaged import initial_state
from baretether.mission.averaged_kernels import (
    PROFILE_ANOMALY,
    PROFILE_ROTATION,
    anomaly_node,
    mean_orbit,
    orbit_point,
)
from baretether.mission.context import MissionContext


def orbit_day_samples(
    ctx: MissionContext, t_node: float, altitude_m: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(times, r, v) of the averaging samples of the circular orbit at ``altitude_m`` in the
    mission's initial plane: PROFILE_ANOMALY points around it × PROFILE_ROTATION times across the
    day from ``t_node`` (placed as :func:`averaged_rates` places its own, at e = 0)."""
    times = t_node + np.arange(PROFILE_ROTATION) * (SECONDS_PER_DAY / PROFILE_ROTATION)
    raan, inclination = initial_plane(ctx)
    n = PROFILE_ROTATION
    return orbit_samples(ctx, altitude_m, times, np.full(n, raan), np.full(n, inclination))


def initial_plane(ctx: MissionContext) -> tuple[float, float]:
    """(Ω, i) [rad] of the circular orbit the samples start from (BETsMA's, at the initial
    altitude: :func:`baretether.mission.averaged.initial_state`)."""
    y = initial_state(ctx, circular=True)
    hx, hy, hz = y[0], y[1], y[2]
    return math.atan2(hx, -hy), math.atan2(math.hypot(hx, hy), hz)


def orbit_samples(
    ctx: MissionContext,
    altitude_m: float,
    times_s: np.ndarray,
    raan_rad: np.ndarray,
    inclination_rad: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(times, r, v): PROFILE_ANOMALY points around the circular orbit at ``altitude_m`` at each
    of the ``times_s`` (PROFILE_ROTATION of them, or a multiple in a deorbit window), in the
    plane (Ω, i) given at each: its angular momentum
    h = √(μa) (sin i sin Ω, −sin i cos Ω, cos i)."""
    del ctx  # the plane is given: kept for the callers' symmetry with orbit_day_samples
    a = EARTH_RADIUS_M + altitude_m
    arrays = (
        np.ascontiguousarray(x, dtype=np.float64) for x in (times_s, raan_rad, inclination_rad)
    )
    return _samples(*arrays, a)


@njit(cache=True)
def _samples(times: np.ndarray, raan: np.ndarray, incl: np.ndarray, a: float):
    n_a, n_r = PROFILE_ANOMALY, times.size
    ts, rs, vs = np.empty(n_a * n_r), np.empty((n_a * n_r, 3)), np.empty((n_a * n_r, 3))
    y = np.zeros(7)
    h = math.sqrt(MU_EARTH_M3_S2 * a)
    for j in range(n_r):
        si = math.sin(incl[j])
        y[0] = h * si * math.sin(raan[j])
        y[1] = -h * si * math.cos(raan[j])
        y[2] = h * math.cos(incl[j])
        orbit = mean_orbit(y)
        for k in range(n_a):
            i = j * n_a + k
            orbit_point(orbit, anomaly_node(j, k, n_a, n_r), False, rs[i], vs[i])
            ts[i] = times[j]
    return ts, rs, vs
