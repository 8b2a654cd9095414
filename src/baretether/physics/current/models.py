"""The current models, one function each, and the laws they share (module doc of the package:
the equations and their sources).

- :func:`short_circuit_current`, :func:`insulated_current`, :func:`bare_tape_current`: the
  passive currents of a hollow-cathode contactor, through the :class:`PassiveLoad` the element
  presents to them;
- :func:`emitting_current`: a cathodic segment that emits (LWT coating) and/or collects ions;
- :func:`thrust_current`: the active mode, a supply driving the current against E_m.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from baretether.constants import (
    BOLTZMANN_J_K,
    ELECTRON_MASS_KG,
    ELEMENTARY_CHARGE_C,
    VACUUM_PERMITTIVITY_F_M,
)
from baretether.jit import njit
from baretether.physics.current.inputs import (
    ELEMENT_NONE,
    ELEMENT_RESISTOR,
    ELEMENT_SUPPLY,
    MODEL_BEYOND,
    MODEL_LWT,
    CurrentState,
    CurrentTables,
    TetherCircuit,
    current_centroid,
    no_current,
)
from baretether.physics.oml import thrust_profile
from baretether.physics.oml_table import lookup_circuit, lookup_emitting, lookup_oml

L_STAR_FACTOR = 9.0 * math.pi**2 / 128.0 * ELECTRON_MASS_KG / ELEMENTARY_CHARGE_C**3
"""(9π²/128) m_e/e³, the constant of L* (manual eq. 44)."""


@njit(cache=True, refcount=False)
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


@njit(cache=True, refcount=False)
def parker_murphy_current(
    bias_V: float, n_e: float, B_T: float, T_e_K: float, radius_m: float
) -> float:
    """Parker–Murphy current [A] to a sphere of radius R at bias Φ (Boltzmann for Φ < 0)."""
    half_thermal = _half_thermal(n_e, T_e_K, radius_m)
    if bias_V < 0.0:
        return half_thermal * math.exp(ELEMENTARY_CHARGE_C * bias_V / (BOLTZMANN_J_K * T_e_K))
    phi_0 = ELEMENTARY_CHARGE_C * B_T**2 * radius_m**2 / (8.0 * ELECTRON_MASS_KG)
    return half_thermal * (1.0 + math.sqrt(bias_V / phi_0))


@njit(cache=True, refcount=False)
def parker_murphy_bias(
    current_A: float, n_e: float, B_T: float, T_e_K: float, radius_m: float
) -> float:
    """The bias [V] at which the Parker–Murphy sphere collects ``current_A`` (the inverse law)."""
    ratio = current_A / _half_thermal(n_e, T_e_K, radius_m)
    if ratio >= 1.0:
        phi_0 = ELEMENTARY_CHARGE_C * B_T**2 * radius_m**2 / (8.0 * ELECTRON_MASS_KG)
        return phi_0 * (ratio - 1.0) ** 2
    return BOLTZMANN_J_K * T_e_K / ELEMENTARY_CHARGE_C * math.log(ratio)


@njit(cache=True, refcount=False)
def _half_thermal(n_e: float, T_e_K: float, radius_m: float) -> float:
    """Half the random thermal current to a sphere, 2πR² e n_e √(kT_e/2πm_e) [A]."""
    j_th = (
        ELEMENTARY_CHARGE_C
        * n_e
        * math.sqrt(BOLTZMANN_J_K * T_e_K / (2.0 * math.pi * ELECTRON_MASS_KG))
    )
    return 2.0 * math.pi * radius_m**2 * j_th


@njit(cache=True, refcount=False)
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


@njit(cache=True, refcount=False)
def oml_efficiency(circuit: TetherCircuit, tables: CurrentTables, n_e: float) -> float:
    """G = I/I_OML: 1 except for ``beyond-oml`` (Laframboise at radius w/4 over λ_De)."""
    if circuit.model != MODEL_BEYOND or n_e <= 0.0:
        return 1.0
    debye = math.sqrt(
        VACUUM_PERMITTIVITY_F_M
        * BOLTZMANN_J_K
        * circuit.plasma.electron_temperature_K
        / (n_e * ELEMENTARY_CHARGE_C**2)
    )
    # linear in the uniform radius table (np.interp would allocate: refcount=False)
    radius, values = tables.g_radius, tables.g_values
    n = radius.size
    t = (circuit.tape.width_m / 4.0 / debye - radius[0]) / (radius[n - 1] - radius[0]) * (n - 1)
    if not t > 0.0:
        return values[0]
    if t >= n - 1:
        return values[n - 1]
    k = int(t)
    return values[k] + (t - k) * (values[k + 1] - values[k])


class PassiveLoad(NamedTuple):
    """The circuit as a passive current of direction ``forward`` (E_m > 0, along u_t) sees it:
    with the current reversed (two cathodes, E_m < 0) the far cathode closes the circuit
    directly, so no element, no cap and no insulated segment (now at the anodic end)."""

    forward: bool
    bare_length_m: float  # L_b
    insulated_length_m: float  # L_i in the circuit
    length_m: float  # the whole conductive length (the force's)
    supply_voltage_V: float
    supply_power_W: float
    resistance_ohm: float
    max_current_A: float
    sigma_A: float  # σA [S m]
    I_star: float  # σ |E_m| A [A]


@njit(cache=True, refcount=False)
def passive_load(circuit: TetherCircuit, E_m: float) -> PassiveLoad:
    """The :class:`PassiveLoad` of ``circuit`` at motional field E_m."""
    forward = E_m > 0.0
    tape, element = circuit.tape, circuit.element
    kind = element.kind if forward else ELEMENT_NONE
    V_ps = P_ps = R = 0.0
    if kind == ELEMENT_SUPPLY:
        if element.supply_power_W > 0.0:
            P_ps = element.supply_power_W
        else:
            V_ps = element.supply_voltage_V
    elif kind == ELEMENT_RESISTOR:
        R = element.resistance_ohm
    return PassiveLoad(
        forward=forward,
        bare_length_m=tape.bare_length_m,
        insulated_length_m=tape.insulated_length_m if forward else 0.0,
        length_m=tape.bare_length_m + tape.insulated_length_m,
        supply_voltage_V=V_ps,
        supply_power_W=P_ps,
        resistance_ohm=R,
        max_current_A=element.max_current_A if forward else math.inf,
        sigma_A=tape.conductivity_S_m * tape.area_m2,
        I_star=tape.conductivity_S_m * abs(E_m) * tape.area_m2,
    )


@njit(cache=True, refcount=False)
def short_circuit_current(load: PassiveLoad, L_star: float, sign: float, on: float) -> CurrentState:
    """``short-circuit``: the upper bound I = I* (capped), ideal collection and contactor."""
    current = min(load.I_star, load.max_current_A)
    return CurrentState(
        current_A=sign * current * on,
        i_av=current / load.I_star,
        emitter_current_A=current * on,
        max_current_A=current,
        max_bias_V=0.0,
        L_star_m=L_star,
        anodic_length_m=load.bare_length_m,
        f_e=0.5,
        oml_efficiency=1.0,
        supply_power_W=0.0,
        harvested_power_W=0.0,
        emitted_fraction=0.0,
        centroid_m=0.5 * load.length_m,  # uniform
    )


@njit(cache=True, refcount=False)
def insulated_current(
    load: PassiveLoad,
    circuit: TetherCircuit,
    E: float,
    n_e: float,
    B_T: float,
    L_star: float,
    sign: float,
    on: float,
) -> CurrentState:
    """``insulated``: the Parker–Murphy anode closing the circuit through the tether's
    resistance, the element and the hollow cathode (module doc of the package)."""
    length, R, P_ps, I_cap = (
        load.length_m,
        load.resistance_ohm,
        load.supply_power_W,
        load.max_current_A,
    )
    T_e, R_a = circuit.plasma.electron_temperature_K, circuit.plasma.anode_radius_m
    emf = E * length - circuit.contactor.emitter_drop_V + load.supply_voltage_V
    current, bias = parker_murphy_circuit(emf, length / load.sigma_A + R, P_ps, n_e, B_T, T_e, R_a)
    harvested = R * current * current
    if current > I_cap:
        # the limiter takes up what the anode, the tape and R no longer drop at I_cap
        limited_bias = parker_murphy_bias(I_cap, n_e, B_T, T_e, R_a)
        taken = emf + P_ps / I_cap - limited_bias - I_cap * (length / load.sigma_A + R)
        current, bias = I_cap, limited_bias
        harvested = R * current * current + max(taken, 0.0) * current
    drawn = load.supply_voltage_V * current + P_ps
    return CurrentState(
        current_A=sign * current * on,
        i_av=current / load.I_star,
        emitter_current_A=current * on,
        max_current_A=current,
        max_bias_V=bias,
        L_star_m=L_star,
        anodic_length_m=0.0,
        f_e=0.5,
        oml_efficiency=1.0,
        supply_power_W=drawn * on,
        harvested_power_W=harvested * on,
        emitted_fraction=0.0,
        centroid_m=0.5 * length,  # uniform along the insulated tether
    )


@njit(cache=True, refcount=False, inline="always")
def bare_tape_current(
    load: PassiveLoad,
    circuit: TetherCircuit,
    tables: CurrentTables,
    E: float,
    L_star: float,
    G: float,
    sign: float,
    on: float,
) -> CurrentState:
    """``oml`` and ``beyond-oml``: the bare tape's OML profile, from the fast table
    (:func:`~baretether.physics.oml_table.lookup_oml`) or, with an element, an insulated segment
    or a cap, the circuit solver (:func:`~baretether.physics.oml_table.lookup_circuit`)."""
    if not math.isfinite(L_star):
        return no_current(L_star, G)
    L_b, L_i, length = load.bare_length_m, load.insulated_length_m, load.length_m
    V_ps, P_ps, R, I_star = (
        load.supply_voltage_V,
        load.supply_power_W,
        load.resistance_ohm,
        load.I_star,
    )
    g = tables.oml_grid
    xi_L = L_b / L_star
    phi_C0 = (circuit.contactor.emitter_drop_V - V_ps - E * L_i) / (E * L_star)
    rho = (R * load.sigma_A + L_i) / L_star
    p = P_ps / (I_star * E * L_star)
    i_max = load.max_current_A / I_star
    cap = 0.0
    if rho == 0.0 and p == 0.0 and phi_C0 >= 0.0 and not math.isfinite(i_max):
        i_av, i_C, phi_A, xi_B, f_e = lookup_oml(
            tables.oml_anodic, tables.oml_root, g.x0, g.dx, g.z0, g.dz, xi_L, phi_C0
        )
        end = -phi_C0
    else:
        i_av, i_C, phi_A, xi_B, f_e, end, cap = lookup_circuit(
            tables.oml_anodic, tables.oml_root, g.x0, g.dx, g.z0, g.dz, xi_L, phi_C0, rho, p, i_max
        )
    if i_C <= 0.0:
        return no_current(L_star, G)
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
    if load.forward:  # f_e over the whole conductive length from A, at its far end
        centroid = current_centroid(f_e, True, 0.0, length)
    else:  # reversed: A at the bare segment's near end; the insulated part carries nothing
        L_ins = circuit.tape.insulated_length_m
        centroid = current_centroid(f_e, False, L_ins, L_b)
    return CurrentState(
        current_A=sign * current * on,
        i_av=i_av,
        emitter_current_A=I_C * on,
        max_current_A=I_C,
        max_bias_V=max(phi_A, end) * E * L_star,
        L_star_m=L_star,
        anodic_length_m=xi_B * L_star,
        f_e=f_e,
        oml_efficiency=G,
        supply_power_W=drawn * on,
        harvested_power_W=harvested * on,
        emitted_fraction=0.0,
        centroid_m=centroid,
    )


@njit(cache=True, refcount=False)
def emitting_current(
    E_m: float,
    L_star: float,
    G: float,
    circuit: TetherCircuit,
    tables: CurrentTables,
    emitter_on: float,
    emission_A_m: float,
) -> CurrentState:
    """The bare segment whose cathodic part emits (an LWT coating) and/or collects ions, floating
    or with the hollow cathode of the cathodic end (physics.oml_table.lookup_emitting). The
    coating works either way and whether or not the hollow cathode runs; ``emitter_on`` is the
    hollow cathode's share of the time (the two solutions are mixed by it)."""
    E = abs(E_m)
    sign = 1.0 if E_m > 0.0 else -1.0
    forward = E_m > 0.0
    I_star = circuit.tape.conductivity_S_m * E * circuit.tape.area_m2
    L_b = circuit.tape.bare_length_m
    xi_L = L_b / L_star
    eps = emission_A_m * L_star / I_star if circuit.model == MODEL_LWT else 0.0
    delta = 0.0
    if circuit.plasma.ion_collection:
        delta = 0.75 * math.sqrt(ELECTRON_MASS_KG / circuit.plasma.ion_mass_kg)
    has_cathode = circuit.contactor.hollow_cathodes >= (1 if forward else 2)
    R = (
        circuit.element.resistance_ohm
        if forward and circuit.element.kind == ELEMENT_RESISTOR
        else 0.0
    )
    phi_C0 = circuit.contactor.emitter_drop_V / (E * L_star)
    rho = R * circuit.tape.conductivity_S_m * circuit.tape.area_m2 / L_star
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
        return no_current(L_star, G)
    length = circuit.tape.bare_length_m + circuit.tape.insulated_length_m
    force = current * L_b / length if length != L_b else current
    return CurrentState(
        current_A=sign * force,
        i_av=i_av,
        emitter_current_A=emitter,
        max_current_A=top,
        max_bias_V=bias,
        L_star_m=L_star,
        anodic_length_m=anodic / weight_sum,
        f_e=f_e / weight_sum,
        oml_efficiency=G,
        supply_power_W=0.0,
        harvested_power_W=harvested,
        emitted_fraction=emitted_share(emitter, top),
        centroid_m=current_centroid(
            f_e / weight_sum, forward, circuit.tape.insulated_length_m, L_b
        ),
    )


@njit(cache=True, refcount=False)
def thrust_current(
    E_m: float,
    L_star: float,
    G: float,
    circuit: TetherCircuit,
    emitter_on: float,
) -> CurrentState:
    """Active mode (physics-notes §8): the supply drives the current against the motional field,
    so the Lorentz force pushes (physics.oml.thrust_profile). With one hollow cathode the
    current can only run along u_t, so the tape thrusts while E_m < 0 and the switch stays open
    while E_m > 0 (a reboost does not want drag); with two it always runs against E_m."""
    if E_m > 0.0 and circuit.contactor.hollow_cathodes < 2:
        return no_current(L_star, G)
    E = abs(E_m)
    direction = 1.0 if E_m < 0.0 else -1.0  # the current's sign along u_t
    I_star = circuit.tape.conductivity_S_m * E * circuit.tape.area_m2
    xi_L = circuit.tape.bare_length_m / L_star
    scale = E * L_star
    drop = circuit.contactor.emitter_drop_V
    if circuit.element.supply_power_W > 0.0:
        P = circuit.element.supply_power_W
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
        V_ps = circuit.element.supply_voltage_V
        phi_L = (V_ps - drop) / scale
    charge, i_C, _, collecting, moment = thrust_profile(xi_L, phi_L)
    if not i_C > 0.0:
        return no_current(L_star, G)
    I_C = i_C * I_star
    f_e = moment / (xi_L * charge)
    if not 0.0 <= f_e <= 1.0:
        f_e = 0.5  # the identity cancels at absurd supply voltages (φ_L ≳ 1e10)
    length = circuit.tape.bare_length_m + circuit.tape.insulated_length_m
    average = charge / xi_L * I_star
    force = (
        average * circuit.tape.bare_length_m / length
        if length != circuit.tape.bare_length_m
        else average
    )
    return CurrentState(
        current_A=direction * force * emitter_on,
        i_av=charge / xi_L,
        emitter_current_A=I_C * emitter_on,
        max_current_A=I_C,
        max_bias_V=phi_L * scale,
        L_star_m=L_star,
        anodic_length_m=collecting * L_star,
        f_e=f_e,
        oml_efficiency=G,
        supply_power_W=V_ps * I_C * emitter_on,
        harvested_power_W=0.0,
        emitted_fraction=0.0,
        centroid_m=current_centroid(
            f_e, direction > 0.0, circuit.tape.insulated_length_m, circuit.tape.bare_length_m
        ),
    )


@njit(cache=True, refcount=False)
def emitted_share(emitter_A: float, max_A: float) -> float:
    """Share of the collected current that leaves through the coating and the ions."""
    return 1.0 - emitter_A / max_A if max_A > 0.0 else 0.0
