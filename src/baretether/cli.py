"""The ``baretether`` command line (typer + rich).

User errors (a bad mission file, a bad ``--set``) print one short message and exit with code 2;
anything else that goes wrong is a bug and keeps its traceback.
"""

from __future__ import annotations

import json
import math
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer
from rich.console import Console
from rich.markup import escape
from rich.progress import TextColumn
from rich.table import Table

from baretether import __version__
from baretether.errors import MissionError
from baretether.examples import EXAMPLES, example_text
from baretether.interrupts import deferred_interrupts

if TYPE_CHECKING:
    from baretether.config import Mission

app = typer.Typer(
    name="baretether",
    help="Mission analysis for de-orbiting satellites with bare electrodynamic tape tethers.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
console = Console()
err = Console(stderr=True)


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
    from baretether.config import load_mission

    try:
        return load_mission(path, overrides or ())
    except MissionError as exc:
        fail(str(exc))
        raise  # unreachable: fail() exits


def fail(message: str) -> None:
    """Print a user error (no traceback) and exit with code 2."""
    err.print(f"[bold red]error:[/] {escape(message)}", highlight=False, soft_wrap=True)
    raise typer.Exit(code=2)


@app.callback()
def _root(
    version: Annotated[
        bool, typer.Option("--version", help="Print the version and exit.", is_eager=True)
    ] = False,
) -> None:
    if version:
        console.print(f"baretether {__version__}")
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
    from baretether.config import Mission, mission_to_toml

    mission = read_mission(mission_file, set_)
    if toml:
        sys.stdout.write(mission_to_toml(mission))
        return
    console.print(f"[bold]{mission_file}[/]: valid")
    for section_name in Mission.model_fields:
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


def _output_folder(out: Path | None, force: bool, project: Path, prefix: str) -> Path:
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


def _parse_scan(spec: str) -> tuple[str, list[float]]:
    """``section.key=START:STOP:STEP`` → (key, values), inclusive of STOP."""
    key, sep, rng = spec.partition("=")
    parts = rng.split(":")
    try:
        start, stop, step = (float(x) for x in parts)
    except ValueError:
        fail(f"--scan {spec!r}: must look like section.key=START:STOP:STEP")
    if not all(math.isfinite(x) for x in (start, stop, step)):
        fail(f"--scan {spec!r}: START, STOP and STEP must be finite numbers")
    if not sep or "." not in key or step <= 0 or stop < start:
        fail(
            f"--scan {spec!r}: must look like section.key=START:STOP:STEP with STEP > 0 and "
            "STOP ≥ START"
        )
    n = int((stop - start) / step + 1e-9) + 1
    if n > 1000:
        fail(f"--scan {spec!r}: {n} values; at most 1000")
    return key.strip(), [start + k * step for k in range(n)]


@app.command()
def deorbit(
    mission_file: MissionArg,
    set_: SetOption = None,
    out: Annotated[
        Path | None, typer.Option("--out", help="Run folder (default: the next in --project).")
    ] = None,
    project: Annotated[
        Path, typer.Option("--project", help="Project folder holding numbered runs.")
    ] = Path("baretether-runs"),
    scan: Annotated[
        str | None,
        typer.Option(
            "--scan",
            help="One-parameter scan, e.g. tether.length_km=2:4:0.5.",
            metavar="SECTION.KEY=START:STOP:STEP",
        ),
    ] = None,
    force: Annotated[
        bool, typer.Option("--force", help="Write into an existing non-empty --out folder.")
    ] = False,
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
) -> None:
    """Simulate the deorbit of the mission (DROMO or the averaged model) into a run folder."""
    from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

    from baretether.cache import set_reporter
    from baretether.io import results

    if years is not None:
        set_ = [*(set_ or []), f"numerics.max_days={years * 365.25!r}"]
    mission = read_mission(mission_file, set_)
    cases: list[tuple[str | None, list[str]]] = [(None, list(set_ or []))]
    if scan:
        from baretether.mission.scan import grid_cases

        key, values = _parse_scan(scan)
        cases = [
            (f"{key}={c.inputs[key]:g}", list(c.overrides))
            for c in grid_cases(set_ or [], [(key, values)])
        ]
        for _, overrides in cases:  # validate every case before computing any
            read_mission(mission_file, overrides)
    folder = _output_folder(out, force, project, "run")
    results.write_mission(folder, mission)
    results.append_log(folder, f"deorbit {mission_file} {' '.join(set_ or [])}")
    rows: list[tuple[str | None, dict]] = []
    with Progress(
        SpinnerColumn(),
        TextColumn("{task.description}"),
        TextColumn("{task.fields[days]:8.1f} simulated days"),
        TimeElapsedColumn(),
        console=err,
        transient=True,
    ) as bar:
        previous_reporter = set_reporter(lambda message: bar.console.print(escape(message)))
        try:
            interrupted = _deorbit_cases(
                mission_file, cases, folder, bar, rows, plots, compare_natural and not scan
            )
        finally:
            set_reporter(previous_reporter)
    if scan:
        _write_scan_table(folder, rows, interrupted)
    for label, summary in rows:
        _print_summary(label, summary)
        if "natural_decay" in summary:
            _print_natural(summary)
    out_msg = f"run folder: {folder}" + (
        " (interrupted: partial results kept)" if interrupted else ""
    )
    err.print(out_msg)
    if interrupted:
        raise typer.Exit(code=130)


def _deorbit_cases(
    mission_file: Path,
    cases: list,
    folder: Path,
    bar: Any,
    rows: list,
    plots: bool,
    natural: bool = False,
) -> bool:
    """Run the deorbit cases into ``folder`` (appending (label, summary) to ``rows``); True when
    interrupted. Figures only with ``plots``: matplotlib alone costs ~0.8 s of start-up, most of
    a short run (issue 19). ``natural``: also the satellite's natural decay (summary key
    ``natural_decay``)."""
    from baretether.io import results
    from baretether.io.runs import deorbit_record, write_deorbit_results
    from baretether.mission.deorbit import run_deorbit, run_natural
    from baretether.mission.summary import natural_summary

    for k, (label, overrides) in enumerate(cases):
        case = read_mission(mission_file, overrides)
        task = bar.add_task(label or case.numerics.integrator, total=None, days=0.0)
        result = run_deorbit(case, progress=lambda d, task=task: bar.update(task, days=d))
        natural_result = None
        if natural and result.status != "interrupted":
            task = bar.add_task("natural decay (no tether)", total=None, days=0.0)
            natural_result = run_natural(case, progress=lambda d, t=task: bar.update(t, days=d))
        # a further Ctrl-C while the results are written waits until they are on disk
        with deferred_interrupts() as late:
            summary = deorbit_record(case, result)
            if natural_result is not None:
                summary["natural_decay"] = natural_summary(case, natural_result)
            if label is None:
                figures: tuple[str, ...] = ()
                if plots:  # matplotlib only when asked
                    from baretether.io.plots import PLOT_TYPES

                    figures = PLOT_TYPES
                write_deorbit_results(folder, case, result, figures, summary)
            else:  # one history per scan value, like BETsMA's F_Orbit_%%%.dat
                results.write_text_atomic(
                    folder / f"history_{k:04d}.csv", results.history_csv(result.columns)
                )
            rows.append((label, summary))
            results.append_log(
                folder,
                f"{label or 'case'}: {result.status}, {summary['deorbit_time_days']:.2f} days",
            )
        if result.status == "interrupted" or late.raised:
            return True
    return False


@app.command()
def optimize(
    mission_file: MissionArg,
    set_: SetOption = None,
    out: Annotated[
        Path | None, typer.Option("--out", help="Run folder (default: the next in --project).")
    ] = None,
    project: Annotated[
        Path, typer.Option("--project", help="Project folder holding numbered runs.")
    ] = Path("baretether-runs"),
    risk: Annotated[
        float | None,
        typer.Option(
            "--risk", help="Target cut probability (default: the mission's).", min=1e-6, max=0.999
        ),
    ] = None,
    then_deorbit: Annotated[
        bool, typer.Option("--then-deorbit", help="Deorbit with the chosen geometry.")
    ] = False,
    force: Annotated[
        bool, typer.Option("--force", help="Write into an existing non-empty --out folder.")
    ] = False,
) -> None:
    """Find the tape geometry minimizing Π = N_c · m_c/M_s (BETsMA's optimization module)."""
    from baretether.design.optimize import optimize as run_optimize
    from baretether.io import results
    from baretether.io.plots import plot_design

    mission = read_mission(mission_file, set_)
    problem = mission.optimization_grid_problem()
    if problem:
        fail(f"{mission_file}: {problem}")
    folder = _output_folder(out, force, project, "opt")
    results.write_mission(folder, mission)
    results.append_log(folder, f"optimize {mission_file} {' '.join(set_ or [])}")
    with err.status("evaluating the design grid ..."):
        result = run_optimize(mission, risk=risk)
    results.write_text_atomic(folder / "designs.csv", results.history_csv(result.table))
    optimum = dict(
        result.optimum,
        notes=result.notes,
        versions=results.model_versions(),
        f_tau=result.profiles.f_tau.tolist(),
        altitudes_km=(result.profiles.altitudes_m / 1e3).tolist(),
    )
    results.write_text_atomic(
        folder / "optimum.json", json.dumps(results.jsonable(optimum), indent=2) + "\n"
    )
    plot_design(result, folder)
    table = Table(title="optimum", title_justify="left", show_edge=False)
    table.add_column("quantity", style="cyan")
    table.add_column("value", justify="right")
    o = result.optimum
    if "optimal_L_over_h23" not in o:
        fail(f"optimization failed: {o.get('error')}")
    table.add_row("optimal L/h^(2/3)", f"{o['optimal_L_over_h23']:.4g} m^(1/3)")
    table.add_row("target N_c", f"{100 * o['target_cut_probability']:.2f} %")
    table.add_row("length", f"{o['length_km']:.3f} km")
    table.add_row(
        "width",
        f"{o['width_cm']:.3f} cm"
        + ("" if o["design"]["meets_target"] else " (target not reachable)"),
    )
    table.add_row("thickness", f"{o['thickness_um']:.1f} µm")
    table.add_row("deorbit time", f"{o['deorbit_time_days']:.1f} days")
    table.add_row("cut probability", f"{100 * o['cut_probability']:.2f} %")
    table.add_row("m_c/M_s", f"{100 * o['conductive_mass_ratio']:.3f} %")
    console.print(table)
    err.print(f"run folder: {folder}")
    if then_deorbit:
        chosen = [
            *(set_ or []),
            f"tether.length_km={o['length_km']!r}",
            f"tether.width_cm={o['width_cm']!r}",
            f"tether.thickness_um={o['thickness_um']!r}",
        ]
        deorbit(mission_file, set_=chosen, out=None, project=project, scan=None)


RunArg = Annotated[Path, typer.Argument(help="A run folder (e.g. baretether-runs/run_0001).")]


def _run_folder(path: Path) -> Path:
    if not (path / "mission.toml").exists():
        fail(f"{path} is not a baretether run folder (no mission.toml)")
    return path


@app.command()
def runs(
    project: Annotated[Path, typer.Option("--project", help="Project folder.")] = Path(
        "baretether-runs"
    ),
) -> None:
    """List the runs of a project with their key numbers."""
    from baretether.io.results import ResultFileError, list_runs, read_result

    table = Table(title=str(project), title_justify="left", show_edge=False)
    for name in (
        "run",
        "status",
        "integrator",
        "deorbit [days]",
        "N_c [%]",
        "m_c/M_s [%]",
        "I_max [A]",
    ):
        table.add_column(name)
    for folder in list_runs(project):
        try:
            name, s = read_result(folder)
        except ResultFileError as exc:
            missing = (
                not (folder / "summary.json").exists() and not (folder / "optimum.json").exists()
            )
            if not missing:
                err.print(f"[yellow]warning:[/] {escape(str(exc))}", highlight=False)
            table.add_row(folder.name, "incomplete" if missing else "unreadable", *[""] * 5)
            continue
        if name == "summary.json":
            if "scan" in s:
                table.add_row(folder.name, f"scan of {len(s['scan'])}", "", "", "", "", "")
                continue
            table.add_row(
                folder.name,
                s["status"],
                s["integrator"],
                f"{s['deorbit_time_days']:.1f}",
                f"{100 * s['cut_probability']:.2f}",
                f"{100 * s['conductive_mass_ratio']:.3f}",
                f"{s['max_current_A']:.2f}",
            )
        else:
            o = s
            table.add_row(
                folder.name,
                "optimization",
                "",
                f"{o.get('deorbit_time_days', float('nan')):.1f}",
                f"{100 * o.get('cut_probability', float('nan')):.2f}",
                f"{100 * o.get('conductive_mass_ratio', float('nan')):.3f}",
                "",
            )
    console.print(table)


@app.command()
def show(run: RunArg) -> None:
    """Print a run's summary as a table."""
    from baretether.io.results import ResultFileError, read_result

    folder = _run_folder(run)
    try:
        _, data = read_result(folder)
    except ResultFileError as exc:
        fail(str(exc))
    table = Table(title=folder.name, title_justify="left", show_edge=False)
    table.add_column("quantity", style="cyan")
    table.add_column("value", justify="right")
    for key, value in data.items():
        if isinstance(value, dict):
            for sub, v in value.items():
                table.add_row(f"{key}.{sub}", f"{v:.6g}" if isinstance(v, float) else str(v))
        elif not isinstance(value, list):
            table.add_row(key, f"{value:.6g}" if isinstance(value, float) else str(value))
    console.print(table)


@app.command()
def plot(
    run: Annotated[list[Path], typer.Argument(help="One or more run folders (overlaid).")],
    type_: Annotated[
        str | None,
        typer.Option(
            "--type",
            help="elements, orbit, environment, electrical, mass or stability (default: all).",
        ),
    ] = None,
    out: Annotated[Path | None, typer.Option("--out", help="Folder for the figures.")] = None,
) -> None:
    """Draw the diagnostic figures of deorbit runs (PNG and SVG), or a scan's summary."""
    from baretether.io.plots import PLOT_TYPES

    folders = [_run_folder(p) for p in run]
    if type_ is not None and type_ not in PLOT_TYPES:
        fail(f"--type {type_!r}: must be one of {', '.join(PLOT_TYPES)}")
    for path in _draw_figures(folders, type_, out or folders[0]):
        err.print(f"wrote {path}")


def _draw_figures(folders: list[Path], kind: str | None, target: Path) -> list[Path]:
    """The figures of run folders (overlaid when several; all kinds when ``kind`` is None), or a
    scan's summary, into ``target``."""
    from baretether.io.plots import PLOT_TYPES, plot_runs, plot_scan
    from baretether.io.results import read_history, read_summary

    kinds = PLOT_TYPES if kind is None else (kind,)
    target.mkdir(parents=True, exist_ok=True)
    written = []
    first = read_summary(folders[0]) if (folders[0] / "summary.json").exists() else {}
    if "scan" in first:
        parameter = first["scan"][0]["parameter"].split("=")[0]
        written += plot_scan(first["scan"], parameter, target / "scan")
    else:
        data = []
        for folder in folders:
            if not (folder / "history.csv").exists():
                fail(
                    f"{folder} has no history.csv (an optimization run? its figures are "
                    "written by optimize)"
                )
            data.append((folder.name, read_history(folder), read_summary(folder)))
        suffix = "" if len(folders) == 1 else "_compare"
        for name in kinds:
            written += plot_runs(data, name, target / f"{name}{suffix}")
    return written


@app.command()
def report(run: RunArg) -> None:
    """Write report.html: inputs, key numbers and all figures, in one self-contained page."""
    from baretether.io.report import write_report
    from baretether.io.results import ResultFileError

    folder = _run_folder(run)
    try:
        path = write_report(folder)
    except ResultFileError as exc:
        fail(str(exc))
    err.print(f"wrote {path}")


@app.command()
def export(run: RunArg) -> None:
    """Write F_Orbit_0000.dat, BETsMA's text layout of a deorbit run (manual §0.6.2.2)."""
    from baretether.io.atomic import write_text_atomic
    from baretether.io.export import betsma_export

    folder = _run_folder(run)
    if not (folder / "history.csv").exists():
        fail(f"{folder} has no deorbit history to export")
    path = write_text_atomic(folder / "F_Orbit_0000.dat", betsma_export(folder))
    err.print(f"wrote {path}")


def _executor(workers: int, scheduler: str | None, dask_local: int | None):
    """(executor, closer): a process pool, or a Dask cluster's executor."""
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
        return None, lambda: None  # run the cases one by one in this process
    from concurrent.futures import ProcessPoolExecutor

    pool = ProcessPoolExecutor(max_workers=workers)
    return pool, pool.shutdown


def _run_many(
    kind: str,
    mission_file: Path,
    mission,
    cases,
    keys,
    out,
    project,
    workers,
    scheduler,
    dask_local,
    resume,
    deadline_years,
) -> None:
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

    from baretether.config import mission_to_toml
    from baretether.io import results
    from baretether.io.plots import plot_scan_results
    from baretether.mission import scan as sc

    if out is not None:
        folder = out
    elif resume:
        previous = sorted(project.glob(f"{kind}_[0-9][0-9][0-9][0-9]"))
        if not previous:
            fail(f"--resume: no {kind}_NNNN folder in {project} to resume")
        folder = previous[-1]
    else:
        folder = results.new_run_folder(project, kind)
    folder.mkdir(parents=True, exist_ok=True)
    if resume and (folder / "mission.toml").exists():
        saved = (folder / "mission.toml").read_text()
        if saved != mission_to_toml(mission):
            fail(f"--resume: {folder} holds a different mission; resume with the same file")
    plan_file = folder / "plan.json"
    if resume and plan_file.exists():
        why = sc.plan_difference(json.loads(plan_file.read_text()), cases)
        if why:
            fail(
                f"--resume: {folder} was started with another set of cases: {why}; resume "
                "with the same --samples / --scan, or start a new folder"
            )
    elif resume and any((folder / "cases").glob("case_*.json")):
        fail(f"--resume: {folder} has no plan.json (made by an older version); start a new folder")
    results.write_text_atomic(plan_file, json.dumps(sc.plan_of(cases)))
    results.write_mission(folder, mission)
    text = mission_file.read_text(encoding="utf-8")
    base_dir = str(mission_file.resolve().parent)
    with err.status("building the environment caches ..."):
        sc.prewarm(mission)
    executor, close = _executor(workers, scheduler, dask_local)
    interrupted = False
    try:
        with Progress(
            TextColumn(kind),
            BarColumn(),
            MofNCompleteColumn(),
            TimeElapsedColumn(),
            console=err,
            transient=True,
        ) as bar:
            task = bar.add_task(kind, total=len(cases))
            rows = sc.run_cases(
                cases,
                text,
                base_dir,
                folder,
                executor,
                progress=lambda done, total: bar.update(task, completed=done),
                resume=resume,
            )
    except KeyboardInterrupt:
        interrupted = True
        rows = sc.collect(folder)
    finally:
        close()
    with deferred_interrupts() as late:  # the finished cases' tables survive another Ctrl-C
        names = ["case", *keys, *sc.ROW_KEYS]
        lines = [",".join(names)] + [",".join(str(r.get(n, "")) for n in names) for r in rows]
        results.write_text_atomic(folder / "cases.csv", "\n".join(lines) + "\n")
        stats = sc.statistics(rows, deadline_years) if rows else {"cases": 0}
        stats.update(
            kind=kind,
            parameters=keys,
            complete=len(rows) == len(cases) and not interrupted,
            total_cases=len(cases),
            versions=results.model_versions(),
        )
        results.write_summary(folder, stats)
        if rows:
            plot_scan_results(rows, keys if kind == "scan" else [], folder)
    interrupted = interrupted or late.raised
    table = Table(
        title=f"{kind}: {len(rows)} of {len(cases)} cases", title_justify="left", show_edge=False
    )
    table.add_column("quantity", style="cyan")
    table.add_column("value", justify="right")
    for key, value in stats.items():
        if key == "versions":
            continue
        if isinstance(value, dict):
            table.add_row(key, ", ".join(f"{k} {v:.4g}" for k, v in value.items()))
        elif isinstance(value, float):
            table.add_row(key, f"{value:.4g}")
    console.print(table)
    err.print(f"folder: {folder}" + (" (interrupted: rerun with --resume)" if interrupted else ""))
    if interrupted:
        raise typer.Exit(code=130)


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


@app.command("scan")
def scan_command(
    mission_file: MissionArg,
    param: Annotated[list[str], typer.Option("--param", help="KEY=START:STOP:STEP (1 or 2).")],
    set_: SetOption = None,
    out: Annotated[Path | None, typer.Option("--out", help="Scan folder.")] = None,
    project: Annotated[Path, typer.Option("--project")] = Path("baretether-runs"),
    workers: WorkersOption = CPU_COUNT,
    scheduler: SchedulerOption = None,
    dask_local: DaskLocalOption = None,
    resume: ResumeOption = False,
    deadline_years: DeadlineOption = None,
) -> None:
    """One- or two-parameter deorbit scan over any mission keys."""
    from baretether.mission.scan import grid_cases

    mission = read_mission(mission_file, set_)
    if not 1 <= len(param) <= 2:
        fail(f"--param given {len(param)} times: one or two parameters")
    params = [_parse_scan(p) for p in param]
    cases = grid_cases(set_ or [], params)
    for case in cases:  # every case must be a valid mission before any is computed
        read_mission(mission_file, list(case.overrides))
    _run_many(
        "scan",
        mission_file,
        mission,
        cases,
        [k for k, _ in params],
        out,
        project,
        workers,
        scheduler,
        dask_local,
        resume,
        deadline_years,
    )


@app.command("montecarlo")
def montecarlo_command(
    mission_file: MissionArg,
    samples: Annotated[
        int, typer.Option("--samples", help="Number of cases.", min=1, max=100000)
    ] = 100,
    set_: SetOption = None,
    out: Annotated[Path | None, typer.Option("--out", help="Monte Carlo folder.")] = None,
    project: Annotated[Path, typer.Option("--project")] = Path("baretether-runs"),
    workers: WorkersOption = CPU_COUNT,
    scheduler: SchedulerOption = None,
    dask_local: DaskLocalOption = None,
    resume: ResumeOption = False,
    deadline_years: DeadlineOption = None,
) -> None:
    """Monte Carlo deorbits over the mission's [uncertainty] distributions (fixed seed)."""
    from baretether.mission.scan import montecarlo_cases

    mission = read_mission(mission_file, set_)
    if not mission.uncertainty.vary:
        fail(
            f"{mission_file}: [uncertainty.vary] is empty; declare distributions, e.g. "
            '"satellite.mass_kg" = {distribution = "normal", mean = 500, std = 20}'
        )
    cases = montecarlo_cases(mission, set_ or [], samples)
    for case in cases[: min(len(cases), 200)]:
        read_mission(mission_file, list(case.overrides))
    _run_many(
        "mc",
        mission_file,
        mission,
        cases,
        list(mission.uncertainty.vary),
        out,
        project,
        workers,
        scheduler,
        dask_local,
        resume,
        deadline_years,
    )


@app.command()
def serve(
    port: Annotated[int, typer.Option("--port", min=1, max=65535)] = 8050,
    host: Annotated[
        str, typer.Option("--host", help="Interface (default: this machine only).")
    ] = "127.0.0.1",
    project: Annotated[Path, typer.Option("--project")] = Path("baretether-runs"),
) -> None:
    """Start the web interface (Optimization and Deorbiting tabs) on http://HOST:PORT."""
    try:
        import uvicorn

        from baretether.web.app import create_app
    except ImportError:
        fail("the web interface needs its extra: pip install 'baretether[web]'")
    err.print(f"baretether web interface on http://{host}:{port} (project {project})")
    try:
        # Ctrl-C: uvicorn stops serving, then the app's shutdown cancels the jobs (running
        # deorbits keep what they computed) and waits for them
        uvicorn.run(create_app(project, host=host), host=host, port=port, log_level="warning")
    except KeyboardInterrupt:  # a second Ctrl-C during that wait
        err.print("stopped")
        raise typer.Exit(code=130) from None


def _write_scan_table(folder: Path, rows: list, interrupted: bool) -> None:
    from baretether.io import results

    keys = [
        "deorbit_time_days",
        "cut_probability",
        "conductive_mass_ratio",
        "max_current_A",
        "max_voltage_V",
        "status",
    ]
    lines = ["parameter," + ",".join(keys)]
    for label, summary in rows:
        lines.append(f"{label}," + ",".join(str(summary[k]) for k in keys))
    results.write_text_atomic(folder / "scan.csv", "\n".join(lines) + "\n")
    results.write_summary(
        folder,
        {
            "scan": [dict(parameter=label, **{k: s[k] for k in keys}) for label, s in rows],
            "status": "interrupted" if interrupted else "complete",
        },
    )


def _solar_words(solar: dict) -> str:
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


def _print_summary(label: str | None, summary: dict) -> None:
    table = Table(title=label or "deorbit", title_justify="left", show_edge=False)
    table.add_column("quantity", style="cyan")
    table.add_column("value", justify="right")
    rows = [
        ("status", summary["status"]),
        ("deorbit time", f"{summary['deorbit_time_days']:.1f} days"),
        ("cut probability N_c", f"{100 * summary['cut_probability']:.2f} %"),
        ("conductive tape m_c/M_s", f"{100 * summary['conductive_mass_ratio']:.3f} %"),
        ("max current", f"{summary['max_current_A']:.3f} A"),
        ("max anode voltage", f"{summary['max_voltage_V']:.1f} V"),
        ("inclination change", f"{summary['inclination_change_deg']:+.3f} deg"),
        (
            "tether system mass",
            f"{summary['tether_system_mass_kg']:.2f} kg "
            f"({100 * summary['tether_system_mass_ratio']:.2f} %)",
        ),
        ("max growth rate Γ", f"{summary['stability']['max_abs_growth_rate_1_s']:.3g} 1/s"),
    ]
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
        from baretether.mission.summary import LIFETIME_RULES_YEARS

        for rule in LIFETIME_RULES_YEARS:
            met = lifetime[f"meets_{rule}_year_rule"]
            words = {True: "met", False: "not met"}.get(
                met, f"undecided (the run ended at {lifetime['years']:.2f} years)"
            )
            rows.append((f"{rule}-year rule", words))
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
        rows.append(("solar activity", _solar_words(solar)))
    for row in rows:
        table.add_row(*row)
    console.print(table)
    for warning in summary.get("warnings", []):
        err.print(f"[yellow]warning:[/] {escape(warning)}", highlight=False, soft_wrap=True)


def _print_natural(summary: dict) -> None:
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

    def time_words(s: dict) -> str:
        days = s["deorbit_time_days"]
        reached = s["status"] == "final-altitude"
        span = f"{days / 365.25:.1f} years" if days > 730 else f"{days:.1f} days"
        if reached:
            return span
        reached_km = s["lifetime"].get("mean_altitude_reached_km")
        return f"not within {span} (at {reached_km:.0f} km)" if reached_km else f"> {span}"

    table.add_row("time to the final altitude", time_words(summary), time_words(natural))
    from baretether.mission.summary import LIFETIME_RULES_YEARS

    for rule in LIFETIME_RULES_YEARS:
        words = [
            {True: "met", False: "not met"}.get(
                s["lifetime"][f"meets_{rule}_year_rule"], "undecided"
            )
            for s in (summary, natural)
        ]
        table.add_row(f"{rule}-year rule", *words)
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


cache_app = typer.Typer(help="The cache of environment tables and compiled kernels.")
app.add_typer(cache_app, name="cache")


@cache_app.command("info")
def cache_info() -> None:
    """Where the cache is, its size against its limit, and its entries (least recently used
    first)."""
    import datetime as dt

    from baretether.cache import cache_dir, cache_entries, limit_bytes

    entries = cache_entries()
    total = sum(e["bytes"] for e in entries)
    table = Table(
        title=f"{cache_dir()}: {total / 1e6:.1f} MB of {limit_bytes() / 1e6:.0f} MB",
        title_justify="left",
        show_edge=False,
    )
    for name, justify in (("kind", "left"), ("size", "right"), ("last used", "right")):
        table.add_column(name, justify=justify)
    for e in entries:
        used = dt.datetime.fromtimestamp(e["used"]).strftime("%Y-%m-%d %H:%M")
        table.add_row(e["kind"], f"{e['bytes'] / 1e6:.1f} MB", used)
    console.print(table)
    console.print("limit: $BARETETHER_CACHE_LIMIT_MB; least recently used entries go first")


@cache_app.command("clear")
def cache_clear(
    kind: Annotated[
        str | None,
        typer.Option(
            "--kind", help="Only entries of this kind (as `cache info` names them, e.g. numba)."
        ),
    ] = None,
) -> None:
    """Remove the cache's entries; they are rebuilt when next needed (the environment tables in
    about a minute, the compiled kernels in a few)."""
    from baretether.cache import cache_entries, clear_cache

    kinds = sorted({e["kind"] for e in cache_entries()})
    if kind is not None and kind not in kinds:
        fail(f"--kind {kind!r}: the cache holds {', '.join(kinds) or 'nothing'}")
    count, freed = clear_cache(kind)
    err.print(f"removed {count} entries, {freed / 1e6:.1f} MB")


def main() -> None:
    """Console-script entry point."""
    app()


if __name__ == "__main__":  # pragma: no cover
    main()
