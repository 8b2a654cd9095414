"""Lifetime predictions against real re-entries (issue 44; docs/validation.md "Lifetime
predictions on real re-entries").

For each object of a re-entry set (default the development set, tests/data/reentries/): the drag
fit on its whole element-set history, the natural decay from its last element set with its 90 %
window, against its catalogued decay day. Prints one row per object (predicted vs real days and
dates, the relative error, whether the window covers the real re-entry) and the set's figures.

Run: python docs/reentries.py [SET.json]. Prints a Markdown table; asserts nothing.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from baretether.config import mission_from_toml
from baretether.examples import example_text
from baretether.studies.reentry_check import check_reentries, read_reentry_set, score

DEV_SET = Path(__file__).parents[1] / "tests" / "data" / "reentries" / "dev_set.json"


def main(path: Path) -> None:
    base = mission_from_toml(example_text("betsma_manual"))
    cases = read_reentry_set(path)
    print("| object | NORAD | sets | last set | real decay | days real / predicted (90 % window) "
          "| error | covered |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|")
    start = time.perf_counter()
    rows = []
    for row in check_reentries(base, cases):
        rows.append(row)
        if "error" in row:
            print(f"| {row['name']} | {row['norad_id']} | {row['element_sets']} | — | "
                  f"{row['real_decay']} | not fitted: {row['error']} | | |")  # fmt: skip
            continue
        low, high = row["interval_days"]
        window = f"{low:.0f}–{high:.0f}" if low is not None and high is not None else "—"
        print(f"| {row['name']} | {row['norad_id']} | {row['element_sets']} | "
              f"{row['last_epoch'][:10]} | {row['real_decay']} | {row['real_days']:.0f} / "
              f"{row['predicted_days']:.0f} ({window}) | {100 * row['relative_error']:+.1f} % | "
              f"{'yes' if row['covered'] else 'no'} |", flush=True)  # fmt: skip
    s = score(rows)
    print(
        f"\n{s['predicted']} of {s['objects']} predicted; mean |error| "
        f"{100 * s['mean_abs_error']:.1f} %, largest {100 * s['max_abs_error']:.1f} %, "
        f"{s['within_10_percent']} within 10 %, {s['within_15_percent']} within 15 %, "
        f"bias {100 * s['bias']:+.1f} %, {s['predicted_late']} predicted late; the 90 % window "
        f"covers {s['covered']} of {s['objects']} ({time.perf_counter() - start:.0f} s)"
    )


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else DEV_SET)
