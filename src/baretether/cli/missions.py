"""Commands on mission files: ``example`` and ``validate``."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer
from rich.markup import escape
from rich.table import Table

from baretether.cli.common import (
    MissionArg,
    SetOption,
    app,
    console,
    err,
    fail,
    read_mission,
    warn,
)
from baretether.examples import EXAMPLES, example_text

if TYPE_CHECKING:
    from baretether.config import Mission
    from baretether.studies.drag_fit import DragFit


@app.command(short_help="Write a bundled example mission file.")
def example(
    name: Annotated[str, typer.Argument(help=f"Which example: {', '.join(EXAMPLES)}.")] = (
        "betsma_manual"
    ),
    output: Annotated[
        Path | None, typer.Option("--output", "-o", help="Write to this file instead of stdout.")
    ] = None,
) -> None:
    """Write a bundled example mission file (to stdout, or to a file)."""
    if name not in EXAMPLES:
        fail(f"example {name!r} does not exist; choose one of: {', '.join(EXAMPLES)}")
    text = example_text(name)
    if output is None:
        sys.stdout.write(text)
        return
    if output.exists():
        fail(f"{output} exists already; choose another name or remove it")
    from baretether._fs import write_text_atomic

    write_text_atomic(output, text)
    err.print(f"wrote {output}")


@app.command(short_help="Check a mission file, print it resolved.")
def validate(
    mission_file: MissionArg,
    set_: SetOption = None,
    toml: Annotated[
        bool, typer.Option("--toml", help="Print the resolved mission as TOML instead.")
    ] = False,
) -> None:
    """Check a mission file and print it resolved, with units and defaults filled in."""
    from baretether.config import Mission, mission_to_toml

    mission = read_mission(mission_file, set_)
    if toml:
        sys.stdout.write(mission_to_toml(mission))
        return
    console.print(f"[bold]{escape(str(mission_file))}[/]: valid", soft_wrap=True)
    if (problem := mission.tape_mass_problem()) is not None:
        warn(f"{problem}: only its natural decay can be run")
    if mission.tether is None:
        console.print(escape("no [tether]: the satellite alone (deorbit runs its natural decay)"))
    for section_name in Mission.model_fields:
        if getattr(mission, section_name) is not None:
            console.print(_section_table(mission, section_name))
    console.print(_derived_table(mission))


# Values that a missing key stands for, shown instead of an empty cell.
_IMPLIED: dict[tuple[str, str], Any] = {
    ("satellite", "frontal_area_m2"): lambda m: f"{m.satellite.area_m2:g}",
    ("tether", "density_kg_m3"): lambda m: f"{m.tether.conductor.density_kg_m3:g}",
    ("tether", "conductivity_S_m"): lambda m: f"{m.tether.conductor.conductivity_S_m:g}",
    ("tether", "inert_width_cm"): lambda m: f"{m.tether.inert_width_m * 1e2:g}",
    ("tether", "inert_thickness_um"): lambda m: f"{m.tether.inert_thickness_m * 1e6:g}",
    ("orbit", "eccentricity"): lambda m: f"{m.orbit.e:g}",
    ("models", "solar_activity"): lambda m: "record" if m.models.uses_record else "—",
    ("models", "f107"): lambda m: (
        "from the record" if m.models.uses_record else f"{m.models.solar.f107:g}"
    ),
    ("models", "f107a"): lambda m: (
        "from the record" if m.models.uses_record else f"{m.models.solar.f107a:g}"
    ),
    ("models", "ap"): lambda m: (
        "from the record" if m.models.uses_record else f"{m.models.solar.ap:g}"
    ),
    ("models", "space_weather_file"): lambda m: (
        "shipped CelesTrak SW-All.txt (2025-07-21)" if m.models.uses_record else "—"
    ),
}


def _section_table(mission: Mission, name: str) -> Table:
    from pydantic import BaseModel

    section: BaseModel = getattr(mission, name)
    title = escape(f"[{name}]")
    table = Table(title=title, title_justify="left", show_edge=False, pad_edge=False)
    table.add_column("key", style="cyan")
    table.add_column("value", justify="right")
    table.add_column("unit")
    table.add_column("", style="dim")
    for key, info in type(section).model_fields.items():
        value: Any = getattr(section, key)
        extra = info.json_schema_extra if isinstance(info.json_schema_extra, dict) else {}
        if isinstance(value, BaseModel):
            value = ", ".join(f"{k} = {v:g}" for k, v in value.model_dump().items())
        elif value is None:
            implied = _IMPLIED.get((name, key))
            value = implied(mission) if implied is not None else "—"
        note = "" if key in section.model_fields_set else "default"
        if (name, key) in _BY_INTEGRATOR:  # filled in by the integrator: default when equal
            note = "default" if value == _BY_INTEGRATOR[name, key](mission) else ""
        unit = _UNITS[name, key](mission) if (name, key) in _UNITS else extra.get("unit", "")
        table.add_row(key, str(value), str(unit), note)
    return table


# Units and defaults that depend on the integrator (numerics.step is Δσ or Δt).
_UNITS: dict[tuple[str, str], Any] = {
    ("numerics", "step"): lambda m: "rad (Δσ)" if m.numerics.integrator == "dromo" else "s",
}
_BY_INTEGRATOR: dict[tuple[str, str], Any] = {
    ("numerics", "step"): lambda m: _integrator_defaults(m)[0],
    ("numerics", "save_every"): lambda m: _integrator_defaults(m)[1],
}


def _integrator_defaults(mission: Mission) -> tuple[float, int]:
    from baretether.config.numerics import DEFAULT_SAVE_EVERY, DEFAULT_STEP

    integrator = mission.numerics.integrator
    return DEFAULT_STEP[integrator], DEFAULT_SAVE_EVERY[integrator]


def _derived_table(mission: Mission) -> Table:
    t, o = mission.tether, mission.orbit
    rows = [
        ("semi-major axis", f"{o.semi_major_axis_m / 1e3:.2f}", "km"),
        ("initial perigee altitude", f"{o.perigee_altitude_km:.2f}", "km"),
    ]
    if t is not None:  # a satellite-only mission has no tape to weigh or deploy
        rows[:0] = [
            ("conductive tape mass m_c", f"{t.conductive_mass_kg:.3f}", "kg"),
            ("m_c / M_S", f"{100 * t.conductive_mass_kg / mission.satellite.mass_kg:.3f}", "%"),
            ("inert tether length", f"{t.inert_length_m / 1e3:.3f}", "km"),
        ]
        rows.append(
            ("deployment", "upward (prograde)" if o.prograde else "downward (retrograde)", "")
        )
    table = Table(title="derived", title_justify="left", show_edge=False, pad_edge=False)
    table.add_column("quantity", style="cyan")
    table.add_column("value", justify="right")
    table.add_column("unit")
    for row in rows:
        table.add_row(*row)
    return table


@app.command("fit-drag", short_help="Fit C_D·A/M to a satellite's element sets.")
def fit_drag_command(
    history_file: Annotated[
        Path, typer.Argument(help="Element sets of one object: TLEs, or OMM (CSV, JSON, XML).")
    ],
    norad: Annotated[
        int | None, typer.Option("--norad", help="The object, when the file holds several.")
    ] = None,
    mass_kg: Annotated[
        float | None,
        typer.Option("--mass-kg", help="Satellite mass for the area (default 500 kg).", min=1e-3),
    ] = None,
    mission: Annotated[
        Path | None,
        typer.Option("--mission", help="A mission whose models (solar indices...) the fit uses."),
    ] = None,
    plot: Annotated[
        Path | None,
        typer.Option(
            "--plot",
            help="Also draw the history's mean altitude against the fitted decay (a PNG file).",
        ),
    ] = None,
    write_mission: Annotated[
        Path | None,
        typer.Option(
            "--write-mission",
            help="Also write the prediction as a satellite-only mission file (the last set's "
            "state, the fitted area and its σ): `baretether deorbit FILE` runs that natural "
            "decay with its re-entry window.",
        ),
    ] = None,
) -> None:
    """Fit the satellite's ballistic coefficient C_D·A/M to its whole element-set history (the
    averaged model's natural decay reproducing every arc's decay of the mean semi-major axis),
    name the sets left out, predict the natural re-entry from the last set with its 90 %
    window, and print a [satellite] snippet."""
    from rich.status import Status

    from baretether import api

    try:
        with Status("fitting the drag area (a natural decay per arc and trial)…", console=err):
            fit = api.fit_drag(history_file, norad, mission, mass_kg)
    except ValueError as exc:
        fail(str(exc))
    print_drag_fit(fit)
    if plot is not None:
        from baretether.io.plots import plot_drag_fit

        try:
            plot_drag_fit(fit, plot)
        except OSError as exc:
            fail(f"--plot {plot}: {exc.strerror or exc}")
        err.print(f"figure: {escape(str(plot))}")
    if write_mission is not None:
        from baretether._fs import write_text_atomic

        try:
            write_text_atomic(write_mission, fit.natural_mission_toml)
        except OSError as exc:
            fail(f"--write-mission {write_mission}: {exc.strerror or exc}")
        err.print(f"mission: {escape(str(write_mission))} (baretether deorbit runs its decay)")
    # plain text, never wrapped: the snippet is pasted into a mission file (valid TOML)
    sys.stdout.write(fit.snippet())


def print_drag_fit(fit: DragFit) -> None:
    """The fit's table: the coefficient with its 90 % interval, the law, the arcs' scatter, the
    sets left out, the predicted natural re-entry."""
    d = fit.as_dict()
    table = Table(title=f"drag fit: object {fit.catalogue_number}", title_justify="left",
                  show_edge=False)  # fmt: skip
    table.add_column("quantity", style="cyan")
    table.add_column("value", justify="right")
    table.add_row(
        "element sets", f"{fit.epochs} ({d['first_epoch'][:10]} → {d['last_epoch'][:10]})"
    )
    lo, hi = d["ballistic_coefficient_interval_m2_kg"]
    table.add_row(
        "C_D·A/M for the prediction",
        f"{fit.ballistic_coefficient_m2_kg:.4g} m²/kg (90 %: {lo:.4g}–{hi:.4g})",
    )
    values = fit.pair_coefficients_m2_kg
    table.add_row(
        "C_D·A/M of each arc", f"{min(values):.4g}–{max(values):.4g} m²/kg ({len(values)} arcs)"
    )
    table.add_row("arc-to-arc scatter s (ln B)", f"{fit.arc_sigma:.3f}")
    if fit.solar_exponent:
        table.add_row(
            "solar response β (d ln B / d ln F̄10.7)",
            f"{fit.solar_exponent:+.2f} ± {fit.solar_exponent_sigma:.2f}",
        )
    else:
        from baretether.studies.drag_law import POPULATION_SOLAR_EXPONENT as BETA
        from baretether.studies.drag_law import POPULATION_SOLAR_SIGMA as BETA_SIGMA

        table.add_row(
            "solar response β (d ln B / d ln F̄10.7)",
            f"{BETA:+.2f} ± {BETA_SIGMA:.2f}, the population's (the arcs span too little "
            "activity to fit the object's own)",
        )
    for when in fit.change_epochs:
        table.add_row("change of area from", when[:10])
    table.add_row(
        f"area at C_D = {fit.drag_coefficient:g}, {fit.mass_kg:g} kg",
        f"{fit.area_m2:.4g} m² (σ of ln A {fit.area_sigma:.3f})",
    )
    p = fit.predicted_reentry
    if p.get("reentry_time_days") is not None:
        text = p.get("reentry_date_window") or p["reentry_date"][:10]
        table.add_row("natural re-entry from the last set", text)
    elif p:
        table.add_row("natural re-entry from the last set", "beyond 25 years")
    console.print(table)
    for note in fit.outliers:
        warn(f"element set left out: {note}")
