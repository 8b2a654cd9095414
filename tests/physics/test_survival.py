"""Fatal-impact rate and cut probability (baretether.physics.survival).

Sources: manual eqs. 52–55 and paper eq. 2 (evaluated here by an independent brute-force 2-D
quadrature of the un-integrated form −∫∫ D_eff dF/dδ, with dF/dδ by complex-step differentiation);
the corrected closed form of physics-notes §3 for a two-slope power law; physics-notes §3's
magnitude check (2 cm × 50 µm tape, NASA-91 at 800 km, 71°, 2013 → about 0.01 cuts per km-year;
< 0.01 per km-year for 4.5 cm × 50 µm, the literature's MASTER figure); Khan & Sanmartín (2013):
a tape survives about 1.5 orders of magnitude better than a round wire of equal length and mass.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import dblquad, quad

from baretether.environment.debris import NASA91, PowerLawFlux, PowerLawParameters
from baretether.physics.survival import (
    build_cut_rate_table,
    cut_probability_of,
    expected_cuts,
    survival_probability,
    tape_fatal_rate,
    tape_fatal_rate_power_law,
    tape_min_cutting_diameter,
    wire_fatal_rate,
)

H, INCL, T = 800e3, math.radians(71.0), 2013.0
NASA = NASA91(solar_flux_sfu=120.0)


def _power_law(n0: float, n1: float, d_star: float = 1e-3, f_star: float = 1e-2) -> PowerLawFlux:
    return PowerLawFlux(
        np.array([H]), np.array([n0]), np.array([n1]), np.array([d_star]), np.array([f_star])
    )


def _brute_force_tape(flux, w: float, h: float) -> float:
    """−(2/π) ∫∫ D_eff dF/dδ dδ dθ over δ_min(θ) < δ < 1 m, directly (eq. 52)."""
    d_star = (2.0 / 3.0) * math.sqrt(w * h / math.pi)

    def dF(delta: float) -> float:  # complex-step derivative: exact to rounding
        step = delta * 1e-20
        return flux.cumulative_flux(np.array([delta + 1j * step]), H, INCL, T)[0].imag / step

    def integrand(s: float, theta: float) -> float:  # s = ln δ
        delta = math.exp(s)
        wp = w * math.cos(theta) + h * math.sin(theta)
        d_min = max(wp / 3.0, d_star)
        return -(delta + wp - d_min) * dF(delta) * delta

    def lower(theta: float) -> float:
        wp = w * math.cos(theta) + h * math.sin(theta)
        return math.log(max(wp / 3.0, d_star))

    value, _ = dblquad(
        integrand, 0.0, math.pi / 2.0, lower, lambda _t: 0.0, epsabs=0.0, epsrel=1e-9
    )
    return 2.0 / math.pi * value


class _ComplexNASA91(NASA91):
    """NASA-91 accepting complex diameters (for the complex-step derivative in the test)."""

    def cumulative_flux(self, diameters_m, altitude_m, inclination_rad, year):
        d = np.asarray(diameters_m) * 100.0
        phi_1 = 10.0 ** (altitude_m / 1e3 / 200.0 - self.solar_flux_sfu / 140.0 - 1.5)
        psi = np.interp(math.degrees(inclination_rad), [70.0, 80.0], [1.26, 1.71])
        H_d = np.sqrt(10.0 ** np.exp(-(((np.log10(d) - 0.78) / 0.637) ** 2)))
        g1 = 1.02**23 * 1.04 ** (year - 2011.0)
        g2 = 1.0 + 0.05 * (year - 1988.0)
        return (
            phi_1
            / (phi_1 + 1)
            * psi
            * (H_d * 1.22e-5 * d**-2.5 * g1 + 8.1e10 * (d + 700.0) ** -6 * g2)
        )


@pytest.mark.parametrize(("w", "h"), [(0.01, 50e-6), (0.025, 30e-6), (0.04, 100e-6)])
def test_tape_integral_against_brute_force(w: float, h: float) -> None:
    flux = _ComplexNASA91(120.0)
    assert np.allclose(
        flux.cumulative_flux(np.array([1e-3, 2e-2]), H, INCL, T),
        NASA.cumulative_flux(np.array([1e-3, 2e-2]), H, INCL, T),
        rtol=1e-12,
    )
    assert tape_fatal_rate(NASA, H, INCL, T, w, h) == pytest.approx(
        _brute_force_tape(flux, w, h), rel=1e-6
    )


def test_magnitudes_from_notes() -> None:
    per_km = 1e3 * tape_fatal_rate(NASA, H, INCL, T, 0.02, 50e-6)
    assert per_km == pytest.approx(0.01, rel=0.3)
    assert 1e3 * tape_fatal_rate(NASA, H, INCL, T, 0.045, 50e-6) < 0.01


@pytest.mark.parametrize("n0", [3.0, 3.25, 3.5])
@pytest.mark.parametrize("n1", [2.5, 4.0])
@pytest.mark.parametrize("w", [0.01, 0.02, 0.04])
def test_closed_form_for_power_law(n0: float, n1: float, w: float) -> None:
    """Measured: within 6 % for w ≤ 2 cm; at w = 4 cm, +10 % (n₁ = 2.5) to −18 % (n₁ = 4,
    n₀ = 3), where δ_min = w/3 ≫ δ* and the second slope matters more than the closed form
    allows."""
    exact = tape_fatal_rate(_power_law(n0, n1), H, INCL, T, w, 50e-6)
    closed = tape_fatal_rate_power_law(PowerLawParameters(n0, n1, 1e-3, 1e-2), w, 50e-6)
    assert closed == pytest.approx(exact, rel=0.07 if w <= 0.02 else 0.2)


def test_square_section_approaches_round_wire() -> None:
    """For w = h the tape rate is bracketed by wires of diameter √2 w and w (its extreme
    projected widths) and is within 5 % of the wire rate averaged over the projected width."""
    w = 1e-3
    tape = tape_fatal_rate(NASA, H, INCL, T, w, w)
    assert (
        wire_fatal_rate(NASA, H, INCL, T, math.sqrt(2) * w)
        < tape
        < wire_fatal_rate(NASA, H, INCL, T, w)
    )
    average = (
        2.0
        / math.pi
        * quad(
            lambda t: wire_fatal_rate(NASA, H, INCL, T, w * (math.cos(t) + math.sin(t))),
            0,
            math.pi / 2,
        )[0]
    )
    assert tape == pytest.approx(average, rel=0.05)


def test_wire_against_brute_force() -> None:
    D = 1.5e-3
    flux = _ComplexNASA91(120.0)

    def integrand(s: float) -> float:
        delta = math.exp(s)
        step = delta * 1e-20
        dF = flux.cumulative_flux(np.array([delta + 1j * step]), H, INCL, T)[0].imag / step
        return -(D + delta - D / 3.0) * dF * delta

    ref = quad(integrand, math.log(D / 3.0), 0.0, epsabs=0.0, epsrel=1e-10, limit=200)[0]
    assert wire_fatal_rate(NASA, H, INCL, T, D) == pytest.approx(ref, rel=1e-8)


def test_tape_beats_round_wire_of_equal_mass() -> None:
    """Equal length and mass: D = 2√(wh/π). Measured: NASA-91 (cumulative slope 2.5) 11×;
    a MASTER-like power law (n₀ = 3.3) 20×; Khan & Sanmartín report ~30× (1.5 orders)."""
    w, h = 0.02, 50e-6
    D = 2.0 * math.sqrt(w * h / math.pi)
    assert tape_min_cutting_diameter(w, h) == pytest.approx(D / 3.0)
    ratio_nasa = wire_fatal_rate(NASA, H, INCL, T, D) / tape_fatal_rate(NASA, H, INCL, T, w, h)
    steep = _power_law(3.3, 3.0)
    ratio_steep = wire_fatal_rate(steep, H, INCL, T, D) / tape_fatal_rate(steep, H, INCL, T, w, h)
    assert 8.0 < ratio_nasa < 15.0
    assert 15.0 < ratio_steep < 30.0


def test_rate_table_and_probability() -> None:
    alts = np.arange(300e3, 900e3 + 1, 50e3)
    table = build_cut_rate_table(NASA, INCL, 0.01, 50e-6, alts, np.array([2013.0, 2014.0]))
    direct = tape_fatal_rate(NASA, 650e3, INCL, 2013.0, 0.01, 50e-6)
    assert table.rate(650e3, 2013.0) == pytest.approx(direct, rel=1e-12)
    between = tape_fatal_rate(NASA, 675e3, INCL, 2013.5, 0.01, 50e-6)
    assert table.rate(675e3, 2013.5) == pytest.approx(between, rel=0.02)
    assert table.rate(100e3, 2000.0) == pytest.approx(table.rate(300e3, 2013.0))
    # constant rate: N_c = L ṅ t
    t = np.linspace(0.0, 2 * 3.15576e7, 11)
    n_c = expected_cuts(t, np.full(t.size, 1e-5), 3000.0)
    assert n_c[-1] == pytest.approx(3000.0 * 1e-5 * 2.0)
    assert survival_probability(n_c[-1]) == pytest.approx(math.exp(-0.06))


def test_bad_geometry() -> None:
    with pytest.raises(ValueError, match="width"):
        tape_fatal_rate(NASA, H, INCL, T, 0.0, 50e-6)


def test_cut_probability_is_a_probability() -> None:
    """Poisson impacts (physics-notes §11): P(≥ 1 cut) = 1 − e^(−N_c) ≤ 1 for any expected
    count, ≈ N_c for N_c ≪ 1, and survival + cut probability = 1."""
    for n_c in (0.0, 1e-9, 0.03, 1.0, 12.8, 2107.0):
        p = cut_probability_of(n_c)
        assert 0.0 <= p <= 1.0
        assert p + float(survival_probability(n_c)) == pytest.approx(1.0, abs=1e-15)
    assert cut_probability_of(1e-6) == pytest.approx(1e-6, rel=1e-6)
    assert cut_probability_of(12.8) == pytest.approx(1.0 - math.exp(-12.8))
