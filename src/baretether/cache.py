"""On-disk cache for expensive set-up (current tables, ionosphere grids, ...).

Each entry is an ``.npz`` file named by the SHA-256 of its inputs (a JSON-able dict that includes
a version string of the code that builds it), under ``$BARETETHER_CACHE`` or the user cache folder
(``$XDG_CACHE_HOME/baretether``, default ``~/.cache/baretether``). Entries are written atomically,
so concurrent workers never read a half-written file. A corrupt or truncated entry (the zip
container's CRC-32 of every array is checked on load) is reported and rebuilt.

A build holds a lock on its entry (``.<key>.lock`` beside it, :func:`building`): a second
process that needs the same entry meanwhile (another worker of a batch or of the test suite, a
second command) waits for it and loads it instead of building it again.

Long builds announce themselves: :func:`set_reporter` installs a function that receives a
message when a labelled entry starts building (the CLI shows it beside its progress bar).

The environment tables (:func:`shared_arrays`) are kept in the form the kernels use, one ``.npy``
file per array in a ``<key>.mapped`` folder, and loaded by one copy from a memory map: 0.1 s a
process instead of 0.29 s to read the zipped float16 copy and convert it (issue 19). A copy, not
the map itself: the kernels' scattered look-ups on a file map go through 4 KB pages (no
transparent huge pages for files) and were measured ~12 % slower (A/B, same process), which
a long mission pays many times over.

The folder is bounded: after each new entry, the least recently used entries beyond
``$BARETETHER_CACHE_LIMIT_MB`` (default 2048 MB) are removed, never one this process has used;
numba's compiled kernels live in ``numba/<sources hash>`` and count as one entry per hash.
:func:`cache_entries` and :func:`clear_cache` are ``baretether cache info`` and ``clear``.
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import json
import math
import os
import shutil
import zipfile
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from baretether._fs import write_bytes_atomic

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
    _in_use.add(path)
    arrays = _load_npz(path)
    if arrays is not None:
        return arrays
    with building(path, label):
        arrays = _load_npz(path)  # built by another process while this one waited
        return arrays if arrays is not None else _build_npz(path, kind, build, label, single)


@contextlib.contextmanager
def building(entry: Path, label: str | None = None):
    """Hold the build lock of a cache entry (module doc); ``label``: a wait for another
    process's build is named (it can take half a minute)."""
    from filelock import FileLock, Timeout

    lock = FileLock(str(entry.parent / f".{entry.name}.lock"))
    try:
        lock.acquire(timeout=0)
    except Timeout:
        if label:
            report(f"waiting for the {label} cache: another process is building it")
        lock.acquire()
    try:
        yield
    finally:
        lock.release()


def shared_entry_exists(kind: str, inputs: Mapping[str, Any]) -> bool:
    """Whether the mapped entry of :func:`shared_arrays` (kind, inputs) is in the cache."""
    return (cache_dir() / f"{cache_key(kind, inputs)}.mapped").is_dir()


def _load_npz(path: Path) -> dict[str, np.ndarray] | None:
    """The arrays of an entry, or None when it is missing or corrupt (then removed)."""
    if not path.exists():
        return None
    try:
        with np.load(path) as data:
            arrays = {name: data[name] for name in data.files}
        _touch(path)
        return arrays
    except (OSError, ValueError, zipfile.BadZipFile, EOFError):
        path.unlink(missing_ok=True)
        report(f"cache entry {path.name} is corrupt: rebuilding it")
        return None


def _build_npz(
    path: Path,
    kind: str,
    build: Callable[[], Mapping[str, np.ndarray]],
    label: str | None,
    single: bool,
) -> dict[str, np.ndarray]:
    if label:
        report(f"building the {label} cache (once)")
    arrays = {name: np.asarray(value) for name, value in build().items()}
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)  # type: ignore[arg-type]  # the stub: a key may be allow_pickle
    write_bytes_atomic(path, buffer.getvalue())
    if single:
        for older in cache_dir().glob(f"{kind}-*.npz"):
            if older != path:
                older.unlink(missing_ok=True)
    evict()
    return arrays


_shared: dict[str, dict[str, np.ndarray]] = {}


def shared_arrays(
    kind: str,
    inputs: Mapping[str, Any],
    build: Callable[[], Mapping[str, np.ndarray]],
    label: str,
    convert: Callable[[dict[str, np.ndarray]], dict[str, np.ndarray]],
) -> dict[str, np.ndarray]:
    """The arrays of a single-entry kind (the environment representations), ``convert``-ed to
    the form the kernels use and loaded from the cache (module doc), once per process,
    then shared by every caller. Built by ``build`` (stored by :func:`cached_arrays` first, so
    an interrupted conversion never repeats the build); a truncated or unreadable mapped entry
    is reported and made again."""
    key = cache_key(kind, inputs)
    if key not in _shared:
        folder = cache_dir() / f"{key}.mapped"
        _in_use.add(folder)
        arrays = _load_mapped(folder)
        if arrays is None:
            with building(folder, label):
                arrays = _load_mapped(folder)  # made by another process while this one waited
                if arrays is None:
                    arrays = _make_mapped(folder, key, kind, inputs, build, label, convert)
        else:
            _touch(folder)
        _shared[key] = arrays
    return _shared[key]


def _make_mapped(
    folder: Path,
    key: str,
    kind: str,
    inputs: Mapping[str, Any],
    build: Callable[[], Mapping[str, np.ndarray]],
    label: str,
    convert: Callable[[dict[str, np.ndarray]], dict[str, np.ndarray]],
) -> dict[str, np.ndarray]:
    """Build (or load from its .npz) the arrays of a mapped entry, write the mapped copy and
    read it back; the .npz and older mapped entries of the kind are removed."""
    stored = cached_arrays(kind, inputs, build, label=label, single=True)
    _write_mapped(folder, convert(stored))
    (cache_dir() / f"{key}.npz").unlink(missing_ok=True)  # the mapped copy replaces it
    for older in cache_dir().glob(f"{kind}-*.mapped"):
        if older != folder:
            shutil.rmtree(older, ignore_errors=True)
    arrays = _load_mapped(folder)
    if arrays is None:
        raise OSError(f"cache entry {folder} cannot be read back after writing it")
    evict()
    return arrays


def _load_mapped(folder: Path) -> dict[str, np.ndarray] | None:
    """The arrays of a mapped entry, copied into memory (module doc), or None when it is
    missing; a damaged one (sizes off, unreadable) is reported and removed."""
    index = folder / "index.json"
    if not index.exists():
        return None
    try:
        names = json.loads(index.read_text())
        arrays = {}
        for name, shape in names.items():
            mapped = np.load(folder / f"{name}.npy", mmap_mode="r")
            if list(mapped.shape) != shape:
                raise ValueError(f"{name}: shape {mapped.shape}, index says {shape}")
            arrays[name] = np.array(mapped)  # anonymous memory (huge pages), writable for numba
            del mapped
        return arrays
    except (OSError, ValueError, json.JSONDecodeError) as exc:
        report(f"cache entry {folder.name} is damaged ({exc}): making it again")
        shutil.rmtree(folder, ignore_errors=True)
        return None


def _write_mapped(folder: Path, arrays: Mapping[str, np.ndarray]) -> None:
    """One .npy per array and an index of their shapes, in a folder renamed into place at the
    end: readers see a whole entry or none."""
    tmp = folder.with_name(f".{folder.name}.{os.getpid()}.tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    for name, array in arrays.items():
        np.save(tmp / f"{name}.npy", np.ascontiguousarray(array))
    index = {name: list(np.shape(array)) for name, array in arrays.items()}
    (tmp / "index.json").write_text(json.dumps(index))
    try:
        os.rename(tmp, folder)
    except OSError:  # another process got there first: keep its entry
        shutil.rmtree(tmp, ignore_errors=True)


def forget_shared() -> None:
    """Drop the in-process copies of :func:`shared_arrays` (benchmarks time a fresh load)."""
    _shared.clear()


# -- the folder's size: least-recently-used eviction, info and clear -------------------------

DEFAULT_LIMIT_MB = 2048.0
_in_use: set[Path] = set()


def _touch(path: Path) -> None:
    """Mark an entry used now (its modification time is its last use)."""
    with contextlib.suppress(OSError):
        os.utime(path)


def limit_bytes() -> float:
    """The folder's size limit: ``$BARETETHER_CACHE_LIMIT_MB`` (MB), default 2048 MB."""
    text = os.environ.get("BARETETHER_CACHE_LIMIT_MB", "")
    try:
        value = float(text) if text else DEFAULT_LIMIT_MB
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value >= 0.0):
        report(
            f"$BARETETHER_CACHE_LIMIT_MB = {text!r} is not a size in MB (a number ≥ 0): "
            f"using {DEFAULT_LIMIT_MB:.0f} MB"
        )
        value = DEFAULT_LIMIT_MB
    return value * 1e6


def _size(path: Path) -> int:
    if path.is_dir() and not path.is_symlink():
        return sum(p.stat().st_size for p in path.rglob("*") if p.is_file())
    return path.stat().st_size


def cache_entries() -> list[dict[str, Any]]:
    """Every entry of the folder, least recently used first: path, kind (the name before its
    hash; ``numba`` for compiled kernels), size [bytes], last use (POSIX time)."""
    root = cache_dir()
    paths = [p for p in root.iterdir() if p.name != "numba" and not p.name.startswith(".")]
    if (root / "numba").is_dir():
        paths += [p for p in (root / "numba").iterdir() if p.is_dir()]
    entries = []
    for path in paths:
        try:
            kind = "numba" if path.parent.name == "numba" else path.name.rsplit("-", 1)[0]
            entries.append(
                {"path": path, "kind": kind, "bytes": _size(path), "used": path.stat().st_mtime}
            )
        except OSError:  # removed meanwhile by another process
            continue
    return sorted(entries, key=lambda e: e["used"])


def _remove(path: Path) -> None:
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path, ignore_errors=True)
    else:
        path.unlink(missing_ok=True)


def evict() -> list[Path]:
    """Remove least recently used entries until the folder fits its limit; entries this
    process uses (and the running kernels' numba folder) are kept. Returns what was removed."""
    entries = cache_entries()
    total = sum(e["bytes"] for e in entries)
    limit = limit_bytes()
    from baretether.jit import kernel_cache_folder

    current_numba = os.environ.get("NUMBA_CACHE_DIR") or str(kernel_cache_folder())
    removed = []
    for entry in entries:
        if total <= limit:
            break
        path = entry["path"]
        if path in _in_use or str(path) == current_numba:
            continue
        _remove(path)
        removed.append(path)
        total -= entry["bytes"]
    if removed:
        report(f"cache over {limit / 1e6:.0f} MB: removed {len(removed)} least recently used")
    return removed


def clear_cache(kind: str | None = None) -> tuple[int, int]:
    """Remove every entry (or those of one kind); returns (entries, bytes) removed. They are
    rebuilt when next needed (the environment tables take about a minute, the kernels a few)."""
    count = freed = 0
    for entry in cache_entries():
        if kind is None or entry["kind"] == kind:
            _remove(entry["path"])
            count += 1
            freed += entry["bytes"]
    return count, freed


def kernels_compiled() -> bool:
    """Whether this version's compiled numba kernels are in the cache (``NUMBA_CACHE_DIR``, or
    :func:`baretether.jit.kernel_cache_folder`): a first run without them compiles for about a
    minute."""
    from baretether.jit import kernel_cache_folder

    folder = os.environ.get("NUMBA_CACHE_DIR") or str(kernel_cache_folder())
    if not Path(folder).is_dir():
        return False
    return any(Path(folder).rglob("*.nbi"))
