"""Physical constants, SI units.

The values of the BETsMA manual, Table 4 (``../shared/reference/betsma-manual.md`` §.1), are used
unchanged so that results compare with BETsMA's. Extra constants say where they come from.
"""

from __future__ import annotations

# --- BETsMA manual, Table 4 ---------------------------------------------------------------
EARTH_RADIUS_M: float = 6378160.0
"""Earth equatorial radius R_E [m] (manual Table 4)."""
ELECTRON_MASS_KG: float = 9.10938291e-31
"""Electron mass m_e [kg] (manual Table 4; CODATA 2010)."""
PROTON_MASS_KG: float = 1.67262178e-27
"""Ion mass m_i of the manual's Table 4 (the proton, H⁺) [kg]."""
ELEMENTARY_CHARGE_C: float = 1.602176565e-19
"""Elementary charge e [C] (manual Table 4; CODATA 2010)."""
MU_EARTH_M3_S2: float = 398600.436233e9
"""Earth gravitational parameter μ [m³/s²] (manual Table 4)."""
EARTH_ROTATION_RAD_S: float = 7.2921158e-5
"""Earth angular velocity ω_E [rad/s] (manual Table 4)."""
J2_EARTH: float = 1.08265e-3
"""Earth J2 zonal harmonic (manual Table 4)."""

# --- Others ---------------------------------------------------------------------------------
ATOMIC_MASS_UNIT_KG: float = 1.66053906660e-27
"""Unified atomic mass unit [kg] (CODATA 2018)."""
OXYGEN_ION_MASS_KG: float = 16.0 * ATOMIC_MASS_UNIT_KG
"""O⁺ mass [kg]: the dominant ion of the LEO F region (physics-notes §1)."""
BOLTZMANN_J_K: float = 1.380649e-23
"""Boltzmann constant [J/K] (SI 2019, exact)."""
VACUUM_PERMITTIVITY_F_M: float = 8.8541878128e-12
"""ε₀ [F/m] (CODATA 2018)."""
IGRF_REFERENCE_RADIUS_M: float = 6371200.0
"""Magnetic reference spherical radius a of IGRF [m] (manual eq. 39)."""

DRAG_COEFFICIENT: float = 2.2
"""C_D used by BETsMA for satellite and tether (manual eq. 10)."""
SATELLITE_AREA_TO_MASS_M2_KG: float = 0.01
"""Default satellite frontal area to mass ratio [m²/kg] (manual eq. 12)."""

SECONDS_PER_DAY: float = 86400.0
JULIAN_YEAR_DAYS: float = 365.25
SECONDS_PER_YEAR: float = JULIAN_YEAR_DAYS * SECONDS_PER_DAY
"""Julian year [s]: the 'year' of the debris flux units (impacts per m² per year)."""
ATOMIC_MASS_KG: float = 1.66053906660e-27
"""Unified atomic mass unit (CODATA 2018)."""
