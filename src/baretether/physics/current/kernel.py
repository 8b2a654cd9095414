"""The one current kernel: which model a state needs, and the cached tables it reads.

:func:`tether_current_kernel` is the only place where the current is computed: the propagators,
the averaged model, the optimization module and the tests all call it (the friendly
:func:`baretether.physics.current.tether_current` wraps it for scalar use).
"""

from __future__ import annotations

import math
from functools import cache

import numpy as np

from baretether.jit import njit
from baretether.physics.current.inputs import (
    MODEL_INSULATED,
    MODEL_LWT,
    MODEL_OFF,
    MODEL_SHORT,
    CurrentState,
    CurrentTables,
    OMLGrid,
    TetherCircuit,
    no_current,
)
from baretether.physics.current.models import (
    bare_tape_current,
    characteristic_length,
    emitting_current,
    insulated_current,
    oml_efficiency,
    passive_load,
    short_circuit_current,
    thrust_current,
)
from baretether.physics.laframboise import CURRENT_AT_ETA_25, oml_reduction_factors
from baretether.physics.oml_table import oml_table


@njit(cache=True, refcount=False)
def current_can_flow(E_m: float, circuit: TetherCircuit) -> bool:
    """Whether the circuit lets a current flow with the motional field E_m [V/m] along u_t (its
    sign; whether the plasma then gives one is the kernel's): either way for an active element,
    an emitting (LWT) tape or a tape collecting ions; through hollow cathodes one way (E_m > 0)
    with one, either way with two. THE flow rule: the kernel's, and the optimizer's profiles'
    (their f_τ and the samples they evaluate)."""
    if circuit.element.active or circuit.model == MODEL_LWT or circuit.plasma.ion_collection:
        return abs(E_m) > 0.0
    return E_m > 0.0 or (abs(E_m) > 0.0 and circuit.contactor.hollow_cathodes > 1)


@njit(cache=True)
def currents_can_flow(E_m: np.ndarray, circuit: TetherCircuit) -> np.ndarray:
    """:func:`current_can_flow` of each field of an array."""
    out = np.empty(E_m.size, dtype=np.bool_)
    for k in range(E_m.size):
        out[k] = current_can_flow(E_m[k], circuit)
    return out


@njit(cache=True, refcount=False)
def tether_current_kernel(
    E_m: float,
    n_e: float,
    B_T: float,
    circuit: TetherCircuit,
    tables: CurrentTables,
    emitter_on: float,
    emission_A_m: float,
) -> CurrentState:
    """The tether's current for motional field E_m [V/m] (along u_t), electron density n_e
    [m⁻³], field magnitude B_T [T] (``insulated`` only) and, for ``lwt``, the coating's emission
    per unit length [A/m] (:func:`baretether.physics.emission.emission_per_length`). Never NaN
    for finite inputs."""
    if circuit.model == MODEL_OFF:
        return no_current(math.inf, 1.0)
    G = oml_efficiency(circuit, tables, n_e)
    E = abs(E_m)
    tape = circuit.tape
    L_star = characteristic_length(E, n_e, tape.h_eff_m, tape.conductivity_S_m, G)
    collects = E > 0.0 and n_e > 0.0 and math.isfinite(L_star)
    if circuit.element.active:
        if collects and emitter_on > 0.0:
            return thrust_current(E_m, L_star, G, circuit, emitter_on)
        return no_current(L_star, G)
    if circuit.model == MODEL_LWT or circuit.plasma.ion_collection:
        if collects:
            return emitting_current(E_m, L_star, G, circuit, tables, emitter_on, emission_A_m)
        return no_current(L_star, G)
    # a hollow-cathode contactor: current one way, or either way with two cathodes
    if not (n_e > 0.0 and emitter_on > 0.0 and current_can_flow(E_m, circuit)):
        return no_current(L_star, G)
    load = passive_load(circuit, E_m)
    sign = 1.0 if E_m > 0.0 else -1.0
    if circuit.model == MODEL_SHORT:
        return short_circuit_current(load, L_star, sign, emitter_on)
    if circuit.model == MODEL_INSULATED:
        return insulated_current(load, circuit, E, n_e, B_T, L_star, sign, emitter_on)
    return bare_tape_current(load, circuit, tables, E, L_star, G, sign, emitter_on)


@cache
def current_tables() -> CurrentTables:
    """The kernel's tables: the OML table and G on 2001 radii, both cached on disk (G is cached
    so that a start-up needs no scipy, issue 19)."""
    from baretether.cache import cached_arrays

    table = oml_table()
    inputs = {"version": 1, "radii": [0.0, 100.0, 2001], "current": CURRENT_AT_ETA_25.tolist()}

    def build() -> dict[str, np.ndarray]:
        radius = np.linspace(0.0, 100.0, 2001)
        return {"radius": radius, "values": oml_reduction_factors(radius)}

    g = cached_arrays("laframboise-g", inputs, build, single=True)
    return CurrentTables(
        oml_anodic=table.anodic,
        oml_root=table.root,
        oml_grid=OMLGrid(x0=table.x0, dx=table.dx, z0=table.z0, dz=table.dz),
        g_radius=g["radius"],
        g_values=g["values"],
    )
