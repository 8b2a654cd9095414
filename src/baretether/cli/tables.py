"""The tables a deorbit prints: its summary, and beside its natural decay."""

from __future__ import annotations

from pathlib import Path

from rich.markup import escape
from rich.table import Table

from baretether.cli.common import console, err, warn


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


def print_summary(label: str | None, summary: dict) -> None:
    """A deorbit's key numbers, with units (and its warnings on stderr)."""
    alone = summary.get("run") == "natural decay"
    title = label or ("natural decay (the satellite alone)" if alone else "deorbit")
    table = Table(title=title, title_justify="left", show_edge=False)
    table.add_column("quantity", style="cyan")
    table.add_column("value", justify="right")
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
        ("growth rate |Γ| (orbit mean, eq. 64)", _growth_rate_text(summary["stability"])),
    ]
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
    for row in rows:
        table.add_row(*row)
    console.print(table)
    for warning in summary.get("warnings", []):
        warn(warning)


def print_natural(summary: dict) -> None:
    """The tethered deorbit beside the satellite's natural decay: time, rules, collisions."""
    natural = summary["natural_decay"]
    table = Table(
        title="with the tether and without (natural decay)",
        title_justify="left",
        show_edge=False,
    )
    table.add_column("quantity", style="cyan")
    table.add_column("with tether", justify="right")
    table.add_column("natural decay", justify="right")

    from baretether.mission.lifetime import LIFETIME_RULES_YEARS, reached_end, years_of

    def span(days: float) -> str:
        return f"{years_of(days):.1f} years" if days > 730 else f"{days:.1f} days"

    def time_words(s: dict) -> str:
        if reached_end(s["status"]):
            return span(s["reentry_time_days"])
        run_days = s.get("run_time_days", s["deorbit_time_days"])
        reached_km = s["lifetime"].get("mean_altitude_reached_km")
        return (
            f"not within {span(run_days)} (at {reached_km:.0f} km)"
            if reached_km
            else f"> {span(run_days)}"
        )

    def target_words(s: dict) -> str:
        return span(s["deorbit_time_days"]) if s.get("reached_final_altitude", True) else "—"

    table.add_row("time to the final altitude", target_words(summary), target_words(natural))
    table.add_row("time to re-entry", time_words(summary), time_words(natural))
    for rule in LIFETIME_RULES_YEARS:
        words = [
            {True: "met", False: "not met"}.get(
                s["lifetime"][f"meets_{rule}_year_rule"], "undecided"
            )
            for s in (summary, natural)
        ]
        table.add_row(f"{rule}-year rule (re-entry)", *words)
    table.add_row(
        "area-time product",
        *(f"{s['collisions']['area_time_m2_yr']:.3g} m² yr" for s in (summary, natural)),
    )
    table.add_row(
        "expected collisions ≥ 10 cm",
        *(f"{s['collisions']['expected_collisions_10cm']:.2e}" for s in (summary, natural)),
    )
    console.print(table)
    for note in natural.get("notes", []):
        err.print(f"note: {escape(note)}", highlight=False, soft_wrap=True)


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


def _growth_rate_text(stability: dict) -> str:
    """The largest |Γ| with its e-folding time, said to be an indicator (manual §0.4.5): Γ's
    sign in the history (that of ε_i³ cos i) is no damping."""
    largest = stability["max_abs_growth_rate_1_s"]
    days = stability.get("shortest_e_folding_days")
    if not days:
        return "0 1/s (no current)"
    return f"{largest:.3g} 1/s max: e-folding in {days:.3g} days (an indicator of the instability)"
