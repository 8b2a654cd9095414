"""The circuit element and the emitter schedule (BETsMA v2.0), and an LWT tape's coating."""

from __future__ import annotations

from typing import Literal

from pydantic import model_validator

from baretether.config.fields import Section, field
from baretether.names import CIRCUIT_ELEMENTS


class Circuit(Section):
    """The element between the tether and its emitter, and when the emitter runs (BETsMA v2.0;
    physics-notes §8)."""

    element: Literal[CIRCUIT_ELEMENTS] = field(  # type: ignore[valid-type]
        "none", doc="A power supply (more current) or a resistor (power for the satellite)"
    )
    mode: Literal["passive", "active"] = field(
        "passive",
        doc="'passive': the element aids or loads the motional EMF (drag); 'active': the "
        "power supply drives the current against it (thrust, reboost)",
    )
    supply_voltage_V: float | None = field(
        None, unit="V", doc="Supply voltage V_ps (element = 'power-supply')", gt=0, le=1e4
    )
    supply_power_W: float | None = field(
        None,
        unit="W",
        doc="Supply power P_ps, instead of a voltage (V_ps = P_ps/I_C)",
        gt=0,
        le=1e5,
    )
    resistance_ohm: float | None = field(
        None, unit="Ω", doc="Load resistance R (element = 'resistor')", gt=0, le=1e7
    )
    max_current_A: float | None = field(
        None,
        unit="A",
        doc="A variable resistor keeps the emitter current I_C at most this",
        gt=0,
        le=1e3,
    )
    emitter_duty_cycle: float = field(
        1.0, doc="Fraction of each emitter period with the emitter on", gt=0, le=1
    )
    emitter_period_s: float = field(600.0, unit="s", doc="Emitter duty-cycle period", gt=0, le=1e7)
    emitter_sunlight_only: bool = field(False, doc="Run the emitter only in sunlight")
    keep_altitude_km: float | None = field(
        None,
        unit="km",
        doc="Altitude keeping (mode = 'active'): the supply runs only while the mean altitude "
        "a − R_E is below this",
        ge=100.0,
        le=5000.0,
    )

    @model_validator(mode="after")
    def _check(self) -> Circuit:
        supply = {"supply_voltage_V": self.supply_voltage_V, "supply_power_W": self.supply_power_W}
        given = [k for k, v in supply.items() if v is not None]
        if self.element == "power-supply":
            if len(given) != 1:
                raise ValueError(
                    "element = 'power-supply' needs exactly one of supply_voltage_V or "
                    f"supply_power_W (got {', '.join(given) or 'neither'})"
                )
        elif given:
            raise ValueError(
                f"{' and '.join(given)} belong to element = 'power-supply' "
                f"(element is {self.element!r})"
            )
        if self.mode == "active" and self.element != "power-supply":
            raise ValueError(
                "mode = 'active' needs element = 'power-supply' with supply_voltage_V or "
                "supply_power_W > 0 (the supply does the work)"
            )
        if self.element == "resistor" and self.resistance_ohm is None:
            raise ValueError("element = 'resistor' needs resistance_ohm (> 0 Ω)")
        if self.element != "resistor" and self.resistance_ohm is not None:
            raise ValueError(
                f"resistance_ohm belongs to element = 'resistor' (element is {self.element!r})"
            )
        return self


class Coating(Section):
    """The low-work-function coating of an LWT tape (models.current = 'lwt'; physics-notes §8,
    baretether.physics.emission)."""

    work_function_eV: float = field(
        2.6,
        unit="eV",
        doc="Work function W (default: C12A7:e⁻ on tape samples, ≈ 2.6 eV measured; "
        "Fabian-Plaza et al. 2020)",
        gt=0,
        le=10,
    )
    richardson_factor: float = field(
        1.0, doc="Factor on the Richardson–Dushman constant A_RD = 1.20e6 A/m²K²", ge=0, le=10
    )
    photoemission_A_m2: float = field(
        1e-2,
        unit="A/m²",
        doc="Photoelectric current density at normal incidence, 1 AU (default: E.T.PACK's "
        "design target, not a measured value)",
        ge=0,
        le=10,
    )
    absorptivity: float = field(
        0.9, doc="Solar absorptivity α (default: an assumption, no measured value)", gt=0, le=1
    )
    emissivity: float = field(
        0.9, doc="Infrared emissivity ε (default: an assumption, no measured value)", gt=0, le=1
    )
