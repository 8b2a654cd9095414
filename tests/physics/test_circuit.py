"""Circuit elements on the one current kernel: power supply, resistor, current cap, insulated
segment (baretether.physics.current, physics.oml_table.lookup_circuit, physics.oml).

Sources: the dimensional equations and boundary conditions of physics-notes §8 (BETsMA v2.0,
Sánchez-Arriaga, Borderes-Motta & Chiabó, Acta Astronautica 198, 2022), integrated here by an
independent shooting method (scipy solve_ivp + brentq on the anode bias); the energy balance of
physics-notes §8, evaluated on that independent profile; the limits named in issue 16 (a supply
equal to the emitter drop is the φ_C = 0 tether; R → 0 is the bare tether).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from baretether.constants import ELECTRON_MASS_KG, ELEMENTARY_CHARGE_C
from baretether.physics.current import Contactor, Element, Tape, tether_current
from baretether.physics.oml import all_anodic_profile, solve_bare_tether
from baretether.physics.oml_table import lookup_circuit, oml_table

AL = 3.546e7
TAPE = Tape(length_m=2500.0, width_m=0.02, thickness_m=50e-6, conductivity_S_m=AL)
E_M, N_E, DROP = 0.12, 2e11, 50.0


def _shoot(
    tape: Tape,
    E: float,
    n_e: float,
    drop_V: float,
    *,
    supply_V: float = 0.0,
    supply_W: float = 0.0,
    resistance: float = 0.0,
    insulated_m: float = 0.0,
) -> dict[str, float]:
    """The dimensional problem of physics-notes §8 by shooting on the anode bias ΔV(0):
    dΔV/dx = I/(σA) − E, dI/dx = e n (p/π) √(2eΔV/m_e) for ΔV > 0, I(0) = 0, and at C
    ΔV(L_b) = −ΔV_em + V_ps − R I_C + E L_i − R_i I_C (V_ps = P/I_C for a power-set supply)."""
    sigma_A = tape.conductivity_S_m * tape.area_m2
    k = ELEMENTARY_CHARGE_C * n_e * tape.perimeter_m / math.pi
    r_i = insulated_m / sigma_A

    def rhs(x: float, y: np.ndarray) -> list[float]:
        dv, cur = y[0], y[1]
        collect = k * math.sqrt(2.0 * ELEMENTARY_CHARGE_C * dv / ELECTRON_MASS_KG) if dv > 0 else 0
        # energy integrands ride along: ohmic I²/(σA) and collection ΔV dI/dx
        return [cur / sigma_A - E, collect, cur * cur / sigma_A, dv * collect]

    def profile(v_a: float):
        return solve_ivp(
            rhs, [0.0, tape.length_m], [v_a, 0.0, 0.0, 0.0], rtol=1e-12, atol=1e-12, method="DOP853"
        )

    def mismatch(v_a: float) -> float:
        dv, cur = profile(v_a).y[:2, -1]
        v_ps = supply_W / cur if supply_W > 0 else supply_V
        return dv - (-drop_V + v_ps - resistance * cur + E * insulated_m - r_i * cur)

    lo, hi = 1e-9, 10.0
    while mismatch(hi) < 0:
        hi *= 2.0
    v_a = brentq(mismatch, lo, hi, xtol=1e-13, rtol=1e-14, maxiter=500)
    sol = profile(v_a)
    dv_end, i_c, ohmic, collection = sol.y[:, -1]
    # ∫ I dx = ∫ (σA)(dΔV/dx + E) dx = σA (ΔV(L) − ΔV(0) + E L)
    charge = sigma_A * (dv_end - v_a + E * tape.length_m)
    return {
        "anode_bias": v_a,
        "emitter_current": i_c,
        "bare_charge": charge,
        "ohmic": ohmic + r_i * i_c * i_c,
        "collection": collection,
        "end_bias": dv_end,
    }


CASES = {
    "supply below the drop": dict(element=Element("power-supply", supply_voltage_V=20.0)),
    "supply above the drop": dict(element=Element("power-supply", supply_voltage_V=120.0)),
    "strong supply (i > 1)": dict(element=Element("power-supply", supply_voltage_V=900.0)),
    "power-set supply": dict(element=Element("power-supply", supply_power_W=40.0)),
    "resistor": dict(element=Element("resistor", resistance_ohm=150.0)),
    "insulated segment": dict(insulated_m=600.0),
    "insulated + resistor": dict(insulated_m=600.0, element=Element("resistor", resistance_ohm=80)),
}


def _kernel(case: dict, E: float = E_M, n_e: float = N_E):
    return tether_current(
        "oml",
        E,
        n_e,
        TAPE,
        Contactor(1, DROP),
        case.get("element", Element()),
        insulated_length_m=case.get("insulated_m", 0.0),
    )


def _shoot_case(case: dict, E: float = E_M, n_e: float = N_E) -> dict[str, float]:
    el = case.get("element", Element())
    return _shoot(
        TAPE,
        E,
        n_e,
        DROP,
        supply_V=el.supply_voltage_V,
        supply_W=el.supply_power_W,
        resistance=el.resistance_ohm,
        insulated_m=case.get("insulated_m", 0.0),
    )


@pytest.mark.parametrize("name", list(CASES))
@pytest.mark.parametrize(("E", "n_e"), [(E_M, N_E), (0.05, 6e10), (0.2, 1e12)])
def test_kernel_agrees_with_independent_shooting(name: str, E: float, n_e: float) -> None:
    case = CASES[name]
    ref = _shoot_case(case, E, n_e)
    got = _kernel(case, E, n_e)
    L_i = case.get("insulated_m", 0.0)
    length = TAPE.length_m + L_i
    force_charge = ref["bare_charge"] + ref["emitter_current"] * L_i
    assert got.emitter_current_A == pytest.approx(ref["emitter_current"], rel=1e-6)
    assert got.current_A * length == pytest.approx(force_charge, rel=1e-6)
    assert got.max_bias_V == pytest.approx(max(ref["anode_bias"], ref["end_bias"]), rel=1e-6)


@pytest.mark.parametrize("name", list(CASES))
def test_energy_balance(name: str) -> None:
    """E_t ∫I dx + E_t L_i I_C = ohmic + collection + ΔV_em I_C + P_R − P_ps (physics-notes §8),
    with the kernel's powers and current and the independent profile's losses."""
    case = CASES[name]
    got = _kernel(case)
    ref = _shoot_case(case)
    L_i = case.get("insulated_m", 0.0)
    lorentz_power = E_M * got.current_A * (TAPE.length_m + L_i)
    losses = (
        ref["ohmic"]
        + ref["collection"]
        + DROP * got.emitter_current_A
        + got.harvested_power_W
        - got.supply_power_W
    )
    assert lorentz_power == pytest.approx(losses, rel=1e-6)


def test_supply_equal_to_drop_is_the_zero_drop_tether() -> None:
    """V_ps = ΔV_em leaves φ_C = 0 (physics-notes §8): the exact solution with no drop."""
    got = _kernel({"element": Element("power-supply", supply_voltage_V=DROP)})
    ref = tether_current("oml", E_M, N_E, TAPE, Contactor(1, 0.0))
    assert got.current_A == ref.current_A
    L_star = got.L_star_m
    exact = solve_bare_tether(TAPE.length_m / L_star, 0.0)
    assert got.i_av == pytest.approx(exact.i_av, rel=1e-7)
    # the circuit solver's own path (φ_C0 = 0 with a tiny resistor) meets it too
    tiny = _kernel({"element": Element("power-supply", supply_voltage_V=DROP), "insulated_m": 1e-9})
    assert tiny.i_av == pytest.approx(exact.i_av, rel=1e-7)


def test_vanishing_resistance_is_the_bare_tether() -> None:
    bare = _kernel({})
    for r in (1e-3, 1e-6, 1e-9):
        got = _kernel({"element": Element("resistor", resistance_ohm=r)})
        assert got.current_A == pytest.approx(bare.current_A, rel=10 * r + 1e-9)
        assert got.harvested_power_W == pytest.approx(r * got.emitter_current_A**2, rel=1e-12)


def test_supply_raises_and_resistor_lowers_the_current() -> None:
    bare = _kernel({}).current_A
    assert _kernel(CASES["supply above the drop"]).current_A > bare
    assert _kernel(CASES["resistor"]).current_A < bare
    assert _kernel(CASES["supply above the drop"]).supply_power_W == pytest.approx(
        120.0 * _kernel(CASES["supply above the drop"]).emitter_current_A
    )


@pytest.mark.parametrize("cap", [0.3, 0.9, 1.6])
def test_current_cap(cap: float) -> None:
    """A variable resistor holds I_C at the cap: the shooting with the resistance it implies
    (its drop / I_C) gives the same tether."""
    case = {"element": Element("power-supply", supply_voltage_V=120.0, max_current_A=cap)}
    free = _kernel({"element": Element("power-supply", supply_voltage_V=120.0)})
    got = _kernel(case)
    assert free.emitter_current_A > 0.3
    if free.emitter_current_A <= cap:
        assert got.emitter_current_A == free.emitter_current_A
        return
    assert got.emitter_current_A == pytest.approx(cap, rel=1e-12)
    r_limiter = got.harvested_power_W / cap**2
    ref = _shoot(TAPE, E_M, N_E, DROP, supply_V=120.0, resistance=r_limiter)
    assert ref["emitter_current"] == pytest.approx(cap, rel=1e-6)
    assert got.current_A * TAPE.length_m == pytest.approx(ref["bare_charge"], rel=1e-6)


def test_circuit_lookup_never_nan() -> None:
    """Random circuits over the new domain (φ_C0 < 0, ρ, p, caps): finite and within the cap;
    every 60th, where a current flows, integrated with solve_ivp (manual eqs. 47–51) back from
    the end current and bias it reports: the profile must reach i = 0 at its anode bias."""
    t = oml_table()
    rng = np.random.default_rng(3)
    checked = 0
    for k in range(3000):
        xi = 10 ** rng.uniform(-3, 3)
        phi_c0 = rng.choice([rng.uniform(-3, 3) * xi, -(10 ** rng.uniform(-8, 3)), 0.0])
        rho = rng.choice([0.0, 10 ** rng.uniform(-6, 2)])
        power = rng.choice([0.0, 10 ** rng.uniform(-6, 2)])
        cap = rng.choice([math.inf, 10 ** rng.uniform(-3, 1)])
        out = lookup_circuit(t.anodic, t.root, t.x0, t.dx, t.z0, t.dz, xi, phi_c0, rho, power, cap)
        assert all(math.isfinite(v) for v in out), (xi, phi_c0, rho, power, cap, out)
        _, i_c, phi_a, _, _, end, taken = out
        assert i_c >= 0.0 and taken >= 0.0 and i_c <= cap * (1 + 1e-12)
        if k % 20 or i_c < 1e-6 or xi > 10.0:
            continue
        if i_c >= 1.0 and phi_a == pytest.approx(1.0, abs=1e-12):
            # the profile rests on the equilibrium φ = 0, i = 1 over a stretch (k = 0, as the
            # saturated φ_C = 0 tether): then (1 − i_C)² = φ_end^{3/2} exactly
            assert (i_c - 1.0) ** 2 == pytest.approx(end**1.5, rel=1e-9)
            checked += 1
            continue
        # integrated back from C; beyond ξ_L ~ 10 any shooting is ill-conditioned (perturbations
        # grow like exp(∫ (3/8)^{1/2} φ^{-1/4} dξ)), while the quadrature is not
        sol = solve_ivp(
            lambda x, y: [y[1] - 1.0, 0.75 * math.sqrt(max(y[0], 0.0))],
            [xi, 0.0],
            [end, i_c],
            rtol=1e-11,
            atol=1e-13 * i_c,
            method="DOP853",
        )
        assert sol.y[1, -1] == pytest.approx(0.0, abs=1e-6 * i_c + 1e-11), (xi, phi_c0, rho, power)
        assert sol.y[0, -1] == pytest.approx(phi_a, rel=1e-6, abs=1e-9)
        checked += 1
    assert checked >= 15


@pytest.mark.parametrize(
    ("i_c", "phi_l"), [(0.5, 0.3), (0.99, 2.0), (1.0, 1.0), (1.3, 2.0), (2.5, 3.0), (0.01, 1e-3)]
)
def test_all_anodic_profile_against_ode(i_c: float, phi_l: float) -> None:
    """The quadrature of the all-anodic profile against solve_ivp of the normalized equations
    dφ/dξ = i − 1, di/dξ = (3/4)√φ (manual eqs. 47–48) from its anode bias."""
    xi, _, phi_a = all_anodic_profile(i_c, phi_l)
    sol = solve_ivp(
        lambda x, y: [y[1] - 1.0, 0.75 * math.sqrt(max(y[0], 0.0))],
        [0.0, xi],
        [phi_a, 0.0],
        rtol=1e-12,
        atol=1e-14,
        method="DOP853",
    )
    assert sol.y[0, -1] == pytest.approx(phi_l, rel=1e-9, abs=1e-12)
    assert sol.y[1, -1] == pytest.approx(i_c, rel=1e-9)


def _shoot_thrust(E: float, n_e: float, end_bias_V: float) -> dict[str, float]:
    """Active mode by shooting: the EMF opposes the current, dΔV/dx = I/(σA) + E, OML
    collection where ΔV > 0, I(0) = 0 and ΔV(L) = V_ps − ΔV_em at the emitter end."""
    sigma_A = TAPE.conductivity_S_m * TAPE.area_m2
    k = ELEMENTARY_CHARGE_C * n_e * TAPE.perimeter_m / math.pi

    def end(v_a: float) -> tuple[float, float]:
        sol = solve_ivp(
            lambda x, y: [
                y[1] / sigma_A + E,
                k * math.sqrt(2 * ELEMENTARY_CHARGE_C * y[0] / ELECTRON_MASS_KG) if y[0] > 0 else 0,
            ],
            [0, TAPE.length_m],
            [v_a, 0.0],
            rtol=1e-12,
            atol=1e-12,
            method="DOP853",
        )
        return sol.y[0, -1], sol.y[1, -1]

    v_a = brentq(lambda v: end(v)[0] - end_bias_V, -2 * E * TAPE.length_m, end_bias_V, xtol=1e-12)
    dv_end, i_c = end(v_a)
    return {"emitter_current": i_c, "charge": sigma_A * (dv_end - v_a - E * TAPE.length_m)}


@pytest.mark.parametrize("supply_V", [200.0, 600.0, 2000.0])
@pytest.mark.parametrize(("E", "n_e"), [(E_M, N_E), (0.2, 1e12)])
def test_active_mode_thrusts_as_the_shooting(supply_V: float, E: float, n_e: float) -> None:
    """With the EMF against the current (E_m < 0 and one cathode) the supply drives it: the
    force current is positive along u_t (thrust), as the independent shooting finds."""
    element = Element("power-supply", supply_voltage_V=supply_V)
    got = tether_current("oml", -E, n_e, TAPE, Contactor(1, DROP), element, active=True)
    ref = _shoot_thrust(E, n_e, supply_V - DROP)
    assert got.current_A > 0.0  # along u_t while E_m < 0: the Lorentz force pushes
    assert got.emitter_current_A == pytest.approx(ref["emitter_current"], rel=1e-6)
    assert got.current_A * TAPE.length_m == pytest.approx(ref["charge"], rel=1e-6)
    assert got.supply_power_W == pytest.approx(supply_V * got.emitter_current_A)
    # the supply pays for the thrust and the losses: P_ps > |E_m| ∫ I dx
    assert got.supply_power_W > E * got.current_A * TAPE.length_m
    # with the EMF aiding, the active mode's switch stays open (no drag)
    aiding = tether_current("oml", E, n_e, TAPE, Contactor(1, DROP), element, active=True)
    assert aiding.current_A == 0.0


def test_active_power_set_supply() -> None:
    """A power-set supply in active mode delivers P at V_ps = P/I_C."""
    element = Element("power-supply", supply_power_W=500.0)
    got = tether_current("oml", -E_M, N_E, TAPE, Contactor(1, DROP), element, active=True)
    assert got.supply_power_W == pytest.approx(500.0, rel=1e-12)
    v_ps = 500.0 / got.emitter_current_A
    ref = _shoot_thrust(E_M, N_E, v_ps - DROP)
    assert got.emitter_current_A == pytest.approx(ref["emitter_current"], rel=1e-6)


def test_passive_circuit_root_is_the_bracketed_solution() -> None:
    """A passive end (resistor and insulated segment, no power-set supply, φ_C0 ≥ 0) is solved
    as the short-circuit problem at (ξ_L + ρ, φ_C0 + ρ) from the root table (physics-notes §8:
    φ(ξ_L) = −φ_C0 − ρ i_C, and ξ_B(c) does not depend on ξ_L). Checked against the bracketed
    Newton iteration on the circuit's own residual g(c) = φ_C0 + ρ(1 − c) − c(ξ_L − ξ_B(c))
    on [1 − i0, 1] (:func:`_solve_circuit_c`, which knows nothing of that identity), and the
    residual itself vanishes at the root."""
    from baretether.physics.oml_table import (
        _length_and_slope,
        _solve_circuit_c,
        lookup_oml,
    )

    t = oml_table()
    rng = np.random.default_rng(11)
    checked = 0
    for _ in range(2000):
        xi = 10 ** rng.uniform(-2, 2.5)
        phi_c0 = rng.uniform(0.0, 1.0) * xi
        rho = 10 ** rng.uniform(-4, 3)
        _, i_c, *_ = lookup_circuit(t.anodic, t.root, t.x0, t.dx, t.z0, t.dz, xi, phi_c0, rho,
                                    0.0, math.inf)  # fmt: skip
        if i_c < 1e-4:  # c = 1 − i_C then carries too few digits of i_C to compare at 1e-9
            continue
        i0 = lookup_oml(t.anodic, t.root, t.x0, t.dx, t.z0, t.dz, xi, 0.0)[1]
        v = _solve_circuit_c(t.anodic, 1.0 - i0, xi, phi_c0, rho, 0.0)
        c = v**3
        assert i_c == pytest.approx(1.0 - c, rel=1e-9), (xi, phi_c0, rho)
        xi_b = _length_and_slope(t.anodic, (1.0 - i_c) ** (1.0 / 3.0))[0]
        residual = phi_c0 + rho * i_c - (1.0 - i_c) * (xi - xi_b)
        assert abs(residual) <= 1e-9 * (phi_c0 + rho + xi), (xi, phi_c0, rho)
        checked += 1
    assert checked > 1000


@pytest.mark.parametrize(
    "overrides",
    [
        [],
        ["tether.hollow_cathodes=2"],
        ['circuit.element="resistor"', "circuit.resistance_ohm=150.0"],
        ['circuit.element="power-supply"', "circuit.supply_power_W=200.0"],
        ['models.current="lwt"', "tether.hollow_cathodes=0"],
        ['models.current="lwt"', "tether.hollow_cathodes=1"],
    ],
    ids=["one-cathode", "two-cathodes", "resistor", "supply", "lwt-floating", "lwt-cathode"],
)
def test_the_flow_rule_is_the_kernels(overrides: list[str]) -> None:
    """physics.current.current_can_flow, the one flow rule (the optimizer's profiles read it):
    for fields of either sign in a dense plasma, the current kernel itself carries a current
    exactly where the rule says it can, for each kind of circuit (a consistency check of the
    rule against the kernel, not against an outside source)."""
    from baretether.config import mission_from_toml, with_overrides
    from baretether.examples import example_text
    from baretether.mission.context import tether_circuit_of
    from baretether.physics.current import current_can_flow, current_tables
    from baretether.physics.current import tether_current_kernel as kernel

    m = with_overrides(mission_from_toml(example_text("betsma_manual")), overrides)
    circuit, tables = tether_circuit_of(m), current_tables()
    for E_m in (-0.2, -0.05, 0.05, 0.2):
        state = kernel(E_m, 1e11, 3e-5, circuit, tables, 1.0, 1e-3)
        assert (abs(state.current_A) > 0.0) == current_can_flow(E_m, circuit), (E_m, state)
