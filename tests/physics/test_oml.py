"""Exact bare-tether solver (baretether.physics.oml) against independent references.

Sources: the closed-form limits of physics-notes §2 (derived by hand: i_av = 0.3 ξ^{3/2} for short
tethers, 1 − 1/ξ exactly for ξ ≥ 4 with no contactor drop); the design paper's implicit eq. (6)
(Sanmartín & Khan), solved here with scipy quad + brentq; an independent shooting integration of
the manual's ODEs (eqs. 47–51) with scipy solve_ivp.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad, solve_ivp
from scipy.optimize import brentq

from baretether.physics.oml import solve_bare_tether


@pytest.mark.parametrize("xi", [1e-8, 1e-6, 1e-4, 1e-3])
def test_short_tether_limit(xi: float) -> None:
    """i_av → 0.3 ξ^{3/2} as ξ → 0 (paper, after eq. 6); first correction is O(ξ^{3/2})."""
    s = solve_bare_tether(xi)
    assert s.i_av == pytest.approx(0.3 * xi**1.5, rel=2 * xi**1.5 + 1e-12)


@pytest.mark.parametrize("xi", [4.0, 4.5, 10.0, 123.4, 1e3, 1e6])
def test_long_tether_is_exactly_one_minus_inverse(xi: float) -> None:
    """For ξ ≥ 4 with φ_C = 0, i_av = 1 − 1/ξ exactly (paper §III)."""
    s = solve_bare_tether(xi)
    assert s.i_av == pytest.approx(1.0 - 1.0 / xi, rel=1e-14)
    assert s.i_B == 1.0 and s.phi_A == pytest.approx(1.0) and s.xi_B == pytest.approx(4.0)


def _paper_eq6(xi: float) -> float:
    """i_av from the paper's implicit eq. (6), solved independently (quad + brentq)."""

    def residual(i_av: float) -> float:
        a = ((1.0 - i_av) * xi) ** 1.5
        # p = t⁴ keeps the integrand bounded as a → 1
        integral = quad(
            lambda t: 4.0 * t**3 / math.sqrt(1.0 + a * (t**6 - 1.0)),
            0.0,
            1.0,
            epsabs=0.0,
            epsrel=1e-12,
            limit=200,
        )[0]
        return 1.0 - 1.0 / integral - i_av

    # physical range: φ_A = (1 − i_av) ξ ≤ 1
    lower = max(1e-14, 1.0 - 1.0 / xi + 1e-6)
    return brentq(residual, lower, 1.0 - 1e-12, xtol=1e-15, rtol=1e-14)


@pytest.mark.parametrize("xi", [0.05, 0.3, 1.0, 2.0, 3.0, 3.5])
def test_paper_implicit_equation(xi: float) -> None:
    assert solve_bare_tether(xi).i_av == pytest.approx(_paper_eq6(xi), rel=1e-9)


def _shooting(xi_L: float, phi_C: float) -> dict[str, float]:
    """Independent solution: integrate eqs. 47–48 from A with φ(0) = φ_A and find φ_A by the
    condition ξ_B + φ_C/(1 − i_B) = ξ_L (eq. 51), with solve_ivp (DOP853, rtol 1e-12)."""

    def rhs(_x, y):
        phi, i, _q, _m = y
        return [i - 1.0, 0.75 * math.sqrt(max(phi, 0.0)), i, _x * i]

    def hit_zero(_x, y):
        return y[0]

    hit_zero.terminal = True
    hit_zero.direction = -1

    def shoot(phi_A: float):
        return solve_ivp(
            rhs,
            (0.0, 50.0),
            [phi_A, 0.0, 0.0, 0.0],
            method="DOP853",
            events=hit_zero,
            rtol=1e-13,
            atol=1e-15,
        )

    def residual(phi_A: float) -> float:
        sol = shoot(phi_A)
        xi_B = sol.t_events[0][0]
        i_B = sol.y_events[0][0][1]
        return xi_B + phi_C / (1.0 - i_B) - xi_L

    phi_A = brentq(residual, 1e-6, 1.0 - 1e-9, xtol=1e-15, rtol=1e-14)
    sol = shoot(phi_A)
    xi_B = sol.t_events[0][0]
    _, i_B, charge, moment = sol.y_events[0][0]
    total = charge + i_B * (xi_L - xi_B)
    moment += i_B * (xi_L**2 - xi_B**2) / 2.0
    return {
        "phi_A": phi_A,
        "i_B": i_B,
        "xi_B": xi_B,
        "i_av": total / xi_L,
        "f_e": moment / (xi_L * total),
    }


@pytest.mark.parametrize(
    ("xi_L", "phi_C"), [(0.5, 0.0), (2.0, 0.0), (1.0, 0.3), (3.0, 0.05), (5.0, 1.0), (20.0, 2.0)]
)
def test_against_shooting(xi_L: float, phi_C: float) -> None:
    ref = _shooting(xi_L, phi_C)
    s = solve_bare_tether(xi_L, phi_C)
    for name, value in ref.items():
        assert getattr(s, name) == pytest.approx(value, rel=1e-7, abs=1e-9), name


def test_identity_i_av() -> None:
    """i_av = 1 − (φ_A + φ_C)/ξ_L exactly (integrating dφ/dξ = i − 1 along the tether)."""
    for xi_L in np.geomspace(1e-2, 1e3, 23):
        for phi_C in (0.0, 0.01, 0.3, 2.0, 20.0):
            s = solve_bare_tether(xi_L, phi_C)
            if s.collecting:
                assert s.i_av == pytest.approx(1.0 - (s.phi_A + phi_C) / xi_L, abs=2e-14)


def test_torque_factor_limits() -> None:
    """f_e (physics-notes §2, measured from A): 9/14 for short tethers, where
    i ∝ 1 − (1 − ξ/ξ_L)^{3/2} (the bias falls linearly from A); the saturated closed form
    (7.2 + (ξ_L² − 16)/2) / (ξ_L (ξ_L − 1)) for ξ_L ≥ 4, from i = 1 − (1 − ξ/4)³ on [0, 4]; → 1/2
    for very long tethers. (The notes' '5/7, i ∝ ξ^{3/2}' holds for the opposite bias profile.)"""
    assert solve_bare_tether(1e-6).f_e == pytest.approx(9.0 / 14.0, rel=1e-6)
    for xi in (4.0, 7.0, 50.0):
        expected = (7.2 + (xi**2 - 16.0) / 2.0) / (xi * (xi - 1.0))
        assert solve_bare_tether(xi).f_e == pytest.approx(expected, rel=1e-13)
    assert solve_bare_tether(1e7).f_e == pytest.approx(0.5, abs=1e-6)


def test_no_current_when_drop_exceeds_emf() -> None:
    for xi_L, phi_C in ((1.0, 1.0), (1.0, 3.0), (1e-3, 1e-3), (100.0, 1e4)):
        s = solve_bare_tether(xi_L, phi_C)
        assert not s.collecting and s.i_av == 0.0 and s.i_B == 0.0


@pytest.mark.parametrize("xi_L", [1e-20, 1e-12, 1e-6, 3.999999999, 4.0, 4.000000001, 1e12, 1e50])
@pytest.mark.parametrize("frac", [0.0, 1e-15, 1e-6, 0.5, 0.999999, 1.0, 2.0])
def test_never_nan(xi_L: float, frac: float) -> None:
    s = solve_bare_tether(xi_L, frac * xi_L)
    values = [s.i_av, s.i_B, s.phi_A, s.xi_B, s.f_e]
    assert all(math.isfinite(v) for v in values)
    assert 0.0 <= s.i_av <= s.i_B <= 1.0 and 0.0 <= s.f_e <= 1.0


def test_bad_arguments() -> None:
    with pytest.raises(ValueError, match="length_ratio"):
        solve_bare_tether(0.0)
    with pytest.raises(ValueError, match="hc_drop_ratio"):
        solve_bare_tether(1.0, -0.1)
    with pytest.raises(ValueError, match="length_ratio"):
        solve_bare_tether(float("nan"))


@pytest.mark.parametrize(("xi_L", "phi_C"), [(0.7, 0.0), (3.0, 0.2), (10.0, 0.0), (30.0, 5.0)])
def test_profiles(xi_L: float, phi_C: float) -> None:
    """Profiles satisfy the boundary conditions (eqs. 49–51), the first integral
    (1 − i)² = (1 − i_B)² + φ^{3/2} on the anodic segment, and ∫ i dξ = i_av ξ_L."""
    s = solve_bare_tether(xi_L, phi_C, profiles=True, n_points=4000)
    assert s.xi[0] == pytest.approx(0.0, abs=1e-12) and s.xi[-1] == pytest.approx(xi_L)
    assert s.current[0] == pytest.approx(0.0, abs=1e-15) and s.bias[0] == pytest.approx(s.phi_A)
    assert s.current[-1] == pytest.approx(s.i_B) and s.bias[-1] == pytest.approx(-phi_C, abs=1e-12)
    anodic = s.bias >= 0.0
    lhs = (1.0 - s.current[anodic]) ** 2
    rhs = (1.0 - s.i_B) ** 2 + s.bias[anodic] ** 1.5
    assert np.allclose(lhs, rhs, rtol=1e-12, atol=1e-14)
    assert np.all(np.diff(s.xi) >= 0.0)
    assert np.trapezoid(s.current, s.xi) == pytest.approx(s.i_av * xi_L, rel=1e-4)


@settings(max_examples=150, deadline=None)
@given(
    log_xi=st.floats(min_value=-3.0, max_value=3.0),
    phi_C=st.floats(min_value=0.0, max_value=50.0),
    step=st.floats(min_value=1e-3, max_value=0.5),
)
def test_monotonicity(log_xi: float, phi_C: float, step: float) -> None:
    """i_av grows with ξ_L at fixed φ_C and falls with φ_C at fixed ξ_L (manual Fig. 3)."""
    xi = 10.0**log_xi
    base = solve_bare_tether(xi, phi_C).i_av
    assert solve_bare_tether(xi * (1.0 + step), phi_C).i_av >= base - 1e-15
    assert solve_bare_tether(xi, phi_C * (1.0 + step) + step).i_av <= base + 1e-15
