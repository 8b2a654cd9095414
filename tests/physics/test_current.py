"""Dimensional current layer and the four current models (baretether.physics.current).

Sources: the L* order of magnitude of physics-notes §2 (E_m = 150 V/km, N₀ = 1e11 m⁻³,
h = 50 µm, aluminium → L* ≈ 1.9 km); the definitions I* = σ E_m A, Φ* = E_m L* (manual eq. 43);
the Parker–Murphy law (Parker & Murphy 1967) at zero bias (half the random thermal current) and its
circuit equation; Laframboise's Table 6c, whose R = 0 row must equal the analytic OML current.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.special import erfc

from baretether.physics.current import (
    Contactor,
    Tape,
    characteristic_length,
    parker_murphy_circuit,
    parker_murphy_current,
    tether_current,
)
from baretether.physics.laframboise import CURRENT_AT_ETA_25, ETA_MAX, oml_reduction_factor
from baretether.physics.oml import solve_bare_tether
from baretether.physics.oml_table import oml_table
from baretether.physics.plasma import electron_debye_length, electron_thermal_flux_current_density

AL = 3.546e7
TAPE = Tape(length_m=2750.0, width_m=0.01, thickness_m=50e-6, conductivity_S_m=AL)


def test_characteristic_length_order_of_magnitude() -> None:
    assert characteristic_length(0.150, 1e11, 50e-6, AL) == pytest.approx(1.9e3, rel=0.03)
    assert characteristic_length(0.150, 0.0, 50e-6, AL) == math.inf


def test_h_eff_of_a_tape() -> None:
    """h = 2A/p = w t/(w + t) → t for a thin tape (manual eq. 44)."""
    assert TAPE.h_eff_m == pytest.approx(0.01 * 50e-6 / (0.01 + 50e-6))


def test_oml_current_is_scaled_normalized_solution() -> None:
    E, n = 0.12, 3e11
    r = tether_current("oml", E, n, TAPE, Contactor(1, 20.0))
    L_star = characteristic_length(E, n, TAPE.h_eff_m, AL)
    s = solve_bare_tether(2750.0 / L_star, 20.0 / (E * L_star))
    I_star = AL * E * TAPE.area_m2
    # the kernel uses the fast table: within its bound against the exact solver (1e-7)
    assert r.current_A == pytest.approx(s.i_av * I_star, rel=1e-7)
    assert r.max_current_A == pytest.approx(s.i_B * I_star, rel=1e-7)
    assert r.max_bias_V == pytest.approx(s.phi_A * E * L_star, rel=1e-7)
    assert r.anodic_length_m == pytest.approx(s.xi_B * L_star, rel=1e-7)
    assert r.f_e == pytest.approx(s.f_e, rel=1e-7)


def test_short_circuit_is_upper_bound() -> None:
    sc = tether_current("short-circuit", 0.15, 1e11, TAPE)
    assert sc.current_A == pytest.approx(AL * 0.15 * TAPE.area_m2, rel=1e-15)
    for model in ("oml", "beyond-oml"):
        assert tether_current(model, 0.15, 1e12, TAPE).current_A < sc.current_A


def test_contactor_rules() -> None:
    one = tether_current("oml", -0.15, 1e11, TAPE, Contactor(1, 20.0))
    two = tether_current("oml", -0.15, 1e11, TAPE, Contactor(2, 20.0))
    forward = tether_current("oml", 0.15, 1e11, TAPE, Contactor(2, 20.0))
    assert one.current_A == 0.0 and one.emitter_current_A == 0.0
    assert two.current_A == -forward.current_A and forward.current_A > 0.0
    # the contactor drop exceeds the whole EMF E_m L = 412 V: no current
    assert tether_current("oml", 0.15, 1e11, TAPE, Contactor(1, 500.0)).current_A == 0.0
    assert tether_current("oml", 0.0, 1e11, TAPE).current_A == 0.0
    assert tether_current("oml", 0.15, 0.0, TAPE).current_A == 0.0
    # the emitter off (duty cycle, eclipse) stops it; half on halves it
    assert tether_current("oml", 0.15, 1e11, TAPE, emitter_on=0.0).current_A == 0.0
    half = tether_current("oml", 0.15, 1e11, TAPE, emitter_on=0.5).current_A
    assert half == 0.5 * tether_current("oml", 0.15, 1e11, TAPE).current_A


def test_laframboise_transcription() -> None:
    """Laframboise's R = 0 row is OML: I/I_th = 2√(η/π) + e^η erfc(√η) at η = 25."""
    eta = ETA_MAX
    oml = 2.0 * math.sqrt(eta / math.pi) + math.exp(eta) * erfc(math.sqrt(eta))
    assert CURRENT_AT_ETA_25[0] == pytest.approx(oml, abs=1e-4)
    radii = np.linspace(0.0, 150.0, 301)
    G = np.array([oml_reduction_factor(r) for r in radii])
    assert np.all(np.diff(G) <= 1e-12) and G[0] == 1.0 and oml_reduction_factor(1.0) > 0.9999


def test_beyond_oml() -> None:
    """A narrow tape in a thin plasma (R = w/4 < λ_De) is OML; a wide one in a dense plasma
    collects less than OML (G < 1), and less current."""
    narrow = Tape(2750.0, 0.004, 50e-6, AL)
    assert narrow.equivalent_radius_m < electron_debye_length(1e10, 1500.0)
    a = tether_current("beyond-oml", 0.15, 1e10, narrow, T_e_K=1500.0)
    b = tether_current("oml", 0.15, 1e10, narrow)
    assert a.oml_efficiency == pytest.approx(1.0, abs=1e-4)
    assert a.current_A == pytest.approx(b.current_A, rel=1e-4)
    wide = Tape(2750.0, 0.05, 50e-6, AL)
    c = tether_current("beyond-oml", 0.15, 2e12, wide, T_e_K=1500.0)
    d = tether_current("oml", 0.15, 2e12, wide)
    assert c.oml_efficiency < 0.9 and c.current_A < d.current_A
    assert c.L_star_m == pytest.approx(d.L_star_m * c.oml_efficiency ** (-2.0 / 3.0))


def test_parker_murphy() -> None:
    n, T, B, R = 1e11, 1500.0, 3e-5, 0.8
    half = 2.0 * math.pi * R**2 * electron_thermal_flux_current_density(n, T)
    assert parker_murphy_current(0.0, n, B, T, R) == pytest.approx(half, rel=1e-15)
    phi_0 = 1.602176565e-19 * B**2 * R**2 / (8 * 9.10938291e-31)
    assert parker_murphy_current(phi_0, n, B, T, R) == pytest.approx(2 * half)
    assert parker_murphy_current(-0.1, n, B, T, R) < half
    E = 0.15
    resistance = TAPE.length_m / (AL * TAPE.area_m2)
    current, bias = parker_murphy_circuit(E * TAPE.length_m - 20.0, resistance, 0.0, n, B, T, R)
    assert E * TAPE.length_m == pytest.approx(bias + current * resistance + 20.0, rel=1e-12)
    assert current == pytest.approx(parker_murphy_current(bias, n, B, T, R), rel=1e-12)
    r = tether_current("insulated", E, n, TAPE, B_T=B, T_e_K=T, anode_radius_m=R)
    assert r.current_A == pytest.approx(current) and r.max_bias_V == pytest.approx(bias)
    # a bare tape collects far more than a 0.8 m sphere (the reason for bare tethers)
    assert r.current_A < 0.1 * tether_current("oml", E, n, TAPE).current_A
    with pytest.raises(ValueError, match="B_T"):
        tether_current("insulated", E, n, TAPE)


def test_unknown_model_and_bad_inputs() -> None:
    with pytest.raises(ValueError, match="one of"):
        tether_current("ohmic", 0.1, 1e11, TAPE)
    with pytest.raises(ValueError, match="n_e"):
        tether_current("oml", 0.1, -1.0, TAPE)
    with pytest.raises(ValueError, match="finite"):
        tether_current("oml", math.nan, 1e11, TAPE)


@pytest.mark.parametrize("hc", [1, 2])
@pytest.mark.parametrize("E_m", [-0.2, -0.01, 0.0, 0.004, 0.08, 0.25])
@pytest.mark.parametrize("n_e", [0.0, 1e9, 1e11, 3e12])
def test_kernel_equals_the_old_table_path(hc: int, E_m: float, n_e: float) -> None:
    """The one kernel reproduces, bit for bit, the formulas of the inline path it replaced
    (L* of manual eq. 44, then the table look-up scaled by I* and Φ*)."""
    from baretether.physics.oml_table import lookup_oml

    r = tether_current("oml", E_m, n_e, TAPE, Contactor(hc, 20.0))
    flows = E_m != 0.0 and n_e > 0.0 and (E_m > 0.0 or hc == 2)
    if not flows:
        assert r.current_A == 0.0 and r.max_current_A == 0.0 and r.f_e == 0.5
        return
    E = abs(E_m)
    factor = 9.0 * math.pi**2 / 128.0 * 9.10938291e-31 / 1.602176565e-19**3
    L_star = (factor * AL**2 * E * TAPE.h_eff_m**2 / (n_e * n_e)) ** (1.0 / 3.0)
    t = oml_table()
    ia, ib, pa, xb, fe = lookup_oml(
        t.anodic, t.root, t.x0, t.dx, t.z0, t.dz, TAPE.length_m / L_star, 20.0 / (E * L_star)
    )
    I_star = AL * E * TAPE.area_m2
    sign = 1.0 if E_m > 0 else -1.0
    assert r.L_star_m == L_star
    assert (r.current_A, r.max_current_A, r.max_bias_V, r.anodic_length_m, r.f_e) == (
        sign * ia * I_star,
        ib * I_star,
        pa * E * L_star,
        xb * L_star,
        fe,
    )


def test_with_tape_keeps_every_other_field() -> None:
    """The optimization's in-numba copy of a circuit changes only model and tape."""
    from baretether.physics.current import MODEL_OML, tether_circuit, with_tape

    c = tether_circuit("beyond-oml", TAPE, Contactor(2, 33.0), insulated_length_m=12.0)
    tape = c.tape._replace(bare_length_m=100.0, h_eff_m=2e-5, area_m2=3e-7)
    d = with_tape(c, MODEL_OML, tape)
    assert (d.model, d.tape) == (MODEL_OML, tape)
    assert all(getattr(d, f) == getattr(c, f) for f in c._fields if f not in ("model", "tape"))
