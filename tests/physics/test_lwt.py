"""Low-work-function tethers and ion collection on the current kernel (issue 16, item 5).

Sources: the dimensional equations of physics-notes §8 (BETsMA v2.0, Sánchez-Arriaga,
Borderes-Motta & Chiabó, Acta Astronautica 198, 2022) integrated here by an independent
shooting method (scipy solve_ivp + brentq); the limits of issue 16 (emission → ∞ is the ideal
cathode, φ_C = 0; emission → 0 floating gives no current); the closed form of a weakly emitting
floating tether (i_B = ε (ξ_L − ξ_B) from the first integral); the Richardson–Dushman law with
physics-notes' anchor (at W = 2.6 eV thermionic emission is negligible below ~600 K); the
radiative equilibrium of a flat plate; the view factor of a sphere from a plate perpendicular to
its direction, checked by numerical integration.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import dblquad, solve_ivp
from scipy.optimize import brentq

from baretether.constants import EARTH_RADIUS_M, ELECTRON_MASS_KG, ELEMENTARY_CHARGE_C
from baretether.physics.current import (
    OXYGEN_ION_MASS_KG,
    Contactor,
    Element,
    Tape,
    tether_current,
)
from baretether.physics.emission import (
    Coating,
    earth_view_factor,
    tape_temperature,
    thermionic_current_density,
)
from baretether.physics.oml_table import lookup_emitting, oml_table

AL = 3.546e7
TAPE = Tape(length_m=2000.0, width_m=0.02, thickness_m=50e-6, conductivity_S_m=AL)
E_M, N_E = 0.12, 2e11


def _shoot(
    emission_A_m: float,
    *,
    ions: bool = False,
    drop_V: float | None = None,
    resistance: float = 0.0,
    E: float = E_M,
    n_e: float = N_E,
) -> dict[str, float]:
    """physics-notes §8 by shooting on the anode bias: dΔV/dx = I/(σA) − E, dI/dx = OML
    electrons for ΔV > 0, −(emission + OML ions) for ΔV < 0; I(0) = 0 and, at C, I = 0
    (floating, ``drop_V`` None) or ΔV = −ΔV_em − R I (the hollow cathode conducting)."""
    sigma_A = AL * TAPE.area_m2
    k = ELEMENTARY_CHARGE_C * n_e * TAPE.perimeter_m / math.pi

    def rhs(x: float, y: np.ndarray) -> list[float]:
        dv, cur = y[0], y[1]
        if dv > 0:
            di = k * math.sqrt(2 * ELEMENTARY_CHARGE_C * dv / ELECTRON_MASS_KG)
        else:
            di = -emission_A_m
            if ions:
                di -= k * math.sqrt(2 * ELEMENTARY_CHARGE_C * -dv / OXYGEN_ION_MASS_KG)
        return [cur / sigma_A - E, di]

    def end(v_a: float) -> tuple[float, float]:
        sol = solve_ivp(
            rhs, [0, TAPE.length_m], [v_a, 0.0], rtol=1e-12, atol=1e-12, method="DOP853"
        )
        return sol.y[0, -1], sol.y[1, -1]

    def mismatch(v_a: float) -> float:
        dv, cur = end(v_a)
        return cur if drop_V is None else dv + drop_V + resistance * cur

    hi = 1.0
    while mismatch(hi) < 0:
        hi *= 2.0
    v_a = brentq(mismatch, 1e-9, hi, xtol=1e-13, rtol=1e-14, maxiter=500)
    dv_end, i_end = end(v_a)
    return {
        "anode_bias": v_a,
        "charge": sigma_A * (dv_end - v_a + E * TAPE.length_m),
        "emitter_current": i_end if drop_V is not None else 0.0,
        "end_bias": dv_end,
    }


def _lwt(emission_A_m: float, cathodes: int = 0, **kw):
    return tether_current(
        "lwt",
        kw.pop("E", E_M),
        kw.pop("n_e", N_E),
        TAPE,
        Contactor(cathodes, kw.pop("drop_V", 20.0)),
        kw.pop("element", Element()),
        emission_A_m=emission_A_m,
        **kw,
    )


@pytest.mark.parametrize("emission", [1e-5, 2e-4, 5e-3])
@pytest.mark.parametrize("ions", [False, True])
def test_floating_lwt_agrees_with_shooting(emission: float, ions: bool) -> None:
    got = _lwt(emission, ion_collection=ions)
    ref = _shoot(emission, ions=ions)
    assert got.current_A * TAPE.length_m == pytest.approx(ref["charge"], rel=1e-6)
    assert got.max_bias_V == pytest.approx(ref["anode_bias"], rel=1e-6)
    assert got.emitter_current_A == 0.0 and got.emitted_fraction == pytest.approx(1.0)


@pytest.mark.parametrize("emission", [1e-6, 1e-5])
@pytest.mark.parametrize(("ions", "resistance"), [(False, 0.0), (True, 0.0), (True, 100.0)])
def test_lwt_with_hollow_cathode_agrees_with_shooting(
    emission: float, ions: bool, resistance: float
) -> None:
    """A weak coating: the hollow cathode (20 V) takes the rest of the current."""
    element = Element("resistor", resistance_ohm=resistance) if resistance else Element()
    got = _lwt(emission, cathodes=1, ion_collection=ions, element=element)
    ref = _shoot(emission, ions=ions, drop_V=20.0, resistance=resistance)
    assert ref["emitter_current"] > 0.0
    assert got.emitter_current_A == pytest.approx(ref["emitter_current"], rel=1e-6)
    assert got.current_A * TAPE.length_m == pytest.approx(ref["charge"], rel=1e-6)
    assert 0.0 < got.emitted_fraction < 1.0


def test_bare_tether_with_ion_collection_agrees_with_shooting() -> None:
    got = tether_current("oml", E_M, N_E, TAPE, Contactor(1, 20.0), ion_collection=True)
    ref = _shoot(0.0, ions=True, drop_V=20.0)
    assert got.emitter_current_A == pytest.approx(ref["emitter_current"], rel=1e-6)
    assert got.current_A * TAPE.length_m == pytest.approx(ref["charge"], rel=1e-6)
    # the ions leave part of the current on the cathodic segment: a small effect, √(m_e/m_i)
    plain = tether_current("oml", E_M, N_E, TAPE, Contactor(1, 20.0))
    assert 0.0 < got.emitted_fraction < 0.01
    assert got.current_A == pytest.approx(plain.current_A, rel=1e-3)


def test_strong_emission_is_the_ideal_cathode() -> None:
    """Emission → ∞: the cathodic segment shrinks to nothing and φ_C → 0 (issue 16)."""
    ideal = tether_current("oml", E_M, N_E, TAPE, Contactor(1, 0.0)).current_A
    previous = 0.0
    for emission in (1e-3, 1e-1, 1e1, 1e3):
        current = _lwt(emission).current_A
        assert previous < current < ideal
        previous = current
    assert previous == pytest.approx(ideal, rel=1e-5)


def test_weak_emission_gives_no_current() -> None:
    """Emission → 0, floating, no ions: i_B = ε (ξ_L − ξ_B) exactly (first integral), → 0."""
    t = oml_table()
    for xi in (0.5, 2.0, 6.0):
        for eps in (1e-12, 1e-8):
            i_av, _, _, xi_b, _, _, i_b = lookup_emitting(t.anodic, xi, eps, 0.0, False, 0.0, 0.0)
            assert i_b == pytest.approx(eps * (xi - xi_b), rel=1e-9)
            assert 0.0 < i_av < i_b
    assert _lwt(1e-15).current_A < 1e-9 * _lwt(1e-3).current_A / 1e-3


def test_thermionic_anchor() -> None:
    """physics-notes §8: at W ≈ 2.6 eV thermionic emission is negligible below ~600 K."""
    c = Coating(2.6, 1.0, 0.0, 0.9, 0.9)
    assert thermionic_current_density(c, 600.0) < 1e-9
    assert thermionic_current_density(c, 1500.0) > 1.0
    # Richardson–Dushman at 0.6 eV (the once-predicted C12A7:e⁻ value) and 300 K
    low = Coating(0.6, 1.0, 0.0, 0.9, 0.9)
    expected = 1.20173e6 * 300.0**2 * math.exp(-0.6 / (8.617333262e-5 * 300.0))
    assert thermionic_current_density(low, 300.0) == pytest.approx(expected, rel=1e-12)


def test_earth_view_factor_numerically() -> None:
    """F = (1/π) ∫ cos θ dΩ over the half of the Earth's disk in front of the plate."""
    for altitude in (300e3, 800e3, 5000e3):
        rho = math.asin(EARTH_RADIUS_M / (EARTH_RADIUS_M + altitude))
        # directions at angle β from nadir, azimuth γ from the plate normal
        value, _ = dblquad(
            lambda b, g: max(math.sin(b) * math.cos(g), 0.0) * math.sin(b),
            -math.pi,
            math.pi,
            0.0,
            rho,
        )
        assert earth_view_factor(EARTH_RADIUS_M + altitude) == pytest.approx(
            value / math.pi, rel=1e-8
        )


def test_radiative_equilibrium_far_from_earth() -> None:
    """A plate facing the Sun, far from the Earth: 2 ε σ T⁴ = α S."""
    c = Coating(2.6, 1.0, 0.0, 0.9, 0.45)
    far = 1e12
    t = tape_temperature(c, 1.0, -1.0, far, 1.0)
    assert t == pytest.approx((0.9 * 1361.0 / (2 * 0.45 * 5.670374419e-8)) ** 0.25, rel=1e-6)
