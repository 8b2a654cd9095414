"""The design grids: the tape's grid of the mission's ``[optimization]`` and the grids over circuit
and tether fields (``FIELD=START:STOP:STEP``)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from baretether.config import OPTIMIZATION_KEYS, Mission, with_overrides
from baretether.errors import MissionError


def grid_values(mission: Mission) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The lengths [km], widths [cm] and thicknesses [µm] of the analysis (manual §0.6.2.1)."""
    opt, t = mission.optimization, mission.tape
    values = {}
    for name, key in OPTIMIZATION_KEYS.items():
        grid = getattr(opt, key)
        fixed = getattr(t, key)
        values[name] = np.array(grid.values() if name in opt.parameters and grid else [fixed])
    return values["length"], values["width"], values["thickness"]


DESIGN_FIELDS: dict[str, str | None] = {
    "circuit.resistance_ohm": "resistor",
    "circuit.supply_power_W": "power-supply",
    "circuit.supply_voltage_V": "power-supply",
    "circuit.max_current_A": None,
    "circuit.emitter_duty_cycle": None,
    "tether.insulated_length_km": None,
    "tether.hollow_cathodes": None,
    "coating.work_function_eV": None,
    "coating.richardson_factor": None,
}
"""The design variables beyond the tape (``optimize --grid FIELD=START:STOP:STEP``) and the
circuit element each belongs to (None: any; the coating's need ``models.current = "lwt"``)."""

SUPPLY_FIELDS = ("circuit.supply_power_W", "circuit.supply_voltage_V")
INTEGER_FIELDS = ("tether.hollow_cathodes",)


@dataclass(frozen=True)
class DesignGrid:
    """One design variable beyond the tape and its values."""

    field: str
    values: tuple[float, ...]

    def override(self, value: float) -> str:
        """The ``--set`` override of one value (an integer field as an integer)."""
        return f"{self.field}={int(value) if self.field in INTEGER_FIELDS else value!r}"


def design_grid(spec: str, mission: Mission) -> DesignGrid:
    """``FIELD=START:STOP:STEP`` (the scans' form) as a :class:`DesignGrid`, checked against
    the mission: a design variable (:data:`DESIGN_FIELDS`) of the mission's circuit element.
    Raises ValueError in one line naming the grid, the value and what is allowed."""
    from baretether.studies.scan import parse_range

    name, values = parse_range(spec)
    if name in {f"tether.{key}" for key in OPTIMIZATION_KEYS.values()}:
        raise ValueError(f"{spec!r}: the tape's grids are [optimization]'s length_km, width_cm "
                         "and thickness_um (with optimization.parameters)")  # fmt: skip
    if name.startswith("coating.") and mission.models.current != "lwt":
        raise ValueError(f"{spec!r}: a coating's field needs models.current = 'lwt' (the "
                         f"mission's is {mission.models.current!r})")  # fmt: skip
    if name not in DESIGN_FIELDS:
        raise ValueError(f"{spec!r}: {name} is not a design variable; one of "
                         f"{', '.join(DESIGN_FIELDS)}")  # fmt: skip
    element = DESIGN_FIELDS[name]
    if element is not None and mission.circuit.element != element:
        raise ValueError(f"{spec!r}: {name} belongs to circuit.element = {element!r}; the "
                         f"mission's is {mission.circuit.element!r}")  # fmt: skip
    if name in SUPPLY_FIELDS:
        other = next(f for f in SUPPLY_FIELDS if f != name)
        if getattr(mission.circuit, other.split(".")[1]) is not None:
            raise ValueError(f"{spec!r}: the mission's supply is set by {other}; grid that, "
                             f"or give {name} in the mission instead")  # fmt: skip
    if name in INTEGER_FIELDS and any(v != int(v) for v in values):
        raise ValueError(f"{spec!r}: {name} takes whole numbers")
    grid = DesignGrid(name, tuple(values))

    for value in values:  # each value as the schema allows it (before anything is computed)
        try:
            with_overrides(mission, [grid.override(value)], source="--grid")
        except MissionError as exc:
            raise ValueError(f"{spec!r}: {exc}") from None
    return grid
