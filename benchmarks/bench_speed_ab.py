"""Issue 40's in-process figures, A/B against a baseline tree in alternating runs.

Run: python benchmarks/bench_speed_ab.py BASELINE_SRC [ROUNDS]
(BASELINE_SRC: the ``src`` folder of an older checkout, e.g. a ``git worktree`` of the previous
main; ROUNDS default 5). Prints; asserts nothing. Each round starts a fresh interpreter for the
baseline (``PYTHONPATH=BASELINE_SRC``) and one for this tree, in turn, so a drift of the
machine's speed falls on both; every figure is warm (each interpreter runs its case once
before timing it). Printed: the median of each side and the median of the paired ratios.

- propagation: ``dromo.propagate`` alone on TEMPEST's case (1000 kg, 3 km × 4 cm × 50 µm,
  60°, 800 km, 2005, drag and J2) for 10 simulated days, a row saved every step (the
  default) and every 16th, in ms per simulated day;
- in-process run: the second ``run_deorbit`` of TEMPEST's case and of the manual's example
  (context, propagation, history columns), ms per simulated day;
- the averaged model: issue 14's 25-year circular case and CBERS 2's 25-year natural decay,
  seconds.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

ROUND = r"""
import json, sys, time
from pathlib import Path
import numpy as np
from baretether.config import mission_from_toml
from baretether.examples import example_text
from baretether.mission import dromo as dr, dromo_state as ds
from baretether.mission.context import MissionContext
from baretether.mission.deorbit import run_deorbit, run_natural
from baretether.studies.comparison import LONG_MISSION, TEMPEST

manual = example_text("betsma_manual")
out = {}
tempest = mission_from_toml(manual, overrides=list(TEMPEST))
ctx = MissionContext.build(tempest, window_days=40.0)

def propagate(save_every):
    sigma, y, L_c, V_c = ds.state_to_dromo(*ctx.initial_state())
    hist = np.zeros((40000, ds.N_HIST))
    stop = dr.StopRules(False, ctx.stop_radius_m, ctx.stop_rising, ctx.t0 + 10 * 86400.0,
                        ctx.window_end, 1.0, 1.0)
    control = dr.StepControl(0.0, 10**7, save_every, True)
    units = dr.DromoUnits(L_c, V_c, ctx.t0)
    t0 = time.perf_counter()
    dr.propagate(sigma, y, 0.4, 0, control, units, ctx.params, ctx.env, stop, hist,
                 ds.new_watch())
    return (time.perf_counter() - t0) / 10.0 * 1e3

for every in (1, 16):
    propagate(every)
    out[f"propagation, a row every {every} step(s) [ms/day]"] = min(propagate(every)
                                                                 for _ in range(3))
for label, m in (("TEMPEST's case", tempest), ("the manual's example",
                                                 mission_from_toml(manual))):
    run_deorbit(m)
    t0 = time.perf_counter(); r = run_deorbit(m); s = time.perf_counter() - t0
    out[f"in-process run, {label} [ms/day]"] = 1e3 * s / r.deorbit_time_days
long_case = mission_from_toml(manual, overrides=list(LONG_MISSION))
run_deorbit(long_case)
t0 = time.perf_counter(); run_deorbit(long_case)
out["averaged, the 25-year circular case [s]"] = time.perf_counter() - t0
cbers = mission_from_toml(example_text("tle"))
run_natural(cbers)
t0 = time.perf_counter(); run_natural(cbers)
out["averaged, CBERS 2's natural decay, 25 years [s]"] = time.perf_counter() - t0
print(json.dumps(out))
"""


def one_round(src: Path | None) -> dict[str, float]:
    env = dict(os.environ)
    if src is not None:
        env["PYTHONPATH"] = str(src)
    text = subprocess.run(
        [sys.executable, "-c", ROUND], check=True, capture_output=True, text=True, env=env,
        cwd=ROOT,
    ).stdout  # fmt: skip
    return json.loads(text.strip().splitlines()[-1])


def main() -> None:
    if len(sys.argv) < 2:
        sys.exit("usage: python benchmarks/bench_speed_ab.py BASELINE_SRC [ROUNDS]")
    baseline = Path(sys.argv[1]).resolve()
    rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    a_runs, b_runs = [], []
    for k in range(rounds):
        b_runs.append(one_round(baseline))
        a_runs.append(one_round(None))
        print(f"round {k + 1}/{rounds} done", file=sys.stderr)
    print(f"A = this tree, B = {baseline}; median of {rounds} alternating rounds")
    print(f"  {'figure':55s} {'A':>9s} {'B':>9s} {'A/B':>7s}")
    for key in a_runs[0]:
        a = statistics.median(r[key] for r in a_runs)
        b = statistics.median(r[key] for r in b_runs)
        ratio = statistics.median(x[key] / y[key] for x, y in zip(a_runs, b_runs, strict=True))
        print(f"  {key:55s} {a:9.3f} {b:9.3f} {ratio:7.3f}")


if __name__ == "__main__":
    main()
