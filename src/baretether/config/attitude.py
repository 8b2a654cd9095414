"""The tether's attitude: the rigid rod's tip mass, initial libration and current control."""

from __future__ import annotations

import math
from typing import Literal

from baretether.config.fields import Section, field
from baretether.names import ATTITUDE_CONTROLS

SWITCH_HYSTERESIS = 0.5
"""The switch control lets the current flow freely again once the libration energy has fallen
below this share of its threshold (a band wide enough that it does not chatter at the
threshold, which one orbit's pumping crosses by a few per cent)."""


class Attitude(Section):
    """The rigid tether's inputs (with models.attitude = 'rigid'; physics-notes §9)."""

    tip_mass_kg: float = field(
        0.0,
        unit="kg",
        doc="Ballast at the tether's far end, added to the deployer (the manual's tip mass)",
        ge=0.0,
        le=1e4,
    )
    initial_inplane_deg: float = field(
        0.0,
        unit="deg",
        doc="Initial in-plane (pitch) angle from the deployment's local vertical",
        gt=-180.0,
        le=180.0,
    )
    initial_outofplane_deg: float = field(
        0.0,
        unit="deg",
        doc="Initial out-of-plane (roll) angle from the orbit plane",
        ge=-90.0,
        le=90.0,
    )
    initial_inplane_rate: float = field(
        0.0,
        doc="Initial dθ/dM, the in-plane rate in units of the mean motion",
        ge=-10.0,
        le=10.0,
    )
    initial_outofplane_rate: float = field(
        0.0,
        doc="Initial dφ/dM, the out-of-plane rate in units of the mean motion",
        ge=-10.0,
        le=10.0,
    )
    control: Literal[ATTITUDE_CONTROLS] = field(  # type: ignore[valid-type]
        "none",
        doc="'switch': once the libration energy exceeds switch_energy_fraction of its value at "
        "rest at switch_angle_deg, the contactor closes only while the current's torque takes "
        f"energy out of the libration, until the energy is below {SWITCH_HYSTERESIS:g} of "
        "that threshold (after Corsi & Iess 2001)",
    )
    switch_angle_deg: float = field(
        30.0,
        unit="deg",
        doc="Reference in-plane angle of the switch's threshold energy, (3/2) I_G n² sin²θ",
        gt=0.0,
        le=90.0,
    )
    switch_energy_fraction: float = field(
        1.0,
        doc="The switch-off threshold as a fraction of the reference angle's energy",
        gt=0.0,
        le=1.5,
    )

    def switch_thresholds(
        self, inertia_kg_m2: float, mean_motion_rad_s: float
    ) -> tuple[float, float]:
        """(off above, on below) [J] of the switch control: f (3/2) I_G n² sin²θ_ref and the
        hysteresis's share of it."""
        reference = 1.5 * inertia_kg_m2 * mean_motion_rad_s**2
        off = (
            self.switch_energy_fraction
            * reference
            * math.sin(math.radians(self.switch_angle_deg)) ** 2
        )
        return off, SWITCH_HYSTERESIS * off
