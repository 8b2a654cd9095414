"""The Pareto front of the designs (non-dominated in deorbit time, cut number and mass)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

PARETO_OBJECTIVES = ("deorbit_time_days", "cut_probability", "system_mass_ratio")
"""What a better design has less of: the deorbit time, the cut probability, the tether
system's mass over the satellite's."""


def pareto_front(table: dict[str, np.ndarray], objectives: Sequence[str] = PARETO_OBJECTIVES
                 ) -> np.ndarray:  # fmt: skip
    """True for the rows no other row dominates (another at most as large in every objective
    and smaller in one); rows with a non-finite objective are never on the front."""
    values = np.column_stack([table[k] for k in objectives])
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
