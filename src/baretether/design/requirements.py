"""Requirements on a design: the lightest tether kit of the design table that meets every
requirement when flown (``optimize --require EXPR``, issue 39 item 3).

A requirement is ``KEY OP VALUE`` (OP one of <=, <, >=, >), KEY one of :data:`KEYS`:
the time to re-entry or to the final altitude, the cut probability to the final altitude, the
tether system's mass, or a rule's probability ``p_within_N_years`` (N = 5 or 25). The search:

1. the table's designs in order of tether system mass (the kit: tape, power system, emitter,
   deployer: :func:`baretether.mission.budget.kit_mass_budget`);
2. each screened on the module's estimate: a design whose estimate misses a requirement by
   more than :data:`SCREEN_MARGIN` is passed over without flying it (the estimate is within
   a few per cent of the averaged model near the chosen design, docs/validation.md; the margin
   keeps a design near the boundary to be flown). For a rule's probability the estimate is
   the chance of no cut, e^(−N_c), when its deorbit time is within N years, else 0;
3. the others flown in mass order on the averaged model (the propagator the estimate is
   checked against), and a rule's probability judged by the compliance study's sequential
   verdict (:mod:`baretether.studies.sequential`: batches of 20 until decided, its 90 %
   interval's lower end at or above the required probability), until one meets every
   requirement — the answer — or :data:`MAX_FLOWN` have been flown.

The answer names the design, its kit mass, each requirement's flown value (a rule: its
probability and interval), and the lighter designs that were flown and failed, with why.
"""

from __future__ import annotations

import math
import operator
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from baretether.config import Mission, with_overrides
from baretether.constants import JULIAN_YEAR_DAYS
from baretether.design.grids import INTEGER_FIELDS

KEYS = {
    "reentry_years": "time to re-entry [years]",
    "deorbit_days": "time to the final altitude [days]",
    "cut_probability": "cut probability to the final altitude",
    "system_mass_kg": "tether system mass [kg]",
    "p_within_5_years": "probability of re-entry within 5 years (compliance study)",
    "p_within_25_years": "probability of re-entry within 25 years (compliance study)",
}
"""What a requirement may bound, and what it is."""
OPERATORS: dict[str, Callable[[float, float], bool]] = {
    "<=": operator.le, "<": operator.lt, ">=": operator.ge, ">": operator.gt,
}  # fmt: skip
SCREEN_MARGIN = 0.25
"""A design whose estimate misses a bound by more than 25 % (relative; 0.25 absolute for a
probability's complement) is not flown."""
MAX_FLOWN = 50
"""The most designs flown in one search."""
_EXPRESSION = re.compile(r"^\s*([a-z_0-9]+)\s*(<=|>=|<|>)\s*([-+0-9.eE]+)\s*$")


@dataclass(frozen=True)
class Requirement:
    """One parsed requirement."""

    key: str
    op: str
    value: float

    @property
    def text(self) -> str:
        return f"{self.key} {self.op} {self.value:g}"

    @property
    def rule_years(self) -> int | None:
        """N of a ``p_within_N_years`` requirement (else None)."""
        match = re.fullmatch(r"p_within_(\d+)_years", self.key)
        return int(match.group(1)) if match else None

    def met(self, value: float) -> bool:
        return bool(math.isfinite(value) and OPERATORS[self.op](value, self.value))

    def miss(self, value: float) -> float:
        """How far ``value`` is on the wrong side of the bound (≤ 0: met), relative to the
        bound (absolute for a probability)."""
        if not math.isfinite(value):
            return math.inf
        gap = value - self.value if self.op in ("<=", "<") else self.value - value
        scale = 1.0 if self.rule_years or self.key == "cut_probability" else abs(self.value)
        return gap / scale if scale > 0 else gap


def parse_requirement(text: str) -> Requirement:
    """``KEY OP VALUE`` → :class:`Requirement`; ValueError naming the expression and what is
    allowed."""
    match = _EXPRESSION.match(text)
    allowed = ", ".join(KEYS)
    if not match:
        raise ValueError(
            f"requirement {text!r}: must be KEY OP VALUE with OP one of <=, <, >=, > "
            f'(e.g. "p_within_5_years>=0.9"); KEY one of {allowed}'
        )
    key, op, raw = match.groups()
    if key not in KEYS:
        raise ValueError(f"requirement {text!r}: unknown key {key!r}; one of {allowed}")
    try:
        value = float(raw)
    except ValueError:
        raise ValueError(f"requirement {text!r}: {raw!r} is not a number") from None
    if not math.isfinite(value):
        raise ValueError(f"requirement {text!r}: the bound must be finite")
    req = Requirement(key, op, value)
    if (req.rule_years or key == "cut_probability") and not 0.0 <= value <= 1.0:
        raise ValueError(f"requirement {text!r}: a probability's bound is in [0, 1]")
    if req.rule_years not in (None, 5, 25):
        raise ValueError(f"requirement {text!r}: the rules are p_within_5_years and "
                         "p_within_25_years")  # fmt: skip
    if not req.rule_years and key != "cut_probability" and value <= 0.0:
        raise ValueError(f"requirement {text!r}: the bound must be > 0")
    return req


def estimated_value(req: Requirement, table: dict[str, np.ndarray], row: int) -> float:
    """The module's estimate of ``req``'s quantity for a row of the design table (module doc;
    re-entry is estimated by the time to the final altitude, a lower bound)."""
    t_days = float(table["deorbit_time_days"][row])
    if req.key == "reentry_years":
        return t_days / JULIAN_YEAR_DAYS
    if req.key == "deorbit_days":
        return t_days
    if req.key == "cut_probability":
        return float(table["cut_probability"][row])
    if req.key == "system_mass_kg":
        return float(table["tether_system_mass_kg"][row])
    years = req.rule_years
    assert years is not None
    return (
        math.exp(-float(table["expected_cuts"][row])) if t_days <= years * JULIAN_YEAR_DAYS else 0.0
    )


def design_overrides(table: dict[str, np.ndarray], row: int, fields: Sequence[str]) -> list[str]:
    """A table row as ``--set`` overrides: its tape and its design grids' fields."""
    out = [
        f"tether.length_km={float(table['length_km'][row])!r}",
        f"tether.width_cm={float(table['width_cm'][row])!r}",
        f"tether.thickness_um={float(table['thickness_um'][row])!r}",
    ]
    for f in fields:
        v = float(table[f][row])
        out.append(f"{f}={int(v) if f in INTEGER_FIELDS else v!r}")
    return out


def search(
    mission: Mission,
    table: dict[str, np.ndarray],
    fields: Sequence[str],
    requirements: Sequence[Requirement],
    compliance: Callable[[Mission], dict[str, Any]] | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> dict[str, Any]:
    """The lightest design meeting every requirement when flown (module doc). ``compliance``
    runs a compliance study of a mission and returns its summary (default: in-process,
    ``samples="auto"``, into a scratch folder). Returns the answer (``status`` "met" with
    ``design``, or "not met" with ``closest``), the flown candidates and the screened count."""
    from baretether.mission.deorbit import run_deorbit
    from baretether.mission.summary import budget_for
    from baretether.studies.engine import completed

    rules = [r for r in requirements if r.rule_years]
    plain = [r for r in requirements if not r.rule_years]
    masses = table["tether_system_mass_kg"]
    order = [int(k) for k in np.argsort(masses, kind="stable") if np.isfinite(masses[k])]
    screened = 0
    flown: list[dict[str, Any]] = []
    averaged = with_overrides(mission, ['numerics.integrator="averaged"'], source="--require")
    if rules and compliance is None:
        raise ValueError("a rule's probability is required: give a compliance study")
    answer: dict[str, Any] | None = None
    for row in order:
        if len(flown) >= MAX_FLOWN:
            break
        misses = {r.text: r.miss(estimated_value(r, table, row)) for r in requirements}
        if any(v > SCREEN_MARGIN for v in misses.values()):
            screened += 1
            continue
        overrides = design_overrides(table, row, fields)
        design = with_overrides(averaged, overrides, source="--require")
        run = completed(run_deorbit(design))  # a Ctrl-C stops the search
        budget = budget_for(design, run)
        reentry = run.reentry_time_days
        values: dict[str, float] = {
            "reentry_years": (reentry / JULIAN_YEAR_DAYS) if reentry is not None else math.inf,
            "deorbit_days": run.deorbit_time_days if run.final_altitude else math.inf,
            "cut_probability": run.cut_probability,
            "system_mass_kg": budget.total,
        }
        record: dict[str, Any] = {
            "overrides": overrides,
            "row": row,
            "tether_system_mass_kg": budget.total,
            "estimated_tether_system_mass_kg": float(table["tether_system_mass_kg"][row]),
            "values": {r.text: values[r.key] for r in plain},
            "failed": [r.text for r in plain if not r.met(values[r.key])],
        }
        if not record["failed"] and rules:
            assert compliance is not None
            summary = compliance(design)
            record["compliance"] = {
                k: summary.get(k) for k in (
                    "samples", "p_within_5_years", "p_within_5_years_interval",
                    "p_within_25_years", "p_within_25_years_interval",
                    "verdict_5_years", "verdict_25_years",
                )
            }  # fmt: skip
            for r in rules:
                p = float(summary[f"p_within_{r.rule_years}_years"])
                low, high = summary[f"p_within_{r.rule_years}_years_interval"]
                record["values"][r.text] = p
                record.setdefault("intervals", {})[r.text] = [low, high]
                # the interval decides: its lower end on the right side of the bound
                bound_side = low if r.op in (">=", ">") else high
                if not r.met(float(bound_side)):
                    record["failed"].append(r.text)
        flown.append(record)
        if progress is not None:
            progress(len(flown), min(MAX_FLOWN, len(order) - screened))
        if not record["failed"]:
            answer = record
            break
    out: dict[str, Any] = {
        "requirements": [r.text for r in requirements],
        "screened_by_the_estimate": screened,
        "flown": flown,
    }
    if answer is not None:
        out.update(status="met", design=answer)
        out["lighter_designs_that_failed"] = flown[:-1][-3:]
    else:
        out["status"] = "not met"
        if flown:
            out["closest"] = min(flown, key=lambda f: _total_miss(f, requirements))
        out["reason"] = (
            f"no design of the table meets {', '.join(r.text for r in requirements)} when "
            f"flown ({len(flown)} flown, {screened} passed over by the estimate"
            + (f", at most {MAX_FLOWN} flown" if len(flown) >= MAX_FLOWN else "")
            + ")"
        )
    return out


def _total_miss(record: dict[str, Any], requirements: Sequence[Requirement]) -> float:
    """How far a flown design is from meeting all: the sum of its misses."""
    total = 0.0
    for r in requirements:
        value = record["values"].get(r.text)
        if value is None:  # a rule not studied (a plain requirement failed first)
            total += 1.0
        else:
            total += max(0.0, r.miss(float(value)))
    return total
