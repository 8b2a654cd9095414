"""The tether current: one numba kernel for every current model, circuit element and contactor.

:func:`tether_current_kernel` is the only place where the current is computed: the propagators,
the averaged model, the optimization module and the tests all call it (the friendly
:func:`tether_current` wraps it for scalar use). Its inputs carry names: the mission's
:class:`TetherCircuit`, the cached :class:`CurrentTables`; its result is a :class:`CurrentState`.

Scales (manual eqs. 43–44, physics-notes §2), for a tape of width w, thickness t, conductivity σ:

    A = w t,  p = 2(w + t),  h = 2A/p  (≈ t for a thin tape; the radius for a round wire)
    I* = σ |E_m| A,   Φ* = |E_m| L*,
    L* = [ (9π²/128) m_e σ² |E_m| h² / (e³ N₀² G²) ]^{1/3}

and ξ_L = L_b/L* over the bare segment L_b. The average current is I_av = i_av I*, the maximum
current (at B, or at C when the whole segment collects) i_C I*, the maximum bias φ_A Φ*.

Contactor (manual §0.6.2.1(e), Fig. 1): the tether axis u_t is fixed by the deployment (up for
prograde, down for retrograde) and E_m = u_t·((v − ω_E × r) × B). With one hollow cathode (at the
satellite) the current flows only while E_m > 0; with two (one at each end) it flows either way,
with |E_m|, and the anodic end swaps. The sign of :attr:`CurrentState.current_A` is the
direction along u_t. ``emitter_on`` ∈ [0, 1] scales the current: 0 while the emitter is off
(duty cycle, eclipse), a fraction for orbit-averaged models.

Circuit (physics-notes §8; BETsMA v2.0, Sánchez-Arriaga et al., Acta Astronautica 198, 2022).
Between the bare segment's cathodic end C and the emitter at the satellite lie an insulated
segment of length L_i (EMF E_m L_i, resistance R_i = L_i/(σA), no collection) and the element:

    bias at C:  ΔV(L_b) = −ΔV_em + V_ps − R I_C + E_m L_i − R_i I_C,   V_ps = P_ps/I_C if power-set

a supply aiding the motional field (it consumes V_ps I_C) or a resistor (it delivers R I_C² to the
satellite); ``max_current_A`` is a variable resistor keeping I_C ≤ I_max (it delivers the power it
takes up). Normalized, this is :func:`baretether.physics.oml_table.lookup_circuit`'s end bias
−φ_C(i_C), whose φ_C0 may be negative. With the current reversed (two cathodes, E_m < 0) the far
cathode closes the circuit directly: no element, and the insulated segment, now at the anodic
end, carries no current.

Models, selected by name as in BETsMA:

- ``off``: no current at all (a failed or open contactor).
- ``short-circuit``: the upper bound I = I* (ideal collection and contactor, no drop).
- ``oml``: the bare tape in the orbital-motion-limited regime, G = 1 (fast exact table).
- ``beyond-oml``: OML with L* ∝ G^{-2/3}, G from Laframboise's cylinder results at the tape's
  equivalent radius w/4 in electron Debye lengths (see :mod:`baretether.physics.laframboise`).
- ``insulated``: an insulated tether with a spherical anode of radius R_a at the far end,
  collecting the Parker–Murphy current (Parker & Murphy, J. Geophys. Res. 72, 1967):
  I = (I_th/2)(1 + √(Φ/Φ₀)), Φ₀ = e B² R_a²/(8 m_e), I_th = 4πR_a² e n_e √(kT_e/2πm_e), with
  Boltzmann retardation I = (I_th/2) e^{eΦ/kT_e} for Φ < 0. The circuit closes through the tether
  resistance, the element and the hollow cathode: E_m L + V_ps = Φ + I (L/(σA) + R) + |ΔV_HC|.
  Default R_a = 0.8 m (the TSS-1R satellite, 1.6 m across).

The package: :mod:`.inputs` (the kernel's named inputs and result: the circuit from its tape,
contactor, element, plasma and coating sub-tuples; the tables; the state), :mod:`.models` (one
function per model, and the laws they share), :mod:`.kernel` (the short dispatching kernel and
its tables), :mod:`.scalar` (the checked, friendly layer: :func:`tether_current`).

Adding a model (docs/architecture.md): its name in :data:`baretether.names.CURRENT_MODELS` (the
schema's choice and the kernel's code), its function in :mod:`.models`, its branch in
:func:`~.kernel.tether_current_kernel`; its tests.
"""

from baretether.names import CURRENT_MODELS
from baretether.physics.current.inputs import (
    CIRCUIT_ELEMENTS,
    ELEMENT_NONE,
    ELEMENT_RESISTOR,
    ELEMENT_SUPPLY,
    MODEL_BEYOND,
    MODEL_INSULATED,
    MODEL_LWT,
    MODEL_OFF,
    MODEL_OML,
    MODEL_SHORT,
    OXYGEN_ION_MASS_KG,
    ContactorInputs,
    CurrentState,
    CurrentTables,
    ElementInputs,
    OMLGrid,
    PlasmaInputs,
    TapeInputs,
    TetherCircuit,
    current_centroid,
    no_current,
    with_tape,
)
from baretether.physics.current.kernel import (
    current_can_flow,
    current_tables,
    currents_can_flow,
    tether_current_kernel,
)
from baretether.physics.current.models import (
    L_STAR_FACTOR,
    characteristic_length,
    oml_efficiency,
    parker_murphy_bias,
    parker_murphy_circuit,
    parker_murphy_current,
)
from baretether.physics.current.scalar import (
    Contactor,
    Element,
    Tape,
    tether_circuit,
    tether_current,
)

__all__ = [
    "CIRCUIT_ELEMENTS",
    "CURRENT_MODELS",
    "ELEMENT_NONE",
    "ELEMENT_RESISTOR",
    "ELEMENT_SUPPLY",
    "L_STAR_FACTOR",
    "MODEL_BEYOND",
    "MODEL_INSULATED",
    "MODEL_LWT",
    "MODEL_OFF",
    "MODEL_OML",
    "MODEL_SHORT",
    "OXYGEN_ION_MASS_KG",
    "Contactor",
    "ContactorInputs",
    "CurrentState",
    "CurrentTables",
    "Element",
    "ElementInputs",
    "OMLGrid",
    "PlasmaInputs",
    "Tape",
    "TapeInputs",
    "TetherCircuit",
    "characteristic_length",
    "current_can_flow",
    "current_centroid",
    "current_tables",
    "currents_can_flow",
    "no_current",
    "oml_efficiency",
    "parker_murphy_bias",
    "parker_murphy_circuit",
    "parker_murphy_current",
    "tether_circuit",
    "tether_current",
    "tether_current_kernel",
    "with_tape",
]
