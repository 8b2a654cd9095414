"""The mission's tether as a rigid rod (physics.attitude): masses along it, its centre of mass
and moment of inertia, and the attitude parameters of the force kernel."""

from __future__ import annotations

import math

from baretether.config import Mission
from baretether.constants import MU_EARTH_M3_S2
from baretether.mission.budget import kit_mass_budget
from baretether.mission.perturbations import AttitudeParameters
from baretether.physics.attitude import RodInertia, rod_inertia


def tether_rod(mission: Mission) -> RodInertia:
    """The rod of manual Fig. 1: the satellite at s = 0 (the cathodic end), the conductive tape
    (with its insulation film) on [0, L], the inert tape on [L, L + L_i], and at the far end the
    deployer (the manual's tip mass; its law in physics.masses does not depend on the current)
    plus ``attitude.tip_mass_kg``."""
    t = mission.tape
    inert_kg = t.inert_mass_kg
    budget = kit_mass_budget(mission)
    far_end = t.length_m + t.inert_length_m
    segments = [(t.conductive_mass_kg + t.insulation_mass_kg, 0.0, t.length_m)]
    if t.inert_length_m > 0.0:
        segments.append((inert_kg, t.length_m, t.inert_length_m))
    tip = budget.deployer + mission.attitude.tip_mass_kg
    return rod_inertia([(mission.satellite.mass_kg, 0.0), (tip, far_end)], segments)


def attitude_parameters(mission: Mission, rod: RodInertia | None = None) -> AttitudeParameters:
    """The force kernel's :class:`AttitudeParameters` of the mission (the switch thresholds at
    the initial orbit's mean motion); a satellite-only mission (no tape): the vertical model's,
    never read (nothing librates)."""
    if mission.tether is None:
        return AttitudeParameters(False, 0.0, 0.0, False, math.inf, math.inf)
    rod = rod or tether_rod(mission)
    a = mission.attitude
    switch = mission.models.attitude == "rigid" and a.control == "switch"
    off, on = math.inf, math.inf
    if switch:
        n = math.sqrt(MU_EARTH_M3_S2 / mission.orbit.semi_major_axis_m**3)
        off, on = a.switch_thresholds(rod.inertia_kg_m2, n)
    return AttitudeParameters(
        rigid=mission.models.attitude == "rigid",
        inertia_kg_m2=rod.inertia_kg_m2,
        centre_of_mass_m=rod.centre_of_mass_m,
        switch=switch,
        switch_off_J=off,
        switch_on_J=on,
    )
