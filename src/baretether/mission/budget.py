"""The mission's mass budget (physics.masses), assembled in one place from the mission file: the
tape's masses (the mission's own, or a design's), the contactor and power system, the laws of
``[masses]``; what the run saw (the time with current, the peak current and voltage) is the
caller's."""

from __future__ import annotations

from baretether.config import Mission
from baretether.physics.masses import MassBudget, MassLaws, mass_budget


def kit_mass_budget(
    mission: Mission,
    *,
    tape_kg: tuple[float, float, float] | None = None,
    current_on_time_s: float = 0.0,
    max_current_A: float = 0.0,
    max_voltage_V: float = 0.0,
) -> MassBudget:
    """The tether system's budget (:func:`baretether.physics.masses.mass_budget`) of the
    mission: ``tape_kg`` (conductive, inert, insulation; default the mission's tape:
    :meth:`baretether.config.sections.Tether.tape_masses_kg`), the time with current flowing
    [s] (the hollow cathodes' xenon), the peak current [A] and voltage [V] (the power system)."""
    t = mission.tape
    conductive, inert, insulation = tape_kg or (
        t.conductive_mass_kg,
        t.inert_mass_kg,
        t.insulation_mass_kg,
    )
    return mass_budget(
        satellite_kg=mission.satellite.mass_kg,
        conductive_kg=conductive,
        inert_kg=inert,
        insulation_kg=insulation,
        hollow_cathodes=t.hollow_cathodes,
        current_on_time_s=current_on_time_s,
        max_current_A=max_current_A,
        max_voltage_V=max_voltage_V,
        bus_voltage_V=mission.other_systems.bus_voltage_V,
        battery_charge_rate=mission.other_systems.battery_charge_rate,
        laws=MassLaws(**mission.masses.model_dump()),
    )
