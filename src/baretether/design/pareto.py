"""The Pareto front of the designs: those no other design beats in every objective
(:data:`OBJECTIVES`: deorbit time, cut probability, the tether system's mass, the energy a
resistor or limiter harvests, the energy a supply draws)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np


class Objective(NamedTuple):
    """One objective of the front: its column in the table of designs, whether more is better,
    and how a figure shows it."""

    column: str
    maximize: bool
    scale: float
    label: str
    log: bool = True


OBJECTIVES = {
    "deorbit_time": Objective("deorbit_time_days", False, 1.0, "deorbit time t_d [days]"),
    "cut_probability": Objective(
        "cut_probability", False, 100.0, "cut probability 1 − e^(−N_c) [%]"
    ),
    "system_mass": Objective("tether_system_mass_kg", False, 1.0, "tether system mass [kg]"),
    "mass_ratio": Objective("system_mass_ratio", False, 100.0, "tether system m_T/M_s [%]"),
    "energy_harvested": Objective(
        "energy_harvested_kWh", True, 1.0, "energy harvested [kWh]", False
    ),
    "energy_drawn": Objective("energy_drawn_kWh", False, 1.0, "energy drawn [kWh]", False),
}
"""The objectives a front may weigh (``optimize --objectives``); the time is the estimate's
to the final altitude (the module integrates no further)."""
DEFAULT_OBJECTIVES = ("deorbit_time", "cut_probability", "system_mass")
"""The front's objectives by default; with ``energy_harvested`` too when a design harvests."""
PARETO_OBJECTIVES = tuple(OBJECTIVES[k].column for k in DEFAULT_OBJECTIVES)
"""The default objectives' columns."""


def objectives_for(table: dict[str, np.ndarray], names: Sequence[str] = ()) -> list[str]:
    """The objective names of a front: ``names`` (checked: ValueError naming an unknown one),
    else :data:`DEFAULT_OBJECTIVES` plus ``energy_harvested`` when any design harvests."""
    if names:
        unknown = [n for n in names if n not in OBJECTIVES]
        if unknown:
            raise ValueError(
                f"objectives: {', '.join(map(repr, unknown))} unknown; any of "
                f"{', '.join(OBJECTIVES)}"
            )
        if len(set(names)) < 2:
            raise ValueError(f"objectives = {list(names)}: a front needs two or more")
        return list(dict.fromkeys(names))
    out = list(DEFAULT_OBJECTIVES)
    harvested = table.get("energy_harvested_kWh")
    if harvested is not None and np.any(np.asarray(harvested) > 0):
        out.append("energy_harvested")
    return out


def pareto_front(
    table: dict[str, np.ndarray], objectives: Sequence[str] = PARETO_OBJECTIVES
) -> np.ndarray:
    """True for the rows no other row dominates (another at least as good in every objective
    and better in one; ``objectives``: columns to minimize, or names of :data:`OBJECTIVES`,
    whose maximized ones count negated); rows with a non-finite objective are never on it."""
    columns = []
    for k in objectives:
        o = OBJECTIVES.get(k)
        column = np.asarray(table[o.column if o else k], dtype=float)
        columns.append(-column if o and o.maximize else column)
    values = np.column_stack(columns)
    finite = np.flatnonzero(np.all(np.isfinite(values), axis=1))
    # in lexicographic order a row's dominators all come before it, and a row dominated by a
    # dominated row is dominated by a member of the front (transitivity): so each row is
    # checked against the front found so far only
    order = finite[np.lexsort(values[finite].T[::-1])]
    members = np.empty((order.size, values.shape[1]))
    n = 0
    front = np.zeros(values.shape[0], dtype=bool)
    for i in order:
        row = values[i]
        kept = members[:n]
        if not np.any(np.all(kept <= row, axis=1) & np.any(kept < row, axis=1)):
            members[n] = row
            n += 1
            front[i] = True
    return front
