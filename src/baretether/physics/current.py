"""The tether current: one numba kernel for every current model, circuit element and contactor.

:func:`tether_current_kernel` is the only place where the current is computed: the propagators,
the circular model, the optimization module and the tests all call it (the friendly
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

Adding a model: a code in ``CURRENT_MODELS``, a branch in :func:`tether_current_kernel`, its
fields in :class:`TetherCircuit` and the schema, its tests (docs/architecture.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from typing import NamedTuple

import numpy as np

from baretether.constants import (
    ATOMIC_MASS_KG,
    BOLTZMANN_J_K,
    ELECTRON_MASS_KG,
    ELEMENTARY_CHARGE_C,
    VACUUM_PERMITTIVITY_F_M,
)
from baretether.jit import njit
from baretether.names import CURRENT_MODELS
from baretether.physics.emission import NO_COATING, Coating
from baretether.physics.laframboise import (
    CURRENT_AT_ETA_25,
    oml_reduction_factors,
)
from baretether.physics.oml import thrust_profile
from baretether.physics.oml_table import lookup_circuit, lookup_emitting, lookup_oml, oml_table
from baretether.physics.plasma import DEFAULT_ANODE_RADIUS_M, DEFAULT_ELECTRON_TEMPERATURE_K

MODEL_SHORT, MODEL_OML, MODEL_BEYOND, MODEL_INSULATED, MODEL_LWT = range(5)
OXYGEN_ION_MASS_KG = 16.0 * ATOMIC_MASS_KG
"""O⁺, the dominant ion of the F region and the topside (the default ion mass)."""
CIRCUIT_ELEMENTS = ("none", "power-supply", "resistor")
ELEMENT_NONE, ELEMENT_SUPPLY, ELEMENT_RESISTOR = range(3)
L_STAR_FACTOR = 9.0 * math.pi**2 / 128.0 * ELECTRON_MASS_KG / ELEMENTARY_CHARGE_C**3
"""(9π²/128) m_e/e³, the constant of L* (manual eq. 44)."""


class TetherCircuit(NamedTuple):
    """The tether and its circuit, the kernel's per-mission input (SI units)."""

    model: int  # index into CURRENT_MODELS
    bare_length_m: float
    insulated_length_m: float
    width_m: float
    h_eff_m: float  # 2A/p
    area_m2: float
    conductivity_S_m: float
    hollow_cathodes: int  # 0 (an LWT floating), 1 (at the satellite) or 2 (one at each end)
    emitter_drop_V: float  # |ΔV_HC|
    element: int  # index into CIRCUIT_ELEMENTS
    supply_voltage_V: float  # used when supply_power_W is 0
    supply_power_W: float  # > 0: a power-set supply
    resistance_ohm: float
    max_current_A: float  # inf: no cap
    electron_temperature_K: float
    anode_radius_m: float
    perimeter_m: float
    coating: Coating  # the LWT coating (NO_COATING for a plain tape)
    ion_collection: bool  # OML ion collection on the cathodic segment
    ion_mass_kg: float
    active: bool  # active mode: the supply drives the current against the EMF (thrust)


class CurrentTables(NamedTuple):
    """Cached tables of the kernel: the fast OML table and the beyond-OML G curve."""

    oml_anodic: np.ndarray
    oml_root: np.ndarray
    oml_grid: np.ndarray  # x0, dx, z0, dz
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


@njit(cache=True)
def with_tape(
    circuit: TetherCircuit, model: int, bare_length_m: float, h_eff_m: float, area_m2: float
) -> TetherCircuit:
    """``circuit`` with another model and tape (bare length, h, area): the optimization's grid
    inside numba, where NamedTuple._replace is not available. Keep in step with the fields."""
    c = circuit
    return TetherCircuit(
        model,
        bare_length_m,
        c.insulated_length_m,
        c.width_m,
        h_eff_m,
        area_m2,
        c.conductivity_S_m,
        c.hollow_cathodes,
        c.emitter_drop_V,
        c.element,
        c.supply_voltage_V,
        c.supply_power_W,
        c.resistance_ohm,
        c.max_current_A,
        c.electron_temperature_K,
        c.anode_radius_m,
        c.perimeter_m,
        c.coating,
        c.ion_collection,
        c.ion_mass_kg,
        c.active,
    )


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
        oml_grid=np.array([table.x0, table.dx, table.z0, table.dz]),
        g_radius=g["radius"],
        g_values=g["values"],
    )


@njit(cache=True)
def characteristic_length(
    E_m: float, n_e: float, h_eff_m: float, conductivity_S_m: float, G: float = 1.0
) -> float:
    """L* [m] (manual eq. 44); infinite when n_e, E_m or G is 0 (no collection)."""
    E = abs(E_m)
    if n_e <= 0.0 or G <= 0.0 or E == 0.0:
        return math.inf
    return (L_STAR_FACTOR * conductivity_S_m**2 * E * h_eff_m**2 / (n_e * n_e * G * G)) ** (
        1.0 / 3.0
    )


@njit(cache=True)
def parker_murphy_current(
    bias_V: float, n_e: float, B_T: float, T_e_K: float, radius_m: float
) -> float:
    """Parker–Murphy current [A] to a sphere of radius R at bias Φ (Boltzmann for Φ < 0)."""
    half_thermal = _half_thermal(n_e, T_e_K, radius_m)
    if bias_V < 0.0:
        return half_thermal * math.exp(ELEMENTARY_CHARGE_C * bias_V / (BOLTZMANN_J_K * T_e_K))
    phi_0 = ELEMENTARY_CHARGE_C * B_T**2 * radius_m**2 / (8.0 * ELECTRON_MASS_KG)
    return half_thermal * (1.0 + math.sqrt(bias_V / phi_0))


@njit(cache=True)
def parker_murphy_bias(
    current_A: float, n_e: float, B_T: float, T_e_K: float, radius_m: float
) -> float:
    """The bias [V] at which the Parker–Murphy sphere collects ``current_A`` (the inverse law)."""
    ratio = current_A / _half_thermal(n_e, T_e_K, radius_m)
    if ratio >= 1.0:
        phi_0 = ELEMENTARY_CHARGE_C * B_T**2 * radius_m**2 / (8.0 * ELECTRON_MASS_KG)
        return phi_0 * (ratio - 1.0) ** 2
    return BOLTZMANN_J_K * T_e_K / ELEMENTARY_CHARGE_C * math.log(ratio)


@njit(cache=True)
def _half_thermal(n_e: float, T_e_K: float, radius_m: float) -> float:
    """Half the random thermal current to a sphere, 2πR² e n_e √(kT_e/2πm_e) [A]."""
    j_th = (
        ELEMENTARY_CHARGE_C
        * n_e
        * math.sqrt(BOLTZMANN_J_K * T_e_K / (2.0 * math.pi * ELECTRON_MASS_KG))
    )
    return 2.0 * math.pi * radius_m**2 * j_th


@njit(cache=True)
def parker_murphy_circuit(
    emf_V: float,
    resistance_ohm: float,
    supply_power_W: float,
    n_e: float,
    B_T: float,
    T_e_K: float,
    radius_m: float,
) -> tuple[float, float]:
    """(current [A], anode bias [V]) of emf + P/I = Φ(I) + I R, Φ the inverse Parker–Murphy law.

    The residual falls monotonically in ln I: bisection to 1e-13 in ln I.
    """
    half = _half_thermal(n_e, T_e_K, radius_m)
    lo = math.log(half) - 80.0
    hi = math.log(max(half, abs(emf_V) / resistance_ohm, 1e-30)) + 1.0
    if supply_power_W > 0.0:
        hi = max(hi, 0.5 * math.log(supply_power_W / resistance_ohm) + 1.0)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        current = math.exp(mid)
        bias = parker_murphy_bias(current, n_e, B_T, T_e_K, radius_m)
        if emf_V + supply_power_W / current - current * resistance_ohm - bias > 0.0:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-13:
            break
    current = math.exp(0.5 * (lo + hi))
    return current, parker_murphy_bias(current, n_e, B_T, T_e_K, radius_m)


@njit(cache=True)
def oml_efficiency(circuit: TetherCircuit, tables: CurrentTables, n_e: float) -> float:
    """G = I/I_OML: 1 except for ``beyond-oml`` (Laframboise at radius w/4 over λ_De)."""
    if circuit.model != MODEL_BEYOND or n_e <= 0.0:
        return 1.0
    debye = math.sqrt(
        VACUUM_PERMITTIVITY_F_M
        * BOLTZMANN_J_K
        * circuit.electron_temperature_K
        / (n_e * ELEMENTARY_CHARGE_C**2)
    )
    return np.interp(circuit.width_m / 4.0 / debye, tables.g_radius, tables.g_values)


@njit(cache=True)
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
    G = oml_efficiency(circuit, tables, n_e)
    E = abs(E_m)
    L_star = characteristic_length(E, n_e, circuit.h_eff_m, circuit.conductivity_S_m, G)
    sign = 1.0 if E_m > 0.0 else -1.0
    none = CurrentState(0.0, 0.0, 0.0, 0.0, 0.0, L_star, 0.0, 0.5, G, 0.0, 0.0, 0.0)
    if circuit.active:
        if E > 0.0 and n_e > 0.0 and math.isfinite(L_star) and emitter_on > 0.0:
            return _thrust_current(E_m, L_star, G, circuit, emitter_on, none)
        return none
    if circuit.model == MODEL_LWT or circuit.ion_collection:
        if E > 0.0 and n_e > 0.0 and math.isfinite(L_star):
            return _emitting_current(
                E_m, L_star, G, circuit, tables, emitter_on, emission_A_m, none
            )
        return none
    flows = (
        E > 0.0 and n_e > 0.0 and emitter_on > 0.0 and (E_m > 0.0 or circuit.hollow_cathodes > 1)
    )
    if not flows:
        return none
    forward = E_m > 0.0
    L_b = circuit.bare_length_m
    L_i = circuit.insulated_length_m if forward else 0.0
    length = circuit.bare_length_m + circuit.insulated_length_m
    element = circuit.element if forward else ELEMENT_NONE
    V_ps, P_ps, R = 0.0, 0.0, 0.0
    if element == ELEMENT_SUPPLY:
        if circuit.supply_power_W > 0.0:
            P_ps = circuit.supply_power_W
        else:
            V_ps = circuit.supply_voltage_V
    elif element == ELEMENT_RESISTOR:
        R = circuit.resistance_ohm
    sigma_A = circuit.conductivity_S_m * circuit.area_m2
    I_star = circuit.conductivity_S_m * E * circuit.area_m2
    I_cap = circuit.max_current_A if forward else math.inf

    if circuit.model == MODEL_SHORT:
        current = min(I_star, I_cap)
        return CurrentState(
            sign * current * emitter_on,
            current / I_star,
            current * emitter_on,
            current,
            0.0,
            L_star,
            L_b,
            0.5,
            1.0,
            0.0,
            0.0,
            0.0,
        )
    if circuit.model == MODEL_INSULATED:
        emf = E * length - circuit.emitter_drop_V + V_ps
        current, bias = parker_murphy_circuit(
            emf,
            length / sigma_A + R,
            P_ps,
            n_e,
            B_T,
            circuit.electron_temperature_K,
            circuit.anode_radius_m,
        )
        harvested = R * current * current
        if current > I_cap:
            # the limiter takes up what the anode, the tape and R no longer drop at I_cap
            limited_bias = parker_murphy_bias(
                I_cap, n_e, B_T, circuit.electron_temperature_K, circuit.anode_radius_m
            )
            taken = emf + P_ps / I_cap - limited_bias - I_cap * (length / sigma_A + R)
            current, bias = I_cap, limited_bias
            harvested = R * current * current + max(taken, 0.0) * current
        drawn = V_ps * current + P_ps
        return CurrentState(
            sign * current * emitter_on,
            current / I_star,
            current * emitter_on,
            current,
            bias,
            L_star,
            0.0,
            0.5,
            1.0,
            drawn * emitter_on,
            harvested * emitter_on,
            0.0,
        )
    # bare tape (oml, beyond-oml)
    if not math.isfinite(L_star):
        return none
    g = tables.oml_grid
    xi_L = L_b / L_star
    phi_C0 = (circuit.emitter_drop_V - V_ps - E * L_i) / (E * L_star)
    rho = (R * sigma_A + L_i) / L_star
    p = P_ps / (I_star * E * L_star)
    i_max = I_cap / I_star
    cap = 0.0
    if rho == 0.0 and p == 0.0 and phi_C0 >= 0.0 and not math.isfinite(i_max):
        i_av, i_C, phi_A, xi_B, f_e = lookup_oml(
            tables.oml_anodic, tables.oml_root, g[0], g[1], g[2], g[3], xi_L, phi_C0
        )
        end = -phi_C0
    else:
        i_av, i_C, phi_A, xi_B, f_e, end, cap = lookup_circuit(
            tables.oml_anodic,
            tables.oml_root,
            g[0],
            g[1],
            g[2],
            g[3],
            xi_L,
            phi_C0,
            rho,
            p,
            i_max,
        )
    if i_C <= 0.0:
        return none
    I_C = i_C * I_star
    if L_i > 0.0:
        # the insulated segment carries I_C over [L_b, L_b + L_i] from A
        bare_charge = i_av * I_star * L_b
        total = bare_charge + I_C * L_i
        current = total / length
        f_e = (f_e * L_b * bare_charge + I_C * L_i * (L_b + 0.5 * L_i)) / (length * total)
    else:
        current = i_av * I_star * L_b / length if length != L_b else i_av * I_star
    drawn = V_ps * I_C + P_ps
    harvested = R * I_C * I_C + cap * E * L_star * I_C
    return CurrentState(
        sign * current * emitter_on,
        i_av,
        I_C * emitter_on,
        I_C,
        max(phi_A, end) * E * L_star,
        L_star,
        xi_B * L_star,
        f_e,
        G,
        drawn * emitter_on,
        harvested * emitter_on,
        0.0,
    )


@njit(cache=True)
def _emitting_current(
    E_m: float,
    L_star: float,
    G: float,
    circuit: TetherCircuit,
    tables: CurrentTables,
    emitter_on: float,
    emission_A_m: float,
    none: CurrentState,
) -> CurrentState:
    """The bare segment whose cathodic part emits (an LWT coating) and/or collects ions, floating
    or with the hollow cathode of the cathodic end (physics.oml_table.lookup_emitting). The
    coating works either way and whether or not the hollow cathode runs; ``emitter_on`` is the
    hollow cathode's share of the time (the two solutions are mixed by it)."""
    E = abs(E_m)
    sign = 1.0 if E_m > 0.0 else -1.0
    forward = E_m > 0.0
    I_star = circuit.conductivity_S_m * E * circuit.area_m2
    L_b = circuit.bare_length_m
    xi_L = L_b / L_star
    eps = emission_A_m * L_star / I_star if circuit.model == MODEL_LWT else 0.0
    delta = 0.0
    if circuit.ion_collection:
        delta = 0.75 * math.sqrt(ELECTRON_MASS_KG / circuit.ion_mass_kg)
    has_cathode = circuit.hollow_cathodes >= (1 if forward else 2)
    R = circuit.resistance_ohm if forward and circuit.element == ELEMENT_RESISTOR else 0.0
    phi_C0 = circuit.emitter_drop_V / (E * L_star)
    rho = R * circuit.conductivity_S_m * circuit.area_m2 / L_star
    on = emitter_on if has_cathode else 0.0
    current = i_av = emitter = top = bias = anodic = f_e = harvested = 0.0
    weight_sum = 0.0
    for cathode in (False, True):
        weight = on if cathode else 1.0 - on
        if weight <= 0.0:
            continue
        sol = lookup_emitting(tables.oml_anodic, xi_L, eps, delta, cathode, phi_C0, rho)
        i_av_k, i_C, phi_A, xi_B, f_k, _, i_B = sol
        if i_B <= 0.0:
            continue
        I_C = i_C * I_star
        current += weight * i_av_k * I_star
        i_av += weight * i_av_k
        emitter += weight * I_C
        top = max(top, i_B * I_star)
        bias = max(bias, phi_A * E * L_star)
        anodic += weight * xi_B * L_star
        f_e += weight * f_k
        weight_sum += weight
        harvested += weight * R * I_C * I_C
    if weight_sum == 0.0 or current <= 0.0:
        return none
    length = circuit.bare_length_m + circuit.insulated_length_m
    force = current * L_b / length if length != L_b else current
    return CurrentState(
        sign * force,
        i_av,
        emitter,
        top,
        bias,
        L_star,
        anodic / weight_sum,
        f_e / weight_sum,
        G,
        0.0,
        harvested,
        _emitted(emitter, top),
    )


@njit(cache=True)
def _thrust_current(
    E_m: float,
    L_star: float,
    G: float,
    circuit: TetherCircuit,
    emitter_on: float,
    none: CurrentState,
) -> CurrentState:
    """Active mode (physics-notes §8): the supply drives the current against the motional field,
    so the Lorentz force pushes (physics.oml.thrust_profile). With one hollow cathode the
    current can only run along u_t, so the tape thrusts while E_m < 0 and the switch stays open
    while E_m > 0 (a reboost does not want drag); with two it always runs against E_m."""
    if E_m > 0.0 and circuit.hollow_cathodes < 2:
        return none
    E = abs(E_m)
    direction = 1.0 if E_m < 0.0 else -1.0  # the current's sign along u_t
    I_star = circuit.conductivity_S_m * E * circuit.area_m2
    xi_L = circuit.bare_length_m / L_star
    scale = E * L_star
    drop = circuit.emitter_drop_V
    if circuit.supply_power_W > 0.0:
        P = circuit.supply_power_W
        # i_C = f(φ_L) rises with the end bias φ_L(i) = (P/(i I*) − ΔV)/(E L*), which falls
        lo, hi = -60.0, math.log(P / (drop * I_star)) if drop > 0.0 else 10.0
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if mid <= lo or mid >= hi:
                break
            i = math.exp(mid)
            if thrust_profile(xi_L, (P / (i * I_star) - drop) / scale)[1] > i:
                lo = mid
            else:
                hi = mid
        i_C = math.exp(0.5 * (lo + hi))
        phi_L = (P / (i_C * I_star) - drop) / scale
        V_ps = P / (i_C * I_star)
    else:
        V_ps = circuit.supply_voltage_V
        phi_L = (V_ps - drop) / scale
    charge, i_C, _, collecting, moment = thrust_profile(xi_L, phi_L)
    if not i_C > 0.0:
        return none
    I_C = i_C * I_star
    f_e = moment / (xi_L * charge)
    if not 0.0 <= f_e <= 1.0:
        f_e = 0.5  # the identity cancels at absurd supply voltages (φ_L ≳ 1e10)
    length = circuit.bare_length_m + circuit.insulated_length_m
    average = charge / xi_L * I_star
    force = average * circuit.bare_length_m / length if length != circuit.bare_length_m else average
    return CurrentState(
        direction * force * emitter_on,
        charge / xi_L,
        I_C * emitter_on,
        I_C,
        phi_L * scale,
        L_star,
        collecting * L_star,
        f_e,
        G,
        V_ps * I_C * emitter_on,
        0.0,
        0.0,
    )


@njit(cache=True)
def _emitted(emitter_A: float, max_A: float) -> float:
    """Share of the collected current that leaves through the coating and the ions."""
    return 1.0 - emitter_A / max_A if max_A > 0.0 else 0.0


# --- the scalar, friendly layer -----------------------------------------------------------------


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
        bare_length_m=float(tape.length_m),
        insulated_length_m=float(insulated_length_m),
        width_m=float(tape.width_m),
        h_eff_m=float(tape.h_eff_m),
        area_m2=float(tape.area_m2),
        conductivity_S_m=float(tape.conductivity_S_m),
        hollow_cathodes=int(contactor.hollow_cathodes),
        emitter_drop_V=float(contactor.hc_drop_V),
        element=CIRCUIT_ELEMENTS.index(element.kind),
        supply_voltage_V=float(element.supply_voltage_V),
        supply_power_W=float(element.supply_power_W),
        resistance_ohm=float(element.resistance_ohm),
        max_current_A=float(element.max_current_A),
        electron_temperature_K=float(T_e_K),
        anode_radius_m=float(anode_radius_m),
        perimeter_m=float(tape.perimeter_m),
        coating=Coating(*(float(x) for x in coating)),
        ion_collection=bool(ion_collection),
        ion_mass_kg=float(ion_mass_kg),
        active=bool(active),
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
