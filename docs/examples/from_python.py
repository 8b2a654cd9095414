"""baretether from Python: the manual's example, a shorter tape, the circular model; its key
numbers, a figure and a run folder. Run: python docs/examples/from_python.py [OUTPUT_FOLDER]
(executed by tests/test_api.py)."""

import sys
from pathlib import Path

import baretether as bt

out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("baretether-runs")
mission = bt.example("betsma_manual")
run = bt.deorbit(
    mission,
    overrides=[
        "tether.length_km=2.0",
        'numerics.integrator="circular"',
    ],
)
summary = run.summary  # typed: units in the names, fractions 0–1
print(
    f"{summary.status}: {summary.deorbit_time_days:.1f} days, "
    f"cut probability {100 * summary.cut_probability:.2f} %, re-entry "
    f"{summary.reentry_time_days} days"
)
history = run.history  # a pandas DataFrame, units in the column names
print(history[["time_days", "mean_altitude_km", "I_av_A"]].describe().loc[["min", "max"]])
figure = run.plot("electrical")
out.mkdir(parents=True, exist_ok=True)
figure.savefig(out / "electrical.png", dpi=80)
print("run folder:", run.save(out))
