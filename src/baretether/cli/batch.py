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

BATCH_WORDS = {"scan": "scan", "mc": "Monte Carlo", "cmp": "compliance study"}
MAX_TABLE_ROWS = 40
"""Cases printed in a scan's table (all are in cases.csv)."""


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
    from rich.progress import Progress

    from baretether import api

    mission = read_mission(mission_file, set_)
    command = f"{kind} {mission_file} " + " ".join([*(set_ or []), *(params or [])])
    executor, close = batch_executor(workers, scheduler, dask_local)
    label = BATCH_WORDS.get(kind, kind)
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
            if kind == "scan":
                run = api.scan(mission, params or [], **options)  # --set is in the mission
            elif kind == "cmp":
                run = api.compliance(mission, samples, **options)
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


STATUS_WORDS = {"final-altitude": "reached", "time-limit": "t limit"}
"""A case's status in the scan table (80 columns): reached the final altitude, or the time
limit; the others as written (cases.csv keeps the status itself)."""
KEY_UNIT_WORDS = {
    "deg": "deg", "km": "km", "kg": "kg", "cm": "cm", "um": "µm", "days": "days", "V": "V",
    "W": "W", "A": "A", "m2": "m²", "ohm": "Ω", "s": "s", "eV": "eV",
}  # fmt: skip
"""Unit suffixes of scanned keys, shown as the header's unit ("inclination [deg]")."""


def print_batch(run: Any) -> None:
    """A scan's table of cases (inputs and numbers, with units), or a Monte Carlo's
    statistics."""
    title = f"{BATCH_WORDS.get(run.kind, run.kind)}: {len(run.rows)} of {run.total_cases} cases"
    table = Table(title=title, title_justify="left", show_edge=False)
    if run.kind == "scan":
        columns = [
            ("t_d [days]", lambda r: f"{r['deorbit_time_days']:.1f}"),
            ("N_c [%]", lambda r: f"{100 * r['cut_probability']:.2f}"),
            ("m_c/M [%]", lambda r: f"{100 * r['conductive_mass_ratio']:.3f}"),
            ("m_T/M [%]", lambda r: f"{100 * r['tether_system_mass_ratio']:.2f}"),
            ("I_max [A]", lambda r: f"{r['max_current_A']:.2f}"),
            ("V_max [V]", lambda r: f"{r['max_voltage_V']:.0f}"),
            ("status", lambda r: STATUS_WORDS.get(r["status"], str(r["status"]))),
        ]
        # fits 80 columns: headers on two lines (a key's name, then its section), padding
        # collapsed; a narrower terminal wraps the cells (fold) rather than cutting them
        table.padding, table.collapse_padding = (0, 1), True
        table.add_column("case", justify="right")
        for key in run.keys:
            name = key.rpartition(".")[2]
            stem, _, unit = name.rpartition("_")
            header = f"{stem}\n[{KEY_UNIT_WORDS[unit]}]" if unit in KEY_UNIT_WORDS else name
            table.add_column(escape(header), style="cyan", justify="right", overflow="fold")
        for name, _ in columns:
            table.add_column(escape(name.replace(" [", "\n[")), justify="right", overflow="fold")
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
    if run.kind == "cmp":
        if s.get("samples"):
            compliance_rows(table, s)
        console.print(table)
        for note in s.get("notes", []):
            err.print(f"note: {note}")
        return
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


def compliance_rows(table: Table, s: dict[str, Any]) -> None:
    """A compliance study's rows: each rule's probability, interval and verdict, tethered and
    natural; the re-entry percentiles; the cuts; the collision ledger."""
    natural = s["natural"]
    table.add_column("natural decay", justify="right")
    for years in ("5", "25"):

        def rule(side: dict[str, Any], years: str = years) -> str:
            lo, hi = side[f"p_within_{years}_years_interval"]
            p = side[f"p_within_{years}_years"]
            return (f"{100 * p:.1f} % ({100 * lo:.1f}–{100 * hi:.1f} %): "
                    f"{side[f'verdict_{years}_years']}")  # fmt: skip

        table.add_row(f"re-entry within {years} years (90 % interval)", rule(s), rule(natural))

    def pct(side: dict[str, Any]) -> str:
        q = side["reentry_years_percentiles"]
        if q["p5"] is None:
            return "none re-entered within the run"
        word = lambda v: "later" if v is None else f"{v:.2f}"  # noqa: E731
        return f"{word(q['p50'])} ({word(q['p5'])}–{word(q['p95'])}) years"

    table.add_row("re-entry time, median (5–95 %)", pct(s), pct(natural))
    table.add_row("samples re-entered", f"{100 * s['fraction_reentered']:.1f} %",
                  f"{100 * natural['fraction_reentered']:.1f} %")  # fmt: skip
    table.add_row("samples whose tape was cut", f"{100 * s['fraction_cut']:.1f} %", "")
    limit = s["collision_limit"]

    def collisions(side: dict[str, Any], size: str) -> str:
        word = "below" if side[f"expected_collisions_{size}_below_limit"] else "above"
        return f"{side[f'expected_collisions_{size}']:.2e} ({word} {limit:g})"

    for size, label in (("1cm", "≥ 1 cm"), ("10cm", "≥ 10 cm")):
        table.add_row(
            f"expected collisions {label}", collisions(s, size), collisions(natural, size)
        )
    table.add_row("samples", str(s["samples"]), "")


@app.command("compliance", short_help="Will it re-enter within 5 and 25 years? (a study)")
def compliance_command(
    mission_file: MissionArg,
    samples: Annotated[
        int, typer.Option("--samples", help="Number of samples.", min=1, max=100000)
    ] = 200,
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
    run_batch(
        "cmp", mission_file, set_, None, samples, out, project, workers, scheduler, dask_local,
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
        "scan", mission_file, set_, param, 0, out, project, workers, scheduler, dask_local,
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
        "mc", mission_file, set_, None, samples, out, project, workers, scheduler, dask_local,
        resume, deadline_years, histories,
    )  # fmt: skip
