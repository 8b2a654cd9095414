"""The summary numbers of a deorbit run (the manual's §0.6.2.2 summary row, in named form)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from baretether.config import Mission
from baretether.mission.deorbit import DeorbitResult


def deorbit_summary(mission: Mission, result: DeorbitResult) -> dict[str, Any]:
    """Key numbers of a run: times, cut probability, currents, voltages, orbit changes."""
    c = result.columns
    n_c = result.cut_probability
    first, last = 0, -1

    def change(name: str) -> float:
        return float(c[name][last] - c[name][first])

    summary: dict[str, Any] = {
        "status": result.status,
        "integrator": result.integrator,
        "deorbit_time_days": result.deorbit_time_days,
        "deorbit_time_s": float(c["time_s"][last]),
        "reached_final_altitude": result.status == "final-altitude",
        "cut_probability": n_c,
        "survival_probability": math.exp(-n_c),
        "satellite_mass_kg": mission.satellite.mass_kg,
        "conductive_mass_kg": mission.tether.conductive_mass_kg,
        "conductive_mass_ratio": mission.tether.conductive_mass_kg / mission.satellite.mass_kg,
        "max_current_A": float(np.max(c["I_max_A"])),
        "mean_current_A": float(np.mean(np.abs(c["I_av_A"]))),
        "max_voltage_V": float(np.max(c["V_max_V"])),
        "altitude_change_km": change("altitude_km"),
        "eccentricity_change": change("eccentricity"),
        "inclination_change_deg": change("inclination_deg"),
        "raan_change_deg": change("raan_deg"),
        "arg_perigee_change_deg": change("arg_perigee_deg"),
        "final_altitude_km": float(c["altitude_km"][last]),
        "points": int(len(c["time_s"])),
        "notes": list(result.notes),
    }
    return summary
