"""The tables a deorbit prints: its summary, and beside its natural decay."""

from __future__ import annotations

from rich.markup import escape
from rich.table import Table

from baretether.cli.common import console, err, warn
from baretether.io.summary_text import deorbit_rows


def print_summary(label: str | None, summary: dict) -> None:
    """A deorbit's key numbers, with units (and its warnings on stderr)."""
    alone = summary.get("run") == "natural decay"
    title = label or ("natural decay (the satellite alone)" if alone else "deorbit")
    table = Table(title=title, title_justify="left", show_edge=False)
    table.add_column("quantity", style="cyan")
    table.add_column("value", justify="right")
    for row in deorbit_rows(summary):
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
