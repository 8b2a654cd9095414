"""THE schema of every history column: its name (unit in the name), unit, meaning, the label a
figure shows it with (and the factor to that label's unit), which histories carry it, and the
figure panels it is drawn in.

The force kernel's own quantities come from :data:`baretether.mission.diagnostics.DIAGNOSTICS`
(unit, meaning, label, how they average: one row there); the rest are the drivers' (time,
elements, the stop's radius, the rigid rod's libration, the stability indicators). The plots
(:mod:`baretether.io.plots`), the web figures, the export and the web page's list of columns
(``/api/catalogue``) read this module; ``tests/mission/test_columns.py`` checks that every
history either propagator writes is described here, column for column.

``altitude_km`` is the satellite's altitude r − R_E (DROMO); the averaged model has no position
on its orbit and writes the mean orbit's ``mean_altitude_km`` = a − R_E instead.
"""

from __future__ import annotations

from typing import NamedTuple

from baretether.mission.diagnostics import AVERAGED_ONLY, AVG_NONE, DIAGNOSTICS


class Column(NamedTuple):
    """One history column."""

    name: str
    unit: str
    meaning: str
    label: str
    """How a figure's axis names it, with the unit it is shown in ("E_m [V/km]")."""
    scale: float = 1.0
    """Shown value = column value × scale (V/m → V/km: 1e3)."""
    histories: str = "both"
    """Which histories carry it: "both", "dromo", "averaged" or "rigid" (DROMO's, with
    ``models.attitude = 'rigid'``)."""
    log: bool = False
    """Drawn on a logarithmic axis (when positive)."""


DRIVER_COLUMNS: tuple[Column, ...] = (
    Column("time_s", "s", "time since the start", "t [s]"),
    Column("time_days", "days", "time since the start", "t [days]"),
    Column("semi_major_axis_km", "km", "semi-major axis (DROMO: osculating; averaged: mean)",
           "a [km]"),
    Column("eccentricity", "1", "eccentricity (osculating or mean, as a)", "e"),
    Column("inclination_deg", "deg", "inclination (osculating or mean, as a)", "i [deg]"),
    Column("raan_deg", "deg", "right ascension of the ascending node", "Ω [deg]"),
    Column("arg_perigee_deg", "deg", "argument of perigee", "ω [deg]"),
    Column("true_anomaly_deg", "deg", "true anomaly (averaged: from the mean motion)", "ν [deg]"),
    Column("perigee_altitude_km", "km", "perigee altitude a(1 − e) − R_E",
           "perigee altitude [km]"),
    Column("altitude_km", "km", "altitude of the satellite r − R_E (spherical Earth)",
           "altitude [km]", histories="dromo"),
    Column("mean_altitude_km", "km", "altitude of the mean orbit a − R_E", "mean altitude [km]",
           histories="averaged"),
    Column("expected_cuts", "1", "accumulated expected number of fatal impacts N_c = ∫ṅ_c dt",
           "expected cuts N_c"),
    Column("time_step_s", "s", "the integrator's step", "step [s]"),
    Column("radial_speed_m_s", "m/s", "radial speed ṙ = r·v/r", "ṙ [m/s]", histories="dromo"),
    Column("inplane_angle_deg", "deg", "the rod's in-plane libration angle θ from the vertical",
           "in-plane angle θ [deg]", histories="rigid"),
    Column("outofplane_angle_deg", "deg", "the rod's out-of-plane libration angle φ",
           "out-of-plane angle φ [deg]", histories="rigid"),
    Column("libration_energy_J", "J", "the rod's libration energy", "libration energy [J]",
           histories="rigid"),
    Column("contactor_closed", "1", "the switch control's contactor (1 closed, 0 open)",
           "contactor closed (switch control)", histories="rigid"),
    Column("f_hat", "1", "f̂, the stability indicator's mass-distribution factor (manual eq. 62)",
           "f̂"),
    Column("epsilon_i", "1", "ε_i, the Lorentz-to-gravity-gradient torque ratio (eq. 61)",
           "ε_i"),
    Column("orbit_mean_epsilon_i", "1", "ε_i's mean over the orbits (over a day for DROMO)",
           "ε_i, orbit mean"),
    Column("orbit_mean_growth_rate_1_s", "1/s", "Γ, the libration's growth rate from the "
           "orbit-mean ε_i (eq. 64)", "Γ [1/s], from the orbit-mean ε_i"),
)  # fmt: skip
"""The drivers' columns (not the force kernel's)."""

LOG_COLUMNS = ("n_e_m3", "air_density_kg_m3")
"""Columns spanning decades: drawn on a logarithmic axis."""


def _diagnostic_columns() -> tuple[Column, ...]:
    out = []
    for d in DIAGNOSTICS:
        if d.name == "altitude_km":  # the kernel's r − R_E: DROMO's column above
            continue
        # a quantity without an orbit average (a position, a vector's components): DROMO's only
        histories = "dromo" if d.averaging == AVG_NONE else "both"
        out.append(Column(d.name, d.unit, d.meaning, d.label, d.scale, histories,
                          d.name in LOG_COLUMNS))  # fmt: skip
    for d in AVERAGED_ONLY:
        out.append(Column(d.name, d.unit, d.meaning, d.label, d.scale, "averaged"))
    return tuple(out)


COLUMNS: dict[str, Column] = {c.name: c for c in (*DRIVER_COLUMNS, *_diagnostic_columns())}
"""Every history column by name."""

FIGURE_PANELS: dict[str, tuple[str, ...]] = {
    "elements": ("semi_major_axis_km", "eccentricity", "inclination_deg", "raan_deg",
                 "arg_perigee_deg", "perigee_altitude_km"),
    "environment": ("n_e_m3", "B_nT", "E_m_V_m", "air_density_kg_m3"),
    "electrical": ("i_av", "abs_I_av_A", "I_max_A", "V_max_V", "L_star_m", "anodic_length_m"),
    "power": ("emitter_current_A", "supply_power_W", "harvested_power_W", "sunlit",
              "tape_temperature_K", "emitted_fraction"),
    "libration": ("inplane_angle_deg", "outofplane_angle_deg", "libration_energy_J",
                  "contactor_closed"),
    "stability": ("f_e", "orbit_mean_epsilon_i", "orbit_mean_growth_rate_1_s"),
}  # fmt: skip
"""The panels of each diagnostic figure, in order (their labels and scales: :data:`COLUMNS`)."""


def column(name: str) -> Column:
    """The schema entry of a history column (KeyError naming it if it has none)."""
    try:
        return COLUMNS[name]
    except KeyError:
        raise KeyError(f"{name!r} is no history column of mission/columns.py") from None


def panels(kind: str) -> list[tuple[str, str, float]]:
    """(name, label, scale) of each panel of the figure ``kind``."""
    return [(name, COLUMNS[name].label, COLUMNS[name].scale) for name in FIGURE_PANELS[kind]]


def history_columns(integrator: str, rigid: bool = False) -> list[str]:
    """The columns a history of ``integrator`` ("dromo", "averaged", "circular") carries."""
    own = "dromo" if integrator == "dromo" else "averaged"
    kinds = {"both", own} | ({"rigid"} if rigid and own == "dromo" else set())
    return [c.name for c in COLUMNS.values() if c.histories in kinds]
