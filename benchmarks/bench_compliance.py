"""The compliance study's cost (issue 26, item 6) on the 25-year case of
``mission/comparison.py`` (LONG_MISSION: 1000 kg, 1 km tape, 850 km circular, 98°):

- one warm sample, split into its tethered deorbit (with its drawn cuts and cycles) and the
  natural decay, each to the 25-year limit;
- a study of N samples on 2 worker processes (default 20), and the 1000-sample time it
  extrapolates to (samples are independent: the time is linear in their number).

Run: python benchmarks/bench_compliance.py [N]. Prints; asserts nothing."""

from __future__ import annotations

import sys
import tempfile
import time

import baretether as bt
from baretether.mission.cuts import TetherCut
from baretether.mission.deorbit import run_deorbit, run_natural
from baretether.studies.comparison import LONG_MISSION
from baretether.studies.compliance import compliance_cases, study_mission
from baretether.studies.engine import case_mission


def main(n: int) -> None:
    mission, _ = study_mission(bt.load_mission(bt.example(), list(LONG_MISSION)))
    case = compliance_cases(mission, 1)[0]
    m = case_mission(mission, case)
    cuts = [TetherCut(*c) for c in case.draws.get("cuts", ())]
    run_deorbit(m, cuts=cuts), run_natural(m)  # compile and load
    t0 = time.perf_counter()
    tethered = run_deorbit(m, cuts=cuts)
    t1 = time.perf_counter()
    natural = run_natural(m)
    t2 = time.perf_counter()
    print(
        f"one sample, warm: tethered {t1 - t0:5.2f} s ({tethered.deorbit_time_days:.0f} days, "
        f"{tethered.status}), natural {t2 - t1:5.2f} s ({natural.deorbit_time_days:.0f} days)"
    )
    with tempfile.TemporaryDirectory() as project:
        t3 = time.perf_counter()
        study = bt.compliance(mission, n, project=project, workers=2)
        t4 = time.perf_counter()
    per = (t4 - t3) / n
    print(
        f"{n} samples on 2 workers: {t4 - t3:6.1f} s ({per:.2f} s a sample); 1000 samples: "
        f"{1000 * per / 60:.1f} min; p(25 years) = {study.summary['p_within_25_years']:.2f}"
    )


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 20)
