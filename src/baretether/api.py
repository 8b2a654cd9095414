"""The Python API: what the CLI and the web page do, for notebooks and scripts (re-exported by
``baretether``). The CLI and the web page are thin shells over these functions.

    import baretether as bt
    run = bt.deorbit(bt.example("betsma_manual"), overrides=["tether.length_km=3"])
    # or bt.deorbit("mission.toml"), or bt.deorbit(toml_text); bt.load_mission(...) validates
    run.summary.deorbit_time_days, run.history["altitude_km"]  # typed summary, pandas DataFrame
    run.plot("electrical")                                     # a matplotlib Figure
    run.save("baretether-runs")                                # a run folder, as the CLI's
    grid = bt.scan(bt.example(), ["tether.length_km=2:4:0.5"])  # a scan_NNNN folder
    grid.table                                                 # one row per case

Missions come as a :class:`~baretether.config.Mission`, a path to a TOML file or TOML text,
plus ``overrides`` in the CLI's ``--set`` form (``"section.key=value"``). Errors are
exceptions: :class:`~baretether.errors.MissionError` for a bad mission (it names the field, the
value and what is allowed), ``ValueError`` for a bad argument,
:class:`~baretether.io.results.RunFolderError` for a folder that cannot be used. Units are
those of the column and key names (SI inside; ``_km``, ``_deg``, ``_days`` where named).
"""

from __future__ import annotations

import math
import shutil
from collections.abc import Callable, Iterator, Mapping, Sequence
from concurrent.futures import Executor
from contextlib import contextmanager
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

from baretether.config import Mission, mission_from_toml, mission_to_toml, with_overrides
from baretether.config import load_mission as _load_file
from baretether.examples import EXAMPLES, example_text
from baretether.interrupts import deferred_interrupts
from baretether.io import DEFAULT_PROJECT

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.figure import Figure

    from baretether.design.optimize import DesignResult
    from baretether.mission.result import DeorbitResult, Progress, ProgressReport
    from baretether.mission.summary import DeorbitSummary
    from baretether.studies.drag_fit import DragFit
    from baretether.studies.scan import ParamSpec
    from baretether.studies.study import Prepared, Study

__all__ = [
    "BatchRun",
    "DeorbitRun",
    "DesignRun",
    "Stages",
    "deorbit",
    "example",
    "load_mission",
    "montecarlo",
    "optimize",
    "run_study",
    "scan",
]


Stages = Callable[[str], None]
"""Called with the name of each one-off step as it starts: the kernels' first compilation, a
cache table's build ("building the ionosphere table ..."), the figures. Such a step runs from
about a second (the figures) to a minute (the first compilation, a new environment table);
the runs' own ``progress`` reports cover the rest (issue 30, item 1)."""

COMPILING = "compiling the propagation kernels (once per version, ~1 min)"

WINDOW_STAGE = "the re-entry window: the fitted drag's 5 % and 95 % runs"

DESIGN_PHASES = (
    "evaluating the design grid",
    "the averaged model's deorbits",
    "the lightest designs flown to the requirements",
)
"""The phases of :func:`optimize` whose ``progress`` is reported; ``stages`` receives each one's
name (with its count, "evaluating the design grid: 10 combinations") as it begins."""


@contextmanager
def announced(stages: Stages | None) -> Iterator[None]:
    """Send the block's one-off steps to ``stages`` (the cache's reporter, ``baretether.cache``,
    installed for the block; the first compilation named first). ``None``: whatever reporter
    is installed stays."""
    if stages is None:
        yield
        return
    from baretether.cache import kernels_compiled, set_reporter

    previous = set_reporter(stages)
    try:
        if not kernels_compiled():
            stages(COMPILING)
        yield
    finally:
        set_reporter(previous)


def load_mission(source: Mission | str | Path, overrides: Sequence[str] = ()) -> Mission:
    """A validated mission from a Mission (overrides applied to it), a TOML file's path, or TOML
    text, its drag area fitted to ``satellite.drag_history_file`` when it has one and no
    ``frontal_area_m2`` (:func:`fit_drag`). Raises MissionError naming what is wrong."""
    if isinstance(overrides, str | bytes) or not all(isinstance(o, str) for o in overrides):
        raise TypeError(
            f"overrides = {overrides!r}: a list of 'section.key=value' strings (one string is "
            "not split into overrides)"
        )
    if not isinstance(source, Mission | str | Path) or (isinstance(source, str) and not source):
        raise TypeError(f"source = {source!r}: a Mission, a mission file's path or TOML text")
    if isinstance(source, Mission):
        m = with_overrides(source, overrides)
    elif isinstance(source, Path) or (isinstance(source, str) and not _looks_like_toml(source)):
        m = _load_file(Path(source), list(overrides))
    else:
        m = mission_from_toml(source, overrides=list(overrides))
    s = m.satellite
    if s.drag_history_file is None or s.frontal_area_m2 is not None:
        return m
    from baretether.errors import MissionError, Problem

    try:
        fit = fit_drag(s.drag_history_file, s.drag_history_norad_id, m)
    except ValueError as exc:
        raise MissionError(
            "satellite", [Problem("satellite.drag_history_file", str(exc), s.drag_history_file)]
        ) from None
    overrides = [f"satellite.frontal_area_m2={fit.area_m2!r}"]
    if s.frontal_area_sigma is None:
        overrides.append(f"satellite.frontal_area_sigma={fit.area_sigma!r}")
    return with_overrides(m, overrides, source="drag fit")


def _looks_like_toml(text: str) -> bool:
    """Whether a string source is TOML text rather than a path: it has a line break, or it
    names no file and reads like TOML (a table header, a key = value)."""
    if "\n" in text:
        return True
    try:
        if Path(text).exists():
            return False
    except (OSError, ValueError):  # no possible path (too long, a NUL byte)
        return True
    return text.lstrip().startswith("[") or "=" in text


def _checked_figures(figures: Sequence[str]) -> list[str]:
    """The figure kinds asked for, each one of ``io.plots.PLOT_TYPES`` (ValueError else)."""
    if isinstance(figures, str):
        figures = [figures]
    figures = list(figures)
    if not figures:
        return figures
    from baretether.io.plots import PLOT_TYPES

    unknown = [f for f in figures if f not in PLOT_TYPES]
    if unknown:
        raise ValueError(f"figures = {unknown!r}: each one of {', '.join(PLOT_TYPES)}")
    return figures


RISK_RANGE = (1e-6, 0.999)
"""The target cut probability an optimization accepts (``optimize --risk``'s bounds)."""


def _checked_risk(risk: float | None) -> float | None:
    """``risk`` when None or a probability in :data:`RISK_RANGE`; ValueError else."""
    if risk is None:
        return None
    low, high = RISK_RANGE
    if isinstance(risk, bool) or not isinstance(risk, int | float) or not low <= risk <= high:
        raise ValueError(f"risk = {risk!r}: a target cut probability from {low:g} to {high:g}")
    return float(risk)


def fit_drag(
    history_file: str | Path,
    norad_id: int | str | None = None,
    mission: Mission | str | Path | None = None,
    mass_kg: float | None = None,
) -> DragFit:
    """C_D·A/M of an object from its whole element-set history (TLEs or OMM;
    :mod:`baretether.studies.drag_fit`: the sets left out and why, the fit's σ, the natural
    re-entry from the last set with its 90 % window in ``predicted_reentry``), in the
    environment of ``mission`` (default: the manual's example's models); the area is for
    ``mass_kg`` (default the mission's satellite mass). Fits are kept per
    process (a file read twice is fitted once). Raises ValueError with one line on a bad
    history or a fit that does not converge."""
    base = example() if mission is None else (
        mission if isinstance(mission, Mission) else _load_file(Path(mission), [])
    )  # fmt: skip
    if mass_kg is not None:
        base = with_overrides(base, [f"satellite.mass_kg={float(mass_kg)!r}"])
    path = Path(history_file)
    try:
        mtime = path.stat().st_mtime
    except OSError as exc:
        raise ValueError(f"cannot read {path}: {exc.strerror}") from None
    number = None if norad_id is None else str(norad_id)
    return _fit_once(str(path), mtime, number, mission_to_toml(base))


@lru_cache(maxsize=32)
def _fit_once(path: str, mtime: float, norad_id: str | None, base_toml: str) -> DragFit:
    from baretether.studies.drag_fit import fit_drag as fit
    from baretether.tle import read_element_history

    return fit(mission_from_toml(base_toml), read_element_history(path, norad_id))


def example(name: str = "betsma_manual") -> Mission:
    """A bundled example mission (:data:`baretether.examples.EXAMPLES`)."""
    if name not in EXAMPLES:
        raise ValueError(f"example {name!r}: must be one of {', '.join(EXAMPLES)}")
    return mission_from_toml(example_text(name))


# ------------------------------------------------------------------------------------------------
# One deorbit


@dataclass
class DeorbitRun:
    """A finished (or interrupted) deorbit: its mission, result and summary."""

    mission: Mission
    result: DeorbitResult
    summary: DeorbitSummary
    """The run's key numbers, typed (``summary.record``: everything summary.json holds)."""
    folder: Path | None = None
    """The run folder, when the run was written to one."""
    interrupted: bool = False
    """Stopped by Ctrl-C (during the run or while its results were written)."""

    @property
    def history(self) -> pd.DataFrame:
        """The history, one row per saved state, one column per quantity (unit in the name)."""
        import pandas as pd

        return pd.DataFrame(self.result.columns)

    def plot(self, kind: str = "elements") -> Figure:
        """One of the CLI's figures (``io.plots.PLOT_TYPES``) as a matplotlib Figure."""
        from baretether.io.plots import runs_figure
        from baretether.io.results import jsonable

        return runs_figure([("run", self.result.columns, jsonable(self.summary.record))], kind)

    def save(self, project: str | Path = DEFAULT_PROJECT, figures: Sequence[str] = ()) -> Path:
        """Write the run into a new numbered folder of ``project`` (the CLI's layout: mission,
        history, summary, run.log, and the figures asked for); returns the folder."""
        from baretether.io import results
        from baretether.io.runs import start_run_folder, write_deorbit_results

        figures = _checked_figures(figures)
        folder = results.new_run_folder(Path(project), "run")
        start_run_folder(folder, self.mission, "deorbit (Python API)")
        write_deorbit_results(folder, self.mission, self.result, figures, self.summary.record)
        _log_outcome(folder, self.result.status, self.summary.deorbit_time_days)
        return folder


ALONE_NOTE = (
    "the satellite alone, without a tether: its natural decay (drag on, the averaged model); "
    "no tape flies, so nothing is cut and no kit's mass counts"
)
NO_TETHER_COMPARISON = (
    "the mission has no [tether] section: its deorbit is the satellite's natural decay, with "
    "no tethered run to compare it with (leave out natural/--compare-natural)"
)


def deorbit(
    source: Mission | str | Path,
    overrides: Sequence[str] = (),
    progress: Progress | None = None,
    *,
    folder: str | Path | None = None,
    figures: Sequence[str] = (),
    natural: bool = False,
    alone: bool = False,
    command: str = "deorbit (Python API)",
    stages: Stages | None = None,
) -> DeorbitRun:
    """Simulate the deorbit with the mission's integrator.

    ``progress`` receives a :class:`~baretether.mission.result.ProgressReport` (days, watched
    altitude, fraction done) after each chunk. ``folder``: write the run there as it goes (the
    mission first, then history, summary and the ``figures`` kinds; ``command`` is its run.log
    line). ``natural``: also the satellite's natural decay (no tether, drag on, averaged model),
    in the summary's ``natural_decay``. ``alone``: instead, the satellite alone (that natural
    decay is the run; its summary says so in ``run``). Ctrl-C stops the run and returns what
    was computed
    (status "interrupted"); a Ctrl-C while the results are written waits until they are on disk.
    ``stages`` receives the name of each one-off step (:data:`Stages`).
    """
    from baretether.io.runs import deorbit_record, start_run_folder, write_deorbit_results
    from baretether.mission.deorbit import run_deorbit, run_natural
    from baretether.mission.summary import DeorbitSummary, natural_summary

    figures = _checked_figures(figures)
    with announced(stages):
        m = load_mission(source, overrides)
        out = Path(folder) if folder is not None else None
        if out is not None:
            start_run_folder(out, m, command)
        if natural and alone:
            raise ValueError(
                "natural (a comparison) and alone (the natural decay only) exclude each other"
            )
        if m.tether is None:  # the satellite alone: its natural decay is the run
            if natural:
                from baretether.errors import MissionError, Problem

                raise MissionError("mission", [Problem("tether", NO_TETHER_COMPARISON)])
            alone = True
        if alone:
            result = run_natural(m, progress=progress)
            result.notes.insert(0, ALONE_NOTE)
        else:
            result = run_deorbit(m, progress=progress)
        natural_result = None
        if natural and result.status != "interrupted":
            natural_result = run_natural(m, progress=progress and _relabelled(progress))
        if m.satellite.frontal_area_sigma is not None and stages is not None:
            stages(WINDOW_STAGE)
        windows = _windows(m, result, natural_result, alone)
        with deferred_interrupts() as late:
            record = deorbit_record(m, result, tethered=not alone)
            record["run"] = "natural decay" if alone else "deorbit"
            if natural_result is not None:
                record["natural_decay"] = natural_summary(m, natural_result)
            record.update(windows[0])
            if natural_result is not None:
                record["natural_decay"].update(windows[1])
            if out is not None:
                write_deorbit_results(out, m, result, figures, record)
                _log_outcome(out, result.status, result.deorbit_time_days)
        interrupted = result.status == "interrupted" or late.raised
        return DeorbitRun(m, result, DeorbitSummary.from_record(record), out, interrupted)


def _windows(
    m: Mission, result: DeorbitResult, natural_result: DeorbitResult | None, alone: bool
) -> tuple[dict[str, Any], dict[str, Any]]:
    """The 90 % re-entry windows of a run with a fitted drag (``satellite.frontal_area_sigma``:
    :mod:`baretether.mission.reentry_window`): the run's and its natural decay's ({} if none)."""
    from baretether.mission.lifetime import reached_end
    from baretether.mission.reentry_window import reentry_window

    sigma = m.satellite.frontal_area_sigma

    def window(run: DeorbitResult | None, natural: bool) -> dict[str, Any]:
        if sigma is None or run is None or not reached_end(run.status):
            return {}
        if run.reentry_time_days is None:
            return {}
        return reentry_window(m, run.reentry_time_days, sigma, natural=natural)

    return window(result, alone), window(natural_result, True)


def _relabelled(progress: Progress) -> Progress:
    def report(r: ProgressReport) -> None:
        progress(r._replace(run="natural decay"))

    return report


def _log_outcome(folder: Path, status: str, days: float) -> None:
    from baretether.io import results

    results.append_log(folder, f"case: {status}, {days:.2f} days")


# ------------------------------------------------------------------------------------------------
# The optimization module


@dataclass
class DesignRun:
    """An optimization (BETsMA's module): the design table and the optimum."""

    mission: Mission
    result: DesignResult
    folder: Path | None = None

    @property
    def optimum(self) -> dict[str, Any]:
        """The chosen tape (length_km, width_cm, thickness_um) and its numbers. Its deorbit
        time is the module's own estimate (daily-mean profiles of the circular orbit), not a
        propagation: :func:`deorbit` with the chosen tape gives the mission's."""
        return dict(self.result.optimum)

    @property
    def table(self) -> pd.DataFrame:
        """Every evaluated design, one row each."""
        import pandas as pd

        return pd.DataFrame(self.result.table)

    @property
    def pareto(self) -> pd.DataFrame:
        """The non-dominated designs in (deorbit time, cut probability, m_T/M_s), one row
        each (pareto.csv)."""
        table = self.table
        return table[table["pareto"].astype(bool)].drop(columns="pareto").reset_index(drop=True)

    def chosen_tape(self) -> list[str]:
        """The optimum as ``--set`` overrides (length, width, thickness, and the design grids'
        fields at the optimum), for :func:`deorbit`: the lightest design meeting the
        requirements when there were some and one met them (``optimum["requirement"]``); else
        the width flown to the target cut probability when the averaged model refined it
        (``optimum["flown_design"]``), else the module's."""
        from baretether.design.grids import INTEGER_FIELDS

        o = self.result.optimum
        required = o.get("requirement", {})
        if required.get("status") == "met":
            return list(required["design"]["overrides"])
        fields = o.get("design_fields", {})
        width = o.get("flown_design", {}).get("width_cm", o["width_cm"])
        return [
            f"tether.length_km={o['length_km']!r}",
            f"tether.width_cm={width!r}",
            f"tether.thickness_um={o['thickness_um']!r}",
            *(f"{k}={int(v) if k in INTEGER_FIELDS else v!r}" for k, v in fields.items()),
        ]


def optimize(
    source: Mission | str | Path,
    overrides: Sequence[str] = (),
    risk: float | None = None,
    *,
    grids: Sequence[str] = (),
    time_model: str = "first-day",
    estimate: str = "window",
    require: Sequence[str] = (),
    objectives: Sequence[str] = (),
    workers: int = 1,
    executor: Executor | None = None,
    progress: Callable[[int, int], None] | None = None,
    folder: str | Path | Callable[[], Path] | None = None,
    command: str = "optimize (Python API)",
    stages: Stages | None = None,
) -> DesignRun:
    """Find the tape minimizing Π = N_c · m_c/M_s on the mission's grid (``risk``: the target cut
    probability, default the mission's), for every combination of the ``grids`` over circuit
    and tether fields (``"circuit.resistance_ohm=50:450:100"``, the scans' form;
    :data:`baretether.design.grids.DESIGN_FIELDS`). ``folder``: write designs.csv,
    pareto.csv, optimum.json and the design figures there (a function: called for the folder once
    the inputs are checked, so a refused input leaves none). Raises ValueError for a refused
    grid and when no design can be made (after writing what was computed). ``stages`` receives
    the name of each one-off step (:data:`Stages`).

    ``estimate``: the module's profiles, ``"window"`` (sampled across the deorbit's own window
    on the mission's orbit, to self-consistency: :mod:`baretether.design.window`) or
    ``"first-day"`` (BETsMA's: the first day's profiles of the circular orbit from the initial
    altitude, the Lorentz drag alone).

    ``time_model``: ``"first-day"`` (the module's estimate alone), ``"averaged"`` (also the
    averaged model's deorbit of the Π optimum's design and of every design on the Pareto
    front: the solar cycle, J2, the
    eccentricity and the inclination's change seen; columns ``averaged_deorbit_time_days`` and
    ``averaged_cut_probability``, NaN where not run) or ``"averaged-all"`` (of every design).
    Those deorbits run as a scan does (:func:`scan`'s ``workers`` or ``executor``), into the
    folder's ``averaged/``. ``progress`` is called with (finished, total) combinations of the
    design grids, then (finished, total) of those deorbits; ``stages`` names each of the two
    phases as it begins (:data:`DESIGN_PHASES`).

    ``require``: requirements ``KEY OP VALUE`` (:mod:`baretether.design.requirements`, e.g.
    ``"p_within_5_years>=0.9"``, ``"reentry_years<=5"``, ``"cut_probability<=0.05"``): the
    lightest design of the table meeting all of them when flown (the averaged model; a rule's
    probability by a sequential compliance study, on ``workers``/``executor``), in
    ``optimum["requirement"]`` (its ``status`` "met" with the ``design``, or "not met" with the
    ``closest``); :meth:`DesignRun.chosen_tape` is then that design. ``objectives``: the
    Pareto front's (:data:`baretether.design.pareto.OBJECTIVES`)."""
    from baretether.design.grids import design_grid
    from baretether.design.optimize import ESTIMATES
    from baretether.design.optimize import optimize as run_optimize
    from baretether.design.pareto import objectives_for
    from baretether.design.requirements import parse_requirement
    from baretether.io.runs import start_run_folder, write_design_results

    risk = _checked_risk(risk)
    if isinstance(grids, str):
        grids = [grids]
    m = load_mission(source, overrides)
    problem = m.optimization_grid_problem()
    if problem:
        raise ValueError(problem)
    parsed = [design_grid(g, m) for g in grids]  # refused before a folder is made
    _check_named(time_model=(time_model, TIME_MODELS), estimate=(estimate, ESTIMATES))
    objectives_for({}, objectives)  # refused before a folder is made
    requirements = [parse_requirement(r) for r in ([require] if isinstance(require, str)
                                                     else require)]  # fmt: skip
    out = None if folder is None else folder() if callable(folder) else Path(folder)
    if out is not None:
        start_run_folder(out, m, command)
    with announced(stages):
        combinations = math.prod(len(g.values) for g in parsed)
        if stages is not None and combinations > 1:
            stages(f"{DESIGN_PHASES[0]}: {combinations} combinations")
        result = run_optimize(
            m, risk=risk, grids=parsed, progress=progress, estimate=estimate,
            objectives=objectives,
        )  # fmt: skip
        if time_model != "first-day" and result.optimum["status"] == "found":
            from baretether.design.flown import refine_width

            every = time_model == "averaged-all"
            _averaged_times(m, result, every, out, workers, executor, progress, stages)
            if stages is not None:
                stages("the chosen width flown to the target (averaged model)")
            result.optimum["flown_design"] = refine_width(m, result)
        if requirements and result.optimum["status"] == "found":
            if stages is not None:
                stages(f"{DESIGN_PHASES[2]}: {', '.join(r.text for r in requirements)}")
            result.optimum["requirement"] = _required_design(
                m, result, requirements, [g.field for g in parsed], workers, executor, progress
            )
        if out is not None:
            write_design_results(out, result)
    if result.optimum["status"] == "failed":
        raise ValueError(f"optimization failed: {result.optimum['error']}")
    return DesignRun(m, result, out)


def _check_named(**choices: tuple[str, Sequence[str]]) -> None:
    """ValueError naming the first argument whose value is not one of its choices."""
    for name, (value, allowed) in choices.items():
        if value not in allowed:
            raise ValueError(f"{name} = {value!r}: one of {', '.join(allowed)}")


TIME_MODELS = ("first-day", "averaged", "averaged-all")
"""The optimization's deorbit-time models (:func:`optimize`)."""


def _required_design(
    mission: Mission,
    result: DesignResult,
    requirements: Sequence[Any],
    fields: Sequence[str],
    workers: int,
    executor: Executor | None,
    progress: Callable[[int, int], None] | None,
) -> dict[str, Any]:
    """The lightest design meeting the requirements when flown
    (:func:`baretether.design.requirements.search`), a rule's probability by a sequential
    compliance study of each candidate (into a scratch folder)."""
    import tempfile

    from baretether.design.requirements import search

    def study(design: Mission) -> dict[str, Any]:
        with tempfile.TemporaryDirectory() as scratch:
            run = compliance(
                design, "auto", out=Path(scratch) / "cmp", workers=workers, executor=executor,
                command="optimize --require: a candidate's compliance study",
            )  # fmt: skip
        if run.interrupted:
            raise KeyboardInterrupt
        return dict(run.summary)

    return search(mission, result.table, fields, requirements, study, progress)


def _averaged_times(
    mission: Mission,
    result: DesignResult,
    every: bool,
    folder: Path | None,
    workers: int,
    executor: Executor | None,
    progress: Callable[[int, int], None] | None,
    stages: Stages | None,
) -> None:
    """The averaged model's deorbit of the Π optimum's design and of the Pareto front's designs
    (or ``every`` design: :mod:`baretether.design.flown`), through the one batch path."""
    import tempfile

    from baretether.design.flown import flown_designs, record_flown
    from baretether.studies.scan import SCAN

    prepared, picked = flown_designs(mission, result, every)
    if stages is not None:
        stages(f"{DESIGN_PHASES[1]}: {len(prepared.cases)} designs")
    with tempfile.TemporaryDirectory() as scratch:
        out = folder / "averaged" if folder is not None else Path(scratch) / "averaged"
        run = _batch(
            SCAN, prepared, out=out, workers=workers, executor=executor, progress=progress,
            command="optimize: the averaged model's deorbits",
        )  # fmt: skip
    if run.interrupted:
        raise KeyboardInterrupt
    record_flown(result, run.rows, picked, every)


# ------------------------------------------------------------------------------------------------
# Batches: scans and Monte Carlo


@dataclass
class BatchRun:
    """A study's batch and its folder (``scan_NNNN`` / ``mc_NNNN`` / ``cmp_NNNN``: the prefixes
    of :data:`baretether.studies.registry.STUDIES`)."""

    kind: str
    """The study's prefix: "scan", "mc" or "cmp" (a compliance study)."""
    mission: Mission
    folder: Path
    keys: list[str]
    """The scanned (or drawn) mission keys."""
    rows: list[dict[str, Any]] = field(repr=False)
    """One row per finished case: its number, inputs and key numbers."""
    summary: dict[str, Any] = field(repr=False)
    """As summary.json: the study's statistics (a scan: its table of cases)."""
    total_cases: int = 0
    interrupted: bool = False

    @property
    def study(self) -> Study:
        """The study this batch is (:class:`baretether.studies.study.Study`)."""
        from baretether.studies.registry import study_of

        return study_of(self.kind)

    @property
    def complete(self) -> bool:
        """Every case finished (a sequential study: its verdicts decided; summary.json's)."""
        return bool(self.summary.get("complete")) and not self.interrupted

    @property
    def table(self) -> pd.DataFrame:
        """The finished cases, one row each (inputs, then the study's ``row_keys``)."""
        import pandas as pd

        return pd.DataFrame(self.rows)

    def plot(self, kind: str | None = None) -> Figure:
        """A figure of the batch (one of its study's ``figures``; default: the study's
        preferred one it can draw)."""
        from baretether.io.plots import batch_figures

        figures = batch_figures(self.rows, self.keys, self.study)
        name = kind or next(iter(figures))
        if name not in figures:
            raise ValueError(
                f"figure {name!r}: this batch has {', '.join(figures)} (of {self.study.figures})"
            )
        return figures[name]

    def save(self, project: str | Path = DEFAULT_PROJECT) -> Path:
        """Copy the batch folder into a new numbered folder of ``project``; returns it."""
        from baretether.io import results

        target = results.new_run_folder(Path(project), self.kind)
        shutil.copytree(self.folder, target, dirs_exist_ok=True)
        return target


def run_study(
    kind: str,
    source: Mission | str | Path,
    request: Any,
    overrides: Sequence[str] = (),
    **options: Any,
) -> BatchRun:
    """Run the study ``kind`` (a prefix of :data:`baretether.studies.registry.STUDIES`) on the
    mission with its ``request`` (a scan's ranges, a sample count). Options as :func:`scan`'s."""
    from baretether.studies.registry import study_of

    study = study_of(kind)
    prepared = study.prepare(load_mission(source, overrides), request)
    return _batch(study, prepared, **options)


def scan(
    source: Mission | str | Path,
    params: Sequence[ParamSpec] | Mapping[str, Sequence[float]],
    overrides: Sequence[str] = (),
    **options: Any,
) -> BatchRun:
    """Deorbit every case of a grid over one or two mission keys (their cartesian product).

    Options (also :func:`montecarlo`'s): ``out`` (the folder; default a new ``scan_NNNN`` of
    ``project``), ``project``, ``workers`` (local processes, default 1) or ``executor`` (any
    ``concurrent.futures.Executor``, e.g. a Dask client's), ``resume`` (continue the latest or
    the given folder), ``deadline_years``, ``histories`` (also each case's history as
    ``cases/case_NNNN.csv``), ``progress`` (called with (finished, total) cases), ``command``
    (the run.log line). Each case is written as it finishes; Ctrl-C returns the finished cases
    (``interrupted``). ``stages`` receives the name of each one-off step (:data:`Stages`).
    """
    return run_study("scan", source, params, overrides, **options)


def montecarlo(
    source: Mission | str | Path, samples: int, overrides: Sequence[str] = (), **options: Any
) -> BatchRun:
    """Deorbit ``samples`` cases drawn from the mission's ``[uncertainty]`` (its seed fixes the
    sample; case k's draw does not depend on ``samples``). Options as :func:`scan`'s; the
    summary holds percentiles and the probability of meeting the 5- and 25-year rules (and
    ``deadline_years``)."""
    return run_study("mc", source, samples, overrides, **options)


def compliance(
    source: Mission | str | Path,
    samples: int | str,
    overrides: Sequence[str] = (),
    **options: Any,
) -> BatchRun:
    """The compliance study (:mod:`baretether.studies.compliance`): ``samples`` deorbits, each
    with its own draws of the mission's ``[uncertainty]``, future solar cycles and tape cuts,
    beside the satellite's natural decay in the same drawn environment. Runs on any mission (no
    ``[uncertainty]`` block: the cycles and cuts vary alone); ``samples="auto"``: batches of 20
    until both rules are decided (:mod:`baretether.studies.sequential`). Options as
    :func:`scan`'s; the
    summary holds ``p_within_5_years``/``p_within_25_years``, their 90 % intervals and
    verdicts, the re-entry percentiles, the fraction cut, the collision ledger and the same
    under ``natural``."""
    return run_study("cmp", source, samples, overrides, **options)


def _stops(study: Study, rows: list[dict[str, Any]], batch: int) -> bool:
    """A sequential study's look: only at a whole number of batches (each look spends its own
    share of the error, :mod:`baretether.studies.sequential`)."""
    n = len(rows)
    return bool(n and n % batch == 0 and study.decided and study.decided(rows, batch))


def _looks(todo: list, done: int, batch: int | None) -> list[list]:
    """The cases to run, in parts: all at once, or (a sequential study) up to each multiple of
    ``batch`` finished cases in turn (the looks at n = batch, 2·batch, …; ``done`` already
    finished), plus an empty last part: the look after the last batch."""
    if not batch:
        return [todo]
    parts, start = [], 0
    while start < len(todo):
        size = (done // batch + 1) * batch - done
        parts.append(todo[start : start + size])
        start, done = start + size, done + size
    return [*parts, []]


def _batch(
    study: Study,
    prepared: Prepared,
    *,
    out: str | Path | None = None,
    project: str | Path = DEFAULT_PROJECT,
    workers: int = 1,
    executor: Executor | None = None,
    resume: bool = False,
    deadline_years: float | None = None,
    histories: bool = False,
    progress: Callable[[int, int], None] | None = None,
    command: str | None = None,
    stages: Stages | None = None,
) -> BatchRun:
    """The one batch path: check the first ``checked`` cases, prepare (or check, to resume) the
    folder, build the caches, run the cases, write the tables and figures."""
    from baretether.io import runs
    from baretether.studies.engine import check_cases, prewarm, run_cases

    mission, cases, keys, checked, notes, batch = prepared
    kind = study.prefix
    with announced(stages):
        check_cases(mission, cases[:checked])  # valid missions before any case is computed
        folder = runs.batch_folder(Path(project), kind, Path(out) if out else None, resume)
        runs.prepare_batch_folder(
            folder, mission, cases, resume, command or f"{kind} of {len(cases)} cases (Python API)"
        )
        prewarm(mission)
        pool = None
        todo = runs.pending_cases(folder, cases, resume)
        if executor is None and workers > 1:
            from baretether.pools import capped_workers, process_pool

            workers, note = capped_workers(workers, len(todo))
            if note and stages is not None:
                stages(note)
            if workers > 1:  # its workers end with this process, however it ends
                executor = pool = process_pool(workers)
        interrupted = decided = False
        try:
            writer = runs.CaseWriter(folder, len(cases), len(cases) - len(todo), progress)
            for part in _looks(todo, len(cases) - len(todo), batch):
                if batch and _stops(study, runs.collect(folder), batch):
                    decided = True
                    break
                run_cases(
                    mission, part, executor, writer, keep_histories=histories, runner=study.runner
                )
        except KeyboardInterrupt:
            interrupted = True
        finally:
            if pool is not None:
                pool.shutdown(cancel_futures=True)
        rows = runs.collect(folder)
        with deferred_interrupts() as late:  # the finished cases' tables survive another Ctrl-C
            decided = decided or bool(batch and not interrupted and _stops(study, rows, batch))
            complete = (len(rows) == len(cases) or decided) and not interrupted
            summary = runs.write_batch_results(
                folder, study, keys, rows, len(cases), complete, deadline_years, notes=notes,
                batch=batch,
            )  # fmt: skip
    return BatchRun(
        kind, mission, folder, keys, rows, summary, len(cases), interrupted or late.raised
    )
