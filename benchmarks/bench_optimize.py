"""The manual's 2-parameter optimization grid (21 lengths × 15 widths), cold and warm; the
same grid with a 150 Ω resistor and a 10-value resistance grid (21 × 15 × 10 designs, warm),
and its Pareto front.

Run: python benchmarks/bench_optimize.py. Prints; asserts nothing.
"""

from __future__ import annotations

import os
import tempfile
import time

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
        t0 = time.perf_counter()
        result = optimize(mission, ctx)
        print(f"warm (environment cached, 21 × 15 grid):   {time.perf_counter() - t0:6.2f} s")
        o = result.optimum
        print(
            f"optimal L/h^(2/3) = {o['optimal_L_over_h23']:.4g} m^(1/3) (manual: 2.06e6); "
            f"3 % design L = {o['length_km']:.3f} km, w = {o['width_cm']:.3f} cm, "
            f"t_d = {o['deorbit_time_days']:.1f} days, m_c/M_s = "
            f"{100 * o['conductive_mass_ratio']:.3f} %"
        )
        resistor = with_overrides(
            mission, ['circuit.element="resistor"', "circuit.resistance_ohm=150.0"]
        )
        grids = ["circuit.resistance_ohm=50:500:50"]
        optimize(resistor, ctx, grids=["circuit.resistance_ohm=50:50:1"])  # compiles
        t0 = time.perf_counter()
        result = optimize(resistor, ctx, grids=grids)
        n = result.table["Pi"].size
        print(f"warm, 21 × 15 × 10 with a resistance grid ({n} designs): "
              f"{time.perf_counter() - t0:6.2f} s")  # fmt: skip
        o = result.optimum
        print(
            f"  optimum at R = {o['design_fields']['circuit.resistance_ohm']:g} Ω: "
            f"L = {o['length_km']:.3f} km, w = {o['width_cm']:.3f} cm, t_d = "
            f"{o['deorbit_time_days']:.1f} days, harvested {o['energy_harvested_kWh']:.1f} kWh, "
            f"m_T/M_s = {100 * o['system_mass_ratio']:.2f} %; "
            f"{int(result.table['pareto'].sum())} designs on the Pareto front"
        )


if __name__ == "__main__":
    main()
