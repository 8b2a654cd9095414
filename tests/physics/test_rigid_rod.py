"""The rigid rod (baretether.physics.attitude) and the current's first moment.

Sources: the moment of inertia of a uniform rod (mL²/12) and of a dumbbell (m₁m₂L²/(m₁+m₂));
BETsMA manual eq. 60 for the tether system's I_G (equal densities); the gravity-gradient
equilibria and the small-angle stiffnesses 3n² (in-plane) and 4n² (out-of-plane) of
physics-notes §9 (Peláez et al. 2000); the exact OML profile's quadrature
(baretether.physics.oml.solve_bare_tether with profiles) for the first moment ∫ s I ds.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from baretether.constants import MU_EARTH_M3_S2
from baretether.physics.attitude import (
    angular_acceleration,
    initial_attitude,
    libration_angles,
    libration_energy,
    rod_inertia,
)
from baretether.physics.current import Contactor, Tape, characteristic_length, tether_current
from baretether.physics.oml import solve_bare_tether
from baretether.physics.stability import MassDistribution

R = np.array([7.0e6, 0.0, 0.0])
V = np.array([0.0, math.sqrt(MU_EARTH_M3_S2 / 7.0e6), 0.0])  # circular, prograde, equatorial
N2 = MU_EARTH_M3_S2 / 7.0e6**3


def test_uniform_rod_and_dumbbell() -> None:
    rod = rod_inertia([], [(3.0, 0.0, 2000.0)])
    assert rod.centre_of_mass_m == pytest.approx(1000.0)
    assert rod.inertia_kg_m2 == pytest.approx(3.0 * 2000.0**2 / 12.0, rel=1e-14)
    bell = rod_inertia([(500.0, 0.0), (5.0, 3000.0)], [])
    assert bell.inertia_kg_m2 == pytest.approx(500.0 * 5.0 * 3000.0**2 / 505.0, rel=1e-14)


@pytest.mark.parametrize("end_mass", [0.0, 2.0, 40.0])
def test_inertia_matches_manual_eq_60(end_mass: float) -> None:
    """Manual eq. 60 assumes one density over the conductive and inert tape: the same masses as
    two segments give the same I_G."""
    L, L_i, m_ci = 2750.0, 550.0, 4.4
    manual = MassDistribution(500.0, m_ci, end_mass, L, L_i).moment_of_inertia
    per_m = m_ci / (L + L_i)
    rod = rod_inertia(
        [(500.0, 0.0), (end_mass, L + L_i)], [(per_m * L, 0.0, L), (per_m * L_i, L, L_i)]
    )
    assert rod.inertia_kg_m2 == pytest.approx(manual, rel=1e-12)


def test_gravity_gradient_equilibria_and_stiffness() -> None:
    """On the vertical (either way) no torque; a small in-plane tilt θ: dω/dt = −3n²θ about ĥ;
    out-of-plane tilt φ: the gravity-gradient part 3n²φ (the other n²φ of the 4n² stiffness is
    the orbit frame's rotation, physics-notes §9)."""
    for u in (np.array([1.0, 0.0, 0.0]), np.array([-1.0, 0.0, 0.0])):
        assert angular_acceleration(R, u, np.zeros(3), 0.0, 1.0) == (0.0, 0.0, 0.0)
    th = 1e-4
    u = np.array([math.cos(th), math.sin(th), 0.0])
    ax, ay, az = angular_acceleration(R, u, np.zeros(3), 0.0, 1.0)
    assert az == pytest.approx(-3.0 * N2 * th, rel=1e-7) and ax == ay == 0.0
    u = np.array([math.cos(th), 0.0, math.sin(th)])
    ax, ay, az = angular_acceleration(R, u, np.zeros(3), 0.0, 1.0)
    assert ay == pytest.approx(3.0 * N2 * th, rel=1e-7)  # about +ŷ: tips u back to x̂


def test_lorentz_torque_is_moment_times_u_cross_u_cross_b() -> None:
    u = np.array([1.0, 0.0, 0.0])
    b = np.array([0.0, 3e-5, 1e-5])
    moment, inertia = 2e6, 4e7
    _, ay, az = angular_acceleration(R, u, b, moment, inertia)
    # u × (u × B) = u(u·B) − B = (0, −3e-5, −1e-5)
    assert (ay, az) == pytest.approx((-3e-5 * moment / inertia, -1e-5 * moment / inertia))


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_angles_and_energy_of_initial_attitude(sign: float) -> None:
    """The angles read back those of the initial conditions; at rest at θ in-plane the energy is
    (3/2) I n² sin²θ, on the horizontal (3/2) I n², out-of-plane at rest (½ + 3/2 sin²) I n²."""
    for th_deg, ph_deg in ((20.0, 0.0), (-35.0, 10.0), (90.0, 0.0), (0.0, 40.0)):
        th, ph = math.radians(th_deg), math.radians(ph_deg)
        u, w = initial_attitude(R, V, sign, th, ph, 0.0, 0.0)
        assert np.dot(u, u) == pytest.approx(1.0) and abs(np.dot(u, w)) < 1e-18
        got = libration_angles(R, V, u, sign)
        assert got == pytest.approx((th, ph), abs=1e-12)
        energy = libration_energy(R, V, u, w, 1.0) / N2
        expect = 0.5 * math.sin(ph) ** 2 + 1.5 * (1.0 - (math.cos(th) * math.cos(ph)) ** 2)
        assert energy == pytest.approx(expect, rel=1e-12, abs=1e-15)
    u, w = initial_attitude(R, V, sign, 0.0, 0.0, 0.7, 0.0)  # rate only: ½ I θ̇²
    assert libration_energy(R, V, u, w, 1.0) / N2 == pytest.approx(0.5 * 0.7**2, rel=1e-12)


AL = 3.546e7
TAPE = Tape(length_m=2750.0, width_m=0.01, thickness_m=50e-6, conductivity_S_m=AL)


def _profile_moment(xi_L: float, phi_C: float) -> tuple[float, float]:
    """(∫ i dξ, ∫ ξ i dξ) from A by the trapezoid rule on the exact profile (fine grid)."""
    sol = solve_bare_tether(xi_L, phi_C, profiles=True, n_points=40001)
    xi, i = sol.xi, sol.current
    return np.trapezoid(i, xi), np.trapezoid(xi * i, xi)


@pytest.mark.parametrize(("E_m", "n_e"), [(0.12, 3e11), (0.05, 2e10), (-0.1, 5e11)])
def test_first_moment_against_profile_quadrature(E_m: float, n_e: float) -> None:
    """∫ s I(s) ds of the kernel (its table's f_e, its centroid) against the quadrature of the
    exact profile, to 1e-6: s from the satellite, A at the far end when the current runs along
    u_t (E_m > 0), at the near end when it is reversed (two cathodes)."""
    r = tether_current("oml", E_m, n_e, TAPE, Contactor(2, 20.0))
    L_star = characteristic_length(E_m, n_e, TAPE.h_eff_m, AL)
    xi_L = TAPE.length_m / L_star
    charge, moment_A = _profile_moment(xi_L, 20.0 / (abs(E_m) * L_star))
    I_star = AL * abs(E_m) * TAPE.area_m2
    from_A = I_star * L_star**2 * moment_A
    total = I_star * L_star * charge
    expected = total * TAPE.length_m - from_A if E_m > 0 else from_A  # ∫ s I ds, |I|
    kernel = abs(r.current_A) * TAPE.length_m * r.centroid_m
    assert kernel == pytest.approx(expected, rel=1e-6)
