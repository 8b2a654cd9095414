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
from baretether.studies.registry import STUDIES

__all__ = ["write_text_atomic"]  # re-exported for callers writing extra run files


RUN_KINDS = ("run", "opt")
"""Folder prefixes besides the studies': a deorbit, an optimization."""


def run_kinds() -> tuple[str, ...]:
    """Every folder prefix: :data:`RUN_KINDS` and each study's (a scan, a Monte Carlo sample, a
    compliance study: :data:`baretether.studies.registry.STUDIES`)."""
    return (*RUN_KINDS, *STUDIES)


class RunFolderError(ValueError):
    """A run folder that cannot be used (the message says why and what to do)."""


CLAIM_FILE = ".claim"
"""The file whose exclusive creation claims a run folder (it holds the claimant's pid); the
process writing into the folder also holds an advisory lock on it (released when it ends, however
it ends), so a second run into the same folder is refused while the first one lives."""

_held_claims: dict[Path, int] = {}  # folder → descriptor of its locked claim file (this process)


def chosen_run_folder(folder: Path, force: bool = False) -> Path:
    """The run folder a user named (``--out``): created if missing and claimed at once
    (:data:`CLAIM_FILE`, exclusive create: of two runs started together into one folder, one
    gets it and the other is refused); an existing non-empty folder is refused unless ``force``
    (a run is never overwritten by accident), and so is a file. With ``force``, a folder that
    a living run is writing into is still refused."""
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
    claim_run_folder(folder, take_over=force)
    return folder


def claim_run_folder(folder: Path, take_over: bool = False) -> None:
    """Claim ``folder`` for this process (module doc of :data:`CLAIM_FILE`): create its claim
    file exclusively, or with ``take_over`` use one a finished run left; then lock it. Raises
    :class:`RunFolderError` when another run has claimed it (or, ``take_over``, holds it now).
    A folder this process already holds is simply kept."""
    key = Path(folder).resolve()
    if key in _held_claims:
        return
    path = key / CLAIM_FILE
    try:
        key.mkdir(parents=True, exist_ok=True)
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
    except FileExistsError:
        if not take_over:
            raise RunFolderError(
                f"--out {folder}: another run has claimed this folder; choose a new folder, or "
                "give --force once that run has ended"
            ) from None
        fd = os.open(path, os.O_WRONLY)
    except OSError as exc:
        raise RunFolderError(f"--out {folder}: cannot be claimed ({exc.strerror})") from None
    if not _lock(fd):
        os.close(fd)
        raise RunFolderError(
            f"--out {folder}: another run is writing into this folder now; wait for it to end "
            "or choose a new folder"
        )
    os.ftruncate(fd, 0)
    os.write(fd, f"{os.getpid()}\n".encode())
    _held_claims[key] = fd


def hold_run_folder(folder: Path) -> None:
    """Lock the claim of a folder this process is about to write a run into (made by
    :func:`new_run_folder` or :func:`chosen_run_folder`, here or in the process that asked
    for the run: a web job's); a folder without a claim is claimed now. Raises
    :class:`RunFolderError` when another living run holds it."""
    claim_run_folder(folder, take_over=True)


def release_run_folder(folder: Path) -> None:
    """Give up this process's lock on ``folder`` (a long-lived process after a run)."""
    fd = _held_claims.pop(Path(folder).resolve(), None)
    if fd is not None:
        os.close(fd)


def _lock(fd: int) -> bool:
    """An exclusive, non-blocking advisory lock on ``fd`` (True where locks do not exist)."""
    try:
        import fcntl
    except ImportError:  # not POSIX: the exclusive create alone
        return True
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        return False
    return True


def new_run_folder(project: Path, prefix: str = "run") -> Path:
    """Create and return the next free ``<prefix>_NNNN`` folder in ``project``, with its claim
    file (not locked: the process that writes the run locks it, :func:`hold_run_folder`)."""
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
        except FileExistsError:
            n += 1
            continue
        (folder / CLAIM_FILE).write_text(f"{os.getpid()}\n")
        return folder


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


class ResultFileError(ValueError):
    """A run folder's summary.json / optimum.json / history is missing, damaged or not what it
    should be (the message names the file)."""


def read_summary(folder: Path) -> dict[str, Any]:
    """A run's summary.json (:func:`read_json_object`)."""
    return read_json_object(Path(folder) / "summary.json")


def read_json_object(path: Path, kind: str = "run summary") -> dict[str, Any]:
    """A JSON object the project wrote (a summary, an optimum, a plan, a case row), read by the
    guarded reader as a ``kind`` (a summary: a regular file of at most 16 MiB), no link
    followed. Raises :class:`ResultFileError` naming the file when it is missing, a link,
    damaged, nested without bound or not an object."""
    from baretether.user_files import MAX_NESTING, UserFileError, nesting_depth, read_text

    if path.is_symlink():  # it could point anywhere: a run's results are its own files
        raise ResultFileError(f"{path} is a symbolic link: not read")
    try:
        data = json.loads(read_text(path, kind))
    except UserFileError as exc:
        raise ResultFileError(str(exc)) from None
    except (json.JSONDecodeError, RecursionError) as exc:
        raise ResultFileError(f"{path} is not readable JSON ({exc.__class__.__name__})") from None
    if not isinstance(data, dict):
        raise ResultFileError(f"{path} is not a JSON object")
    if nesting_depth(data) > MAX_NESTING:
        raise ResultFileError(f"{path} is nested deeper than {MAX_NESTING} levels: not a {kind}")
    return data


def read_result(folder: Path) -> tuple[str, dict[str, Any]]:
    """(file name, contents) of a run's result: summary.json, else optimum.json. Raises
    :class:`ResultFileError` naming the file when neither exists or it cannot be read."""
    for name in ("summary.json", "optimum.json"):
        path = Path(folder) / name
        if not path.exists() and not path.is_symlink():
            continue
        return name, summary_in_current_names(read_json_object(path))
    raise ResultFileError(f"{folder} has no summary (the run did not finish writing)")


def summary_in_current_names(summary: dict[str, Any]) -> dict[str, Any]:
    """A deorbit's or an optimum's summary written before issue 38 (2026-12-24) in today's
    names: its ``cut_probability`` was the expected number of cuts N_c (``expected_cuts``),
    the probability being 1 − e^(−N_c); its ``final-altitude`` status was the end of the run
    at the final altitude (such a run never went on to re-entry)."""
    if "cut_probability" not in summary or "expected_cuts" in summary or "kind" in summary:
        return summary
    out = dict(summary)
    n_c = out["cut_probability"]
    if isinstance(n_c, int | float) and not isinstance(n_c, bool):
        out["expected_cuts"] = float(n_c)
        out["cut_probability"] = -math.expm1(-float(n_c))
    return out


def read_history(folder: Path, name: str = "history.csv") -> dict[str, np.ndarray]:
    """The history columns of a run, by name (as written by :func:`write_history`)."""
    from baretether.user_files import UserFileError, read_text

    path = Path(folder) / name
    if path.is_symlink():
        raise ResultFileError(f"{path} is a symbolic link: not read")
    try:
        text = read_text(path, "run history")
    except UserFileError as exc:
        raise ResultFileError(str(exc)) from None
    first, _, body = text.partition("\n")
    header = first.strip().split(",")
    if not first.strip() or not all(header):
        raise ResultFileError(f"{path}: has no header of column names (damaged?)")
    if not body.strip():
        raise ResultFileError(f"{path}: has a header and no rows")
    try:
        data = np.loadtxt(io.StringIO(body), delimiter=",", ndmin=2)
    except ValueError as exc:
        raise ResultFileError(f"{path}: is not a table of numbers ({_first_line(exc)})") from None
    if data.size == 0:
        raise ResultFileError(f"{path}: has a header and no rows")
    if data.shape[1] != len(header):
        raise ResultFileError(
            f"{path}: its rows have {data.shape[1]} values, its header {len(header)} names"
        )
    return with_current_names({key: data[:, k] for k, key in enumerate(header)})


def _first_line(exc: BaseException) -> str:
    text = str(exc).splitlines()[0] if str(exc) else exc.__class__.__name__
    return text if len(text) <= 100 else text[:97] + "..."


def with_current_names(columns: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """A history written by an older version in today's names (mission/columns.py: one name,
    one quantity). Before the diagnostics registry (2026-12-18): ``current_flows`` and
    ``current_fraction`` are ``current_on_fraction``; ``dr_dt_m_s`` was DROMO's radial speed
    (``radial_speed_m_s``, a history with field components) or the averaged model's da/dt
    (``da_dt_m_s``); the averaged model's ``I_av_A`` was the mean of |I_av| (``abs_I_av_A``).
    Before the column schema (2026-12-23): the averaged model's ``altitude_km`` (a − R_E) is
    ``mean_altitude_km``. Before issue 38 (2026-12-24): ``cut_probability`` was the accumulated
    expected number of cuts N_c (``expected_cuts``). Any other history is returned as it is."""
    propagated = "B_x_nT" in columns  # DROMO keeps the field's components; the averaged not
    old_names = [name for name in ("current_flows", "current_fraction") if name in columns]
    averaged_altitude = not propagated and "altitude_km" in columns
    old_cuts = "cut_probability" in columns and "expected_cuts" not in columns
    if not old_names and not averaged_altitude and not old_cuts:
        return columns
    out = dict(columns)
    if old_cuts:
        out["expected_cuts"] = out.pop("cut_probability")
    if old_names:
        out["current_on_fraction"] = out.pop(old_names[0])
        if "dr_dt_m_s" in out:
            out["radial_speed_m_s" if propagated else "da_dt_m_s"] = out.pop("dr_dt_m_s")
        if "I_av_A" in out:
            out["abs_I_av_A"] = np.abs(out["I_av_A"])
    if averaged_altitude and "mean_altitude_km" not in out:
        out["mean_altitude_km"] = out.pop("altitude_km")
    return out


def list_runs(project: Path) -> list[Path]:
    """Run folders of a project, every kind (run_, opt_, scan_, mc_), in order."""
    if not project.is_dir():
        return []
    # a symlinked folder is not a run of this project (it may point anywhere)
    return sorted(
        p
        for p in project.iterdir()
        if p.is_dir() and not p.is_symlink() and p.name.split("_")[0] in run_kinds()
    )
