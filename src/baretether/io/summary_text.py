"""A summary's numbers as text for people, shell-independent: the rows a deorbit's table shows
(:func:`deorbit_rows`), every number with its words and unit (:func:`quantity_rows`). The CLI
renders them with rich (``deorbit``, ``show``), the run report as HTML (:mod:`baretether.io.
report`): one place for how a number is said."""

from __future__ import annotations

from pathlib import Path


def solar_words(solar: dict) -> str:
    """One line: the indices' source and where the run's days came from."""
    text = str(solar.get("solar_indices", ""))
    if "solar_source_file" in solar:
        parts = [
            f"{solar[key]} {name}"
            for key, name in (
                ("solar_days_observed", "observed"),
                ("solar_days_daily_predicted", "daily predicted"),
                ("solar_days_monthly_predicted", "monthly predicted"),
                ("solar_days_synthetic", "synthetic-cycle"),
            )
            if solar.get(key)
        ]
        source = Path(str(solar["solar_source_file"])).name
        text += f" ({source}, updated {solar.get('solar_source_updated')}): " + ", ".join(parts)
        text += " days"
    low, high = solar.get("iri_f107_range_sfu", [None, None])
    if low is not None:
        text += f"; smoothed F10.7 {low:g}–{high:g} sfu"
    return text


def time_rows(summary: dict) -> list[tuple[str, str]]:
    """The two times of a run: to the final altitude (BETsMA's deorbit) and to re-entry, each
    with its altitude, or where the run ended before."""
    run_days = summary.get("run_time_days", summary["deorbit_time_days"])
    target = summary.get("target_perigee_altitude_km")
    final = f"time to the final altitude ({target:g} km)" if target else "time to the target"
    if summary.get("reached_final_altitude", True):
        rows = [(final, f"{summary['deorbit_time_days']:.1f} days")]
    else:
        rows = [(final, f"not reached: the run ended at {run_days:.1f} days")]
    if "reentry_time_days" in summary and target:
        reentry = f"time to re-entry ({summary['reentry_altitude_km']:g} km)"
        days = summary["reentry_time_days"]
        if days is not None:
            rows.append((reentry, f"{days:.1f} days ({days / 365.25:.2f} years)"))
        else:
            rows.append((reentry, f"not within the run's {run_days:.1f} days"))
    if summary.get("reentry_date_window"):
        rows.append(("re-entry date (90 % window)", summary["reentry_date_window"]))
    return rows


def deorbit_rows(summary: dict) -> list[tuple[str, str]]:
    """A deorbit's key numbers as (quantity, value with its unit and words) rows: the status,
    the times to the final altitude and to re-entry, the cut probability, the masses, the
    current, Γ, the rules' verdicts, the solar activity (the CLI's table after a deorbit and
    the run report's; a natural decay without the tether's rows)."""
    alone = summary.get("run") == "natural decay"
    rows = [
        ("status", summary["status"]),
        *time_rows(summary),
        (
            "cut probability 1 − e^(−N_c)",
            f"{100 * summary['cut_probability']:.2f} % (expected cuts N_c "
            f"{summary.get('expected_cuts', float('nan')):.4g}, to the final altitude)",
        ),
        ("conductive tape m_c/M_s", f"{100 * summary['conductive_mass_ratio']:.3f} %"),
        ("max current", f"{summary['max_current_A']:.3f} A"),
        ("max anode voltage", f"{summary['max_voltage_V']:.1f} V"),
        ("inclination change", f"{summary['inclination_change_deg']:+.3f} deg"),
        (
            "tether system mass",
            f"{summary['tether_system_mass_kg']:.2f} kg "
            f"({100 * summary['tether_system_mass_ratio']:.2f} %)",
        ),
    ]
    if "stability" in summary:  # a natural decay has none
        rows.append(
            ("growth rate |Γ| (orbit mean, eq. 64)", growth_rate_text(summary["stability"]))
        )
    rows += attitude_rows(summary.get("attitude"))
    if alone:  # no tether: none of its rows
        tether_rows = ("cut", "conductive", "current", "voltage", "tether", "growth")
        rows = [(k, v) for k, v in rows if not any(w in k for w in tether_rows)]
    ledger = summary.get("collisions")
    if ledger:
        rows.append(
            (
                "expected collisions ≥ 10 cm",
                f"{ledger['expected_collisions_10cm']:.2e} "
                f"(area-time {ledger['area_time_m2_yr']:.3g} m² yr)",
            )
        )
    if summary.get("energy_drawn_kWh", 0.0) > 0.0:
        rows.append(
            (
                "power drawn (supply)",
                f"{summary['mean_supply_power_W']:.1f} W mean, "
                f"{summary['energy_drawn_kWh']:.1f} kWh",
            )
        )
    if summary.get("energy_harvested_kWh", 0.0) > 0.0:
        rows.append(
            (
                "power harvested",
                f"{summary['mean_harvested_power_W']:.1f} W mean, "
                f"{summary['energy_harvested_kWh']:.1f} kWh",
            )
        )
    lifetime = summary.get("lifetime")
    if lifetime:
        from baretether.mission.lifetime import LIFETIME_RULES_YEARS

        for rule in LIFETIME_RULES_YEARS:
            met = lifetime[f"meets_{rule}_year_rule"]
            words = {True: "met", False: "not met"}.get(
                met, f"undecided (the run ended at {lifetime['years']:.2f} years)"
            )
            rows.append((f"{rule}-year rule (re-entry)", words))
        if "mean_altitude_reached_km" in lifetime:
            rows.append(
                (
                    "reached (mean altitude)",
                    f"{lifetime['mean_altitude_reached_km']:.1f} km, falling "
                    f"{lifetime['decay_rate_km_per_day']:.3g} km/day at the end",
                )
            )
    solar = summary.get("solar_activity") or {}
    if solar:
        rows.append(("solar activity", solar_words(solar)))
    return rows


def attitude_rows(att: dict | None) -> list[tuple[str, str]]:
    """The rigid tether's rows of the summary table (none for the vertical tether)."""
    if not att:
        return []
    rows = [
        (
            "libration (rigid tether)",
            f"max {att['max_inplane_deg']:.1f}° in-plane, "
            f"{att['max_outofplane_deg']:.1f}° out-of-plane",
        )
    ]
    if att["tumbled"]:
        rows.append(("TUMBLED", f"at day {att['tumble_time_days']:.2f} (passed the horizontal)"))
    if att["control"] != "none":
        rows.append(
            (
                f"control ({att['control']})",
                f"contactor closed {100 * att['contactor_closed_fraction']:.1f} % of the time",
            )
        )
    return rows


def growth_rate_text(stability: dict) -> str:
    """The largest |Γ| with its e-folding time, said to be an indicator (manual §0.4.5): Γ's
    sign in the history (that of ε_i³ cos i) is no damping."""
    largest = stability["max_abs_growth_rate_1_s"]
    days = stability.get("shortest_e_folding_days")
    if not days:
        return "0 1/s (no current)"
    return f"{largest:.3g} 1/s max: e-folding in {days:.3g} days (an indicator of the instability)"


UNIT_SUFFIXES: tuple[tuple[str, str], ...] = (
    ("_days", "days"), ("_km", "km"), ("_deg", "°"), ("_kg", "kg"), ("_A", "A"), ("_V", "V"),
    ("_W", "W"), ("_kWh", "kWh"), ("_s", "s"), ("_m2_yr", "m² yr"), ("_1_s", "1/s"),
    ("_m", "m"), ("_sfu", "sfu"), ("_per_day", "/day"),
)  # fmt: skip
"""Key suffixes and the units they name (the summaries' naming rule: unit in the name)."""
UNIT_SUFFIXES = tuple(sorted(UNIT_SUFFIXES, key=lambda pair: -len(pair[0])))  # "_1_s" before "_s"
UNIT_SUFFIXES += (("_cm", "cm"), ("_um", "µm"))
KEY_UNITS = {"L_over_h23": "m^(1/3)", "s_cube_root": "m^(1/3)", "mass_ratio_x_time": "days"}
"""Keys whose whole name implies their unit (the optimization's: L/h^(2/3), (L³/h²)^(1/3), and
Π·t = m_c/M_s × t_d in days, not a fraction)."""
FRACTION_WORDS = ("probability", "ratio", "fraction")
"""Keys holding a fraction, shown as a percentage."""


def words(key: str) -> str:
    """``max_current_A`` → "max current" (the unit goes to its own column)."""
    for suffix, _ in UNIT_SUFFIXES:
        if key.endswith(suffix):
            key = key.removesuffix(suffix)
            break
    return key.replace("_", " ")


def value_and_unit(key: str, value: object) -> tuple[str, str]:
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return str(value), ""
    if isinstance(value, int):
        return str(value), ""
    named = next((u for name, u in KEY_UNITS.items() if key.endswith(name)), "")
    unit = named or next((u for suf, u in UNIT_SUFFIXES if key.endswith(suf)), "")
    if not unit and any(word in key for word in FRACTION_WORDS) and isinstance(value, float):
        return f"{100 * value:.4g}", "%"
    return (f"{value:.6g}" if isinstance(value, float) else str(value)), unit


SKIPPED_KEYS = ("versions", "cases", "f_tau", "altitudes_km")
"""Summary keys not listed as quantities (versions, a scan's cases, tables)."""


def quantity_rows(summary: dict) -> list[tuple[str, str, str, str]]:
    """Every number of a summary as (quantity in words, value, unit, its key): units from the
    keys' suffixes, fractions as percentages, a percentile in its quantity's unit (``show``'s
    table and the report's)."""
    rows = []
    for key, value in summary.items():
        if key in SKIPPED_KEYS:
            continue
        if isinstance(value, dict):
            # a percentile's unit is its quantity's (deorbit_time_days_percentiles: p5 in days)
            quantity = key.removesuffix("_percentiles")
            for sub, v in value.items():
                if not isinstance(v, list | dict):
                    unit_key = quantity if quantity != key else sub
                    rows.append((f"{words(key)}: {words(sub)}", *value_and_unit(unit_key, v),
                                 f"{key}.{sub}"))  # fmt: skip
        elif not isinstance(value, list):
            rows.append((words(key), *value_and_unit(key, value), key))
    return rows
