"""Element-set histories made by the project's own propagation, in the drag fit's convention
(for tests of the fit and its benchmark: issue 44).

The averaged model's natural decay of a known C_D A/M from a given orbit; each element set is a
state whose mean a (the fit's reduction, :func:`baretether.studies.drag_fit.
mean_semi_major_axis_m`) is the run's mean a at that epoch, plus a stated Gaussian noise. Such
histories test the fit's statistics (recovery, intervals, outliers, changes), not the physics:
the model that makes them is the model that fits them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from datetime import datetime, timedelta

import numpy as np

from baretether.config import Mission
from baretether.constants import MU_EARTH_M3_S2
from baretether.tle import ElementSet


def set_with_mean_a(
    number: str,
    when: datetime,
    r: Sequence[float] | np.ndarray,
    v: Sequence[float] | np.ndarray,
    target_m: float,
) -> ElementSet:
    """An element set at (r, v) with |v| scaled so that its mean a is ``target_m`` [m]
    (δa = 2a²v δv/μ, three Newton steps)."""
    from baretether.studies.drag_fit import mean_semi_major_axis_m

    r_arr, v_arr = np.asarray(r, dtype=float), np.asarray(v, dtype=float)
    for _ in range(3):
        a = mean_semi_major_axis_m(ElementSet(number, when, tuple(r_arr), tuple(v_arr)))
        speed = float(np.linalg.norm(v_arr))
        v_arr = v_arr * (1.0 + (target_m - a) * MU_EARTH_M3_S2 / (2.0 * a * a * speed * speed))
    return ElementSet(number, when, tuple(r_arr), tuple(v_arr))


def synthetic_history(
    base: Mission,
    days: Sequence[float],
    coefficients: Sequence[float],
    noise_m: float = 0.0,
    seed: int = 0,
    bad: tuple[int, float] | None = None,
    angles_deg: tuple[float, float, float, float] = (51.6, 20.0, 30.0, 0.0),
) -> list[ElementSet]:
    """Element sets at ``days`` (from ``base``'s start) of a natural decay from ``base``'s
    semi-major axis and eccentricity (inclination, node, perigee, true anomaly
    ``angles_deg``) whose C_D A/M is ``coefficients[k]`` from ``days[k]`` to ``days[k + 1]``;
    each set's mean a plus N(0, ``noise_m``) (generator ``seed``); ``bad``: (index, metres) of
    a set whose mean a is off by that much besides."""
    from baretether.environment.time import elements_to_state
    from baretether.mission.deorbit import run_natural
    from baretether.studies.drag_fit import arc_mission, mean_semi_major_axis_m

    rng = np.random.default_rng(seed)
    r0, v0 = elements_to_state(base.orbit.semi_major_axis_m, base.orbit.e,
                               *(math.radians(x) for x in angles_deg))  # fmt: skip
    first = ElementSet("99999", base.start, tuple(r0), tuple(v0))
    truth = [set_with_mean_a("99999", first.epoch, r0, v0, mean_semi_major_axis_m(first))]
    history = [truth[0]]
    names = ("inclination_deg", "raan_deg", "arg_perigee_deg", "true_anomaly_deg")
    for k in range(len(days) - 1):
        span = float(days[k + 1] - days[k])
        c = run_natural(arc_mission(base, truth[-1], span, coefficients[k])).columns
        angles = [math.radians(c[n][-1]) for n in names]
        a_end = float(c["semi_major_axis_km"][-1]) * 1e3
        r, v = elements_to_state(a_end, float(c["eccentricity"][-1]), *angles)
        when = truth[-1].epoch + timedelta(days=span)
        exact = set_with_mean_a("99999", when, r, v, a_end)
        truth.append(exact)
        offset = float(rng.normal(0.0, noise_m)) if noise_m else 0.0
        if bad is not None and bad[0] == k + 1:
            offset += bad[1]
        target = mean_semi_major_axis_m(exact) + offset
        history.append(set_with_mean_a("99999", when, exact.position_m, exact.velocity_m_s,
                                       target))  # fmt: skip
    return history
