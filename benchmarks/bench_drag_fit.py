"""Speed of the whole-history drag fit (issue 44, item 6: two years of weekly element sets
≤ 10 s on this machine).

A history made by the project's own propagation (studies.drag_history: 105 sets a week apart
from 550 km, C_D A/M = 0.02 m²/kg, mean-a noise 100 m); the fit timed warm (kernels compiled,
tables built by a first fit), without and with the prediction from the last set and its
window; median of the repeats.

Run: python benchmarks/bench_drag_fit.py [repeats, default 3]. Prints timings.
"""

from __future__ import annotations

import statistics
import sys
import time

from baretether.config import mission_from_toml
from baretether.examples import example_text
from baretether.studies.drag_fit import fit_drag
from baretether.studies.drag_history import synthetic_history


def main(repeats: int) -> None:
    base = mission_from_toml(example_text("betsma_manual"), overrides=[
        "models.drag=true", "models.j2=true", "orbit.apogee_altitude_km=550.0",
        "orbit.eccentricity=0.001", "orbit.final_altitude_km=150"])  # fmt: skip
    days = [7.0 * k for k in range(105)]
    start = time.perf_counter()
    history = synthetic_history(base, days, [0.02] * 104, noise_m=100.0, seed=1)
    print(f"history: {len(history)} sets over {days[-1]:.0f} days, made in "
          f"{time.perf_counter() - start:.1f} s")  # fmt: skip
    fit_drag(base, history[:4], predict=False)  # warm: kernels and tables
    for predict in (False, True):
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            fit = fit_drag(base, history, predict=predict)
            times.append(time.perf_counter() - start)
        what = "fit + prediction and window" if predict else "fit alone"
        print(f"{what}: median {statistics.median(times):.2f} s of {repeats} "
              f"({', '.join(f'{t:.2f}' for t in times)}); B = "
              f"{fit.ballistic_coefficient_m2_kg:.5f} m²/kg, {len(fit.arcs)} arcs, "
              f"{len(fit.outliers)} left out, {len(fit.change_epochs)} changes")  # fmt: skip


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 3)
