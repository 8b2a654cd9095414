"""What every command shares: the typer app, the consoles, the option declarations, reading a
mission, user errors (one line, exit code 2) and the cache-building messages."""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer
from rich.console import Console
from rich.markup import escape

from baretether.errors import MissionError
from baretether.io import DEFAULT_PROJECT

if TYPE_CHECKING:
    from baretether.config import Mission

app = typer.Typer(
    name="baretether",
    help="Mission analysis for de-orbiting satellites with bare electrodynamic tape tethers.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,  # help texts are plain: "[uncertainty]" is a section, not markup
)
# emoji off: ":100:" in a path or a grid is the user's text, not an emoji (issue 42, item 5)
console = Console(emoji=False)
err = Console(stderr=True, emoji=False)

SetOption = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        help="Override a mission value, e.g. --set tether.length_km=3 (repeatable).",
        metavar="SECTION.KEY=VALUE",
    ),
]
MissionArg = Annotated[Path, typer.Argument(help="Mission file (TOML).", show_default=False)]
RunArg = Annotated[Path, typer.Argument(help="A run folder (e.g. baretether-runs/run_0001).")]
ProjectOption = Annotated[
    Path, typer.Option("--project", help="Project folder holding numbered runs.")
]
OutOption = Annotated[
    Path | None, typer.Option("--out", help="Run folder (default: the next in --project).")
]
ForceOption = Annotated[
    bool, typer.Option("--force", help="Write into an existing non-empty --out folder.")
]
CPU_COUNT = os.cpu_count() or 1
WorkersOption = Annotated[int, typer.Option("--workers", help="Local worker processes.", min=1)]
SchedulerOption = Annotated[
    str | None, typer.Option("--scheduler", help="Dask scheduler, tcp://host:port.")
]
DaskLocalOption = Annotated[
    int | None, typer.Option("--dask-local", min=1, help="Start a Dask LocalCluster of N.")
]
ResumeOption = Annotated[bool, typer.Option("--resume", help="Continue an interrupted run.")]
DeadlineOption = Annotated[
    float | None,
    typer.Option("--deadline-years", min=0.0, help="Deadline for the compliance verdict."),
]
HistoriesOption = Annotated[
    bool,
    typer.Option("--histories", help="Also keep each case's history (cases/case_NNNN.csv)."),
]

__all__ = ["DEFAULT_PROJECT"]


def read_mission(path: Path, overrides: list[str] | None) -> Mission:
    """Load a mission for a command (:func:`baretether.api.load_mission`: its drag area fitted
    to a drag history file); a user error ends the command with exit code 2."""
    from rich.status import Status

    from baretether.api import load_mission
    from baretether.config import load_mission as load_file

    try:
        mission = load_file(path, overrides or ())
        s = mission.satellite
        if s.drag_history_file is None or s.frontal_area_m2 is not None:
            return mission
        # the fit runs a natural decay per arc and trial: seconds to a minute, not silent
        with Status(f"fitting the drag area to {Path(s.drag_history_file).name}…", console=err):
            return load_mission(mission)
    except MissionError as exc:
        fail(str(exc))
        raise  # unreachable: fail() exits


@contextmanager
def refused_as_exit() -> Iterator[None]:
    """A mission refused where its run starts (a check that needs the run, e.g. a tape heavier
    than its satellite on a tethered run) ends the command as a refused input: exit code 2."""
    try:
        yield
    except MissionError as exc:
        fail(str(exc))


def fail(message: str) -> None:
    """Print a user error (no traceback) and exit with code 2."""
    err.print(f"[bold red]error:[/] {escape(message)}", highlight=False, soft_wrap=True)
    raise typer.Exit(code=2)


def warn(message: str) -> None:
    err.print(f"[yellow]warning:[/] {escape(message)}", highlight=False, soft_wrap=True)


def output_folder(out: Path | None, force: bool, project: Path, prefix: str) -> Path:
    """``--out`` if given (never overwriting a run unless --force), else the next numbered
    folder of the project."""
    from baretether.io import results

    try:
        if out is not None:
            return results.chosen_run_folder(out, force)
        return results.new_run_folder(project, prefix)
    except results.RunFolderError as exc:
        fail(str(exc))
    except OSError as exc:
        fail(f"--project {project}: cannot create a run folder there ({exc.strerror})")
    raise AssertionError("unreachable")


def stage_printer(printer: Any = None) -> Callable[[str], None]:
    """The API's ``stages`` callback (baretether.api.Stages) for the CLI: each one-off step's
    name ("building the ionosphere tables ...") printed through ``printer`` (a progress bar's
    console, so the bar is not torn) or stderr."""

    def report(message: str) -> None:
        (printer or err).print(escape(message), highlight=False)

    return report


def count_bar_columns(description: str = "{task.description}") -> tuple[Any, ...]:
    """rich columns of a bar over counted items (cases, combinations, deorbits): the
    ``description``, the bar, the percentage, done/total, elapsed time and ETA."""
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        TaskProgressColumn,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    return (
        TextColumn(description),
        BarColumn(),
        TaskProgressColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
    )
