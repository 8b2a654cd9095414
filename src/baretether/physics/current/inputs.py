"""The current kernel's named inputs and result (SI units): the circuit, the tables, the state.

:class:`TetherCircuit` is built from sub-tuples, one per part of the circuit (tape, contactor,
element, plasma, coating), so that a kernel changing one part (the optimization's grid of tapes,
:func:`with_tape`) names the others once and copies no field by hand.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from baretether.constants import ATOMIC_MASS_KG
from baretether.jit import njit
from baretether.names import CIRCUIT_ELEMENTS, CURRENT_MODELS
from baretether.physics.emission import Coating

MODEL_SHORT, MODEL_OML, MODEL_BEYOND, MODEL_INSULATED, MODEL_LWT, MODEL_OFF = (
    CURRENT_MODELS.index(name)
    for name in ("short-circuit", "oml", "beyond-oml", "insulated", "lwt", "off")
)
OXYGEN_ION_MASS_KG = 16.0 * ATOMIC_MASS_KG
"""O⁺, the dominant ion of the F region and the topside (the default ion mass)."""
ELEMENT_NONE, ELEMENT_SUPPLY, ELEMENT_RESISTOR = (
    CIRCUIT_ELEMENTS.index(name) for name in ("none", "power-supply", "resistor")
)


class TapeInputs(NamedTuple):
    """The conductive tape: its bare and insulated lengths and its cross-section."""

    bare_length_m: float
    insulated_length_m: float
    width_m: float
    h_eff_m: float  # 2A/p
    area_m2: float
    perimeter_m: float
    conductivity_S_m: float


class ContactorInputs(NamedTuple):
    """The hollow cathodes: 0 (an LWT floating), 1 (at the satellite) or 2 (one at each end)."""

    hollow_cathodes: int
    emitter_drop_V: float  # |ΔV_HC|


class ElementInputs(NamedTuple):
    """The circuit element between the tether and the emitter, the cap, the mode."""

    kind: int  # index into CIRCUIT_ELEMENTS
    supply_voltage_V: float  # used when supply_power_W is 0
    supply_power_W: float  # > 0: a power-set supply
    resistance_ohm: float
    max_current_A: float  # inf: no cap
    active: bool  # active mode: the supply drives the current against the EMF (thrust)


class PlasmaInputs(NamedTuple):
    """What the beyond-OML, insulated and ion-collecting models need of the plasma and anode."""

    electron_temperature_K: float
    anode_radius_m: float  # the insulated tether's spherical anode
    ion_collection: bool  # OML ion collection on the cathodic segment
    ion_mass_kg: float


class TetherCircuit(NamedTuple):
    """The tether and its circuit, the kernel's per-mission input."""

    model: int  # index into CURRENT_MODELS
    tape: TapeInputs
    contactor: ContactorInputs
    element: ElementInputs
    plasma: PlasmaInputs
    coating: Coating  # the LWT coating (NO_COATING for a plain tape)


class OMLGrid(NamedTuple):
    """The fast OML table's grid: x = ln ξ_L from x0 by dx, z from z0 by dz
    (:class:`baretether.physics.oml_table.OMLTable`)."""

    x0: float
    dx: float
    z0: float
    dz: float


class CurrentTables(NamedTuple):
    """Cached tables of the kernel: the fast OML table and the beyond-OML G curve."""

    oml_anodic: np.ndarray
    oml_root: np.ndarray
    oml_grid: OMLGrid
    g_radius: np.ndarray  # tape radius w/4 over λ_De
    g_values: np.ndarray


class CurrentState(NamedTuple):
    """The tether's electrical state at one point of the orbit (SI units)."""

    current_A: float  # ∫ I dx / L over the whole tether, signed along u_t (the force's current)
    i_av: float  # I_av/I* over the bare segment
    emitter_current_A: float  # I_C, into the emitter
    max_current_A: float
    max_bias_V: float
    L_star_m: float
    anodic_length_m: float
    f_e: float  # force centre over the whole tether, from the anodic end
    oml_efficiency: float  # G
    supply_power_W: float  # drawn from the supply
    harvested_power_W: float  # delivered by the resistor and the current limiter
    emitted_fraction: float  # of the collected electrons, the share returned by the coating/ions
    centroid_m: float  # ∫ s I ds / ∫ I ds over the conductive tape, s from its satellite end


@njit(cache=True, refcount=False)
def no_current(L_star_m: float, G: float) -> CurrentState:
    """The state of a tether that carries no current (L* and G still reported; f_e at the
    midpoint; the centroid 0, its first moment is 0 anyway)."""
    return CurrentState(
        current_A=0.0,
        i_av=0.0,
        emitter_current_A=0.0,
        max_current_A=0.0,
        max_bias_V=0.0,
        L_star_m=L_star_m,
        anodic_length_m=0.0,
        f_e=0.5,
        oml_efficiency=G,
        supply_power_W=0.0,
        harvested_power_W=0.0,
        emitted_fraction=0.0,
        centroid_m=0.0,
    )


@njit(cache=True, refcount=False)
def current_centroid(f_e: float, anode_far: bool, start_m: float, span_m: float) -> float:
    """The current's centroid [m from the satellite end of the conductive tape] of a profile
    spanning [start, start + span] whose torque factor f_e is measured from the anodic end A:
    A at the far end when the current runs along u_t (away from the satellite), else at the
    near end (manual Fig. 1: the satellite at the cathodic end)."""
    if anode_far:
        return start_m + (1.0 - f_e) * span_m
    return start_m + f_e * span_m


@njit(cache=True, refcount=False)
def with_tape(circuit: TetherCircuit, model: int, tape: TapeInputs) -> TetherCircuit:
    """``circuit`` with another model and tape: the optimization's grid inside numba, where
    NamedTuple._replace is not available."""
    return TetherCircuit(
        model=model,
        tape=tape,
        contactor=circuit.contactor,
        element=circuit.element,
        plasma=circuit.plasma,
        coating=circuit.coating,
    )
