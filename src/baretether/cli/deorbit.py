"""The commands that compute one run: ``deorbit`` and ``optimize`` (thin shells over
:mod:`baretether.api`)."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, Annotated, Any

import typer
from rich.table import Table

from baretether.cli.common import (
    DEFAULT_PROJECT,
    DaskLocalOption,
    ForceOption,
    MissionArg,
    OutOption,
    ProjectOption,
    SchedulerOption,
    SetOption,
    WorkersOption,
    app,
    console,
    count_bar_columns,
    err,
    fail,
    output_folder,
    read_mission,
    refused_as_exit,
    stage_printer,
    warn,
)
from baretether.cli.tables import print_natural, print_summary
from baretether.constants import JULIAN_YEAR_DAYS

if TYPE_CHECKING:
    from rich.progress import TaskID

    from baretether.config import Mission
    from baretether.mission.result import ProgressReport


@app.command(short_help="Simulate the deorbit into a run folder.")
def deorbit(
    mission_file: MissionArg,
    set_: SetOption = None,
    out: OutOption = None,
    project: ProjectOption = DEFAULT_PROJECT,
    scan: Annotated[
        str | None,
        typer.Option(
            "--scan",
            help="One-parameter scan, e.g. tether.length_km=2:4:0.5 (as `scan --param`, one "
            "process, each case's history kept).",
            metavar="SECTION.KEY=START:STOP:STEP",
        ),
    ] = None,
    force: ForceOption = False,
    plots: Annotated[
        bool,
        typer.Option(
            "--plots", help="Also draw the run's figures (as `baretether plot RUN` does)."
        ),
    ] = False,
    years: Annotated[
        float | None,
        typer.Option(
            "--years",
            help="Time limit in years (sets numerics.max_days; e.g. 25 to check the 25-year rule).",
            min=0.001,
            max=100.0,
        ),
    ] = None,
    compare_natural: Annotated[
        bool,
        typer.Option(
            "--compare-natural",
            help="Also run the satellite's natural decay (no tether, drag on, averaged model) "
            "and print both side by side: lifetime rules and collision ledger.",
        ),
    ] = False,
    natural: Annotated[
        bool,
        typer.Option(
            "--natural",
            help="Run the satellite alone (no tether, drag on, averaged model): its natural "
            "decay to re-entry or the time limit.",
        ),
    ] = False,
) -> None:
    """Simulate the deorbit of the mission (DROMO or the averaged model) into a run folder."""
    from baretether import api

    if years is not None:
        set_ = [*(set_ or []), f"numerics.max_days={years * JULIAN_YEAR_DAYS!r}"]
    if scan:
        from baretether.cli.batch import run_batch

        run_batch("scan", mission_file, set_, [scan], out=out, project=project, histories=True)
        return
    if natural and compare_natural:
        fail("--natural runs the natural decay alone; --compare-natural runs it beside the "
             "deorbit: give one")  # fmt: skip
    mission = read_mission(mission_file, set_)
    folder = output_folder(out, force, project, "run")
    figures: tuple[str, ...] = ()
    if plots:  # matplotlib only when asked: it costs ~0.8 s of start-up (issue 19)
        from baretether.io.plots import PLOT_TYPES

        figures = PLOT_TYPES
    with deorbit_progress(mission) as (progress, stages), refused_as_exit():
        run = api.deorbit(
            mission,
            progress=progress,
            stages=stages,
            folder=folder,
            natural=compare_natural,
            alone=natural,
            command=f"deorbit {mission_file} {' '.join(set_ or [])}".rstrip(),
        )
    if figures and not run.interrupted:
        # after the progress bar (its refresh thread gone: the figures are drawn on every core)
        import time

        from baretether.io.runs import write_figures

        err.print("drawing the run's figures …")
        start = time.perf_counter()
        written = write_figures(folder, run.result.columns, run.summary.record, figures)
        err.print(f"drew {len(written) // 2} figures in {time.perf_counter() - start:.1f} s")
    print_summary(None, run.summary.record)
    if "natural_decay" in run.summary:
        print_natural(run.summary.record)
    err.print(
        f"run folder: {folder}"
        + (" (interrupted: partial results kept)" if run.interrupted else "")
    )
    if run.interrupted:
        raise typer.Exit(code=130)


@contextmanager
def deorbit_progress(
    mission: Mission,
) -> Iterator[tuple[Callable[[ProgressReport], None], Callable[[str], None]]]:
    """The API's ``progress`` and ``stages`` callbacks for the block: a bar per run (the
    deorbit, then the natural decay) with the percentage done (altitude change or time limit,
    whichever is further), simulated days, the watched altitude, elapsed time and ETA; the
    one-off steps (compilation, cache tables) named above it."""
    from rich.progress import (
        BarColumn,
        Progress,
        TaskProgressColumn,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    columns = (
        TextColumn("{task.description}"),
        BarColumn(),
        TaskProgressColumn(),
        TextColumn("{task.fields[days]:8.1f} days at {task.fields[altitude]:6.1f} km"),
        TimeElapsedColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
    )
    with Progress(*columns, console=err, transient=True) as bar:
        tasks: dict[str, TaskID] = {}

        def progress(report: ProgressReport) -> None:
            if report.run not in tasks:
                label = report.run
                if report.run == "deorbit":
                    label += f" ({mission.numerics.integrator})"
                tasks[report.run] = bar.add_task(label, total=1.0, days=0.0, altitude=0.0)
            bar.update(
                tasks[report.run],
                completed=report.fraction,
                days=report.days,
                altitude=report.altitude_km,
            )

        yield progress, stage_printer(bar.console)


@contextmanager
def design_progress() -> Iterator[tuple[Callable[[int, int], None], Callable[[str], None]]]:
    """The optimization's ``progress`` and ``stages`` callbacks: a bar with the percentage,
    count and ETA of each phase that reports progress (the design grid's combinations, the
    averaged model's deorbits of ``--time-model averaged``: api.DESIGN_PHASES), named by the
    phase; the one-off steps named above it."""
    from rich.progress import Progress

    from baretether import api

    with Progress(*count_bar_columns(), console=err, transient=True) as bar:
        task = bar.add_task("evaluating the design grid", total=None)

        def progress(done: int, total: int) -> None:
            bar.update(task, completed=done, total=total)

        printed = stage_printer(bar.console)

        def stages(message: str) -> None:
            printed(message)
            for phase in api.DESIGN_PHASES:
                if message.startswith(phase):  # a new phase: its own bar from zero
                    bar.reset(task, description=phase, total=None)

        yield progress, stages


def print_requirement(answer: dict[str, Any]) -> None:
    """The requirement search's answer: the design, its kit mass and flown values, or the
    closest design and why none met; the lighter designs that failed."""
    table = Table(
        title=f"lightest design meeting {' and '.join(answer['requirements'])}",
        title_justify="left", show_edge=False,
    )  # fmt: skip
    table.add_column("design", style="cyan")
    table.add_column("tether system", justify="right")
    table.add_column("flown (averaged model)")
    table.add_column("verdict")

    def add(record: dict[str, Any], verdict: str) -> None:
        shown = []
        for text, value in record["values"].items():
            interval = record.get("intervals", {}).get(text)
            extra = f" (90 % {interval[0]:.3f}–{interval[1]:.3f})" if interval else ""
            shown.append(f"{text.split()[0]} = {value:.4g}{extra}")
        tape = ", ".join(o.split(".", 1)[1] for o in record["overrides"])
        table.add_row(tape, f"{record['tether_system_mass_kg']:.2f} kg", "; ".join(shown),
                      verdict)  # fmt: skip

    for record in answer.get("lighter_designs_that_failed", []):
        add(record, "fails: " + ", ".join(record["failed"]))
    if answer["status"] == "met":
        add(answer["design"], "meets every requirement")
    elif answer.get("closest"):
        add(answer["closest"], "closest: fails " + ", ".join(answer["closest"]["failed"]))
    console.print(table)
    err.print(
        f"{answer['screened_by_the_estimate']} lighter designs passed over by the estimate, "
        f"{len(answer['flown'])} flown"
    )
    if answer["status"] != "met":
        warn(answer["reason"])


@app.command(short_help="Find the tape minimizing Π = N_c·m_c/M_s.")
def optimize(
    mission_file: MissionArg,
    set_: SetOption = None,
    out: OutOption = None,
    project: ProjectOption = DEFAULT_PROJECT,
    risk: Annotated[
        float | None,
        typer.Option(
            "--risk", help="Target cut probability (default: the mission's).", min=1e-6, max=0.999
        ),
    ] = None,
    then_deorbit: Annotated[
        bool, typer.Option("--then-deorbit", help="Deorbit with the chosen geometry.")
    ] = False,
    grid: Annotated[
        list[str] | None,
        typer.Option(
            "--grid",
            help="A design variable beyond the tape, FIELD=START:STOP:STEP (repeatable), e.g. "
            "circuit.resistance_ohm=50:450:100; with the tape's grid, every combination.",
        ),
    ] = None,
    time_model: Annotated[
        str,
        typer.Option(
            "--time-model",
            help="first-day (the module's estimate alone, --estimate's), averaged (also the "
            "averaged model's "
            "deorbit of the optimum and of the Pareto front) or averaged-all (of every design).",
        ),
    ] = "first-day",
    estimate: Annotated[
        str,
        typer.Option(
            "--estimate",
            help="The module's profiles: window (across the deorbit's own window on the "
            "mission's orbit, to self-consistency) or first-day (BETsMA's).",
        ),
    ] = "window",
    require: Annotated[
        list[str] | None,
        typer.Option(
            "--require",
            help='A requirement KEY OP VALUE (repeatable), e.g. "p_within_5_years>=0.9", '
            '"reentry_years<=5", "cut_probability<=0.05", "system_mass_kg<=40": '
            "the lightest design meeting all when flown (averaged model; a rule's "
            "probability by a sequential compliance study).",
        ),
    ] = None,
    objectives: Annotated[
        str | None,
        typer.Option(
            "--objectives",
            help="The Pareto front's objectives, comma-separated, of deorbit_time, "
            "cut_probability, system_mass, mass_ratio, energy_harvested (more is better), "
            "energy_drawn; default deorbit_time,cut_probability,system_mass (and "
            "energy_harvested when a design harvests).",
        ),
    ] = None,
    workers: WorkersOption = 1,
    scheduler: SchedulerOption = None,
    dask_local: DaskLocalOption = None,
    force: ForceOption = False,
) -> None:
    """Find the tape geometry minimizing Π = N_c · m_c/M_s (BETsMA's optimization module), over
    circuit and tether design variables too (--grid); the Pareto front in deorbit time, cut
    probability and system mass."""
    from baretether import api
    from baretether.cli.batch import batch_executor

    mission = read_mission(mission_file, set_)
    executor, close = (None, lambda: None)
    if time_model != "first-day" or require:
        executor, close = batch_executor(workers, scheduler, dask_local)
    with design_progress() as (progress, stages):
        try:
            design = api.optimize(
                mission,
                risk=risk,
                grids=grid or [],
                time_model=time_model,
                estimate=estimate,
                require=require or [],
                objectives=[x.strip() for x in objectives.split(",") if x.strip()]
                if objectives
                else [],
                workers=workers,
                executor=executor,
                progress=progress,
                stages=stages,
                # made once the API has checked the inputs: a refused grid leaves no folder
                folder=lambda: output_folder(out, force, project, "opt"),
                command=f"optimize {mission_file} {' '.join(set_ or [])}".rstrip(),
            )
        except ValueError as exc:
            fail(str(exc))
        finally:
            close()
    o = design.optimum
    table = Table(title="optimum", title_justify="left", show_edge=False)
    table.add_column("quantity", style="cyan")
    table.add_column("value", justify="right")
    table.add_row("optimal L/h^(2/3)", f"{o['optimal_L_over_h23']:.4g} m^(1/3)")
    table.add_row("target cut probability", f"{100 * o['target_cut_probability']:.2f} %")
    table.add_row("length", f"{o['length_km']:.3f} km")
    table.add_row(
        "width",
        f"{o['width_cm']:.3f} cm"
        + ("" if o["design"]["meets_target"] else " (target not reachable)"),
    )
    table.add_row("thickness", f"{o['thickness_um']:.1f} µm")
    label = "first day, BETsMA's" if o["estimate"] == "first-day" else "deorbit window"
    table.add_row(
        f"deorbit time (module's estimate, {label})", f"{o['deorbit_time_days']:.1f} days"
    )
    if "averaged_deorbit_time_days" in o:
        table.add_row(
            "deorbit time (averaged model)", f"{o['averaged_deorbit_time_days']:.1f} days"
        )
        table.add_row("cut probability (averaged model)",
                      f"{100 * o['averaged_cut_probability']:.2f} %")  # fmt: skip
    table.add_row(
        "cut probability 1 − e^(−N_c)",
        f"{100 * o['cut_probability']:.2f} % (N_c {o.get('expected_cuts', float('nan')):.4g})",
    )
    flown = o.get("flown_design")
    if flown:
        table.add_row(
            "width flown to the target (averaged model)",
            f"{flown['width_cm']:.3f} cm: {100 * flown['cut_probability']:.2f} %, "
            f"{flown['deorbit_time_days']:.1f} days"
            + ("" if flown["meets_target"] else " (target not met)"),
        )
    table.add_row(
        "anodic length (collecting)",
        f"{o['anodic_length_km']:.2f} of {o['length_km']:.2f} km "
        "(the cathodic rest collects nothing: insulation there costs no current)",
    )
    table.add_row("m_c/M_s", f"{100 * o['conductive_mass_ratio']:.3f} %")
    table.add_row("tether system m_T/M_s", f"{100 * o['system_mass_ratio']:.2f} %")
    if o.get("energy_harvested_kWh"):
        table.add_row("energy harvested", f"{o['energy_harvested_kWh']:.3g} kWh")
    if o.get("energy_drawn_kWh"):
        table.add_row("energy drawn", f"{o['energy_drawn_kWh']:.3g} kWh")
    for key, value in o.get("design_fields", {}).items():
        table.add_row(key, f"{value:g}")
    pareto = int(design.result.table["pareto"].sum())
    table.add_row(
        "Pareto front",
        f"{pareto} of {design.result.table['pareto'].size} designs in "
        + ", ".join(o.get("pareto_objectives", [])),
    )
    console.print(table)
    if design.result.table["pareto"].size == 1:
        warn(
            "one design evaluated (the mission's own tape): it has no optimization grid. Add "
            'one to [optimization]: parameters = ["length", "width"] with length_km = '
            "{ min = 1.0, max = 5.0, step = 0.25 } and width_cm = { … } (or --set "
            "optimization.FIELD=…), and design variables beyond the tape with --grid "
            "FIELD=START:STOP:STEP"
        )
    if "requirement" in o:
        print_requirement(o["requirement"])
    for note in design.result.notes:
        warn(note)
    err.print(f"run folder: {design.folder}")
    if then_deorbit:
        err.print(
            "note: the optimization's deorbit time is its module's estimate (BETsMA's: daily-mean "
            "profiles of a circular orbit, mean current and drag); the deorbit below propagates "
            f"the chosen tape with the mission's integrator ({mission.numerics.integrator}), "
            "so the two differ",
            soft_wrap=True,
        )
        deorbit(mission_file, set_=[*(set_ or []), *design.chosen_tape()], project=project)
