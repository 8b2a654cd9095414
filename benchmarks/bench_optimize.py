"""The manual's 2-parameter optimization grid (21 lengths × 15 widths), cold and warm (the
first-day and the window estimates, alternating); a requirement search on it; the
same grid with a 150 Ω resistor and a 10-value resistance grid (21 × 15 × 10 designs, warm,
three runs), and its Pareto front; the averaged model's deorbits of a small grid's front
(time_model = "averaged", 2 workers, after one run has compiled the workers' kernels).

Run: python benchmarks/bench_optimize.py. Prints; asserts nothing.
"""

from __future__ import annotations

import os
import tempfile
import time

from baretether import api
from baretether.config import mission_from_toml, with_overrides
from baretether.design.optimize import optimize
from baretether.examples import example_text
from baretether.mission.context import MissionContext


def main() -> None:
    mission = mission_from_toml(example_text("betsma_manual"))
    with tempfile.TemporaryDirectory() as folder:
        os.environ["BARETETHER_CACHE"] = folder
        t0 = time.perf_counter()
        ctx = MissionContext.build(mission, window_days=2.0)
        result = optimize(mission, ctx)
        print(f"cold (environment grids and tables built): {time.perf_counter() - t0:6.2f} s")
        for estimate in ("first-day", "window", "first-day", "window"):  # alternating
            t0 = time.perf_counter()
            result = optimize(mission, ctx, estimate=estimate)
            print(f"warm (environment cached, 21 × 15 grid), {estimate:9s} estimate: "
                  f"{time.perf_counter() - t0:6.2f} s")  # fmt: skip
        o = result.optimum
        print(
            f"optimal L/h^(2/3) = {o['optimal_L_over_h23']:.4g} m^(1/3) (manual: 2.06e6); "
            f"3 % design L = {o['length_km']:.3f} km, w = {o['width_cm']:.3f} cm, "
            f"t_d = {o['deorbit_time_days']:.1f} days, m_c/M_s = "
            f"{100 * o['conductive_mass_ratio']:.3f} %"
        )
        t0 = time.perf_counter()
        run = api.optimize(mission, require=["reentry_years<=0.5", "cut_probability<=0.03"])
        answer = run.optimum["requirement"]
        print(
            f"requirements reentry_years<=0.5, cut_probability<=0.03: "
            f"{time.perf_counter() - t0:6.1f} s, {answer['status']}, "
            f"{len(answer['flown'])} flown, {answer['screened_by_the_estimate']} passed over"
            + (f": {answer['design']['overrides']}" if answer["status"] == "met" else "")
        )
        resistor = with_overrides(
            mission, ['circuit.element="resistor"', "circuit.resistance_ohm=150.0"]
        )
        grids = ["circuit.resistance_ohm=50:500:50"]
        optimize(resistor, ctx, grids=["circuit.resistance_ohm=50:50:1"])  # compiles
        times = []
        for _ in range(3):
            t0 = time.perf_counter()
            result = optimize(resistor, ctx, grids=grids)
            times.append(time.perf_counter() - t0)
        n = result.table["Pi"].size
        print(f"warm, 21 × 15 × 10 with a resistance grid ({n} designs), three runs: "
              + ", ".join(f"{t:5.2f}" for t in times) + " s")  # fmt: skip
        o = result.optimum
        print(
            f"  optimum at R = {o['design_fields']['circuit.resistance_ohm']:g} Ω: "
            f"L = {o['length_km']:.3f} km, w = {o['width_cm']:.3f} cm, t_d = "
            f"{o['deorbit_time_days']:.1f} days, harvested {o['energy_harvested_kWh']:.1f} kWh, "
            f"m_T/M_s = {100 * o['system_mass_ratio']:.2f} %; "
            f"{int(result.table['pareto'].sum())} designs on the Pareto front"
        )
        small = with_overrides(resistor, [
            "optimization.length_km={min = 2.0, max = 4.0, step = 0.5}",
            "optimization.width_cm={min = 0.5, max = 2.0, step = 0.5}",
        ])  # fmt: skip
        grids = ["circuit.resistance_ohm=50:450:200"]
        # the workers' kernels compiled once (as any first run does), then timed warm
        api.optimize(small, grids=["circuit.resistance_ohm=50:50:1"], time_model="averaged",
                     workers=2)  # fmt: skip
        t0 = time.perf_counter()
        first = api.optimize(small, grids=grids)
        t1 = time.perf_counter()
        flown = api.optimize(small, grids=grids, time_model="averaged", workers=2)
        t2 = time.perf_counter()
        front = int(first.result.table["pareto"].sum())
        print(f"5 × 4 × 3 designs: first-day {t1 - t0:5.2f} s; with the averaged model's "
              f"deorbits of the optimum and the {front} on the front, 2 workers: "
              f"{t2 - t1:5.2f} s (the deorbits {t2 - t1 - (t1 - t0):5.2f} s)")  # fmt: skip
        o = flown.optimum
        print(f"  optimum: module {o['deorbit_time_days']:.1f} days, averaged model "
              f"{o['averaged_deorbit_time_days']:.1f} days")  # fmt: skip


if __name__ == "__main__":
    main()
