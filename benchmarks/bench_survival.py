"""Timings of the fatal-impact rate: general integral, closed form, tabulated path in numba.

Run: python benchmarks/bench_survival.py. Prints; asserts nothing.
"""

from __future__ import annotations

import math
import time

import numpy as np
from numba import njit

from baretether.environment.debris import NASA91, CombinedFlux, GrunMeteoroids, fit_power_law
from baretether.physics.survival import (
    build_cut_rate_table,
    cut_rate_kernel,
    tape_fatal_rate,
    tape_fatal_rate_power_law,
)


@njit(cache=True)
def _loop(altitudes, years, log_rate, hs):
    total = 0.0
    for h in hs:
        total += cut_rate_kernel(altitudes, years, log_rate, h, 2013.5)
    return total


def main() -> None:
    incl = math.radians(71.0)
    for name, flux in (
        ("nasa91", NASA91()),
        ("nasa91+meteoroids", CombinedFlux((NASA91(), GrunMeteoroids()))),
    ):
        n = 200
        t0 = time.perf_counter()
        for k in range(n):
            tape_fatal_rate(flux, 400e3 + k * 2e3, incl, 2013.0, 0.01, 50e-6)
        dt = (time.perf_counter() - t0) / n
        print(f"general integral ({name:18s}): {dt * 1e3:7.3f} ms/eval  ({1 / dt:8.0f} /s)")
    p = fit_power_law(NASA91(), 800e3, incl, 2013.0)
    t0 = time.perf_counter()
    for _ in range(10000):
        tape_fatal_rate_power_law(p, 0.01, 50e-6)
    print(
        f"closed form (power law):               {(time.perf_counter() - t0) / 1e4 * 1e6:7.3f} "
        "µs/eval"
    )
    t0 = time.perf_counter()
    table = build_cut_rate_table(
        NASA91(), incl, 0.01, 50e-6, np.arange(150e3, 2000e3 + 1, 10e3), np.arange(2013.0, 2039.0)
    )
    print(f"rate table build (186 altitudes × 26 years): {time.perf_counter() - t0:6.2f} s")
    hs = np.random.default_rng(0).uniform(300e3, 900e3, 1_000_000)
    _loop(table.altitudes_m, table.years, table.log_rate, hs[:10])
    t0 = time.perf_counter()
    _loop(table.altitudes_m, table.years, table.log_rate, hs)
    print(
        f"tabulated look-up in numba:            {(time.perf_counter() - t0) / hs.size * 1e9:7.1f} "
        "ns/call"
    )


if __name__ == "__main__":
    main()
