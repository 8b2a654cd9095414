"""BETsMA-compatible text export of a deorbit run: the ``F_Orbit_0000.dat`` layout of the manual
§0.6.2.2: the number of points N_p, then N_p rows of the 30 documented columns, then the summary
row of 28 columns. Columns are mapped by name from the run's history; baretether's numerical
error [9] is written as 0, the temperatures [21–22] are the mission's T_i, T_e in eV (PyIRI has
none), and a quantity the run's integrator does not give (the averaged models keep |B| but no
field components B_x, B_y, B_z) is written as NaN.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from baretether.config import mission_from_toml
from baretether.constants import BOLTZMANN_J_K, ELEMENTARY_CHARGE_C
from baretether.io.results import read_history, read_summary
from baretether.physics.masses import XENON_MG_PER_S_PER_SCCM

HISTORY_COLUMNS = (
    "time_s",
    "semi_major_axis_km",
    "eccentricity",
    "inclination_deg",
    "raan_deg",
    "arg_perigee_deg",
    "true_anomaly_deg",
    "cut_probability",
    "numerical_error",
    "time_step_s",
    "xenon_mass_kg",
    "altitude_km",
    "dr_dt_m_s",
    "n_e_m3",
    "E_m_V_m",
    "B_x_nT",
    "B_y_nT",
    "B_z_nT",
    "i_av",
    "I_av_A",
    "T_i_eV",
    "T_e_eV",
    "L_star_m",
    "air_density_kg_m3",
    "oml_efficiency",
    "I_max_A",
    "V_max_V",
    "anodic_fraction",
    "f_e",
    "growth_rate_1_s",
)
"""The manual's 30 history columns [1]–[30], in order."""

SUMMARY_COLUMNS = (
    "satellite_kg",
    "tether_system_kg",
    "tether_system_percent",
    "conductive_tether_kg",
    "inert_tether_kg",
    "power_system_kg",
    "deployer_kg",
    "hollow_cathode_wet_kg",
    "deorbit_time_s",
    "max_current_A",
    "cut_probability",
    "max_voltage_V",
    "altitude_change_km",
    "eccentricity_change",
    "inclination_change_deg",
    "raan_change_deg",
    "arg_perigee_change_deg",
    "hollow_cathode_dry_kg",
    "hollow_cathode_wet_kg",
    "batteries_kg",
    "converter_kg",
    "harvester_kg",
    "power_supply_kg",
    "power_dump_kg",
    "power_enclosure_kg",
    "reel_kg",
    "outer_shell_kg",
    "deployer_electronics_kg",
)
"""The manual's 28 summary columns [1]–[28], in order."""


def betsma_export(folder: Path) -> str:
    """The F_Orbit text of a deorbit run folder."""
    folder = Path(folder)
    h = read_history(folder)
    s = read_summary(folder)
    mission = mission_from_toml((folder / "mission.toml").read_text(encoding="utf-8"))
    n = h["time_s"].size
    zeros = np.zeros(n)
    missing = np.full(n, np.nan)  # a quantity this run's integrator does not give
    flows = h["current_on_fraction"]
    on_time = np.concatenate(
        [[0.0], np.cumsum(0.5 * (flows[1:] + flows[:-1]) * np.diff(h["time_s"]))]
    )
    xenon = mission.masses.hc_flow_sccm * XENON_MG_PER_S_PER_SCCM * 1e-6 * on_time
    to_ev = BOLTZMANN_J_K / ELEMENTARY_CHARGE_C
    derived = {
        "numerical_error": zeros,
        # BETsMA's [8] "cut probability" is the accumulated N_c (the manual's eq. 56)
        "cut_probability": h["expected_cuts"],
        "xenon_mass_kg": xenon,
        # BETsMA's [12] is dr/dt: the radial speed, or for the averaged models (r = a on
        # average) the mean da/dt
        "dr_dt_m_s": h["radial_speed_m_s"] if "radial_speed_m_s" in h else h["da_dt_m_s"],
        "T_i_eV": np.full(n, mission.models.ion_temperature_K * to_ev),
        "T_e_eV": np.full(n, mission.models.electron_temperature_K * to_ev),
        "anodic_fraction": h.get("anodic_length_m", zeros) / mission.tether.length_m
        if mission.tether is not None
        else zeros,
        "growth_rate_1_s": h.get("orbit_mean_growth_rate_1_s", zeros),
        # [12] the altitude: the satellite's, or for the averaged models the mean orbit's
        "altitude_km": h["altitude_km"] if "altitude_km" in h else h["mean_altitude_km"],
    }
    # by name; the averaged models keep no field components (B_x, B_y, B_z): NaN, not |B|
    columns = [derived.get(name, h.get(name, missing)) for name in HISTORY_COLUMNS]
    masses = dict(s.get("masses", {}))
    masses["tether_system_percent"] = 100.0 * masses.get("tether_system_fraction", 0.0)
    summary_values = {
        **masses,
        **{
            k: s[k]
            for k in (
                "deorbit_time_s",
                "max_current_A",
                "max_voltage_V",
                "altitude_change_km",
                "eccentricity_change",
                "inclination_change_deg",
                "raan_change_deg",
                "arg_perigee_change_deg",
            )
            if k in s
        },
        # BETsMA's summary [11] "cut probability" is N_c as well
        "cut_probability": s.get("expected_cuts", 0.0),
    }
    lines = [str(n)]
    data = np.column_stack(columns)
    lines += [" ".join(f"{x:.8E}" for x in row) for row in data]
    lines.append(
        " ".join(f"{float(summary_values.get(k, 0.0) or 0.0):.8E}" for k in SUMMARY_COLUMNS)
    )
    return "\n".join(lines) + "\n"
