"""The one writer of run folders, for the CLI, the web page and the Python API alike.

A deorbit (``run_NNNN``): ``summary.json`` (with the model versions), ``history.csv`` (and
Parquet when pyarrow is installed) and the figures asked for. The folder itself comes from
:func:`baretether.io.results.new_run_folder`, its ``mission.toml`` from
:func:`~baretether.io.results.write_mission`, written before the run so an interrupted run
keeps its inputs. A study's batch of cases (``scan_NNNN``, ``mc_NNNN``, ``cmp_NNNN``: every
:data:`baretether.studies.registry.STUDIES` prefix): the layout below."""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from baretether.cache import report
from baretether.io import results
from baretether.mission.cadence import written_history

if TYPE_CHECKING:
    from baretether.config import Mission
    from baretether.design.optimize import DesignResult
    from baretether.mission.result import DeorbitResult
    from baretether.studies.engine import Case, CaseOutcome
    from baretether.studies.study import Study


def deorbit_record(
    mission: Mission, result: DeorbitResult, tethered: bool = True
) -> dict[str, Any]:
    """The summary a run folder holds: :func:`baretether.mission.summary.deorbit_summary`
    (``tethered`` False: the satellite's natural decay) and the versions of the packages behind
    the models."""
    from baretether.mission.summary import deorbit_summary

    summary = deorbit_summary(mission, result, tethered=tethered)
    summary["versions"] = results.model_versions()
    return summary


def write_deorbit_results(
    folder: Path,
    mission: Mission,
    result: DeorbitResult,
    figures: Sequence[str] = (),
    summary: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Write the results of ``result`` into ``folder`` and return the summary written; draw the
    figures of the kinds in ``figures`` (``io.plots.PLOT_TYPES``; none by default: matplotlib
    costs ~0.8 s of a command's start-up). The summary is of every saved row; the history
    written (and drawn) is at ``numerics.history_rows_per_day`` (mission.cadence)."""
    folder = Path(folder)
    summary = summary if summary is not None else deorbit_record(mission, result)
    columns = written_history(result.columns, mission.numerics.history_rows_per_day)
    # the summary counts every saved point; say what history.csv holds of them
    summary["history_rows_written"] = int(len(columns["time_s"]))
    results.write_history(folder, columns)
    results.write_summary(folder, summary)
    if figures:
        write_figures(folder, columns, summary, figures)
    return summary


def write_figures(
    folder: Path, columns: dict[str, Any], summary: dict[str, Any], kinds: Sequence[str]
) -> list[Path]:
    """A run's figures of the ``kinds`` its history has columns for, into its folder (each
    written as it is drawn; io.plots.plot_many)."""
    from baretether.io.plots import plot_many, plot_types_of

    data = [(Path(folder).name, columns, results.jsonable(summary))]
    drawable = [kind for kind in kinds if kind in plot_types_of(columns, summary)]
    report(f"drawing the run's figures: {', '.join(drawable)}")
    return plot_many(data, [(kind, Path(folder) / kind) for kind in drawable])


# ------------------------------------------------------------------------------------------------
# Batch folders (scan_NNNN, mc_NNNN, cmp_NNNN): one layout for every study, from the CLI, the web
# page and the Python API.
#
#   mission.toml   the base mission, resolved
#   plan.json      the cases (number and overrides; a resume must find the same plan)
#   cases/case_NNNN.json   one row per finished case (inputs and key numbers), written at once
#   cases/case_NNNN.csv    the case's history, when asked (``histories``)
#   cases.csv      the table of cases;  summary.json  kind, parameters, completeness, and the
#                  study's statistics (a scan: its cases);  figures (PNG and SVG)


def pending_cases(folder: Path, cases: list[Case], resume: bool) -> list[Case]:
    """The cases still to run: all of them, or (``resume``) those without a row in
    ``folder/cases``."""
    if not resume:
        return list(cases)
    done = {int(p.stem.split("_")[1]) for p in (Path(folder) / "cases").glob("case_[0-9]*.json")}
    return [c for c in cases if c.index not in done]


class CaseWriter:
    """Writes each finished case into the batch folder at once (its row as
    ``cases/case_NNNN.json``, its history as ``cases/case_NNNN.csv`` when it carries one) and
    reports (finished, total) to ``progress``."""

    def __init__(
        self,
        folder: Path,
        total: int,
        finished: int = 0,
        progress: Callable[[int, int], None] | None = None,
    ):
        self.cases_dir = Path(folder) / "cases"
        self.cases_dir.mkdir(parents=True, exist_ok=True)
        self.total, self.finished, self.progress = total, finished, progress
        if progress:
            progress(finished, total)

    def __call__(self, outcome: CaseOutcome) -> None:
        stem = f"case_{outcome.row['case']:04d}"
        if outcome.history is not None:
            results.write_text_atomic(
                self.cases_dir / f"{stem}.csv", results.history_csv(outcome.history)
            )
        results.write_text_atomic(self.cases_dir / f"{stem}.json", json.dumps(outcome.row))
        self.finished += 1
        if self.progress:
            self.progress(self.finished, self.total)


CASE_ROW_KEYS = ("case", "deorbit_time_days", "reentry_time_days", "status")
"""What every batch's case row holds (a scan's, a Monte Carlo's, a compliance sample's)."""


def collect(folder: Path) -> list[dict[str, Any]]:
    """Every finished case's row, in case order. A case file that is not such a row (damaged,
    empty, binary, another case's) raises :class:`~baretether.io.results.RunFolderError`
    naming it and what to do."""
    paths = sorted((Path(folder) / "cases").glob("case_[0-9]*.json"))
    return sorted((read_case_row(p) for p in paths), key=lambda r: r["case"])


def read_case_row(path: Path) -> dict[str, Any]:
    """One finished case's row (``cases/case_NNNN.json``), checked: a JSON object of case
    NNNN with :data:`CASE_ROW_KEYS`."""
    hint = "delete it and give --resume to run that case again"
    row = _saved_json(path, "case file")
    number = path.stem.partition("_")[2]
    if not isinstance(row.get("case"), int) or str(row["case"]) != str(int(number)):
        raise results.RunFolderError(f"{path}: is not the row of case {int(number)}; {hint}")
    missing = [k for k in CASE_ROW_KEYS if k not in row]
    if missing:
        raise results.RunFolderError(f"{path}: has no {', '.join(missing)}; {hint}")
    return row


def _saved_text(path: Path, kind: str) -> str:
    """A batch folder's own file as text (the guarded reader); RunFolderError naming it."""
    from baretether.user_files import UserFileError, read_text

    try:
        return read_text(path, kind)
    except UserFileError as exc:
        raise results.RunFolderError(str(exc)) from None


def _saved_json(path: Path, kind: str = "run summary") -> dict[str, Any]:
    """A batch folder's own JSON object (plan.json, a case row):
    :func:`~baretether.io.results.read_json_object`, its refusal a RunFolderError."""
    try:
        return results.read_json_object(path, kind)
    except results.ResultFileError as exc:
        raise results.RunFolderError(str(exc)) from None


def batch_folder(project: Path, kind: str, out: Path | None = None, resume: bool = False) -> Path:
    """The folder of a batch: ``out`` if given, else the project's latest ``<kind>_NNNN`` to
    resume, else a new one. Raises RunFolderError when there is nothing to resume, and for an
    ``out`` that holds something but is not resumed (its old cases would mix with the new)."""
    from baretether.studies.registry import study_of

    study_of(kind)  # a study's prefix, or ValueError
    if out is not None:
        out = Path(out)
        held = out.is_dir() and any(p.name != results.CLAIM_FILE for p in out.iterdir())
        if held and not resume:  # only a claim: the folder a caller made for it (the page's)
            raise results.RunFolderError(
                f"--out {out}: the folder exists and is not empty; give --resume to continue "
                "its batch, or choose a new folder"
            )
        return results.chosen_run_folder(out, force=True)
    if resume:
        previous = sorted(Path(project).glob(f"{kind}_[0-9][0-9][0-9][0-9]"))
        if not previous:
            raise results.RunFolderError(f"resume: no {kind}_NNNN folder in {project} to resume")
        return previous[-1]
    return results.new_run_folder(Path(project), kind)


def prepare_batch_folder(
    folder: Path, mission: Mission, cases: list[Case], resume: bool, command: str
) -> None:
    """Write the batch's mission.toml and plan.json (and a run.log line); with ``resume``, first
    check that the folder holds the same mission and the same cases (RunFolderError: why)."""
    from baretether.config import mission_to_toml
    from baretether.studies.engine import plan_difference, plan_of

    results.hold_run_folder(Path(folder))  # two batches never write into one folder
    plan_file = folder / "plan.json"
    saved = folder / "mission.toml"
    if resume and saved.exists() and _saved_text(saved, "mission file") != mission_to_toml(mission):
        raise results.RunFolderError(
            f"resume: {folder} holds a different mission; resume with the same file"
        )
    if resume and plan_file.exists():
        why = plan_difference(_saved_json(plan_file), cases)
        if why:
            raise results.RunFolderError(
                f"resume: {folder} was started with another set of cases: {why}; resume "
                "with the same --samples / --param, or start a new folder"
            )
    elif resume and any((folder / "cases").glob("case_*.json")):
        raise results.RunFolderError(
            f"resume: {folder} has no plan.json (made by an older version); start a new folder"
        )
    results.write_text_atomic(plan_file, json.dumps(plan_of(cases)))
    results.write_mission(folder, mission)
    results.append_log(folder, command)


def write_batch_results(
    folder: Path,
    study: Study,
    keys: Sequence[str],
    rows: list[dict[str, Any]],
    total_cases: int,
    complete: bool,
    deadline_years: float | None = None,
    figures: bool = True,
    notes: Sequence[str] = (),
    batch: int | None = None,
) -> dict[str, Any]:
    """cases.csv, summary.json and the figures of a study's finished rows; returns the summary:
    kind, parameters, completeness and the study's statistics
    (:attr:`~baretether.studies.study.Study.statistics`, given the keys, ``deadline_years`` and
    ``notes``)."""
    from baretether.studies.study import StudyFacts

    names = ["case", *keys, *study.row_keys]
    lines = [",".join(names)] + [",".join(str(r.get(n, "")) for n in names) for r in rows]
    results.write_text_atomic(folder / "cases.csv", "\n".join(lines) + "\n")
    summary: dict[str, Any] = {
        "kind": study.prefix,
        "parameters": list(keys),
        "complete": complete,
        "total_cases": total_cases,
        "finished_cases": len(rows),
    }
    facts = StudyFacts(list(keys), deadline_years, list(notes), batch)
    summary.update(study.statistics(rows, facts))
    summary["versions"] = results.model_versions()
    results.write_summary(folder, summary)
    results.append_log(folder, f"{len(rows)} of {total_cases} cases finished")
    if rows and figures:
        from baretether.io.plots import plot_batch

        report("drawing the batch's figures")
        plot_batch(rows, list(keys), folder, study)
    return summary


# ------------------------------------------------------------------------------------------------
# Optimization folders (opt_NNNN)


def start_run_folder(folder: Path, mission: Mission, command: str) -> None:
    """A run's inputs, written before it computes (an interrupted run keeps them): the resolved
    mission.toml and the first run.log line. The folder is locked for this process first
    (:func:`baretether.io.results.hold_run_folder`): two runs never write into one folder."""
    results.hold_run_folder(Path(folder))
    results.write_mission(folder, mission)
    results.append_log(folder, command)


def write_design_results(folder: Path, result: DesignResult) -> dict[str, Any]:
    """An optimization's results: designs.csv (every evaluated design), pareto.csv (the
    non-dominated ones in t_d, N_c, m_T/M_s), optimum.json (the optimum, the notes, the model
    versions, the profile's f_τ and altitudes) and the design figures (manual Figs. 12–14 and
    the Pareto projections). Returns the optimum as written."""
    from baretether.io.plots import plot_design

    results.write_text_atomic(folder / "designs.csv", results.history_csv(result.table))
    front = {k: v[result.table["pareto"]] for k, v in result.table.items() if k != "pareto"}
    results.write_text_atomic(folder / "pareto.csv", results.history_csv(front))
    optimum = dict(
        result.optimum,
        notes=result.notes,
        versions=results.model_versions(),
        f_tau=result.profiles.f_tau.tolist(),
        altitudes_km=(result.profiles.altitudes_m / 1e3).tolist(),
    )
    optimum = results.jsonable(optimum)
    results.write_text_atomic(folder / "optimum.json", json.dumps(optimum, indent=2) + "\n")
    report("drawing the design figures (manual Figs. 12–14)")
    plot_design(result, folder)
    return optimum


@dataclass(frozen=True)
class BatchFolder:
    """A batch folder read back (``show``, ``plot``): what :class:`baretether.api.BatchRun`
    holds, without the mission object."""

    kind: str
    folder: Path
    keys: list[str]
    rows: list[dict[str, Any]]
    summary: dict[str, Any]
    total_cases: int
    interrupted: bool

    @property
    def study(self) -> Study:
        """The study this batch is."""
        from baretether.studies.registry import study_of

        return study_of(self.kind)


def batch_view(folder: Path) -> BatchFolder:
    """The batch in ``folder``: its summary and every finished case."""
    summary = results.read_summary(folder)
    rows = collect(folder)
    return BatchFolder(
        summary["kind"],
        Path(folder),
        list(summary.get("parameters", [])),
        rows,
        summary,
        int(summary.get("total_cases", len(rows))),
        not summary.get("complete", False),
    )
