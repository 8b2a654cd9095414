"""The scalar, friendly layer of the current: the tape, contactor and element as a user gives
them, checked, and :func:`tether_current` at one point (the kernel wrapped)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from baretether.names import CURRENT_MODELS
from baretether.physics.current.inputs import (
    CIRCUIT_ELEMENTS,
    OXYGEN_ION_MASS_KG,
    ContactorInputs,
    CurrentState,
    ElementInputs,
    PlasmaInputs,
    TapeInputs,
    TetherCircuit,
)
from baretether.physics.current.kernel import current_tables, tether_current_kernel
from baretether.physics.emission import NO_COATING, Coating
from baretether.physics.plasma import DEFAULT_ANODE_RADIUS_M, DEFAULT_ELECTRON_TEMPERATURE_K


@dataclass(frozen=True)
class Tape:
    """The conductive tape: length, width, thickness [m] and conductivity [S/m]."""

    length_m: float
    width_m: float
    thickness_m: float
    conductivity_S_m: float

    @property
    def area_m2(self) -> float:
        return self.width_m * self.thickness_m

    @property
    def perimeter_m(self) -> float:
        return 2.0 * (self.width_m + self.thickness_m)

    @property
    def h_eff_m(self) -> float:
        """h = 2A/p (manual eq. 44)."""
        return 2.0 * self.area_m2 / self.perimeter_m

    @property
    def equivalent_radius_m(self) -> float:
        """OML-equivalent cylinder radius of a thin tape, w/4 (Sanmartín & Estes 1999)."""
        return self.width_m / 4.0


@dataclass(frozen=True)
class Contactor:
    """Hollow cathodes (1 or 2) and their potential drop |ΔV_HC| [V]."""

    hollow_cathodes: int = 1
    hc_drop_V: float = 20.0


@dataclass(frozen=True)
class Element:
    """The circuit element between the tether and the emitter, and the current cap."""

    kind: str = "none"  # one of CIRCUIT_ELEMENTS
    supply_voltage_V: float = 0.0
    supply_power_W: float = 0.0
    resistance_ohm: float = 0.0
    max_current_A: float = math.inf


def tether_circuit(
    model: str,
    tape: Tape,
    contactor: Contactor = Contactor(),
    element: Element = Element(),
    *,
    insulated_length_m: float = 0.0,
    T_e_K: float = DEFAULT_ELECTRON_TEMPERATURE_K,
    anode_radius_m: float = DEFAULT_ANODE_RADIUS_M,
    coating: Coating = NO_COATING,
    ion_collection: bool = False,
    ion_mass_kg: float = OXYGEN_ION_MASS_KG,
    active: bool = False,
) -> TetherCircuit:
    """The kernel input for a tape whose bare part is ``tape.length_m`` (plus an insulated
    segment of ``insulated_length_m``). Raises ValueError naming a bad model or value."""
    if model not in CURRENT_MODELS:
        raise ValueError(f"current model {model!r}: must be one of {', '.join(CURRENT_MODELS)}")
    if element.kind not in CIRCUIT_ELEMENTS:
        raise ValueError(
            f"circuit element {element.kind!r}: must be one of {', '.join(CIRCUIT_ELEMENTS)}"
        )
    if contactor.hollow_cathodes not in ((0, 1, 2) if model == "lwt" else (1, 2)):
        raise ValueError(
            f"hollow_cathodes = {contactor.hollow_cathodes!r}: must be 1 or 2 (0 only for 'lwt')"
        )
    if not T_e_K > 0.0:
        raise ValueError(f"T_e_K = {T_e_K!r}: must be > 0")
    return TetherCircuit(
        model=CURRENT_MODELS.index(model),
        tape=TapeInputs(
            bare_length_m=float(tape.length_m),
            insulated_length_m=float(insulated_length_m),
            width_m=float(tape.width_m),
            h_eff_m=float(tape.h_eff_m),
            area_m2=float(tape.area_m2),
            perimeter_m=float(tape.perimeter_m),
            conductivity_S_m=float(tape.conductivity_S_m),
        ),
        contactor=ContactorInputs(
            hollow_cathodes=int(contactor.hollow_cathodes),
            emitter_drop_V=float(contactor.hc_drop_V),
        ),
        element=ElementInputs(
            kind=CIRCUIT_ELEMENTS.index(element.kind),
            supply_voltage_V=float(element.supply_voltage_V),
            supply_power_W=float(element.supply_power_W),
            resistance_ohm=float(element.resistance_ohm),
            max_current_A=float(element.max_current_A),
            active=bool(active),
        ),
        plasma=PlasmaInputs(
            electron_temperature_K=float(T_e_K),
            anode_radius_m=float(anode_radius_m),
            ion_collection=bool(ion_collection),
            ion_mass_kg=float(ion_mass_kg),
        ),
        coating=Coating(*(float(x) for x in coating)),
    )


def tether_current(
    model: str,
    E_m: float,
    n_e: float,
    tape: Tape,
    contactor: Contactor = Contactor(),
    element: Element = Element(),
    *,
    B_T: float | None = None,
    insulated_length_m: float = 0.0,
    T_e_K: float = DEFAULT_ELECTRON_TEMPERATURE_K,
    anode_radius_m: float = DEFAULT_ANODE_RADIUS_M,
    emitter_on: float = 1.0,
    emission_A_m: float = 0.0,
    ion_collection: bool = False,
    ion_mass_kg: float = OXYGEN_ION_MASS_KG,
    active: bool = False,
) -> CurrentState:
    """:func:`tether_current_kernel` at one point, with checked inputs.

    ``B_T`` (field magnitude, tesla) is needed by ``insulated`` only; ``T_e_K`` by ``beyond-oml``
    and ``insulated``. Raises ValueError for an unknown model or non-physical inputs.
    """
    circuit = tether_circuit(
        model,
        tape,
        contactor,
        element,
        insulated_length_m=insulated_length_m,
        T_e_K=T_e_K,
        anode_radius_m=anode_radius_m,
        ion_collection=ion_collection,
        ion_mass_kg=ion_mass_kg,
        active=active,
    )
    for name, value in (("E_m", E_m), ("n_e", n_e), ("emission_A_m", emission_A_m)):
        if not math.isfinite(value):
            raise ValueError(f"{name} = {value!r}: must be finite")
    if n_e < 0.0:
        raise ValueError(f"n_e = {n_e!r}: must be ≥ 0")
    if model == "insulated" and (B_T is None or not (math.isfinite(B_T) and B_T > 0.0)):
        raise ValueError(f"B_T = {B_T!r}: the insulated model needs the field magnitude > 0")
    if emission_A_m < 0.0:
        raise ValueError(f"emission_A_m = {emission_A_m!r}: must be ≥ 0")
    return tether_current_kernel(
        float(E_m),
        float(n_e),
        float(B_T or 0.0),
        circuit,
        current_tables(),
        float(emitter_on),
        float(emission_A_m),
    )
