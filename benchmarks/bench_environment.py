"""Timings of the environment models: IGRF synthesis; the ionosphere and atmosphere
representations (one-off build, load, size on disk, look-ups inside numba); the solar record.
Run: python benchmarks/bench_environment.py [--cold]. Prints; asserts nothing. ``--cold`` builds
the representations in an empty cache folder (about a minute) instead of the user's cache."""

from __future__ import annotations

import os
import sys
import tempfile
import time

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
    print(f"IGRF degree 13 (with SV):      {dt / n * 1e6:8.3f} µs per evaluation")


def _points(n: int, seed: int, t_first: float) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(seed)
    t = t_first + rng.uniform(3.0e3, 70 * 365.25, n) * 86400.0
    lat = np.arcsin(rng.uniform(-1.0, 1.0, n))
    lon = rng.uniform(-np.pi, np.pi, n)
    alt = rng.uniform(300e3, 1500e3, n)
    return t, lat, lon, alt


def _orbit(n: int, t_first: float) -> tuple[np.ndarray, ...]:
    """1-s samples along a circular 800 km, 71° orbit from 2013-01-01 (the access pattern of a
    propagation: consecutive look-ups close in time and space)."""
    t = t_first + 55.25 * 365.25 * 86400.0 + np.arange(n, dtype=float)
    u = 2.0 * np.pi / 6000.0 * np.arange(n)
    inc = np.radians(71.0)
    lat = np.arcsin(np.sin(inc) * np.sin(u))
    lon = (np.arctan2(np.cos(inc) * np.sin(u), np.cos(u)) - 7.292e-5 * np.arange(n)) % (2 * np.pi)
    return t, lat, lon, np.full(n, 800e3)


def bench_representations() -> None:
    from baretether.cache import cache_dir, forget_shared
    from baretether.environment import atmosphere as atm
    from baretether.environment import ionosphere as ion
    from baretether.environment.solar import drivers_from_record_file

    t0 = time.perf_counter()
    drivers = drivers_from_record_file()
    print(f"solar record (parse + drivers): {time.perf_counter() - t0:8.2f} s")
    for name, build in (
        ("ionosphere", lambda: ion.IonosphereModel.build(drivers)),
        ("atmosphere", lambda: atm.AtmosphereModel.build(drivers)),
    ):
        forget_shared()
        t0 = time.perf_counter()
        model = build()
        t1 = time.perf_counter()
        # the entry is kept converted, one .npy per array in a <key>.mapped folder (cache.py)
        newest = max(cache_dir().glob(f"{name}-model-*.mapped"), key=lambda p: p.stat().st_mtime)
        size = sum(f.stat().st_size for f in newest.iterdir())
        print(f"{name} build or load:      {t1 - t0:8.2f} s   ({size / 1e6:.0f} MB on disk)")
        for label, points in (
            ("along an orbit", _orbit(1_000_000, model.kernel.t_first)),
            ("1e6 random points and dates", _points(1_000_000, 1, model.kernel.t_first)),
        ):
            t, lat, lon, alt = points
            model.at_many(t[:10], lat[:10], lon[:10], alt[:10])
            t0 = time.perf_counter()
            model.at_many(t, lat, lon, alt)
            per = (time.perf_counter() - t0) / t.size
            print(f"{name} look-up in numba:   {per * 1e6:8.3f} µs per point ({label})")


if __name__ == "__main__":
    if "--cold" in sys.argv:
        folder = tempfile.mkdtemp(prefix="baretether-cold-")
        os.environ["BARETETHER_CACHE"] = folder
        print(f"cold build in {folder}")
    bench_igrf()
    bench_representations()
