"""Timings and accuracy of the bare-tether current: exact solver, table build, table look-up.

Run: python benchmarks/bench_oml.py   (or python3 dev.py bench). Prints; asserts nothing.
"""

from __future__ import annotations

import os
import tempfile
import time

import numpy as np
from numba import njit

from baretether.physics.oml import solve_bare_tether
from baretether.physics.oml_table import (
    OMLTable,
    build_anodic_table,
    build_root_table,
    lookup_oml,
    oml_table,
)


@njit(cache=True)
def _lookup_loop(anodic, root, x0, dx, z0, dz, xs, ps):
    total = 0.0
    for k in range(xs.size):
        total += lookup_oml(anodic, root, x0, dx, z0, dz, xs[k], ps[k])[0]
    return total


def main() -> None:
    rng = np.random.default_rng(0)
    solve_bare_tether(2.0, 0.1)  # compile
    points = [(10 ** rng.uniform(-3, 3), rng.uniform(0, 5)) for _ in range(2000)]
    t0 = time.perf_counter()
    for xi, phi in points:
        solve_bare_tether(xi, phi)
    print(f"exact solve:        {(time.perf_counter() - t0) / len(points) * 1e6:8.1f} µs/point")

    t0 = time.perf_counter()
    anodic = build_anodic_table()
    t1 = time.perf_counter()
    root = build_root_table()
    t2 = time.perf_counter()
    print(f"table build:        {t1 - t0:8.2f} s (anodic, 1-D)  {t2 - t1:8.2f} s (root guess, 2-D)")

    with tempfile.TemporaryDirectory() as folder:
        os.environ["BARETETHER_CACHE"] = folder
        oml_table.cache_clear()
        t0 = time.perf_counter()
        oml_table()
        t1 = time.perf_counter()
        oml_table.cache_clear()
        table: OMLTable = oml_table()
        t2 = time.perf_counter()
    print(
        f"first use:          {t1 - t0:8.2f} s (build and store)   "
        f"later runs: {(t2 - t1) * 1e3:.2f} ms (load from the disk cache)"
    )

    n = 1_000_000
    xs = 10.0 ** rng.uniform(-1.0, 2.0, n)
    ps = rng.uniform(0.0, 0.5, n)
    args = table.kernel_args()
    _lookup_loop(*args, xs[:10], ps[:10])
    t0 = time.perf_counter()
    _lookup_loop(*args, xs, ps)
    per_call = (time.perf_counter() - t0) / n * 1e9
    print(
        f"table look-up:      {per_call:8.1f} ns/call in a numba loop "
        "(ξ_L ∈ [0.1, 100], φ_C ∈ [0, 0.5])"
    )

    worst = np.zeros(5)
    sq = np.zeros(5)
    count = 0
    for _ in range(5000):
        xi = 10 ** rng.uniform(-3, 3)
        phi = rng.uniform(0, 50) if rng.random() < 0.5 else 10 ** rng.uniform(-8, 1.7)
        if phi >= xi:
            continue
        exact = solve_bare_tether(xi, phi)
        ref = np.array([exact.i_av, exact.i_B, exact.phi_A, exact.xi_B, exact.f_e])
        err = np.abs(np.array(table.lookup(xi, phi)) - ref) / np.abs(ref)
        worst = np.maximum(worst, err)
        sq += err**2
        count += 1
    rms = np.sqrt(sq / count)
    print(f"table error vs exact over ξ_L ∈ [1e-3, 1e3], φ_C ∈ [0, 50] ({count} points):")
    for name, w, r in zip(("i_av", "i_B", "phi_A", "xi_B", "f_e"), worst, rms, strict=True):
        print(f"  {name:6s} max {w:9.2e}  rms {r:9.2e}")
    assert anodic.shape[0] == 3 and root.ndim == 2


if __name__ == "__main__":
    main()
