"""Commands on run folders: ``runs``, ``show``, ``plot``, ``report``, ``export``."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table

from baretether.cli.common import DEFAULT_PROJECT, RunArg, app, console, err, fail, warn


def _run_folder(path: Path) -> Path:
    try:
        is_run = (path / "mission.toml").is_file()
    except OSError:  # a name the file system refuses (too long)
        is_run = False
    if not is_run:
        fail(f"{path} is not a baretether run folder (no mission.toml)")
    return path


DAMAGED = (ValueError, KeyError, TypeError, IndexError, ZeroDivisionError, RecursionError)
"""What reading a damaged or hand-edited run folder raises (ResultFileError, RunFolderError and
JSON errors are ValueErrors; a summary without a key, a list where a number was): one line."""


@contextmanager
def damaged_folder_guard(folder: Path | str, doing: str) -> Iterator[None]:
    """A damaged run folder ends the command with one line naming the folder (exit 2)."""
    from baretether.io.results import ResultFileError, RunFolderError

    try:
        yield
    except (ResultFileError, RunFolderError) as exc:
        fail(f"{doing} {folder}: {exc}")
    except DAMAGED as exc:
        what = f"{type(exc).__name__}: {str(exc)[:100]}" if str(exc) else type(exc).__name__
        fail(
            f"{doing} {folder}: its files are damaged or incomplete ({what}); run it again "
            "into a new folder"
        )


@app.command(short_help="List the runs of a project, one line each.")
def runs(
    project: Annotated[Path, typer.Option("--project", help="Project folder.")] = DEFAULT_PROJECT,
) -> None:
    """List the runs of a project (deorbits, optimizations, scans, Monte Carlo, compliance
    studies): what each is, its result in a few words with units, and the mission file it
    ran."""
    from baretether.io.results import ResultFileError, list_runs, read_result

    table = Table(title=str(project), title_justify="left", show_edge=False)
    table.add_column("run", no_wrap=True)
    table.add_column("what", ratio=2)
    table.add_column("result", ratio=4)
    table.add_column("mission file", ratio=2, overflow="fold")
    for folder in list_runs(project):
        mission = _mission_file(folder)
        try:
            name, s = read_result(folder)
        except ResultFileError as exc:
            missing = (
                not (folder / "summary.json").exists() and not (folder / "optimum.json").exists()
            )
            if not missing:
                warn(str(exc))
            table.add_row(folder.name, "incomplete" if missing else "unreadable", "", mission)
            continue
        try:
            what, result = _run_row(name, s)
        except DAMAGED:  # a summary.json edited or damaged: the other runs are still listed
            warn(f"{folder}/{name}: not the summary it should be (damaged?)")
            what, result = "unreadable", ""
        table.add_row(folder.name, what, result, mission)
    console.print(table)


def _mission_file(folder: Path) -> str:
    """The mission file a run was started from: the first ``.toml`` of run.log's first line
    (the command; its name only, the folder keeps a copy as mission.toml), "—" when the run
    came from the Python API or the web page."""
    try:
        with (folder / "run.log").open(encoding="utf-8", errors="replace") as log:
            first = log.readline(4096)
    except OSError:
        return "—"
    for word in first.split()[1:]:
        if word.endswith(".toml"):
            return Path(word).name
    return "—"


def _run_row(name: str, s: dict) -> tuple[str, str]:
    """(what the folder is, its result in words with units) in ``runs``, whatever its kind."""
    if name == "optimum.json":
        result = (
            f"{s.get('length_km', float('nan')):.2f} km × {s.get('width_cm', float('nan')):.2f} "
            f"cm, {s.get('deorbit_time_days', float('nan')):.0f} d (estimate), "
            f"P_cut {100 * s.get('cut_probability', float('nan')):.2f} %"
        )
        return "optimization", result
    from baretether.studies.registry import STUDIES

    if s.get("kind") in STUDIES:
        study = STUDIES[s["kind"]]
        done = f"{s.get('finished_cases', 0)} of {s.get('total_cases', 0)} {study.unit}"
        what = f"{study.short_label}, {done}" + ("" if s.get("complete") else " (incomplete)")
        return what, study.listing(s)
    result = (
        f"{s['status']}, {s['deorbit_time_days']:.1f} d, "
        f"P_cut {100 * s['cut_probability']:.2f} %, m_c/M_s {100 * s['conductive_mass_ratio']:.3f} "
        f"%, I_max {s['max_current_A']:.2f} A"
    )
    return f"deorbit ({s['integrator']})", result


@app.command(short_help="Print a run's summary as a table.")
def show(run: RunArg) -> None:
    """Print a run's summary as a table: names, values with units, fractions as percentages."""
    from baretether.io.results import ResultFileError, read_result

    folder = _run_folder(run)
    try:
        _, data = read_result(folder)
    except ResultFileError as exc:
        fail(str(exc))
    with damaged_folder_guard(folder, "show"):
        _show(folder, data)


def _show(folder: Path, data: dict) -> None:
    from baretether.studies.registry import STUDIES

    study = STUDIES.get(data.get("kind", ""))
    if study is None or study.summary_in_show:
        _show_summary(folder, data)
    if study is not None:  # then the study's own table (a scan's cases, the verdicts …)
        from baretether.cli.batch import print_batch
        from baretether.io.runs import batch_view

        print_batch(batch_view(folder))


def _show_summary(folder: Path, data: dict) -> None:
    """The summary's numbers, one row each, units in their own column."""
    from baretether.io.summary_text import quantity_rows

    table = Table(title=folder.name, title_justify="left", show_edge=False)
    table.add_column("quantity", style="cyan")
    table.add_column("value", justify="right")
    table.add_column("unit")
    for quantity, value, unit, _key in quantity_rows(data):
        table.add_row(quantity, value, unit)
    console.print(table)


@app.command(short_help="Draw the figures of runs or a batch.")
def plot(
    run: Annotated[list[Path], typer.Argument(help="One or more run folders (overlaid).")],
    type_: Annotated[
        str | None,
        typer.Option(
            "--type",
            help="elements, orbit, environment, electrical, power, mass, stability or "
            "libration (a rigid tether's; default: all the run has); a scan or Monte Carlo "
            "folder gets its own figures.",
        ),
    ] = None,
    out: Annotated[Path | None, typer.Option("--out", help="Folder for the figures.")] = None,
) -> None:
    """Draw the diagnostic figures of deorbit runs (PNG and SVG), or a batch's figures."""
    from baretether.io.plots import PLOT_TYPES

    folders = [_run_folder(p) for p in run]
    if type_ is not None and type_ not in PLOT_TYPES:
        fail(f"--type {type_!r}: must be one of {', '.join(PLOT_TYPES)}")
    with damaged_folder_guard(", ".join(map(str, folders)), "plot"):
        written = _draw_figures(folders, type_, out or folders[0])
    for path in written:
        err.print(f"wrote {path}")


def _draw_figures(folders: list[Path], kind: str | None, target: Path) -> list[Path]:
    """The figures of run folders (overlaid when several; all kinds when ``kind`` is None), or a
    batch's (histograms, the scan's curve or map), into ``target``."""
    from baretether.io.plots import plot_batch, plot_many, plot_types_of
    from baretether.io.results import read_history, read_summary
    from baretether.io.runs import batch_view

    target.mkdir(parents=True, exist_ok=True)
    from baretether.studies.registry import STUDIES

    first = read_summary(folders[0]) if (folders[0] / "summary.json").exists() else {}
    if first.get("kind") in STUDIES:
        batch = batch_view(folders[0])
        if not batch.rows:
            fail(f"{folders[0]} has no finished cases to draw (cases/ is empty or missing)")
        return plot_batch(batch.rows, batch.keys, target, batch.study)
    written: list[Path] = []
    data = []
    for folder in folders:
        if not (folder / "history.csv").exists():
            fail(
                f"{folder} has no history.csv (an optimization run? its figures are "
                "written by optimize)"
            )
        if not (folder / "summary.json").exists():
            fail(
                f"{folder} is an incomplete run: history.csv without summary.json (stopped "
                "before its results were written); run it again"
            )
        data.append((folder.name, read_history(folder), read_summary(folder)))
    suffix = "" if len(folders) == 1 else "_compare"
    kinds = (kind,) if kind is not None else plot_types_of(data[0][1], data[0][2])
    return written + plot_many(data, [(name, target / f"{name}{suffix}") for name in kinds])


@app.command(short_help="Write a run's report.html (one page).")
def report(run: RunArg) -> None:
    """Write report.html: inputs, key numbers and all figures, in one self-contained page."""
    from baretether.io.report import write_report

    folder = _run_folder(run)
    with damaged_folder_guard(folder, "report"):  # no summary, or a damaged one: one line
        path = write_report(folder)
    err.print(f"wrote {path}")


@app.command(short_help="Write a run for other tools (BETsMA, OEM).")
def export(
    run: RunArg,
    format_: Annotated[
        str,
        typer.Option(
            "--format",
            help="betsma: F_Orbit_0000.dat, BETsMA's text layout (manual §0.6.2.2); oem: the "
            "trajectory as a CCSDS OEM (KVN), for a DROMO run.",
        ),
    ] = "betsma",
    force: Annotated[
        bool, typer.Option("--force", help="Replace an export the folder already holds.")
    ] = False,
) -> None:
    """Write a deorbit run for other tools: BETsMA's text layout, or a CCSDS OEM."""
    from baretether._fs import write_text_atomic

    folder = _run_folder(run)
    if format_ not in ("betsma", "oem"):
        fail(f"--format {format_!r}: must be betsma or oem")
    if not (folder / "history.csv").exists():
        fail(f"{folder} has no deorbit history to export")
    target = folder / (f"{folder.name}.oem" if format_ == "oem" else "F_Orbit_0000.dat")
    if (target.exists() or target.is_symlink()) and not force:
        fail(f"{target} exists (an earlier export); give --force to replace it")
    with damaged_folder_guard(folder, "export"):
        if format_ == "oem":
            from baretether.io.oem import NotATrajectoryError, oem_text

            try:
                text = oem_text(folder)
            except NotATrajectoryError as exc:
                fail(str(exc))
        else:
            from baretether.io.export import betsma_export

            text = betsma_export(folder)
    path = write_text_atomic(target, text)
    err.print(f"wrote {path}")
