"""Timings of the environment models: IGRF synthesis, ionosphere grid build and look-ups,
atmosphere look-ups. Run: python benchmarks/bench_environment.py. Prints; asserts nothing."""

from __future__ import annotations

import os
import tempfile
import time
from datetime import UTC, datetime, timedelta

import numpy as np

from baretether.environment.magnetic import IGRF, igrf_field_kernel


def bench_igrf() -> None:
    rng = np.random.default_rng(0)
    n = 1_000_000
    pos = rng.normal(size=(n, 3))
    pos *= (7.0e6 / np.linalg.norm(pos, axis=1))[:, None]
    times = rng.uniform(4e8, 5e8, n)
    epochs, g, h, nmax = IGRF().kernel_args()
    igrf_field_kernel(pos[:10], times[:10], epochs, g, h, nmax)
    t0 = time.perf_counter()
    igrf_field_kernel(pos, times, epochs, g, h, nmax)
    dt = time.perf_counter() - t0
    print(f"IGRF degree 13 (with SV):  {n / dt:10.3g} evaluations/s on one core")


def bench_ionosphere() -> None:
    from baretether.environment.ionosphere import IonosphereGrid

    start = datetime(2013, 1, 1, tzinfo=UTC)
    with tempfile.TemporaryDirectory() as folder:
        os.environ["BARETETHER_CACHE"] = folder
        t0 = time.perf_counter()
        grid = IonosphereGrid.build(start, start + timedelta(days=182), f107=140.0)
        t1 = time.perf_counter()
        IonosphereGrid.build(start, start + timedelta(days=182), f107=140.0)
        t2 = time.perf_counter()
    print(
        f"ionosphere grid, 6 months ({grid.values.shape[0]} dates): {t1 - t0:6.1f} s cold, "
        f"{t2 - t1:6.2f} s warm (cache)"
    )
    rng = np.random.default_rng(1)
    n = 1_000_000
    t = rng.uniform(grid.t0, grid.t0 + 150 * 86400.0, n)
    lat = rng.uniform(-1.5, 1.5, n)
    lon = rng.uniform(-3.1, 3.1, n)
    alt = rng.uniform(300e3, 900e3, n)
    grid.at_many(t[:10], lat[:10], lon[:10], alt[:10])
    t0 = time.perf_counter()
    grid.at_many(t, lat, lon, alt)
    print(f"n_e look-up:               {n / (time.perf_counter() - t0):10.3g} /s")


def bench_atmosphere() -> None:
    from baretether.environment.atmosphere import AtmosphereTable

    start = datetime(2013, 1, 1, tzinfo=UTC)
    with tempfile.TemporaryDirectory() as folder:
        os.environ["BARETETHER_CACHE"] = folder
        t0 = time.perf_counter()
        table = AtmosphereTable.build(start, f107=140.0, f107a=140.0, ap=15.0)
        print(f"atmosphere table build:    {time.perf_counter() - t0:10.2f} s")
    n = 1_000_000
    rng = np.random.default_rng(2)
    lat, lon, alt = rng.uniform(-1.5, 1.5, n), rng.uniform(-3.1, 3.1, n), rng.uniform(2e5, 9e5, n)
    t = rng.uniform(table.t0, table.t0 + 86400.0, n)
    table.at_many(t[:10], lat[:10], lon[:10], alt[:10])
    t0 = time.perf_counter()
    table.at_many(t, lat, lon, alt)
    print(f"air density look-up:       {n / (time.perf_counter() - t0):10.3g} /s")


if __name__ == "__main__":
    bench_igrf()
    bench_ionosphere()
    bench_atmosphere()
