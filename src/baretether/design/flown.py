"""The designs flown: the averaged model's deorbit of the Π optimum's design and of the Pareto
front's (or every) design, as the cases of a scan (the API runs them through its one batch
path), and their times and cut probabilities set beside the module's estimate."""

from __future__ import annotations

import math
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


REFINE_TOLERANCE = 0.01
"""The flown width's cut probability is the target's to 1 % (the issue asks for 3 %)."""
REFINE_ITERATIONS = 8
ESTIMATE_WARNING = 0.10
"""A flown number more than 10 % from the module's estimate gets a warning."""


def refine_width(mission: Mission, result: DesignResult) -> dict[str, Any]:
    """The chosen design's width refined on the averaged model, so that the recommended tape
    meets the target cut probability when flown: a secant on (ln w, ln P) of the flown cut
    probability P(w) = 1 − e^(−N_c) to the final altitude (length, thickness and design-grid
    fields kept; P falls with w: a wider tape is harder to cut and deorbits faster), from the
    estimate's width, to :data:`REFINE_TOLERANCE`. Returns the flown design (its width, mass
    ratios and kit mass, cut probability, deorbit and re-entry times, the iterations) beside
    the estimate's flight, and adds a note to the result when the estimate is > 10 % off."""
    from baretether.mission.deorbit import run_deorbit
    from baretether.mission.summary import budget_for
    from baretether.studies.engine import completed

    o = result.optimum
    target = float(o["target_cut_probability"])
    base = with_overrides(
        mission,
        ['numerics.integrator="averaged"', f"tether.length_km={o['length_km']!r}",
         f"tether.thickness_um={o['thickness_um']!r}",
         *(f"{f}={int(v) if f in INTEGER_FIELDS else v!r}"
           for f, v in o.get("design_fields", {}).items())],
        source="the chosen design",
    )  # fmt: skip
    floor_cm = 2.0 * base.tape.thickness_um * 1e-4  # a tape stays wider than thick

    def fly(width_cm: float) -> Any:
        return completed(run_deorbit(with_overrides(base, [f"tether.width_cm={width_cm!r}"])))

    widths = [float(o["width_cm"])]
    runs = [fly(widths[0])]
    while len(runs) <= REFINE_ITERATIONS:
        p = runs[-1].cut_probability
        if p > 0 and abs(p / target - 1.0) <= REFINE_TOLERANCE:
            break
        if len(runs) == 1 or p <= 0:  # the first step: P ∝ w^−1.5 (N_c ∝ ṅ_c(w) t_d, both fall)
            slope = -1.5
        else:
            p_prev = runs[-2].cut_probability
            slope = math.log(p / p_prev) / math.log(widths[-1] / widths[-2])
            slope = min(slope, -0.2)  # P falls with w: a noisy secant is not let turn it
        step = math.log(target / p) / slope if p > 0 else math.log(2.0)
        widths.append(min(max(widths[-1] * math.exp(step), floor_cm), 100.0))
        runs.append(fly(widths[-1]))
    flown = runs[-1]
    first = runs[0]
    design = with_overrides(base, [f"tether.width_cm={widths[-1]!r}"])
    budget = budget_for(design, flown)  # the kit the flown tape needs (its peak current, …)
    out = {
        "width_cm": widths[-1],
        "conductive_mass_ratio": design.tape.conductive_mass_kg / design.satellite.mass_kg,
        "tether_system_mass_kg": budget.total,
        "system_mass_ratio": budget.fraction,
        "cut_probability": flown.cut_probability,
        "expected_cuts": flown.expected_cuts,
        "deorbit_time_days": flown.deorbit_time_days,
        "reentry_time_days": flown.reentry_time_days,
        "meets_target": abs(flown.cut_probability / target - 1.0) <= 3 * REFINE_TOLERANCE,
        "iterations": len(runs),
        "at_estimated_width": {
            "width_cm": widths[0],
            "estimated_cut_probability": float(o["cut_probability"]),
            "flown_cut_probability": first.cut_probability,
            "estimated_deorbit_time_days": float(o["deorbit_time_days"]),
            "flown_deorbit_time_days": first.deorbit_time_days,
        },
    }
    for name, estimate, value in (
        ("cut probability", float(o["cut_probability"]), first.cut_probability),
        ("deorbit time", float(o["deorbit_time_days"]), first.deorbit_time_days),
    ):
        if abs(value / estimate - 1.0) > ESTIMATE_WARNING:
            result.notes.append(
                f"the chosen design's {name} flown (averaged model) is {value / estimate - 1:+.0%} "
                f"from the module's estimate: the recommended width is the flown one, "
                f"{widths[-1]:.3f} cm (the estimate's {widths[0]:.3f} cm)"
            )
    return out
