"""Run folders and their files: resolved mission, history table, summary, log.

A project folder (default ``./baretether-runs``) holds numbered runs (``run_0001`` for deorbits,
``opt_0001`` for optimizations); a number is never reused, so nothing is overwritten. Every file
is written atomically (:mod:`baretether._fs`).
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from datetime import UTC, datetime
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

from baretether._fs import write_text_atomic
from baretether.config import Mission, mission_to_toml

__all__ = ["write_text_atomic"]  # re-exported for callers writing extra run files


RUN_KINDS = ("run", "opt", "scan", "mc", "cmp")
"""Folder prefixes: a deorbit, an optimization, a scan, a Monte Carlo sample."""


class RunFolderError(ValueError):
    """A run folder that cannot be used (the message says why and what to do)."""


def chosen_run_folder(folder: Path, force: bool = False) -> Path:
    """The run folder a user named (``--out``): created if missing; an existing non-empty folder
    is refused unless ``force`` (a run is never overwritten by accident), and so is a file."""
    if folder.is_file():
        raise RunFolderError(f"--out {folder}: is a file, not a folder")
    if folder.is_dir() and any(folder.iterdir()) and not force:
        raise RunFolderError(
            f"--out {folder}: the folder exists and is not empty (another run?); choose a new "
            "folder, or give --force to write into it"
        )
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise RunFolderError(f"--out {folder}: cannot be created ({exc.strerror})") from None
    return folder


def new_run_folder(project: Path, prefix: str = "run") -> Path:
    """Create and return the next free ``<prefix>_NNNN`` folder in ``project``."""
    project.mkdir(parents=True, exist_ok=True)
    numbers = [
        int(p.name.split("_")[-1])
        for p in project.glob(f"{prefix}_[0-9][0-9][0-9][0-9]")
        if p.name.split("_")[-1].isdigit()
    ]
    n = max(numbers, default=0) + 1
    while True:
        folder = project / f"{prefix}_{n:04d}"
        try:
            folder.mkdir()  # atomic: two processes never get the same folder
            return folder
        except FileExistsError:
            n += 1


def model_versions() -> dict[str, str]:
    """Versions of baretether and the packages behind its models."""
    out = {}
    for name in ("baretether", "numpy", "scipy", "numba", "ppigrf", "PyIRI", "pymsis"):
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def history_csv(columns: dict[str, np.ndarray]) -> str:
    """The history as CSV text: a header of column names (units in the names), then rows."""
    names = list(columns)
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="\n").writerow(names)
    data = np.column_stack([np.asarray(columns[n], dtype=float) for n in names])
    # one format for the whole row: 4× faster than a csv writer over formatted cells (issue 19)
    line = ",".join(["%.10g"] * len(names))
    buffer.write("".join(line % tuple(row) + "\n" for row in data.tolist()))
    return buffer.getvalue()


def write_history(folder: Path, columns: dict[str, np.ndarray]) -> None:
    """history.csv, and history.parquet when pyarrow is installed."""
    write_text_atomic(folder / "history.csv", history_csv(columns))
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return
    table = pa.table({k: np.asarray(v, dtype=float) for k, v in columns.items()})
    tmp = folder / ".history.parquet.tmp"
    pq.write_table(table, tmp)
    os.replace(tmp, folder / "history.parquet")


def jsonable(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [jsonable(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, datetime):
        return value.isoformat()
    return value


def write_summary(folder: Path, summary: dict[str, Any]) -> None:
    write_text_atomic(folder / "summary.json", json.dumps(jsonable(summary), indent=2) + "\n")


def write_mission(folder: Path, mission: Mission) -> None:
    write_text_atomic(folder / "mission.toml", mission_to_toml(mission))


def append_log(folder: Path, line: str) -> None:
    """Append a time-stamped line to run.log (appends are not atomic, nothing depends on them)."""
    stamp = datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ")
    with open(folder / "run.log", "a", encoding="utf-8") as handle:
        handle.write(f"{stamp} {line}\n")


def read_summary(folder: Path) -> dict[str, Any]:
    return json.loads((folder / "summary.json").read_text(encoding="utf-8"))


class ResultFileError(ValueError):
    """A run folder's summary.json / optimum.json is missing or not a JSON object."""


def read_result(folder: Path) -> tuple[str, dict[str, Any]]:
    """(file name, contents) of a run's result: summary.json, else optimum.json. Raises
    :class:`ResultFileError` naming the file when neither exists or it cannot be read."""
    for name in ("summary.json", "optimum.json"):
        path = Path(folder) / name
        if not path.exists() and not path.is_symlink():
            continue
        if path.is_symlink():  # it could point anywhere: a run's results are its own files
            raise ResultFileError(f"{path} is a symbolic link: not read")
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise ResultFileError(
                f"{path} is not readable JSON ({exc.__class__.__name__})"
            ) from None
        if not isinstance(data, dict):
            raise ResultFileError(f"{path} is not a JSON object")
        return name, data
    raise ResultFileError(f"{folder} has no summary (the run did not finish writing)")


def read_history(folder: Path, name: str = "history.csv") -> dict[str, np.ndarray]:
    """The history columns of a run, by name (as written by :func:`write_history`)."""
    path = Path(folder) / name
    with open(path, encoding="utf-8") as handle:
        header = handle.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return with_current_names({key: data[:, k] for k, key in enumerate(header)})


def with_current_names(columns: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """A history written before the diagnostics registry (2026-12-18) in today's names
    (mission/diagnostics.py: one name, one quantity): ``current_flows`` and
    ``current_fraction`` are ``current_on_fraction``; ``dr_dt_m_s`` was DROMO's radial speed
    (``radial_speed_m_s``, a history with field components) or the averaged model's da/dt
    (``da_dt_m_s``); the averaged model's ``I_av_A`` was the mean of |I_av| (``abs_I_av_A``).
    A history is old when it has ``current_flows`` or ``current_fraction`` (every deorbit
    history before wrote one); any other is returned as it is."""
    old_names = [name for name in ("current_flows", "current_fraction") if name in columns]
    if not old_names:
        return columns
    out = dict(columns)
    propagated = "B_x_nT" in out  # DROMO keeps the field's components; the averaged models not
    out["current_on_fraction"] = out.pop(old_names[0])
    if "dr_dt_m_s" in out:
        out["radial_speed_m_s" if propagated else "da_dt_m_s"] = out.pop("dr_dt_m_s")
    if "I_av_A" in out:
        out["abs_I_av_A"] = np.abs(out["I_av_A"])
    return out


def list_runs(project: Path) -> list[Path]:
    """Run folders of a project, every kind (run_, opt_, scan_, mc_), in order."""
    if not project.is_dir():
        return []
    # a symlinked folder is not a run of this project (it may point anywhere)
    return sorted(
        p
        for p in project.iterdir()
        if p.is_dir() and not p.is_symlink() and p.name.split("_")[0] in RUN_KINDS
    )
