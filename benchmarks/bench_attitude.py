"""The rigid tether (models.attitude = 'rigid'): its cost against the vertical tether, its error
against its cost, and the growth-rate indicator Γ against the simulated libration growth.

Run: python benchmarks/bench_attitude.py. Warm timings (a first call compiles and builds the
caches). Prints; asserts nothing.

1. Cost per simulated day, the manual's example, 30 days: vertical vs rigid (the switch control
   keeps it from tumbling), at the default Δσ = 0.4 (8 attitude substeps a step).
2. Error per cost: a free libration (no current, circular orbit, 10° in and out of plane)
   over 10 days, the drift of its conserved libration energy against Δσ; and the manual's
   example with the switch control, its deorbit time against Δσ.
3. Γ (manual eq. 64, from the orbit-mean ε_i) against the e-folding rate of the libration
   amplitude simulated with a constant current (short-circuit capped below I*), 50°, circular,
   dipole field, 10 kg at the tip: the slope of ln(daily maximum libration energy)/2.
"""

from __future__ import annotations

import time

import numpy as np

from baretether.config import mission_from_toml, with_overrides
from baretether.examples import example_text
from baretether.mission.deorbit import run_deorbit
from baretether.mission.summary import stability_columns

RIGID = ['models.attitude="rigid"']
SWITCH = [*RIGID, 'attitude.control="switch"']


def best_of(mission, n: int = 3):
    times, result = [], None
    for _ in range(n):
        t0 = time.perf_counter()
        result = run_deorbit(mission)
        times.append(time.perf_counter() - t0)
    return min(times), result


def cost(manual) -> None:
    span = ['numerics.stop="time"', "numerics.max_days=30.0"]
    run_deorbit(with_overrides(manual, [*SWITCH, *span]))  # compile, caches
    base, _ = best_of(with_overrides(manual, span))
    rigid, r = best_of(with_overrides(manual, [*SWITCH, *span]))
    print("1. cost per simulated day, manual's example (30 days, warm, best of 3)")
    print(f"   vertical  {1e3 * base / 30:7.2f} ms/day")
    print(f"   rigid     {1e3 * rigid / 30:7.2f} ms/day   ratio {rigid / base:.2f}")
    print(f"   (rigid: max θ {r.attitude['max_inplane_deg']:.1f}°, φ "
          f"{r.attitude['max_outofplane_deg']:.1f}°)")  # fmt: skip


def error_per_cost(manual) -> None:
    print("2. error per cost")
    free = [*RIGID, 'models.current="off"', "orbit.eccentricity=0.0", 'numerics.stop="time"',
            "numerics.max_days=10.0", "attitude.initial_inplane_deg=10.0",
            "attitude.initial_outofplane_deg=10.0"]  # fmt: skip
    for step in (0.8, 0.4, 0.2, 0.1):
        dt, r = best_of(with_overrides(manual, [*free, f"numerics.step={step}"]), 1)
        e = r.columns["libration_energy_J"]
        print(f"   free libration Δσ = {step:4.2f}: energy drift {(e[-1] - e[0]) / e[0]:+.2e} "
              f"in 10 days, {dt:.2f} s")  # fmt: skip
    ref = None
    for step in (0.05, 0.1, 0.2, 0.4):
        dt, r = best_of(with_overrides(manual, [*SWITCH, f"numerics.step={step}"]), 1)
        ref = ref or r.deorbit_time_days
        print(f"   manual + switch Δσ = {step:4.2f}: {r.deorbit_time_days:8.3f} days "
              f"({r.deorbit_time_days / ref - 1:+.1e} vs Δσ = 0.05), max θ "
              f"{r.attitude['max_inplane_deg']:.1f}°, {dt:.2f} s")  # fmt: skip


def growth(manual) -> None:
    print("3. Γ against the simulated growth (50°, circular, dipole, constant current)")
    print("   current   ε̄_i     Γ [1/s]     simulated [1/s]   simulated/Γ   days")
    for current in (0.3, 0.45, 0.6, 0.75, 0.9):
        m = with_overrides(
            manual,
            [*RIGID, 'models.current="short-circuit"', f"circuit.max_current_A={current}",
             'models.magnetic="dipole"', "orbit.eccentricity=0.0", "orbit.inclination_deg=50.0",
             'numerics.stop="time"', "numerics.max_days=40.0", "attitude.tip_mass_kg=10.0",
             "attitude.initial_inplane_deg=0.5"],
        )  # fmt: skip
        r = run_deorbit(m)
        c = r.columns
        gamma = float(np.median(stability_columns(m, r)["orbit_mean_growth_rate_1_s"]))
        eps = float(np.median(stability_columns(m, r)["orbit_mean_epsilon_i"]))
        end = r.attitude["tumble_time_days"] or c["time_days"][-1]
        day = np.floor(c["time_days"]).astype(int)
        days = np.arange(1, int(end))
        if days.size < 3:
            print(f"   {current:5.2f} A  {eps:6.3f}  {gamma:10.3e}   tumbled at day {end:.1f}")
            continue
        peak = np.array([c["libration_energy_J"][day == d].max() for d in days])
        slope = np.polyfit(days, np.log(peak), 1)[0] / 2.0 / 86400.0  # amplitude, 1/s
        print(f"   {current:5.2f} A  {eps:6.3f}  {gamma:10.3e}   {slope:12.3e}     "
              f"{slope / gamma:10.2e}   {int(end)}"
              + (f" (tumbled at day {end:.1f})" if r.attitude["tumbled"] else ""))  # fmt: skip


def main() -> None:
    manual = mission_from_toml(example_text("betsma_manual"))
    cost(manual)
    error_per_cost(manual)
    growth(manual)


if __name__ == "__main__":
    main()
