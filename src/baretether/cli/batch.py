"""The batch commands: ``scan``, ``montecarlo`` and ``compliance`` (and ``deorbit --scan``),
thin shells over :func:`baretether.api.scan`, :func:`baretether.api.montecarlo` and
:func:`baretether.api.compliance`: one folder layout (:mod:`baretether.io.runs`), one table of
cases."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.markup import escape
from rich.table import Table

from baretether.cli.common import (
    CPU_COUNT,
    DEFAULT_PROJECT,
    DaskLocalOption,
    DeadlineOption,
    HistoriesOption,
    MissionArg,
    ProjectOption,
    ResumeOption,
    SchedulerOption,
    SetOption,
    WorkersOption,
    app,
    console,
    count_bar_columns,
    err,
    fail,
    read_mission,
    stage_printer,
)
from baretether.errors import MissionError


def batch_executor(
    workers: int, scheduler: str | None, dask_local: int | None
) -> tuple[Any, Callable[[], None]]:
    """(executor, closer): a Dask cluster's executor (its LocalCluster's workers end with this
    process: :mod:`baretether.dask_watch`), or None: the API starts the local process pool of
    ``workers`` itself, capped to the cases (:func:`baretether.pools.capped_workers`), and
    its workers end with this process too."""
    if scheduler or dask_local:
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            fail("Dask is not installed: pip install 'baretether[dask]'")
        if scheduler:
            client = Client(scheduler)
            return client.get_executor(), client.close
        cluster = LocalCluster(
            n_workers=dask_local,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
        )
        client = Client(cluster)
        from baretether.dask_watch import register_parent_watch

        register_parent_watch(client)

        def close() -> None:
            client.close()
            cluster.close()

        return client.get_executor(), close
    return None, lambda: None


def run_batch(
    kind: str,
    mission_file: Path,
    set_: list[str] | None,
    request: Any,
    out: Path | None = None,
    project: Path = DEFAULT_PROJECT,
    workers: int = 1,
    scheduler: str | None = None,
    dask_local: int | None = None,
    resume: bool = False,
    deadline_years: float | None = None,
    histories: bool = False,
) -> None:
    """Run the study ``kind`` (its ``request``: a scan's ranges, a sample count) with a bar of
    cases, print its table, exit 130 if interrupted."""
    from rich.progress import Progress

    from baretether import api
    from baretether.studies.registry import study_of

    mission = read_mission(mission_file, set_)
    ranges = request if isinstance(request, list) else []
    command = f"{kind} {mission_file} " + " ".join([*(set_ or []), *ranges])
    executor, close = batch_executor(workers, scheduler, dask_local)
    label = study_of(kind).label
    try:
        with Progress(*count_bar_columns(label), console=err, transient=True) as bar:
            task = bar.add_task(kind, total=None)
            options: dict[str, Any] = dict(
                out=out,
                project=project,
                workers=workers,
                executor=executor,
                resume=resume,
                deadline_years=deadline_years,
                histories=histories,
                progress=lambda done, total: bar.update(task, completed=done, total=total),
                command=command.strip(),
                stages=stage_printer(bar.console),
            )
            run = api.run_study(kind, mission, request, **options)  # --set is in the mission
    except (MissionError, ValueError) as exc:  # RunFolderError is a ValueError
        fail(f"{mission_file}: {exc}" if isinstance(exc, MissionError) else str(exc))
    except OSError as exc:
        fail(f"--project {project} / --out: cannot write the batch folder ({exc.strerror})")
    finally:
        close()
    print_batch(run)
    err.print(
        f"folder: {run.folder}" + (" (interrupted: rerun with --resume)" if run.interrupted else "")
    )
    if run.interrupted:
        raise typer.Exit(code=130)


def print_batch(run: Any) -> None:
    """A study's table (:attr:`baretether.studies.study.Study.table`): a scan's cases (inputs
    and numbers, with units), a Monte Carlo's statistics, a compliance study's verdicts beside
    the natural decay; then the study's notes."""
    spec = run.study.table(run.summary, run.rows, run.keys)
    table = Table(title=spec.title, title_justify="left", show_edge=False, caption=spec.caption)
    if spec.wide:
        # fits 80 columns: headers on two lines (a key's name, then its unit), padding
        # collapsed; a narrower terminal wraps the cells (fold) rather than cutting them
        table.padding, table.collapse_padding = (0, 1), True
    for k, (header, justify) in enumerate(spec.columns):
        named = 0 < k <= len(run.keys) if spec.wide else k == 0  # the inputs, the quantities
        table.add_column(
            escape(header), style="cyan" if named else None, justify=justify, overflow="fold"
        )
    for cells in spec.rows:
        table.add_row(*(escape(c) for c in cells))
    console.print(table)
    for note in spec.notes:
        err.print(f"note: {escape(note)}")


@app.command("compliance", short_help="Will it re-enter within 5 and 25 years? (a study)")
def compliance_command(
    mission_file: MissionArg,
    samples: Annotated[
        str,
        typer.Option(
            "--samples",
            help="Number of samples, or 'auto': batches of 20 until both rules are decided "
            "(at most 2000; the error spent over the looks).",
        ),
    ] = "200",
    set_: SetOption = None,
    out: Annotated[Path | None, typer.Option("--out", help="Compliance folder.")] = None,
    project: ProjectOption = DEFAULT_PROJECT,
    workers: WorkersOption = CPU_COUNT,
    scheduler: SchedulerOption = None,
    dask_local: DaskLocalOption = None,
    resume: ResumeOption = False,
    histories: HistoriesOption = False,
) -> None:
    """Will the satellite re-enter within 5 and 25 years, and how sure is that? A Monte Carlo
    over the mission's [uncertainty], the future solar cycles and the tape's cuts, beside the
    satellite's natural decay (a cmp_NNNN folder)."""
    request: int | str = samples.strip().lower()
    if request != "auto":
        try:
            request = int(str(request))
        except ValueError:
            fail(f"--samples {samples!r}: a whole number from 1 to 100000, or 'auto'")
    run_batch(
        "cmp", mission_file, set_, request, out, project, workers, scheduler, dask_local,
        resume, None, histories,
    )  # fmt: skip


@app.command("scan", short_help="Deorbit a grid over one or two mission keys.")
def scan_command(
    mission_file: MissionArg,
    param: Annotated[list[str], typer.Option("--param", help="KEY=START:STOP:STEP (1 or 2).")],
    set_: SetOption = None,
    out: Annotated[Path | None, typer.Option("--out", help="Scan folder.")] = None,
    project: ProjectOption = DEFAULT_PROJECT,
    workers: WorkersOption = CPU_COUNT,
    scheduler: SchedulerOption = None,
    dask_local: DaskLocalOption = None,
    resume: ResumeOption = False,
    deadline_years: DeadlineOption = None,
    histories: HistoriesOption = False,
) -> None:
    """One- or two-parameter deorbit scan over any mission keys (a table of cases)."""
    if not 1 <= len(param) <= 2:
        fail(f"--param given {len(param)} times: one or two parameters")
    run_batch(
        "scan", mission_file, set_, list(param), out, project, workers, scheduler, dask_local,
        resume, deadline_years, histories,
    )  # fmt: skip


@app.command("montecarlo", short_help="Deorbit samples of the mission's [uncertainty].")
def montecarlo_command(
    mission_file: MissionArg,
    samples: Annotated[
        int, typer.Option("--samples", help="Number of cases.", min=1, max=100000)
    ] = 100,
    set_: SetOption = None,
    out: Annotated[Path | None, typer.Option("--out", help="Monte Carlo folder.")] = None,
    project: ProjectOption = DEFAULT_PROJECT,
    workers: WorkersOption = CPU_COUNT,
    scheduler: SchedulerOption = None,
    dask_local: DaskLocalOption = None,
    resume: ResumeOption = False,
    deadline_years: DeadlineOption = None,
    histories: HistoriesOption = False,
) -> None:
    """Monte Carlo deorbits over the mission's [uncertainty] distributions (fixed seed)."""
    run_batch(
        "mc", mission_file, set_, samples, out, project, workers, scheduler, dask_local,
        resume, deadline_years, histories,
    )  # fmt: skip
