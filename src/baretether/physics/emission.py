"""Electron emission of a low-work-function (LWT) coating and the tape's temperature.

physics-notes §8 (BETsMA v2.0, Sánchez-Arriaga, Borderes-Motta & Chiabó, Acta Astronautica 198,
2022; Sánchez-Arriaga & Chen, J. Propul. Power 34, 2018), the simplest consistent model; the
space-charge limit of the emission (Chen & Sanmartín, Phys. Plasmas 19, 2012) is not included.

- Thermionic (Richardson–Dushman), from both faces: j_th = f A_RD T² exp(−W/(k_B T)),
  A_RD = 4π m_e k_B² e/h³ = 1.20173e6 A m⁻² K⁻², f the coating's factor.
- Photoelectric, from the lit face only: j_ph (at normal incidence, 1 AU) × the lit width per
  unit length. The tape hangs along the local vertical and its roll about that axis is unknown;
  averaged over the roll, the projected width facing the Sun is (2/π) w sin ψ, ψ the angle
  between the Sun and the tether, divided by d² (d the Sun distance in AU). Nothing in eclipse.
- Temperature: radiative equilibrium of a thin tape (no conduction along it, no heat capacity:
  its time constant, ~ρ c t/(8 ε σ T³) ≈ 1 min for 50 µm of aluminium, is short against an
  orbit), per unit length and width:

      2 ε σ_SB T⁴ = α S d⁻² (2/π) sin ψ [sunlit] + 2 F_E (ε q_IR + α a S d⁻² max(cos Z, 0)),

  S = 1361 W/m² (Kopp & Lean, GRL 38, 2011), q_IR = 239 W/m² the Earth's mean outgoing
  long-wave flux and a = 0.30 its Bond albedo (Trenberth, Fasullo & Kiehl, BAMS 90, 2009), Z the
  Sun's zenith angle below the tape (the albedo of the lit Earth, a first-order estimate), and
  F_E the view factor from a vertical plate to the Earth on each face:
  F_E = (ρ − sin ρ cos ρ)/π, sin ρ = R_E/r (derived by integrating cos θ over the half of the
  Earth's disk in front of each face; tested against a numerical integration). Kirchhoff: the
  infrared absorptivity is ε.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from baretether.constants import EARTH_RADIUS_M
from baretether.jit import njit

RICHARDSON_A_M2_K2 = 1.20173e6
"""A_RD = 4π m_e k_B² e / h³ (Richardson–Dushman constant)."""
SOLAR_CONSTANT_W_M2 = 1361.0
"""Total solar irradiance at 1 AU (Kopp & Lean, GRL 38, 2011)."""
EARTH_IR_W_M2 = 239.0
"""Global mean outgoing long-wave radiation (Trenberth, Fasullo & Kiehl, BAMS 90, 2009)."""
EARTH_ALBEDO = 0.30
"""Earth's Bond albedo (Trenberth et al. 2009)."""
STEFAN_BOLTZMANN_W_M2_K4 = 5.670374419e-8
BOLTZMANN_EV_K = 8.617333262e-5


class Coating(NamedTuple):
    """The low-work-function coating: W [eV], Richardson factor f, j_ph at normal incidence and
    1 AU [A/m²], solar absorptivity α, infrared emissivity ε."""

    work_function_eV: float
    richardson_factor: float
    photoemission_A_m2: float
    absorptivity: float
    emissivity: float


NO_COATING = Coating(10.0, 0.0, 0.0, 0.5, 0.5)
"""A bare aluminium tape for the kernel's input: no emission (its temperature is not used)."""


@njit(cache=True, refcount=False)
def thermionic_current_density(coating: Coating, T_K: float) -> float:
    """j_th = f A_RD T² exp(−W/(k_B T)) [A/m²]."""
    if T_K <= 0.0:
        return 0.0
    return (
        coating.richardson_factor
        * RICHARDSON_A_M2_K2
        * T_K
        * T_K
        * math.exp(-coating.work_function_eV / (BOLTZMANN_EV_K * T_K))
    )


@njit(cache=True, refcount=False)
def earth_view_factor(radius_m: float) -> float:
    """F_E = (ρ − sin ρ cos ρ)/π from one face of a vertical plate, sin ρ = R_E/r."""
    s = min(EARTH_RADIUS_M / radius_m, 1.0)
    rho = math.asin(s)
    return (rho - s * math.sqrt(1.0 - s * s)) / math.pi


@njit(cache=True, refcount=False)
def tape_temperature(
    coating: Coating, lit_fraction: float, cos_zenith: float, radius_m: float, sun_au: float
) -> float:
    """Radiative-equilibrium temperature [K] (module doc); ``lit_fraction`` = (2/π) sin ψ, 0 in
    eclipse; ``cos_zenith`` of the Sun below the tape (albedo where > 0)."""
    s = SOLAR_CONSTANT_W_M2 / (sun_au * sun_au)
    f_e = earth_view_factor(radius_m)
    absorbed = coating.absorptivity * s * lit_fraction
    absorbed += (
        2.0
        * f_e
        * (
            coating.emissivity * EARTH_IR_W_M2
            + coating.absorptivity * EARTH_ALBEDO * s * max(cos_zenith, 0.0)
        )
    )
    return (absorbed / (2.0 * coating.emissivity * STEFAN_BOLTZMANN_W_M2_K4)) ** 0.25


@njit(cache=True, refcount=False)
def emission_per_length(
    coating: Coating,
    width_m: float,
    perimeter_m: float,
    T_K: float,
    lit_fraction: float,
    sun_au: float,
) -> float:
    """Emitted current per unit length of the coated tape [A/m]: thermionic from the whole
    perimeter, photoelectric from the lit width (module doc)."""
    photo = coating.photoemission_A_m2 * width_m * lit_fraction / (sun_au * sun_au)
    return perimeter_m * thermionic_current_density(coating, T_K) + photo
