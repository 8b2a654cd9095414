"""A circular-model Monte Carlo (default 100 cases) with 1 and 2 local workers and on a 2-worker
Dask LocalCluster; each configuration starts from an empty environment cache (prewarmed once, as
the CLI does). Run: python benchmarks/bench_montecarlo.py [N]. Prints; asserts nothing."""

from __future__ import annotations

import os
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from baretether.config import mission_from_toml
from baretether.examples import example_text
from baretether.io import runs
from baretether.studies import engine as sc
from baretether.studies import montecarlo as mc

TEXT = (
    example_text("betsma_manual")
    + """
[uncertainty]
seed = 1
[uncertainty.vary]
"satellite.mass_kg" = {distribution = "normal", mean = 500.0, std = 25.0}
"tether.hc_potential_drop_V" = {distribution = "uniform", min = 15.0, max = 30.0}
"models.debris_flux_scale" = {distribution = "loguniform", min = 0.5, max = 2.0}
"""
)
BASE = ['numerics.integrator="circular"', "numerics.step=3600.0"]


def _run(mission, cases, out: Path, executor) -> list[dict]:
    """The API's batch loop (baretether.api): the engine, each case written as it finishes."""
    sc.run_cases(mission, cases, executor, runs.CaseWriter(out, len(cases)))
    return runs.collect(out)


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 100
    mission = mission_from_toml(TEXT, overrides=BASE)
    cases = mc.montecarlo_cases(mission, n)
    timings = {}
    for label in ("1 worker", "2 workers", "Dask LocalCluster (2)"):
        with tempfile.TemporaryDirectory() as cache, tempfile.TemporaryDirectory() as out:
            os.environ["BARETETHER_CACHE"] = cache
            sc.prewarm(mission)
            t0 = time.perf_counter()
            if label == "1 worker":
                rows = _run(mission, cases, Path(out), None)
            elif label == "2 workers":
                with ProcessPoolExecutor(max_workers=2) as pool:
                    rows = _run(mission, cases, Path(out), pool)
            else:
                from distributed import Client, LocalCluster

                with (
                    LocalCluster(
                        n_workers=2, threads_per_worker=1, host="127.0.0.1", dashboard_address=None
                    ) as cluster,
                    Client(cluster) as client,
                ):
                    rows = _run(mission, cases, Path(out), client.get_executor())
            timings[label] = time.perf_counter() - t0
            stats = mc.statistics(rows, None)
        print(
            f"{label:22s}: {timings[label]:7.1f} s for {n} cases  (median deorbit "
            f"{stats['deorbit_time_days_percentiles']['p50']:.1f} days)"
        )
    print(
        f"speed-up with 2 workers: {timings['1 worker'] / timings['2 workers']:.2f}×; "
        f"Dask: {timings['1 worker'] / timings['Dask LocalCluster (2)']:.2f}×"
    )


if __name__ == "__main__":
    main()
