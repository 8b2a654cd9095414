"""The manual's example mission end to end, both models, cold and warm; force evaluations/s.

Run: python benchmarks/bench_deorbit.py. "Cold" uses an empty environment cache in this process
(numba kernels may already be compiled on disk from earlier runs: delete the package's
__pycache__ folders for a truly cold start). Prints; asserts nothing.
"""

from __future__ import annotations

import os
import tempfile
import time

import numpy as np

from baretether.config import mission_from_toml
from baretether.examples import example_text
from baretether.mission import diagnostics as dg
from baretether.mission import perturbations as pt
from baretether.mission.context import MissionContext
from baretether.mission.deorbit import run_deorbit

CIRCULAR = ['numerics.integrator="circular"', "numerics.step=3600.0"]


def main() -> None:
    text = example_text("betsma_manual")
    with tempfile.TemporaryDirectory() as folder:
        os.environ["BARETETHER_CACHE"] = folder
        for label, overrides in (("circular", CIRCULAR), ("dromo", [])):
            mission = mission_from_toml(text, overrides=overrides)
            for state in ("cold", "warm"):
                t0 = time.perf_counter()
                result = run_deorbit(mission)
                print(
                    f"{label:8s} {state}: {time.perf_counter() - t0:7.2f} s  "
                    f"({result.deorbit_time_days:.1f} days, N_c {result.expected_cuts:.4f}, "
                    f"{len(result.columns['time_s'])} rows)"
                )
        ctx = MissionContext.build(
            mission_from_toml(text, overrides=["models.j2=true", "models.drag=true"]),
            window_days=10.0,
        )
        n = 200_000
        rng = np.random.default_rng(0)
        rs = rng.normal(size=(n, 3))
        rs *= (7.1e6 / np.linalg.norm(rs, axis=1))[:, None]
        vs = np.cross(rs, [0.0, 0.0, 1.0])
        vs *= (7.4e3 / np.linalg.norm(vs, axis=1))[:, None]
        ts = ctx.t0 + rng.uniform(0, 5 * 86400.0, n)
        acc, diag = np.empty((n, 3)), np.empty((n, dg.N_DIAG))
        pt.evaluate_batch(ts[:10], rs[:10], vs[:10], ctx.params, ctx.env, acc[:10], diag[:10])
        t0 = time.perf_counter()
        pt.evaluate_batch(ts, rs, vs, ctx.params, ctx.env, acc, diag)
        dt = time.perf_counter() - t0
        print(
            f"force evaluations (IGRF-13, PyIRI grid, OML table, MSIS, J2, cut rate): "
            f"{n / dt:.3g} /s"
        )


if __name__ == "__main__":
    main()
