"""The optimization module's samples of a circular orbit: PROFILE_ANOMALY points around it ×
PROFILE_ROTATION times across a day, placed as the averaged model places its own at e = 0
(:mod:`baretether.mission.averaged_kernels`)."""

from __future__ import annotations

import math

import numpy as np

from baretether.constants import EARTH_RADIUS_M, SECONDS_PER_DAY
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
    o = ctx.mission.orbit
    y = initial_state(ctx, circular=True)
    a0 = EARTH_RADIUS_M + o.initial_altitude_km * 1e3
    y[:3] *= math.sqrt((EARTH_RADIUS_M + altitude_m) / a0)  # h ∝ √a
    ts, rs, vs = _day_samples(t_node, y)
    return ts, rs, vs


@njit(cache=True)
def _day_samples(t_node: float, y: np.ndarray):
    orbit = mean_orbit(y)
    n_a, n_r = PROFILE_ANOMALY, PROFILE_ROTATION
    ts, rs, vs = np.empty(n_a * n_r), np.empty((n_a * n_r, 3)), np.empty((n_a * n_r, 3))
    for j in range(n_r):
        for k in range(n_a):
            i = j * n_a + k
            orbit_point(orbit, anomaly_node(j, k, n_a, n_r), False, rs[i], vs[i])
            ts[i] = t_node + j * (SECONDS_PER_DAY / n_r)
    return ts, rs, vs
