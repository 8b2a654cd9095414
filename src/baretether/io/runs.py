"""The one writer of a deorbit's results into a run folder, for the CLI, the web page and the
Python API alike: ``summary.json`` (with the model versions), ``history.csv`` (and Parquet when
pyarrow is installed) and the figures asked for. The folder itself comes from
:func:`baretether.io.results.new_run_folder`, its ``mission.toml`` from
:func:`~baretether.io.results.write_mission`, written before the run so an interrupted run
keeps its inputs."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from baretether.config import Mission
from baretether.io import results
from baretether.mission.result import DeorbitResult


def deorbit_record(mission: Mission, result: DeorbitResult) -> dict[str, Any]:
    """The summary a run folder holds: :func:`baretether.mission.summary.deorbit_summary` and
    the versions of the packages behind the models."""
    from baretether.mission.summary import deorbit_summary

    summary = deorbit_summary(mission, result)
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
    costs ~0.8 s of a command's start-up)."""
    folder = Path(folder)
    summary = summary if summary is not None else deorbit_record(mission, result)
    results.write_history(folder, result.columns)
    results.write_summary(folder, summary)
    if figures:
        from baretether.io.plots import plot_runs

        data = [(folder.name, result.columns, results.jsonable(summary))]
        for kind in figures:
            plot_runs(data, kind, folder / kind)
    return summary
