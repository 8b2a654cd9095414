"""The optimization module's estimate against the averaged model, design by design (issue 39,
item 1; docs/validation.md "The design estimate on the deorbit's own window").

For each case: the optimizer's chosen design and a random sample of the grid's designs (seed 1),
each flown on the averaged model; printed: the window estimate, BETsMA's first-day estimate,
the flown deorbit time and the ratios, then the distribution of the ratio over the sample.

Run: python docs/design_estimate.py [N designs per case, default 12]. Prints; asserts nothing.
"""

from __future__ import annotations

import sys

import numpy as np

from baretether.config import mission_from_toml, with_overrides
from baretether.design.optimize import optimize
from baretether.examples import example_text
from baretether.mission.context import MissionContext
from baretether.mission.deorbit import run_deorbit

CASES = {
    "the manual's example (2013, 71°, no drag)": ("betsma_manual", []),
    "CBERS 2 (TLE, 2006, 98.4°, drag, J2)": (
        "tle",
        [
            'optimization.parameters=["length", "width"]',
            "optimization.length_km={min=1.0, max=6.0, step=0.5}",
            "optimization.width_cm={min=0.5, max=4.0, step=0.5}",
        ],
    ),
    "Cryosat (averaged)": ("cryosat", ['numerics.integrator="averaged"']),
}


def main(n: int) -> None:
    for label, (name, overrides) in CASES.items():
        m = mission_from_toml(example_text(name), overrides=overrides)
        ctx = MissionContext.build(m, window_days=2.0)
        window = optimize(m, ctx)
        first = optimize(m, ctx, estimate="first-day")
        o, t, t0 = window.optimum, window.table, first.table
        averaged = with_overrides(m, ['numerics.integrator="averaged"'])
        picked = np.random.default_rng(1).choice(t["Pi"].size, n, replace=False)
        print(f"\n{label}: chosen {o['length_km']:.2f} km × {o['width_cm']:.2f} cm "
              f"(first day: {first.optimum['length_km']:.2f} km × "
              f"{first.optimum['width_cm']:.2f} cm)")  # fmt: skip
        print("| design | window | first day | averaged model | window/flown | first day/flown |")
        print("|---|---|---|---|---|---|")
        ratios, ratios_first = [], []
        rows = [(o["length_km"], o["width_cm"], o["deorbit_time_days"], np.nan)] + [
            (float(t["length_km"][k]), float(t["width_cm"][k]), t["deorbit_time_days"][k],
             t0["deorbit_time_days"][k]) for k in picked
        ]  # fmt: skip
        for i, (length, width, est, est_first) in enumerate(rows):
            flown = run_deorbit(
                with_overrides(averaged, [f"tether.length_km={length!r}",
                                          f"tether.width_cm={width!r}"])
            ).deorbit_time_days  # fmt: skip
            if i:
                ratios.append(est / flown)
                ratios_first.append(est_first / flown)
            name_ = "chosen " if i == 0 else ""
            print(
                f"| {name_}{length:.2f} km × {width:.2f} cm | {est:.1f} d | {est_first:.1f} d | "
                f"{flown:.1f} d | {est / flown:.3f} | {est_first / flown:.3f} |"
            )
        for tag, r in (("window", np.array(ratios)), ("first day", np.array(ratios_first))):
            print(
                f"{tag}: median {np.median(r):.3f}, range {r.min():.3f}–{r.max():.3f}, "
                f"within 10 %: {np.mean(np.abs(r - 1) <= 0.1):.0%} of {r.size}"
            )


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 12)
