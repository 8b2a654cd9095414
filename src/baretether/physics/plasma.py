"""Plasma quantities used by the current models, and the default temperatures.

PyIRI gives electron density only, so T_e and T_i come from the mission file (``[models]``
``electron_temperature_K``, ``ion_temperature_K``) or from these defaults: typical mid-latitude
F-region values near 600–800 km, T_e ≈ 1500–3000 K by day and ≈ 1000 K by night, T_i ≈ 900–1200 K
(Kelley, *The Earth's Ionosphere*, 2nd ed., 2009, ch. 1; IRI-2016 profiles). The defaults are a
round middle value, not a model: the OML current does not depend on them at all; the beyond-OML
correction (through the Debye length) and the insulated end-collector do, weakly (T^{1/2}).
"""

from __future__ import annotations

import math

from baretether.constants import (
    BOLTZMANN_J_K,
    ELECTRON_MASS_KG,
    ELEMENTARY_CHARGE_C,
    VACUUM_PERMITTIVITY_F_M,
)

DEFAULT_ELECTRON_TEMPERATURE_K = 1500.0
DEFAULT_ION_TEMPERATURE_K = 1000.0
DEFAULT_ANODE_RADIUS_M = 0.8
"""Spherical anode radius of the insulated-tether model: the TSS-1R satellite (1.6 m across)."""


def electron_debye_length(n_e: float, T_e_K: float) -> float:
    """λ_De = √(ε₀ k T_e / (n_e e²)) [m]."""
    return math.sqrt(
        VACUUM_PERMITTIVITY_F_M * BOLTZMANN_J_K * T_e_K / (n_e * ELEMENTARY_CHARGE_C**2)
    )


def electron_thermal_flux_current_density(n_e: float, T_e_K: float) -> float:
    """Random (one-sided) electron thermal current density j_th = e n_e √(k T_e / (2π m_e))
    [A/m²]."""
    return (
        ELEMENTARY_CHARGE_C
        * n_e
        * math.sqrt(BOLTZMANN_J_K * T_e_K / (2.0 * math.pi * ELECTRON_MASS_KG))
    )
