"""The deorbit window: the design profiles sampled when the deorbit passes each altitude, on the
mission's own orbit, iterated until the deorbit time they give moves less than 1 %.

BETsMA's optimization module samples the environment on the mission's first day, from the
initial (apogee) altitude to the final altitude, and the decay has the Lorentz drag alone
(:func:`baretether.design.profiles.daily_profiles` without a window: the "first-day" estimate).
A deorbit of months flies through seasons, a changing solar cycle, a local time of the orbit's
plane that drifts with the Sun (≈ 1°/day) and with J2 (dΩ/dt, manual eq. 66), and air drag;
the first day sees none of it, and its estimate was off by −28 % to +26 % when flown (issue 39).

Here (the "window" estimate):

- the nodes run from the mission's mean orbit, H₀ = a₀ − R_E (the J2 mean elements of its
  start), down to where the propagators stop: the perigee radius a(1 − e₀) (plus the J2
  short-period radius at its lowest with J2, :func:`baretether.mission.averaged_kernels.stop_gap`)
  at the final radius, e held at its start;
- a reference design's decay gives the passage time of each node, t(H) = ∫_H^{H₀} dt/dH' dH'
  (:func:`baretether.design.table.seconds_per_metre`: Lorentz and air drag), and the node's
  PROFILE_ROTATION sample times are spread over the days the deorbit spends in the node's band
  (H ± ΔH/2), each at the same fraction of a day as the first-day samples (the Earth's rotation
  under the orbit is sampled as before), the orbit's plane turned by the node's drift
  ΔΩ(t) = ∫ dΩ/dt dt at each;
- the profiles are sampled again from the new passage times until the reference's deorbit time
  moves less than :data:`CONSISTENCY` (:func:`consistent_profiles`), each new window from a
  blend of the fresh and the previous decay rates (:data:`RELAXATION`).

Why :data:`WINDOW_ROTATIONS` and the blend: where the decay rate depends on *when* a band is
passed, the plain iteration does not settle. On Cryosat's 92° orbit (docs/validation.md) the
plane's local time drifts ≈ 1°/day and the electron density of a band follows it steeply, so a
month's shift of a passage moves the band's rate by half; with 12 samples a node the chosen
design's deorbit time jumped between 635 and 781 days from one sampling to the next (flown:
665). With 48 samples a node and the half-and-half blend it settles within 657–704 days
(0.99 of the flown at the stop), while the manual's example and CBERS 2, which settled before,
settle as before (1.007 and 0.982 of the flown).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from scipy.integrate import cumulative_trapezoid

from baretether.config import Mission
from baretether.constants import EARTH_RADIUS_M, SECONDS_PER_DAY
from baretether.design.profiles import (
    DailyProfiles,
    DeorbitWindow,
    altitude_integral,
    altitude_nodes,
    daily_profiles,
)
from baretether.design.table import tape_seconds_per_metre
from baretether.mission.averaged import initial_state
from baretether.mission.averaged_kernels import (
    PROFILE_ROTATION,
    j2_radius_offset,
    j2_secular_rates,
    mean_orbit,
)
from baretether.mission.context import MissionContext
from baretether.mission.sampling import initial_plane

CONSISTENCY = 0.01
"""The window is consistent when the reference's deorbit time moves less than 1 %."""
MAX_ITERATIONS = 6
WINDOW_ROTATIONS = 4
"""Samples a node in a deorbit window: this many times PROFILE_ROTATION (each cycle of the
Earth's rotation phases on its own days of the node's band: module doc)."""
RELAXATION = 0.5
"""The weight of the fresh decay rate in the next window's (module doc): half-and-half damps
the period-two oscillation of a phase-sensitive window."""


class TapeDesign(NamedTuple):
    """The reference design of a window: its mission (circuit and tether fields) and tape [m]."""

    mission: Mission
    length_m: float
    width_m: float
    thickness_m: float


class ConsistentProfiles(NamedTuple):
    """:func:`consistent_profiles`' answer."""

    profiles: DailyProfiles
    window: DeorbitWindow | None
    """Where the profiles were sampled (None: the start's)."""
    deorbit_times_days: list[float]
    """The reference's deorbit time at each iteration (the first on the start's profiles)."""
    converged: bool


def mission_nodes(ctx: MissionContext) -> np.ndarray:
    """The altitude nodes of the mission's own orbit (module doc): from a₀ − R_E of its mean
    elements down to the mean altitude at which its perigee reaches the final radius."""
    m = ctx.mission
    orbit = mean_orbit(initial_state(ctx, circular=False))
    a0, e0 = orbit.a, min(orbit.e, 0.5)
    r_final = EARTH_RADIUS_M + m.orbit.final_altitude_m
    a_end = r_final / (1.0 - e0)
    if m.models.j2:  # the propagators stop on the lowest actual radius (stop_gap)
        cos_i = orbit.W[2]
        sin_i = math.sqrt(max(0.0, 1.0 - cos_i * cos_i))
        for _ in range(3):
            offset = j2_radius_offset(a_end * (1.0 - e0 * e0), cos_i, sin_i)
            a_end = (r_final - offset) / (1.0 - e0)
    top, bottom = a0 - EARTH_RADIUS_M, a_end - EARTH_RADIUS_M
    if top <= bottom:  # nothing to descend: the first-day nodes, BETsMA's
        return altitude_nodes(m.orbit.final_altitude_m, m.orbit.initial_altitude_km * 1e3)
    return altitude_nodes(bottom, top)


def start_window(ctx: MissionContext, altitudes_m: np.ndarray) -> DeorbitWindow:
    """The first day at every node (the iteration's start)."""
    day = ctx.t0 + np.arange(PROFILE_ROTATION) * (SECONDS_PER_DAY / PROFILE_ROTATION)
    times = np.tile(day, (altitudes_m.size, 1))
    raan, inclination = initial_plane(ctx)
    return DeorbitWindow(
        altitudes_m, times, np.full_like(times, raan), np.full_like(times, inclination)
    )


def passage_window(
    ctx: MissionContext, prof: DailyProfiles, dt_dh: np.ndarray, rotations: int = WINDOW_ROTATIONS
) -> DeorbitWindow | None:
    """The window of a decay dt/dH [s/m] at the profiles' nodes (module doc), the plane's
    inclination changed by the profiles' di/dH and its node drifting by J2 at that inclination,
    ``rotations`` × PROFILE_ROTATION samples a node; None when it never descends (no current
    and no drag at a node)."""
    if not np.all(np.isfinite(dt_dh)):
        return None
    H = prof.altitudes_m

    def from_top(y: np.ndarray) -> np.ndarray:  # ∫_H^{H₀} y dH' at each node
        below = cumulative_trapezoid(y, H, initial=0.0)
        return below[-1] - below

    passage = from_top(dt_dh)  # t(H) from the start, falling with H
    raan0, incl0 = initial_plane(ctx)
    inclination = incl0 - from_top(prof.inclination_per_metre)
    m = ctx.mission
    rate = np.zeros_like(H)
    if m.models.j2:
        e0 = min(mean_orbit(initial_state(ctx, circular=False)).e, 0.5)
        rate = np.array([
            j2_secular_rates(EARTH_RADIUS_M + x, e0, math.cos(i))[0]
            for x, i in zip(H, inclination, strict=True)
        ])  # fmt: skip
    raan = raan0 + from_top(rate * dt_dh)  # Ω when the node is passed
    half = 0.5 * (H[1] - H[0])
    samples = PROFILE_ROTATION * rotations
    day_fraction = (np.arange(samples) % PROFILE_ROTATION) / PROFILE_ROTATION
    times = np.empty((H.size, samples))
    planes = np.empty((2, H.size, samples))
    for a, x in enumerate(H):
        start = float(np.interp(min(x + half, H[-1]), H, passage))
        end = float(np.interp(max(x - half, H[0]), H, passage))
        whole_days = math.floor((end - start) / SECONDS_PER_DAY)
        offsets = np.floor(np.arange(samples) * whole_days / samples)
        since = start + (offsets + day_fraction) * SECONDS_PER_DAY  # the rotation phases kept
        times[a] = ctx.t0 + since
        for k, angle in enumerate(
            (raan, inclination)
        ):  # at each sample's time (t rises as H falls)
            planes[k, a] = np.interp(since, passage[::-1], angle[::-1])
    return DeorbitWindow(H, times, planes[0], planes[1])


def consistent_profiles(
    ctx: MissionContext, hollow_cathodes: int, reference: TapeDesign,
    start: DailyProfiles | None = None, samplings: int = MAX_ITERATIONS,
    rotations: int = WINDOW_ROTATIONS,
) -> ConsistentProfiles:  # fmt: skip
    """The profiles of the reference design's own deorbit window (module doc), from ``start``
    (default: the first day at the mission's nodes), sampled again until its deorbit time moves
    less than :data:`CONSISTENCY` (at most ``samplings`` times), ``rotations`` ×
    PROFILE_ROTATION samples a node."""
    if start is None:
        start = daily_profiles(ctx, hollow_cathodes, start_window(ctx, mission_nodes(ctx)))
    prof, window = start, None
    rate = _dt_dh(prof, reference)
    times = [_days(rate, prof)]
    for k in range(samplings):
        new = passage_window(ctx, prof, rate, rotations)
        if new is None:  # the reference never descends on these profiles: they stay
            return ConsistentProfiles(prof, window, times, False)
        window, prof = new, daily_profiles(ctx, hollow_cathodes, new)
        fresh = _dt_dh(prof, reference)
        times.append(_days(fresh, prof))
        if abs(times[-1] / times[-2] - 1.0) < CONSISTENCY:
            return ConsistentProfiles(prof, window, times, True)
        # the start's rate is the first day's: not blended
        rate = fresh if k == 0 else RELAXATION * fresh + (1.0 - RELAXATION) * rate
    return ConsistentProfiles(prof, window, times, False)


def _dt_dh(prof: DailyProfiles, d: TapeDesign) -> np.ndarray:
    return tape_seconds_per_metre(d.mission, prof, d.length_m, d.width_m, d.thickness_m)


def _days(dt_dh: np.ndarray, prof: DailyProfiles) -> float:
    """The deorbit time [days] of a decay dt/dH [s/m] on the profiles' nodes."""
    return float(altitude_integral(dt_dh, prof.altitudes_m)) / SECONDS_PER_DAY
