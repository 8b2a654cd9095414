"""The designs flown: the averaged model's deorbit of the Π optimum's design and of the Pareto
front's (or every) design, as the cases of a scan (the API runs them through its one batch
path), and their times and cut probabilities set beside the module's estimate."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from baretether.config import Mission, with_overrides
from baretether.design.grids import INTEGER_FIELDS
from baretether.studies.engine import Case
from baretether.studies.study import Prepared

if TYPE_CHECKING:
    from baretether.design.optimize import DesignResult

TAPE_COLUMNS = {
    "tether.length_km": "length_km",
    "tether.width_cm": "width_cm",
    "tether.thickness_um": "thickness_um",
}
"""The tape's fields and their columns in the table of designs."""
FLOWN_KEYS = ("deorbit_time_days", "cut_probability")
"""What each flown design brings back (``averaged_<key>`` in the table and the optimum)."""


def flown_designs(mission: Mission, result: DesignResult, every: bool) -> tuple[Prepared, Any]:
    """The cases to fly (case 0: the Π optimum's design; then the Pareto front's designs, or
    ``every`` design, in table order) on the averaged model, and the table rows they are."""
    t, o = result.table, result.optimum
    fields = [*TAPE_COLUMNS, *o.get("design_fields", {})]
    picked = np.flatnonzero(np.ones(t["Pi"].size, bool) if every else t["pareto"])
    designs = [{f: o[TAPE_COLUMNS[f]] if f in TAPE_COLUMNS else o["design_fields"][f]
                for f in fields}]  # fmt: skip
    designs += [{f: float(t[TAPE_COLUMNS.get(f, f)][k]) for f in fields} for k in picked]
    cases = [
        Case(i, tuple(f"{f}={int(v) if f in INTEGER_FIELDS else v!r}" for f, v in d.items()), d)
        for i, d in enumerate(designs)
    ]
    averaged = with_overrides(mission, ['numerics.integrator="averaged"'])
    return Prepared(averaged, cases, fields, len(cases), []), picked


def record_flown(
    result: DesignResult, rows: list[dict[str, Any]], picked: Any, every: bool
) -> None:
    """The flown cases' numbers into the table (NaN where not flown) and the optimum."""
    t, o = result.table, result.optimum
    by_case = {r["case"]: r for r in rows}
    for key in FLOWN_KEYS:
        column = np.full(t["Pi"].size, np.nan)
        for i, k in enumerate(picked, start=1):
            column[k] = by_case[i][key] if i in by_case else np.nan
        t[f"averaged_{key}"] = column
        o[f"averaged_{key}"] = by_case[0][key] if 0 in by_case else float("nan")
    o["time_model"] = "averaged-all" if every else "averaged"
