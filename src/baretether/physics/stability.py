"""Growth rate of the electrodynamic instability and the self-balanced tether (manual §0.4.5).

With the satellite M_S at the cathodic end, the conductive and inert segments M_ci and the end
mass M_B (the deployer) at the other end, M_T = M_S + M_ci + M_B and Λ_t = M_ci/M_T (eqs. 58–60):

    cos²φ = (M_S + M_ci/2)/M_T,   sin²φ = (M_B + M_ci/2)/M_T,
    I_G = (1/12) M_T (L + L_i)² (3 sin² 2φ − 2Λ_t)
    f̂ = cos²φ − f_e,   ε_i = L² I* μ_m i_av f̂ / (I_G μ),   Γ ~ ε_i³ √(μ/a³) cos i sin² i

(eqs. 57, 62, 64), μ_m = B₀ a_ref³ the geomagnetic dipole strength (B₀ = √(g₁⁰² + g₁¹² + h₁¹²)
of the epoch, a_ref the IGRF reference radius). The configuration is self-balanced when f̂ = 0
(eq. 63): the end mass that achieves it at a given f_e is M_B = (M_S + M_ci/2)/f_e − M_S − M_ci.
Γ is an indicator of the instability, not a prediction of the tether dynamics (manual §0.4.5).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from baretether.constants import MU_EARTH_M3_S2


@dataclass(frozen=True)
class MassDistribution:
    """Masses [kg] and lengths [m] of the dumbbell of manual Fig. 1."""

    satellite_kg: float
    tether_kg: float  # conductive + inert, M_ci
    end_mass_kg: float  # M_B
    conductive_length_m: float
    inert_length_m: float

    @property
    def total_kg(self) -> float:
        return self.satellite_kg + self.tether_kg + self.end_mass_kg

    @property
    def cos2_phi(self) -> float:
        """cos²φ (eq. 58)."""
        return (self.satellite_kg + 0.5 * self.tether_kg) / self.total_kg

    @property
    def sin2_phi(self) -> float:
        """sin²φ (eq. 59)."""
        return (self.end_mass_kg + 0.5 * self.tether_kg) / self.total_kg

    @property
    def moment_of_inertia(self) -> float:
        """I_G [kg m²] (eq. 60)."""
        sin2_2phi = 4.0 * self.sin2_phi * self.cos2_phi
        lam = self.tether_kg / self.total_kg
        length = self.conductive_length_m + self.inert_length_m
        return self.total_kg * length**2 * (3.0 * sin2_2phi - 2.0 * lam) / 12.0

    def balancing_end_mass(self, f_e: float) -> float:
        """End mass M_B [kg] making f̂ = 0 for torque factor f_e (eq. 63); may exceed M_S."""
        return (self.satellite_kg + 0.5 * self.tether_kg) / f_e - self.satellite_kg - self.tether_kg


def stability_indicators(
    dist: MassDistribution,
    I_star_A: np.ndarray,
    i_av: np.ndarray,
    f_e: np.ndarray,
    semi_major_axis_m: np.ndarray,
    inclination_rad: np.ndarray,
    dipole_moment: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(f̂, ε_i, Γ [1/s]) along a trajectory (eqs. 57, 62, 64); ``dipole_moment`` = μ_m [T m³]."""
    f_hat = dist.cos2_phi - np.asarray(f_e)
    eps = (
        dist.conductive_length_m**2
        * np.asarray(I_star_A)
        * dipole_moment
        * np.asarray(i_av)
        * f_hat
        / (dist.moment_of_inertia * MU_EARTH_M3_S2)
    )
    a = np.asarray(semi_major_axis_m)
    inc = np.asarray(inclination_rad)
    gamma = eps**3 * np.sqrt(MU_EARTH_M3_S2 / a**3) * np.cos(inc) * np.sin(inc) ** 2
    return f_hat, eps, gamma


def dipole_moment_T_m3(epoch) -> float:
    """μ_m = B₀ a³ from the IGRF degree-1 coefficients of the epoch."""
    from baretether.constants import IGRF_REFERENCE_RADIUS_M
    from baretether.environment.magnetic import EccentricDipole

    b0, _, _ = EccentricDipole(epoch).parameters()
    return b0 * IGRF_REFERENCE_RADIUS_M**3
