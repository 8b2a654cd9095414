"""Tether materials: density and electrical conductivity.

Aluminium is the conductive tape of BETsMA (manual §0.6.2.1: ρ = 2700 kg/m³, σ = 3.546e7 S/m).
PEEK is the inert-tether polymer of the BETs project (manual §0.8.2: ρ = 1100 kg/m³).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ConductiveMaterial:
    """A tape conductor: mass density [kg/m³] and electrical conductivity [S/m]."""

    name: str
    density_kg_m3: float
    conductivity_S_m: float


ALUMINIUM = ConductiveMaterial("aluminium", density_kg_m3=2700.0, conductivity_S_m=3.546e7)

CONDUCTIVE_MATERIALS: dict[str, ConductiveMaterial] = {ALUMINIUM.name: ALUMINIUM}
"""Built-in conductive materials by the name used in the mission file (``tether.material``)."""

PEEK_DENSITY_KG_M3: float = 1100.0
"""Density of PEEK, the inert tether material of the manual's example (§0.8.2)."""


KAPTON_DENSITY_KG_M3: float = 1420.0
"""Kapton HN polyimide film, 1.42 g/cm³ (DuPont, Kapton HN technical data sheet)."""
