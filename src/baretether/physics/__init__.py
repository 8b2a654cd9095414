"""Tether physics: electrics (OML current collection), survival, masses, stability, forces."""
