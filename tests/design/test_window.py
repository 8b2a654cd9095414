"""The design estimate on the deorbit's own window (baretether.design.window) against the
propagator that flies the design (issue 39, item 1).

Source of truth: the averaged model (mean elements with the solar record, J2, drag, the
inclination's change; itself checked against DROMO to < 1 % on the seven comparison cases of
docs/validation.md), which nobody tuned to the estimate. Measured 2026-12-24 (deorbit time,
estimate/flown): the manual's example, chosen design 0.975, its grid 0.87–1.17 (median 0.974;
BETsMA's first-day estimate 1.22–1.74); CBERS 2 (TLE, drag, J2, 98.4°) chosen 0.978, first
day 0.93–1.99; Cryosat chosen 0.931.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from baretether.config import mission_from_toml, with_overrides
from baretether.design.optimize import optimize
from baretether.design.window import TapeDesign, consistent_profiles, mission_nodes
from baretether.examples import example_text
from baretether.mission.context import MissionContext
from baretether.mission.deorbit import run_deorbit


def _flown(m, length_km: float, width_cm: float):
    return run_deorbit(
        with_overrides(
            m, ['numerics.integrator="averaged"', f"tether.length_km={length_km!r}",
                f"tether.width_cm={width_cm!r}"],
        )
    )  # fmt: skip


@pytest.fixture(scope="module")
def manual():
    m = mission_from_toml(example_text("betsma_manual"))
    return m, optimize(m)


def test_the_chosen_design_flies_as_estimated(manual) -> None:
    """Issue 39's goal: the chosen design's deorbit time within 5 % of the averaged model's
    (the first-day estimate of BETsMA was 28 % off: 170 days against 122), and the window
    settled (its deorbit time moved < 1 % at the last sampling)."""
    m, result = manual
    o = result.optimum
    assert o["estimate"] == "window" and o["window"]["converged"]
    flown = _flown(m, o["length_km"], o["width_cm"])
    assert o["deorbit_time_days"] == pytest.approx(flown.deorbit_time_days, rel=0.05)


def test_designs_near_the_chosen_one_fly_as_estimated(manual) -> None:
    """Designs of the grid whose deorbit lasts from half to twice the chosen one's (their
    window is near the chosen design's) are within 10 % of the averaged model; the first-day
    estimate of the same designs is more than 25 % off (it sees neither the Sun's move along
    the orbit nor the eccentric start)."""
    m, result = manual
    t = result.table
    first = optimize(m, estimate="first-day").table
    for length, width in ((2.25, 2.0), (3.75, 1.5), (3.0, 0.5)):
        k = int(np.flatnonzero((t["length_km"] == length) & (t["width_cm"] == width))[0])
        flown = _flown(m, length, width).deorbit_time_days
        assert t["deorbit_time_days"][k] == pytest.approx(flown, rel=0.10), (length, width)
        assert first["deorbit_time_days"][k] / flown > 1.25


def test_first_day_estimate_is_betsmas() -> None:
    """``estimate="first-day"`` keeps BETsMA's profiles: the first day, from the initial
    (apogee) altitude, the Lorentz drag alone: its nodes start at the apogee altitude and its
    table has no drag term even with drag on."""
    m = mission_from_toml(example_text("betsma_manual"), overrides=["models.drag=true"])
    result = optimize(m, estimate="first-day")
    assert result.optimum["estimate"] == "first-day" and "window" not in result.optimum
    assert result.profiles.altitudes_m[-1] == pytest.approx(800e3)
    assert result.profiles.window == "first day"
    assert np.all(result.profiles.drag_power_W_m2 == 0.0)
    with pytest.raises(ValueError, match="estimate"):
        optimize(m, estimate="weekly")


def test_the_window_follows_the_orbit_the_propagator_flies() -> None:
    """CBERS 2 from its TLE (drag, J2, 98.4°): the nodes span the mean orbit (a₀ − R_E) down
    to the perigee stop; the window's inclination at each altitude follows the averaged
    model's (the tape's Lorentz force turns the plane, 98.4° → 94.5° on this deorbit) to
    0.3°; and the deorbit time of the reference tape is the averaged model's to 7 %."""
    m = mission_from_toml(
        example_text("tle"), overrides=["tether.length_km=3.0", "tether.width_cm=2.0"]
    )
    ctx = MissionContext.build(m, window_days=2.0)
    nodes = mission_nodes(ctx)
    found = consistent_profiles(ctx, 1, TapeDesign(m, 3000.0, 0.02, 50e-6))
    flown = run_deorbit(with_overrides(m, ['numerics.integrator="averaged"']))
    c = flown.columns
    assert nodes[-1] / 1e3 == pytest.approx(c["mean_altitude_km"][0], abs=0.5)
    assert found.deorbit_times_days[-1] == pytest.approx(flown.deorbit_time_days, rel=0.07)
    from baretether.design.table import tape_seconds_per_metre
    from baretether.design.window import passage_window

    prof = found.profiles
    window = passage_window(ctx, prof, tape_seconds_per_metre(m, prof, 3000.0, 0.02, 50e-6))
    assert window is not None
    for x in (700e3, 550e3, 400e3):
        a = int(np.argmin(np.abs(nodes - x)))
        k = int(np.nanargmin(np.abs(c["mean_altitude_km"] * 1e3 - nodes[a])))
        estimated = math.degrees(float(np.mean(window.inclination_rad[a])))
        assert estimated == pytest.approx(c["inclination_deg"][k], abs=0.3), x
    assert c["inclination_deg"][k] < 95.5  # the plane did turn


def test_cbers_chosen_design_flies_as_estimated() -> None:
    """The chosen design of a CBERS 2 grid (with drag and J2: the estimate's decay has the
    air drag's power, ⟨½ρC_D v_rel (v_rel·v)⟩ (A_s + 2wL/π)) within 5 % of the averaged model."""
    m = mission_from_toml(
        example_text("tle"),
        overrides=[
            'optimization.parameters=["length", "width"]',
            "optimization.length_km={min=2.0, max=5.0, step=1.0}",
            "optimization.width_cm={min=1.0, max=4.0, step=1.0}",
        ],
    )
    o = optimize(m).optimum
    flown = _flown(m, o["length_km"], o["width_cm"])
    assert o["deorbit_time_days"] == pytest.approx(flown.deorbit_time_days, rel=0.05)
