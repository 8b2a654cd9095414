"""The ``baretether`` command line (typer + rich).

User errors (a bad mission file, a bad ``--set``) print one short message and exit with code 2;
anything else that goes wrong is a bug and keeps its traceback.
"""

from __future__ import annotations

import sys
from importlib import resources
from pathlib import Path
from typing import Annotated, Any

import typer
from pydantic import BaseModel
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from baretether import __version__
from baretether.config import Mission, load_mission, mission_to_toml
from baretether.errors import MissionError

app = typer.Typer(
    name="baretether",
    help="Mission analysis for de-orbiting satellites with bare electrodynamic tape tethers.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
out = Console()
err = Console(stderr=True)

EXAMPLES = ("betsma_manual", "cryosat")

SetOption = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        help="Override a mission value, e.g. --set tether.length_km=3 (repeatable).",
        metavar="SECTION.KEY=VALUE",
    ),
]
MissionArg = Annotated[Path, typer.Argument(help="Mission file (TOML).", show_default=False)]


def read_mission(path: Path, overrides: list[str] | None) -> Mission:
    """Load a mission for a command; a user error ends the command with exit code 2."""
    try:
        return load_mission(path, overrides or ())
    except MissionError as exc:
        fail(str(exc))
        raise  # unreachable: fail() exits


def fail(message: str) -> None:
    """Print a user error (no traceback) and exit with code 2."""
    err.print(f"[bold red]error:[/] {message}", highlight=False, markup=True, soft_wrap=True)
    raise typer.Exit(code=2)


def example_text(name: str) -> str:
    """The text of a bundled example mission file."""
    return resources.files("baretether.examples").joinpath(f"{name}.toml").read_text("utf-8")


@app.callback()
def _root(
    version: Annotated[
        bool, typer.Option("--version", help="Print the version and exit.", is_eager=True)
    ] = False,
) -> None:
    if version:
        out.print(f"baretether {__version__}")
        raise typer.Exit()


@app.command()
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
    from baretether.io.atomic import write_text_atomic

    write_text_atomic(output, text)
    err.print(f"wrote {output}")


@app.command()
def validate(
    mission_file: MissionArg,
    set_: SetOption = None,
    toml: Annotated[
        bool, typer.Option("--toml", help="Print the resolved mission as TOML instead.")
    ] = False,
) -> None:
    """Check a mission file and print it resolved, with units and defaults filled in."""
    mission = read_mission(mission_file, set_)
    if toml:
        sys.stdout.write(mission_to_toml(mission))
        return
    out.print(f"[bold]{mission_file}[/]: valid")
    for section_name in Mission.model_fields:
        out.print(_section_table(mission, section_name))
    out.print(_derived_table(mission))


# Values that a missing key stands for, shown instead of an empty cell.
_IMPLIED: dict[tuple[str, str], Any] = {
    ("satellite", "frontal_area_m2"): lambda m: f"{m.satellite.area_m2:g}",
    ("tether", "density_kg_m3"): lambda m: f"{m.tether.conductor.density_kg_m3:g}",
    ("tether", "conductivity_S_m"): lambda m: f"{m.tether.conductor.conductivity_S_m:g}",
    ("tether", "inert_width_cm"): lambda m: f"{m.tether.inert_width_m * 1e2:g}",
    ("tether", "inert_thickness_um"): lambda m: f"{m.tether.inert_thickness_m * 1e6:g}",
    ("orbit", "eccentricity"): lambda m: f"{m.orbit.e:g}",
    ("models", "solar_activity"): lambda m: "mean" if m.models.f107 is None else "—",
    ("models", "f107"): lambda m: f"{m.models.solar.f107:g}",
    ("models", "f107a"): lambda m: f"{m.models.solar.f107a:g}",
    ("models", "ap"): lambda m: f"{m.models.solar.ap:g}",
}


def _section_table(mission: Mission, name: str) -> Table:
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
        table.add_row(key, str(value), str(extra.get("unit", "")), note)
    return table


def _derived_table(mission: Mission) -> Table:
    t, o = mission.tether, mission.orbit
    rows = [
        ("conductive tape mass m_c", f"{t.conductive_mass_kg:.3f}", "kg"),
        ("m_c / M_S", f"{100 * t.conductive_mass_kg / mission.satellite.mass_kg:.3f}", "%"),
        ("inert tether length", f"{t.inert_length_m / 1e3:.3f}", "km"),
        ("semi-major axis", f"{o.semi_major_axis_m / 1e3:.2f}", "km"),
        ("initial perigee altitude", f"{o.perigee_altitude_km:.2f}", "km"),
        ("deployment", "upward (prograde)" if o.prograde else "downward (retrograde)", ""),
    ]
    table = Table(title="derived", title_justify="left", show_edge=False, pad_edge=False)
    table.add_column("quantity", style="cyan")
    table.add_column("value", justify="right")
    table.add_column("unit")
    for row in rows:
        table.add_row(*row)
    return table


def main() -> None:
    """Console-script entry point."""
    app()


if __name__ == "__main__":  # pragma: no cover
    main()
