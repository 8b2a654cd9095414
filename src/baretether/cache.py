"""On-disk cache for expensive set-up (current tables, ionosphere grids, ...).

Each entry is an ``.npz`` file named by the SHA-256 of its inputs (a JSON-able dict that includes
a version string of the code that builds it), under ``$BARETETHER_CACHE`` or the user cache folder
(``$XDG_CACHE_HOME/baretether``, default ``~/.cache/baretether``). Entries are written atomically,
so concurrent workers never read a half-written file. A corrupt or truncated entry (the zip
container's CRC-32 of every array is checked on load) is reported and rebuilt.

Long builds announce themselves: :func:`set_reporter` installs a function that receives a
message when a labelled entry starts building (the CLI shows it beside its progress bar).
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import zipfile
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from baretether.io.atomic import write_bytes_atomic

_reporter: Callable[[str], None] | None = None


def set_reporter(report: Callable[[str], None] | None) -> Callable[[str], None] | None:
    """Install the function that receives cache messages; returns the previous one."""
    global _reporter
    previous, _reporter = _reporter, report
    return previous


def report(message: str) -> None:
    """Send a message to the installed reporter (nothing when none is installed)."""
    if _reporter is not None:
        _reporter(message)


def cache_dir() -> Path:
    """The cache folder (created on first use)."""
    base = os.environ.get("BARETETHER_CACHE")
    if base:
        path = Path(base)
    else:
        xdg = os.environ.get("XDG_CACHE_HOME")
        path = (Path(xdg) if xdg else Path.home() / ".cache") / "baretether"
    path.mkdir(parents=True, exist_ok=True)
    return path


def cache_key(kind: str, inputs: Mapping[str, Any]) -> str:
    """A stable file stem for ``inputs`` (sorted JSON, SHA-256)."""
    text = json.dumps({"kind": kind, **inputs}, sort_keys=True, default=str)
    return f"{kind}-{hashlib.sha256(text.encode()).hexdigest()[:20]}"


def cached_arrays(
    kind: str,
    inputs: Mapping[str, Any],
    build: Callable[[], Mapping[str, np.ndarray]],
    label: str | None = None,
    single: bool = False,
) -> dict[str, np.ndarray]:
    """Load the arrays cached for (kind, inputs), or build, store and return them; ``label``
    names a long build in the messages sent to the reporter; ``single`` keeps one entry of the
    kind (older versions are deleted when a new one is written)."""
    path = cache_dir() / f"{cache_key(kind, inputs)}.npz"
    if path.exists():
        try:
            with np.load(path) as data:
                return {name: data[name] for name in data.files}
        except (OSError, ValueError, zipfile.BadZipFile, EOFError):
            path.unlink(missing_ok=True)
            report(f"cache entry {path.name} is corrupt: rebuilding it")
    if label:
        report(f"building the {label} cache (once)")
    arrays = {name: np.asarray(value) for name, value in build().items()}
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    write_bytes_atomic(path, buffer.getvalue())
    if single:
        for older in cache_dir().glob(f"{kind}-*.npz"):
            if older != path:
                older.unlink(missing_ok=True)
    return arrays


_shared: dict[str, dict[str, np.ndarray]] = {}


def shared_arrays(
    kind: str,
    inputs: Mapping[str, Any],
    build: Callable[[], Mapping[str, np.ndarray]],
    label: str,
    convert: Callable[[dict[str, np.ndarray]], dict[str, np.ndarray]],
) -> dict[str, np.ndarray]:
    """The arrays of a single-entry kind (the environment representations): cached on disk by
    :func:`cached_arrays` (``single=True``), loaded and ``convert``-ed once per process, then
    shared by every caller."""
    key = cache_key(kind, inputs)
    if key not in _shared:
        _shared[key] = convert(cached_arrays(kind, inputs, build, label=label, single=True))
    return _shared[key]


def forget_shared() -> None:
    """Drop the in-process copies of :func:`shared_arrays` (benchmarks time a fresh load)."""
    _shared.clear()
