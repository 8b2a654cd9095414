"""Long missions and epoch Monte Carlo on the shared environment (issue 14):

- the 25-year circular-model case (1000 kg, 1 km tape, 850 km circular, 98°, to the 9131-day
  limit): warm wall time and the process's peak memory;
- a 50-case Monte Carlo of the manual's example (circular model) drawing the epoch
  (2000–2030), the solar flux scale and the satellite mass, run in this process, against one
  warm single run of the base case.

Run: python benchmarks/bench_long_missions.py [N_CASES]. Prints; asserts nothing."""

from __future__ import annotations

import resource
import sys
import time

from baretether.config import mission_from_toml
from baretether.examples import example_text
from baretether.mission.deorbit import run_deorbit
from baretether.studies import engine as sc
from baretether.studies import montecarlo as mc
from baretether.studies.comparison import LONG_MISSION

LONG = list(LONG_MISSION)
MC_TEXT = (
    example_text("betsma_manual")
    + """
[uncertainty]
seed = 3
[uncertainty.vary]
"satellite.mass_kg" = {distribution = "normal", mean = 500.0, std = 50.0}
"models.solar_flux_scale" = {distribution = "uniform", min = 0.8, max = 1.2}
[uncertainty.vary."epoch.start"]
distribution = "uniform-date"
min = "2000-01-01T00:00:00Z"
max = "2029-06-01T00:00:00Z"
"""
)
MC_BASE = ['numerics.integrator="circular"']


def peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e3


def bench_25_years() -> None:
    text = example_text("betsma_manual")
    mission = mission_from_toml(text, overrides=LONG)
    t0 = time.perf_counter()
    run_deorbit(mission)
    t1 = time.perf_counter()
    result = run_deorbit(mission)
    t2 = time.perf_counter()
    print(
        f"25-year circular case: first run {t1 - t0:6.1f} s (compiles, loads), warm "
        f"{t2 - t1:6.2f} s; {result.deorbit_time_days:.0f} days ({result.status}); "
        f"peak memory {peak_mb():.0f} MB"
    )


def bench_montecarlo(n: int) -> None:
    mission = mission_from_toml(MC_TEXT, overrides=MC_BASE)
    run_deorbit(mission)  # warm
    t0 = time.perf_counter()
    single = run_deorbit(mission)
    one = time.perf_counter() - t0
    cases = mc.montecarlo_cases(mission, n)
    t0 = time.perf_counter()
    rows = [sc.run_case(mission, case).row for case in cases]
    per_case = (time.perf_counter() - t0) / n
    days = sorted(r["deorbit_time_days"] for r in rows)
    print(
        f"Monte Carlo, {n} cases (epoch 2000–2029, solar scale, mass): {per_case:6.3f} s per "
        f"case against {one:6.3f} s for one warm single run ({per_case / one:.2f}×); "
        f"deorbit {days[0]:.0f}–{days[-1]:.0f} days (single: {single.deorbit_time_days:.0f})"
    )


if __name__ == "__main__":
    bench_25_years()
    bench_montecarlo(int(sys.argv[1]) if len(sys.argv) > 1 else 50)
