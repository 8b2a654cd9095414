"""The batch commands: ``scan`` and ``montecarlo`` (and ``deorbit --scan``), thin shells over
:func:`baretether.api.scan` and :func:`baretether.api.montecarlo`: one folder layout
(:mod:`baretether.io.runs`), one table of cases."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any

import typer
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
    cache_messages,
    console,
    err,
    fail,
    read_mission,
)
from baretether.errors import MissionError

MAX_TABLE_ROWS = 40
"""Cases printed in a scan's table (all are in cases.csv)."""


def _executor(
    workers: int, scheduler: str | None, dask_local: int | None
) -> tuple[Any, Callable[[], None]]:
    """(executor, closer): a process pool, a Dask cluster's executor, or None (one process)."""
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

        def close() -> None:
            client.close()
            cluster.close()

        return client.get_executor(), close
    if workers <= 1:
        return None, lambda: None
    from concurrent.futures import ProcessPoolExecutor

    pool = ProcessPoolExecutor(max_workers=workers)
    return pool, lambda: pool.shutdown(cancel_futures=True)


def run_batch(
    kind: str,
    mission_file: Path,
    set_: list[str] | None,
    params: list[str] | None = None,
    samples: int = 0,
    out: Path | None = None,
    project: Path = DEFAULT_PROJECT,
    workers: int = 1,
    scheduler: str | None = None,
    dask_local: int | None = None,
    resume: bool = False,
    deadline_years: float | None = None,
    histories: bool = False,
) -> None:
    """Run a scan (``params``) or a Monte Carlo (``samples``) with a bar of cases, print its
    table, exit 130 if interrupted."""
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    from baretether import api

    mission = read_mission(mission_file, set_)
    command = f"{kind} {mission_file} " + " ".join([*(set_ or []), *(params or [])])
    executor, close = _executor(workers, scheduler, dask_local)
    columns = (
        TextColumn(kind),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
    )
    try:
        with Progress(*columns, console=err, transient=True) as bar, cache_messages(bar.console):
            task = bar.add_task(kind, total=None)
            options: dict[str, Any] = dict(
                out=out,
                project=project,
                executor=executor,
                resume=resume,
                deadline_years=deadline_years,
                histories=histories,
                progress=lambda done, total: bar.update(task, completed=done, total=total),
                command=command.strip(),
            )
            if kind == "scan":
                run = api.scan(mission, params or [], **options)  # --set is in the mission
            else:
                run = api.montecarlo(mission, samples, **options)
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
    """A scan's table of cases (inputs and numbers, with units), or a Monte Carlo's
    statistics."""
    title = f"{run.kind}: {len(run.rows)} of {run.total_cases} cases"
    table = Table(title=title, title_justify="left", show_edge=False)
    if run.kind == "scan":
        columns = [
            ("deorbit [days]", lambda r: f"{r['deorbit_time_days']:.1f}"),
            ("N_c [%]", lambda r: f"{100 * r['cut_probability']:.2f}"),
            ("m_c/M_s [%]", lambda r: f"{100 * r['conductive_mass_ratio']:.3f}"),
            ("m_T/M_s [%]", lambda r: f"{100 * r['tether_system_mass_ratio']:.2f}"),
            ("I_max [A]", lambda r: f"{r['max_current_A']:.2f}"),
            ("V_max [V]", lambda r: f"{r['max_voltage_V']:.0f}"),
            ("status", lambda r: str(r["status"])),
        ]
        table.add_column("case", justify="right")
        for key in run.keys:
            table.add_column(key, style="cyan", justify="right")
        for name, _ in columns:
            table.add_column(name, justify="right")
        for row in run.rows[:MAX_TABLE_ROWS]:
            inputs = [f"{row[k]:g}" if isinstance(row[k], float) else str(row[k]) for k in run.keys]
            table.add_row(str(row["case"]), *inputs, *(f(row) for _, f in columns))
        if len(run.rows) > MAX_TABLE_ROWS:
            table.caption = f"first {MAX_TABLE_ROWS} cases; all are in {run.folder / 'cases.csv'}"
        console.print(table)
        return
    s = run.summary
    table.add_column("quantity", style="cyan")
    table.add_column("value", justify="right")
    if s.get("cases"):
        t = s["deorbit_time_days_percentiles"]
        nc = s["cut_probability_percentiles"]
        table.add_row(
            "deorbit time, median (5–95 %)", f"{t['p50']:.1f} ({t['p5']:.1f}–{t['p95']:.1f}) days"
        )
        table.add_row(
            "cut probability, median (5–95 %)",
            f"{100 * nc['p50']:.2f} ({100 * nc['p5']:.2f}–{100 * nc['p95']:.2f}) %",
        )
        table.add_row("mean survival probability", f"{100 * s['mean_survival_probability']:.2f} %")
        table.add_row(
            "reaching the final altitude", f"{100 * s['fraction_reaching_final_altitude']:.1f} %"
        )
        for key, value in s.items():
            if key.startswith("probability_deorbit_within_"):
                years = key.removeprefix("probability_deorbit_within_").replace("_", " ")
                table.add_row(f"deorbit within {years}", f"{100 * value:.1f} %")
    console.print(table)


@app.command("scan")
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
        "scan", mission_file, set_, param, 0, out, project, workers, scheduler, dask_local,
        resume, deadline_years, histories,
    )  # fmt: skip


@app.command("montecarlo")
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
        "mc", mission_file, set_, None, samples, out, project, workers, scheduler, dask_local,
        resume, deadline_years, histories,
    )  # fmt: skip
