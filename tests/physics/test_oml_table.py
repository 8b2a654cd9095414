"""Fast tabulated path (baretether.physics.oml_table) against the exact solver.

The issue's target: ≤ 1e-4 relative error over ξ_L ∈ [1e-3, 1e3], φ_C ∈ [0, 50]. Measured (see
benchmarks/bench_oml.py) 2e-11 at most; the bound asserted here is 1e-7 so that the test can fail.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from baretether.physics.oml import solve_bare_tether
from baretether.physics.oml_table import (
    build_anodic_table,
    build_root_table,
    oml_table,
)

NAMES = ("i_av", "i_B", "phi_A", "xi_B", "f_e")


def _sample(n: int, seed: int = 7) -> list[tuple[float, float]]:
    rng = np.random.default_rng(seed)
    points = []
    while len(points) < n:
        xi = 10.0 ** rng.uniform(-3.0, 3.0)
        phi = rng.uniform(0.0, 50.0) if rng.random() < 0.5 else 10.0 ** rng.uniform(-8.0, 1.7)
        if phi < xi * (1.0 - 1e-6):
            points.append((xi, phi))
    points += [(4.0, 0.0), (3.999, 0.0), (4.001, 1e-9), (1e3, 0.0), (1e-3, 0.0), (50.0, 49.99)]
    return points


def test_table_matches_exact_solver() -> None:
    table = oml_table()
    worst = dict.fromkeys(NAMES, 0.0)
    for xi, phi in _sample(1500):
        exact = solve_bare_tether(xi, phi)
        fast = table.lookup(xi, phi)
        for name, value in zip(NAMES, fast, strict=True):
            ref = getattr(exact, name)
            worst[name] = max(worst[name], abs(value - ref) / abs(ref))
    assert max(worst.values()) < 1e-7, worst


@pytest.mark.parametrize("xi", [1e-12, 1e-6, 5e-5, 2e4, 1e8])
@pytest.mark.parametrize("frac", [0.0, 1e-300, 1e-9, 0.3, 0.999999, 1.0, 5.0])
def test_outside_grid_finite_and_close(xi: float, frac: float) -> None:
    """Beyond the grid the look-up extrapolates (self-similarity / saturation): finite, and
    within 1e-3 of the exact solver where a current flows."""
    fast = oml_table().lookup(xi, frac * xi)
    assert all(math.isfinite(v) for v in fast)
    exact = solve_bare_tether(xi, frac * xi)
    if exact.collecting and exact.i_av > 1e-300:
        assert fast[0] == pytest.approx(exact.i_av, rel=1e-3)
    else:
        assert fast[0] == 0.0


def test_cache_round_trip(tmp_path, monkeypatch) -> None:
    """A small table built twice (second time from the disk cache) is identical."""
    from baretether.cache import cached_arrays

    monkeypatch.setenv("BARETETHER_CACHE", str(tmp_path))
    build = lambda: {"a": build_anodic_table(65), "r": build_root_table(9, 9)}  # noqa: E731
    first = cached_arrays("oml-test", {"n": 65}, build)
    second = cached_arrays("oml-test", {"n": 65}, lambda: pytest.fail("rebuilt"))
    assert all(np.array_equal(first[k], second[k]) for k in first)
    assert len(list(tmp_path.glob("oml-test-*.npz"))) == 1


def test_domain_edges() -> None:
    """Issue 18, defect 11: the domains are explicit. The exact solver is finite over
    ξ_L ∈ [1e-20, 1e50] (the short-tether limit 0.3 ξ^{3/2} and 1 − 1/ξ hold at the edges) and
    refuses outside; the table refuses a negative φ_C (lookup_circuit's domain) and gives no
    current for NaN."""
    from baretether.physics.oml import LENGTH_RATIO_RANGE

    lo, hi = LENGTH_RATIO_RANGE
    assert solve_bare_tether(lo).i_av == pytest.approx(0.3 * lo**1.5, rel=1e-12)
    assert solve_bare_tether(hi).i_av == pytest.approx(1.0 - 1.0 / hi, rel=1e-15)
    for xi in (lo, 1.0, hi):
        s = solve_bare_tether(xi, 0.5 * xi)
        assert all(math.isfinite(v) for v in (s.i_av, s.i_B, s.phi_A, s.xi_B, s.f_e))
    for bad in (1e-100, 1e154, 0.0, -1.0, math.inf):
        with pytest.raises(ValueError, match="length_ratio"):
            solve_bare_tether(bad)
    with pytest.raises(ValueError, match="lookup_circuit"):
        solve_bare_tether(2.0, -1.0)
    table = oml_table()
    with pytest.raises(ValueError, match="lookup_circuit"):
        table.lookup(2.0, -1.0)
    assert table.lookup(2.0, math.nan)[0] == 0.0
